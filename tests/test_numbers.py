"""icaro._numbers: the one number formatter of the reports, the terminal and the documents' blocks."""

import math

import pytest

from icaro._numbers import (fmt, fmt_bytes, micrometres, minus, percents, share_percent, sig, signed, slashed, span,
                           value_range)


@pytest.mark.parametrize("x, digits, text", [
    (0.0, 2, "0"), (-0.0, 2, "-0"), (math.nan, 2, "nan"), (math.inf, 2, "inf"), (-math.inf, 3, "-inf"),
    (8e-14, 2, "8.0e-14"), (-1.234e-5, 3, "-1.23e-05"), (0.0012345, 2, "0.0012"), (0.5, 2, "0.5"),
    (1.0, 3, "1"), (-2.345, 2, "-2.3"), (99.96, 2, "100"), (1070.4, 2, "1070"), (1.5e12, 2, "1500000000000"),
])
def test_sig_document_style(x, digits, text):
    """An exponent only below 1e-3, its digits kept; none for large figures nor at 10**digits."""
    assert sig(x, digits) == text


@pytest.mark.parametrize("x, text", [
    (0.0, "0"), (math.nan, "nan"), (1.2e-5, "1.2e-05"), (0.000123, "0.000123"), (12.34, "12.3"),
    (999.7, "1e+03"), (1234.4, "1234"), (-5678.9, "-5679"), (math.inf, "inf"),
])
def test_sig_g_style(x, text):
    """Python's g below 10**digits (trailing zeros dropped), no exponent from 10**digits up."""
    assert sig(x, 3, style="g") == text


@pytest.mark.parametrize("x, text", [
    (0.0, "0"), (math.nan, "nan"), (-math.inf, "-inf"), (99.96, "100.0"), (-12.345, "-12.3"), (1.2345, "1.23"),
    (0.001, "0.001"), (4.5e-9, "4.50e-09"), (-4.5e-9, "-4.50e-09"),
])
def test_sig_fixed_style(x, text):
    """One decimal from 10 up, g down to 1e-3, an exponent below."""
    assert sig(x, 3, style="fixed") == text


def test_the_styles_differ_where_the_old_formatters_did():
    assert (sig(999.7, 3), sig(999.7, 3, style="g"), sig(999.7, 3, style="fixed")) == ("1000", "1e+03", "999.7")
    assert (sig(1.2e-5, 3), sig(1.2e-5, 3, style="g")) == ("1.20e-05", "1.2e-05")


def test_a_document_figure_is_never_printed_with_a_positive_exponent():
    """``d`` significant digits, an exponent only below 1e-3: a figure that rounds up to 10**d (a
    gravity share of 99.96 %) reads 100, not 1e+02."""
    assert [sig(x) for x in (99.96, 99.4, 1070.2, 0.0123, 8.04e-14)] == ["100", "99", "1070", "0.012", "8.0e-14"]
    assert sig(9.96, 1) == "10" and sig(999.7, 3) == "1000" and sig(-99.96) == "-100"
    assert value_range([0.9996, 0.999]) == "100"  # a share range 99.9–99.96 %: one figure, no exponent


def test_fmt_and_micrometres_say_what_is_missing():
    assert fmt(None) == "-" and fmt(None, missing="n/a") == "n/a"
    assert fmt(0.000123456) == "0.000123" and fmt(2.5, ".2e") == "2.50e+00" and fmt(-3.0, ".0f") == "-3"
    assert fmt(math.nan, ".2g") == "nan"
    assert micrometres(None) == "n/a" and micrometres(0.0) == "0" and micrometres(1.234e-3) == "1234"
    assert micrometres(-2.5e-6) == "-2.5"


def test_minus_signs():
    assert minus("-1.5e-05") == "−1.5e-05" and minus("2e-3") == "2e-3" and minus("") == ""
    assert minus("-1.5e-05", everywhere=True) == "−1.5e−05"
    assert signed(-1.5e-5) == "−1.5e−05" and signed(0.0) == "0" and signed(44.28641) == "44.2864"


def test_lists_and_ranges():
    assert percents([0.1, 0.0025, 0.0]) == "10 / 0.25 / 0"
    assert percents([0.9996, 1e-9], 3, style="fixed") == "100.0 / 1.00e-07"
    assert value_range([0.2, 0.3]) == "20–30" and value_range([0.2004, 0.2001]) == "20"
    assert value_range([-1e-6, 2e-6], 2, 1e6) == "-1–2"
    assert span(1.0, 1.0001) == "1" and span(1.3, 2.2, unit="x") == "1.3x to 2.2x"
    assert slashed([1.0, 0.25, 12.0], 4) == "1.000 / 0.2500 / 12.00" and slashed([100.0], 3) == "100"
    assert slashed([-0.5], 2) == "-0.50"


@pytest.mark.parametrize("n, text", [(0, "0 B"), (1023, "1023 B"), (1024, "1 KiB"), (1.5 * 2**30, "1.5 GiB"),
                                     (320 * 2**20, "320 MiB"), (5 * 2**40, "5.12e+03 GiB")])
def test_bytes(n, text):
    assert fmt_bytes(n) == text


@pytest.mark.parametrize("share, text", [(1.0, "100"), (0.0, "0"), (0.98, "98"), (0.997, "99.7"), (0.9996, "99.96"),
                                         (0.001, "0.1"), (1e-6, "0.0001"), (1e-9, "1e-07"), (1 - 1e-12, "100")])
def test_a_share_in_per_cent_keeps_the_decimals_it_needs(share, text):
    """Within six decimals; past them (a share of 1e-9, or 1 - 1e-12) seven significant digits."""
    assert share_percent(share) == text
