<?xml version="1.0"?>
<!-- EMPS: one prismatic axis (cart on a rail driven by a ball screw), the nominal
     model of the gap workflow: design mass 95 kg, no friction, no offset.
     Numbers: see README.md. -->
<robot name="emps">
  <link name="rail">
    <visual><origin xyz="0.1 0 -0.03"/><geometry><box size="0.5 0.06 0.02"/></geometry></visual>
  </link>
  <link name="cart">
    <inertial><mass value="95.0"/><inertia ixx="1.0" iyy="1.0" izz="1.0" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><box size="0.08 0.08 0.04"/></geometry></visual>
  </link>
  <joint name="cart_joint" type="prismatic">
    <parent link="rail"/><child link="cart"/><axis xyz="1 0 0"/>
    <limit lower="-0.05" upper="0.3" velocity="0.5" effort="351.5"/>
  </joint>
</robot>
