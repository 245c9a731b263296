# Loop closures of the URDF beside this file (Gepetto convention), written by robots/make_robots.py.
closed_loop: [['knee/rod_tip', 'shank/lever'], ['ankle/coupler_end', 'foot/pin_link']]
type: ['3d', '6d']
name_mot: ['hip', 'knee/actuator', 'ankle/motor']
