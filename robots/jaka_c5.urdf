<?xml version="1.0"?>
<!-- JAKA C5, written for fieldtree from Table 4 of the RRT+APF paper read in the
     modified (Craig) DH convention. Every link frame here IS the modified-DH frame i,
     so this file and fieldtree_kinematics::jaka_c5::chain() agree exactly.
     version="1.2" so that urdf-rs keeps the acceleration limits (older versions drop them).
     Collision: capsules fitted to JAKA's published meshes (jaka_description), each written in
     standard URDF as a <cylinder> between two <sphere>s of the same radius (their union is
     the capsule exactly); fieldtree-arm reassembles them. Allowed self-contacts:
     robots/jaka_c5.srdf. Where each number comes from: robots/jaka_c5.md. Units: m, rad, s. -->
<robot name="jaka_c5" version="1.2">
  <link name="base_link">
    <!-- disc: z-cylinder z 0 ... 0.040, r 0.085 -->
    <collision name="base_link_disc">
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.085" length="0.04"/></geometry>
    </collision>
    <!-- cable boss: capsule p0 (0.099, -0.008, 0.019) p1 (0.099, 0.007, 0.019) r 0.017 -->
    <collision name="base_link_cable_boss_cylinder">
      <origin xyz="0.099 -0.0005 0.019" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.017" length="0.015"/></geometry>
    </collision>
    <collision name="base_link_cable_boss_sphere0">
      <origin xyz="0.099 -0.008 0.019" rpy="0 0 0"/>
      <geometry><sphere radius="0.017"/></geometry>
    </collision>
    <collision name="base_link_cable_boss_sphere1">
      <origin xyz="0.099 0.007 0.019" rpy="0 0 0"/>
      <geometry><sphere radius="0.017"/></geometry>
    </collision>
  </link>
  <link name="link1">
    <!-- J1 module: capsule p0 (0, 0, -0.017) p1 (0, 0.002, 0.011) r 0.087 -->
    <collision name="link1_J1_module_cylinder">
      <origin xyz="0 0.001 -0.003" rpy="-0.07130746478529032 0 0"/>
      <geometry><cylinder radius="0.087" length="0.0280713376952364"/></geometry>
    </collision>
    <collision name="link1_J1_module_sphere0">
      <origin xyz="0 0 -0.017" rpy="0 0 0"/>
      <geometry><sphere radius="0.087"/></geometry>
    </collision>
    <collision name="link1_J1_module_sphere1">
      <origin xyz="0 0.002 0.011" rpy="0 0 0"/>
      <geometry><sphere radius="0.087"/></geometry>
    </collision>
  </link>
  <link name="link2">
    <!-- shoulder hub: capsule p0 (0.001, 0, -0.155) p1 (0, 0, -0.127) r 0.088 -->
    <collision name="link2_shoulder_hub_cylinder">
      <origin xyz="0.0005 0 -0.141" rpy="0 -0.03569911267932397 0"/>
      <geometry><cylinder radius="0.088" length="0.028017851452243798"/></geometry>
    </collision>
    <collision name="link2_shoulder_hub_sphere0">
      <origin xyz="0.001 0 -0.155" rpy="0 0 0"/>
      <geometry><sphere radius="0.088"/></geometry>
    </collision>
    <collision name="link2_shoulder_hub_sphere1">
      <origin xyz="0 0 -0.127" rpy="0 0 0"/>
      <geometry><sphere radius="0.088"/></geometry>
    </collision>
    <!-- tube: capsule p0 (0.073, 0, -0.144) p1 (0.357, 0, -0.144) r 0.061 -->
    <collision name="link2_tube_cylinder">
      <origin xyz="0.215 0 -0.144" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.061" length="0.284"/></geometry>
    </collision>
    <collision name="link2_tube_sphere0">
      <origin xyz="0.073 0 -0.144" rpy="0 0 0"/>
      <geometry><sphere radius="0.061"/></geometry>
    </collision>
    <collision name="link2_tube_sphere1">
      <origin xyz="0.357 0 -0.144" rpy="0 0 0"/>
      <geometry><sphere radius="0.061"/></geometry>
    </collision>
    <!-- elbow hub: capsule p0 (0.428, 0, -0.156) p1 (0.43, 0, -0.127) r 0.087 -->
    <collision name="link2_elbow_hub_cylinder">
      <origin xyz="0.429 0 -0.1415" rpy="0 0.06885648930104467 0"/>
      <geometry><cylinder radius="0.087" length="0.029068883707497262"/></geometry>
    </collision>
    <collision name="link2_elbow_hub_sphere0">
      <origin xyz="0.428 0 -0.156" rpy="0 0 0"/>
      <geometry><sphere radius="0.087"/></geometry>
    </collision>
    <collision name="link2_elbow_hub_sphere1">
      <origin xyz="0.43 0 -0.127" rpy="0 0 0"/>
      <geometry><sphere radius="0.087"/></geometry>
    </collision>
  </link>
  <link name="link3">
    <!-- elbow hub: capsule p0 (0, 0, -0.055) p1 (0.038, 0.001, -0.018) r 0.061 -->
    <collision name="link3_elbow_hub_cylinder">
      <origin xyz="0.019 0.0005 -0.0365" rpy="-0.018852271215750897 0.7987307066915939 0"/>
      <geometry><cylinder radius="0.061" length="0.05304714883949938"/></geometry>
    </collision>
    <collision name="link3_elbow_hub_sphere0">
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <geometry><sphere radius="0.061"/></geometry>
    </collision>
    <collision name="link3_elbow_hub_sphere1">
      <origin xyz="0.038 0.001 -0.018" rpy="0 0 0"/>
      <geometry><sphere radius="0.061"/></geometry>
    </collision>
    <!-- tube: capsule p0 (0.317, 0, -0.001) p1 (0.094, -0.001, 0.008) r 0.042 -->
    <collision name="link3_tube_cylinder">
      <origin xyz="0.2055 -0.0005 0.0035" rpy="0.0044806273222415885 -1.5304594734978103 0"/>
      <geometry><cylinder radius="0.042" length="0.2231837807727076"/></geometry>
    </collision>
    <collision name="link3_tube_sphere0">
      <origin xyz="0.317 0 -0.001" rpy="0 0 0"/>
      <geometry><sphere radius="0.042"/></geometry>
    </collision>
    <collision name="link3_tube_sphere1">
      <origin xyz="0.094 -0.001 0.008" rpy="0 0 0"/>
      <geometry><sphere radius="0.042"/></geometry>
    </collision>
    <!-- wrist hub: capsule p0 (0.369, 0, -0.023) p1 (0.361, -0.003, 0.014) r 0.062 -->
    <collision name="link3_wrist_hub_cylinder">
      <origin xyz="0.365 -0.0015 -0.0045" rpy="0.07908450935703297 -0.21293834957939733 0"/>
      <geometry><cylinder radius="0.062" length="0.03797367509209505"/></geometry>
    </collision>
    <collision name="link3_wrist_hub_sphere0">
      <origin xyz="0.369 0 -0.023" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
    </collision>
    <collision name="link3_wrist_hub_sphere1">
      <origin xyz="0.361 -0.003 0.014" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
    </collision>
  </link>
  <link name="link4">
    <!-- wrist 1: capsule p0 (0, -0.025, 0) p1 (0, 0.013, 0.003) r 0.06 -->
    <collision name="link4_wrist_1_cylinder">
      <origin xyz="0 -0.006 0.0015" rpy="-1.4920123658057538 0 0"/>
      <geometry><cylinder radius="0.06" length="0.03811823710509183"/></geometry>
    </collision>
    <collision name="link4_wrist_1_sphere0">
      <origin xyz="0 -0.025 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision name="link4_wrist_1_sphere1">
      <origin xyz="0 0.013 0.003" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <link name="link5">
    <!-- wrist 2: capsule p0 (0, -0.032, -0.004) p1 (0, 0.03, -0.004) r 0.059 -->
    <collision name="link5_wrist_2_cylinder">
      <origin xyz="0 -0.001 -0.004" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.059" length="0.062"/></geometry>
    </collision>
    <collision name="link5_wrist_2_sphere0">
      <origin xyz="0 -0.032 -0.004" rpy="0 0 0"/>
      <geometry><sphere radius="0.059"/></geometry>
    </collision>
    <collision name="link5_wrist_2_sphere1">
      <origin xyz="0 0.03 -0.004" rpy="0 0 0"/>
      <geometry><sphere radius="0.059"/></geometry>
    </collision>
  </link>
  <link name="link6">
    <!-- flange: capsule p0 (0, 0, -0.024) p1 (0, 0, -0.024) r 0.044 -->
    <collision name="link6_flange_sphere0">
      <origin xyz="0 0 -0.024" rpy="0 0 0"/>
      <geometry><sphere radius="0.044"/></geometry>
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
