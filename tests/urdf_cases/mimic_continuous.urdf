<?xml version="1.0"?>
<!--
A revolute mimic joint ("a_follower": 0.5 q + 0.3) of a continuous leader ("z_leader") on a sibling
branch that Pinocchio visits later (urdfdom orders child joints by name), so that
pin.buildModelFromUrdf(..., mimic=True) refuses it and validation writes the follower into q itself.
With q_leader = 4 rad (beyond π) the follower is at 2.3 rad, not 0.5 (4 − 2π) + 0.3.
Leaves: tip_follower, tip_leader.  Units: metres, radians.
-->
<robot name="mimic_continuous">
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
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
    <mimic joint="z_leader" multiplier="0.5" offset="0.3"/>
  </joint>
  <link name="tip_follower"/>
  <joint name="z_leader" type="continuous">
    <parent link="upper"/>
    <child link="tip_leader"/>
    <origin xyz="-0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="tip_leader"/>
</robot>
