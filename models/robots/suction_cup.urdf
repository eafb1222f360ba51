<?xml version="1.0"?>
<!--
  A single vacuum suction cup on a straight holder, written for this toolkit: a body of 50 mm
  diameter and 80 mm length on the flange (vacuum generator and valve), and a bellows cup of
  40 mm diameter and 20 mm height below it. The root link is mounted on the robot's flange; the
  cup's face, 100 mm from the flange, is the TCP. The tool has no moving joints.
-->
<robot name="suction_cup">
  <link name="cup_body">
    <collision>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.08"/></geometry>
    </collision>
  </link>
  <link name="cup">
    <collision>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="cup_joint" type="fixed">
    <parent link="cup_body"/>
    <child link="cup"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
  </joint>
</robot>
