"""icaro.multibody.synthetic: robots written from their assembled shape."""

from __future__ import annotations

import numpy as np
import pytest

from icaro.multibody.description import describe
from icaro.multibody.synthetic import Design, five_bar_chain, four_bar_ladder, rotation_about
from icaro.multibody.formats._frames import rpy_from_matrix


def test_rpy_inverts_the_urdf_convention():
    rng = np.random.default_rng(3)
    for _ in range(20):
        R = rotation_about(rng.normal(size=3), rng.uniform(-3, 3))
        r, p, y = rpy_from_matrix(R)
        back = rotation_about((0, 0, 1), y) @ rotation_about((0, 1, 0), p) @ rotation_about((1, 0, 0), r)
        assert np.allclose(back, R, atol=1e-14)


def test_a_closure_not_closed_at_the_design_pose_is_refused():
    d = Design("x", "base")
    a = d.joint("j1", "revolute", "base", "a", (0, 0, 0), (0, 1, 0), half_range=1.0)
    b = d.joint("j2", "fixed", "base", "b", (0.1, 0, 0), frame=np.eye(3))
    with pytest.raises(ValueError, match="not closed"):
        d.close(a, b, "3d")


def test_a_joint_refused_leaves_the_design_as_it_was():
    d = Design("x", "base")
    with pytest.raises(ValueError, match="'f': a fixed joint has no offset"):
        d.joint("f", "fixed", "base", "a", (0, 0, 0), frame=np.eye(3), offset=0.1)
    with pytest.raises(ValueError, match="'r': a revolute joint with a <limit> needs half_range"):
        d.joint("r", "revolute", "base", "a", (0, 0, 0), (0, 1, 0))
    assert list(d.links) == ["base"] and not d.joints
    d.joint("r", "revolute", "base", "a", (0, 0, 0), (0, 1, 0), half_range=1.0)  # the name is still free
    assert list(d.links) == ["base", "a"]


def test_working_configuration_is_the_middle_of_the_limits():
    d = five_bar_chain(2)
    desc = describe(d.urdf(), d.sidecar())
    working = d.working()
    for j in desc.joints:
        assert 0.5 * (j.lower + j.upper) == pytest.approx(working[j.name], abs=1e-15)


@pytest.mark.parametrize("build, joints, rows, loops", [(lambda: five_bar_chain(6), 30, 36, 6),
                                                        (lambda: four_bar_ladder(26), 78, 78, 26)])
def test_big_mechanisms(build, joints, rows, loops):
    d = build()
    desc = describe(d.urdf(), d.sidecar("block"))
    assert desc.nv == joints and desc.constraint_rows == rows and len(desc.closures) == loops
