<?xml version="1.0" encoding="utf-8"?>
<!-- humanoid-style leg with knee and ankle linkages, written by robots/make_robots.py -->
<robot name="leg">
  <link name="pelvis">
  </link>
  <joint name="pelvis/imu" type="fixed">
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
    <parent link="pelvis"/>
    <child link="imu"/>
  </joint>
  <link name="imu">
  </link>
  <joint name="hip" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 -0.4 0"/>
    <parent link="pelvis"/>
    <child link="thigh"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.29999999999999993" upper="1.1" effort="100" velocity="10"/>
  </joint>
  <link name="thigh">
    <inertial>
      <origin xyz="0.01 0.175 0" rpy="0 0 0"/>
      <mass value="3.2"/>
      <inertia ixx="0.03467317602386764" ixy="-0.0017527529156495794" ixz="0" iyy="0.004100157309465693" iyz="0" izz="0.03477333333333333"/>
    </inertial>
  </link>
  <joint name="knee" type="continuous">
    <origin xyz="0.02 0.35 0" rpy="0 0 0"/>
    <parent link="thigh"/>
    <child link="shank"/>
    <axis xyz="0 0 1.0"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="shank">
    <inertial>
      <origin xyz="-0.015 0.17499999999999993 0" rpy="0 0 0"/>
      <mass value="2.1"/>
      <inertia ixx="0.022283626418152347" ixy="0.0017660251215559158" ixz="0" iyy="0.0018313735818476472" iyz="0" izz="0.022434999999999997"/>
    </inertial>
  </link>
  <joint name="ankle" type="revolute">
    <origin xyz="-0.03 0.35 0" rpy="0 0 0.3"/>
    <parent link="shank"/>
    <child link="foot"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.1" upper="0.5" effort="100" velocity="10"/>
  </joint>
  <link name="foot">
    <inertial>
      <origin xyz="0.04 0.040000000000000036 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="foot/sole" type="fixed">
    <origin xyz="0.05 0.06000000000000005 0" rpy="1.5707963267948966 0 0"/>
    <parent link="foot"/>
    <child link="sole"/>
  </joint>
  <link name="sole">
  </link>
  <joint name="knee/actuator" type="prismatic">
    <origin xyz="0.06828850628384461 0.0700488599672807 0.03" rpy="-1.5707963267948966 0 -0.05708078240626461"/>
    <parent link="thigh"/>
    <child link="knee/slider"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.020000000000000004" upper="0.08" effort="100" velocity="10"/>
  </joint>
  <link name="knee/slider">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="9.999999999999999e-05" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="9.999999999999999e-05"/>
    </inertial>
  </link>
  <joint name="knee/ball/r1" type="revolute">
    <origin xyz="0 0 0" rpy="1.3958726102512318 0.7347815722437325 -0.1253755115357199"/>
    <parent link="knee/slider"/>
    <child link="knee/ball/cross1"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.19999999999999996" upper="1.8" effort="100" velocity="10"/>
  </joint>
  <link name="knee/ball/cross1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.28e-08" ixy="0" ixz="0" iyy="1.2800000000000002e-08" iyz="0" izz="1.2800000000000002e-08"/>
    </inertial>
  </link>
  <joint name="knee/ball/r2" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0.4297025371559121 -1.5707963267948966"/>
    <parent link="knee/ball/cross1"/>
    <child link="knee/ball/cross2"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.3" upper="0.7" effort="100" velocity="10"/>
  </joint>
  <link name="knee/ball/cross2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.28e-08" ixy="0" ixz="0" iyy="1.28e-08" iyz="0" izz="1.28e-08"/>
    </inertial>
  </link>
  <joint name="knee/ball/r3" type="continuous">
    <origin xyz="0 0 0" rpy="0 -1.5707963267948966 -0.12970253715591212"/>
    <parent link="knee/ball/cross2"/>
    <child link="knee/rod"/>
    <axis xyz="0 0 1.0"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="knee/rod">
    <inertial>
      <origin xyz="0 0 0.115974135047432" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.00022461666666666658" ixy="0" ixz="0" iyy="0.0002246166666666666" iyz="0" izz="8.999999999999606e-07"/>
    </inertial>
  </link>
  <joint name="knee/rod_tip_fixed" type="fixed">
    <origin xyz="0 0 0.23194827009486402" rpy="-3.011890116433881 0 0"/>
    <parent link="knee/rod"/>
    <child link="knee/rod_tip"/>
  </joint>
  <link name="knee/rod_tip">
  </link>
  <joint name="shank/lever_fixed" type="fixed">
    <origin xyz="0.05 -0.020000000000000018 0" rpy="1.5707963267948966 0 0"/>
    <parent link="shank"/>
    <child link="shank/lever"/>
  </joint>
  <link name="shank/lever">
  </link>
  <joint name="ankle/motor" type="revolute">
    <origin xyz="-0.05 0.06 0" rpy="0 0 -1.2"/>
    <parent link="shank"/>
    <child link="ankle/crank"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="0.6" upper="1.7999999999999998" effort="100" velocity="10"/>
  </joint>
  <link name="ankle/crank">
    <inertial>
      <origin xyz="-0.02 0.014999999999999958 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.739999999999998e-05" ixy="1.3199999999999989e-05" ixz="0" iyy="2.5100000000000007e-05" iyz="0" izz="3.499999999999998e-05"/>
    </inertial>
  </link>
  <joint name="ankle/rod_top" type="revolute">
    <origin xyz="-0.04000000000000001 0.02999999999999997 0" rpy="0 0 0.9"/>
    <parent link="ankle/crank"/>
    <child link="ankle/coupler"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.7000000000000002" upper="-0.09999999999999998" effort="100" velocity="10"/>
  </joint>
  <link name="ankle/coupler">
    <inertial>
      <origin xyz="0 0.13 0" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="0.00067708" ixy="0" ixz="0" iyy="2.1599999999999658e-06" iyz="0" izz="0.00067708"/>
    </inertial>
  </link>
  <joint name="foot/pin" type="revolute">
    <origin xyz="-0.06 0 0" rpy="0 0 0"/>
    <parent link="foot"/>
    <child link="foot/pin_link"/>
    <axis xyz="0 0 1.0"/>
  </joint>
  <link name="foot/pin_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="2.56e-07" ixy="0" ixz="0" iyy="2.56e-07" iyz="0" izz="2.56e-07"/>
    </inertial>
  </link>
  <joint name="ankle/coupler_end_fixed" type="fixed">
    <origin xyz="0 0.26 0" rpy="0 0 0"/>
    <parent link="ankle/coupler"/>
    <child link="ankle/coupler_end"/>
  </joint>
  <link name="ankle/coupler_end">
  </link>
</robot>
