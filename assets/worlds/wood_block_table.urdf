<?xml version="1.0"?>
<!--
  A table with a wooden block on it, for the 1-D contact experiment. The table top is
  the world's z = 0 plane, where the arm's base stands. The block's contact stiffness
  and dissipation given here are defaults: a scenario overrides them (see README.md).
-->
<robot name="wood_block_table" xmlns:drake="http://drake.mit.edu">
  <link name="world"/>
  <link name="table">
    <inertial><mass value="30"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><origin xyz="0.2 0 -0.025"/><geometry><box size="1.4 1.0 0.05"/></geometry>
      <material name="table_grey"><color rgba="0.55 0.55 0.58 1"/></material></visual>
    <collision name="table_top"><origin xyz="0.2 0 -0.025"/><geometry><box size="1.4 1.0 0.05"/></geometry>
      <drake:proximity_properties>
        <drake:point_contact_stiffness value="1.0e6"/>
        <drake:hunt_crossley_dissipation value="10.0"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <link name="wood_block">
    <inertial><mass value="2.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><box size="0.2 0.2 0.1"/></geometry>
      <material name="wood"><color rgba="0.72 0.53 0.33 1"/></material></visual>
    <collision name="wood_block_top"><geometry><box size="0.2 0.2 0.1"/></geometry>
      <drake:proximity_properties>
        <drake:point_contact_stiffness value="1.0e5"/>
        <drake:hunt_crossley_dissipation value="10.0"/>
        <drake:mu_dynamic value="0.4"/>
        <drake:mu_static value="0.5"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <joint name="table_weld" type="fixed"><parent link="world"/><child link="table"/><origin xyz="0 0 0"/></joint>
  <joint name="block_weld" type="fixed"><parent link="table"/><child link="wood_block"/><origin xyz="0.45 0.13 0.05"/></joint>
</robot>
