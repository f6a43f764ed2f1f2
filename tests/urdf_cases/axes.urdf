<?xml version="1.0"?>
<!--
One joint of each axis kind, with origins chosen so that the screw axes can be derived by hand
(tests/test_convert.py does it).  Joint frames in base_link coordinates at q = 0:
  j_neg        revolute    at (0, 0, 0.1),        axis (0 0 -1)   negative axis
  j_unaligned  revolute    at (0.2, 0, 0.1),      axis (1 1 0)    unaligned, un-normalised; frame turned 90 deg about z
  j_scaled     revolute    at (-0.1, 0, 0.1),     axis (0 0 2)    aligned, un-normalised
  j_cont       continuous  at (-0.1, 0, 0.3),     axis (0 -1 0)
  j_pris       prismatic   at (-0.1, 0.1, 0.3),   axis (0 1 0)    aligned
  j_pris_un    prismatic   same point, frame turned a further 90 deg about x, axis (0 3 4) unaligned, un-normalised
  tool_joint   fixed       0.05 along the last frame's z.
Units: metres, radians.
-->
<robot name="axes">
  <link name="base_link"/>
  <joint name="j_neg" type="revolute">
    <parent link="base_link"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="l1"/>
  <joint name="j_unaligned" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.2 0 0" rpy="0 0 1.5707963267948966"/>
    <axis xyz="1 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <link name="l2"/>
  <joint name="j_scaled" type="revolute">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0 0.3 0" rpy="0 0 0"/>
    <axis xyz="0 0 2"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <link name="l3"/>
  <joint name="j_cont" type="continuous">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="l4"/>
  <joint name="j_pris" type="prismatic">
    <parent link="l4"/><child link="l5"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.3" effort="1" velocity="1"/>
  </joint>
  <link name="l5"/>
  <joint name="j_pris_un" type="prismatic">
    <parent link="l5"/><child link="l6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 3 4"/>
    <limit lower="-0.1" upper="0.1" effort="1" velocity="1"/>
  </joint>
  <link name="l6"/>
  <joint name="tool_joint" type="fixed">
    <parent link="l6"/><child link="tool"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
