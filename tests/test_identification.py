"""Identification: the regressor of the paper's model, the base parameters against the
Pinocchio engine's projected regressor, and the experiment (noise-free and noisy)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from icaro.icaro_robot import engine as icaro_engine
import icaro
from icaro.cli import main
from icaro.errors import ParamsError
from icaro.identification import experiment as ex
from icaro.identification.base import base_parameters, excited_by
from icaro.identification.excitation import condition_number, limits_margin, optimise_excitation
from icaro.identification.study import cross_mass_bound, find_base, within_3sigma_phrase
from icaro.paper.dynamics import inverse_dynamics
from icaro.paper.regressor import (STANDARD_NAMES, params_from_standard, regressor, regressor_total,
                                   standard_parameters)
from icaro.validation.cases import load_cases
from tests.helpers import random_states

pin = pytest.importorskip("pinocchio")
from icaro.icaro_robot.pinocchio import inverse_dynamics as engine_inverse_dynamics  # noqa: E402
from icaro.icaro_robot.regressor import (actuator_regressor, actuator_regressor_tree,  # noqa: E402
                                                 tree_map, tree_parameters)


def _changed(params: icaro.Params, seed: int = 5) -> icaro.Params:
    """Every parameter of every body changed: masses, centres of mass and all six inertia entries."""
    rng = np.random.default_rng(seed)
    out = params
    for name, b in params.bodies.items():
        # Add a randomly turned box (a physical inertia, so the sum stays one) to every inertia.
        R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        x, y, z = rng.uniform(0.05, 0.3, 3)
        m_box = rng.uniform(0.1, 1.0)
        box = m_box / 12 * np.diag([y * y + z * z, x * x + z * z, x * x + y * y])
        out = out.with_body(name, mass=b.mass * rng.uniform(0.8, 1.3) + 0.1,
                            com=b.com + rng.normal(0.0, 0.01, 3), inertia=b.inertia + R @ box @ R.T)
    return out


@pytest.fixture(scope="module")
def base(params):
    return find_base(params)[0]


@pytest.mark.parametrize("which", ["reference", "changed"])
def test_regressor_times_parameters_is_the_inverse_dynamics(params, states, which):
    p = params if which == "reference" else _changed(params)
    Y = regressor(p, *states)
    pi = standard_parameters(p)
    F = inverse_dynamics(p, *states)
    for part in ("total", "inertia", "coriolis", "gravity"):
        want = getattr(F, part)
        err = np.max(np.abs(getattr(Y, part) @ pi - want)) / np.max(np.abs(F.total))
        assert err < 1e-10, (part, err)
    # The regressor depends on the geometry only: the reference set's Y times the changed π.
    if which == "changed":
        Y_ref = regressor(params, *states).total
        assert np.max(np.abs(Y_ref @ pi - F.total)) / np.max(np.abs(F.total)) < 1e-10
    assert np.max(np.abs(regressor_total(p, *states) - Y.total)) <= 1e-12 * np.max(np.abs(Y.total))


def test_regressor_single_state_and_shapes(params, states):
    qa, qda, qdda = (x[3] for x in states)
    one = regressor(params, qa, qda, qdda)
    assert one.total.shape == (3, 50)
    np.testing.assert_allclose(one.total, regressor(params, *states).total[3], rtol=0, atol=1e-12)


def test_parameters_round_trip_and_unphysical(params):
    p = _changed(params)
    pi = standard_parameters(p)
    back = params_from_standard(params, pi)
    np.testing.assert_allclose(standard_parameters(back), pi, rtol=1e-13, atol=1e-15)
    bad = pi.copy()
    bad[STANDARD_NAMES.index("m_link2")] = -1.0
    with pytest.raises(ParamsError, match="link2"):
        params_from_standard(params, bad)
    bad = pi.copy()
    bad[STANDARD_NAMES.index("Ixx_link1")] = -5.0
    with pytest.raises(ParamsError, match="link1"):
        params_from_standard(params, bad)


def test_base_parameters_of_a_known_regressor():
    rng = np.random.default_rng(0)
    a, b, c = rng.normal(size=(3, 40))
    W = np.stack([a, 2 * a, b, np.zeros(40), c, a + 0.5 * c], axis=1)
    bp = base_parameters(W, ("p0", "p1", "p2", "p3", "p4", "p5"))
    assert bp.rank == 3
    assert bp.combinations == ("p0 + 2 p1 + p5", "p2", "p4 + 1/2 p5")
    np.testing.assert_allclose(W @ np.arange(6.0), bp.columns(W) @ bp.values(np.arange(6.0)), atol=1e-12)


def test_base_parameters_bad_input():
    from icaro.errors import InputError

    with pytest.raises(InputError, match="'W'"):
        base_parameters(np.ones((10, 4)), ("p0", "p1", "p2"))
    with pytest.raises(InputError, match="zero"):
        base_parameters(np.zeros((10, 3)), ("p0", "p1", "p2"))


def test_base_parameters_of_the_robot(params, base):
    assert base.rank == 6
    assert base.combinations[0] == "m_slider + m_link1 + 3 m_link2 + 3 m_cross + m_platform"
    assert "Ixx_link1 + Ixx_link2" in base.combinations
    kept, dropped = base.gap
    assert kept > 1e-3 and dropped < 1e-12  # a clear rank, far from the tolerance on both sides
    Y = regressor(params, *random_states(params, 100, seed=9))
    assert excited_by(Y.gravity, base) == ["m_slider_R", "my_link1", "mz_link1", "my_link2", "mz_link2"]
    assert excited_by(Y.coriolis, base) == ["Ixx_link1_R", "my_link2", "mz_link2"]
    assert excited_by(Y.inertia, base) == ["m_slider_R", "Ixx_link1_R", "my_link2", "mz_link2"]


def test_engine_projected_regressor_has_the_same_rank_and_base_values(params, base):
    states = random_states(params, 30, seed=4)
    # The tree regressor times the model's own joint inertias is the engine's inverse dynamics.
    tau = engine_inverse_dynamics(params, *states)
    Y_tree = actuator_regressor_tree(params, *states)
    assert np.max(np.abs(Y_tree @ tree_parameters(params) - tau)) < 1e-10 * np.max(np.abs(tau))
    # Mapped back onto the parameter set's bodies: the paper model's regressor, column by column.
    Y_engine = actuator_regressor(params, *states)
    Y_paper = regressor(params, *states).total
    assert np.max(np.abs(Y_engine - Y_paper)) < 1e-10 * np.max(np.abs(Y_paper))
    engine_base = base_parameters(Y_engine, STANDARD_NAMES)
    assert engine_base.rank == base.rank
    np.testing.assert_array_equal(engine_base.independent, base.independent)
    np.testing.assert_allclose(engine_base.K, base.K, atol=1e-9)
    p = _changed(params)
    np.testing.assert_allclose(engine_base.values(standard_parameters(p)), base.values(standard_parameters(p)),
                               rtol=1e-9)
    assert tree_map(p).shape == (150, 50)  # the map reproduces the model's inertias of another set too


@pytest.fixture(scope="module")
def motion(params, base):
    m, cond = optimise_excitation(params, base, starts=1, max_iterations=15)
    return m, cond


def test_excitation_within_limits_and_better_than_harmonic(params, base, motion):
    m, cond = motion
    t = np.linspace(0.0, m.period, 2001)
    q, qd, qdd = m(t)
    tau = regressor_total(params, q, qd, qdd) @ standard_parameters(params)
    assert np.min(limits_margin(params, q, qd, tau)) >= -0.02 - 1e-9  # within the full limits
    h = next(c for c in load_cases() if c.name == "harmonic").trajectory(params)
    assert cond < condition_number(base, regressor_total(params, h.qa, h.qda, h.qdda))
    # The series' derivatives are the exact ones.
    dt = 1e-5
    qp, _, _ = m(t + dt)
    qm, _, _ = m(t - dt)
    np.testing.assert_allclose((qp - qm) / (2 * dt), qd, atol=1e-7)


@pytest.fixture(scope="module")
def plant(params):
    return ex.plant_params(params)


@pytest.fixture(scope="module")
def plant_forces():
    """The engine's inverse dynamics, memoised on the motion (one engine run per motion)."""
    cache = {}

    def fn(p, qa, qda, qdda):
        key = (id(p), qa.tobytes())
        if key not in cache:
            cache[key] = engine_inverse_dynamics(p, qa, qda, qdda)
        return cache[key]

    return fn


def test_noise_free_data_recovers_the_true_base_parameters(params, base, motion, plant, plant_forces):
    exp = ex.record(plant_forces, plant, motion[0], periods=1, noise=ex.Noise(0.0, 0.0))
    est = ex.identify(params, base, exp.exact, states=(exp.exact.qa, exp.qda, exp.qdda))
    true = base.values(standard_parameters(plant))
    rel = np.abs(est.beta - true) / np.abs(true)
    print("noise-free relative errors:", rel)
    assert np.all(rel < 1e-9), rel


def test_full_pipeline_within_three_sigma_and_sigma_shrinks(params, base, motion, plant, plant_forces):
    true = base.values(standard_parameters(plant))
    short = ex.identify(params, base, ex.record(plant_forces, plant, motion[0], periods=1, seed=1).measured)
    long = ex.identify(params, base, ex.record(plant_forces, plant, motion[0], periods=4, seed=2).measured)
    for est in (short, long):
        z = (est.beta - true) / est.sigma
        d = est.beta - true
        chi2 = float(d @ np.linalg.solve(est.covariance, d))
        print("errors in sigma:", np.round(z, 2), "chi2:", round(chi2, 2), "residual rms (N):", est.residual_rms)
        assert np.all(np.abs(z) < 3.0), z
        assert chi2 < 22.46  # the 99.9 % quantile of chi2 with 6 degrees of freedom
        np.testing.assert_allclose(est.residual_rms, ex.Noise().force, rtol=0.1)  # the noise, nothing else
    # Four times the data: σ about halves (1/sqrt(4)).
    ratio = long.sigma / short.sigma
    assert np.all(ratio < 0.6) and np.all(ratio > 0.4), ratio
    # The reference set, which knows nothing of the payload and the heavier crosses, is far off.
    ref = base.values(standard_parameters(params))
    assert abs(ref[0] - true[0]) > 100 * long.sigma[0]


def test_reported_sigma_is_calibrated(params, base, motion, plant, plant_forces):
    """Over repeated experiments the errors scale with the reported σ: mean z² near 1 per parameter."""
    true = base.values(standard_parameters(plant))
    z = np.array([(est.beta - true) / est.sigma for est in (
        ex.identify(params, base, ex.record(plant_forces, plant, motion[0], periods=1, seed=100 + k).measured)
        for k in range(10))])
    mean_z2 = np.mean(z**2, axis=0)
    print("mean z^2 over 10 experiments:", np.round(mean_z2, 2))
    # 10 draws: mean z² has a standard deviation of about 0.45 around 1 when σ is right.
    assert np.all(mean_z2 > 0.2) and np.all(mean_z2 < 2.5), mean_z2


def test_cross_mass_bound_is_where_the_paper_model_reaches_one_percent(params):
    bound = cross_mass_bound(params)
    m = bound["mass_kg"]
    assert 0.0 < m < bound["reference_mass_kg"]  # the reference crosses already break 1 % on this case
    h = next(c for c in load_cases() if c.name == "harmonic").trajectory(params)
    c = params.body("cross")
    heavy = params.with_body("cross", mass=m, inertia=c.inertia * (m / c.mass))
    from icaro.validation.metrics import eq48_error

    paper = inverse_dynamics(params.without("cross"), h.qa, h.qda, h.qdda).total
    err = np.max(eq48_error(inverse_dynamics(heavy, h.qa, h.qda, h.qdda).total, paper))
    assert abs(err - 0.01) < 1e-5
    # A model without crosses (the paper's own) has the same bound, and its plant gets point-mass crosses.
    bare = params.without("cross")
    assert abs(cross_mass_bound(bare)["mass_kg"] - m) < 1e-9
    assert ex.plant_params(bare).body("cross").mass == 0.40
    np.testing.assert_allclose(inverse_dynamics(ex.with_cross_mass(bare, m), h.qa, h.qda, h.qdda).total,
                               inverse_dynamics(heavy, h.qa, h.qda, h.qdda).total, rtol=0, atol=1e-9)


def test_identify_cli_bad_input(tmp_path, capsys):
    assert main(["identify", "--plant-params", str(tmp_path / "missing.toml"), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "missing.toml" in err and "\n" == err[-1] and err.count("\n") == 1
    assert main(["identify", "--periods", "0"]) == 2
    capsys.readouterr()
    assert main(["identify", "--trials", "0", "--out", str(tmp_path / "o")]) == 2
    assert "--trials" in capsys.readouterr().err
    # more samples than the memory holds: refused from the count, before any work, one line
    assert main(["identify", "--periods", "1000000000", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "memory" in err and "'periods'" in err
    assert not (tmp_path / "o").exists()


def test_identify_refuses_a_cube_outside_the_stroke(params, tmp_path, capsys):
    """A parameter set whose workspace cube has no state within q3_range: one line, exit 2 (no endless draw)."""
    source = Path(params.source).read_text(encoding="utf-8")
    assert "q3_range = [0.10, 1.10]" in source
    bad = tmp_path / "short_stroke.toml"
    bad.write_text(source.replace("q3_range = [0.10, 1.10]", "q3_range = [5.0, 6.0]"), encoding="utf-8")
    assert main(["identify", "--model-params", str(bad), "--out", str(tmp_path / "o"), "--no-reports"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "q3_range" in err and "short_stroke.toml" in err
    assert not (tmp_path / "o").exists()


def test_study_writes_the_summary_and_reports(params, plant, motion, tmp_path):
    from icaro._output import output_directory
    from icaro.identification.study import format_table, run_study, write_study

    summary, arrays = run_study(params, plant, periods=1, motion=motion[0], validation_motion=motion[0], trials=2)
    out = tmp_path / "identify"
    with output_directory(out, command="identify") as tmp:
        write_study(tmp, summary, arrays, params)
    for name in ("summary.json", "base_parameters.csv", "report.html", "report.pdf", "figures/forces.png",
                 "figures/parameters.png", "figures/cross_check.png", "figures/validation.png",
                 "figures/monte_carlo.png"):
        assert (out / name).is_file(), name
    import json

    s = json.loads((out / "summary.json").read_text())
    assert s["rank"] == 6 == len(s["base_parameters"])
    assert set(s["base_parameters"][0]) >= {"name", "combination", "true", "identified", "sigma"}
    assert set(s["condition_number"]) == {"excitation", "harmonic"}
    assert s["condition_number"]["excitation"] < s["condition_number"]["harmonic"]
    for case in ("circle", "fast_circle"):
        c = s["cross_check"][case]
        assert len(c["eq48_before"]) == len(c["eq48_after"]) == 3
        # The identified model is far closer to the plant than the reference set on unseen motions.
        assert max(c["eq48_after"]) < 0.1 * max(c["eq48_before"])
    assert s["engine_check"]["rank"] == 6 and s["engine_check"]["same_combinations"]
    assert list(s["crosses"]["changed"]) == ["m_slider_R"]
    assert abs(s["crosses"]["changed"]["m_slider_R"] - 3 * params.body("cross").mass) < 1e-12
    html = (out / "report.html").read_text()
    import re

    assert "data:image/png;base64," in html
    # self-contained: no markup outside the inline scripts (plotly.js) names a URL, no script is fetched
    markup = re.sub(r"<script[^>]*>.*?</script>", "", re.sub(r"data:image/png;base64,[A-Za-z0-9+/=]+", "", html),
                    flags=re.S)
    assert "http" not in markup and "<script src" not in html
    assert "m_slider_R" in format_table(summary)
    # The estimators side by side, the validation, the Monte-Carlo study (issue 18's summary keys).
    assert list(s["estimators"]) == ["ols", "wls", "pc_wls"]
    for name, e in s["estimators"].items():
        assert [b["name"] for b in e["base_parameters"]] == [r["name"] for r in s["base_parameters"]]
        assert set(e["base_parameters"][0]) >= {"name", "value", "sigma", "rel_sigma"}
        assert set(e["physically_consistent"]) == {"slider", "link1", "link2", "cross", "platform"}
    wls = [b["value"] for b in s["estimators"]["wls"]["base_parameters"]]
    assert wls == [r["identified"] for r in s["base_parameters"]]  # the existing estimate, unchanged
    assert s["checks"]["pc_wls_realisable_every_body"] and s["checks"]["pc_wls_within_3sigma_of_true"]
    assert set(s["validation"]) == {"excitation_2", "circle", "fast_circle"}
    for v in s["validation"].values():
        assert set(v) >= {"prior", "ols", "wls", "pc_wls"} and len(v["wls"]["rms_n"]) == len(v["wls"]["max_n"]) == 3
        assert max(v["wls"]["rms_n"]) < 0.5 * min(v["prior"]["rms_n"])
    mc = s["monte_carlo"]
    assert mc["trials"] == 2 and len(mc["parameters"]) == s["rank"]
    assert set(mc["parameters"][0]) >= {"name", "bias", "std", "mean_sigma", "mean_z2", "within_3sigma"}
    assert set(mc["per_trial"]) == {"ols", "wls"}  # every trial's estimate, the rows' source
    assert [len(mc["per_trial"]["wls"][k]) for k in ("beta", "sigma")] == [2, 2]
    assert len(mc["per_trial"]["wls"]["beta"][0]) == s["rank"]
    assert [r["periods"] for r in s["length_study"]] == [1, 2, 3]
    assert s["repair"]["true_realisable"]
    assert "pc_wls" in html and "Monte-Carlo" in html


def test_weighted_least_squares_with_a_residual_exactly_zero():
    """A motor whose forces are fit exactly (noise-free, or never loaded) keeps finite weights."""
    from icaro.identification.experiment import weighted_least_squares

    rng = np.random.default_rng(0)
    W = rng.normal(size=(200, 3, 6))
    W[:, 0, :] = 0.0  # motor 1 sees nothing: its residual is exactly zero
    beta = rng.normal(size=6)
    tau = np.einsum("nkr,r->nk", W, beta)
    est = weighted_least_squares(W, tau)
    assert np.all(np.isfinite(est[0])) and np.all(np.isfinite(est[1]))
    np.testing.assert_allclose(est[0], beta, rtol=0, atol=1e-12)


@pytest.mark.parametrize("plant_engine", ["mujoco", "drake"])
def test_the_plant_can_be_any_engine(plant_engine):
    """--plant-engine: the plant's measured forces come from any engine through the engine interface;
    the engines solve the same exact closed chain, so the recorded forces agree with Pinocchio's to
    round-off, and the command line passes the name through."""
    import numpy as np
    from icaro import multibody
    from icaro.cli import build_parser
    from icaro.identification.excitation import FourierMotion
    from icaro.identification.experiment import plant_params, record

    if not multibody.is_available(plant_engine):
        pytest.skip(f"{plant_engine} is not installed")
    model = icaro.load_params()
    plant = plant_params(model)
    motion = FourierMotion(model.workspace_center + model.c, np.full((3, 2), 0.02), np.full((3, 2), -0.01), 6.0)
    ref = record(icaro_engine("pinocchio").inverse_dynamics, plant, motion, periods=1, rate=50.0)
    other = record(icaro_engine(plant_engine).inverse_dynamics, plant, motion, periods=1, rate=50.0)
    assert np.max(np.abs(other.exact.tau - ref.exact.tau)) < 1e-9 * np.max(np.abs(ref.exact.tau))
    assert build_parser().parse_args(["identify", "--plant-engine", plant_engine]).plant_engine == plant_engine


def test_within_3sigma_phrase_follows_the_numbers():
    """The Monte-Carlo progress line's share within 3 σ, worded from the shares (never "100 % or more")."""
    assert within_3sigma_phrase([1.0, 1.0]) == "within 3 sigma on every trial, every parameter"
    assert within_3sigma_phrase([0.98, 1.0, 1.0]) == "within 3 sigma on 98 % to 100 % of the trials over the parameters"
    assert within_3sigma_phrase([0.75, 0.75]) == "within 3 sigma on 75 % of the trials, every parameter"
    assert "or more" not in within_3sigma_phrase([0.5, 1.0])
    # a share below one never reads 100 %, one above zero never 0 %
    assert within_3sigma_phrase([0.997, 1.0]) == "within 3 sigma on 99.7 % to 100 % of the trials over the parameters"
    assert within_3sigma_phrase([0.9996, 0.9996]) == "within 3 sigma on 99.96 % of the trials, every parameter"
    assert within_3sigma_phrase([0.001, 0.996]) == "within 3 sigma on 0.1 % to 99.6 % of the trials over the parameters"
    assert within_3sigma_phrase([0.0, 0.5]) == "within 3 sigma on 0 % to 50 % of the trials over the parameters"


def test_a_progress_line_fits_the_terminal(capsys):
    """The identification's validation line was 101 columns: every progress line is wrapped to the
    terminal's width, words kept whole."""
    from icaro._terminal import TERMINAL_WIDTH
    from icaro.cli import _progress

    line = ("[identify] validation: excitation_2 wls rms 2.01 N, circle wls rms 2.01 N, fast_circle wls rms "
            "2.15 N")
    assert len(line) == TERMINAL_WIDTH + 1
    _progress(line)
    _progress("[identify] monte carlo: 4 trials")
    err = capsys.readouterr().err.splitlines()
    assert max(len(x) for x in err) <= TERMINAL_WIDTH and len(err) == 3
    assert " ".join(x.strip() for x in err[:2]) == line and err[2] == "[identify] monte carlo: 4 trials"


def test_a_parameter_unit_comes_from_its_kind_in_summary_and_report_alike():
    """One rule (identification.base.parameter_unit) gives summary.json's units and the report's:
    a mass in kg, a first moment in kg m, an inertia in kg m², for every standard parameter and the
    base parameters named after them."""
    from icaro.identification.base import parameter_unit
    from icaro.identification.report import unit
    from icaro.paper.regressor import STANDARD_NAMES

    want = {"m": "kg", "mx": "kg m", "my": "kg m", "mz": "kg m"}
    for name in STANDARD_NAMES:
        kind = name.split("_")[0]
        expected = want.get(kind, "kg m^2")
        assert kind in want or kind.startswith("I")
        assert parameter_unit(name) == parameter_unit(name + "_R") == expected
        assert unit(name) == expected.replace("^2", "²")
