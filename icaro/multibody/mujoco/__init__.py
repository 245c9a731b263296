"""The MuJoCo engine (needs ``mujoco``: ``pip install 'icaro[mujoco]'``): MuJoCo's adapter for any
closed-chain robot.

The two modules of :data:`icaro.multibody.tree.ENGINE_MODULE`:

- :mod:`.tree`: MuJoCo's model of a robot's spanning tree (site poses and ``mj_jacSite``,
  ``mj_jacDot``, ``mj_rne``, ``mj_makeM``), the :class:`~icaro.multibody.tree.TreeModel` on which the
  shared closed-chain algebra (:mod:`icaro.multibody.closed_chain`) gives the constrained inverse
  dynamics, the mechanism's forward dynamics and the closed joint states; and the engine's facts
  (``tree.FACTS``);
- :mod:`.native`: MuJoCo's own closed-loop paths, which do not share that algebra (its RK4 on its
  stiff equality constraints, ``mj_inverse``);

and what both are built from, :mod:`.spec` (the ``MjSpec`` of a tree and its closures, the inertia
MuJoCo needs on massless bodies). I.Ca.Ro.'s model in MuJoCo is its tenant's
(:mod:`icaro.icaro_robot.mujoco`).
"""

from __future__ import annotations

import os

# The engine never renders: without this, ``import mujoco`` loads its GLFW backend, whose import
# starts a child Python process (a library version check) that a Ctrl-C in the first second of a
# run kills with a "Fatal Python error" on the terminal. A user's own MUJOCO_GL is kept.
os.environ.setdefault("MUJOCO_GL", "disable")
