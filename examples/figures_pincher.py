"""Tutorial figures 10.1 and 10.2: the Pincher arm at rest and at q = (−45°, −45°, −45°, 0), as PNGs,
plus the same two poses as self-contained Meshcat pages (open them in a browser; nothing is fetched).

How they are made (urdfkin/viz/figures_3d.py): the URDF's ``<visual>`` boxes and cylinders
(``urdfkin.viz.urdf_visuals.read_visuals``) posed by forward kinematics of the whole tree
(``urdfkin.viz.meshcat_scene.pose_robot``), the base frame S and the tool frame T = ``chain.fk(q)`` as
RGB arrows, in centimeters. The pages come from ``urdfkin.viz.html_export.export_html``.

For your own arm: ``python examples/figures_pincher.py OUTDIR ROBOT TIP`` (the q of Figure 10.2 is then
ignored: the arm is shown at rest only).

Run:  /work/venv/bin/python examples/figures_pincher.py /tmp/figures
"""

import sys
from pathlib import Path

from urdfkin.viz import figures_3d as f3
from urdfkin.viz.html_export import export_html
from urdfkin.viz.plot2d import save_png

FIGURE_10_2_DEG = (-45.0, -45.0, -45.0, 0.0)


def main(out_dir: Path, robot: str = "pincher", tip: str | None = None) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    made = {"10.1": f3.figure_10_1(robot, tip=tip)}
    if robot == "pincher":
        made["10.2"] = f3.figure_10_2(robot, q_deg=FIGURE_10_2_DEG)
    for number, drawn in made.items():
        path = save_png(drawn.fig, out_dir / f"figure_{number.replace('.', '_')}.png")
        T = drawn.data["T_base_tool"]
        print(f"Figure {number}: {path}")
        print(f"Figure {number} tool position (cm): (" + ", ".join(f"{v:.4f}" for v in T[:3, 3] * 100) + ")")
        q = drawn.data["q"]
        page = export_html(robot, out_dir / f"figure_{number.replace('.', '_')}.html", tip=tip, q=q)
        print(f"Figure {number} page: {page.path} ({page.bytes} bytes)")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("figures"), *sys.argv[2:4])
