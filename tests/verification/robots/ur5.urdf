<?xml version="1.0"?>
<!--
  A UR5 as its DH table gives it, for lightrocks IK tests and benchmarks.
  Standard DH (Denavit-Hartenberg) parameters of the Universal Robots UR5 as Universal Robots
  publishes them: d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465,
  d6 = 0.0823 m, alpha = 90°, 0, 0, 90°, -90°, 0. Each joint i turns about z of its link frame,
  placed at the previous link's Tz(d) Tx(a) Rx(alpha). All joints ±2π. Collision geometry: one
  cylinder (or sphere) per link along its DH offsets, written for this toolkit (tests and
  benchmarks of the IK only).
  The wrist is not spherical: axes 4 and 6 cross axis 5 d5 apart, so the closed-form solver
  (verification/internal/ik_closed_form.h) does not apply and the numerical search solves it.
-->
<robot name="ur5">
  <link name="base_link">
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.05"/></geometry>
    </collision>
  </link>
  <link name="shoulder_link">
    <collision>
      <origin xyz="0 0 0.044580" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.08916"/></geometry>
    </collision>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.14159265"/>
  </joint>
  <link name="upper_arm_link">
    <collision>
      <origin xyz="-0.212500 0 0.000000" rpy="0 1.570796326794897 0"/>
      <geometry><cylinder radius="0.05" length="0.42500"/></geometry>
    </collision>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.089159" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.14159265"/>
  </joint>
  <link name="forearm_link">
    <collision>
      <origin xyz="-0.196125 0 0.000000" rpy="0 1.570796326794897 0"/>
      <geometry><cylinder radius="0.05" length="0.39225"/></geometry>
    </collision>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.14159265"/>
  </joint>
  <link name="wrist_1_link">
    <collision>
      <origin xyz="0 0 0.054575" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.10915"/></geometry>
    </collision>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.14159265"/>
  </joint>
  <link name="wrist_2_link">
    <collision>
      <origin xyz="0 0 0.047325" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.09465"/></geometry>
    </collision>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.10915" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.14159265"/>
  </joint>
  <link name="wrist_3_link">
    <collision>
      <origin xyz="0 0 0.041150" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.08230"/></geometry>
    </collision>
  </link>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.14159265"/>
  </joint>
  <link name="tool0"/>
  <joint name="wrist_3_link-tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0823" rpy="0 0 0"/>
  </joint>
</robot>
