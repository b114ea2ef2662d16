<?xml version="1.0"?>
<!-- A xacro test robot: arguments, properties, a macro and an include found with $(find). -->
<robot name="xbot" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="prefix" default="left_"/>
  <xacro:arg name="arm_length" default="0.3"/>
  <xacro:property name="prefix" value="$(arg prefix)"/>
  <xacro:property name="arm_length" value="$(arg arm_length)"/>
  <xacro:include filename="$(find xbot_description)/urdf/parts.xacro"/>

  <xacro:box_link name="${prefix}base" length="0.1"/>
  <xacro:box_link name="${prefix}arm" length="${arm_length}"/>
  <xacro:box_link name="${prefix}hand" length="0.05"/>
  <joint name="${prefix}shoulder" type="revolute">
    <parent link="${prefix}base"/>
    <child link="${prefix}arm"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="2" velocity="3"/>
  </joint>
  <joint name="${prefix}wrist" type="fixed">
    <parent link="${prefix}arm"/>
    <child link="${prefix}hand"/>
    <origin xyz="0 0 ${arm_length}"/>
  </joint>
</robot>
