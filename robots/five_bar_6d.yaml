# Loop closures of the URDF beside this file (Gepetto convention), written by robots/make_robots.py.
closed_loop:
  - ["effector", "tip2"]
type:
  - 6d
name_mot:
  - "m1"
  - "m2"
