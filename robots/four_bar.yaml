# Loop closures of the URDF beside this file (Gepetto convention), written by robots/make_robots.py.
closed_loop: [['coupler_end', 'pin']]
type: ['6d']
name_mot: ['crank']
