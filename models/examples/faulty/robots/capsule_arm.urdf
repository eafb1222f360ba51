<?xml version="1.0"?>
<!-- A one-joint arm whose link uses <capsule>, which urdfdom drops without a word (LR610). -->
<robot name="capsule_arm">
  <link name="base"/>
  <link name="arm">
    <collision>
      <geometry><capsule radius="0.05" length="0.4"/></geometry>
    </collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
</robot>
