<?xml version="1.0"?>
<!--
  KUKA LBR iiwa 14 R820 for lightrocks verification.
  Kinematics: joint origins and axes follow the public iiwa14 descriptions (ROS iiwa_stack
  iiwa14.xacro; Drake manipulation/models/iiwa_description): J1 z 0.1575 m, J2 z 0.2025 m,
  J3 y 0.2045 m, J4 z 0.2155 m, J5 y 0.1845 m, J6 z 0.2155 m, J7 y 0.081 m, flange 0.045 m
  (flange 1.306 m above the base with all joints at zero). Position limits ±170°, ±120°, ±170°,
  ±120°, ±170°, ±120°, ±175°; velocity limits 85, 85, 100, 75, 130, 135, 135 °/s and torque
  limits 320, 320, 176, 176, 110, 40, 40 Nm from the KUKA LBR iiwa brochure (as tabulated in
  Drake's iiwa_description README).
  Collision geometry: one primitive per link (cylinders, a sphere at the wrist), sized to
  enclose the published link shapes; written for this toolkit, not taken from a vendor mesh.
-->
<robot name="iiwa14">
  <link name="iiwa_link_0">
    <collision>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.11" length="0.15"/></geometry>
    </collision>
  </link>
  <link name="iiwa_link_1">
    <collision>
      <origin xyz="0 0 0.10" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/>
    <child link="iiwa_link_1"/>
    <origin xyz="0 0 0.1575" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597284" upper="2.9670597284" effort="320" velocity="1.4835298642"/>
  </joint>
  <link name="iiwa_link_2">
    <collision>
      <origin xyz="0 0.10 0" rpy="1.570796326794897 0 0"/>
      <geometry><cylinder radius="0.08" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/>
    <child link="iiwa_link_2"/>
    <origin xyz="0 0 0.2025" rpy="1.570796326794897 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951024" upper="2.0943951024" effort="320" velocity="1.4835298642"/>
  </joint>
  <link name="iiwa_link_3">
    <collision>
      <origin xyz="0 0 0.105" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.21"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/>
    <child link="iiwa_link_3"/>
    <origin xyz="0 0.2045 0" rpy="1.570796326794897 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597284" upper="2.9670597284" effort="176" velocity="1.7453292520"/>
  </joint>
  <link name="iiwa_link_4">
    <collision>
      <origin xyz="0 0.09 0" rpy="1.570796326794897 0 0"/>
      <geometry><cylinder radius="0.07" length="0.18"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/>
    <child link="iiwa_link_4"/>
    <origin xyz="0 0 0.2155" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951024" upper="2.0943951024" effort="176" velocity="1.3089969390"/>
  </joint>
  <link name="iiwa_link_5">
    <collision>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.16"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/>
    <child link="iiwa_link_5"/>
    <origin xyz="0 0.1845 0" rpy="-1.570796326794897 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597284" upper="2.9670597284" effort="110" velocity="2.2689280276"/>
  </joint>
  <link name="iiwa_link_6">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/>
    <child link="iiwa_link_6"/>
    <origin xyz="0 0 0.2155" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951024" upper="2.0943951024" effort="40" velocity="2.3561944902"/>
  </joint>
  <link name="iiwa_link_7">
    <collision>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.06"/></geometry>
    </collision>
  </link>
  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/>
    <child link="iiwa_link_7"/>
    <origin xyz="0 0.081 0" rpy="-1.570796326794897 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0543261910" upper="3.0543261910" effort="40" velocity="2.3561944902"/>
  </joint>
  <link name="iiwa_link_ee"/>
  <joint name="iiwa_joint_ee" type="fixed">
    <parent link="iiwa_link_7"/>
    <child link="iiwa_link_ee"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>
</robot>
