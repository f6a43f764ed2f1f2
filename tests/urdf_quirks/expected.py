"""Required outcome of every file in tests/urdf_quirks/ (checked by tests/test_urdf_quirks.py).

Real-world quirks (see urdfkin/model/quirks.py): constructs outside the URDF spec that Pinocchio's reader
and yourdfpy read.  Line numbers and values are read off the files by hand (make_quirks.py writes them:
the arm's base visual <geometry> is on line 5, the elbow's <origin>, <axis>, <limit> on lines 20, 21, 22,
each shifted by the lines written before the declaration).

TOLERATED: file -> (warnings, each (line, substring of what was tolerated), joint facts as read).
REFUSED: file -> (exact error class, substring naming the element, substring stating the problem).
"""

import math

from urdfkin import errors as E

INF = math.inf
ELBOW = dict(axis=(0, 1, 0), xyz=(0.4, 0, 0), lower=-1.5, upper=1.5)

TOLERATED = {
    "blank_lines_before_declaration.urdf": ([(4, "6 whitespace character(s) before the <?xml ...?> declaration ignored")],
                                            {"elbow": dict(ELBOW)}),
    "spaces_before_declaration.urdf": ([(1, "2 whitespace character(s) before the <?xml ...?> declaration")],
                                       {"elbow": dict(ELBOW)}),
    "repeated_identical_axis.urdf": ([(22, "joint 'elbow' <axis>: repeated <axis> identical to the first (line 21) ignored")],
                                     {"elbow": dict(ELBOW)}),
    "repeated_identical_origin_and_limit.urdf": (
        [(23, "joint 'elbow' <origin>: repeated <origin> identical to the first (line 20)"),
         (24, "joint 'elbow' <limit>: repeated <limit> identical to the first (line 22)")],
        {"elbow": dict(ELBOW)}),
    "material_inside_geometry.urdf": ([(5, "link 'base' <visual> <geometry>: <material> after the <box> ignored")],
                                      {"elbow": dict(ELBOW)}),
    "mesh_scale_four_ones.urdf": ([(5, "<mesh>: scale '1 1 1 1' has four numbers; the first three (1 1 1) are used")],
                                  {"elbow": dict(ELBOW)}),
    "mesh_scale_four_equal.urdf": ([(5, "the first three (0.001 0.001 0.001) are used")], {"elbow": dict(ELBOW)}),
    "inverted_limits_revolute.urdf": (
        [(22, "joint 'elbow' <limit>: lower limit 1.5 is above upper limit -1.5: read as no limit (PyBullet's convention)")],
        {"elbow": dict(ELBOW, lower=-INF, upper=INF)}),
    "inverted_limits_prismatic.urdf": ([(22, "lower limit 0 is above upper limit -1: read as no limit")],
                                       {"elbow": dict(ELBOW, type="prismatic", lower=-INF, upper=INF)}),
    "several_quirks.urdf": (
        [(2, "1 whitespace character(s) before the <?xml ...?> declaration"), (6, "<material> after the <mesh> ignored"),
         (6, "scale '1 1 1 1' has four numbers"), (23, "joint 'elbow' <axis>: repeated <axis> identical to the first (line 22)")],
        {"elbow": dict(ELBOW)}),
}

# the base visual's scale as read (file -> (sx, sy, sz)), for the files with a mesh
MESH_SCALES = {"mesh_scale_four_ones.urdf": (1.0, 1.0, 1.0), "mesh_scale_four_equal.urdf": (0.001, 0.001, 0.001),
               "several_quirks.urdf": (1.0, 1.0, 1.0)}

REFUSED = {
    "repeated_different_axis.urdf": (E.DuplicateElementError, "joint 'elbow' <axis> (line 22)",
                                     "second <axis> (the first is at line 21), different from the first"),
    "material_before_shape.urdf": (E.InvalidGeometryError, "link 'base' <visual> <geometry> (line 5)",
                                   "found <material>, <box> (the shape must come first"),
    "mesh_scale_four_numbers.urdf": (E.BadNumberError, "link 'base' <visual> <geometry> <mesh> (line 5)",
                                     "scale='2 3 4 5': expected 3 number(s), found 4"),
    "text_before_declaration.urdf": (E.UrdfXmlError, "line 1", "not valid XML"),
}
