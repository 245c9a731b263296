"""Identification of any closed chain (icaro.identification.mechanism_study): the regressor through
the closure against the closed inverse dynamics, the rank on mechanisms and on a tree robot against
Pinocchio's plain regressor, and `icaro identify --robot` end to end."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pinocchio")
pytest.importorskip("cvxpy")

from icaro.errors import ClosureError  # noqa: E402
from icaro.cli import main  # noqa: E402
from icaro.identification import mechanism_study as ms  # noqa: E402
from icaro.identification.base import base_parameters  # noqa: E402
from icaro.multibody import closed_chain as cc  # noqa: E402
from icaro.multibody.mechanism import load_mechanism  # noqa: E402

ROBOTS = Path(__file__).resolve().parents[1] / "robots"


@pytest.mark.parametrize("robot", ["four_bar", "five_bar_3d"])
def test_regressor_through_the_closure_is_the_closed_inverse_dynamics(robot):
    m = load_mechanism(ROBOTS / f"{robot}.urdf")
    tree, names, slices = ms._mechanism_parts(m)
    states = ms.random_closed_states(m, tree, 20, seed=1)
    W = ms.motor_regressor(tree, m.structure, states)
    tau = cc.inverse_dynamics(tree, m.structure, states).tau[:, :len(m.structure.motors)]
    assert np.max(np.abs(W @ tree.dynamic_parameters() - tau)) < 1e-12 * np.max(np.abs(tau))
    # Another set of inertias: the plant's tree (rnea) against the same regressor (no closure in it).
    true = ms.true_parameters(tree.dynamic_parameters(), slices, seed=2)
    tau_true = cc.inverse_dynamics(ms._plant_tree(m, true), m.structure, states).tau[:, :len(m.structure.motors)]
    assert np.max(np.abs(W @ true - tau_true)) < 1e-12 * np.max(np.abs(tau_true))
    assert np.max(np.abs(tau_true - tau)) > 1e-4 * np.max(np.abs(tau))  # the plant does differ
    # The closure lowers the rank below the tree's: the loop's rows tie the bodies together.
    base = base_parameters(W.reshape(-1, W.shape[-1]), names)
    from icaro.multibody.pinocchio.tree import joint_torque_regressor

    Y_tree = np.array([joint_torque_regressor(tree, q, v, a)
                       for q, v, a in zip(states.q, states.v, states.a)])
    assert base.rank < base_parameters(Y_tree, names).rank


def test_random_states_one_at_a_time_when_one_does_not_close(monkeypatch):
    """The first n candidates are closed in one call; when one of them does not close, the states
    are the first n that do, one at a time: the same states when every one closes."""
    m = load_mechanism(ROBOTS / "five_bar_3d.urdf")
    tree, _, _ = ms._mechanism_parts(m)
    batch = ms.random_closed_states(m, tree, 20, seed=1)
    assert np.all(batch.residual < 1e-9) and np.all(batch.condition >= 1)  # the closure's own, measured
    real = cc.close_motion

    def refuse_batches(*args, **kwargs):
        if kwargs.get("guesses") is not None:
            raise ClosureError("sample 3: does not close (test)")
        return real(*args, **kwargs)

    monkeypatch.setattr(cc, "close_motion", refuse_batches)
    single = ms.random_closed_states(m, tree, 20, seed=1)
    for name in ("q", "v", "a", "residual", "condition", "jacobian", "dependent_inverse"):
        np.testing.assert_array_equal(getattr(single, name), getattr(batch, name))


def test_a_tree_robot_has_pinocchios_serial_count():
    erd = pytest.importorskip("example_robot_data")
    path = Path(erd.getModelPath("ur_description/urdf/ur5_robot.urdf")) / "ur_description/urdf/ur5_robot.urdf"
    m = load_mechanism(path)
    tree, names, _ = ms._mechanism_parts(m)
    states = ms.random_closed_states(m, tree, 120, seed=3)
    base = base_parameters(ms.motor_regressor(tree, m.structure, states), names)
    plain = ms.plain_tree_rank(path, m.description.gravity, 120, seed=4)
    assert base.rank == plain["rank"] == 36, (base.rank, plain)


def test_identify_robot_cli(tmp_path, capsys):
    out = tmp_path / "fb"
    assert main(["identify", "--robot", str(ROBOTS / "five_bar_3d.urdf"), "--periods", "1", "--trials", "2",
                 "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["rank"] == len(s["base_parameters"]) and s["closure_rows"] == 3 and s["closure_rank"] == 2
    assert set(s["estimators"]) == {"ols", "wls", "pc_wls"}
    assert s["estimators"]["pc_wls"]["all_bodies_realisable"]
    assert s["regressor_check_relative"] < 1e-12
    assert (out / "base_parameters.csv").is_file()
    assert "five_bar" in capsys.readouterr().out
    # Bad input: one line, exit 2, nothing written.
    assert main(["identify", "--robot", str(tmp_path / "missing.urdf"), "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "missing.urdf" in err
    assert main(["identify", "--robot", str(ROBOTS / "four_bar.urdf"), "--plant-params", "p.toml",
                 "--out", str(tmp_path / "y")]) == 2
    assert "--plant-params" in capsys.readouterr().err
    assert not (tmp_path / "x").exists() and not (tmp_path / "y").exists()
