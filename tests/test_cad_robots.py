"""The robots of robots/cad (written as CAD tools export them) and what ``icaro check`` does with their
traits: massless moving bodies in every engine, limits 0 / 0, a middle of the limits that does not
assemble, a default motion that would leave the workspace, and the memory budget.

The full ``icaro check`` of the big robots (digit_leg, leg_and_waist, biped) belongs to ``make robots``;
here they are only loaded and analysed."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from icaro.check import motions
from icaro.check.run import regularisation_bound, run_check
from icaro.errors import ClosureError, InputError
from icaro.multibody import closed_chain as cc
from icaro.multibody.description import describe, load_description
from icaro.multibody.mechanism import (_limits, build_mechanism, limit_margin, load_mechanism, start_configuration,
                                       tree_model)
from tests.helpers import load_script

ROOT = Path(__file__).resolve().parents[1]
CAD = ROOT / "robots" / "cad"
ENGINES = ("pinocchio", "mujoco", "drake")


def _generator():
    return load_script(CAD / "make_cad_robots.py")


GEN = _generator()


def _description(stem: str):
    return load_description(CAD / f"{stem}.urdf")


def test_committed_files_are_what_the_generator_writes():
    for name, text in GEN.files().items():
        assert (CAD / name).read_text(encoding="utf-8") == text, f"robots/cad/{name}: run make_cad_robots.py again"


@pytest.mark.parametrize("stem,joints,rows", [("digit_leg", 27, 18), ("leg_and_waist", 42, 30), ("biped", 78, 48)])
def test_big_robots_structure(stem, joints, rows):
    m = load_mechanism(CAD / f"{stem}.urdf")
    assert (m.nv, m.structure.rows, m.structure.rank) == (joints, rows, rows)
    assert m.home_residual < cc.ASSEMBLY_TOLERANCE


def test_cad_traits_are_there():
    """Each robot carries the traits of CAD exports it is written for."""
    urdf = (CAD / "rssr_spherical.urdf").read_text()
    d = _description("rssr_spherical")
    massless = [ln for ln in d.links if d.link_masses.get(ln, 0.0) == 0.0]
    assert {"coupler_top_int1", "coupler_top_int2"} <= set(massless)  # between the spherical's revolutes
    assert "package://" in urdf and not re.search(r'<link name="coupler_top_int1">\s*<inertial>', urdf)
    cup = _description("weld_massless_cup")
    (closure,) = cup.closures
    assert closure.kind == "6d" and cup.link_masses.get(closure.frame_a, 0.0) == 0.0  # the cup carries the frame
    onshape = (CAD / "five_bar_onshape.urdf").read_text()
    assert onshape.count('lower="0" upper="0"') == 4
    assert all(j.lower is None and j.upper is None for j in _description("five_bar_onshape").joints)
    assert all(j.lower is None for j in _description("rocker_drive").joints)
    leg = _description("digit_leg")
    masses = [v for v in leg.link_masses.values() if v > 0]
    assert min(masses) < 0.05 and max(masses) >= 4.0  # grams beside kilograms
    for stem in GEN.ROBOTS:
        d = _description(stem)
        tree = tree_model(d)
        assert np.max(np.abs(tree.residual(np.zeros(d.nv)))) > 1e-3, f"{stem}: q = 0 is assembled"


def test_massless_bodies_are_exact_in_every_tree():
    """MuJoCo compiles the massless links between revolutes with a placeholder written back: its M equals
    Pinocchio's and Drake's to round-off, a zero row where a subtree is massless, as the URDF says."""
    for stem in ("rssr_spherical", "weld_massless_cup"):
        m = load_mechanism(CAD / f"{stem}.urdf")
        M = {e: tree_model(m, e).mass_matrix(m.home) for e in ENGINES}
        scale = np.max(np.abs(M["pinocchio"]))
        for e in ("mujoco", "drake"):
            assert np.max(np.abs(M[e] - M["pinocchio"])) < 1e-12 * scale, e
        if stem == "weld_massless_cup":  # the cup's own joint moves nothing: a zero row
            k = m.joint_names.index("coupler_bottom_3")
            assert np.max(np.abs(M["mujoco"][k])) < 1e-15


def test_regularisation_bound_measures_a_placeholder_and_not_an_exact_remedy():
    m = load_mechanism(CAD / "rssr_spherical.urdf")
    tree = tree_model(m)
    M = tree.mass_matrix(m.home)
    assert regularisation_bound(tree, m.structure, m.home, M) == 0.0
    eps = np.zeros_like(M)
    k = m.joint_names.index("drive_motor")
    eps[k, k] = 1e-3 * M[k, k]  # an armature of 0.1 % of the motor's own inertia
    rho = regularisation_bound(tree, m.structure, m.home, M + eps)
    N = cc.null_basis(tree.closure(m.home)[1], m.structure)  # the motor is coordinate 0: N^T eps N = eps e0 e0^T
    assert np.isclose(rho, eps[k, k] * np.linalg.inv(N.T @ M @ N)[0, 0], rtol=1e-9, atol=0)
    from icaro.multibody.mujoco import native as mj_native
    mj = tree_model(m, "mujoco")
    rho_mj = regularisation_bound(mj, m.structure, m.home, mj_native.native_mass_matrix(mj, m.home))
    assert 0 < rho_mj < 1e-6  # the placeholder in MuJoCo's plant: measured 1.8e-8


@pytest.mark.parametrize("stem", GEN.TRAIT_ROBOTS)
def test_check_passes_in_every_engine(stem):
    """The issue's criterion: the default motion (probed) passes the gate in all three engines, none
    skipped or failed, on every trait robot."""
    m = load_mechanism(CAD / f"{stem}.urdf")
    tree = tree_model(m)
    motion, choice = motions.choose_amplitude(m, tree, lambda a: motions.harmonic(m, amplitude=a, samples=101,
                                                                                  duration=1.0))
    result = run_check(m, motion, engines=ENGINES, native_duration=0.1)
    assert set(result.engines) == set(ENGINES) and not result.failures and not result.notes
    assert result.passed, result.agreement
    assert all(r.energy_residual < 1e-3 and r.native_regularisation < 1e-6 for r in result.engines.values())


def test_middle_of_the_limits_does_not_assemble_but_the_robot_does():
    d = _description("four_bar_off_middle")
    tree = tree_model(d)
    lo, hi = _limits(d)
    _, err = cc.assemble(tree, start_configuration(d), lower=lo, upper=hi, restarts=0)
    assert err > 1e-3  # the plain run from the middle stalls against the limits
    m = build_mechanism(d)
    assert m.home_residual < cc.ASSEMBLY_TOLERANCE
    assert limit_margin(lo, hi, m.home) > 0.02  # moved off the limits it landed on


def test_assembly_refused_with_the_residual_and_home_as_advice():
    urdf, sidecar = GEN.texts("four_bar_off_middle")
    urdf = GEN._limits(urdf, {"crank_motor": (2.0, 2.1), "coupler": (2.0, 2.1), "rocker": (2.0, 2.1)})
    with pytest.raises(ClosureError, match=r"from q = 0 and from 16 seeded starts within the limits: residual "
                                           r"[0-9.e-]+ reached .*\(--home\)"):
        build_mechanism(describe(urdf, sidecar))


def test_default_amplitude_is_probed_and_a_typed_one_is_not():
    m = load_mechanism(CAD / "rocker_drive.urdf")
    tree = tree_model(m)
    assert motions.probe(m, tree, motions.harmonic(m), motions.probe_bound(m)) is not None  # 0.2 cannot run
    motion, choice = motions.choose_amplitude(m, tree, lambda a: motions.harmonic(m, amplitude=a))
    assert choice.amplitude == 0.05 and len(choice.refused) == 2
    assert motions.probe(m, tree, motion, choice.bound) is None
    assert "amplitude 0.05" in choice.line() and "halved 2 times" in choice.line()
    assert np.isclose(np.ptp(motion.q_c[:, 0]), 2 * 0.05, rtol=1e-3)
    # a robot whose default runs keeps it
    five = load_mechanism(CAD / "five_bar_onshape.urdf")
    _, kept = motions.choose_amplitude(five, tree_model(five), lambda a: motions.harmonic(five, amplitude=a))
    assert kept.amplitude == motions.DEFAULT_AMPLITUDE and not kept.refused


def _cli(*args: str) -> subprocess.CompletedProcess:
    code = "import sys; from icaro.cli import main; sys.exit(main())"
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, cwd=ROOT,
                          timeout=300)


def test_cli_prints_the_amplitude_it_chose_and_refuses_a_typed_one(tmp_path):
    urdf = str(CAD / "rocker_drive.urdf")
    run = _cli("check", urdf, "--samples", "101", "--duration", "1", "--native-duration", "0.05", "--no-reports",
               "--out", str(tmp_path / "out"))
    assert run.returncode == 0, run.stderr
    assert "amplitude 0.05 (no --amplitude given" in run.stdout and "gate (tolerance 1e-09): passed" in run.stdout
    import json
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert any(n.startswith("amplitude 0.05") for n in summary["notes"])
    assert all(summary["engines"][e]["regularisation"] for e in ENGINES)
    typed = _cli("check", urdf, "--amplitude", "0.2", "--no-reports", "--out", str(tmp_path / "typed"))
    assert typed.returncode == 2 and "Traceback" not in typed.stderr
    errors = [ln for ln in typed.stderr.splitlines() if ln.startswith("icaro: error:")]
    assert len(errors) == 1 and errors[0].startswith("icaro: error: --amplitude 0.2: sample 17")
    assert errors[0].endswith("try a smaller --amplitude")
    assert not (tmp_path / "typed").exists()


def test_memory_budget_refuses_up_front(tmp_path):
    m = load_mechanism(CAD / "digit_leg.urdf")
    assert motions.memory_needed(m, 201, 3) < 2**30
    with pytest.raises(InputError, match=r"--samples 100000000: the run would need about [0-9.]+ GiB .* use at "
                                         r"most [0-9]+ samples"):
        motions.check_memory(m, 100_000_000, 3)
    run = _cli("check", str(CAD / "digit_leg.urdf"), "--samples", "100000000", "--out", str(tmp_path / "big"))
    assert run.returncode == 2 and run.stderr.startswith("icaro: error: --samples 100000000")
    assert len(run.stderr.strip().splitlines()) == 1 and "GiB" in run.stderr
    assert not (tmp_path / "big").exists()


def test_a_reported_native_path_that_fails_is_a_note_and_a_gated_one_is_not(monkeypatch):
    from icaro.multibody.drake import native as drake_native
    from icaro.multibody.pinocchio import native as pin_native

    m = load_mechanism(CAD / "rssr_spherical.urdf")
    motion = motions.harmonic(m, samples=51, duration=0.5)

    def diverges(*args, **kwargs):
        raise ClosureError("Drake's discrete SAP plant failed at step 20 (t = 0.02 s): NaN")

    monkeypatch.setattr(drake_native, "native_forward", diverges)
    result = run_check(m, motion, engines=("pinocchio", "drake"), native_duration=0.1)
    assert result.passed and not result.failures
    assert result.engines["drake"].native_forward_deviation_m is None
    assert any("native forward path failed (reported, not gated)" in n for n in result.engines["drake"].notes)
    monkeypatch.setattr(pin_native, "native_forward", diverges)
    with pytest.raises(ClosureError, match="SAP plant failed"):
        run_check(m, motion, engines=("pinocchio",), native_duration=0.1)


def test_mujoco_refuses_two_massless_links_in_a_row_without_the_placeholder(monkeypatch):
    """What the placeholder is for: MuJoCo 4.0.1 refuses the first of the spherical joint's massless links
    although a massive rod follows; with the placeholder written back the tree compiles and is exact."""
    from icaro.errors import DescriptionError
    from icaro.multibody.mujoco import tree as mj_mechanism

    d = _description("rssr_spherical")
    monkeypatch.setattr(mj_mechanism, "placeholder_inertias", lambda spec: [])
    with pytest.raises(DescriptionError, match=r"mjMINVAL.*coupler_top_int1"):
        mj_mechanism.MujocoModel(d)
