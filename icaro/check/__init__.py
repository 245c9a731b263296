"""``icaro check``: any closed-chain robot (a tree URDF and its loop-closure sidecar) along a motion
in every engine, their agreement gated, and the reports.

- :mod:`.motions`: the motions of the independent coordinates (harmonic, random, a CSV);
- :mod:`.run`: each engine's constrained inverse dynamics, round trip, energy balance, native paths,
  and the agreement and its gate;
- :mod:`.outputs`: summary.json and one CSV per engine;
- :mod:`.report`: the structure table, report.html and report.pdf;
- :mod:`.tables`, :mod:`.prose`: the documents' tables and sentences over the test robots, from their
  summaries;
- :mod:`.paper`: the paper's model of I.Ca.Ro. as a ``--model`` (the worked example).
"""
