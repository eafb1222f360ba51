<?xml version="1.0"?>
<!-- A three-joint arm with a two-finger hand, for the loader tests: a revolute shoulder, two
     continuous joints (one with a velocity limit, one without), relative mesh paths into
     ../meshes, a mimic finger, a visual-only base and a camera with a mass but no collision. -->
<robot name="arm_hand">
  <link name="base">
    <visual><geometry><cylinder radius="0.1" length="0.1"/></geometry></visual>
  </link>
  <link name="link1">
    <collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="link2">
    <collision><origin xyz="0 0 0.15"/><geometry><box size="0.05 0.05 0.3"/></geometry></collision>
  </link>
  <link name="link3">
    <visual><geometry><mesh filename="../meshes/visual/not_shipped.dae"/></geometry></visual>
    <collision><geometry><mesh filename="../meshes/tetra.stl" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="flange"/>
  <link name="hand">
    <collision><origin xyz="0 0 0.02"/><geometry><box size="0.04 0.12 0.04"/></geometry></collision>
  </link>
  <link name="left_finger">
    <collision><geometry><mesh filename="../meshes/finger.obj" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="right_finger">
    <collision><geometry><mesh filename="../meshes/finger.obj" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="tcp"/>
  <link name="camera">
    <inertial><mass value="0.2"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
  </link>

  <joint name="j1" type="revolute">
    <parent link="base"/><child link="link1"/><origin xyz="0 0 0.05"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="100" velocity="1.5"/>
  </joint>
  <joint name="j2" type="continuous">
    <parent link="link1"/><child link="link2"/><origin xyz="0 0 0.2"/><axis xyz="0 1 0"/>
    <limit effort="50" velocity="2.5"/>
  </joint>
  <joint name="j3" type="continuous">
    <parent link="link2"/><child link="link3"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="flange_joint" type="fixed">
    <parent link="link3"/><child link="flange"/><origin xyz="0 0 0.01"/>
  </joint>
  <joint name="hand_joint" type="fixed">
    <parent link="flange"/><child link="hand"/>
  </joint>
  <joint name="finger_joint1" type="prismatic">
    <parent link="hand"/><child link="left_finger"/><origin xyz="0 0.01 0.04"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <joint name="finger_joint2" type="prismatic">
    <parent link="hand"/><child link="right_finger"/><origin xyz="0 -0.01 0.04"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    <mimic joint="finger_joint1" multiplier="1" offset="0"/>
  </joint>
  <joint name="tcp_joint" type="fixed">
    <parent link="hand"/><child link="tcp"/><origin xyz="0 0 0.1"/>
  </joint>
  <joint name="camera_joint" type="fixed">
    <parent link="hand"/><child link="camera"/><origin xyz="0.03 0 0.02"/>
  </joint>
</robot>
