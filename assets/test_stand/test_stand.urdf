<?xml version="1.0"?>
<!-- A single-joint test stand: a horizontal-axis motor swinging an arm with an end
     mass under gravity (numbers: README.md). -->
<robot name="test_stand" xmlns:drake="http://drake.mit.edu">
  <link name="stand">
    <visual><origin xyz="0 0.05 -0.2"/><geometry><box size="0.1 0.05 0.4"/></geometry></visual>
  </link>
  <link name="arm">
    <inertial>
      <origin xyz="0.15 0 0"/><mass value="2.0"/>
      <inertia ixx="0.002" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><origin xyz="0.15 0 0"/><geometry><box size="0.3 0.03 0.03"/></geometry></visual>
    <visual><origin xyz="0.3 0 0"/><geometry><sphere radius="0.04"/></geometry></visual>
  </link>
  <link name="tool"/>
  <joint name="stand_joint" type="revolute">
    <parent link="stand"/><child link="arm"/><axis xyz="0 1 0"/>
    <limit lower="-3.2" upper="3.2" velocity="6.0" effort="40.0"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="arm"/><child link="tool"/><origin xyz="0.3 0 0"/>
  </joint>
  <transmission name="stand_tr"><type>transmission_interface/SimpleTransmission</type>
    <joint name="stand_joint"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="stand_motor"><drake:rotor_inertia value="2.0e-5"/><drake:gear_ratio value="50"/></actuator>
  </transmission>
</robot>
