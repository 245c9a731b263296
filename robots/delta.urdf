<?xml version="1.0" encoding="utf-8"?>
<!-- Delta-like robot exported from CAD (meshes not shipped), written by robots/make_robots.py -->
<robot name="delta-robot">
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://delta_description/meshes/base.STL" scale="0.001 0.001 0.001"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://delta_description/meshes/base.STL" scale="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>
  <joint name="arm1/motor" type="revolute">
    <origin xyz="0.2 0 0" rpy="1.5707963267948966 -0.45 0"/>
    <parent link="base_link"/>
    <child link="arm1/upper_arm"/>
    <axis xyz="0 0 -1.0"/>
    <limit lower="-0.35000000000000003" upper="1.25" effort="100" velocity="10"/>
  </joint>
  <link name="arm1/upper_arm">
    <inertial>
      <origin xyz="0.08191520442889916 -0.05735764363510461 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.00041671959384588866" ixy="0.0005389039295559188" ixz="0" iyy="0.0008090095728207783" iyz="0" izz="0.001186354166666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package:///arm1_upper_arm.stl" scale="0.001 0.001 0.001"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package:///arm1_upper_arm.stl" scale="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>
  <joint name="arm1/elbow.a/r1" type="revolute">
    <origin xyz="0.16383040885779837 -0.11471528727020922 -0.040000000000000015" rpy="-3.141592653589793 0 0.3"/>
    <parent link="arm1/upper_arm"/>
    <child link="arm1/elbow.a/cross1"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.7" upper="1.3" effort="100" velocity="10"/>
  </joint>
  <link name="arm1/elbow.a/cross1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.28e-08" ixy="0" ixz="0" iyy="1.28e-08" iyz="0" izz="1.28e-08"/>
    </inertial>
  </link>
  <joint name="arm1/elbow.a/r2" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0.25 -0.7017663245625619"/>
    <parent link="arm1/elbow.a/cross1"/>
    <child link="arm1/elbow.a/cross2"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.25" upper="0.75" effort="100" velocity="10"/>
  </joint>
  <link name="arm1/elbow.a/cross2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.2800000000000002e-08" ixy="0" ixz="0" iyy="1.28e-08" iyz="0" izz="1.28e-08"/>
    </inertial>
  </link>
  <joint name="arm1/elbow.a/r3" type="continuous">
    <origin xyz="0 0 0" rpy="0 -1.5707963267948966 0"/>
    <parent link="arm1/elbow.a/cross2"/>
    <child link="arm1/rod.a"/>
    <axis xyz="0 0 1.0"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="arm1/rod.a">
    <inertial>
      <origin xyz="0 0 0.2054662407379741" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="0.00011259500288798704" ixy="0" ixz="0" iyy="0.00011259500288798704" iyz="0" izz="3.600000000000081e-08"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://delta_description/meshes/carbon rod.STL" scale="0.001 0.001 0.001"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://delta_description/meshes/carbon rod.STL" scale="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>
  <joint name="arm1/elbow.b/r1" type="revolute">
    <origin xyz="0.16383040885779837 -0.11471528727020922 0.03999999999999999" rpy="-3.141592653589793 0 -0.3"/>
    <parent link="arm1/upper_arm"/>
    <child link="arm1/elbow.b/cross1"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.3" upper="0.7" effort="100" velocity="10"/>
  </joint>
  <link name="arm1/elbow.b/cross1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.28e-08" ixy="0" ixz="0" iyy="1.28e-08" iyz="0" izz="1.28e-08"/>
    </inertial>
  </link>
  <joint name="arm1/elbow.b/r2" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0.25 -0.7017663245625619"/>
    <parent link="arm1/elbow.b/cross1"/>
    <child link="arm1/elbow.b/cross2"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.25" upper="0.75" effort="100" velocity="10"/>
  </joint>
  <link name="arm1/elbow.b/cross2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.2800000000000002e-08" ixy="0" ixz="0" iyy="1.28e-08" iyz="0" izz="1.28e-08"/>
    </inertial>
  </link>
  <joint name="arm1/elbow.b/r3" type="continuous">
    <origin xyz="0 0 0" rpy="0 -1.5707963267948966 0"/>
    <parent link="arm1/elbow.b/cross2"/>
    <child link="arm1/rod.b"/>
    <axis xyz="0 0 1.0"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="arm1/rod.b">
    <inertial>
      <origin xyz="0 0 0.2054662407379741" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="0.00011259500288798704" ixy="0" ixz="0" iyy="0.00011259500288798704" iyz="0" izz="3.600000000000081e-08"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://delta_description/meshes/carbon rod.STL" scale="0.001 0.001 0.001"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://delta_description/meshes/carbon rod.STL" scale="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>
  <joint name="arm2/motor" type="revolute">
    <origin xyz="-0.09999999999999996 0.17320508075688776 0" rpy="-1.5707963267948968 -0.35000000000000003 -1.0471975511965983"/>
    <parent link="base_link"/>
    <child link="arm2/upper_arm"/>
    <axis xyz="0 0 -1.0"/>
    <limit lower="-1.15" upper="0.45000000000000007" effort="100" velocity="10"/>
  </joint>
  <link name="arm2/upper_arm">
    <inertial>
      <origin xyz="-0.08191520442889921 0.05735764363510462 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.0004167195938458885" ixy="0.000538903929555919" ixz="0" iyy="0.0008090095728207787" iyz="0" izz="0.001186354166666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package:///arm2_upper_arm.stl" scale="0.001 0.001 0.001"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package:///arm2_upper_arm.stl" scale="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>
  <joint name="arm2/elbow.a/r1" type="revolute">
    <origin xyz="-0.16383040885779837 0.11471528727020924 -0.040000000000000015" rpy="-3.141592653589793 0 0.3000000000000001"/>
    <parent link="arm2/upper_arm"/>
    <child link="arm2/elbow.a/cross1"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.7" upper="1.3" effort="100" velocity="10"/>
  </joint>
  <link name="arm2/elbow.a/cross1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.2800000000000002e-08" ixy="0" ixz="0" iyy="1.2800000000000007e-08" iyz="0" izz="1.2800000000000002e-08"/>
    </inertial>
  </link>
  <joint name="arm2/elbow.a/r2" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948966 0.9055154292257321 -0.7017663245625625"/>
    <parent link="arm2/elbow.a/cross1"/>
    <child link="arm2/elbow.a/cross2"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.25" upper="0.75" effort="100" velocity="10"/>
  </joint>
  <link name="arm2/elbow.a/cross2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.28e-08" ixy="0" ixz="0" iyy="1.2800000000000005e-08" iyz="0" izz="1.2800000000000004e-08"/>
    </inertial>
  </link>
  <joint name="arm2/elbow.a/r3" type="continuous">
    <origin xyz="0 0 0" rpy="-1.5707963267948968 0.35676908523184275 -0.41528089756916475"/>
    <parent link="arm2/elbow.a/cross2"/>
    <child link="arm2/rod.a"/>
    <axis xyz="0 0 1.0"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="arm2/rod.a">
    <inertial>
      <origin xyz="0 0 0.2054662407379741" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="0.000112595002887987" ixy="0" ixz="0" iyy="0.00011259500288798698" iyz="0" izz="3.599999999997261e-08"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://delta_description/meshes/carbon rod.STL" scale="0.001 0.001 0.001"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://delta_description/meshes/carbon rod.STL" scale="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>
  <joint name="arm2/elbow.b/r1" type="revolute">
    <origin xyz="-0.16383040885779843 0.11471528727020924 0.04000000000000001" rpy="-3.141592653589793 0 -0.3000000000000001"/>
    <parent link="arm2/upper_arm"/>
    <child link="arm2/elbow.b/cross1"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.3" upper="0.7" effort="100" velocity="10"/>
  </joint>
  <link name="arm2/elbow.b/cross1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.2800000000000002e-08" ixy="0" ixz="0" iyy="1.2800000000000007e-08" iyz="0" izz="1.2800000000000002e-08"/>
    </inertial>
  </link>
  <joint name="arm2/elbow.b/r2" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948966 0.9055154292257322 -0.7017663245625622"/>
    <parent link="arm2/elbow.b/cross1"/>
    <child link="arm2/elbow.b/cross2"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.25" upper="0.75" effort="100" velocity="10"/>
  </joint>
  <link name="arm2/elbow.b/cross2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.2799999999999999e-08" ixy="0" ixz="0" iyy="1.2799999999999997e-08" iyz="0" izz="1.2799999999999999e-08"/>
    </inertial>
  </link>
  <joint name="arm2/elbow.b/r3" type="continuous">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0.35676908523184264 -0.4152808975691645"/>
    <parent link="arm2/elbow.b/cross2"/>
    <child link="arm2/rod.b"/>
    <axis xyz="0 0 1.0"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="arm2/rod.b">
    <inertial>
      <origin xyz="0 0 0.20546624073797412" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="0.00011259500288798704" ixy="0" ixz="0" iyy="0.00011259500288798704" iyz="0" izz="3.5999999999997186e-08"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://delta_description/meshes/carbon rod.STL" scale="0.001 0.001 0.001"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://delta_description/meshes/carbon rod.STL" scale="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>
  <joint name="arm3/motor" type="revolute">
    <origin xyz="-0.10000000000000009 -0.17320508075688767 0" rpy="-1.5707963267948968 0.6 1.0471975511965972"/>
    <parent link="base_link"/>
    <child link="arm3/upper_arm"/>
    <axis xyz="0 0 -1.0"/>
    <limit lower="-0.20000000000000007" upper="1.4" effort="100" velocity="10"/>
  </joint>
  <link name="arm3/upper_arm">
    <inertial>
      <origin xyz="-0.0819152044288992 0.05735764363510461 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.00041671959384588844" ixy="0.0005389039295559186" ixz="0" iyy="0.0008090095728207784" iyz="0" izz="0.001186354166666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package:///arm3_upper_arm.stl" scale="0.001 0.001 0.001"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package:///arm3_upper_arm.stl" scale="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>
  <joint name="arm3/elbow.a/r1" type="revolute">
    <origin xyz="-0.1638304088577984 0.11471528727020922 -0.04" rpy="-3.141592653589793 0 0.3"/>
    <parent link="arm3/upper_arm"/>
    <child link="arm3/elbow.a/cross1"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.7" upper="1.3" effort="100" velocity="10"/>
  </joint>
  <link name="arm3/elbow.a/cross1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.28e-08" ixy="0" ixz="0" iyy="1.28e-08" iyz="0" izz="1.2799999999999999e-08"/>
    </inertial>
  </link>
  <joint name="arm3/elbow.a/r2" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948966 -1.4055154292257317 -0.7017663245625617"/>
    <parent link="arm3/elbow.a/cross1"/>
    <child link="arm3/elbow.a/cross2"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.25" upper="0.75" effort="100" velocity="10"/>
  </joint>
  <link name="arm3/elbow.a/cross2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.2800000000000002e-08" ixy="0" ixz="0" iyy="1.2800000000000002e-08" iyz="0" izz="1.28e-08"/>
    </inertial>
  </link>
  <joint name="arm3/elbow.a/r3" type="continuous">
    <origin xyz="0 0 0" rpy="1.5707963267948966 0.35676908523184314 0.4152808975691652"/>
    <parent link="arm3/elbow.a/cross2"/>
    <child link="arm3/rod.a"/>
    <axis xyz="0 0 1.0"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="arm3/rod.a">
    <inertial>
      <origin xyz="0 0 0.20546624073797415" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="0.00011259500288798701" ixy="0" ixz="0" iyy="0.00011259500288798709" iyz="0" izz="3.6000000000010765e-08"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://delta_description/meshes/carbon rod.STL" scale="0.001 0.001 0.001"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://delta_description/meshes/carbon rod.STL" scale="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>
  <joint name="arm3/elbow.b/r1" type="revolute">
    <origin xyz="-0.1638304088577984 0.11471528727020922 0.04000000000000001" rpy="-3.141592653589793 0 -0.3"/>
    <parent link="arm3/upper_arm"/>
    <child link="arm3/elbow.b/cross1"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.3" upper="0.7" effort="100" velocity="10"/>
  </joint>
  <link name="arm3/elbow.b/cross1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.28e-08" ixy="0" ixz="0" iyy="1.28e-08" iyz="0" izz="1.2799999999999999e-08"/>
    </inertial>
  </link>
  <joint name="arm3/elbow.b/r2" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948966 -1.4055154292257317 -0.7017663245625617"/>
    <parent link="arm3/elbow.b/cross1"/>
    <child link="arm3/elbow.b/cross2"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.25" upper="0.75" effort="100" velocity="10"/>
  </joint>
  <link name="arm3/elbow.b/cross2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.2800000000000002e-08" ixy="0" ixz="0" iyy="1.2800000000000002e-08" iyz="0" izz="1.28e-08"/>
    </inertial>
  </link>
  <joint name="arm3/elbow.b/r3" type="continuous">
    <origin xyz="0 0 0" rpy="1.5707963267948966 0.35676908523184314 0.4152808975691652"/>
    <parent link="arm3/elbow.b/cross2"/>
    <child link="arm3/rod.b"/>
    <axis xyz="0 0 1.0"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="arm3/rod.b">
    <inertial>
      <origin xyz="0 0 0.20546624073797415" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="0.00011259500288798701" ixy="0" ixz="0" iyy="0.00011259500288798709" iyz="0" izz="3.6000000000010765e-08"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://delta_description/meshes/carbon rod.STL" scale="0.001 0.001 0.001"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://delta_description/meshes/carbon rod.STL" scale="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>
  <joint name="arm1/wrist.a/r1" type="revolute">
    <origin xyz="0 0 0.41093248147594824" rpy="1.5707963267948966 1.2690300022323346 0"/>
    <parent link="arm1/rod.a"/>
    <child link="arm1/wrist.a/cross1"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.6" upper="1.4" effort="100" velocity="10"/>
  </joint>
  <link name="arm1/wrist.a/cross1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.28e-08" ixy="0" ixz="0" iyy="1.28e-08" iyz="0" izz="1.28e-08"/>
    </inertial>
  </link>
  <joint name="arm1/wrist.a/r2" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 -0.3 0.08363183883488624"/>
    <parent link="arm1/wrist.a/cross1"/>
    <child link="arm1/wrist.a/cross2"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.7" upper="1.3" effort="100" velocity="10"/>
  </joint>
  <link name="arm1/wrist.a/cross2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.2800000000000002e-08" ixy="0" ixz="0" iyy="1.2800000000000007e-08" iyz="0" izz="1.2800000000000002e-08"/>
    </inertial>
  </link>
  <joint name="arm1/wrist.a/r3" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948968 1.0707963267948966 -1.5707963267948966"/>
    <parent link="arm1/wrist.a/cross2"/>
    <child link="platform"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.5" upper="0.5" effort="100" velocity="10"/>
  </joint>
  <link name="platform">
    <inertial>
      <origin xyz="-0.004176719105562456 -0.04000000000000001 0.04982524478126756" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.0003489533010507939" ixy="0" ixz="1.2486363109034774e-05" iyy="0.00020000000000000012" iyz="0" izz="0.00020104669894920626"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://delta_description/meshes/platform.STL" scale="0.001 0.001 0.001"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://delta_description/meshes/platform.STL" scale="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>
  <joint name="arm1/wrist.b/r1" type="revolute">
    <origin xyz="0 0 0.41093248147594824" rpy="1.5707963267948966 0.5690300022323346 0"/>
    <parent link="arm1/rod.b"/>
    <child link="arm1/wrist.b/cross1"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.3" upper="0.7" effort="100" velocity="10"/>
  </joint>
  <link name="arm1/wrist.b/cross1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.28e-08" ixy="0" ixz="0" iyy="1.28e-08" iyz="0" izz="1.28e-08"/>
    </inertial>
  </link>
  <joint name="arm1/wrist.b/r2" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 -0.5 0.08363183883488623"/>
    <parent link="arm1/wrist.b/cross1"/>
    <child link="arm1/wrist.b/cross2"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.5" upper="1.5" effort="100" velocity="10"/>
  </joint>
  <link name="arm1/wrist.b/cross2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.2800000000000002e-08" ixy="0" ixz="0" iyy="1.2800000000000007e-08" iyz="0" izz="1.2800000000000002e-08"/>
    </inertial>
  </link>
  <joint name="arm1/wrist.b/r3" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948968 1.3707963267948966 1.5707963267948966"/>
    <parent link="arm1/wrist.b/cross2"/>
    <child link="arm1/wrist.b/cup"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.8" upper="1.2" effort="100" velocity="10"/>
  </joint>
  <link name="arm1/wrist.b/cup">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="1.3000000000000002e-08" ixy="0" ixz="0" iyy="1.3000000000000007e-08" iyz="0" izz="1.3000000000000002e-08"/>
    </inertial>
  </link>
  <joint name="platform/seat.1b" type="fixed">
    <origin xyz="0 -0.08000000000000002 0" rpy="0 0 0"/>
    <parent link="platform"/>
    <child link="platform/seat.1b"/>
  </joint>
  <link name="platform/seat.1b">
  </link>
  <joint name="arm2/rod.a/tip" type="fixed">
    <origin xyz="0 0 0.41093248147594824" rpy="-2.151985102458155 0.6578457396616687 1.122477862035365"/>
    <parent link="arm2/rod.a"/>
    <child link="arm2/ball.a/tip"/>
  </joint>
  <link name="arm2/ball.a/tip">
  </link>
  <joint name="platform/seat.2a" type="fixed">
    <origin xyz="-0.009158794538254808 -0.016698729810778055 0.10925780935618593" rpy="0 0 0"/>
    <parent link="platform"/>
    <child link="platform/seat.2a"/>
  </joint>
  <link name="platform/seat.2a">
  </link>
  <joint name="arm2/rod.b/tip" type="fixed">
    <origin xyz="0 0 0.4109324814759483" rpy="-2.1519851024581547 0.6578457396616687 1.1224778620353653"/>
    <parent link="arm2/rod.b"/>
    <child link="arm2/ball.b/tip"/>
  </joint>
  <link name="arm2/ball.b/tip">
  </link>
  <joint name="platform/seat.2b" type="fixed">
    <origin xyz="-0.0033713627784325594 0.02330127018922194 0.04021792498761675" rpy="0 0 0"/>
    <parent link="platform"/>
    <child link="platform/seat.2b"/>
  </joint>
  <link name="platform/seat.2b">
  </link>
  <joint name="arm3/rod.a/tip" type="fixed">
    <origin xyz="0 0 0.4109324814759483" rpy="2.1519851024581556 0.6578457396616686 -1.1224778620353646"/>
    <parent link="arm3/rod.a"/>
    <child link="arm3/ball.a/tip"/>
  </joint>
  <link name="arm3/ball.a/tip">
  </link>
  <joint name="platform/seat.3a" type="fixed">
    <origin xyz="-0.0033713627784325625 -0.10330127018922197 0.04021792498761678" rpy="0 0 0"/>
    <parent link="platform"/>
    <child link="platform/seat.3a"/>
  </joint>
  <link name="platform/seat.3a">
  </link>
  <joint name="arm3/rod.b/tip" type="fixed">
    <origin xyz="0 0 0.4109324814759483" rpy="2.1519851024581556 0.6578457396616686 -1.1224778620353646"/>
    <parent link="arm3/rod.b"/>
    <child link="arm3/ball.b/tip"/>
  </joint>
  <link name="arm3/ball.b/tip">
  </link>
  <joint name="platform/seat.3b" type="fixed">
    <origin xyz="-0.00915879453825481 -0.06330127018922192 0.10925780935618594" rpy="0 0 0"/>
    <parent link="platform"/>
    <child link="platform/seat.3b"/>
  </joint>
  <link name="platform/seat.3b">
  </link>
</robot>
