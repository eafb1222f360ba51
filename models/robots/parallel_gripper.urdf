<?xml version="1.0"?>
<!--
  A parallel-jaw gripper like the Weiss Robotics WSG 50: 110 mm stroke (each finger moves
  55 mm), fingers 16 x 75 x 20 mm. Body dimensions approximate the WSG 50 datasheet
  (about 146 x 50 x 72 mm); written for this toolkit. The root link is mounted on the robot's
  flange; the fingers' prismatic joints are at their open limit during verification, and the
  box between the open fingers is the grasp zone.
-->
<robot name="parallel_gripper">
  <link name="gripper_base">
    <collision>
      <origin xyz="0 0 0.036" rpy="0 0 0"/>
      <geometry><box size="0.146 0.05 0.072"/></geometry>
    </collision>
  </link>
  <link name="finger_left">
    <collision>
      <origin xyz="0 0 0.0375" rpy="0 0 0"/>
      <geometry><box size="0.016 0.02 0.075"/></geometry>
    </collision>
  </link>
  <link name="finger_right">
    <collision>
      <origin xyz="0 0 0.0375" rpy="0 0 0"/>
      <geometry><box size="0.016 0.02 0.075"/></geometry>
    </collision>
  </link>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="gripper_base"/>
    <child link="finger_left"/>
    <origin xyz="-0.008 0 0.072" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.055" effort="80" velocity="0.42"/>
  </joint>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="gripper_base"/>
    <child link="finger_right"/>
    <origin xyz="0.008 0 0.072" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.055" effort="80" velocity="0.42"/>
  </joint>
</robot>
