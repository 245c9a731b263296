"""The parser of every command of the command line (no other module of icaro parses arguments): each
command's options, their types (:mod:`.arguments`), defaults and help. The command a line names is
``args.command``; :func:`icaro.cli.main` runs its handler."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..multibody.registry import ENGINES as ENGINE_NAMES
from ..errors import IcaroError
from ..multibody.registry import REFERENCE_ENGINE
from .arguments import _fraction, _initial, _int_at_least, _joint_values, _names, _number, _path, _payload, _perturbation, _step_check, _vector3, _Parser

_ENGINE_LIST = ", ".join(ENGINE_NAMES)  # the help strings' list of engines (the registry's)


def _cases_dir_help() -> str:
    from ..validation.cases import default_cases_dir

    try:
        return f"folder of case files (default: {default_cases_dir()})"
    except IcaroError:
        return "folder of case files (default: the bundled cases)"


# -- parsers ----------------------------------------------------------------------------------


def _add_out_folder(p: argparse.ArgumentParser, default: Path | None) -> None:
    """``--out DIR``, an output folder written through icaro._output (required when ``default`` is None)."""
    what = "output folder, new, empty or written by icaro before"
    if default is None:
        p.add_argument("--out", type=_path, required=True, metavar="DIR", help=what)
    else:
        p.add_argument("--out", type=_path, default=default, metavar="DIR", help=f"{what} (default: {default})")


def _add_cases_dir(p: argparse.ArgumentParser) -> None:
    """``--cases-dir DIR``, the folder of validation case files."""
    p.add_argument("--cases-dir", type=_path, default=None, metavar="DIR", help=_cases_dir_help())


def _add_input_file(p: argparse.ArgumentParser, flag: str, help: str, metavar: str = "FILE") -> None:
    """An optional input file ``flag`` (default None: the bundled one, or none)."""
    p.add_argument(flag, type=_path, default=None, metavar=metavar, help=help)


def _add_robot(p: argparse.ArgumentParser, what: str, gravity_default: str) -> None:
    """``ROBOT.urdf`` (help ``what``), ``--closures`` and ``--gravity`` (its help's default ``gravity_default``)."""
    p.add_argument("robot", type=_path, metavar="ROBOT.urdf", help=what)
    _add_input_file(p, "--closures",
                    "the loop-closure sidecar (default: ROBOT.yaml beside the URDF; none: a tree robot)")
    p.add_argument("--gravity", type=_vector3, default=(0.0, 0.0, -9.81), metavar="GX,GY,GZ",
                   help=f"gravity in the URDF's root frame, m/s^2 (default {gravity_default})")


def _add_validate(sub: argparse._SubParsersAction) -> None:
    from ..validation.main import ValidateOptions
    from ..validation.results import DEFAULT_GATE
    from ..validation.trajectories import MIN_SAMPLES

    p = sub.add_parser("validate", help="run the validation cases and write the reports",
                       description="Run the validation cases (every bundled case by default): the paper's model "
                                   "and the multibody engines on the same motions, compared by eq. 48, and each "
                                   "model's forces driving the other's forward dynamics. One progress line per case "
                                   "on stderr, the summary table on stdout. Exit 0 when every gated case is under "
                                   "the gate (and Pinocchio's forward dynamics follows the paper model's), 1 when "
                                   "one is not, 2 on bad input.")
    p.add_argument("cases", nargs="*", metavar="CASE", help="case names (default: every case)")
    _add_input_file(p, "--params", "parameter file of both models (default: the bundled reference set)")
    _add_input_file(p, "--multibody-params", "parameter file of the multibody model only (default: --params)")
    _add_out_folder(p, ValidateOptions.out)
    p.add_argument("--gate", type=_fraction, default=DEFAULT_GATE,
                   help=f"bound on max eq. 48 error (default {DEFAULT_GATE:g} = {100 * DEFAULT_GATE:g} %%)")
    _add_cases_dir(p)
    p.add_argument("--samples", type=_int_at_least(MIN_SAMPLES), default=None, metavar="N",
                   help="resample every case at N instants (faster; default: each case's dt)")
    p.add_argument("--no-reports", action="store_true", help="write CSV and summary.json only")
    p.add_argument("--engines", default=None, metavar="LIST",
                   help=f"comma-separated multibody engines to compare, of {_ENGINE_LIST} (default: every "
                        f"installed one); {REFERENCE_ENGINE}, the reference of the gate, always runs")
    p.add_argument("--no-forward", action="store_true",
                   help="skip the forward-dynamics cross-validation (and its gate on the exact pair)")


def _add_cases(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("cases", help="list the validation cases, one line each",
                       description="List the validation cases, one line each: name, motion kind, gated or not, "
                                   "title. A case is a TOML file of the cases folder.")
    _add_cases_dir(p)


def _add_urdf(sub: argparse._SubParsersAction) -> None:
    from ..icaro_robot.urdf_writer import DEFAULT_URDF

    p = sub.add_parser("urdf", help="write the URDF (and its .yaml sidecar of loop closures) of a parameter set",
                       description="Write the URDF of I.Ca.Ro.'s spanning tree and, beside it with the same stem, "
                                   "the .yaml sidecar listing the loop closures and the actuated joints. An existing "
                                   "file is replaced only if icaro wrote it.")
    _add_input_file(p, "--params", "parameter set (TOML); default: the bundled reference set")
    p.add_argument("--out", type=_path, default=DEFAULT_URDF, metavar="FILE.urdf",
                   help=f"URDF to write (default: {DEFAULT_URDF}); the sidecar goes to the same stem .yaml")


def _add_bench(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench", help="time the paper's model against the multibody engines",
                       description="Time the paper's model (batch and single sample) against each multibody "
                                   "engine's constrained inverse dynamics on the harmonic trajectory, in one run.")
    p.add_argument("--samples", type=_int_at_least(2), default=100_000, metavar="N", help="batch size (default 100000)")
    p.add_argument("--engine-samples", "--pinocchio-samples", type=_int_at_least(2), default=500, metavar="N",
                   dest="engine_samples", help="samples of the harmonic case given to each engine (default 500; "
                                               "--pinocchio-samples is its old name)")
    p.add_argument("--engines", default=None, metavar="LIST",
                   help=f"comma-separated engines to time, of {_ENGINE_LIST} (default: every installed one; "
                        f"{REFERENCE_ENGINE}, the reference, always runs)")
    p.add_argument("--repeats", type=_int_at_least(2), default=7, metavar="N",
                   help="repetitions of each measurement (default 7)")
    p.add_argument("--big-samples", type=_int_at_least(2), default=1_000_000, metavar="N",
                   help="size of the large batch timed for seconds_1e6 and peak_mib_1e6 (default 1000000)")
    _add_input_file(p, "--params", "parameter file (default: the reference set)")
    p.add_argument("--json", type=_path, default=None, metavar="FILE",
                   help="write the figures to this JSON file (replaced only if icaro bench wrote it)")
    p.add_argument("--no-validate", action="store_true", help="skip timing `icaro validate`")


def _add_identify(sub: argparse._SubParsersAction) -> None:
    from ..identification.main import IdentifyOptions

    p = sub.add_parser("identify", help="identify the inertial parameters from (simulated) measurements",
                       description="Identify the base inertial parameters of the paper's model from the motor forces "
                                   "the Pinocchio engine gives on a 'true' parameter set along an optimised exciting "
                                   "motion (noisy forces and positions, derivatives estimated by filtering), then "
                                   "cross-check on the circle cases. Writes summary.json, base_parameters.csv, "
                                   "figures, report.html and report.pdf.")
    _add_input_file(p, "--plant-params",
                    "the robot stand-in's true parameter set (default: the reference set changed like a "
                    "real robot: heavier crosses, a 2 kg payload, a few per cent on the links)")
    _add_input_file(p, "--model-params",
                    "what the identification believes (geometry, gravity, limits; its bodies give the "
                    "'before' model); default: the bundled reference set")
    _add_out_folder(p, IdentifyOptions.out)
    p.add_argument("--periods", type=_int_at_least(1), default=3, metavar="N",
                   help="periods of the exciting motion recorded (default 3, 18 s at 1 kHz)")
    p.add_argument("--seed", type=_int_at_least(0), default=0, metavar="N", help="random seed (default 0)")
    p.add_argument("--trials", type=_int_at_least(1), default=4, metavar="N",
                   help="Monte-Carlo trials: the experiment repeated over N noise draws (default 4; the README's "
                        "figures use 100)")
    p.add_argument("--jobs", type=_int_at_least(1), default=2, metavar="N",
                   help="worker processes for the Monte-Carlo trials (default 2; I.Ca.Ro. only: with --robot "
                        "the trials run in this process)")
    _add_input_file(p, "--robot",
                    "identify this closed chain (or tree robot) instead of I.Ca.Ro.: the regressor through "
                    "its closure, loaded by load_mechanism (sidecar: --closures, default the .yaml beside it); "
                    "writes summary.json and base_parameters.csv", metavar="ROBOT.urdf")
    _add_input_file(p, "--closures", metavar="FILE.yaml",
                    help="the loop-closure sidecar of --robot (default: ROBOT.yaml beside it; none: a tree robot)")
    p.add_argument("--plant-engine", choices=ENGINE_NAMES, default=REFERENCE_ENGINE,
                   help="engine whose constrained inverse dynamics gives the robot stand-in's forces (default "
                        f"{REFERENCE_ENGINE}; any engine through the engine interface)")
    p.add_argument("--no-reports", action="store_true", help="write summary.json and the CSV only")


def _add_control(sub: argparse._SubParsersAction) -> None:
    from ..control.main import ControlOptions

    p = sub.add_parser("control", help="the control study: the paper's model in the controllers, the engine as the robot",
                       description="Closed-loop simulations: controllers built on the paper's model (PD, PD + gravity, "
                                   "PD + feedforward, computed torque in its three variants) drive the Pinocchio "
                                   "model, standing in for the robot, along the validation motions, at a fixed "
                                   "rate with a zero-order hold and the motors' force limit. One progress line per "
                                   "run on stderr; the RMS table and the paper's claims on stdout. Exit 0 when the "
                                   "study ran (a run that leaves the workspace is reported, not an error), 2 on "
                                   "bad input.")
    p.add_argument("cases", nargs="*", metavar="CASE", help="case names (default: every case)")
    p.add_argument("--controllers", type=_names, default=None, metavar="NAME[,NAME...]",
                   help="comma-separated controllers (default: all of pd, pd_gravity, feedforward, "
                        "computed_torque_full, computed_torque_no_coriolis, computed_torque_diagonal_mass)")
    _add_input_file(p, "--plant-params",
                    "parameter file of the robot stand-in (default: the reference set, crosses included)")
    _add_input_file(p, "--model-params",
                    "parameter file the controllers believe (default: the reference set without the U-joint "
                    "crosses, the paper's model as the paper has it)")
    p.add_argument("--rate", type=_number(0, strict=True), default=1000.0, metavar="HZ",
                   help="controller rate (default 1000)")
    _add_out_folder(p, ControlOptions.out)
    p.add_argument("--jobs", type=_int_at_least(1), default=2, metavar="N",
                   help="worker processes for the independent runs (default 2)")
    _add_cases_dir(p)
    p.add_argument("--natural-frequency", type=_number(0, strict=True), default=10.0, metavar="HZ",
                   help="closed-loop natural frequency f_n = omega_n / 2 pi of every controller (default 10)")
    p.add_argument("--damping", type=_number(0, strict=True), default=1.0, metavar="ZETA",
                   help="closed-loop damping of every controller (default 1, critical)")
    p.add_argument("--encoder-resolution", type=_number(0, strict=False), default=0.0, metavar="M",
                   help="quantisation of the measured slider positions, m per count (default 0: exact)")
    p.add_argument("--position-noise", type=_number(0, strict=False), default=0.0, metavar="M",
                   help="standard deviation of the position noise, m (default 0)")
    p.add_argument("--velocity-noise", type=_number(0, strict=False), default=0.0, metavar="M_PER_S",
                   help="standard deviation of the velocity noise, m/s (default 0)")
    p.add_argument("--seed", type=_int_at_least(0), default=0, metavar="N", help="seed of the noise (default 0)")
    p.add_argument("--duration-cap", type=_number(0, strict=True), default=None, metavar="S",
                   help="stop every case at this time, s (default: the whole motion)")
    p.add_argument("--step-check", type=_step_check, default=None, metavar="NAME[,NAME...]|all|none",
                   help="controllers whose runs are repeated at half the plant step, on every case, to show "
                        "the step is fine enough (default: pd,computed_torque_full, the largest and the "
                        "smallest errors; all: every run, about 1.5 times the work)")
    p.add_argument("--plant-engine", choices=ENGINE_NAMES, default=REFERENCE_ENGINE,
                   help=f"engine of the robot stand-in (default {REFERENCE_ENGINE}: its own constrained forward "
                        f"dynamics; {', '.join(ENGINE_NAMES[1:])}: the engine's tree through icaro's closed-chain "
                        "algebra)")
    p.add_argument("--no-reports", action="store_true", help="write CSV and summary.json only")
    p.add_argument("--controller-backend", choices=("numpy", "c"), default="numpy",
                   help="how the model-based controllers evaluate the paper's model: numpy (icaro.paper, default) "
                        "or c, its generated C (icaro.codegen; needs the extra codegen and a C compiler)")


def _add_check(sub: argparse._SubParsersAction) -> None:
    from ..check.main import CheckOptions

    p = sub.add_parser("check", help="any closed-chain robot (URDF + closure sidecar) in every engine, agreement gated",
                       description="Read a robot's tree URDF and its loop-closure sidecar (the .yaml beside it: "
                                   "closed_loop, type 6d/3d, name_mot), assemble it, analyse its structure (rank, "
                                   "redundant rows, mobility, idle coordinates), run a motion of its motors in every "
                                   "engine (constrained inverse dynamics, forward round trip, energy balance, the "
                                   "engines' native paths) and gate the engines' agreement (eq. 48 per coordinate). "
                                   "Writes summary.json, one CSV per engine, report.html and report.pdf. Exit 0 "
                                   "passed, 1 a gate failed, 2 bad input.")
    _add_robot(p, "the URDF of the robot's spanning tree (or an MJCF or SDFormat file with its closures)",
               "0,0,-9.81; a URDF has none; write negative values as --gravity=-5.66,-5.66,-5.66")
    p.add_argument("--structure", action="store_true", help="print the structure table and stop")
    p.add_argument("--engines", default=None, metavar="LIST",
                   help=f"comma-separated engines, of {_ENGINE_LIST} (default: every installed one, those that "
                        f"are not noted; {REFERENCE_ENGINE}, the reference, always runs)")
    p.add_argument("--motion", default="harmonic", metavar="harmonic|random|FILE.csv",
                   help="harmonic motors about home (default), random states near home, or a CSV with columns t, "
                        "q_<c>, qd_<c>, qdd_<c> for every coordinate")
    p.add_argument("--amplitude", type=_number(0, strict=True), default=None, metavar="X",
                   help="motion amplitude, a fraction of each motor's half range of limits (rad or m without "
                        "limits; default: 0.2, halved until the motion closes within the limits and 10 x home's "
                        "condition number, and printed; a typed one is run as typed or refused)")
    p.add_argument("--frequency", type=_number(0, strict=True), default=None, metavar="HZ",
                   help="base frequency of the harmonic motion (default 0.5)")
    p.add_argument("--duration", type=_number(0, strict=True), default=None, metavar="S",
                   help="duration of the harmonic motion (default 2)")
    p.add_argument("--samples", type=_int_at_least(2), default=None, metavar="N",
                   help="samples (default 201; a run estimated above 4 GiB is refused up front)")
    p.add_argument("--home", type=_joint_values, default=None, metavar="JOINT=VALUE[,...]",
                   help="where assembly starts for the joints named (default: the middle of the limits, 0 "
                        "without limits; then q = 0 and seeded starts within the limits)")
    p.add_argument("--idle", type=_names, default=None, metavar="NAMES",
                   help="the idle coordinates (default: chosen by pivoted QR); held still")
    p.add_argument("--motors", type=_names, default=None, metavar="NAMES",
                   help="the actuated joints, overriding the file's (an MJCF's <actuator>, a sidecar's name_mot)")
    p.add_argument("--model", default=None, metavar="package.module:function",
                   help="a model of the robot, f(q_c, qd_c, qdd_c) -> forces, arrays (N, n_c) in the coordinates' "
                        "order: gated against the reference engine (I.Ca.Ro.: icaro.icaro_robot.paper_model:forces)")
    p.add_argument("--gate", type=_number(0, strict=True), default=None, metavar="TOL",
                   help="relative tolerance of the agreement (eq. 48), round trips and model (default 1e-9)")
    p.add_argument("--max-condition", type=_number(1, strict=False), default=None, metavar="K",
                   help="condition number of the closure past which a sample counts as near a singularity and is "
                        "refused (default 1e8)")
    p.add_argument("--native-duration", type=_number(0, strict=False), default=None, metavar="S",
                   help="span of the engines' native forward paths from the start (default 0.5; 0 skips them)")
    p.add_argument("--perturb-engine", type=_perturbation, default=None, metavar="ENGINE:LINK:FACTOR",
                   help="test aid: ENGINE models LINK with its mass and inertia times FACTOR (the gate must fail)")
    _add_out_folder(p, CheckOptions.out)
    p.add_argument("--no-reports", action="store_true", help="write summary.json and the CSVs only")


def _add_simulate(sub: argparse._SubParsersAction) -> None:
    from ..simulate.main import SimulateOptions

    p = sub.add_parser("simulate", help="how a closed-chain robot moves under given forces, in every engine",
                       description="Read a robot's tree URDF and its loop-closure sidecar, assemble its initial "
                                   "state and integrate its motion under gravity and the given forces with an "
                                   "error-controlled integrator (SciPy's DOP853, or Radau with --stiff), the loops "
                                   "closed by the shared algebra at every step, in every engine; then each engine's "
                                   "native simulation over the same forces. Reports per engine the largest link "
                                   "deviation from the reference (m), the closure drift, the energy balance, the "
                                   "steps and us per step. Writes summary.json, one CSV per engine, report.html "
                                   "and report.pdf. Exit 0 passed, 1 a gate failed, 2 bad input.")
    _add_robot(p, "the URDF of the robot's spanning tree", "0,0,-9.81")
    p.add_argument("--forces", default=None, metavar="package.module:function",
                   help="a force function f(state) -> generalised forces (nv,) on the tree's joints (see "
                        "docs/simulate.md; helpers in icaro.simulate.forces); default: none, passive motion")
    p.add_argument("--duration", type=_number(0, strict=True), default=None, metavar="S",
                   help="simulated time (default 1)")
    p.add_argument("--samples", type=_int_at_least(2), default=None, metavar="N",
                   help="output samples, evenly from 0 to the duration (default one per ms)")
    p.add_argument("--rtol", type=_number(0, strict=True), default=None, metavar="R",
                   help="the integrator's relative tolerance (default 1e-9)")
    p.add_argument("--atol", type=_number(0, strict=True), default=None, metavar="A",
                   help="the integrator's absolute tolerance (default 1e-11)")
    p.add_argument("--stiff", action="store_true", help="an implicit integrator (Radau) for stiff springs")
    p.add_argument("--initial", type=_initial, default=None, metavar="JOINT=VALUE,...|FILE.csv",
                   help="the initial state: positions JOINT=VALUE or q_JOINT=VALUE (those of coordinates held, the "
                        "others a start for assembly), velocities v_JOINT=VALUE (made consistent with the "
                        "closures); or a CSV whose first row has columns q_<joint>, v_<joint> (default: home, at "
                        "rest)")
    p.add_argument("--engines", default=None, metavar="LIST",
                   help=f"comma-separated engines, of {_ENGINE_LIST} (default: every installed one; "
                        f"{REFERENCE_ENGINE}, the reference, always runs)")
    p.add_argument("--gate", type=_number(0, strict=True), default=None, metavar="M",
                   help="largest link deviation (m) of an engine from the reference (default 1e-6)")
    p.add_argument("--max-condition", type=_number(1, strict=False), default=None, metavar="K",
                   help="the closure's condition number at which the run stops, a singular passage (default 1e8)")
    p.add_argument("--max-steps", type=_int_at_least(1), default=None, metavar="N",
                   help="accepted steps after which a run stops, its step size collapsed (default 20000)")
    p.add_argument("--no-limits", action="store_true", help="do not stop when a joint leaves its limits")
    p.add_argument("--no-native", action="store_true", help="skip the engines' native simulations")
    p.add_argument("--perturb-engine", type=_perturbation, default=None, metavar="ENGINE:LINK:FACTOR",
                   help="test aid: ENGINE models LINK with its mass and inertia times FACTOR (the gate must fail)")
    _add_out_folder(p, SimulateOptions.out)
    p.add_argument("--no-reports", action="store_true", help="write summary.json and the CSVs only")


def _add_codegen(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("codegen", help="write the paper's model of a parameter set as a C99 library",
                       description="Generate the paper's model of a parameter set as a self-contained C99 library "
                                   "(a header and a source, libm only), traced from the model's own code: inverse "
                                   "dynamics and its parts in the three variants, mass matrix, V + G, G, forward "
                                   "dynamics, the identification regressor; one sample per call and batch entry "
                                   "points; states out of reach reported by return codes. Needs the extra codegen.")
    _add_input_file(p, "--params", "parameter set (TOML); default: the bundled reference set")
    _add_out_folder(p, None)
    p.add_argument("--prefix", default="icaro", metavar="NAME",
                   help="C prefix of every public name (default icaro: icaro_inverse_dynamics, ICARO_OK, ...)")
    p.add_argument("--build", action="store_true",
                   help="also compile the shared library lib<prefix>_model.so with the C compiler ($CC, else cc)")


def _add_convert(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("convert", help="write a robot (closures included) in another format: MJCF or URDF + sidecar",
                       description="Read a robot file (URDF + closure sidecar, MJCF or SDFormat), write the same robot "
                                   "as an MJCF (closures as connect/weld equalities between sites, motors as "
                                   "actuators) or a URDF with its closure sidecar beside it, read it back and check "
                                   "that it gives the same tree forces and closure residuals (1e-12 relative) before "
                                   "anything is written. No geometry is written. Exit 0 written, 1 the check failed, "
                                   "2 bad input.")
    p.add_argument("robot", type=_path, metavar="ROBOT", help="the robot file: .urdf, MJCF .xml or .sdf")
    p.add_argument("--to", required=True, choices=("mjcf", "urdf"), help="the format to write")
    p.add_argument("out", type=_path, metavar="OUT",
                   help="the file to write: OUT.xml (mjcf) or OUT.urdf and OUT.yaml beside it (urdf); new or "
                        "written by icaro convert before")
    _add_input_file(p, "--closures", "the loop-closure sidecar of ROBOT (default: ROBOT.yaml beside it, if any)")
    p.add_argument("--motors", type=_names, default=None, metavar="NAMES",
                   help="the actuated joints, overriding the file's")
    p.add_argument("--gravity", type=_vector3, default=(0.0, 0.0, -9.81), metavar="GX,GY,GZ",
                   help="gravity in the root frame, m/s^2 (default 0,0,-9.81; written into an MJCF's <option>)")


def _add_workspace(sub: argparse._SubParsersAction) -> None:
    from ..workspace.main import WorkspaceOptions

    p = sub.add_parser("workspace", help="where a closed-chain robot assembles, its singular loci and motor forces, "
                                         "on Dask",
                       description="Sample a closed-chain robot's motors over their ranges (a grid or a Sobol "
                                   "sequence), close every sample by continuation from home (flagging samples on "
                                   "another assembly branch), and compute the closure's condition number, the "
                                   "parallel and serial singularity measures, the motor forces against gravity (and "
                                   "a payload) and their bounds over bounded velocities and accelerations, and the "
                                   "largest constraint force. Chunks run as Dask tasks (a local cluster by default, or "
                                   "--scheduler); the dataset is partitioned Parquet, resumed after a kill. A random "
                                   "1% of the samples (at least 100) is cross-checked by every other engine (gated at "
                                   "1e-9). Writes dataset/, summary.json, report.html and report.pdf. Exit 0 passed, "
                                   "1 the cross-check failed, 2 bad input.")
    _add_robot(p, "the URDF of the robot's spanning tree",
               "0,0,-9.81; write negative values as --gravity=-5.66,-5.66,-5.66")
    p.add_argument("--points", type=_int_at_least(1), default=None, metavar="N",
                   help="N samples of a scrambled Sobol sequence over the motors' ranges")
    p.add_argument("--grid", type=_int_at_least(2), default=None, metavar="K",
                   help="K grid points per motor (default 21 when --points is not given)")
    p.add_argument("--ranges", default=None, metavar="JOINT=LO:HI,...",
                   help="the motors' ranges (rad or m; default: the URDF limits, or what a probe finds assembled)")
    p.add_argument("--velocity", type=_number(0, strict=False), default=0.0, metavar="V",
                   help="bound every motor rate by V (rad/s or m/s) in the force bounds (default 0)")
    p.add_argument("--acceleration", type=_number(0, strict=False), default=0.0, metavar="A",
                   help="bound every motor acceleration by A (rad/s^2 or m/s^2) in the force bounds (default 0)")
    p.add_argument("--payload", type=_payload, default=None, metavar="LINK:MASS",
                   help="a point mass (kg) at the origin of LINK")
    p.add_argument("--end", default=None, metavar="LINK",
                   help="the end frame: the point cloud and the serial measure (default: the first closure's frame)")
    p.add_argument("--map", default=None, metavar="MOTOR,MOTOR",
                   help="the two motors of the report's maps, the others at home (default: the first two)")
    p.add_argument("--engines", default=None, metavar="LIST",
                   help=f"comma-separated engines, of {_ENGINE_LIST} (default: every installed one; "
                        f"{REFERENCE_ENGINE}, the reference, computes every sample, the others cross-check)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="a Dask scheduler (tcp://HOST:8786) whose workers run the chunks (default: a local cluster)")
    p.add_argument("--workers", type=_int_at_least(0), default=None, metavar="N",
                   help="local cluster: N worker processes of one thread (default: the cores; 0: in this process)")
    p.add_argument("--chunk", type=_int_at_least(1), default=None, metavar="N", help="samples per task (default 500)")
    p.add_argument("--home", type=_joint_values, default=None, metavar="JOINT=VALUE[,...]",
                   help="where assembly starts for the joints named")
    p.add_argument("--idle", type=_names, default=None, metavar="NAMES", help="the idle coordinates; held at home")
    _add_out_folder(p, WorkspaceOptions.out)
    p.add_argument("--no-reports", action="store_true", help="write the dataset and summary.json only")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def build_parser() -> argparse.ArgumentParser:
    """The parser of every command."""
    from .. import __version__

    parser = _Parser(prog="icaro", description="Dynamics of any closed-chain robot in three engines, cross-checked "
                                               "(icaro check); the I.Ca.Ro. parallel robot's paper model, its "
                                               "validation and the studies built on it as the worked example.",
                     epilog="Run 'icaro COMMAND --help' for a command's options.")
    parser.add_argument("--version", action="version", version=f"icaro {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser, title="commands")
    sub.required = False  # a bare `icaro` prints the usage and the commands (main)
    for add in (_add_validate, _add_cases, _add_urdf, _add_bench, _add_identify, _add_control, _add_check,
                _add_codegen, _add_convert, _add_simulate, _add_workspace):
        add(sub)
    return parser
