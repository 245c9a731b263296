"""The stick figure of any robot along a motion, for the reports' 3D views (:mod:`icaro._viewer`):
the origins of its links (and of its sites, a closure's anchors) where the engine's own kinematics
put them (:meth:`~icaro.multibody.tree.TreeModel.frame_positions`), joined as the description joins
them: each joint's parent and child links, each site to its link, and each closure's two frames (the
loops close where they coincide)."""

from __future__ import annotations

import numpy as np

from .description import RobotDescription
from .tree import TreeModel


def link_origins(tree: TreeModel, description: RobotDescription, q: np.ndarray
                 ) -> tuple[dict[str, np.ndarray], list[tuple[str, str]]]:
    """(link or site name -> world positions (K, 3) m, segments (name, name)) at the joint vectors
    ``q`` (K, nv), in the description's joint order."""
    names = list(description.links) + [s.name for s in description.sites]
    pos = np.array([tree.frame_positions(qk, names) for qk in np.atleast_2d(q)]).reshape(-1, len(names), 3)
    points = {name: pos[:, j] for j, name in enumerate(names)}
    segments = [(j.parent, j.child) for j in description.joints + description.fixed_joints]
    segments += [(s.link, s.name) for s in description.sites]
    segments += [(c.frame_a, c.frame_b) for c in description.closures]
    return points, segments


__all__ = ["link_origins"]
