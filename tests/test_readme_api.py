"""The API map (docs/api-map.md, "The public API, module by module") names what the code has: every
listed name imports, and every public name checked here is listed; and the Python examples of the
README and of the API map run as written."""

from __future__ import annotations

import contextlib
import importlib
import io
import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
API_MAP = ROOT / "docs" / "api-map.md"

API = {
    "icaro": ["load_params", "Params", "Body", "BODY_NAMES", "IcaroError", "ParamsError", "InputError",
              "ReachError", "ClosureError", "CaseError", "OutputError"],
    "icaro.paper": ["inverse_dynamics", "mass_matrix", "kinetic_energy", "potential_energy",
                    "inverse_dynamics_by_bodies", "Forces", "VARIANTS", "forward_dynamics", "simulate",
                    "PaperSimulation"],
    "icaro.paper.kinematics": ["actuated_from_platform", "platform_position", "joint_positions", "leg_geometry",
                               "body_poses", "joint_origins", "check_reach"],
    "icaro.paper.screws": ["joint_screws", "reciprocal_screws", "jacobians_xq", "constraint_matrix",
                           "body_kinematics", "body_twists", "body_accelerations"],
    "icaro.paper.virtual_work": ["inertial_wrench", "generalized_forces", "mass_matrix", "kinetic_energy"],
    "icaro.paper.forward": ["forward_dynamics", "simulate"],
    "icaro.paper.regressor": ["regressor", "regressor_total", "standard_parameters", "params_from_standard",
                              "STANDARD_NAMES"],
    "icaro.multibody": ["adapter", "available_engines", "is_available", "ENGINES", "REFERENCE_ENGINE",
                        "EngineError", "facts", "display_name"],
    "icaro.icaro_robot": ["engine"],
    "icaro.icaro_robot.protocol": ["Engine", "JointState", "Simulation"],
    "icaro.multibody.description": ["load_description", "describe", "RobotDescription", "JointDescription",
                                    "Closure", "DescriptionError"],
    "icaro.multibody.sidecar": ["read_sidecar", "read_sidecar_file", "CLOSURE_KINDS"],
    "icaro.multibody.mechanism": ["build_mechanism", "load_mechanism", "Mechanism", "tree_model"],
    "icaro.multibody.tree": ["TreeModel", "EngineFacts", "NativeRun"],
    "icaro.multibody.closed_chain": ["analyse", "Structure", "assemble", "close", "close_motion", "ClosedMotion",
                                     "null_basis", "complete_velocity", "complete_acceleration", "inverse_dynamics",
                                     "Inverse", "forward_dynamics", "simulate", "energy_balance"],
    "icaro.icaro_robot.urdf_writer": ["urdf_text", "yaml_text", "closures_from_yaml", "write_urdf", "ACTUATED_JOINTS", "PASSIVE_JOINTS", "CLOSURES"],
    "icaro.icaro_robot.pinocchio": ["NAME", "inverse_dynamics", "forward_dynamics", "simulate", "joint_state",
                                  "native_inverse_dynamics", "passive_joint_positions", "build_model", "load_model"],
    "icaro.multibody.pinocchio.tree": ["load_tree", "FACTS", "joint_torque_regressor"],
    "icaro.multibody.pinocchio.native": ["native_forward", "native_inverse_dynamics"],
    "icaro.multibody.pinocchio.constraints": ["constraint_models", "share_welded_inertia", "ConstraintDynamics"],
    "icaro.icaro_robot.regressor": ["actuator_regressor", "tree_map"],
    "icaro.icaro_robot.closure": ["inverse_dynamics", "forward_dynamics", "joint_state", "closed_motion",
                                    "geometric_guess", "check_workspace", "check_stroke", "tree_and_structure"],
    "icaro.validation": ["load_cases", "load_case", "Case", "eq48_error", "eq51_error", "shares", "motor_limits"],
    "icaro.validation.trajectories": ["harmonic", "line", "circle", "constant_speed_circle"],
    "icaro.validation.engines": ["resolve_engines", "run_engines", "pairwise_agreement"],
    "icaro.validation.forward": ["cross_validate"],
    "icaro.validation.run": ["run_validation", "run_case"],
    "icaro.validation.results": ["CaseResult", "CSV_COLUMNS"],
    "icaro.validation.report": ["write_reports"],
    "icaro.control.controllers": ["PD", "PDGravity", "Feedforward", "ComputedTorque", "Gains", "make_controller",
                                  "CONTROLLERS"],
    "icaro.control.interface": ["Controller", "Reference"],
    "icaro.control.plant": ["PinocchioPlant", "Sensor", "closed_loop"],
    "icaro.control.study": ["StudyConfig", "run_study"],
    "icaro.identification.base": ["base_parameters"],
    "icaro.identification.experiment": ["plant_params", "record", "identify"],
}
OPTIONAL = {
    "icaro.icaro_robot.mujoco": ("mujoco", ["build_model", "inverse_dynamics", "native_inverse_dynamics"]),
    "icaro.icaro_robot.drake": ("pydrake", ["build_robot", "build_discrete_plant", "inverse_dynamics"]),
    "icaro.multibody.mujoco.tree": ("mujoco", ["load_tree", "FACTS"]),
    "icaro.multibody.drake.tree": ("pydrake", ["load_tree", "DrakeTree", "FACTS"]),
    "icaro.multibody.drake.native": ("pydrake", ["native_forward", "native_inverse_dynamics"]),
    "icaro.codegen": ("casadi", ["load", "CModel", "generate", "build", "Library", "RETURN_CODES", "BuildError"]),
}


def _api_block() -> str:
    text = API_MAP.read_text(encoding="utf-8")
    start = text.index("## The public API")
    end = text.find("\n## ", start + 1)
    return text[start:end if end > 0 else len(text)]


@pytest.mark.parametrize("module", sorted(API))
def test_listed_names_exist_and_are_listed(module):
    block = _api_block()
    assert module.rsplit(".", 1)[-1] in block
    m = importlib.import_module(module)
    for name in API[module]:
        assert hasattr(m, name), f"{module}.{name} is in the README but not in the code"
        assert name in block, f"{module}.{name} is not in the README's API section"


@pytest.mark.parametrize("module", sorted(OPTIONAL))
def test_optional_engines_listed(module):
    package, names = OPTIONAL[module]
    pytest.importorskip(package)
    m = importlib.import_module(module)
    block = _api_block()
    assert module in block
    for name in names:
        assert hasattr(m, name) and name in block


def _python_blocks(path: Path) -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", path.read_text(encoding="utf-8"), re.S | re.M)


def _run(code: str) -> tuple[str, dict]:
    """A document's example run from the repository's root (its paths are relative to it): its
    output and its variables."""
    out, here, scope = io.StringIO(), os.getcwd(), {"__name__": "__example__"}
    try:
        os.chdir(ROOT)
        with contextlib.redirect_stdout(out):
            exec(compile(code, "<example>", "exec"), scope)
    finally:
        os.chdir(here)
    return out.getvalue(), scope


def test_the_readme_example_runs():
    """The README's example (the paper's model, numpy only): forces, their parts summing to the total."""
    (code,) = _python_blocks(README)
    f = _run(code)[1]["f"]
    assert f.total.shape == (3,)
    assert abs(f.inertia + f.coriolis + f.gravity - f.total).max() <= 1e-12 * abs(f.total).max()


def test_the_api_map_examples_run():
    """The API map's examples: any robot in the three engines (they agree to round-off, 1e-9 of the
    largest force, the gate of icaro check), and I.Ca.Ro.'s model beside Pinocchio's."""
    pytest.importorskip("mujoco")
    pytest.importorskip("pydrake")
    pytest.importorskip("pinocchio")
    robot, icaro_model = _python_blocks(API_MAP)[:2]
    lines = [line.split() for line in _run(robot)[0].splitlines()]
    assert [w[0] for w in lines] == ["pinocchio", "mujoco", "drake"]
    peaks = [float(w[1]) for w in lines]
    assert min(peaks) > 0 and max(peaks) - min(peaks) <= 1e-9 * max(peaks)
    x = _run(icaro_model)[1]
    total = x["f"].total
    assert abs(x["tau_ref"] - total).max() <= 1e-9 * abs(total).max()
    assert abs(x["qdda_back"] - x["qdda"]).max() <= 1e-9 * abs(x["qdda"]).max()
