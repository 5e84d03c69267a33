<?xml version="1.0"?>

<!--
  Test fixture: the LWR-4 of ../lwr4.urdf (the same joints and inertias) with visual and
  collision geometry on some links, for the log's 3D scene: link_1 a box (its material by
  name), link_2 a cylinder (an inline colour), link_3 a sphere, link_4 a mesh by reference,
  link_5 collision geometry only (a box); the other links have none (capsules).
-->
<robot name="kuka_lwr4_visuals">
  <material name="grey">
    <color rgba="0.5 0.5 0.5 1"/>
  </material>
  <!-- arm base -->
  <link name="link_0">
    <inertial>
      <origin xyz="-0.000638499331014356 5.02538509694617e-06 0.0482289968116927" rpy="0 0 0"/>
      <mass value="1.21032454350876"/>
      <inertia ixx="0.00262560565710656" ixy="-5.2754950052563e-07" ixz="3.77940202490646e-05" iyy="0.00280724642508563" iyz="-2.56972470148208e-07" izz="0.00306998250407766"/>
    </inertial>
  </link>
  <!-- joint_0: +/-170 deg, 112.5 deg/s -->
  <joint name="joint_0" type="revolute">
    <parent link="link_0"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.102" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="200" velocity="1.9634954084936207"/>
  </joint>
  <link name="link_1">
    <visual>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.1 0.12 0.2"/></geometry>
      <material name="grey"/>
    </visual>
    <inertial>
      <origin xyz="-6.33965437334127e-08 0.0233273473346096 0.118146290406178" rpy="0 0 0"/>
      <mass value="2.30339938771869"/>
      <inertia ixx="0.0156081163626041" ixy="5.97319920503909e-08" ixz="-1.64780770629425e-07" iyy="0.0153467542173805" iyz="0.00319168949093809" izz="0.00440736079943446"/>
    </inertial>
  </link>
  <!-- joint_1: +/-120 deg, 112.5 deg/s -->
  <joint name="joint_1" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0 0.2085" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="200" velocity="1.9634954084936207"/>
  </joint>
  <link name="link_2">
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.18"/></geometry>
      <material name="orange"><color rgba="1 0.5 0 1"/></material>
    </visual>
    <inertial>
      <origin xyz="1.26774962153076e-06 -0.032746486541291 0.0736556727355962" rpy="0 0 0"/>
      <mass value="2.30343543179071"/>
      <inertia ixx="0.0142348526057094" ixy="-3.73763310100809e-08" ixz="1.70703603169075e-07" iyy="0.0141319978448755" iyz="0.00228090337255746" izz="0.00424792208583136"/>
    </inertial>
  </link>
  <!-- joint_2: +/-170 deg, 112.5 deg/s -->
  <joint name="joint_2" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 0 0.1915" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="100" velocity="1.9634954084936207"/>
  </joint>
  <link name="link_3">
    <visual>
      <geometry><sphere radius="0.07"/></geometry>
    </visual>
    <inertial>
      <origin xyz="-1.40921289121243e-06 -0.0233297626126898 0.11815047247629" rpy="0 0 0"/>
      <mass value="2.30342143971329"/>
      <inertia ixx="0.0156098024078732" ixy="4.75479645197283e-08" ixz="1.17852233217589e-07" iyy="0.0153476851366831" iyz="-0.00319215869825882" izz="0.0044071430916942"/>
    </inertial>
  </link>
  <!-- joint_3: +/-120 deg, 112.5 deg/s -->
  <joint name="joint_3" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 0.2085" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="100" velocity="1.9634954084936207"/>
  </joint>
  <link name="link_4">
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 1.5707963267948966"/>
      <geometry><mesh filename="meshes/link_4.stl" scale="0.001 0.001 0.001"/></geometry>
    </visual>
    <inertial>
      <origin xyz="1.12239473548659e-07 0.0327442387470235 0.073658815701594" rpy="0 0 0"/>
      <mass value="2.30343586527606"/>
      <inertia ixx="0.0142336552604204" ixy="-5.89296043886227e-08" ixz="-1.568273589226e-07" iyy="0.0141315528954361" iyz="-0.00228056254422505" izz="0.00424816761410708"/>
    </inertial>
  </link>
  <!-- joint_4: +/-170 deg, 180 deg/s -->
  <joint name="joint_4" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 0 0.1915" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="100" velocity="3.141592653589793"/>
  </joint>
  <link name="link_5">
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.2"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-6.00824789920296e-07 0.0207751869661564 0.0862053948486382" rpy="0 0 0"/>
      <mass value="1.60059828363332"/>
      <inertia ixx="0.00880806620496216" ixy="1.22820321842462e-07" ixz="-5.66844221164893e-08" iyy="0.00813520145401624" iyz="0.00261443543508601" izz="0.00359712267754715"/>
    </inertial>
  </link>
  <!-- joint_5: +/-120 deg, 112.5 deg/s -->
  <joint name="joint_5" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0 0 0.1985" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="30" velocity="1.9634954084936207"/>
  </joint>
  <link name="link_6">
    <inertial>
      <origin xyz="-2.64519244286276e-08 -0.00451753627467652 -0.00295324741635017" rpy="0 0 0"/>
      <mass value="1.49302436988808"/>
      <inertia ixx="0.00298541138330797" ixy="-3.97658663154265e-09" ixz="-1.71667243685877e-09" iyy="0.00299834927882566" iyz="-2.53647350791604e-05" izz="0.00323627047307316"/>
    </inertial>
  </link>
  <!-- joint_6: +/-170 deg, 112.5 deg/s -->
  <joint name="joint_6" type="revolute">
    <parent link="link_6"/>
    <child link="link_7"/>
    <origin xyz="0 0 0.078" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="30" velocity="1.9634954084936207"/>
  </joint>
  <!-- flange -->
  <link name="link_7">
    <inertial>
      <origin xyz="0 0 -0.015814675599801" rpy="0 0 0"/>
      <mass value="0.108688241139613"/>
      <inertia ixx="4.17908737998876e-05" ixy="0" ixz="0" iyy="4.17908737998876e-05" iyz="0" izz="7.00756879151782e-05"/>
    </inertial>
  </link>
  <!-- Tool frame {E}: coincides with the flange (link_7 frame). -->
  <joint name="tool_joint" type="fixed">
    <parent link="link_7"/>
    <child link="tool"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
