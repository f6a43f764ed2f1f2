<?xml version="1.0"?>
<!--
A mimic joint ("a_follower") whose leader ("z_leader") sits on a sibling branch that Pinocchio visits
later (urdfdom orders child joints by name): pin.buildModelFromUrdf(..., mimic=True) refuses it with
"The parent joint of the mimic joint is not in the kinematic tree" (as for example-robot-data's romeo).
Leaves: tip_follower, tip_leader.  Units: metres, radians.
-->
<robot name="mimic_order">
  <link name="base_link"/>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/>
    <child link="upper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <link name="upper"/>
  <joint name="a_follower" type="revolute">
    <parent link="upper"/>
    <child link="tip_follower"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
    <mimic joint="z_leader" multiplier="-1.5" offset="0.25"/>
  </joint>
  <link name="tip_follower"/>
  <joint name="z_leader" type="revolute">
    <parent link="upper"/>
    <child link="tip_leader"/>
    <origin xyz="-0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="tip_leader"/>
</robot>
