<?xml version="1.0"?>
<!-- The magnetic crawler of the crawler-DRL seed (section 4.2), written by us with
     primitive shapes; see README.md for where every number comes from. Base frame:
     x forward, y left, z up (away from the surface it drives on). -->
<robot name="crawler">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.06"/>
      <mass value="6.3"/>
      <!-- solid box 0.35 x 0.35 x 0.2 m: m(b²+c²)/12, ... -->
      <inertia ixx="0.0853" iyy="0.0853" izz="0.1286" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.06"/>
      <geometry><box size="0.35 0.35 0.2"/></geometry>
      <material name="orange"><color rgba="0.9 0.5 0.1 1"/></material>
    </visual>
  </link>
  <link name="left_wheel">
    <inertial>
      <mass value="0.25"/>
      <!-- solid cylinder r 0.025, length 0.055 about its axis (y): m r²/2 -->
      <inertia ixx="0.000102" iyy="0.0000781" izz="0.000102" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.025" length="0.055"/></geometry>
      <material name="black"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
  </link>
  <link name="right_wheel">
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="0.000102" iyy="0.0000781" izz="0.000102" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.025" length="0.055"/></geometry>
      <material name="black"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
  </link>
  <link name="caster_swivel">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="0.00002" iyy="0.00002" izz="0.00002" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="caster_wheel">
    <inertial>
      <mass value="0.1"/>
      <!-- solid cylinder r 0.02, length 0.04 -->
      <inertia ixx="0.0000233" iyy="0.00002" izz="0.0000233" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.02" length="0.04"/></geometry>
      <material name="grey"><color rgba="0.4 0.4 0.4 1"/></material>
    </visual>
    <collision>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base"/><child link="left_wheel"/>
    <origin xyz="0 0.07 -0.03"/>
    <axis xyz="0 1 0"/>
    <limit effort="2.0" velocity="8.0"/>
  </joint>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base"/><child link="right_wheel"/>
    <origin xyz="0 -0.07 -0.03"/>
    <axis xyz="0 1 0"/>
    <limit effort="2.0" velocity="8.0"/>
  </joint>
  <joint name="caster_swivel_joint" type="continuous">
    <parent link="base"/><child link="caster_swivel"/>
    <origin xyz="-0.13 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="caster_wheel_joint" type="continuous">
    <parent link="caster_swivel"/><child link="caster_wheel"/>
    <origin xyz="-0.02 0 -0.035"/>
    <axis xyz="0 1 0"/>
  </joint>
  <transmission type="SimpleTransmission">
    <joint name="left_wheel_joint"/>
    <actuator name="left_wheel_motor"/>
  </transmission>
  <transmission type="SimpleTransmission">
    <joint name="right_wheel_joint"/>
    <actuator name="right_wheel_motor"/>
  </transmission>
</robot>
