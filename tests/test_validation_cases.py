"""icaro.validation.cases: the shipped case files, and the refusal of invalid ones."""

from __future__ import annotations

import numpy as np
import pytest

from icaro import load_params
from icaro.errors import CaseError
from icaro.validation.cases import default_cases_dir, load_case, load_cases

PAPER_CASES = ["harmonic", "line", "circle", "fast_circle", "paper_fidelity"]

GOOD = """
title = "t"
source = "s"
paper_finding = "f"
[motion]
kind = "line"
direction = [1, 0, 0]
distance = 0.1
v_max = 0.6
a_max = 1.4
j_max = 7.0
dt = 0.005
"""


def test_shipped_cases_load_in_the_papers_order():
    cases = load_cases(None)
    assert [c.name for c in cases][:5] == PAPER_CASES
    for c in cases:
        assert c.source and c.paper_finding and c.title
        # A case file documents where its numbers come from in comments too.
        assert c.path.read_text().lstrip().startswith("#")


def test_shipped_cases_generate_motions_in_the_workspace():
    params = load_params()
    for c in load_cases(None):
        tr = c.trajectory(params, samples=100)
        assert tr.qa.shape == (100, 3)
        assert np.max(np.abs(tr.qda)) <= params.max_speed * (1 + 1e-9)


def test_paper_fidelity_neglects_the_crosses_in_the_papers_model_only():
    c = load_cases(["paper_fidelity"])[0]
    assert c.paper_model_neglects == ("cross",) and c.multibody_neglects == ()
    # Its motion is the harmonic case's.
    assert dict(c.motion) == dict(load_cases(["harmonic"])[0].motion)
    if not c.gated:
        assert c.gated_note


def write(tmp_path, text, name="case"):
    p = tmp_path / f"{name}.toml"
    p.write_text(text)
    return p


def test_good_case(tmp_path):
    c = load_case(write(tmp_path, GOOD))
    assert c.name == "case" and c.kind == "line" and c.gated
    tr = c.trajectory(load_params())
    assert np.allclose(np.linalg.norm(tr.qa[-1] - tr.qa[0]), 0.1)


@pytest.mark.parametrize("edit,match", [
    (lambda s: s.replace('title = "t"\n', ""), "missing key 'title'"),
    (lambda s: s + "colour = 1\n", "unknown key 'motion.colour'"),
    (lambda s: "speling = 1\n" + s, "unknown key 'speling'"),
    (lambda s: s.replace('kind = "line"', 'kind = "spiral"'), "motion.kind"),
    (lambda s: s.replace("v_max = 0.6", "v_max = -0.6"), "motion.v_max"),
    (lambda s: s.replace("v_max = 0.6", 'v_max = "fast"'), "motion.v_max"),
    (lambda s: s.replace("direction = [1, 0, 0]", "direction = [1, 0]"), "motion.direction"),
    (lambda s: s.replace("direction = [1, 0, 0]", "direction = [0, 0, 0]"), "non-zero"),
    (lambda s: s.replace("dt = 0.005\n", ""), "missing key 'motion.dt'"),
    (lambda s: "gated = false\n" + s, "gated_note"),
    (lambda s: "gated = 0\n" + s, "'gated'"),
    (lambda s: s + '[models]\npaper_model_neglects = ["wheel"]\n', "models.paper_model_neglects"),
    (lambda s: s.replace("[motion]", "[motion\n"), "not valid TOML"),
])
def test_invalid_case_files(tmp_path, edit, match):
    p = write(tmp_path, edit(GOOD))
    with pytest.raises(CaseError, match=match) as exc:
        load_case(p)
    assert str(p) in str(exc.value) and "\n" not in str(exc.value)


def test_unknown_case_and_missing_folder(tmp_path):
    with pytest.raises(CaseError, match="unknown case 'nope'"):
        load_cases(["nope"])
    with pytest.raises(CaseError, match="no such folder"):
        load_cases(None, cases_dir=tmp_path / "absent")
    with pytest.raises(CaseError, match="no case files"):
        load_cases(None, cases_dir=tmp_path)
    assert default_cases_dir().name == "validation"
