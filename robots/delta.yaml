# Loop closures of the URDF beside this file (Gepetto convention), written by robots/make_robots.py.
closed_loop:
  - ["platform/seat.1b", "arm1/wrist.b/cup"]
  - ["arm2/ball.a/tip", "platform/seat.2a"]
  - ["arm2/ball.b/tip", "platform/seat.2b"]
  - ["arm3/ball.a/tip", "platform/seat.3a"]
  - ["arm3/ball.b/tip", "platform/seat.3b"]
type:
  - 6d
  - 3d
  - 3d
  - 3d
  - 3d
name_mot:
  - "arm1/motor"
  - "arm2/motor"
  - "arm3/motor"
