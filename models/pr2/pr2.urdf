<?xml version="1.0"?>
<!--
  PR2 (Willow Garage) built from primitive shapes with the real kinematics.

  Hand-written for the tangle project. Joint origins, axes, limits, efforts, velocities, damping,
  safety-controller values, masses and inertias are the pr2_description 1.13.1 values
  (see /work/shared/pr2-kinematics.md). Collision shapes are boxes / cylinders sized from the
  bounding boxes of the real collision meshes; see models/pr2/README.md for every simplification.
  Convert with:  tangle urdf2mjcf models/pr2/pr2.urdf models/pr2/pr2.xml
-->
<robot name="pr2">

  <material name="pr2_white"><color rgba="0.88 0.88 0.86 1"/></material>
  <material name="pr2_grey"><color rgba="0.58 0.6 0.63 1"/></material>
  <material name="pr2_dark"><color rgba="0.18 0.18 0.2 1"/></material>
  <material name="pr2_red"><color rgba="0.7 0.12 0.1 1"/></material>
  <material name="pr2_blue"><color rgba="0.25 0.38 0.6 1"/></material>

  <!-- ============================== base ============================== -->
  <!-- base_footprint: the floor point under the robot (world origin in the MJCF). -->
  <link name="base_footprint"/>

  <joint name="base_footprint_joint" type="fixed">
    <origin xyz="0 0 0.051" rpy="0 0 0"/>
    <parent link="base_footprint"/>
    <child link="base_link"/>
  </joint>

  <link name="base_link">
    <inertial>
      <origin xyz="-0.061 0 0.1465" rpy="0 0 0"/>
      <mass value="116.0"/>
      <inertia ixx="5.652232699207" ixy="-0.009719934438" ixz="1.293988226423"
               iyy="5.669473158652" iyz="-0.007379583694" izz="3.683196351726"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.115" rpy="0 0 0"/>
      <geometry><box size="0.65 0.65 0.23"/></geometry>
      <material name="pr2_white"/>
    </visual>
    <visual>
      <origin xyz="-0.2945 0 0.4431" rpy="0 0 0"/>
      <geometry><box size="0.079 0.44 0.4262"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <visual>
      <origin xyz="0.25 0 0.2625" rpy="0 0 0"/>
      <geometry><box size="0.1 0.092 0.065"/></geometry>
      <material name="pr2_dark"/>
    </visual>
    <!-- main block, 0.65 x 0.65 x 0.23 (base_size_* in base.urdf.xacro) -->
    <collision name="base_link_collision">
      <origin xyz="0 0 0.115" rpy="0 0 0"/>
      <geometry><box size="0.65 0.65 0.23"/></geometry>
    </collision>
    <!-- rear mast / bellows block: x [-0.334, -0.255], y +-0.22, z [0.23, 0.6562] -->
    <collision name="base_link_mast_collision">
      <origin xyz="-0.2945 0 0.4431" rpy="0 0 0"/>
      <geometry><box size="0.079 0.44 0.4262"/></geometry>
    </collision>
    <!-- front laser bump: x [0.20, 0.30], y +-0.046, z [0.23, 0.295] -->
    <collision name="base_link_laser_collision">
      <origin xyz="0.25 0 0.2625" rpy="0 0 0"/>
      <geometry><box size="0.1 0.092 0.065"/></geometry>
    </collision>
  </link>

  <joint name="base_bellow_joint" type="fixed">
    <origin xyz="-0.29 0 0.8" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="base_bellow_link"/>
  </joint>

  <link name="base_bellow_link">
    <!-- mass from base.urdf.xacro; inertia of a uniform 0.05 x 0.37 x 0.3 box -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0189083333333" ixy="0" ixz="0" iyy="0.00770833333333" iyz="0" izz="0.0116166666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.37 0.3"/></geometry>
      <material name="pr2_dark"/>
    </visual>
    <collision name="base_bellow_link_collision">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.37 0.3"/></geometry>
    </collision>
  </link>

  <!-- ============================== torso ============================== -->
  <joint name="torso_lift_joint" type="prismatic">
    <origin xyz="-0.05 0 0.739675" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <parent link="base_link"/>
    <child link="torso_lift_link"/>
    <limit lower="0.0" upper="0.33" effort="10000" velocity="0.013"/>
    <safety_controller k_position="100" k_velocity="2000000" soft_lower_limit="0.0115" soft_upper_limit="0.325"/>
    <dynamics damping="20000"/>
  </joint>

  <link name="torso_lift_link">
    <inertial>
      <origin xyz="-0.1 0 -0.0885" rpy="0 0 0"/>
      <mass value="36.248046"/>
      <inertia ixx="2.771653750257" ixy="0.004284522609" ixz="-0.160418504506"
               iyy="2.510019507959" iyz="0.029664468704" izz="0.526432355569"/>
    </inertial>
    <visual>
      <origin xyz="-0.21 0 -0.2755" rpy="0 0 0"/>
      <geometry><box size="0.16 0.4 0.461"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <visual>
      <origin xyz="-0.075 0 -0.2755" rpy="0 0 0"/>
      <geometry><box size="0.11 0.12 0.461"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <visual>
      <origin xyz="-0.09 0 0.2355" rpy="0 0 0"/>
      <geometry><box size="0.4 0.528 0.157"/></geometry>
      <material name="pr2_white"/>
    </visual>
    <!-- lower column, x [-0.29, -0.02], z [-0.506, -0.045], as two boxes that leave room for the
         shoulder drums (pan axes at y +-0.188): rear part x [-0.29, -0.13], y +-0.2 ... -->
    <collision name="torso_lift_link_collision">
      <origin xyz="-0.21 0 -0.2755" rpy="0 0 0"/>
      <geometry><box size="0.16 0.4 0.461"/></geometry>
    </collision>
    <!-- ... and front part x [-0.13, -0.02], y +-0.06 (between the drums) -->
    <collision name="torso_lift_link_front_collision">
      <origin xyz="-0.075 0 -0.2755" rpy="0 0 0"/>
      <geometry><box size="0.11 0.12 0.461"/></geometry>
    </collision>
    <!-- shoulder / head plate: x [-0.29, 0.11], y +-0.264, z [0.157, 0.314] -->
    <collision name="torso_lift_link_plate_collision">
      <origin xyz="-0.09 0 0.2355" rpy="0 0 0"/>
      <geometry><box size="0.4 0.528 0.157"/></geometry>
    </collision>
  </link>

  <!-- The tilting laser is frozen (fixed joint at its zero angle); see README. -->
  <joint name="laser_tilt_mount_joint" type="fixed">
    <origin xyz="0.09893 0 0.227" rpy="0 0 0"/>
    <parent link="torso_lift_link"/>
    <child link="laser_tilt_mount_link"/>
  </joint>

  <link name="laser_tilt_mount_link">
    <!-- mass and COM from tilting_laser.urdf.xacro; inertia of a uniform box of the mesh bbox -->
    <inertial>
      <origin xyz="-0.001136 0.00167 -0.00713" rpy="0 0 0"/>
      <mass value="0.591"/>
      <inertia ixx="0.00205" ixy="0" ixz="0" iyy="0.00149" iyz="0" izz="0.00202"/>
    </inertial>
    <visual>
      <origin xyz="-0.003 0 0.004" rpy="0 0 0"/>
      <geometry><box size="0.122 0.162 0.124"/></geometry>
      <material name="pr2_dark"/>
    </visual>
    <collision name="laser_tilt_mount_link_collision">
      <origin xyz="-0.003 0 0.004" rpy="0 0 0"/>
      <geometry><box size="0.122 0.162 0.124"/></geometry>
    </collision>
  </link>

  <!-- ============================== head ============================== -->
  <joint name="head_pan_joint" type="revolute">
    <origin xyz="-0.01707 0 0.38145" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <parent link="torso_lift_link"/>
    <child link="head_pan_link"/>
    <limit lower="-3.007" upper="3.007" effort="2.645" velocity="6"/>
    <safety_controller k_position="100" k_velocity="1.5" soft_lower_limit="-2.857" soft_upper_limit="2.857"/>
    <dynamics damping="0.5"/>
  </joint>

  <link name="head_pan_link">
    <inertial>
      <origin xyz="0.010907 0.031693 0.090507" rpy="0 0 0"/>
      <mass value="6.339"/>
      <inertia ixx="0.032497592" ixy="0.00063604088" ixz="0.0025851534"
               iyy="0.046545627" iyz="-0.0024534295" izz="0.057652724"/>
    </inertial>
    <visual>
      <origin xyz="0.016 0 0.0065" rpy="0 0 0"/>
      <geometry><box size="0.258 0.321 0.145"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <!-- mesh bbox x [-0.113, 0.145], y [-0.160, 0.161], z [-0.066, 0.079] -->
    <collision name="head_pan_link_collision">
      <origin xyz="0.016 0 0.0065" rpy="0 0 0"/>
      <geometry><box size="0.258 0.321 0.145"/></geometry>
    </collision>
  </link>

  <joint name="head_tilt_joint" type="revolute">
    <origin xyz="0.068 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="head_pan_link"/>
    <child link="head_tilt_link"/>
    <limit lower="-0.471238" upper="1.39626" effort="18" velocity="5"/>
    <safety_controller k_position="100" k_velocity="3.0" soft_lower_limit="-0.3712" soft_upper_limit="1.29626"/>
    <dynamics damping="10"/>
  </joint>

  <link name="head_tilt_link">
    <inertial>
      <origin xyz="0.001716 -0.019556 0.055002" rpy="0 0 0"/>
      <mass value="4.479"/>
      <inertia ixx="0.024223222" ixy="0.00062063507" ixz="-0.000096909696"
               iyy="0.054723086" iyz="0.002797024" izz="0.067306377"/>
    </inertial>
    <visual>
      <origin xyz="-0.051 0 0.1005" rpy="0 0 0"/>
      <geometry><box size="0.264 0.294 0.109"/></geometry>
      <material name="pr2_white"/>
    </visual>
    <!-- mesh bbox x [-0.183, 0.081], y +-0.147, z [0.046, 0.155] -->
    <collision name="head_tilt_link_collision">
      <origin xyz="-0.051 0 0.1005" rpy="0 0 0"/>
      <geometry><box size="0.264 0.294 0.109"/></geometry>
    </collision>
  </link>

  <!-- ============================== right arm (r_) ============================== -->
  <joint name="r_shoulder_pan_joint" type="revolute">
    <origin xyz="0 -0.188 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <parent link="torso_lift_link"/>
    <child link="r_shoulder_pan_link"/>
    <limit lower="-2.2853981634" upper="0.714601836603" effort="30" velocity="2.088"/>
    <safety_controller k_position="100" k_velocity="10" soft_lower_limit="-2.1353981634" soft_upper_limit="0.564601836603"/>
    <dynamics damping="10.0"/>
  </joint>

  <link name="r_shoulder_pan_link">
    <inertial>
      <origin xyz="-0.001201 0.024513 -0.098231" rpy="0 0 0"/>
      <mass value="25.799322"/>
      <inertia ixx="0.86617914248" ixy="-0.06086507933" ixz="-0.12118061183"
               iyy="0.87421714893" iyz="-0.05886609911" izz="0.27353821674"/>
    </inertial>
    <visual>
      <origin xyz="-0.06 0 -0.195" rpy="0 0 0"/>
      <geometry><cylinder radius="0.11" length="0.59"/></geometry>
      <material name="pr2_white"/>
    </visual>
    <!-- counterbalance drum, vertical cylinder (mesh: r 0.127 about z, z [-0.49, 0.14]) -->
    <collision name="r_shoulder_pan_link_collision">
      <origin xyz="-0.06 0 -0.195" rpy="0 0 0"/>
      <geometry><cylinder radius="0.11" length="0.59"/></geometry>
    </collision>
  </link>

  <joint name="r_shoulder_lift_joint" type="revolute">
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="r_shoulder_pan_link"/>
    <child link="r_shoulder_lift_link"/>
    <limit lower="-0.5236" upper="1.3963" effort="30" velocity="2.082"/>
    <safety_controller k_position="100" k_velocity="10" soft_lower_limit="-0.3536" soft_upper_limit="1.2963"/>
    <dynamics damping="10.0"/>
  </joint>

  <link name="r_shoulder_lift_link">
    <inertial>
      <origin xyz="0.02195 -0.02664 -0.03127" rpy="0 0 0"/>
      <mass value="2.74988"/>
      <inertia ixx="0.02105584615" ixy="0.00496704022" ixz="-0.00194808955"
               iyy="0.02127223737" iyz="0.0011042549" izz="0.01975753814"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.125" length="0.152"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <!-- lift housing, cylinder along y (mesh bbox x [-0.127, 0.122], y +-0.076, z +-0.127) -->
    <collision name="r_shoulder_lift_link_collision">
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.125" length="0.152"/></geometry>
    </collision>
  </link>

  <joint name="r_upper_arm_roll_joint" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <parent link="r_shoulder_lift_link"/>
    <child link="r_upper_arm_roll_link"/>
    <limit lower="-3.9" upper="0.8" effort="30" velocity="3.27"/>
    <safety_controller k_position="100" k_velocity="2" soft_lower_limit="-3.75" soft_upper_limit="0.65"/>
    <dynamics damping="0.1"/>
  </joint>

  <!-- dummy link (0.1 kg); bearing disk r 0.072 at x [0.119, 0.140]: the collision disk (r 0.06) closes the gap
       between the lift housing and the upper-arm body -->
  <link name="r_upper_arm_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual>
      <origin xyz="0.1296 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.072" length="0.0215"/></geometry>
      <material name="pr2_red"/>
    </visual>
    <collision name="r_upper_arm_roll_link_collision">
      <origin xyz="0.13 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.06" length="0.02"/></geometry>
    </collision>
  </link>

  <joint name="r_upper_arm_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="r_upper_arm_roll_link"/>
    <child link="r_upper_arm_link"/>
  </joint>

  <link name="r_upper_arm_link">
    <inertial>
      <origin xyz="0.21398 -0.01621 -0.0002" rpy="0 0 0"/>
      <mass value="6.01769"/>
      <inertia ixx="0.01537748957" ixy="0.00375711247" ixz="-0.00070852914" iyy="0.0747367044" iyz="-0.0001793645" izz="0.07608763307"/>
    </inertial>
    <visual>
      <origin xyz="0.235 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.06" length="0.19"/></geometry>
      <material name="pr2_white"/>
    </visual>
    <!-- main body along x (mesh x [0.10, 0.48], section about +-0.07) -->
    <collision name="r_upper_arm_link_collision">
      <origin xyz="0.235 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.06" length="0.19"/></geometry>
    </collision>
  </link>

  <joint name="r_elbow_flex_joint" type="revolute">
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="r_upper_arm_link"/>
    <child link="r_elbow_flex_link"/>
    <limit lower="-2.3213" upper="0.0" effort="30" velocity="3.3"/>
    <safety_controller k_position="100" k_velocity="3" soft_lower_limit="-2.1213" soft_upper_limit="-0.15"/>
    <dynamics damping="1.0"/>
  </joint>

  <link name="r_elbow_flex_link">
    <inertial>
      <origin xyz="0.01014 0.00032 -0.01211" rpy="0 0 0"/>
      <mass value="1.90327"/>
      <inertia ixx="0.00346541989" ixy="0.00004066825" ixz="0.00043171614"
               iyy="0.00441606455" iyz="-0.00003968914" izz="0.00359156824"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.075" length="0.094"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <!-- elbow housing, cylinder along y (mesh bbox x [-0.080, 0.093], y +-0.047, z +-0.080) -->
    <collision name="r_elbow_flex_link_collision">
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.075" length="0.094"/></geometry>
    </collision>
  </link>

  <joint name="r_forearm_roll_joint" type="continuous">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <parent link="r_elbow_flex_link"/>
    <child link="r_forearm_roll_link"/>
    <limit effort="30" velocity="3.6"/>
    <safety_controller k_velocity="1"/>
    <dynamics damping="0.1"/>
  </joint>

  <!-- dummy link (0.1 kg); roll housing (mesh x [-0.025, 0.107], r 0.041): its collision cylinder closes the
       gap between the elbow and the forearm body -->
  <link name="r_forearm_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual>
      <origin xyz="0.041 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.041" length="0.131"/></geometry>
      <material name="pr2_dark"/>
    </visual>
    <collision name="r_forearm_roll_link_collision">
      <origin xyz="0.11 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.025" length="0.06"/></geometry>
    </collision>
  </link>

  <joint name="r_forearm_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="r_forearm_roll_link"/>
    <child link="r_forearm_link"/>
  </joint>

  <link name="r_forearm_link">
    <inertial>
      <origin xyz="0.18791 -0.00017 -0.00912" rpy="0 0 0"/>
      <mass value="2.57968"/>
      <inertia ixx="0.00364857222" ixy="0.00005215877" ixz="0.00071534842"
               iyy="0.01507736897" iyz="-0.0000131077" izz="0.01659310749"/>
    </inertial>
    <visual>
      <origin xyz="0.195 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.053" length="0.11"/></geometry>
      <material name="pr2_white"/>
    </visual>
    <!-- forearm body along x (mesh x [0.095, 0.357], section about +-0.06); it ends at x 0.25 because
         the folded palm sweeps the upper half of the section between there and the wrist -->
    <collision name="r_forearm_link_collision">
      <origin xyz="0.195 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.053" length="0.11"/></geometry>
    </collision>
    <!-- wrist end of the forearm, x [0.24, 0.321] (from inside the body cylinder to the wrist-flex
         axis): only the part of the section the hand never reaches. The hand folds towards +z, so
         the lower half is free; above the axis only a low cap is. A cylinder r 0.03 whose axis is
         0.023 below the forearm axis: its bottom is flush with the body cylinder (z -0.053), its
         top 7 mm above the axis. Together with the box below it closes the hole between the body
         cylinder and the wrist-flex cylinder, through which a 12 mm ring tube used to pass. Both
         stay >= 2.9 mm from the palm and fingers over every wrist roll, gripper opening and wrist
         flex that the body cylinder allows (models/pr2/README.md) -->
    <visual>
      <origin xyz="0.2805 0 -0.023" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.03" length="0.081"/></geometry>
      <material name="pr2_white"/>
    </visual>
    <collision name="r_forearm_link_wrist_collision">
      <origin xyz="0.2805 0 -0.023" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.03" length="0.081"/></geometry>
    </collision>
    <!-- ... and its sides: a box y +-0.045, z [-0.028, -0.002] (corners on the r 0.053 section).
         Its top is 2 mm below the axis: the palm passes just above it at oblique wrist rolls -->
    <visual>
      <origin xyz="0.2805 0 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.081 0.09 0.026"/></geometry>
      <material name="pr2_white"/>
    </visual>
    <collision name="r_forearm_link_wrist_sides_collision">
      <origin xyz="0.2805 0 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.081 0.09 0.026"/></geometry>
    </collision>
  </link>

  <joint name="r_wrist_flex_joint" type="revolute">
    <origin xyz="0.321 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="r_forearm_link"/>
    <child link="r_wrist_flex_link"/>
    <limit lower="-2.18" upper="0.0" effort="10" velocity="3.078"/>
    <safety_controller k_position="20" k_velocity="4" soft_lower_limit="-2.0" soft_upper_limit="-0.1"/>
    <dynamics damping="0.1"/>
  </joint>

  <link name="r_wrist_flex_link">
    <inertial>
      <origin xyz="-0.00157 0 -0.00075" rpy="0 0 0"/>
      <mass value="0.61402"/>
      <inertia ixx="0.00065165722" ixy="0.00000028864" ixz="0.00000303477"
               iyy="0.00019824443" iyz="-0.00000022645" izz="0.00064450498"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.04" length="0.042"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <!-- wrist flex housing, cylinder along y (mesh bbox x [-0.037, 0.028], y +-0.021, z [-0.041, 0.037]) -->
    <collision name="r_wrist_flex_link_collision">
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.04" length="0.042"/></geometry>
    </collision>
  </link>

  <joint name="r_wrist_roll_joint" type="continuous">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <parent link="r_wrist_flex_link"/>
    <child link="r_wrist_roll_link"/>
    <limit effort="10" velocity="3.6"/>
    <safety_controller k_velocity="2"/>
    <dynamics damping="0.1"/>
  </joint>

  <!-- dummy link (0.1 kg; "wrist roll masses are on gripper_palm"); its disk is covered by the
       wrist-flex and palm shapes: visual only -->
  <link name="r_wrist_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual>
      <origin xyz="0.03325 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.019" length="0.0169"/></geometry>
      <material name="pr2_dark"/>
    </visual>
  </link>

  <joint name="r_gripper_palm_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="r_wrist_roll_link"/>
    <child link="r_gripper_palm_link"/>
  </joint>

  <link name="r_gripper_palm_link">
    <inertial>
      <origin xyz="0.06623 0.00053 -0.00119" rpy="0 0 0"/>
      <mass value="0.58007"/>
      <inertia ixx="0.00035223921" ixy="-0.00001580476" ixz="-0.0000009175"
               iyy="0.00067741312" iyz="-0.00000059554" izz="0.00086563316"/>
    </inertial>
    <visual>
      <origin xyz="0.077 0 0" rpy="0 0 0"/>
      <geometry><box size="0.096 0.1 0.048"/></geometry>
      <material name="pr2_dark"/>
    </visual>
    <!-- palm (mesh bbox x [0.029, 0.125], y +-0.050, z +-0.024) -->
    <collision name="r_gripper_palm_link_collision">
      <origin xyz="0.077 0 0" rpy="0 0 0"/>
      <geometry><box size="0.096 0.1 0.048"/></geometry>
    </collision>
  </link>

  <!-- tool frame: 0.18 m ahead of the palm, between the fingertip pads -->
  <joint name="r_gripper_tool_joint" type="fixed">
    <origin xyz="0.18 0 0" rpy="0 0 0"/>
    <parent link="r_gripper_palm_link"/>
    <child link="r_gripper_tool_frame"/>
  </joint>

  <link name="r_gripper_tool_frame"/>

  <!-- fingers: the l finger joint is driven; the other three mimic it (x1, +0) -->
  <joint name="r_gripper_l_finger_joint" type="revolute">
    <origin xyz="0.07691 0.01 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <parent link="r_gripper_palm_link"/>
    <child link="r_gripper_l_finger_link"/>
    <limit lower="0.0" upper="0.548" effort="1000" velocity="0.5"/>
    <dynamics damping="0.02"/>
  </joint>

  <link name="r_gripper_l_finger_link">
    <inertial>
      <origin xyz="0.03598 0.0173 -0.00164" rpy="0 0 0"/>
      <mass value="0.17126"/>
      <inertia ixx="0.00007756198" ixy="0.00000149095" ixz="-0.00000983385"
               iyy="0.00019708305" iyz="-0.00000306125" izz="0.00018105446"/>
    </inertial>
    <visual>
      <origin xyz="0.05005 0.01125 0" rpy="0 0 0"/>
      <geometry><box size="0.0901 0.0375 0.055"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <!-- proximal finger (mesh bbox x [-0.009, 0.095], y [-0.009, 0.046], z +-0.028), trimmed at the pivot -->
    <collision name="r_gripper_l_finger_link_collision">
      <origin xyz="0.05005 0.01125 0" rpy="0 0 0"/>
      <geometry><box size="0.0901 0.0375 0.055"/></geometry>
    </collision>
  </link>

  <joint name="r_gripper_r_finger_joint" type="revolute">
    <origin xyz="0.07691 -0.01 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <parent link="r_gripper_palm_link"/>
    <child link="r_gripper_r_finger_link"/>
    <limit lower="0.0" upper="0.548" effort="1000" velocity="0.5"/>
    <dynamics damping="0.02"/>
    <mimic joint="r_gripper_l_finger_joint" multiplier="1" offset="0"/>
  </joint>

  <link name="r_gripper_r_finger_link">
    <inertial>
      <origin xyz="0.03576 -0.01736 -0.00095" rpy="0 0 0"/>
      <mass value="0.17389"/>
      <inertia ixx="0.0000773841" ixy="-0.00000209309" ixz="-0.00000836228"
               iyy="0.00019847383" iyz="0.0000024611" izz="0.00018106988"/>
    </inertial>
    <visual>
      <origin xyz="0.05005 -0.01125 0" rpy="0 0 0"/>
      <geometry><box size="0.0901 0.0375 0.055"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <collision name="r_gripper_r_finger_link_collision">
      <origin xyz="0.05005 -0.01125 0" rpy="0 0 0"/>
      <geometry><box size="0.0901 0.0375 0.055"/></geometry>
    </collision>
  </link>

  <joint name="r_gripper_l_finger_tip_joint" type="revolute">
    <origin xyz="0.09137 0.00495 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <parent link="r_gripper_l_finger_link"/>
    <child link="r_gripper_l_finger_tip_link"/>
    <limit lower="0.0" upper="0.548" effort="1000" velocity="0.5"/>
    <dynamics damping="0.001"/>
    <mimic joint="r_gripper_l_finger_joint" multiplier="1" offset="0"/>
  </joint>

  <link name="r_gripper_l_finger_tip_link">
    <inertial>
      <origin xyz="0.00423 0.00284 0" rpy="0 0 0"/>
      <mass value="0.04419"/>
      <inertia ixx="0.00000837047" ixy="0.00000583632" ixz="0"
               iyy="0.00000987067" iyz="0" izz="0.00001541768"/>
    </inertial>
    <visual>
      <origin xyz="0.014 -0.0108 0" rpy="0 0 0"/>
      <geometry><box size="0.034 0.01 0.02"/></geometry>
      <material name="pr2_dark"/>
    </visual>
    <visual>
      <origin xyz="0.0055 0.01155 0" rpy="0 0 0"/>
      <geometry><box size="0.051 0.0347 0.0224"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <!-- contact pad: inner face at y = -0.0158, x [-0.003, 0.031], z +-0.010 (34 mm x 20 mm) -->
    <collision name="r_gripper_l_finger_tip_pad">
      <origin xyz="0.014 -0.0108 0" rpy="0 0 0"/>
      <geometry><box size="0.034 0.01 0.02"/></geometry>
    </collision>
    <!-- tip body behind the pad (mesh bbox x [-0.026, 0.031], y [-0.016, 0.029], z +-0.011) -->
    <collision name="r_gripper_l_finger_tip_link_collision">
      <origin xyz="0.0055 0.01155 0" rpy="0 0 0"/>
      <geometry><box size="0.051 0.0347 0.0224"/></geometry>
    </collision>
  </link>

  <joint name="r_gripper_r_finger_tip_joint" type="revolute">
    <origin xyz="0.09137 -0.00495 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <parent link="r_gripper_r_finger_link"/>
    <child link="r_gripper_r_finger_tip_link"/>
    <limit lower="0.0" upper="0.548" effort="1000" velocity="0.5"/>
    <dynamics damping="0.001"/>
    <mimic joint="r_gripper_l_finger_joint" multiplier="1" offset="0"/>
  </joint>

  <link name="r_gripper_r_finger_tip_link">
    <inertial>
      <origin xyz="0.00423 -0.00284 0" rpy="0 0 0"/>
      <mass value="0.04419"/>
      <inertia ixx="0.00000837047" ixy="-0.00000583632" ixz="0"
               iyy="0.00000987067" iyz="0" izz="0.00001541768"/>
    </inertial>
    <visual>
      <origin xyz="0.014 0.0108 0" rpy="0 0 0"/>
      <geometry><box size="0.034 0.01 0.02"/></geometry>
      <material name="pr2_dark"/>
    </visual>
    <visual>
      <origin xyz="0.0055 -0.01155 0" rpy="0 0 0"/>
      <geometry><box size="0.051 0.0347 0.0224"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <!-- contact pad: inner face at y = +0.0158 -->
    <collision name="r_gripper_r_finger_tip_pad">
      <origin xyz="0.014 0.0108 0" rpy="0 0 0"/>
      <geometry><box size="0.034 0.01 0.02"/></geometry>
    </collision>
    <collision name="r_gripper_r_finger_tip_link_collision">
      <origin xyz="0.0055 -0.01155 0" rpy="0 0 0"/>
      <geometry><box size="0.051 0.0347 0.0224"/></geometry>
    </collision>
  </link>

  <!-- ============================== left arm (l_) ============================== -->
  <joint name="l_shoulder_pan_joint" type="revolute">
    <origin xyz="0 0.188 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <parent link="torso_lift_link"/>
    <child link="l_shoulder_pan_link"/>
    <limit lower="-0.714601836603" upper="2.2853981634" effort="30" velocity="2.088"/>
    <safety_controller k_position="100" k_velocity="10" soft_lower_limit="-0.564601836603" soft_upper_limit="2.1353981634"/>
    <dynamics damping="10.0"/>
  </joint>

  <link name="l_shoulder_pan_link">
    <inertial>
      <origin xyz="-0.001201 0.024513 -0.098231" rpy="0 0 0"/>
      <mass value="25.799322"/>
      <inertia ixx="0.86617914248" ixy="-0.06086507933" ixz="-0.12118061183"
               iyy="0.87421714893" iyz="-0.05886609911" izz="0.27353821674"/>
    </inertial>
    <visual>
      <origin xyz="-0.06 0 -0.195" rpy="0 0 0"/>
      <geometry><cylinder radius="0.11" length="0.59"/></geometry>
      <material name="pr2_white"/>
    </visual>
    <!-- counterbalance drum, vertical cylinder (mesh: r 0.127 about z, z [-0.49, 0.14]) -->
    <collision name="l_shoulder_pan_link_collision">
      <origin xyz="-0.06 0 -0.195" rpy="0 0 0"/>
      <geometry><cylinder radius="0.11" length="0.59"/></geometry>
    </collision>
  </link>

  <joint name="l_shoulder_lift_joint" type="revolute">
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="l_shoulder_pan_link"/>
    <child link="l_shoulder_lift_link"/>
    <limit lower="-0.5236" upper="1.3963" effort="30" velocity="2.082"/>
    <safety_controller k_position="100" k_velocity="10" soft_lower_limit="-0.3536" soft_upper_limit="1.2963"/>
    <dynamics damping="10.0"/>
  </joint>

  <link name="l_shoulder_lift_link">
    <inertial>
      <origin xyz="0.02195 -0.02664 -0.03127" rpy="0 0 0"/>
      <mass value="2.74988"/>
      <inertia ixx="0.02105584615" ixy="0.00496704022" ixz="-0.00194808955"
               iyy="0.02127223737" iyz="0.0011042549" izz="0.01975753814"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.125" length="0.152"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <!-- lift housing, cylinder along y (mesh bbox x [-0.127, 0.122], y +-0.076, z +-0.127) -->
    <collision name="l_shoulder_lift_link_collision">
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.125" length="0.152"/></geometry>
    </collision>
  </link>

  <joint name="l_upper_arm_roll_joint" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <parent link="l_shoulder_lift_link"/>
    <child link="l_upper_arm_roll_link"/>
    <limit lower="-0.8" upper="3.9" effort="30" velocity="3.27"/>
    <safety_controller k_position="100" k_velocity="2" soft_lower_limit="-0.65" soft_upper_limit="3.75"/>
    <dynamics damping="0.1"/>
  </joint>

  <!-- dummy link (0.1 kg); bearing disk r 0.072 at x [0.119, 0.140]: the collision disk (r 0.06) closes the gap
       between the lift housing and the upper-arm body -->
  <link name="l_upper_arm_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual>
      <origin xyz="0.1296 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.072" length="0.0215"/></geometry>
      <material name="pr2_red"/>
    </visual>
    <collision name="l_upper_arm_roll_link_collision">
      <origin xyz="0.13 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.06" length="0.02"/></geometry>
    </collision>
  </link>

  <joint name="l_upper_arm_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="l_upper_arm_roll_link"/>
    <child link="l_upper_arm_link"/>
  </joint>

  <link name="l_upper_arm_link">
    <inertial>
      <origin xyz="0.21405 0.01658 -0.00057" rpy="0 0 0"/>
      <mass value="6.01769"/>
      <inertia ixx="0.01530603856" ixy="-0.00339324862" ixz="0.00060765455" iyy="0.07473694455" iyz="-0.00019953729" izz="0.07601594191"/>
    </inertial>
    <visual>
      <origin xyz="0.235 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.06" length="0.19"/></geometry>
      <material name="pr2_white"/>
    </visual>
    <!-- main body along x (mesh x [0.10, 0.48], section about +-0.07) -->
    <collision name="l_upper_arm_link_collision">
      <origin xyz="0.235 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.06" length="0.19"/></geometry>
    </collision>
  </link>

  <joint name="l_elbow_flex_joint" type="revolute">
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="l_upper_arm_link"/>
    <child link="l_elbow_flex_link"/>
    <limit lower="-2.3213" upper="0.0" effort="30" velocity="3.3"/>
    <safety_controller k_position="100" k_velocity="3" soft_lower_limit="-2.1213" soft_upper_limit="-0.15"/>
    <dynamics damping="1.0"/>
  </joint>

  <link name="l_elbow_flex_link">
    <inertial>
      <origin xyz="0.01014 0.00032 -0.01211" rpy="0 0 0"/>
      <mass value="1.90327"/>
      <inertia ixx="0.00346541989" ixy="0.00004066825" ixz="0.00043171614"
               iyy="0.00441606455" iyz="-0.00003968914" izz="0.00359156824"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.075" length="0.094"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <!-- elbow housing, cylinder along y (mesh bbox x [-0.080, 0.093], y +-0.047, z +-0.080) -->
    <collision name="l_elbow_flex_link_collision">
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.075" length="0.094"/></geometry>
    </collision>
  </link>

  <joint name="l_forearm_roll_joint" type="continuous">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <parent link="l_elbow_flex_link"/>
    <child link="l_forearm_roll_link"/>
    <limit effort="30" velocity="3.6"/>
    <safety_controller k_velocity="1"/>
    <dynamics damping="0.1"/>
  </joint>

  <!-- dummy link (0.1 kg); roll housing (mesh x [-0.025, 0.107], r 0.041): its collision cylinder closes the
       gap between the elbow and the forearm body -->
  <link name="l_forearm_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual>
      <origin xyz="0.041 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.041" length="0.131"/></geometry>
      <material name="pr2_dark"/>
    </visual>
    <collision name="l_forearm_roll_link_collision">
      <origin xyz="0.11 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.025" length="0.06"/></geometry>
    </collision>
  </link>

  <joint name="l_forearm_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="l_forearm_roll_link"/>
    <child link="l_forearm_link"/>
  </joint>

  <link name="l_forearm_link">
    <inertial>
      <origin xyz="0.18791 -0.00017 -0.00912" rpy="0 0 0"/>
      <mass value="2.57968"/>
      <inertia ixx="0.00364857222" ixy="0.00005215877" ixz="0.00071534842"
               iyy="0.01507736897" iyz="-0.0000131077" izz="0.01659310749"/>
    </inertial>
    <visual>
      <origin xyz="0.195 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.053" length="0.11"/></geometry>
      <material name="pr2_white"/>
    </visual>
    <!-- forearm body along x (mesh x [0.095, 0.357], section about +-0.06); it ends at x 0.25 because
         the folded palm sweeps the upper half of the section between there and the wrist -->
    <collision name="l_forearm_link_collision">
      <origin xyz="0.195 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.053" length="0.11"/></geometry>
    </collision>
    <!-- wrist end of the forearm, x [0.24, 0.321] (from inside the body cylinder to the wrist-flex
         axis): only the part of the section the hand never reaches. The hand folds towards +z, so
         the lower half is free; above the axis only a low cap is. A cylinder r 0.03 whose axis is
         0.023 below the forearm axis: its bottom is flush with the body cylinder (z -0.053), its
         top 7 mm above the axis. Together with the box below it closes the hole between the body
         cylinder and the wrist-flex cylinder, through which a 12 mm ring tube used to pass. Both
         stay >= 2.9 mm from the palm and fingers over every wrist roll, gripper opening and wrist
         flex that the body cylinder allows (models/pr2/README.md) -->
    <visual>
      <origin xyz="0.2805 0 -0.023" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.03" length="0.081"/></geometry>
      <material name="pr2_white"/>
    </visual>
    <collision name="l_forearm_link_wrist_collision">
      <origin xyz="0.2805 0 -0.023" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.03" length="0.081"/></geometry>
    </collision>
    <!-- ... and its sides: a box y +-0.045, z [-0.028, -0.002] (corners on the r 0.053 section).
         Its top is 2 mm below the axis: the palm passes just above it at oblique wrist rolls -->
    <visual>
      <origin xyz="0.2805 0 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.081 0.09 0.026"/></geometry>
      <material name="pr2_white"/>
    </visual>
    <collision name="l_forearm_link_wrist_sides_collision">
      <origin xyz="0.2805 0 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.081 0.09 0.026"/></geometry>
    </collision>
  </link>

  <joint name="l_wrist_flex_joint" type="revolute">
    <origin xyz="0.321 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="l_forearm_link"/>
    <child link="l_wrist_flex_link"/>
    <limit lower="-2.18" upper="0.0" effort="10" velocity="3.078"/>
    <safety_controller k_position="20" k_velocity="4" soft_lower_limit="-2.0" soft_upper_limit="-0.1"/>
    <dynamics damping="0.1"/>
  </joint>

  <link name="l_wrist_flex_link">
    <inertial>
      <origin xyz="-0.00157 0 -0.00075" rpy="0 0 0"/>
      <mass value="0.61402"/>
      <inertia ixx="0.00065165722" ixy="0.00000028864" ixz="0.00000303477"
               iyy="0.00019824443" iyz="-0.00000022645" izz="0.00064450498"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.04" length="0.042"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <!-- wrist flex housing, cylinder along y (mesh bbox x [-0.037, 0.028], y +-0.021, z [-0.041, 0.037]) -->
    <collision name="l_wrist_flex_link_collision">
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.04" length="0.042"/></geometry>
    </collision>
  </link>

  <joint name="l_wrist_roll_joint" type="continuous">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <parent link="l_wrist_flex_link"/>
    <child link="l_wrist_roll_link"/>
    <limit effort="10" velocity="3.6"/>
    <safety_controller k_velocity="2"/>
    <dynamics damping="0.1"/>
  </joint>

  <!-- dummy link (0.1 kg; "wrist roll masses are on gripper_palm"); its disk is covered by the
       wrist-flex and palm shapes: visual only -->
  <link name="l_wrist_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual>
      <origin xyz="0.03325 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.019" length="0.0169"/></geometry>
      <material name="pr2_dark"/>
    </visual>
  </link>

  <joint name="l_gripper_palm_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="l_wrist_roll_link"/>
    <child link="l_gripper_palm_link"/>
  </joint>

  <link name="l_gripper_palm_link">
    <inertial>
      <origin xyz="0.06623 0.00053 -0.00119" rpy="0 0 0"/>
      <mass value="0.58007"/>
      <inertia ixx="0.00035223921" ixy="-0.00001580476" ixz="-0.0000009175"
               iyy="0.00067741312" iyz="-0.00000059554" izz="0.00086563316"/>
    </inertial>
    <visual>
      <origin xyz="0.077 0 0" rpy="0 0 0"/>
      <geometry><box size="0.096 0.1 0.048"/></geometry>
      <material name="pr2_dark"/>
    </visual>
    <!-- palm (mesh bbox x [0.029, 0.125], y +-0.050, z +-0.024) -->
    <collision name="l_gripper_palm_link_collision">
      <origin xyz="0.077 0 0" rpy="0 0 0"/>
      <geometry><box size="0.096 0.1 0.048"/></geometry>
    </collision>
  </link>

  <!-- tool frame: 0.18 m ahead of the palm, between the fingertip pads -->
  <joint name="l_gripper_tool_joint" type="fixed">
    <origin xyz="0.18 0 0" rpy="0 0 0"/>
    <parent link="l_gripper_palm_link"/>
    <child link="l_gripper_tool_frame"/>
  </joint>

  <link name="l_gripper_tool_frame"/>

  <!-- fingers: the l finger joint is driven; the other three mimic it (x1, +0) -->
  <joint name="l_gripper_l_finger_joint" type="revolute">
    <origin xyz="0.07691 0.01 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <parent link="l_gripper_palm_link"/>
    <child link="l_gripper_l_finger_link"/>
    <limit lower="0.0" upper="0.548" effort="1000" velocity="0.5"/>
    <dynamics damping="0.02"/>
  </joint>

  <link name="l_gripper_l_finger_link">
    <inertial>
      <origin xyz="0.03598 0.0173 -0.00164" rpy="0 0 0"/>
      <mass value="0.17126"/>
      <inertia ixx="0.00007756198" ixy="0.00000149095" ixz="-0.00000983385"
               iyy="0.00019708305" iyz="-0.00000306125" izz="0.00018105446"/>
    </inertial>
    <visual>
      <origin xyz="0.05005 0.01125 0" rpy="0 0 0"/>
      <geometry><box size="0.0901 0.0375 0.055"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <!-- proximal finger (mesh bbox x [-0.009, 0.095], y [-0.009, 0.046], z +-0.028), trimmed at the pivot -->
    <collision name="l_gripper_l_finger_link_collision">
      <origin xyz="0.05005 0.01125 0" rpy="0 0 0"/>
      <geometry><box size="0.0901 0.0375 0.055"/></geometry>
    </collision>
  </link>

  <joint name="l_gripper_r_finger_joint" type="revolute">
    <origin xyz="0.07691 -0.01 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <parent link="l_gripper_palm_link"/>
    <child link="l_gripper_r_finger_link"/>
    <limit lower="0.0" upper="0.548" effort="1000" velocity="0.5"/>
    <dynamics damping="0.02"/>
    <mimic joint="l_gripper_l_finger_joint" multiplier="1" offset="0"/>
  </joint>

  <link name="l_gripper_r_finger_link">
    <inertial>
      <origin xyz="0.03576 -0.01736 -0.00095" rpy="0 0 0"/>
      <mass value="0.17389"/>
      <inertia ixx="0.0000773841" ixy="-0.00000209309" ixz="-0.00000836228"
               iyy="0.00019847383" iyz="0.0000024611" izz="0.00018106988"/>
    </inertial>
    <visual>
      <origin xyz="0.05005 -0.01125 0" rpy="0 0 0"/>
      <geometry><box size="0.0901 0.0375 0.055"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <collision name="l_gripper_r_finger_link_collision">
      <origin xyz="0.05005 -0.01125 0" rpy="0 0 0"/>
      <geometry><box size="0.0901 0.0375 0.055"/></geometry>
    </collision>
  </link>

  <joint name="l_gripper_l_finger_tip_joint" type="revolute">
    <origin xyz="0.09137 0.00495 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <parent link="l_gripper_l_finger_link"/>
    <child link="l_gripper_l_finger_tip_link"/>
    <limit lower="0.0" upper="0.548" effort="1000" velocity="0.5"/>
    <dynamics damping="0.001"/>
    <mimic joint="l_gripper_l_finger_joint" multiplier="1" offset="0"/>
  </joint>

  <link name="l_gripper_l_finger_tip_link">
    <inertial>
      <origin xyz="0.00423 0.00284 0" rpy="0 0 0"/>
      <mass value="0.04419"/>
      <inertia ixx="0.00000837047" ixy="0.00000583632" ixz="0"
               iyy="0.00000987067" iyz="0" izz="0.00001541768"/>
    </inertial>
    <visual>
      <origin xyz="0.014 -0.0108 0" rpy="0 0 0"/>
      <geometry><box size="0.034 0.01 0.02"/></geometry>
      <material name="pr2_dark"/>
    </visual>
    <visual>
      <origin xyz="0.0055 0.01155 0" rpy="0 0 0"/>
      <geometry><box size="0.051 0.0347 0.0224"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <!-- contact pad: inner face at y = -0.0158, x [-0.003, 0.031], z +-0.010 (34 mm x 20 mm) -->
    <collision name="l_gripper_l_finger_tip_pad">
      <origin xyz="0.014 -0.0108 0" rpy="0 0 0"/>
      <geometry><box size="0.034 0.01 0.02"/></geometry>
    </collision>
    <!-- tip body behind the pad (mesh bbox x [-0.026, 0.031], y [-0.016, 0.029], z +-0.011) -->
    <collision name="l_gripper_l_finger_tip_link_collision">
      <origin xyz="0.0055 0.01155 0" rpy="0 0 0"/>
      <geometry><box size="0.051 0.0347 0.0224"/></geometry>
    </collision>
  </link>

  <joint name="l_gripper_r_finger_tip_joint" type="revolute">
    <origin xyz="0.09137 -0.00495 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <parent link="l_gripper_r_finger_link"/>
    <child link="l_gripper_r_finger_tip_link"/>
    <limit lower="0.0" upper="0.548" effort="1000" velocity="0.5"/>
    <dynamics damping="0.001"/>
    <mimic joint="l_gripper_l_finger_joint" multiplier="1" offset="0"/>
  </joint>

  <link name="l_gripper_r_finger_tip_link">
    <inertial>
      <origin xyz="0.00423 -0.00284 0" rpy="0 0 0"/>
      <mass value="0.04419"/>
      <inertia ixx="0.00000837047" ixy="-0.00000583632" ixz="0"
               iyy="0.00000987067" iyz="0" izz="0.00001541768"/>
    </inertial>
    <visual>
      <origin xyz="0.014 0.0108 0" rpy="0 0 0"/>
      <geometry><box size="0.034 0.01 0.02"/></geometry>
      <material name="pr2_dark"/>
    </visual>
    <visual>
      <origin xyz="0.0055 -0.01155 0" rpy="0 0 0"/>
      <geometry><box size="0.051 0.0347 0.0224"/></geometry>
      <material name="pr2_grey"/>
    </visual>
    <!-- contact pad: inner face at y = +0.0158 -->
    <collision name="l_gripper_r_finger_tip_pad">
      <origin xyz="0.014 0.0108 0" rpy="0 0 0"/>
      <geometry><box size="0.034 0.01 0.02"/></geometry>
    </collision>
    <collision name="l_gripper_r_finger_tip_link_collision">
      <origin xyz="0.0055 -0.01155 0" rpy="0 0 0"/>
      <geometry><box size="0.051 0.0347 0.0224"/></geometry>
    </collision>
  </link>

</robot>
