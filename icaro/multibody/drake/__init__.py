"""The Drake engine (needs ``drake``: ``pip install 'icaro[drake]'``): Drake's adapter for any
closed-chain robot.

The two modules of :data:`icaro.multibody.tree.ENGINE_MODULE`:

- :mod:`.tree`: Drake's model of a robot's spanning tree (frame poses, their rotation vectors
  by :mod:`.rotation`, ``CalcJacobianSpatialVelocity``, ``CalcBiasSpatialAcceleration``,
  ``CalcInverseDynamics``, ``CalcMassMatrix``), the :class:`~icaro.multibody.tree.TreeModel` on which
  the shared closed-chain algebra (:mod:`icaro.multibody.closed_chain`) gives the constrained inverse
  dynamics, the mechanism's forward dynamics and the closed joint states; and the engine's facts
  (``tree.FACTS``);
- :mod:`.native`: Drake's own closed-loop paths, which do not share that algebra (the discrete SAP
  plant with weld and ball constraints, ``CalcInverseDynamics`` on the tree);

and what both are built from, :mod:`.plant` (the ``MultibodyPlant`` of a tree and of its closures,
the inertia shared across welds). I.Ca.Ro.'s plants in Drake are its tenant's
(:mod:`icaro.icaro_robot.drake`).
"""
