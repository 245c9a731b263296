"""The README's public API section names what the code has: every listed name imports, and every
public name checked here is listed."""

from __future__ import annotations

import importlib
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"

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
    "icaro.multibody": ["engine", "available_engines", "is_available", "ENGINES", "REFERENCE_ENGINE",
                        "EngineError", "JointState", "Simulation", "Engine"],
    "icaro.multibody.urdf": ["urdf_text", "yaml_text", "write_urdf", "ACTUATED_JOINTS", "PASSIVE_JOINTS", "CLOSURES"],
    "icaro.multibody.pinocchio": ["NAME", "inverse_dynamics", "forward_dynamics", "simulate", "joint_state",
                                  "native_inverse_dynamics", "passive_joint_positions", "build_model", "load_model"],
    "icaro.multibody.pinocchio.regressor": ["actuator_regressor", "tree_map"],
    "icaro.multibody.icaro_robot": ["inverse_dynamics", "forward_dynamics", "joint_state", "closed_motion",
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
    "icaro.multibody.mujoco": ("mujoco", ["build_model", "inverse_dynamics", "native_inverse_dynamics"]),
    "icaro.multibody.drake": ("pydrake", ["build_robot", "build_discrete_plant", "inverse_dynamics"]),
    "icaro.multibody.drake.mechanism": ("pydrake", ["load_tree", "DrakeTree", "FACTS"]),
    "icaro.multibody.drake.native": ("pydrake", ["native_forward", "native_inverse_dynamics"]),
    "icaro.codegen": ("casadi", ["load", "CModel", "generate", "build", "Library", "RETURN_CODES", "BuildError"]),
}


def _api_block() -> str:
    text = README.read_text(encoding="utf-8")
    return text[text.index("### The public API"):text.index("## The parameter set")]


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
