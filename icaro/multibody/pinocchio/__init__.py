"""The Pinocchio engine (needs ``pin``): Pinocchio's adapter for any closed-chain robot.

The two modules of :data:`icaro.multibody.tree.ENGINE_MODULE`:

- :mod:`.tree`: Pinocchio's model of a robot's spanning tree (closure rows, drift, ``rnea``,
  ``crba``, the joint-torque regressor), the :class:`~icaro.multibody.tree.TreeModel` on which the
  shared closed-chain algebra (:mod:`icaro.multibody.closed_chain`) gives the constrained inverse
  dynamics, the mechanism's forward dynamics and the closed joint states; and the engine's facts
  (``tree.FACTS``);
- :mod:`.native`: Pinocchio's own closed-loop paths, which do not share that algebra
  (``pin.constraintDynamics`` with one constraint per closure under RK4, ``pin.rnea`` on the tree);

and what they are built from, :mod:`.constraints` (the constraint models, the welded-inertia share,
``pin.constraintDynamics`` with Pinocchio's one set of proximal settings). I.Ca.Ro.'s model in Pinocchio is its tenant's
(:mod:`icaro.icaro_robot.pinocchio`).
"""
