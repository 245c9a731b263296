"""The control study (icaro.control): the gain rule and the controllers, the plant and its digital
loop, tracking within what the zero-order hold allows, saturation, determinism, the command line."""

from __future__ import annotations

import ast
import json
import re
import subprocess
import sys
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

import icaro
from icaro.cli import main
from icaro.control import plant as plant_module
from icaro.control.controllers import CONTROLLERS, ComputedTorque, Gains, make_controller
from icaro.control.interface import Reference
from icaro.control.plant import PinocchioPlant, Sensor, closed_loop
from icaro.control.study import CSV_COLUMNS, StudyConfig, case_reference
from icaro.paper.dynamics import inverse_dynamics, mass_matrix
from icaro.validation.cases import load_cases

pytest.importorskip("pinocchio")

REFERENCE = resources.files("icaro") / "data" / "icaro.toml"


@pytest.fixture(scope="module")
def model_params() -> icaro.Params:
    """The paper's model as the paper has it: the reference set without the U-joint crosses."""
    return icaro.load_params().without("cross")


def reference(case: str, params: icaro.Params, cap: float, rate: float = 1000.0):
    return case_reference(load_cases([case])[0], params, params, StudyConfig(rate_hz=rate, duration_cap_s=cap))


def run(params: icaro.Params, controller, ref, *, substeps: int = 1, sensor: Sensor | None = None):
    return closed_loop(PinocchioPlant(params), controller, ref.t, ref.qa, ref.qda, ref.qdda, ref.p,
                       substeps=substeps, sensor=sensor, noise_key=ref.name)


def rms(e: np.ndarray) -> np.ndarray:
    return np.sqrt(np.mean(e**2, axis=0))


# -- the gain rule and the controllers --------------------------------------------------------


def test_one_gain_rule_for_every_controller(model_params):
    g = Gains(omega_n=50.0, zeta=0.8)
    home = model_params.workspace_center + model_params.c
    m_ii = np.diag(mass_matrix(model_params, home))
    kp, kd = g.decentralised(model_params)
    np.testing.assert_allclose(kp, m_ii * 50.0**2, rtol=1e-14)
    np.testing.assert_allclose(kd, m_ii * 2 * 0.8 * 50.0, rtol=1e-14)
    ct = make_controller("computed_torque_full", model_params, g)
    assert (ct.kp, ct.kd) == (2500.0, 80.0)
    for name in ("pd", "pd_gravity", "feedforward"):
        c = make_controller(name, model_params, g)
        np.testing.assert_array_equal(c.kp, kp)
        np.testing.assert_array_equal(c.kd, kd)


def test_each_controller_is_its_formula(model_params):
    rng = np.random.default_rng(4)
    home = model_params.workspace_center + model_params.c
    q, qd = home + rng.uniform(-0.1, 0.1, 3), rng.uniform(-0.5, 0.5, 3)
    ref = Reference(q + rng.uniform(-1e-3, 1e-3, 3), qd + rng.uniform(-1e-2, 1e-2, 3), rng.uniform(-2, 2, 3))
    g = Gains()
    kp, kd = g.decentralised(model_params)
    fb = kp * (ref.qa - q) + kd * (ref.qda - qd)
    zero = np.zeros(3)
    out = {n: make_controller(n, model_params, g)(0.0, q, qd, ref) for n in CONTROLLERS}
    np.testing.assert_allclose(out["pd"], fb, rtol=1e-13)
    np.testing.assert_allclose(out["pd_gravity"], fb + inverse_dynamics(model_params, q, zero, zero).gravity,
                               rtol=1e-13)
    np.testing.assert_allclose(out["feedforward"],
                               fb + inverse_dynamics(model_params, ref.qa, ref.qda, ref.qdda).total, rtol=1e-13)
    qdd_cmd = ref.qdda + g.kd * (ref.qda - qd) + g.kp * (ref.qa - q)
    f = inverse_dynamics(model_params, q, qd, qdd_cmd)
    M = mass_matrix(model_params, q)
    np.testing.assert_allclose(out["computed_torque_full"], M @ qdd_cmd + f.coriolis + f.gravity, rtol=1e-12)
    np.testing.assert_allclose(out["computed_torque_no_coriolis"], M @ qdd_cmd + f.gravity, rtol=1e-12)
    np.testing.assert_allclose(out["computed_torque_diagonal_mass"],
                               np.diag(M) * qdd_cmd + f.coriolis + f.gravity, rtol=1e-12)


def test_bad_controller_arguments_are_named(model_params):
    with pytest.raises(icaro.InputError, match="unknown controller 'lqr'"):
        make_controller("lqr", model_params)
    with pytest.raises(icaro.InputError, match="'variant'"):
        ComputedTorque(model_params, Gains(), "no_gravity")
    with pytest.raises(icaro.InputError, match="'omega_n'"):
        Gains(omega_n=-1.0)
    with pytest.raises(icaro.InputError, match="'zeta'"):
        Gains(zeta=True)


def test_the_controller_never_runs_slower_than_its_rate(model_params):
    """T = D / ⌈D rate⌉ <= 1 / rate on every case, so at 1 kHz the plant takes one RK4 step of at
    most 1 ms per period everywhere (the fast circle's D rate = 1047.2 would give T > 1 ms rounded)."""
    config = StudyConfig()
    for case in load_cases([]):
        ref = case_reference(case, model_params, model_params, config)
        T = float(ref.t[1] - ref.t[0])
        assert 1e-3 * (1 - 1 / ref.t.size) < T <= 1e-3 * (1 + 1e-12), case.name
        assert config.substeps(T) == 1, case.name


# -- the sensor and the plant -----------------------------------------------------------------


def test_sensor_quantises_and_its_noise_is_seeded():
    s = Sensor(position_resolution_m=1e-5, position_noise_m=2e-6, velocity_noise_m_s=1e-4, seed=7)
    qa, qda = np.array([0.5123456, 0.55, 0.6]), np.array([0.1, 0.0, -0.2])
    a = [s.read(s.generator("harmonic"), qa, qda) for _ in range(2)]
    np.testing.assert_array_equal(a[0][0], a[1][0])  # same key, same draws
    np.testing.assert_array_equal(a[0][1], a[1][1])
    counts = a[0][0] / 1e-5
    np.testing.assert_allclose(counts, np.round(counts), atol=1e-6)
    assert np.max(np.abs(a[0][0] - qa)) < 1e-5 + 10 * 2e-6
    other = s.read(s.generator("line"), qa, qda)
    assert not np.array_equal(other[1], a[0][1])
    exact = Sensor().read(None, qa, qda)
    np.testing.assert_array_equal(exact[0], qa)
    assert exact[0] is not qa
    with pytest.raises(icaro.InputError, match="position_noise_m"):
        Sensor(position_noise_m=-1.0)
    with pytest.raises(icaro.InputError, match="position_resolution_m"):
        Sensor(position_resolution_m=True)


def test_the_plant_hovers_under_the_engines_own_gravity_forces():
    """The plant's integrator against the engine it integrates: held at the engine's static forces
    (its constrained inverse dynamics at rest), the robot stays put and on its closed loops."""
    from icaro.icaro_robot import pinocchio as engine

    params = icaro.load_params()
    home = params.workspace_center + params.c + np.array([0.05, -0.03, 0.02])
    tau = engine.inverse_dynamics(params, home, np.zeros(3), np.zeros(3))
    p = PinocchioPlant(params)
    p.assemble(home, np.zeros(3))
    p.integrate(tau, 1e-3, 200)
    drift = float(np.max(np.abs(p.qa - home)))
    _, residual = p.observe()
    print(f"\nhover 0.2 s: slider drift {drift:.2e} m, weld residual {residual:.2e}")
    assert drift < 1e-10 and residual < 1e-10


def test_the_plant_never_uses_the_paper_model():
    """On the source (ast) and in a running process: the plant module imports no icaro.paper module,
    nor the controllers built on it."""
    tree = ast.parse(Path(plant_module.__file__).read_text(encoding="utf-8"))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            names.add(("." * node.level) + (node.module or ""))
        elif isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
    assert not any("paper" in n or n.endswith("controllers") for n in names), names
    code = (
        "import sys, numpy as np, icaro\n"
        "from icaro.control.plant import PinocchioPlant, closed_loop\n"
        "class Hold:\n"
        "    name = 'hold'\n"
        "    def __call__(self, t, qa, qda, ref):\n"
        "        return 400.0 * (ref.qa - qa) + np.array([250.0, 250.0, 250.0])\n"
        "p = icaro.load_params()\n"
        "q = np.tile(p.workspace_center + p.c, (3, 1)); z = np.zeros((3, 3))\n"
        "closed_loop(PinocchioPlant(p), Hold(), np.arange(3) * 1e-3, q, z, z, q - p.c)\n"
        "print(','.join(m for m in sys.modules if m.startswith('icaro.paper')))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == ""


def test_a_run_that_leaves_the_workspace_stops_and_says_why(model_params):
    """A user's own controller (any object with ``name`` and the call) pushing every motor at its
    limit lifts the platform out of the workspace cube: the run stops there, with the reason."""

    class FullThrust:
        name = "full_thrust"

        def __call__(self, t, qa, qda, ref):
            return np.full(3, 1000.0)

    ref = reference("line", model_params, 1.0)
    r = run(model_params, FullThrust(), ref)
    assert r.failure is not None and "outside its range" in r.failure, r.failure
    assert 10 < r.t.size < ref.t.size
    assert np.all(r.tau == model_params.max_force) and np.all(r.saturated)


# -- tracking within what the hold and the integrator allow -----------------------------------


@pytest.fixture(scope="module")
def matched_harmonic(model_params):
    """The harmonic case over 1 s, plant parameters = the controller's, exact sensors: computed
    torque at h = T and h = T/2, PD at h = T."""
    ref = reference("harmonic", model_params, 1.0)
    ct = {n: run(model_params, make_controller("computed_torque_full", model_params), ref, substeps=n) for n in (1, 2)}
    pd = run(model_params, make_controller("pd", model_params), ref)
    return ref, ct, pd


def test_computed_torque_tracks_within_the_zero_order_hold_bound(model_params, matched_harmonic):
    r"""The bound. With the plant's parameters in the model, computed torque leaves only the hold:
    over [t_k, t_k + T) the motors keep τ_k = τ_c(t_k) while the law would ask τ_c(t), so

        ë + k_d ė + k_p e = d(t) = M⁻¹ (τ_c(t) − τ_c(t_k)),   |d_i| ≤ T max_t |(M⁻¹ τ̇_c)_i| =: T D_i.

    At ζ = 1 the impulse response of 1 / (s² + 2ω_n s + ω_n²) is t e^{−ω_n t} ≥ 0, of integral
    1 / ω_n², so |e_i| ≤ T D_i / ω_n² from e(0) = ė(0) = 0. D is taken along the reference
    (τ_ref = the paper model's τ on it, by central differences); the feedback's own rate
    M (k_d ë + k_p ė) adds a fraction (2ζ + 1) ω_n T of it to first order. The integrator adds
    its own error, (16/15) |e_h − e_{h/2}| for RK4 (Richardson). Hence

        max_t |e_i| ≤ T D_i (1 + 3 ω_n T) / ω_n² + (16/15) max_t |e_h,i − e_{h/2},i|.

    The error really is the hold's: it is above a quarter of the bound (the mean of the sawtooth
    d is T D / 2; a loop that applied the law continuously would track to round-off).
    """
    ref, ct, _ = matched_harmonic
    g = Gains()
    T = float(ref.t[1] - ref.t[0])
    tau_ref = inverse_dynamics(model_params, ref.qa, ref.qda, ref.qdda).total
    tau_dot = np.gradient(tau_ref, ref.t, axis=0)
    D = np.max(np.abs(np.linalg.solve(mass_matrix(model_params, ref.qa), tau_dot[..., None])[..., 0]), axis=0)
    integrator = 16 / 15 * np.max(np.abs(ct[1].error - ct[2].error), axis=0)
    bound = T * D * (1 + 3 * g.omega_n * T) / g.omega_n**2 + integrator
    e_max = np.max(np.abs(ct[1].error), axis=0)
    print(f"\nCT on the matched plant: max |e| {e_max * 1e6} um, bound {bound * 1e6} um "
          f"(integrator share {integrator * 1e6} um)")
    assert np.all(e_max <= bound)
    assert np.all(e_max >= 0.25 * bound)
    assert np.all(integrator < 1e-3 * bound)


def test_pd_with_the_same_natural_frequency_does_measurably_worse(matched_harmonic):
    _, ct, pd = matched_harmonic
    ratio = rms(pd.error) / rms(ct[1].error)
    print(f"\nRMS error PD / computed torque per slider: {ratio}")
    assert np.all(ratio > 10)


def test_the_error_curves_keep_every_peak():
    """The error figures draw the largest |e| of each stride, the last, shorter stride's too."""
    from icaro.control.figures import MAX_POINTS, _decimate_peaks

    n = 2 * MAX_POINTS + 1  # stride 3, one sample left over
    t, y = np.arange(n, dtype=float), np.zeros(n)
    y[[0, 1001, n - 1]] = [-3.0, 2.0, 5.0]
    tt, yy = _decimate_peaks(t, y)
    assert tt.size <= MAX_POINTS + 1 and {0.0, 1001.0, n - 1.0} <= set(tt) and np.all(np.diff(tt) > 0)
    np.testing.assert_array_equal(yy[np.isin(tt, [0, 1001, n - 1])], [-3.0, 2.0, 5.0])


# -- the command line: saturation, determinism, outputs, bad input ----------------------------


def _params_file(tmp_path: Path, max_force: float) -> Path:
    text, n = re.subn(r"max_force = 420\.0", f"max_force = {max_force}", REFERENCE.read_text())
    assert n == 1
    path = tmp_path / f"max_force_{max_force:g}.toml"
    path.write_text(text)
    return path


def _cli(args: list[str], capsys) -> tuple[int, str, str]:
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_a_motion_needing_more_than_the_limit_saturates_and_never_exceeds_it(tmp_path, capsys):
    """The fast circle needs about 405 N; with motors of 350 N computed torque asks for more, the
    motors give 350 N, and the summary counts it."""
    limited = _params_file(tmp_path, 350.0)
    out = tmp_path / "sat"
    code, stdout, err = _cli(["control", "fast_circle", "--controllers", "computed_torque_full",
                              "--plant-params", str(limited), "--model-params", str(limited),
                              "--duration-cap", "0.45", "--no-reports", "--step-check", "none", "--jobs", "1",
                              "--out", str(out)], capsys)
    assert code == 0, err
    m = json.loads((out / "summary.json").read_text())["cases"]["fast_circle"]["computed_torque_full"]
    assert max(m["saturation_fraction"]) > 0 and m["saturated_samples"] > 0
    assert max(m["peak_command_n"]) > 350.0
    assert max(m["peak_force_n"]) == 350.0 and m["applied_within_limit"]
    data = np.genfromtxt(out / "runs" / "fast_circle" / "computed_torque_full.csv", delimiter=",", names=True)
    tau = np.column_stack([data[f"tau_{i}_n"] for i in (1, 2, 3)])
    cmd = np.column_stack([data[f"tau_cmd_{i}_n"] for i in (1, 2, 3)])
    assert np.all(np.abs(tau) <= 350.0)
    clipped = np.abs(cmd) > 350.0
    assert clipped.any()
    np.testing.assert_array_equal(np.abs(tau[clipped]), 350.0)
    assert "saturated: fast_circle/CT full" in stdout


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    """The same short study twice, with encoder quantisation and noise: once in this process with
    the reports, once on two worker processes without."""
    base = tmp_path_factory.mktemp("control")
    common = ["control", "line", "harmonic", "paper_fidelity", "--controllers", "pd,computed_torque_full",
              "--duration-cap", "0.15", "--encoder-resolution", "1e-6", "--position-noise", "5e-7",
              "--velocity-noise", "1e-4", "--seed", "11", "--step-check", "all"]
    codes = [main(common + ["--jobs", "1", "--out", str(base / "a")]),
             main(common + ["--jobs", "2", "--no-reports", "--out", str(base / "b")])]
    return codes, base / "a", base / "b"


def test_the_closed_loop_is_deterministic(two_runs):
    codes, a, b = two_runs
    assert codes == [0, 0]
    files = sorted(p.relative_to(a) for p in (a / "runs").rglob("*.csv"))
    assert len(files) == 6
    for rel in files:
        assert (a / rel).read_bytes() == (b / rel).read_bytes(), rel
    assert (a / "rms_error.csv").read_bytes() == (b / "rms_error.csv").read_bytes()
    header = (a / files[0]).read_text().splitlines()[0]
    assert header == ",".join(CSV_COLUMNS)
    data = np.genfromtxt(a / "runs" / "line" / "pd.csv", delimiter=",", names=True)
    # The noise is on: what the controller read is not the plant's state, and it sits on the counts.
    assert np.any(data["qa_meas_1_m"] != data["qa_1_m"])
    np.testing.assert_allclose(data["qa_meas_1_m"] / 1e-6, np.round(data["qa_meas_1_m"] / 1e-6), atol=1e-5)


def test_a_case_reported_under_another_cases_runs_is_what_running_it_alone_gives(two_runs, tmp_path, capsys):
    """paper_fidelity, run once with harmonic (the same motion and sets), noise on: alone, it writes
    the same bytes (the noise is the motion's, not the case name's)."""
    _, a, _ = two_runs
    alone = tmp_path / "alone"
    code, _, err = _cli(["control", "paper_fidelity", "--controllers", "pd,computed_torque_full", "--duration-cap",
                         "0.15", "--encoder-resolution", "1e-6", "--position-noise", "5e-7", "--velocity-noise", "1e-4",
                         "--seed", "11", "--step-check", "none", "--no-reports", "--jobs", "1", "--out", str(alone)],
                        capsys)
    assert code == 0, err
    for name in ("pd", "computed_torque_full"):
        rel = Path("runs") / "paper_fidelity" / f"{name}.csv"
        assert (alone / rel).read_bytes() == (a / rel).read_bytes(), rel


def test_the_outputs_follow_the_schema(two_runs):
    _, a, _ = two_runs
    s = json.loads((a / "summary.json").read_text())
    assert list(s["cases"]) == ["line", "harmonic", "paper_fidelity"]
    for runs in s["cases"].values():
        assert list(runs) == ["pd", "computed_torque_full"]
        for m in runs.values():
            for key in ("rms_error_m", "max_error_m", "peak_force_n", "saturation_fraction"):
                assert len(m[key]) == 3 and all(isinstance(x, float) for x in m[key]), key
            assert m["completed"] and m["closure_residual_max"] < 1e-9
            assert m["step_halving"]["rms_relative_change"] < 0.01
            assert m["step_halving"]["plant_step_s"] == pytest.approx(m["plant_step_s"] / 2)
    # paper_fidelity has the harmonic motion and, under the default sets, the same parameters.
    assert s["case_info"]["paper_fidelity"]["same_runs_as"] == "harmonic"
    assert s["cases"]["paper_fidelity"] == s["cases"]["harmonic"]
    # The crosses the model neglects only translate: the engine holds them at home with their weight
    # along each axis, 3 m_cross |g| / sqrt 3 per motor (gravity along -(1, 1, 1)).
    cross = icaro.load_params().body("cross").mass
    np.testing.assert_allclose(s["gravity_gap_at_home"]["force_n"], 3 * cross * 9.81 / np.sqrt(3), rtol=1e-9)
    assert s["plant_step_s"] == pytest.approx(1e-3, rel=1e-3)
    assert s["step_halving_max_relative_change"] < 0.01
    assert s["controller_cost_us"]["computed_torque_full"] > 0
    assert s["timing_s"]["total"] >= s["timing_s"]["simulations"] > 0
    assert [c["numerator"] for c in s["claims"]] == ["computed_torque_full", "computed_torque_no_coriolis",
                                                     "computed_torque_diagonal_mass"]
    page = (a / "report.html").read_text()
    assert "data:image/png;base64," in page and "src='http" not in page and "The paper's claims" in page
    assert (a / "report.pdf").read_bytes().startswith(b"%PDF")
    assert (a / ".icaro-output").is_file()


@pytest.mark.parametrize("args, message", [
    (["no_such_case"], "unknown case 'no_such_case'"),
    (["--controllers", "pd,lqr"], "unknown controller 'lqr'"),
    (["--rate", "0"], "--rate"),
    (["--rate", "fast"], "--rate"),
    (["--jobs", "0"], "--jobs"),
    (["--plant-params", "/no/such/file.toml"], "/no/such/file.toml"),
    (["--model-params", "/no/such/model.toml"], "/no/such/model.toml"),
    (["--duration-cap", "-1"], "--duration-cap"),
    (["--position-noise", "nan"], "--position-noise"),
    (["--step-check", "pd,nope"], "unknown controller 'nope'"),
    (["--rate", "20"], "--rate 20: case"),
    (["--rate", "1e6"], "available; lower --rate"),  # more than the memory holds: refused from the count
])
def test_bad_input_exits_2_with_one_line(args, message, tmp_path, capsys):
    code, out, err = _cli(["control", *args, "--out", str(tmp_path / "out")], capsys)
    assert code == 2
    assert message in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_a_foreign_output_folder_is_refused(tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    code, _, err = _cli(["control", "line", "--duration-cap", "0.01", "--out", str(out)], capsys)
    assert code == 2 and "was not written by icaro" in err
    assert (out / "notes.txt").read_text() == "mine"


def test_sigterm_mid_study_leaves_no_outputs_and_no_workers(tmp_path):
    """Terminated while its workers run: exit 143, no output folder, no temporary, no worker left
    writing into it (the pool is terminated before the temporary folder is removed)."""
    import os
    import signal
    import time

    icaro_bin = Path(sys.executable).with_name("icaro")
    proc = subprocess.Popen([str(icaro_bin), "control", "--duration-cap", "1.0", "--jobs", "2", "--out", "out"],
                            cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    line = proc.stderr.readline()  # the first run is done: the others are in the workers
    assert line.startswith("[1/"), line
    proc.send_signal(signal.SIGTERM)
    rest = proc.stderr.read()
    assert proc.wait(timeout=60) == 143
    assert "terminated" in rest and "Traceback" not in rest
    time.sleep(0.5)  # a stray worker would write its CSV within a run's time
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("engine", ["mujoco", "drake"])
def test_a_plant_in_another_engine_follows_the_pinocchio_plant(engine):
    """--plant-engine: the same robot in MuJoCo or Drake through the engine interface (its tree and the
    shared closed-chain algebra) moves as Pinocchio's own constrained dynamics does, under the same held
    forces; both are exact, so they agree to the integrators' round-off."""
    from icaro import multibody
    from icaro.control.plant import EnginePlant, PinocchioPlant, make_plant

    if not multibody.is_available(engine):
        pytest.skip(f"{engine} is not installed")
    params = icaro.load_params()
    qa0, qd0 = params.workspace_center + params.c, np.array([0.1, -0.1, 0.05])
    tau = icaro.paper.inverse_dynamics(params, qa0, qd0, np.zeros(3)).total + np.array([5.0, -3.0, 2.0])
    a, b = PinocchioPlant(params), make_plant(params, engine)
    assert isinstance(b, EnginePlant)
    a.assemble(qa0, qd0)
    b.assemble(qa0, qd0)
    for _ in range(100):  # 0.1 s at 1 ms
        a.integrate(tau, 1e-3, 1)
        b.integrate(tau, 1e-3, 1)
    moved = np.max(np.abs(a.qa - qa0))
    assert moved > 1e-3  # the forces do move the robot
    assert np.max(np.abs(a.qa - b.qa)) < 1e-9 * max(1.0, moved) and np.max(np.abs(a.qda - b.qda)) < 1e-8
    assert b.observe()[1] < 1e-11 and b.limit_violation() is None
    np.testing.assert_allclose(b.observe()[0], a.observe()[0], atol=1e-9)
