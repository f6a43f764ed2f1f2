"""Writes the real-world quirk corpus tests/urdf_quirks/*.urdf (the files are committed; rerun after editing).

Usage: python tests/urdf_quirks/make_quirks.py.  Outcomes live in expected.py beside it.  Each file is a
two-joint arm base -> upper (shoulder) -> fore (elbow) with one quirk seen in third-party URDFs."""
from pathlib import Path

D = Path(__file__).resolve().parent
HEAD = '<?xml version="1.0"?>\n'
LIM = '    <limit lower="-1.5" upper="1.5" effort="10" velocity="2"/>\n'
BOX = '<box size="0.1 0.1 0.1"/>'


def arm(elbow_extra='', elbow_axis='    <axis xyz="0 1 0"/>\n', elbow_limit=LIM, geometry=BOX, head=HEAD,
        elbow_type='revolute'):
    """The arm; base's visual holds ``geometry``; elbow's axis, limit and extra lines as given."""
    return (f'{head}<robot name="arm">\n'
            f'  <link name="base">\n    <visual>\n      <geometry>{geometry}</geometry>\n    </visual>\n  </link>\n'
            '  <link name="upper"/>\n  <link name="fore"/>\n'
            '  <joint name="shoulder" type="revolute">\n    <parent link="base"/>\n    <child link="upper"/>\n'
            '    <origin xyz="0 0 0.3" rpy="0 0 0"/>\n    <axis xyz="0 0 1"/>\n' + LIM + '  </joint>\n'
            f'  <joint name="elbow" type="{elbow_type}">\n    <parent link="upper"/>\n    <child link="fore"/>\n'
            '    <origin xyz="0.4 0 0" rpy="0 0 0"/>\n' + elbow_axis + elbow_limit + elbow_extra + '  </joint>\n'
            '</robot>\n')


MESH = '<mesh filename="package://arm/meshes/base.stl" scale="{}"/>'
F = {
    # tolerated, with a warning
    'blank_lines_before_declaration.urdf': arm(head='\n\n   \n' + HEAD),
    'spaces_before_declaration.urdf': arm(head='  ' + HEAD),
    'repeated_identical_axis.urdf': arm(elbow_axis='    <axis xyz="0 1 0"/>\n    <axis xyz="0 1 0"/>\n'),
    'repeated_identical_origin_and_limit.urdf': arm(elbow_extra='    <origin xyz="0.4 0 0" rpy="0 0 0"/>\n' + LIM),
    'material_inside_geometry.urdf': arm(geometry=BOX + '<material name="red"><color rgba="1 0 0 1"/></material>'),
    'mesh_scale_four_ones.urdf': arm(geometry=MESH.format('1 1 1 1')),
    'mesh_scale_four_equal.urdf': arm(geometry=MESH.format('0.001 0.001 0.001 0.001')),
    'inverted_limits_revolute.urdf': arm(elbow_limit='    <limit lower="1.5" upper="-1.5" effort="10" velocity="2"/>\n'),
    'inverted_limits_prismatic.urdf': arm(elbow_type='prismatic',
                                          elbow_limit='    <limit lower="0" upper="-1" effort="10" velocity="2"/>\n'),
    'several_quirks.urdf': arm(head='\n' + HEAD, elbow_axis='    <axis xyz="0 1 0"/>\n    <axis xyz="0 1 0"/>\n',
                               geometry=MESH.format('1 1 1 1') + '<material name="grey"/>'),
    # still refused: the readers disagree, or the meaning is unclear
    'repeated_different_axis.urdf': arm(elbow_axis='    <axis xyz="0 1 0"/>\n    <axis xyz="1 0 0"/>\n'),
    'material_before_shape.urdf': arm(geometry='<material name="red"/>' + BOX),
    'mesh_scale_four_numbers.urdf': arm(geometry=MESH.format('2 3 4 5')),
    'text_before_declaration.urdf': arm(head='x\n' + HEAD),
}

if __name__ == '__main__':
    for name, text in F.items():
        (D / name).write_text(text, encoding='utf-8')
    print(len(F), 'files')
