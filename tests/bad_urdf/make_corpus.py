"""Writes the hand-made corpus tests/bad_urdf/*.urdf (the files are committed; rerun after editing).

Usage: python tests/bad_urdf/make_corpus.py.  Outcomes live in expected.py beside it."""
from pathlib import Path
D = Path(__file__).resolve().parent

HEAD = '<?xml version="1.0"?>\n'
def robot(body, name='arm', head=HEAD):
    return f'{head}<robot name="{name}">\n{body}</robot>\n'
def link(n, inner=''):
    return f'  <link name="{n}"/>\n' if not inner else f'  <link name="{n}">\n{inner}  </link>\n'
INERTIAL = ('    <inertial>\n      <origin xyz="0 0 0.1" rpy="0 0 0"/>\n      <mass value="{mass}"/>\n'
            '      <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>\n    </inertial>\n')
def inertial(mass='1.0', ixx='0.01'):
    return INERTIAL.format(mass=mass, ixx=ixx)
LIM = '    <limit lower="-1.5" upper="1.5" effort="10" velocity="2"/>\n'
def joint(n, t, p, c, xyz='0 0 0.1', rpy='0 0 0', axis='0 0 1', limit=LIM, extra=''):
    s = f'  <joint name="{n}" type="{t}">\n    <parent link="{p}"/>\n    <child link="{c}"/>\n'
    if xyz is not None:
        s += f'    <origin xyz="{xyz}" rpy="{rpy}"/>\n'
    if axis is not None:
        s += f'    <axis xyz="{axis}"/>\n'
    if limit:
        s += limit
    return s + extra + '  </joint>\n'
def arm(**kw):
    """base -> upper (shoulder) -> fore (elbow); kw overrides elbow's joint() arguments."""
    links = link('base') + link('upper', inertial()) + link('fore', inertial())
    ekw = dict(n='elbow', t='revolute', p='upper', c='fore'); ekw.update(kw)
    return links + joint('shoulder', 'revolute', 'base', 'upper') + joint(**ekw)

F = {}
# --- hostile / not XML
F['billion_laughs.urdf'] = ('<?xml version="1.0"?>\n<!DOCTYPE robot [\n  <!ENTITY lol "lol">\n'
    + ''.join(f'  <!ENTITY lol{i} "{("&lol%s;" % (i - 1 if i > 1 else "")) * 10}">\n' for i in range(1, 10))
    + ']>\n<robot name="&lol9;">\n  <link name="base"/>\n</robot>\n')
F['external_entity.urdf'] = ('<?xml version="1.0"?>\n<!DOCTYPE robot [\n  <!ENTITY xxe SYSTEM "file:///etc/passwd">\n]>\n'
    '<robot name="arm">\n  <link name="&xxe;"/>\n</robot>\n')
F['external_dtd.urdf'] = ('<?xml version="1.0"?>\n<!DOCTYPE robot SYSTEM "file:///etc/passwd">\n'
    '<robot name="arm">\n  <link name="base"/>\n</robot>\n')
F['parameter_entity.urdf'] = ('<?xml version="1.0"?>\n<!DOCTYPE robot [\n  <!ENTITY % remote SYSTEM "http://127.0.0.1:9/evil.dtd">\n  %remote;\n]>\n'
    '<robot name="arm">\n  <link name="base"/>\n</robot>\n')
F['undefined_entity.urdf'] = robot(link('&xxe;'))
F['not_xml.urdf'] = 'This is not a URDF file.\nJust some text, maybe a README saved with the wrong name.\n'
F['binary_garbage.urdf'] = b'\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x00\x00\x00\x10\xff\xfe'
F['empty.urdf'] = ''
F['whitespace_only.urdf'] = '\n   \n\t\n'
F['truncated.urdf'] = robot(arm())[:-120]
F['junk_after_root.urdf'] = robot(link('base')) + '<robot name="second">\n  <link name="x"/>\n</robot>\n'
F['mismatched_tag.urdf'] = robot('  <link name="base">\n  </joint>\n')
F['duplicate_attribute.urdf'] = robot('  <link name="base" name="other"/>\n')
F['deep_xml_nesting.urdf'] = robot('  <link name="base">\n' + '<a>' * 150 + '</a>' * 150 + '\n  </link>\n')
F['processing_instruction.urdf'] = robot(link('base') + '  <?some-tool processing="instruction"?>\n')
F['utf16.urdf'] = ('<?xml version="1.0" encoding="UTF-16"?>\n<robot name="arm">\n  <link name="base"/>\n</robot>\n').encode('utf-16')
F['latin1_encoding.urdf'] = ('<?xml version="1.0" encoding="ISO-8859-1"?>\n<robot name="arm">\n  <link name="b\xe9se"/>\n</robot>\n').encode('latin-1')
# --- document structure
F['wrong_root.urdf'] = '<?xml version="1.0"?>\n<sdf version="1.6">\n  <model name="arm">\n    <link name="base"/>\n  </model>\n</sdf>\n'
F['robot_no_name.urdf'] = '<?xml version="1.0"?>\n<robot>\n  <link name="base"/>\n</robot>\n'
F['no_links.urdf'] = robot('  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>\n')
F['link_no_name.urdf'] = robot(link('base') + '  <link/>\n')
F['duplicate_link.urdf'] = robot(arm() + link('upper'))
F['duplicate_joint.urdf'] = robot(link('base') + link('upper') + link('fore')
    + joint('shoulder', 'revolute', 'base', 'upper') + joint('shoulder', 'revolute', 'upper', 'fore'))
F['missing_parent_link.urdf'] = robot(arm(p='uper'))
F['missing_child_link.urdf'] = robot(arm(c='ghost'))
F['joint_without_parent.urdf'] = robot(link('base') + link('upper')
    + '  <joint name="shoulder" type="fixed">\n    <child link="upper"/>\n  </joint>\n')
F['joint_no_type.urdf'] = robot(link('base') + link('upper')
    + '  <joint name="shoulder">\n    <parent link="base"/>\n    <child link="upper"/>\n  </joint>\n')
F['two_parents.urdf'] = robot(link('base') + link('upper') + link('fore', inertial())
    + joint('shoulder', 'revolute', 'base', 'upper') + joint('elbow', 'revolute', 'upper', 'fore')
    + joint('shortcut', 'revolute', 'base', 'fore'))
F['two_roots.urdf'] = robot(arm() + link('stray'))
F['loop.urdf'] = robot(link('base') + link('a') + link('b') + link('c')
    + joint('ab', 'revolute', 'a', 'b') + joint('bc', 'revolute', 'b', 'c') + joint('ca', 'revolute', 'c', 'a'))
F['loop_no_root.urdf'] = robot(link('a') + link('b')
    + joint('ab', 'revolute', 'a', 'b') + joint('ba', 'revolute', 'b', 'a'))
F['self_loop.urdf'] = robot(link('base') + link('upper') + joint('shoulder', 'revolute', 'base', 'upper')
    + joint('twist', 'revolute', 'upper', 'upper'))
F['unknown_joint_type.urdf'] = robot(arm(t='spherical'))
F['axis_without_xyz.urdf'] = robot(arm(axis=None, extra='    <axis/>\n'))
F['duplicate_material.urdf'] = robot('  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>\n' + link('base')
    + '  <material name="grey"><color rgba="0.6 0.6 0.6 1"/></material>\n')
F['safety_without_k_velocity.urdf'] = robot(arm(extra='    <safety_controller soft_lower_limit="-1" soft_upper_limit="1" k_position="10"/>\n'))
F['empty_dynamics.urdf'] = robot(arm(extra='    <dynamics/>\n'))
F['two_origins.urdf'] = robot(arm(extra='    <origin xyz="0 0 0.2" rpy="0 0 0"/>\n'))
# --- numbers
F['nan_xyz.urdf'] = robot(arm(xyz='0 nan 0.1'))
F['inf_rpy.urdf'] = robot(arm(rpy='0 -inf 0'))
F['overflow_xyz.urdf'] = robot(arm(xyz='0 0 1e999'))
F['garbage_axis.urdf'] = robot(arm(axis='0 0 one'))
F['short_xyz.urdf'] = robot(arm(xyz='0 0.1'))
F['empty_xyz.urdf'] = robot(arm(xyz=''))
F['underscore_number.urdf'] = robot(arm(xyz='0 0 1_0'))
F['unicode_digit.urdf'] = robot(arm(xyz='0 0 \u0661'))
F['nbsp_separator.urdf'] = robot(arm(xyz='0\u00a00 0.1'))
F['hex_number.urdf'] = robot(arm(rpy='0 0 0x1'))
F['xacro_expression.urdf'] = robot(arm(rpy='0 ${pi/2} 0'))
F['nan_limit.urdf'] = robot(arm(limit='    <limit lower="nan" upper="1.5" effort="10" velocity="2"/>\n'))
F['garbage_effort.urdf'] = robot(arm(limit='    <limit lower="-1" upper="1.5" effort="lots" velocity="2"/>\n'))
F['nan_mass.urdf'] = robot(link('base') + link('upper', inertial(mass='NaN')) + joint('shoulder', 'revolute', 'base', 'upper'))
F['garbage_mass.urdf'] = robot(link('base') + link('upper', inertial(mass='1.0kg')) + joint('shoulder', 'revolute', 'base', 'upper'))
F['inf_inertia.urdf'] = robot(link('base') + link('upper', inertial(ixx='inf')) + joint('shoulder', 'revolute', 'base', 'upper'))
F['nan_visual_origin.urdf'] = robot(link('base', '    <visual>\n      <origin xyz="nan 0 0" rpy="0 0 0"/>\n'
    '      <geometry><box size="0.1 0.1 0.1"/></geometry>\n    </visual>\n'))
F['garbage_box_size.urdf'] = robot(link('base', '    <collision>\n      <geometry><box size="0.1 0.1"/></geometry>\n    </collision>\n'))
F['visual_without_geometry.urdf'] = robot(link('base', '    <visual>\n      <origin xyz="0 0 0" rpy="0 0 0"/>\n    </visual>\n'))
F['unknown_geometry.urdf'] = robot(link('base', '    <collision>\n      <geometry><capsule radius="0.1" length="0.2"/></geometry>\n    </collision>\n'))
F['two_shapes.urdf'] = robot(link('base', '    <visual>\n      <geometry><box size="1 1 1"/><sphere radius="1"/></geometry>\n    </visual>\n'))
F['cylinder_without_length.urdf'] = robot(link('base', '    <visual>\n      <geometry><cylinder radius="0.1"/></geometry>\n    </visual>\n'))
F['mesh_without_filename.urdf'] = robot(link('base', '    <visual>\n      <geometry><mesh scale="1 1 1"/></geometry>\n    </visual>\n'))
F['nan_color.urdf'] = robot('  <material name="grey"><color rgba="0.5 nan 0.5 1"/></material>\n' + link('base'))
F['nan_damping.urdf'] = robot(arm(extra='    <dynamics damping="nan" friction="0"/>\n'))
# --- joint semantics
F['zero_axis.urdf'] = robot(arm(axis='0 0 0'))
F['revolute_without_limit.urdf'] = robot(arm(limit=''))
F['prismatic_without_limit.urdf'] = robot(arm(t='prismatic', limit=''))
F['limit_without_effort.urdf'] = robot(arm(limit='    <limit lower="-1" upper="1" velocity="2"/>\n'))
F['negative_mass.urdf'] = robot(link('base') + link('upper', inertial(mass='-2')) + joint('shoulder', 'revolute', 'base', 'upper'))
F['inertial_without_mass.urdf'] = robot(link('base') + link('upper', '    <inertial>\n'
    '      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>\n    </inertial>\n') + joint('shoulder', 'revolute', 'base', 'upper'))
F['inertia_missing_ixx.urdf'] = robot(link('base') + link('upper', '    <inertial>\n      <mass value="1"/>\n'
    '      <inertia ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>\n    </inertial>\n') + joint('shoulder', 'revolute', 'base', 'upper'))
# --- mimic
F['mimic_missing_leader.urdf'] = robot(arm(extra='    <mimic joint="sholder" multiplier="1" offset="0"/>\n'))
F['mimic_self.urdf'] = robot(arm(extra='    <mimic joint="elbow"/>\n'))
F['mimic_cycle.urdf'] = robot(link('base') + link('upper') + link('fore')
    + joint('shoulder', 'revolute', 'base', 'upper', extra='    <mimic joint="elbow"/>\n')
    + joint('elbow', 'revolute', 'upper', 'fore', extra='    <mimic joint="shoulder"/>\n'))
F['mimic_cycle3.urdf'] = robot(link('base') + link('a') + link('b') + link('c') + link('d')
    + joint('j0', 'revolute', 'base', 'a')
    + joint('j1', 'revolute', 'a', 'b', extra='    <mimic joint="j3"/>\n')
    + joint('j2', 'revolute', 'b', 'c', extra='    <mimic joint="j1"/>\n')
    + joint('j3', 'revolute', 'c', 'd', extra='    <mimic joint="j2"/>\n'))
F['mimic_chain.urdf'] = robot(link('base') + link('a') + link('b') + link('c')
    + joint('j1', 'revolute', 'base', 'a')
    + joint('j2', 'revolute', 'a', 'b', extra='    <mimic joint="j1"/>\n')
    + joint('j3', 'revolute', 'b', 'c', extra='    <mimic joint="j2"/>\n'))
F['mimic_leader_fixed.urdf'] = robot(link('base') + link('upper') + link('fore')
    + joint('mount', 'fixed', 'base', 'upper', axis=None, limit='')
    + joint('elbow', 'revolute', 'upper', 'fore', extra='    <mimic joint="mount"/>\n'))
F['mimic_on_floating.urdf'] = robot(link('world') + link('base') + link('upper')
    + joint('free', 'floating', 'world', 'base', axis=None, limit='', extra='    <mimic joint="shoulder"/>\n')
    + joint('shoulder', 'revolute', 'base', 'upper'))
F['mimic_no_joint_attr.urdf'] = robot(arm(extra='    <mimic multiplier="2"/>\n'))
F['mimic_nan_multiplier.urdf'] = robot(arm(extra='    <mimic joint="shoulder" multiplier="nan"/>\n'))

# --- valid edge cases
F['ok_continuous_no_limit.urdf'] = robot(link('base') + link('wheel')
    + joint('spin', 'continuous', 'base', 'wheel', axis='0 1 0', limit=''), name='wheel')
F['ok_unnormalised_axis.urdf'] = robot(arm(axis='0 3 4').replace('<axis xyz="0 0 1"/>', '<axis xyz="0 0 -2"/>', 1))
F['ok_floating_root.urdf'] = robot(link('world') + link('base', inertial()) + link('upper', inertial())
    + joint('free', 'floating', 'world', 'base', xyz=None, axis=None, limit='')
    + joint('shoulder', 'revolute', 'base', 'upper'), name='flyer')
F['ok_mimic.urdf'] = robot(link('base') + link('upper') + link('fore') + link('finger_l') + link('finger_r')
    + joint('shoulder', 'revolute', 'base', 'upper')
    + joint('elbow', 'revolute', 'upper', 'fore', extra='    <mimic joint="shoulder" multiplier="-2" offset="0.5"/>\n')
    + joint('finger_l', 'prismatic', 'fore', 'finger_l', axis='0 1 0', limit='    <limit lower="0" upper="0.04" effort="5" velocity="0.1"/>\n')
    + joint('finger_r', 'prismatic', 'fore', 'finger_r', axis='0 -1 0', limit='    <limit lower="0" upper="0.04" effort="5" velocity="0.1"/>\n',
            extra='    <mimic joint="finger_l"/>\n'), name='gripper_arm')
F['ok_fixed_mimic.urdf'] = robot(arm() + link('pad')
    + joint('pad_mount', 'fixed', 'fore', 'pad', axis='0 0 0', limit='', extra='    <mimic joint="elbow" multiplier="-1"/>\n'))
F['ok_plain_doctype.urdf'] = robot(link('base'), head='<?xml version="1.0"?>\n<!DOCTYPE robot>\n', name='lonely')
F['ok_planar.urdf'] = robot(link('ground') + link('puck')
    + joint('slide', 'planar', 'ground', 'puck', axis='0 0 1', limit=''), name='puck')
F['ok_limit_defaults.urdf'] = robot(arm(limit='    <limit effort="35" velocity="20"/>\n'))
F['ok_extras.urdf'] = (
    '<?xml version="1.0" encoding="utf-8"?>\n<!-- generated by hand, with everything a real URDF carries -->\n'
    '<robot name="extras" xmlns:xacro="http://wiki.ros.org/xacro">\n'
    '  <material name="grey"><color rgba="0.5 0.5 0.5 1.0"/></material>\n'
    '  <link name="b\u00e4se">\n    <visual>\n      <origin xyz="0 0 0.05" rpy="0 0 0"/>\n'
    '      <geometry><mesh filename="package://x/base.stl" scale="0.001 -0.001 0.001"/></geometry>\n'
    '      <material name="grey"/>\n    </visual>\n    <collision>\n      <geometry><cylinder radius="0.05" length="0.1"/></geometry>\n'
    '    </collision>\n  </link>\n'
    '  <link name="arm">\n' + inertial() + '    <visual><geometry><sphere radius="0.02"/></geometry></visual>\n  </link>\n'
    '  <joint name="j\u00f6int" type="revolute">\n    <parent link="b\u00e4se"/>\n    <child link="arm"/>\n'
    '    <origin xyz="  0   0 .1 " rpy="0 0 1.5707963267948966"/>\n    <axis xyz="1E0 0 0"/>\n'
    '    <limit lower="-3.14" upper="+3.14" effort="1e2" velocity="2."/>\n'
    '    <dynamics damping="0.1" friction="0"/>\n    <safety_controller soft_lower_limit="-3" soft_upper_limit="3" k_position="10" k_velocity="1"/>\n'
    '    <calibration rising="0.0"/>\n  </joint>\n'
    '  <gazebo reference="arm"><material>Gazebo/Grey</material><mu1 value="nan"/></gazebo>\n'
    '  <transmission name="t"><type>transmission_interface/SimpleTransmission</type>'
    '<joint name="j\u00f6int"/><actuator name="m"><mechanicalReduction>1</mechanicalReduction></actuator></transmission>\n'
    '</robot>\n')
F['ok_branching.urdf'] = robot(link('torso') + link('head') + link('l_arm') + link('l_hand') + link('r_arm')
    + joint('neck', 'revolute', 'torso', 'head')
    + joint('l_shoulder', 'revolute', 'torso', 'l_arm', xyz='0 0.2 0')
    + joint('l_wrist', 'fixed', 'l_arm', 'l_hand', axis=None, limit='')
    + joint('r_shoulder', 'continuous', 'torso', 'r_arm', xyz='0 -0.2 0', axis='0 1 0', limit=''), name='torso')

D.mkdir(exist_ok=True)
for name, text in F.items():
    (D / name).write_bytes(text if isinstance(text, bytes) else text.encode('utf-8'))
print(len(F), 'files,', sum(1 for n in F if not n.startswith('ok_')), 'bad')
