"""Required outcome of every file in tests/bad_urdf/ (checked by tests/test_intake.py).

REFUSED: file -> (exact error class, substring naming the element, substring stating the problem).
ACCEPTED: file -> model facts, derived by hand from the file text (not from urdfkin's output).
Generated cases (5000-link chain, too many links, oversize file) are built in the test itself.
"""

import math

from urdfkin import errors as E

INF = math.inf

REFUSED = {
    # hostile or not XML: refused while reading, before any structure is looked at
    "billion_laughs.urdf": (E.UrdfUnsafeXmlError, "line 2", "internal subset refused"),
    "external_entity.urdf": (E.UrdfUnsafeXmlError, "line 2", "internal subset refused"),
    "external_dtd.urdf": (E.UrdfUnsafeXmlError, "line 2", "external DTD 'file:///etc/passwd'"),
    "parameter_entity.urdf": (E.UrdfUnsafeXmlError, "line 2", "internal subset refused"),
    "undefined_entity.urdf": (E.UrdfXmlError, "line 3", "undefined entity"),
    "not_xml.urdf": (E.UrdfXmlError, "line 1", "not valid XML"),
    "binary_garbage.urdf": (E.UrdfXmlError, "line 1", "not valid XML"),
    "empty.urdf": (E.UrdfXmlError, "", "empty"),
    "whitespace_only.urdf": (E.UrdfXmlError, "", "empty"),
    "truncated.urdf": (E.UrdfXmlError, "line 28", "unclosed token"),
    "junk_after_root.urdf": (E.UrdfXmlError, "line 5", "junk after document element"),
    "mismatched_tag.urdf": (E.UrdfXmlError, "line 4", "mismatched tag"),
    "duplicate_attribute.urdf": (E.UrdfXmlError, "line 3", "duplicate attribute"),
    "deep_xml_nesting.urdf": (E.UrdfUnsafeXmlError, "line 4", "nested more than 100 deep"),
    "processing_instruction.urdf": (E.UrdfXmlError, "line 4", "processing instruction <?some-tool ...?> refused"),
    "utf16.urdf": (E.UrdfXmlError, "line 1", "UTF-16"),
    "latin1_encoding.urdf": (E.UrdfXmlError, "line 1", "encoding 'ISO-8859-1' refused"),
    # document structure
    "wrong_root.urdf": (E.RootElementError, "<sdf> (line 2)", "must be <robot>"),
    "robot_no_name.urdf": (E.RootElementError, "<robot> (line 2)", "'name'"),
    "no_links.urdf": (E.NoLinksError, "robot 'arm'", "no <link>"),
    "link_no_name.urdf": (E.MissingFieldError, "link (line 4)", "'name'"),
    "duplicate_link.urdf": (E.DuplicateNameError, "link 'upper' (line 32)", "first defined at line 4"),
    "duplicate_joint.urdf": (E.DuplicateNameError, "joint 'shoulder' (line 13)", "first defined at line 6"),
    "missing_parent_link.urdf": (E.UnknownLinkError, "joint 'elbow' <parent>", "'uper' does not exist (nearest: upper)"),
    "missing_child_link.urdf": (E.UnknownLinkError, "joint 'elbow' <child>", "'ghost' does not exist"),
    "joint_without_parent.urdf": (E.MissingFieldError, "joint 'shoulder' (line 5)", "missing <parent>"),
    "joint_no_type.urdf": (E.MissingFieldError, "joint 'shoulder'", "'type'"),
    "two_parents.urdf": (E.MultipleParentsError, "link 'fore'", "'elbow' (line 19) and 'shortcut' (line 26)"),
    "two_roots.urdf": (E.MultipleRootsError, "robot 'arm'", "('base', 'stray')"),
    "loop.urdf": (E.KinematicLoopError, "link 'a'", "'a' -> 'b' -> 'c' -> 'a'"),
    "loop_no_root.urdf": (E.KinematicLoopError, "link 'a'", "'a' -> 'b' -> 'a'"),
    "self_loop.urdf": (E.KinematicLoopError, "joint 'twist'", "same link 'upper'"),
    "unknown_joint_type.urdf": (E.UnknownJointTypeError, "joint 'elbow'", "'spherical'"),
    "axis_without_xyz.urdf": (E.MissingFieldError, "joint 'elbow' <axis>", "missing attribute 'xyz'"),
    "duplicate_material.urdf": (E.DuplicateNameError, "material 'grey' (line 5)", "first defined at line 3"),
    "safety_without_k_velocity.urdf": (E.MissingFieldError, "joint 'elbow' <safety_controller>", "'k_velocity'"),
    "empty_dynamics.urdf": (E.MissingFieldError, "joint 'elbow' <dynamics>", "damping or friction"),
    "two_origins.urdf": (E.DuplicateElementError, "joint 'elbow' <origin> (line 31)", "first is at line 28"),
    # numbers
    "nan_xyz.urdf": (E.NonFiniteValueError, "joint 'elbow' <origin>", "'nan' is not finite"),
    "inf_rpy.urdf": (E.NonFiniteValueError, "joint 'elbow' <origin>", "'-inf' is not finite"),
    "overflow_xyz.urdf": (E.NonFiniteValueError, "joint 'elbow' <origin>", "'1e999' is not finite"),
    "garbage_axis.urdf": (E.BadNumberError, "joint 'elbow' <axis>", "'one' is not a number"),
    "short_xyz.urdf": (E.BadNumberError, "joint 'elbow' <origin>", "expected 3 number(s), found 2"),
    "empty_xyz.urdf": (E.BadNumberError, "joint 'elbow' <origin>", "expected 3 number(s), found 0"),
    "underscore_number.urdf": (E.BadNumberError, "joint 'elbow' <origin>", "'1_0' is not a plain decimal"),
    "unicode_digit.urdf": (E.BadNumberError, "joint 'elbow' <origin>", "'\u0661' is not a plain decimal"),
    "nbsp_separator.urdf": (E.BadNumberError, "joint 'elbow' <origin>", "expected 3 number(s), found 2"),
    "hex_number.urdf": (E.BadNumberError, "joint 'elbow' <origin>", "'0x1' is not a number"),
    "xacro_expression.urdf": (E.BadNumberError, "joint 'elbow' <origin>", "'${pi/2}' is not a number"),
    "nan_limit.urdf": (E.NonFiniteValueError, "joint 'elbow' <limit>", "lower='nan'"),
    "garbage_effort.urdf": (E.BadNumberError, "joint 'elbow' <limit>", "'lots' is not a number"),
    "nan_mass.urdf": (E.NonFiniteValueError, "link 'upper' <inertial> <mass>", "'NaN' is not finite"),
    "garbage_mass.urdf": (E.BadNumberError, "link 'upper' <inertial> <mass>", "'1.0kg' is not a number"),
    "inf_inertia.urdf": (E.NonFiniteValueError, "link 'upper' <inertial> <inertia>", "ixx='inf'"),
    "nan_visual_origin.urdf": (E.NonFiniteValueError, "link 'base' <visual> <origin>", "'nan' is not finite"),
    "garbage_box_size.urdf": (E.BadNumberError, "link 'base' <collision> <geometry> <box>", "expected 3"),
    "visual_without_geometry.urdf": (E.MissingFieldError, "link 'base' <visual> (line 4)", "missing <geometry>"),
    "unknown_geometry.urdf": (E.InvalidGeometryError, "link 'base' <collision> <geometry> (line 5)", "found <capsule>"),
    "two_shapes.urdf": (E.InvalidGeometryError, "link 'base' <visual> <geometry>", "found <box>, <sphere>"),
    "cylinder_without_length.urdf": (E.MissingFieldError, "link 'base' <visual> <geometry> <cylinder>", "'length'"),
    "mesh_without_filename.urdf": (E.MissingFieldError, "link 'base' <visual> <geometry> <mesh>", "'filename'"),
    "nan_color.urdf": (E.NonFiniteValueError, "material 'grey' <color>", "'nan' is not finite"),
    "nan_damping.urdf": (E.NonFiniteValueError, "joint 'elbow' <dynamics>", "damping='nan'"),
    # joint and link semantics
    "zero_axis.urdf": (E.ZeroAxisError, "joint 'elbow' <axis>", "axis of a revolute joint is zero"),
    "revolute_without_limit.urdf": (E.MissingLimitError, "joint 'elbow'", "revolute joint needs <limit>"),
    "prismatic_without_limit.urdf": (E.MissingLimitError, "joint 'elbow'", "prismatic joint needs <limit>"),
    "limit_without_effort.urdf": (E.MissingFieldError, "joint 'elbow' <limit>", "'effort'"),
    "negative_mass.urdf": (E.InvalidInertialError, "link 'upper' <inertial>", "negative mass '-2'"),
    "inertial_without_mass.urdf": (E.MissingFieldError, "link 'upper' <inertial> (line 5)", "missing <mass>"),
    "inertia_missing_ixx.urdf": (E.MissingFieldError, "link 'upper' <inertial> <inertia>", "'ixx'"),
    # mimic
    "mimic_missing_leader.urdf": (E.MimicError, "joint 'elbow' <mimic>", "'sholder' does not exist (nearest: shoulder)"),
    "mimic_self.urdf": (E.MimicError, "joint 'elbow' <mimic>", "cannot mimic itself"),
    "mimic_cycle.urdf": (E.MimicCycleError, "joint 'shoulder' <mimic>", "'shoulder' -> 'elbow' -> 'shoulder'"),
    "mimic_cycle3.urdf": (E.MimicCycleError, "joint 'j1' <mimic>", "'j1' -> 'j3' -> 'j2' -> 'j1'"),
    "mimic_chain.urdf": (E.MimicError, "joint 'j3' <mimic>", "'j2' itself mimics 'j1'"),
    "mimic_leader_fixed.urdf": (E.MimicError, "joint 'elbow' <mimic>", "'mount' is a fixed joint"),
    "mimic_on_floating.urdf": (E.MimicError, "joint 'free' <mimic>", "floating joint cannot mimic"),
    "mimic_no_joint_attr.urdf": (E.MissingFieldError, "joint 'elbow' <mimic>", "'joint'"),
    "mimic_nan_multiplier.urdf": (E.NonFiniteValueError, "joint 'elbow' <mimic>", "multiplier='nan'"),
}

# joint facts: type, parent, child, xyz, rpy, axis (unit), lower, upper, mimic (leader, multiplier, offset)
_LIM = dict(lower=-1.5, upper=1.5)
ACCEPTED = {
    "ok_continuous_no_limit.urdf": dict(
        name="wheel", root="base", links=("base", "wheel"), leaves=("wheel",),
        joints={"spin": dict(type="continuous", parent="base", child="wheel", axis=(0, 1, 0),
                             xyz=(0, 0, 0.1), lower=-INF, upper=INF, mimic=None)}),
    "ok_unnormalised_axis.urdf": dict(  # "0 0 -2" -> (0, 0, -1); "0 3 4" -> (0, 3/5, 4/5)
        root="base", leaves=("fore",),
        joints={"shoulder": dict(axis=(0, 0, -1), **_LIM), "elbow": dict(axis=(0, 0.6, 0.8), **_LIM)}),
    "ok_floating_root.urdf": dict(  # floating: no origin, no axis -> zeros and the spec default (1, 0, 0)
        name="flyer", root="world", leaves=("upper",), paths={"upper": ("free", "shoulder")},
        joints={"free": dict(type="floating", xyz=(0, 0, 0), rpy=(0, 0, 0), axis=(1, 0, 0), lower=-INF, upper=INF),
                "shoulder": dict(type="revolute", axis=(0, 0, 1), **_LIM)}),
    "ok_mimic.urdf": dict(  # links and joints share the names finger_l / finger_r: separate namespaces
        name="gripper_arm", root="base", leaves=("finger_l", "finger_r"),
        children={"fore": ("finger_l", "finger_r")},
        joints={"shoulder": dict(mimic=None), "elbow": dict(mimic=("shoulder", -2.0, 0.5)),
                "finger_l": dict(type="prismatic", axis=(0, 1, 0), lower=0.0, upper=0.04, mimic=None),
                "finger_r": dict(type="prismatic", axis=(0, -1, 0), mimic=("finger_l", 1.0, 0.0))}),
    "ok_fixed_mimic.urdf": dict(  # a fixed joint's <mimic> couples nothing: ignored and listed; zero axis allowed
        root="base", leaves=("pad",), ignored=("pad_mount",),
        joints={"pad_mount": dict(type="fixed", axis=(1, 0, 0), mimic=None, lower=-INF, upper=INF)}),
    "ok_plain_doctype.urdf": dict(
        name="lonely", root="base", links=("base",), leaves=("base",), joints={}, paths={"base": ()}),
    "ok_planar.urdf": dict(
        name="puck", root="ground", joints={"slide": dict(type="planar", axis=(0, 0, 1), lower=-INF, upper=INF)}),
    "ok_limit_defaults.urdf": dict(  # <limit effort velocity/> only: lower = upper = 0 (spec defaults)
        joints={"elbow": dict(lower=0.0, upper=0.0), "shoulder": dict(**_LIM)}),
    "ok_extras.urdf": dict(  # comments, namespaces, non-ASCII names, gazebo/transmission (not checked)
        name="extras", root="b\u00e4se", links=("b\u00e4se", "arm"), leaves=("arm",),
        joints={"j\u00f6int": dict(type="revolute", parent="b\u00e4se", child="arm", xyz=(0, 0, 0.1),
                                   rpy=(0, 0, math.pi / 2), axis=(1, 0, 0), lower=-3.14, upper=3.14)}),
    "ok_branching.urdf": dict(
        name="torso", root="torso", leaves=("head", "l_hand", "r_arm"),
        children={"torso": ("head", "l_arm", "r_arm"), "l_arm": ("l_hand",), "head": ()},
        paths={"l_hand": ("l_shoulder", "l_wrist"), "torso": ()},
        joints={"l_shoulder": dict(xyz=(0, 0.2, 0)), "r_shoulder": dict(type="continuous", axis=(0, 1, 0))}),
}
