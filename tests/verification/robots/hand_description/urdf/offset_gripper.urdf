<?xml version="1.0"?>
<!-- A parallel gripper whose left finger is nearly closed at its upper limit (like the WSG-50
     description): both fingers move along +x; they are farthest apart with the left one at its
     lower limit and the right one at its upper limit. -->
<robot name="offset_gripper">
  <link name="palm">
    <collision><origin xyz="0 0 0.02"/><geometry><box size="0.14 0.04 0.04"/></geometry></collision>
  </link>
  <link name="left">
    <collision><origin xyz="0 0 0.03"/><geometry><box size="0.01 0.02 0.06"/></geometry></collision>
  </link>
  <link name="right">
    <collision><origin xyz="0 0 0.03"/><geometry><box size="0.01 0.02 0.06"/></geometry></collision>
  </link>
  <joint name="left_joint" type="prismatic">
    <parent link="palm"/><child link="left"/><origin xyz="0 0 0.04"/><axis xyz="1 0 0"/>
    <limit lower="-0.05" upper="-0.002" effort="10" velocity="0.1"/>
  </joint>
  <joint name="right_joint" type="prismatic">
    <parent link="palm"/><child link="right"/><origin xyz="0 0 0.04"/><axis xyz="1 0 0"/>
    <limit lower="0.002" upper="0.05" effort="10" velocity="0.1"/>
  </joint>
</robot>
