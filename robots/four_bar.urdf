<?xml version="1.0" encoding="utf-8"?>
<!-- planar four-bar (crank-rocker), written by robots/make_robots.py -->
<robot name="four_bar">
  <link name="ground">
  </link>
  <joint name="crank" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948966 -0.5 0"/>
    <parent link="ground"/>
    <child link="crank"/>
    <axis xyz="0 0 -1.0"/>
    <limit lower="-0.19999999999999996" upper="1.2" effort="100" velocity="10"/>
  </joint>
  <link name="crank">
    <inertial>
      <origin xyz="0.02267980607127887 0.044560368003071775 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.00017632061135311615" ixy="-8.058014158068585e-05" ixz="0" iyy="5.90127219802172e-05" iyz="0" izz="0.00021733333333333338"/>
    </inertial>
  </link>
  <joint name="coupler" type="revolute">
    <origin xyz="0.04535961214255774 0.08912073600614355 0" rpy="-3.141592653589793 0 -0.8"/>
    <parent link="crank"/>
    <child link="coupler"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-2.0" upper="0.3999999999999999" effort="100" velocity="10"/>
  </joint>
  <link name="coupler">
    <inertial>
      <origin xyz="0.1285585366303074 -0.05543196423972287 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.00037461023467992983" ixy="0.0008282147280153269" ixz="0" iyy="0.0019383064319867368" iyz="0" izz="0.0022954166666666665"/>
    </inertial>
  </link>
  <joint name="rocker" type="revolute">
    <origin xyz="0.3 0 0" rpy="-1.5707963267948966 -0.6 0"/>
    <parent link="ground"/>
    <child link="rocker"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.6" upper="1.7999999999999998" effort="100" velocity="10"/>
  </joint>
  <link name="rocker">
    <inertial>
      <origin xyz="0.001238342701586237 -0.09999233224279465 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.001007347800854828" ixy="1.2289608903609778e-05" ixz="0" iyy="1.5152199145172405e-05" iyz="0" izz="0.0010075000000000004"/>
    </inertial>
  </link>
  <joint name="pin" type="continuous">
    <origin xyz="0.0024766854031725294 -0.1999846644855893 0" rpy="0 0 0"/>
    <parent link="rocker"/>
    <child link="pin"/>
    <axis xyz="0 0 1.0"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="pin">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="8.000000000000001e-07" ixy="0" ixz="0" iyy="8.000000000000001e-07" iyz="0" izz="8.000000000000001e-07"/>
    </inertial>
  </link>
  <joint name="coupler_end_fixed" type="fixed">
    <origin xyz="0.2571170732606148 -0.11086392847944575 0" rpy="0 0 0"/>
    <parent link="coupler"/>
    <child link="coupler_end"/>
  </joint>
  <link name="coupler_end">
  </link>
</robot>
