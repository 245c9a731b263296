"""icaro check (icaro.check): the test robots in every engine, the gate failing on a broken robot,
the paper's model as a --model, the outputs, and the bad inputs (exit 2, one line, before any work)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from icaro import multibody
from icaro.check import motions
from icaro.check.run import choose_engines, run_check
from icaro.cli import main
from icaro.errors import InputError, SingularityError
from icaro.multibody.description import load_description
from icaro.multibody.mechanism import build_mechanism, load_mechanism
from icaro.multibody.registry import why_not_runnable

ROOT = Path(__file__).resolve().parent.parent
ROBOTS = ROOT / "robots"
NAMES = ("five_bar_3d", "five_bar_6d", "four_bar", "delta", "leg")
ICARO_GRAVITY = tuple(-9.81 / math.sqrt(3) for _ in range(3))
FAST = ["--samples", "11", "--duration", "0.5", "--native-duration", "0"]
REFERENCE, RUN, _ = choose_engines(None)


def _mechanism(path, gravity=(0.0, 0.0, -9.81)):
    return build_mechanism(load_description(path, gravity=gravity), engine=REFERENCE)


@pytest.fixture(scope="module")
def mechanisms():
    return {n: _mechanism(ROBOTS / f"{n}.urdf") for n in NAMES}


@pytest.mark.parametrize("name", NAMES)
def test_every_robot_agrees_in_every_engine(mechanisms, name):
    m = mechanisms[name]
    result = run_check(m, motions.harmonic(m, samples=11, duration=0.5), native_duration=0)
    assert set(result.engines) == set(RUN)
    for e, r in result.engines.items():
        assert r.round_trip < 1e-9, (e, r.round_trip)
        assert np.max(r.motion.residual) < 1e-9
    assert result.agreement and max(result.agreement.values()) < 1e-9, result.agreement
    assert result.passed


def test_all_three_engines_ran():
    missing = [why for e in multibody.ENGINES if (why := why_not_runnable(e))]
    if missing:
        pytest.skip("; ".join(missing))
    assert RUN == multibody.ENGINES


def test_an_engine_without_one_of_its_modules_cannot_run_and_says_which(monkeypatch):
    """run_engine imports both of an engine's modules: one missing, the engine cannot run (the
    registry looks for the files, importing nothing)."""
    from icaro.multibody import registry

    monkeypatch.setattr(registry, "ENGINE_MODULES", (*registry.ENGINE_MODULES, "nosuchmodule"))
    assert why_not_runnable("pinocchio") == "pinocchio: icaro.multibody.pinocchio.nosuchmodule is not available"


def test_zero_is_not_assembled_and_home_is_the_middle_of_the_limits(mechanisms):
    from icaro.multibody.mechanism import tree_model

    for name, m in mechanisms.items():
        tree = tree_model(m, REFERENCE)
        r0, _ = tree.closure(np.zeros(m.nv))
        assert 0.1 < np.linalg.norm(r0) < 3, name
        lo, hi = m.limits()
        mid = np.where(np.isnan(lo), 0.0, 0.5 * (lo + hi))
        assert np.max(np.abs(m.home - mid)) < 1e-9, name


def test_structure_of_the_robots(mechanisms):
    facts = {n: (m.structure.rows, m.structure.rank, m.mobility, len(m.idle_names)) for n, m in mechanisms.items()}
    assert facts == {"five_bar_3d": (3, 2, 2, 0), "five_bar_6d": (6, 3, 2, 0), "four_bar": (6, 3, 1, 0),
                     "delta": (18, 18, 9, 6), "leg": (9, 6, 4, 1)}


def test_idle_forces_are_small_and_named(mechanisms):
    m = mechanisms["leg"]
    result = run_check(m, motions.harmonic(m, samples=11, duration=0.5), engines=[REFERENCE], native_duration=0)
    assert m.idle_names == ("knee/ball/r3",)
    assert result.idle_force_max() < 1e-4 * result.motor_force_max()


def test_native_paths_are_reported(mechanisms):
    m = mechanisms["five_bar_6d"]
    result = run_check(m, motions.harmonic(m, samples=26, duration=0.5), native_duration=0.1)
    for r in result.engines.values():
        assert r.native_forward_deviation_m is not None and 0 <= r.native_forward_deviation_m < 1e-2
        assert r.native_max_error is not None and r.energy_residual is not None and r.energy_residual < 1e-2
        assert r.us_per_sample > 0


@pytest.mark.parametrize("engine", RUN)
def test_tree_robot_equals_the_plain_rnea(engine):
    pin = pytest.importorskip("pinocchio")
    erd = pytest.importorskip("example_robot_data")
    sub = "ur_description/urdf/ur5_robot.urdf"
    path = Path(erd.getModelPath(sub)) / sub
    m = _mechanism(path)
    assert m.structure.rows == 0 and m.mobility == 6
    motion = motions.harmonic(m, samples=11, duration=0.5)
    result = run_check(m, motion, engines=[engine], native_duration=0)
    assert not result.failures, result.failures
    model = pin.buildModelFromXML(m.description.tree_urdf)
    data = model.createData()
    idx = [model.joints[model.getJointId(n)].idx_v for n in m.joint_names]
    for k in range(len(motion.t)):
        q, v, a = (np.zeros(model.nv) for _ in range(3))
        q[idx], v[idx], a[idx] = motion.q_c[k], motion.qd_c[k], motion.qdd_c[k]
        tau = pin.rnea(model, data, q, v, a)[idx]
        for r in result.engines.values():
            assert np.allclose(r.inverse.tau[k], tau, rtol=1e-10, atol=1e-10)
    assert result.passed


def test_random_and_csv_motions(mechanisms, tmp_path):
    m = mechanisms["four_bar"]
    rnd = motions.random_states(m, samples=6)
    assert not rnd.timed and run_check(m, rnd, engines=[REFERENCE], native_duration=0).passed
    harm = motions.harmonic(m, samples=11, duration=0.5)
    cols = {"t": harm.t}
    for k, c in enumerate(m.coordinate_names):
        cols[f"q_{c}"], cols[f"qd_{c}"], cols[f"qdd_{c}"] = harm.q_c[:, k], harm.qd_c[:, k], harm.qdd_c[:, k]
    pd.DataFrame(cols).to_csv(tmp_path / "m.csv", index=False, float_format="%.17g")
    csv = motions.read_csv(tmp_path / "m.csv", m)
    a = run_check(m, csv, engines=[REFERENCE], native_duration=0).reference_result.inverse.tau
    b = run_check(m, harm, engines=[REFERENCE], native_duration=0).reference_result.inverse.tau
    assert np.array_equal(a, b)


def test_a_csv_motion_out_of_the_limits_is_refused_without_the_amplitude_hint(mechanisms, tmp_path):
    m = mechanisms["four_bar"]
    wide = motions.harmonic(m, samples=11, duration=0.5, amplitude=1.5)
    with pytest.raises(InputError, match="leaves the joint limits: crank.*--amplitude"):
        motions.check_limits(m, wide)
    as_csv = wide._replace(kind="csv")
    with pytest.raises(InputError, match="leaves the joint limits: crank") as exc:
        motions.check_limits(m, as_csv)
    assert "--amplitude" not in str(exc.value)


# -- the command line ---------------------------------------------------------------------------


def test_structure_option(capsys):
    assert main(["check", str(ROBOTS / "delta.urdf"), "--structure"]) == 0
    out = capsys.readouterr().out
    assert "constraint rows           18" in out and "mobility                  9" in out
    assert "arm1/elbow.b/r3" in out


def test_check_writes_its_outputs(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["check", str(ROBOTS / "leg.urdf"), "--samples", "26", "--duration", "0.5", "--native-duration", "0.05",
                 "--out", str(out)]) == 0
    assert {p.name for p in out.iterdir()} >= {"report.html", "report.pdf", "summary.json"} | \
        {f"{e}.csv" for e in RUN}
    s = json.loads((out / "summary.json").read_text())
    assert s["robot"]["joints"] == list(load_description(ROBOTS / "leg.urdf").joint_names)
    assert (s["robot"]["constraint_rows"], s["robot"]["constraint_rank"], s["robot"]["mobility"],
            s["robot"]["redundant_rows"]) == (9, 6, 4, 3)
    assert s["robot"]["motors"] == ["hip", "knee/actuator", "ankle/motor"] and s["robot"]["idle"] == ["knee/ball/r3"]
    assert s["coordinates"] == ["hip", "knee/actuator", "ankle/motor", "knee/ball/r3"]
    for e in RUN:
        assert set(s["engines"][e]) >= {"max_error", "closure_residual", "native_forward_deviation_m",
                                        "energy_residual", "native_max_error", "us_per_sample"}
    assert s["gate"] == {**s["gate"], "tolerance": 1e-9, "passed": True} and s["model"] is None
    assert s["idle_force_max"] == s["idle_forces"]["knee/ball/r3"] < 1e-4 * s["motor_force_max"]
    frame = pd.read_csv(out / f"{REFERENCE}.csv")
    joints = s["robot"]["joints"]
    assert list(frame.columns) == ["t"] + [f"q_{j}" for j in joints] + \
        [f"{k}_{c}" for k in ("qd", "qdd", "tau") for c in s["coordinates"]] + ["closure_residual"]
    assert len(frame) == 26 and frame["closure_residual"].max() < 1e-9
    html = (out / "report.html").read_text()
    assert "Plotly.newPlot" in html and "gate passed" in html
    for heading in ("Structure", "Engines", "Agreement per pair", "Forces along the motion",
                    "Conditioning along the motion", "The robot"):
        assert heading in html, heading
    pypdf = pytest.importorskip("pypdf")
    text = " ".join(page.extract_text() for page in pypdf.PdfReader(out / "report.pdf").pages)
    assert "knee/ball/r3" in text and "Agreement per pair" in text
    assert "gate (tolerance 1e-09): passed" in capsys.readouterr().out


def test_a_heavier_link_in_one_engine_fails_the_gate(tmp_path, capsys):
    other = next((e for e in RUN if e != REFERENCE), None)
    if other is None:
        pytest.skip("one engine only")
    out = tmp_path / "out"
    rc = main(["check", str(ROBOTS / "five_bar_6d.urdf"), *FAST, "--no-reports", "--out", str(out),
               "--perturb-engine", f"{other}:distal1:1.01"])
    assert rc == 1
    s = json.loads((out / "summary.json").read_text())
    assert s["gate"]["passed"] is False and s["engines"][other]["max_error"] > 1e-3
    assert "FAILED" in capsys.readouterr().out


def test_the_paper_model_passes_on_icaro(tmp_path):
    out = tmp_path / "out"
    gravity = ",".join(repr(g) for g in ICARO_GRAVITY)
    rc = main(["check", str(ROOT / "urdf" / "icaro.urdf"), f"--gravity={gravity}", "--model",
               "icaro.icaro_robot.paper_model:forces", *FAST, "--no-reports", "--out", str(out)])
    assert rc == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["coordinates"] == ["leg1_q1", "leg2_q1", "leg3_q1"] and s["model"]["max_error"] < 1e-9


def test_the_paper_model_fails_without_icaros_gravity(tmp_path):
    rc = main(["check", str(ROOT / "urdf" / "icaro.urdf"), "--model", "icaro.icaro_robot.paper_model:forces", *FAST,
               "--no-reports", "--out", str(tmp_path / "out")])
    assert rc == 1


def _bad_csv(tmp_path):
    p = tmp_path / "m.csv"
    p.write_text("t,q_crank,qd_crank\n0,0.5,0\n0.1,0.5,0\n")
    return p


def _good_csv(tmp_path):
    p = tmp_path / "good.csv"
    p.write_text("t,q_crank,qd_crank,qdd_crank\n0,0.5,0,0\n0.1,0.5,0,0\n")
    return p


@pytest.mark.parametrize("args, match", [
    (["robots/nope.urdf"], "not found; expected a robot file"),
    (["robots"], "a folder; expected a robot file"),
    (["robots/four_bar.urdf", "--gravity", "1,2"], "GX,GY,GZ"),
    (["robots/four_bar.urdf", "--engines", "bullet"], "unknown engine 'bullet'"),
    (["robots/four_bar.urdf", "--motion", "nope.csv"], "--motion: expected harmonic, random or a CSV"),
    (["robots/four_bar.urdf", "--motion", "CSV"], "column 'qdd_crank' is missing"),
    (["robots/four_bar.urdf", "--amplitude", "1.5"], "leaves the joint limits: crank"),
    (["robots/four_bar.urdf", "--model", "icaro.nope:forces"], "--model: cannot import 'icaro.nope'"),
    (["robots/four_bar.urdf", "--model", "icaro.icaro_robot.paper_model"], "--model: expected package.module:function"),
    (["robots/four_bar.urdf", "--perturb-engine", f"{REFERENCE}:nolink:1.01"], "link 'nolink' is not a link"),
    (["robots/four_bar.urdf", "--idle", "nojoint"], "idle: joint 'nojoint' is not"),
    (["robots/four_bar.urdf", "--home", "crank=abc"], "JOINT=VALUE"),
    (["robots/four_bar.urdf", "--closures", "robots/leg.yaml"], "is not a link or a joint of"),
    (["robots/four_bar.urdf", "--motion", "random"], "--duration: shapes the harmonic motion only"),
    (["robots/four_bar.urdf", "--motion", "GOODCSV"], "--duration: shapes the harmonic and random motions only"),
])
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, monkeypatch, args, match):
    monkeypatch.chdir(ROOT)
    args = [str(_bad_csv(tmp_path)) if a == "CSV" else str(_good_csv(tmp_path)) if a == "GOODCSV" else a
            for a in args]
    out = tmp_path / "out"
    assert main(["check", *args, *FAST, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert match in err and "\n" not in err and "Traceback" not in err
    assert not out.exists()


def test_a_sample_near_a_singularity_is_refused(tmp_path, capsys):
    """five_bar_6d's condition number is about 20 at home and 22 along the default motion: a bound
    of 20.5 is passed on the way, and the sample is named with its time and the number."""
    rc = main(["check", str(ROBOTS / "five_bar_6d.urdf"), "--samples", "41", "--native-duration", "0",
               "--max-condition", "20.5", "--no-reports", "--out", str(tmp_path / "out")])
    assert rc == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert "near a singularity (condition number" in err and "> 20.5); try a smaller --amplitude" in err
    assert err.startswith("icaro: error: sample ") and "(t = " in err
    assert not (tmp_path / "out").exists()


def test_a_csv_motion_near_a_singularity_is_refused_without_the_amplitude_hint(mechanisms):
    """The same refusal for the user's own motion names the sample and the number, and gives no
    --amplitude advice (a CSV has none)."""
    m = load_mechanism(ROBOTS / "five_bar_6d.urdf")
    as_csv = motions.harmonic(m, samples=41)._replace(kind="csv")
    with pytest.raises(SingularityError, match=r"^sample \d+ \(t = .* s\): the closure is near a singularity "
                                               r"\(condition number .* > 20.5\)$"):
        run_check(m, as_csv, engines=[REFERENCE], native_duration=0, max_condition=20.5)


def test_named_idle_coordinates():
    spins = tuple(f"arm{i}/elbow.{s}/r3" for i in (1, 2, 3) for s in ("a", "b"))
    m = build_mechanism(load_description(ROBOTS / "delta.urdf"), idle=list(spins), engine=REFERENCE)
    assert m.idle_names == spins and m.coordinate_names == m.motor_names + spins


def test_the_harness_does_not_import_the_paper_s_validation_suite():
    """icaro check is generic: the paper's suite (icaro.validation) is one client of it, not its base."""
    import subprocess
    import sys

    code = ("import sys\n"
            "import icaro.check, icaro.check.main, icaro.check.run, icaro.check.report, icaro.check.outputs, "
            "icaro.check.bench, icaro.check.motions\n"
            "bad = sorted(m for m in sys.modules if m.startswith('icaro.validation'))\n"
            "assert not bad, bad\n")
    subprocess.run([sys.executable, "-c", code], check=True)
