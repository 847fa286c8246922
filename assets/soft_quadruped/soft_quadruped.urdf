<?xml version="1.0"?>
<!-- The PneuNet soft quadruped of the MBRL walking seed (section 2.2.1, after Stokes et al.) as a
     pseudo-rigid-body model, written by us with primitive shapes; README.md gives every number's
     source or assumption. Torso frame: x forward, y left, z up; the legs point along the
     diagonals. Each leg: a sweep joint at its root (the sideways twist, about z), then two bend
     joints (about the leg's y: positive curls the tip down), 30 mm segments. The joints' springs
     and the chambers' torques are added by diagrams/soft_quadruped_loop.py from the scenario. -->
<robot name="soft_quadruped">
  <link name="torso">
    <inertial>
      <mass value="0.015"/>
      <!-- solid box 40 x 40 x 8 mm: m(b²+c²)/12, m(a²+b²)/12 -->
      <inertia ixx="2.08e-6" iyy="2.08e-6" izz="4.0e-6" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><box size="0.04 0.04 0.008"/></geometry>
      <material name="silicone"><color rgba="0.85 0.85 0.8 1"/></material></visual>
    <collision name="torso_pad_0"><origin xyz="0.016 0.016 0"/><geometry><sphere radius="0.004"/></geometry></collision>
    <collision name="torso_pad_1"><origin xyz="-0.016 0.016 0"/><geometry><sphere radius="0.004"/></geometry></collision>
    <collision name="torso_pad_2"><origin xyz="-0.016 -0.016 0"/><geometry><sphere radius="0.004"/></geometry></collision>
    <collision name="torso_pad_3"><origin xyz="0.016 -0.016 0"/><geometry><sphere radius="0.004"/></geometry></collision>
  </link>
  <!-- front_left leg, along 45 degrees -->
  <link name="front_left_root">
    <inertial><mass value="0.001"/>
      <!-- solid cube 10 mm: m a²/6 -->
      <inertia ixx="1.67e-8" iyy="1.67e-8" izz="1.67e-8" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="front_left_sweep" type="revolute">
    <parent link="torso"/><child link="front_left_root"/>
    <origin xyz="0.0200 0.0200 0" rpy="0 0 0.785398"/>
    <axis xyz="0 0 1"/><limit lower="-0.8" upper="0.8" effort="1" velocity="100"/>
    <dynamics damping="0.0005"/>
  </joint>
  <link name="front_left_inner">
    <inertial><origin xyz="0.015 0 0"/><mass value="0.004"/>
      <!-- solid box 30 x 15 x 8 mm -->
      <inertia ixx="9.63e-8" iyy="3.21e-7" izz="3.75e-7" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0.015 0 0"/><geometry><box size="0.03 0.015 0.008"/></geometry>
      <material name="silicone"><color rgba="0.85 0.85 0.8 1"/></material></visual>
    <collision name="front_left_inner_pad"><origin xyz="0.03 0 0"/><geometry><sphere radius="0.004"/></geometry></collision>
  </link>
  <joint name="front_left_bend_inner" type="revolute">
    <parent link="front_left_root"/><child link="front_left_inner"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-0.6" upper="1.4" effort="1" velocity="100"/>
    <dynamics damping="0.0005"/>
  </joint>
  <link name="front_left_outer">
    <inertial><origin xyz="0.015 0 0"/><mass value="0.004"/>
      <!-- solid box 30 x 15 x 8 mm -->
      <inertia ixx="9.63e-8" iyy="3.21e-7" izz="3.75e-7" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0.015 0 0"/><geometry><box size="0.03 0.015 0.008"/></geometry>
      <material name="silicone"><color rgba="0.85 0.85 0.8 1"/></material></visual>
    <collision name="front_left_outer_pad"><origin xyz="0.03 0 0"/><geometry><sphere radius="0.004"/></geometry></collision>
  </link>
  <joint name="front_left_bend_outer" type="revolute">
    <parent link="front_left_inner"/><child link="front_left_outer"/>
    <origin xyz="0.03 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-0.6" upper="1.4" effort="1" velocity="100"/>
    <dynamics damping="0.0005"/>
  </joint>
  <transmission type="SimpleTransmission"><joint name="front_left_sweep"/><actuator name="front_left_sweep_chambers"/></transmission>
  <transmission type="SimpleTransmission"><joint name="front_left_bend_inner"/><actuator name="front_left_bend_inner_chambers"/></transmission>
  <transmission type="SimpleTransmission"><joint name="front_left_bend_outer"/><actuator name="front_left_bend_outer_chambers"/></transmission>
  <!-- back_left leg, along 135 degrees -->
  <link name="back_left_root">
    <inertial><mass value="0.001"/>
      <!-- solid cube 10 mm: m a²/6 -->
      <inertia ixx="1.67e-8" iyy="1.67e-8" izz="1.67e-8" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="back_left_sweep" type="revolute">
    <parent link="torso"/><child link="back_left_root"/>
    <origin xyz="-0.0200 0.0200 0" rpy="0 0 2.356194"/>
    <axis xyz="0 0 1"/><limit lower="-0.8" upper="0.8" effort="1" velocity="100"/>
    <dynamics damping="0.0005"/>
  </joint>
  <link name="back_left_inner">
    <inertial><origin xyz="0.015 0 0"/><mass value="0.004"/>
      <!-- solid box 30 x 15 x 8 mm -->
      <inertia ixx="9.63e-8" iyy="3.21e-7" izz="3.75e-7" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0.015 0 0"/><geometry><box size="0.03 0.015 0.008"/></geometry>
      <material name="silicone"><color rgba="0.85 0.85 0.8 1"/></material></visual>
    <collision name="back_left_inner_pad"><origin xyz="0.03 0 0"/><geometry><sphere radius="0.004"/></geometry></collision>
  </link>
  <joint name="back_left_bend_inner" type="revolute">
    <parent link="back_left_root"/><child link="back_left_inner"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-0.6" upper="1.4" effort="1" velocity="100"/>
    <dynamics damping="0.0005"/>
  </joint>
  <link name="back_left_outer">
    <inertial><origin xyz="0.015 0 0"/><mass value="0.004"/>
      <!-- solid box 30 x 15 x 8 mm -->
      <inertia ixx="9.63e-8" iyy="3.21e-7" izz="3.75e-7" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0.015 0 0"/><geometry><box size="0.03 0.015 0.008"/></geometry>
      <material name="silicone"><color rgba="0.85 0.85 0.8 1"/></material></visual>
    <collision name="back_left_outer_pad"><origin xyz="0.03 0 0"/><geometry><sphere radius="0.004"/></geometry></collision>
  </link>
  <joint name="back_left_bend_outer" type="revolute">
    <parent link="back_left_inner"/><child link="back_left_outer"/>
    <origin xyz="0.03 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-0.6" upper="1.4" effort="1" velocity="100"/>
    <dynamics damping="0.0005"/>
  </joint>
  <transmission type="SimpleTransmission"><joint name="back_left_sweep"/><actuator name="back_left_sweep_chambers"/></transmission>
  <transmission type="SimpleTransmission"><joint name="back_left_bend_inner"/><actuator name="back_left_bend_inner_chambers"/></transmission>
  <transmission type="SimpleTransmission"><joint name="back_left_bend_outer"/><actuator name="back_left_bend_outer_chambers"/></transmission>
  <!-- back_right leg, along 225 degrees -->
  <link name="back_right_root">
    <inertial><mass value="0.001"/>
      <!-- solid cube 10 mm: m a²/6 -->
      <inertia ixx="1.67e-8" iyy="1.67e-8" izz="1.67e-8" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="back_right_sweep" type="revolute">
    <parent link="torso"/><child link="back_right_root"/>
    <origin xyz="-0.0200 -0.0200 0" rpy="0 0 3.926991"/>
    <axis xyz="0 0 1"/><limit lower="-0.8" upper="0.8" effort="1" velocity="100"/>
    <dynamics damping="0.0005"/>
  </joint>
  <link name="back_right_inner">
    <inertial><origin xyz="0.015 0 0"/><mass value="0.004"/>
      <!-- solid box 30 x 15 x 8 mm -->
      <inertia ixx="9.63e-8" iyy="3.21e-7" izz="3.75e-7" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0.015 0 0"/><geometry><box size="0.03 0.015 0.008"/></geometry>
      <material name="silicone"><color rgba="0.85 0.85 0.8 1"/></material></visual>
    <collision name="back_right_inner_pad"><origin xyz="0.03 0 0"/><geometry><sphere radius="0.004"/></geometry></collision>
  </link>
  <joint name="back_right_bend_inner" type="revolute">
    <parent link="back_right_root"/><child link="back_right_inner"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-0.6" upper="1.4" effort="1" velocity="100"/>
    <dynamics damping="0.0005"/>
  </joint>
  <link name="back_right_outer">
    <inertial><origin xyz="0.015 0 0"/><mass value="0.004"/>
      <!-- solid box 30 x 15 x 8 mm -->
      <inertia ixx="9.63e-8" iyy="3.21e-7" izz="3.75e-7" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0.015 0 0"/><geometry><box size="0.03 0.015 0.008"/></geometry>
      <material name="silicone"><color rgba="0.85 0.85 0.8 1"/></material></visual>
    <collision name="back_right_outer_pad"><origin xyz="0.03 0 0"/><geometry><sphere radius="0.004"/></geometry></collision>
  </link>
  <joint name="back_right_bend_outer" type="revolute">
    <parent link="back_right_inner"/><child link="back_right_outer"/>
    <origin xyz="0.03 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-0.6" upper="1.4" effort="1" velocity="100"/>
    <dynamics damping="0.0005"/>
  </joint>
  <transmission type="SimpleTransmission"><joint name="back_right_sweep"/><actuator name="back_right_sweep_chambers"/></transmission>
  <transmission type="SimpleTransmission"><joint name="back_right_bend_inner"/><actuator name="back_right_bend_inner_chambers"/></transmission>
  <transmission type="SimpleTransmission"><joint name="back_right_bend_outer"/><actuator name="back_right_bend_outer_chambers"/></transmission>
  <!-- front_right leg, along 315 degrees -->
  <link name="front_right_root">
    <inertial><mass value="0.001"/>
      <!-- solid cube 10 mm: m a²/6 -->
      <inertia ixx="1.67e-8" iyy="1.67e-8" izz="1.67e-8" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="front_right_sweep" type="revolute">
    <parent link="torso"/><child link="front_right_root"/>
    <origin xyz="0.0200 -0.0200 0" rpy="0 0 5.497787"/>
    <axis xyz="0 0 1"/><limit lower="-0.8" upper="0.8" effort="1" velocity="100"/>
    <dynamics damping="0.0005"/>
  </joint>
  <link name="front_right_inner">
    <inertial><origin xyz="0.015 0 0"/><mass value="0.004"/>
      <!-- solid box 30 x 15 x 8 mm -->
      <inertia ixx="9.63e-8" iyy="3.21e-7" izz="3.75e-7" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0.015 0 0"/><geometry><box size="0.03 0.015 0.008"/></geometry>
      <material name="silicone"><color rgba="0.85 0.85 0.8 1"/></material></visual>
    <collision name="front_right_inner_pad"><origin xyz="0.03 0 0"/><geometry><sphere radius="0.004"/></geometry></collision>
  </link>
  <joint name="front_right_bend_inner" type="revolute">
    <parent link="front_right_root"/><child link="front_right_inner"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-0.6" upper="1.4" effort="1" velocity="100"/>
    <dynamics damping="0.0005"/>
  </joint>
  <link name="front_right_outer">
    <inertial><origin xyz="0.015 0 0"/><mass value="0.004"/>
      <!-- solid box 30 x 15 x 8 mm -->
      <inertia ixx="9.63e-8" iyy="3.21e-7" izz="3.75e-7" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0.015 0 0"/><geometry><box size="0.03 0.015 0.008"/></geometry>
      <material name="silicone"><color rgba="0.85 0.85 0.8 1"/></material></visual>
    <collision name="front_right_outer_pad"><origin xyz="0.03 0 0"/><geometry><sphere radius="0.004"/></geometry></collision>
  </link>
  <joint name="front_right_bend_outer" type="revolute">
    <parent link="front_right_inner"/><child link="front_right_outer"/>
    <origin xyz="0.03 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-0.6" upper="1.4" effort="1" velocity="100"/>
    <dynamics damping="0.0005"/>
  </joint>
  <transmission type="SimpleTransmission"><joint name="front_right_sweep"/><actuator name="front_right_sweep_chambers"/></transmission>
  <transmission type="SimpleTransmission"><joint name="front_right_bend_inner"/><actuator name="front_right_bend_inner_chambers"/></transmission>
  <transmission type="SimpleTransmission"><joint name="front_right_bend_outer"/><actuator name="front_right_bend_outer_chambers"/></transmission>
</robot>
