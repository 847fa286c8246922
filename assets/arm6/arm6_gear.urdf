<?xml version="1.0"?>
<!--
  arm6_gear: arm6 (arm6.urdf, the same arm) with the gear stage's sun gear on its
  flange in place of the probe; only the tool differs from arm6.urdf. The sun's pins
  and hub (collision and visual) are registered by diagrams/gear_stage.py from the
  scenario's `gear` parameters, so that they always mesh with its planets.
  arm6: a six-joint arm of the UR5e class, written for drakeloop.
  Kinematics from Universal Robots' published UR5e DH parameters, link masses and
  centres of mass from the same page; inertias, rotor inertias and shapes are our
  own estimates. Every number's origin is in README.md next to this file.

  Link frames: link i is DH frame (i-1) turned by q_i about its z axis, so each joint
  origin carries the previous link's fixed DH transform Tz(d) Tx(a) Rx(alpha), and
  each inertial origin is the published centre of mass (given in DH frame i) mapped
  into link i's frame.
-->
<robot name="arm6" xmlns:drake="http://drake.mit.edu">
  <material name="ur_grey"><color rgba="0.75 0.76 0.78 1"/></material>
  <material name="ur_blue"><color rgba="0.20 0.45 0.70 1"/></material>
  <material name="probe_black"><color rgba="0.12 0.12 0.12 1"/></material>
  <material name="peg_steel"><color rgba="0.6 0.62 0.66 1"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.03"/>
      <mass value="4.0"/>
      <inertia ixx="0.00443" ixy="0" ixz="0" iyy="0.00443" iyz="0" izz="0.0072"/>
    </inertial>
    <visual><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.075" length="0.06"/></geometry><material name="ur_grey"/></visual>
    <collision><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.075" length="0.06"/></geometry></collision>
  </link>

  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 -0.00193 0.13689"/>
      <mass value="3.761"/>
      <inertia ixx="0.01044" ixy="0" ixz="0" iyy="0.01044" iyz="0" izz="0.00677"/>
    </inertial>
    <visual><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.06" length="0.13"/></geometry><material name="ur_blue"/></visual>
    <visual><origin xyz="0 0 0.1625" rpy="1.5708 0 0"/><geometry><cylinder radius="0.06" length="0.14"/></geometry><material name="ur_grey"/></visual>
    <collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.06" length="0.13"/></geometry></collision>
  </link>

  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.2125 0 0.11336"/>
      <mass value="8.058"/>
      <inertia ixx="0.01175" ixy="0" ixz="0" iyy="0.12716" iyz="0" izz="0.12716"/>
    </inertial>
    <visual><origin xyz="-0.2125 0 0.138" rpy="0 1.5708 0"/><geometry><cylinder radius="0.054" length="0.425"/></geometry><material name="ur_grey"/></visual>
    <visual><origin xyz="-0.425 0 0.138"/><geometry><cylinder radius="0.06" length="0.12"/></geometry><material name="ur_blue"/></visual>
    <collision><origin xyz="-0.2125 0 0.138" rpy="0 1.5708 0"/><geometry><cylinder radius="0.054" length="0.3"/></geometry></collision>
  </link>

  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.2422 0 0.0265"/>
      <mass value="2.846"/>
      <inertia ixx="0.002277" ixy="0" ixz="0" iyy="0.03758" iyz="0" izz="0.03758"/>
    </inertial>
    <visual><origin xyz="-0.196 0 0.02" rpy="0 1.5708 0"/><geometry><cylinder radius="0.04" length="0.392"/></geometry><material name="ur_grey"/></visual>
    <collision><origin xyz="-0.196 0 0.02" rpy="0 1.5708 0"/><geometry><cylinder radius="0.04" length="0.28"/></geometry></collision>
  </link>

  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 -0.01634 0.1315"/>
      <mass value="1.37"/>
      <inertia ixx="0.002338" ixy="0" ixz="0" iyy="0.002338" iyz="0" izz="0.001387"/>
    </inertial>
    <visual><origin xyz="0 0 0.1333" rpy="1.5708 0 0"/><geometry><cylinder radius="0.045" length="0.12"/></geometry><material name="ur_blue"/></visual>
    <collision><origin xyz="0 0 0.1333" rpy="1.5708 0 0"/><geometry><cylinder radius="0.045" length="0.12"/></geometry></collision>
  </link>

  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0.01634 0.0979"/>
      <mass value="1.3"/>
      <inertia ixx="0.002218" ixy="0" ixz="0" iyy="0.002218" iyz="0" izz="0.001316"/>
    </inertial>
    <visual><origin xyz="0 0 0.0997" rpy="1.5708 0 0"/><geometry><cylinder radius="0.045" length="0.11"/></geometry><material name="ur_grey"/></visual>
    <collision><origin xyz="0 0 0.0997" rpy="1.5708 0 0"/><geometry><cylinder radius="0.045" length="0.11"/></geometry></collision>
  </link>

  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 0.098441"/>
      <mass value="0.365"/>
      <inertia ixx="0.000233" ixy="0" ixz="0" iyy="0.000233" iyz="0" izz="0.00037"/>
    </inertial>
    <visual><origin xyz="0 0 0.08"/><geometry><cylinder radius="0.045" length="0.04"/></geometry><material name="ur_blue"/></visual>
    <collision><origin xyz="0 0 0.08"/><geometry><cylinder radius="0.045" length="0.04"/></geometry></collision>
  </link>

  <!-- The sun gear tool of the insertion task's gear stage, in place of the probe.
       Its frame is the flange frame, which is also the force-torque sensor frame S.
       Mass and inertia: the peg's (a flange adapter, a shaft and a small gear). -->
  <link name="sun_gear">
    <inertial>
      <origin xyz="0 0 0.045"/>
      <mass value="0.25"/>
      <inertia ixx="0.000163" ixy="0" ixz="0" iyy="0.000163" iyz="0" izz="0.0000313"/>
    </inertial>
    <visual><origin xyz="0 0 0.01"/><geometry><cylinder radius="0.025" length="0.02"/></geometry><material name="probe_black"/></visual>
    <visual><origin xyz="0 0 0.035"/><geometry><cylinder radius="0.006" length="0.03"/></geometry><material name="peg_steel"/></visual>
  </link>

  <!-- Tool centre point: the centre of the sun gear's bottom face. -->
  <link name="tcp"/>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" velocity="3.1416" effort="150"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.1625" rpy="1.5708 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" velocity="3.1416" effort="150"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.1416" upper="3.1416" velocity="3.1416" effort="150"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="-0.3922 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" velocity="3.1416" effort="28"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 0 0.1333" rpy="1.5708 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" velocity="3.1416" effort="28"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0 0.0997" rpy="-1.5708 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" velocity="3.1416" effort="28"/>
  </joint>
  <joint name="ft_sensor_joint" type="fixed">
    <parent link="wrist_3_link"/><child link="sun_gear"/>
    <origin xyz="0 0 0.0996" rpy="0 0 0"/>
  </joint>
  <joint name="tcp_joint" type="fixed">
    <parent link="sun_gear"/><child link="tcp"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
  </joint>

  <!-- Reflected rotor inertia = rotor_inertia * gear_ratio^2 (see README.md). -->
  <transmission name="shoulder_pan_tr"><type>transmission_interface/SimpleTransmission</type>
    <joint name="shoulder_pan_joint"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="shoulder_pan"><drake:rotor_inertia value="4.5e-5"/><drake:gear_ratio value="101"/></actuator></transmission>
  <transmission name="shoulder_lift_tr"><type>transmission_interface/SimpleTransmission</type>
    <joint name="shoulder_lift_joint"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="shoulder_lift"><drake:rotor_inertia value="4.5e-5"/><drake:gear_ratio value="101"/></actuator></transmission>
  <transmission name="elbow_tr"><type>transmission_interface/SimpleTransmission</type>
    <joint name="elbow_joint"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="elbow"><drake:rotor_inertia value="4.5e-5"/><drake:gear_ratio value="101"/></actuator></transmission>
  <transmission name="wrist_1_tr"><type>transmission_interface/SimpleTransmission</type>
    <joint name="wrist_1_joint"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="wrist_1"><drake:rotor_inertia value="1.5e-5"/><drake:gear_ratio value="101"/></actuator></transmission>
  <transmission name="wrist_2_tr"><type>transmission_interface/SimpleTransmission</type>
    <joint name="wrist_2_joint"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="wrist_2"><drake:rotor_inertia value="1.5e-5"/><drake:gear_ratio value="101"/></actuator></transmission>
  <transmission name="wrist_3_tr"><type>transmission_interface/SimpleTransmission</type>
    <joint name="wrist_3_joint"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="wrist_3"><drake:rotor_inertia value="1.5e-5"/><drake:gear_ratio value="101"/></actuator></transmission>

  <!-- The arm does not collide with itself; its shapes collide with the world. -->
  <drake:collision_filter_group name="arm_links">
    <drake:member link="base_link"/><drake:member link="shoulder_link"/>
    <drake:member link="upper_arm_link"/><drake:member link="forearm_link"/>
    <drake:member link="wrist_1_link"/><drake:member link="wrist_2_link"/>
    <drake:member link="wrist_3_link"/><drake:member link="sun_gear"/>
    <drake:ignored_collision_filter_group name="arm_links"/>
  </drake:collision_filter_group>
</robot>
