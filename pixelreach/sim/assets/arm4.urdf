<?xml version="1.0"?>
<!--
  The Udacity Deep RL arm (its gazebo-arm.world; see docs/original.md), rebuilt from its
  numbers. All link frames sit on their joint pivot; geometry offsets are the world-frame
  distances from that pivot at zero joint angles. Masses and inertias are the original's
  (links without an <inertial> there get SDF's default mass 1, I = diag(1)).
  The meshes of the gripper are replaced by their measured bounding boxes.
  arm4.urdf: arm.urdf plus a wrist. The "wrist" joint pitches the gripper about +y, like joint1
  and joint2, at link2's far end: 0.66 m above joint2 (z = 1.67 at rest), the top face of link2,
  inside the gripper base's lower half (the original's boxes overlap there by 0.04 m). The
  gripper's links hang from that pivot, so their offsets are 0.66 m shorter than in arm.urdf;
  at wrist = 0 every box is where arm.urdf has it.
-->
<robot name="udacity_arm4">
  <material name="base_grey"><color rgba="0.35 0.35 0.38 1"/></material>
  <material name="arm_orange"><color rgba="0.95 0.55 0.10 1"/></material>
  <material name="hub_dark"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="gripper_blue"><color rgba="0.15 0.30 0.90 1"/></material>
  <material name="middle_red"><color rgba="0.90 0.10 0.10 1"/></material>

  <link name="world"/>

  <!-- base: 0.4 x 0.4 x 0.2 box on the ground, turns about z when env.dof=3 -->
  <joint name="base" type="revolute">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.75" upper="0.75" effort="100" velocity="2"/>
  </joint>
  <link name="base">
    <inertial><origin xyz="0 0 0.1"/><mass value="10"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.1"/><geometry><box size="0.4 0.4 0.2"/></geometry>
      <material name="base_grey"/></visual>
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.4 0.4 0.2"/></geometry></collision>
  </link>

  <!-- joint1: pivot at z = 0.30, about +y (positive tilts the arm toward +x, the tube) -->
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="joint1"/>
    <origin xyz="0 0 0.30"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.75" upper="2.0" effort="100" velocity="2"/>
  </joint>
  <link name="joint1">
    <inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.1" length="0.15"/></geometry>
      <material name="hub_dark"/></visual>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.1" length="0.15"/></geometry></collision>
  </link>

  <joint name="link1-joint1" type="fixed">
    <parent link="joint1"/>
    <child link="link1"/>
  </joint>
  <link name="link1">
    <inertial><origin xyz="0 0 0.36"/><mass value="0.25"/>
      <inertia ixx="0.083" iyy="0.083" izz="0.083" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.36"/><geometry><box size="0.1 0.1 0.6"/></geometry>
      <material name="arm_orange"/></visual>
    <collision><origin xyz="0 0 0.36"/><geometry><box size="0.1 0.1 0.6"/></geometry></collision>
  </link>

  <!-- joint2: pivot at z = 1.01 (0.71 above joint1), about +y -->
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="joint2"/>
    <origin xyz="0 0 0.71"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.75" upper="2.0" effort="100" velocity="2"/>
  </joint>
  <link name="joint2">
    <inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.1" length="0.15"/></geometry>
      <material name="hub_dark"/></visual>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.1" length="0.15"/></geometry></collision>
  </link>

  <joint name="link2-joint2" type="fixed">
    <parent link="joint2"/>
    <child link="link2"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0 0 0.36"/><mass value="0.2"/>
      <inertia ixx="0.083" iyy="0.083" izz="0.083" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.36"/><geometry><box size="0.1 0.1 0.6"/></geometry>
      <material name="arm_orange"/></visual>
    <collision><origin xyz="0 0 0.36"/><geometry><box size="0.1 0.1 0.6"/></geometry></collision>
  </link>

  <!-- wrist: pivot at z = 1.67 (0.66 above joint2, link2's top face), about +y -->
  <joint name="wrist" type="revolute">
    <parent link="link2"/>
    <child link="gripperbase"/>
    <origin xyz="0 0 0.66"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="100" velocity="2"/>
  </joint>
  <link name="gripperbase">
    <inertial><origin xyz="0 0 0.01"/><mass value="0.3"/>
      <inertia ixx="0.0001" iyy="0.0002" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.01"/><geometry><box size="0.15 0.2 0.1"/></geometry>
      <material name="gripper_blue"/></visual>
    <collision><origin xyz="0 0 0.01"/><geometry><box size="0.15 0.2 0.1"/></geometry></collision>
  </link>

  <!-- gripper_middle: the thin 0.01 x 0.01 x 0.07 probe at y = 0, centre z = 1.77 -->
  <joint name="gripper_middle" type="fixed">
    <parent link="gripperbase"/>
    <child link="gripper_middle"/>
  </joint>
  <link name="gripper_middle">
    <inertial><origin xyz="0 0 0.1"/><mass value="1"/>
      <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.1"/><geometry><box size="0.01 0.01 0.07"/></geometry>
      <material name="middle_red"/></visual>
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.01 0.01 0.07"/></geometry></collision>
  </link>

  <!-- fingers: 0.05 x 0.025 x 0.15 at |y| 0.064-0.089, z 1.73-1.88; they straddle the tube -->
  <joint name="gripper_left" type="fixed">
    <parent link="gripperbase"/>
    <child link="gripper_left"/>
  </joint>
  <link name="gripper_left">
    <inertial><origin xyz="0 -0.0765 0.135"/><mass value="0.1"/>
      <inertia ixx="0.0002" iyy="0.0002" izz="0.00003" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 -0.0765 0.135"/><geometry><box size="0.05 0.025 0.15"/></geometry>
      <material name="gripper_blue"/></visual>
    <collision><origin xyz="0 -0.0765 0.135"/><geometry><box size="0.05 0.025 0.15"/></geometry></collision>
  </link>

  <joint name="gripper_right" type="fixed">
    <parent link="gripperbase"/>
    <child link="gripper_right"/>
  </joint>
  <link name="gripper_right">
    <inertial><origin xyz="0 0.0765 0.135"/><mass value="0.1"/>
      <inertia ixx="0.0002" iyy="0.0002" izz="0.00003" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0.0765 0.135"/><geometry><box size="0.05 0.025 0.15"/></geometry>
      <material name="gripper_blue"/></visual>
    <collision><origin xyz="0 0.0765 0.135"/><geometry><box size="0.05 0.025 0.15"/></geometry></collision>
  </link>
</robot>
