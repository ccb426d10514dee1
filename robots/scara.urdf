<?xml version="1.0"?>
<!-- SCARA of the PI2-KCCA paper, kinematics only (docs/design.md §5): q1 and q2 turn
     about z with link lengths l1 = l2 = 0.10 m, q3 rolls the tool about its own vertical
     axis (the tool point stays put), q4 slides the tool down (along -z). At q = 0 the
     tool point, the origin of tool0, is at (0.20, 0, 0) m in base_link.
     The paper gives no joint limits; these are the project's choice, wide enough for
     every configuration of the paper's SCARA experiment. -->
<robot name="scara">
  <link name="base_link"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="tool_roll_link"/>
  <link name="tool0"/>

  <joint name="q1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="3.0" effort="0"/>
  </joint>

  <joint name="q2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.10 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" velocity="3.0" effort="0"/>
  </joint>

  <joint name="q3" type="revolute">
    <parent link="link2"/>
    <child link="tool_roll_link"/>
    <origin xyz="0.10 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="6.0" effort="0"/>
  </joint>

  <joint name="q4" type="prismatic">
    <parent link="tool_roll_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.10" velocity="0.5" effort="0"/>
  </joint>
</robot>
