"""Model-based control of I.Ca.Ro.: controllers built on the paper's model drive the
independent Pinocchio model, standing in for the robot, along the validation motions.

Modules, imports pointing one way (study -> plant, controllers -> interface):

- :mod:`.interface`: :class:`Reference` and the :class:`Controller` protocol (numpy only).
- :mod:`.controllers`: PD, PD + gravity, PD + feedforward, computed torque (full, no Coriolis,
  diagonal mass) on the paper's model :mod:`icaro.paper` (numpy only), and the one gain rule
  :class:`Gains`.
- :mod:`.plant`: the robot stand-in, the Pinocchio model's constrained dynamics integrated by
  RK4, and the digital loop (zero-order hold, sensor, clipping at the motors' limit). It never
  imports the paper's model.
- :mod:`.study`: every case x controller in parallel processes (:func:`~.study.run_study`), with
  the names of the modules it stands on re-exported: :mod:`.config` (the set-up, StudyConfig),
  :mod:`.references` (a case's reference at the controller's instants), :mod:`.metrics` (a run's
  metrics, the paper's claims), :mod:`.summary` (summary.json), :mod:`.outputs` (the CSVs and the
  files of an output folder).
- :mod:`.tables`: every table of the study, built once from summary.json (the report, the
  terminal and the documents' blocks); :mod:`.prose`: the sentences the documents quote from a run.
- :mod:`.figures`, :mod:`.report`: the figures, report.html and report.pdf.

The command line is ``icaro control`` (:mod:`icaro.cli`). Importing this package imports only
:mod:`.interface`: not the paper's model (so the plant runs without it), not Pinocchio, not
matplotlib. Public surface::

    from icaro.control.controllers import CONTROLLERS, Gains, make_controller   # PD, ComputedTorque, ...
    from icaro.control.plant import PinocchioPlant, Sensor, closed_loop         # needs pin
    from icaro.control.study import StudyConfig, run_study, write_outputs
"""

from .interface import Controller, Reference

__all__ = ["Controller", "Reference"]
