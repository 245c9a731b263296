# Loop closures of urdf/icaro.urdf (Gepetto example-parallel-robots convention): each pair of
# frames coincides when the robot is assembled; 6d = a weld. Generated, do not edit by hand.
closed_loop: [['leg2_D', 'platform_D2'], ['leg3_D', 'platform_D3']]
type: ['6d', '6d']
name_mot: ['leg1_q1', 'leg2_q1', 'leg3_q1']
