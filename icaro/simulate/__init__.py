"""``icaro simulate``: how a closed-chain robot moves under given forces, in every engine.

- :mod:`.forces`: the :class:`~.forces.State` a force function receives, the helpers (motor
  torques, a spring-damper between two frames, a torque on a joint) and the loading of
  ``--forces package.module:function``;
- :mod:`.integrate`: the error-controlled integration of the closed chain's equations through the
  shared algebra (:mod:`icaro.multibody.closed_chain`), with the joint-limit and singularity events;
- :mod:`.native`: each engine's own closed-loop simulation over the same forces;
- :mod:`.run`, :mod:`.outputs`, :mod:`.report`, :mod:`.main`: the command, as :mod:`icaro.check`;
- :mod:`.bench`: the costs ``icaro bench`` prints; :mod:`.measured`: ``docs/simulate.md``'s table.
"""
