<robot name="kanguera">
  <mujoco>
    <compiler fusestatic="false" discardvisual="false" boundmass="1e-12" boundinertia="1e-14" angle="radian"/>
  </mujoco>
  <link name="palm">
    <inertial>
      <origin xyz="0.03515 0 0" rpy="0 0 0"/>
      <mass value="0.15074710200000002"/>
      <inertia ixx="0.00009836361465826502" ixy="0" ixz="0" iyy="0.00006861417656890501" iyz="0" izz="0.00015391706230989002"/>
    </inertial>
    <visual>
      <origin xyz="0.03515 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.0703 0.0855 0.0228"/>
      </geometry>
      <material name="polyurethane">
        <color rgba="0.85 0.8 0.7 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0.03515 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.0703 0.0855 0.0228"/>
      </geometry>
    </collision>
  </link>
  <link name="A_abduction">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="A_roll2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="A_phalanx1">
    <inertial>
      <origin xyz="0.017005000000000003 0 0" rpy="0 0 0"/>
      <mass value="0.02141803297954612"/>
      <inertia ixx="0.000001391743783010907" ixy="0" ixz="0" iyy="0.000004755189024536479" iyz="0" izz="0.000004755189024536479"/>
    </inertial>
    <visual>
      <origin xyz="0.017005000000000003 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0114" length="0.04769"/>
      </geometry>
      <material name="polyurethane">
        <color rgba="0.85 0.8 0.7 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0.017005000000000003 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0114" length="0.04769"/>
      </geometry>
    </collision>
  </link>
  <link name="A_roll3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="A_phalanx2">
    <inertial>
      <origin xyz="0.012920000000000001 0 0" rpy="0 0 0"/>
      <mass value="0.011614471181914124"/>
      <inertia ixx="0.000000524103012083875" ixy="0" ixz="0" iyy="0.0000016043142601895468" iyz="0" izz="0.0000016043142601895468"/>
    </inertial>
    <visual>
      <origin xyz="0.012920000000000001 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.009500000000000001" length="0.03724"/>
      </geometry>
      <material name="polyurethane">
        <color rgba="0.85 0.8 0.7 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0.012920000000000001 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.009500000000000001" length="0.03724"/>
      </geometry>
    </collision>
  </link>
  <link name="A_roll4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="A_phalanx3">
    <inertial>
      <origin xyz="0.00988 0 0" rpy="0 0 0"/>
      <mass value="0.007583775621741679"/>
      <inertia ixx="0.00000027719647869418554" ixy="0" ixz="0" iyy="0.0000007081400413324137" iyz="0" izz="0.0000007081400413324137"/>
    </inertial>
    <visual>
      <origin xyz="0.00988 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.00855" length="0.03002"/>
      </geometry>
      <material name="polyurethane">
        <color rgba="0.85 0.8 0.7 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0.00988 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.00855" length="0.03002"/>
      </geometry>
    </collision>
  </link>
  <link name="A_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="B_abduction">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="B_roll2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="B_phalanx1">
    <inertial>
      <origin xyz="0.020045000000000004 0 0" rpy="0 0 0"/>
      <mass value="0.012719623669376868"/>
      <inertia ixx="0.00000046491814464531126" ixy="0" ixz="0" iyy="0.000002919609418636811" iyz="0" izz="0.000002919609418636811"/>
    </inertial>
    <visual>
      <origin xyz="0.020045000000000004 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.00855" length="0.050350000000000006"/>
      </geometry>
      <material name="polyurethane">
        <color rgba="0.85 0.8 0.7 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0.020045000000000004 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.00855" length="0.050350000000000006"/>
      </geometry>
    </collision>
  </link>
  <link name="B_roll3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="B_phalanx2">
    <inertial>
      <origin xyz="0.009025 0 0" rpy="0 0 0"/>
      <mass value="0.0054232469518815316"/>
      <inertia ixx="0.00000015662337197033864" ixy="0" ixz="0" iyy="0.0000004119357832165708" iyz="0" izz="0.0000004119357832165708"/>
    </inertial>
    <visual>
      <origin xyz="0.009025 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0076" length="0.02717"/>
      </geometry>
      <material name="polyurethane">
        <color rgba="0.85 0.8 0.7 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0.009025 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0076" length="0.02717"/>
      </geometry>
    </collision>
  </link>
  <link name="B_roll4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="B_phalanx3">
    <inertial>
      <origin xyz="0.0052250000000000005 0 0" rpy="0 0 0"/>
      <mass value="0.002816509261614175"/>
      <inertia ixx="0.00000006227654041086644" ixy="0" ixz="0" iyy="0.00000011086071493003763" iyz="0" izz="0.00000011086071493003763"/>
    </inertial>
    <visual>
      <origin xyz="0.0052250000000000005 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0066500000000000005" length="0.018430000000000002"/>
      </geometry>
      <material name="polyurethane">
        <color rgba="0.85 0.8 0.7 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0.0052250000000000005 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0066500000000000005" length="0.018430000000000002"/>
      </geometry>
    </collision>
  </link>
  <link name="B_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="C_abduction">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="C_roll2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="C_phalanx1">
    <inertial>
      <origin xyz="0.021185000000000002 0 0" rpy="0 0 0"/>
      <mass value="0.01329560662799016"/>
      <inertia ixx="0.0000004859710417613254" ixy="0" ixz="0" iyy="0.0000033119626454324926" iyz="0" izz="0.0000033119626454324926"/>
    </inertial>
    <visual>
      <origin xyz="0.021185000000000002 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.00855" length="0.05263"/>
      </geometry>
      <material name="polyurethane">
        <color rgba="0.85 0.8 0.7 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0.021185000000000002 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.00855" length="0.05263"/>
      </geometry>
    </collision>
  </link>
  <link name="C_roll3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="C_phalanx2">
    <inertial>
      <origin xyz="0.011590000000000001 0 0" rpy="0 0 0"/>
      <mass value="0.00644721665608294"/>
      <inertia ixx="0.00000018619561702767531" ixy="0" ixz="0" iyy="0.0000006536241972742353" iyz="0" izz="0.0000006536241972742353"/>
    </inertial>
    <visual>
      <origin xyz="0.011590000000000001 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0076" length="0.0323"/>
      </geometry>
      <material name="polyurethane">
        <color rgba="0.85 0.8 0.7 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0.011590000000000001 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0076" length="0.0323"/>
      </geometry>
    </collision>
  </link>
  <link name="C_roll4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="C_phalanx3">
    <inertial>
      <origin xyz="0.0062699999999999995 0 0" rpy="0 0 0"/>
      <mass value="0.003135907219116813"/>
      <inertia ixx="0.00000006933882849869665" ixy="0" ixz="0" iyy="0.000000144705889842382" iyz="0" izz="0.000000144705889842382"/>
    </inertial>
    <visual>
      <origin xyz="0.0062699999999999995 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0066500000000000005" length="0.02052"/>
      </geometry>
      <material name="polyurethane">
        <color rgba="0.85 0.8 0.7 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0.0062699999999999995 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0066500000000000005" length="0.02052"/>
      </geometry>
    </collision>
  </link>
  <link name="C_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="D_abduction">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="D_roll2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="D_phalanx1">
    <inertial>
      <origin xyz="0.019475000000000003 0 0" rpy="0 0 0"/>
      <mass value="0.012431632190070221"/>
      <inertia ixx="0.0000004543916960873042" ixy="0" ixz="0" iyy="0.0000027359241908611384" iyz="0" izz="0.0000027359241908611384"/>
    </inertial>
    <visual>
      <origin xyz="0.019475000000000003 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.00855" length="0.049210000000000004"/>
      </geometry>
      <material name="polyurethane">
        <color rgba="0.85 0.8 0.7 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0.019475000000000003 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.00855" length="0.049210000000000004"/>
      </geometry>
    </collision>
  </link>
  <link name="D_roll3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="D_phalanx2">
    <inertial>
      <origin xyz="0.011115000000000002 0 0" rpy="0 0 0"/>
      <mass value="0.006257592636786383"/>
      <inertia ixx="0.00000018071927535039075" ixy="0" ixz="0" iyy="0.0000006028682076141942" iyz="0" izz="0.0000006028682076141942"/>
    </inertial>
    <visual>
      <origin xyz="0.011115000000000002 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0076" length="0.03135"/>
      </geometry>
      <material name="polyurethane">
        <color rgba="0.85 0.8 0.7 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0.011115000000000002 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0076" length="0.03135"/>
      </geometry>
    </collision>
  </link>
  <link name="D_roll4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="D_phalanx3">
    <inertial>
      <origin xyz="0.006175 0 0" rpy="0 0 0"/>
      <mass value="0.003106871041162028"/>
      <inertia ixx="0.0000000686968023088939" ixy="0" ixz="0" iyy="0.00000014135652219315798" iyz="0" izz="0.00000014135652219315798"/>
    </inertial>
    <visual>
      <origin xyz="0.006175 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0066500000000000005" length="0.02033"/>
      </geometry>
      <material name="polyurethane">
        <color rgba="0.85 0.8 0.7 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0.006175 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0066500000000000005" length="0.02033"/>
      </geometry>
    </collision>
  </link>
  <link name="D_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="E_abduction">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="E_roll2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="E_phalanx1">
    <inertial>
      <origin xyz="0.014440000000000001 0 0" rpy="0 0 0"/>
      <mass value="0.009887707456194848"/>
      <inertia ixx="0.000000361408067158242" ixy="0" ixz="0" iyy="0.000001442984917359134" iyz="0" izz="0.000001442984917359134"/>
    </inertial>
    <visual>
      <origin xyz="0.014440000000000001 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.00855" length="0.03914"/>
      </geometry>
      <material name="polyurethane">
        <color rgba="0.85 0.8 0.7 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0.014440000000000001 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.00855" length="0.03914"/>
      </geometry>
    </collision>
  </link>
  <link name="E_roll3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="E_phalanx2">
    <inertial>
      <origin xyz="0.006555000000000002 0 0" rpy="0 0 0"/>
      <mass value="0.004437202051539435"/>
      <inertia ixx="0.0000001281463952484589" ixy="0" ixz="0" iyy="0.0000002468019480988288" iyz="0" izz="0.0000002468019480988288"/>
    </inertial>
    <visual>
      <origin xyz="0.006555000000000002 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0076" length="0.022230000000000003"/>
      </geometry>
      <material name="polyurethane">
        <color rgba="0.85 0.8 0.7 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0.006555000000000002 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0076" length="0.022230000000000003"/>
      </geometry>
    </collision>
  </link>
  <link name="E_roll4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="E_phalanx3">
    <inertial>
      <origin xyz="0.004845 0 0" rpy="0 0 0"/>
      <mass value="0.0027003645497950335"/>
      <inertia ixx="0.00000005970843565165544" ixy="0" ixz="0" iyy="0.00000010011520557428595" iyz="0" izz="0.00000010011520557428595"/>
    </inertial>
    <visual>
      <origin xyz="0.004845 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0066500000000000005" length="0.01767"/>
      </geometry>
      <material name="polyurethane">
        <color rgba="0.85 0.8 0.7 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0.004845 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.0066500000000000005" length="0.01767"/>
      </geometry>
    </collision>
  </link>
  <link name="E_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="A_theta1" type="revolute">
    <origin xyz="0.019000000000000003 0.028499999999999998 -0.0076" rpy="-1.0471975511965976 0.34906585039886595 0.7853981633974483"/>
    <parent link="palm"/>
    <child link="A_abduction"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5235987755982988" upper="0.5235987755982988" effort="2" velocity="6"/>
  </joint>
  <joint name="A_theta2_proximal" type="revolute">
    <origin xyz="0 0 0" rpy="0 -0 0"/>
    <parent link="A_abduction"/>
    <child link="A_roll2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.08726646259971647" upper="0.6108652381980153" effort="2" velocity="6"/>
  </joint>
  <joint name="A_theta2_distal" type="revolute">
    <origin xyz="0.01368 0 0" rpy="0 -0 0"/>
    <parent link="A_roll2"/>
    <child link="A_phalanx1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.08726646259971647" upper="0.6108652381980153" effort="2" velocity="6"/>
    <mimic joint="A_theta2_proximal" multiplier="1"/>
  </joint>
  <joint name="A_theta3_proximal" type="revolute">
    <origin xyz="0.03515 0 0" rpy="0 -0 0"/>
    <parent link="A_phalanx1"/>
    <child link="A_roll3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.08726646259971647" upper="0.5235987755982988" effort="2" velocity="6"/>
  </joint>
  <joint name="A_theta3_distal" type="revolute">
    <origin xyz="0.0114 0 0" rpy="0 -0 0"/>
    <parent link="A_roll3"/>
    <child link="A_phalanx2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.08726646259971647" upper="0.5235987755982988" effort="2" velocity="6"/>
    <mimic joint="A_theta3_proximal" multiplier="1"/>
  </joint>
  <joint name="A_theta4_proximal" type="revolute">
    <origin xyz="0.02641 0 0" rpy="0 -0 0"/>
    <parent link="A_phalanx2"/>
    <child link="A_roll4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1308996938995747" upper="0.6981317007977318" effort="2" velocity="6"/>
  </joint>
  <joint name="A_theta4_distal" type="revolute">
    <origin xyz="0.01026 0 0" rpy="0 -0 0"/>
    <parent link="A_roll4"/>
    <child link="A_phalanx3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1308996938995747" upper="0.6981317007977318" effort="2" velocity="6"/>
    <mimic joint="A_theta4_proximal" multiplier="1"/>
  </joint>
  <joint name="A_tip_fixed" type="fixed">
    <origin xyz="0.024890000000000002 0 0" rpy="0 -0 0"/>
    <parent link="A_phalanx3"/>
    <child link="A_tip"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="B_theta1" type="revolute">
    <origin xyz="0.07106 0.028499999999999998 0" rpy="0 -0 0.08726646259971647"/>
    <parent link="palm"/>
    <child link="B_abduction"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="2" velocity="6"/>
  </joint>
  <joint name="B_theta2_proximal" type="revolute">
    <origin xyz="0 0 0" rpy="0 -0 0"/>
    <parent link="B_abduction"/>
    <child link="B_roll2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.08726646259971647" upper="0.7853981633974483" effort="2" velocity="6"/>
  </joint>
  <joint name="B_theta2_distal" type="revolute">
    <origin xyz="0.01026 0 0" rpy="0 -0 0"/>
    <parent link="B_roll2"/>
    <child link="B_phalanx1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.08726646259971647" upper="0.7853981633974483" effort="2" velocity="6"/>
    <mimic joint="B_theta2_proximal" multiplier="1"/>
  </joint>
  <joint name="B_theta3_proximal" type="revolute">
    <origin xyz="0.04066 0 0" rpy="0 -0 0"/>
    <parent link="B_phalanx1"/>
    <child link="B_roll3"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.8726646259971648" effort="2" velocity="6"/>
  </joint>
  <joint name="B_theta3_distal" type="revolute">
    <origin xyz="0.00912 0 0" rpy="0 -0 0"/>
    <parent link="B_roll3"/>
    <child link="B_phalanx2"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.8726646259971648" effort="2" velocity="6"/>
    <mimic joint="B_theta3_proximal" multiplier="1"/>
  </joint>
  <joint name="B_theta4_proximal" type="revolute">
    <origin xyz="0.018619999999999998 0 0" rpy="0 -0 0"/>
    <parent link="B_phalanx2"/>
    <child link="B_roll4"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.5817764173314431" effort="2" velocity="6"/>
    <mimic joint="B_theta3_proximal" multiplier="0.6666666666666666"/>
  </joint>
  <joint name="B_theta4_distal" type="revolute">
    <origin xyz="0.007980000000000001 0 0" rpy="0 -0 0"/>
    <parent link="B_roll4"/>
    <child link="B_phalanx3"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.5817764173314431" effort="2" velocity="6"/>
    <mimic joint="B_theta3_proximal" multiplier="0.6666666666666666"/>
  </joint>
  <joint name="B_tip_fixed" type="fixed">
    <origin xyz="0.014440000000000001 0 0" rpy="0 -0 0"/>
    <parent link="B_phalanx3"/>
    <child link="B_tip"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="C_theta1" type="revolute">
    <origin xyz="0.07087 0.009500000000000001 0" rpy="0 -0 0"/>
    <parent link="palm"/>
    <child link="C_abduction"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="2" velocity="6"/>
  </joint>
  <joint name="C_theta2_proximal" type="revolute">
    <origin xyz="0 0 0" rpy="0 -0 0"/>
    <parent link="C_abduction"/>
    <child link="C_roll2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.08726646259971647" upper="0.7853981633974483" effort="2" velocity="6"/>
  </joint>
  <joint name="C_theta2_distal" type="revolute">
    <origin xyz="0.01026 0 0" rpy="0 -0 0"/>
    <parent link="C_roll2"/>
    <child link="C_phalanx1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.08726646259971647" upper="0.7853981633974483" effort="2" velocity="6"/>
    <mimic joint="C_theta2_proximal" multiplier="1"/>
  </joint>
  <joint name="C_theta3_proximal" type="revolute">
    <origin xyz="0.04294 0 0" rpy="0 -0 0"/>
    <parent link="C_phalanx1"/>
    <child link="C_roll3"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.8726646259971648" effort="2" velocity="6"/>
  </joint>
  <joint name="C_theta3_distal" type="revolute">
    <origin xyz="0.00912 0 0" rpy="0 -0 0"/>
    <parent link="C_roll3"/>
    <child link="C_phalanx2"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.8726646259971648" effort="2" velocity="6"/>
    <mimic joint="C_theta3_proximal" multiplier="1"/>
  </joint>
  <joint name="C_theta4_proximal" type="revolute">
    <origin xyz="0.02375 0 0" rpy="0 -0 0"/>
    <parent link="C_phalanx2"/>
    <child link="C_roll4"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.5817764173314431" effort="2" velocity="6"/>
    <mimic joint="C_theta3_proximal" multiplier="0.6666666666666666"/>
  </joint>
  <joint name="C_theta4_distal" type="revolute">
    <origin xyz="0.007980000000000001 0 0" rpy="0 -0 0"/>
    <parent link="C_roll4"/>
    <child link="C_phalanx3"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.5817764173314431" effort="2" velocity="6"/>
    <mimic joint="C_theta3_proximal" multiplier="0.6666666666666666"/>
  </joint>
  <joint name="C_tip_fixed" type="fixed">
    <origin xyz="0.01653 0 0" rpy="0 -0 0"/>
    <parent link="C_phalanx3"/>
    <child link="C_tip"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="D_theta1" type="revolute">
    <origin xyz="0.06384000000000001 -0.009500000000000001 0" rpy="0 0 -0.08726646259971647"/>
    <parent link="palm"/>
    <child link="D_abduction"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="2" velocity="6"/>
  </joint>
  <joint name="D_theta2_proximal" type="revolute">
    <origin xyz="0 0 0" rpy="0 -0 0"/>
    <parent link="D_abduction"/>
    <child link="D_roll2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.08726646259971647" upper="0.7853981633974483" effort="2" velocity="6"/>
  </joint>
  <joint name="D_theta2_distal" type="revolute">
    <origin xyz="0.01026 0 0" rpy="0 -0 0"/>
    <parent link="D_roll2"/>
    <child link="D_phalanx1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.08726646259971647" upper="0.7853981633974483" effort="2" velocity="6"/>
    <mimic joint="D_theta2_proximal" multiplier="1"/>
  </joint>
  <joint name="D_theta3_proximal" type="revolute">
    <origin xyz="0.03952 0 0" rpy="0 -0 0"/>
    <parent link="D_phalanx1"/>
    <child link="D_roll3"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.8726646259971648" effort="2" velocity="6"/>
  </joint>
  <joint name="D_theta3_distal" type="revolute">
    <origin xyz="0.00912 0 0" rpy="0 -0 0"/>
    <parent link="D_roll3"/>
    <child link="D_phalanx2"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.8726646259971648" effort="2" velocity="6"/>
    <mimic joint="D_theta3_proximal" multiplier="1"/>
  </joint>
  <joint name="D_theta4_proximal" type="revolute">
    <origin xyz="0.0228 0 0" rpy="0 -0 0"/>
    <parent link="D_phalanx2"/>
    <child link="D_roll4"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.5817764173314431" effort="2" velocity="6"/>
    <mimic joint="D_theta3_proximal" multiplier="0.6666666666666666"/>
  </joint>
  <joint name="D_theta4_distal" type="revolute">
    <origin xyz="0.007980000000000001 0 0" rpy="0 -0 0"/>
    <parent link="D_roll4"/>
    <child link="D_phalanx3"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.5817764173314431" effort="2" velocity="6"/>
    <mimic joint="D_theta3_proximal" multiplier="0.6666666666666666"/>
  </joint>
  <joint name="D_tip_fixed" type="fixed">
    <origin xyz="0.01634 0 0" rpy="0 -0 0"/>
    <parent link="D_phalanx3"/>
    <child link="D_tip"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="E_theta1" type="revolute">
    <origin xyz="0.056049999999999996 -0.026600000000000002 0" rpy="0 0 -0.17453292519943292"/>
    <parent link="palm"/>
    <child link="E_abduction"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="2" velocity="6"/>
  </joint>
  <joint name="E_theta2_proximal" type="revolute">
    <origin xyz="0 0 0" rpy="0 -0 0"/>
    <parent link="E_abduction"/>
    <child link="E_roll2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.08726646259971647" upper="0.7853981633974483" effort="2" velocity="6"/>
  </joint>
  <joint name="E_theta2_distal" type="revolute">
    <origin xyz="0.01026 0 0" rpy="0 -0 0"/>
    <parent link="E_roll2"/>
    <child link="E_phalanx1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.08726646259971647" upper="0.7853981633974483" effort="2" velocity="6"/>
    <mimic joint="E_theta2_proximal" multiplier="1"/>
  </joint>
  <joint name="E_theta3_proximal" type="revolute">
    <origin xyz="0.029449999999999997 0 0" rpy="0 -0 0"/>
    <parent link="E_phalanx1"/>
    <child link="E_roll3"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.8726646259971648" effort="2" velocity="6"/>
  </joint>
  <joint name="E_theta3_distal" type="revolute">
    <origin xyz="0.00912 0 0" rpy="0 -0 0"/>
    <parent link="E_roll3"/>
    <child link="E_phalanx2"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.8726646259971648" effort="2" velocity="6"/>
    <mimic joint="E_theta3_proximal" multiplier="1"/>
  </joint>
  <joint name="E_theta4_proximal" type="revolute">
    <origin xyz="0.013680000000000005 0 0" rpy="0 -0 0"/>
    <parent link="E_phalanx2"/>
    <child link="E_roll4"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.5817764173314431" effort="2" velocity="6"/>
    <mimic joint="E_theta3_proximal" multiplier="0.6666666666666666"/>
  </joint>
  <joint name="E_theta4_distal" type="revolute">
    <origin xyz="0.007980000000000001 0 0" rpy="0 -0 0"/>
    <parent link="E_roll4"/>
    <child link="E_phalanx3"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.5817764173314431" effort="2" velocity="6"/>
    <mimic joint="E_theta3_proximal" multiplier="0.6666666666666666"/>
  </joint>
  <joint name="E_tip_fixed" type="fixed">
    <origin xyz="0.013680000000000001 0 0" rpy="0 -0 0"/>
    <parent link="E_phalanx3"/>
    <child link="E_tip"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <material name="polyurethane">
    <color rgba="0.85 0.8 0.7 1"/>
  </material>
</robot>