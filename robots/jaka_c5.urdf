<?xml version="1.0"?>
<!-- JAKA C5, written for fieldtree from Table 4 of the RRT+APF paper read in the
     modified (Craig) DH convention. Every link frame here IS the modified-DH frame i,
     so this file and fieldtree_kinematics::jaka_c5::chain() agree exactly.
     version="1.2" so that urdf-rs keeps the acceleration limits (older versions drop them).
     Where each number comes from: robots/jaka_c5.md. Units: m, rad, s. -->
<robot name="jaka_c5" version="1.2">
  <link name="base_link">
    <!-- base housing from the mounting face up to 0.09 m (below the J1 module) -->
    <collision>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.09"/></geometry>
    </collision>
  </link>
  <link name="link1">
    <!-- J1 module, vertical, reaching down to the base housing -->
    <collision>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><capsule radius="0.065" length="0.04"/></geometry>
    </collision>
    <!-- J2 module, along the joint 2 axis (-y of this frame) -->
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><capsule radius="0.065" length="0.12"/></geometry>
    </collision>
  </link>
  <link name="link2">
    <!-- upper arm, joint 2 axis to joint 3 axis along x (a2) -->
    <collision>
      <origin xyz="0.215415 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.055" length="0.43083"/></geometry>
    </collision>
  </link>
  <link name="link3">
    <!-- forearm, joint 3 axis to joint 4 axis along x (a3) -->
    <collision>
      <origin xyz="0.184475 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.045" length="0.36895"/></geometry>
    </collision>
  </link>
  <link name="link4">
    <!-- wrist 1 along the joint 4 axis, spanning the offset d4 back to the forearm end -->
    <collision>
      <origin xyz="0 0 0.057095" rpy="0 0 0"/>
      <geometry><capsule radius="0.045" length="0.11419"/></geometry>
    </collision>
    <!-- wrist 1 to the joint 5 frame (d5 along -y) -->
    <collision>
      <origin xyz="0 -0.05689 0" rpy="1.5707963267948966 0 0"/>
      <geometry><capsule radius="0.045" length="0.11378"/></geometry>
    </collision>
  </link>
  <link name="link5">
    <!-- wrist 2 to the flange (d6 along +y) -->
    <collision>
      <origin xyz="0 0.05333 0" rpy="1.5707963267948966 0 0"/>
      <geometry><capsule radius="0.045" length="0.10666"/></geometry>
    </collision>
  </link>
  <link name="link6">
    <!-- tool flange disc, 80 mm across, 20 mm thick, behind the flange face -->
    <collision>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1184" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="4.71238898038469" velocity="3.14" acceleration="12.566370614359172" jerk="125.66370614359172"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.48" upper="4.62" velocity="3.14" acceleration="12.566370614359172" jerk="125.66370614359172"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.43083 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" velocity="3.14" acceleration="12.566370614359172" jerk="125.66370614359172"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.36895 0 -0.11419" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.48" upper="4.62" velocity="3.14" acceleration="12.566370614359172" jerk="125.66370614359172"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 -0.11378 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="4.71238898038469" velocity="3.14" acceleration="12.566370614359172" jerk="125.66370614359172"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0.10666 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="4.71238898038469" velocity="3.14" acceleration="12.566370614359172" jerk="125.66370614359172"/>
  </joint>
</robot>
