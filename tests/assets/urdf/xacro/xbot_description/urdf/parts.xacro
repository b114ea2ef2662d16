<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <!-- a box link of the given length along z, 0.5 kg -->
  <xacro:macro name="box_link" params="name length">
    <link name="${name}">
      <inertial>
        <origin xyz="0 0 ${length / 2}"/>
        <mass value="0.5"/>
        <inertia ixx="${0.5 * (0.0016 + length * length) / 12}" ixy="0" ixz="0"
                 iyy="${0.5 * (0.0016 + length * length) / 12}" iyz="0" izz="${0.5 * 0.0032 / 12}"/>
      </inertial>
      <collision>
        <origin xyz="0 0 ${length / 2}"/>
        <geometry><box size="0.04 0.04 ${length}"/></geometry>
      </collision>
    </link>
  </xacro:macro>
</robot>
