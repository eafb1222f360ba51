<?xml version="1.0"?>
<robot name="gripper">
  <link name="gripper_base">
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry>
        <box size="0.04 0.14 0.04"/>
      </geometry>
    </collision>
  </link>
  <link name="left_finger">
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry>
        <box size="0.02 0.01 0.06"/>
      </geometry>
    </collision>
  </link>
  <link name="right_finger">
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry>
        <box size="0.02 0.01 0.06"/>
      </geometry>
    </collision>
  </link>

  <joint name="left_finger_joint" type="fixed">
    <parent link="gripper_base"/>
    <child link="left_finger"/>
    <origin xyz="0 0.03 0.04" rpy="0 0 0"/>
  </joint>
  <joint name="right_finger_joint" type="fixed">
    <parent link="gripper_base"/>
    <child link="right_finger"/>
    <origin xyz="0 -0.03 0.04" rpy="0 0 0"/>
  </joint>
</robot>
