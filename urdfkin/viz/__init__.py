"""Visualisation: self-contained Meshcat pages and the tutorial's figures.

    >>> from urdfkin.viz import export_html, write_figures
    >>> export_html("pincher", "pincher.html", q=[0.1, 0.2, 0.3, 0.4])   # no server, no browser
    >>> export_html("panda", "panda.html", tip="panda_hand", interactive=True)   # joint sliders
    >>> write_figures("figures/")                                       # figure_2_1.png ... figure_B_1.png

Modules (imported on first use, so ``import urdfkin.viz`` is cheap):
- :mod:`~urdfkin.viz.meshes`, :mod:`~urdfkin.viz.dae`: the safe mesh resolver (mesh roots) and .dae sanitiser;
- :mod:`~urdfkin.viz.urdf_visuals`: the URDF's ``<visual>`` elements, read through intake;
- :mod:`~urdfkin.viz.scene_parts`, :mod:`~urdfkin.viz.meshcat_scene`: scene commands (geometry, triads,
  screw axes, animation);
- :mod:`~urdfkin.viz.html_export`: the static page, atomic writes, trajectory files;
- :mod:`~urdfkin.viz.interactive` (+ ``interactive.js``), :mod:`~urdfkin.viz.link_motion`: the interactive
  page's data, script and panel, and how every link moves with q;
- :mod:`~urdfkin.viz.shown`: which configuration a page shows (q = 0 clipped into the limits by default);
- :mod:`~urdfkin.viz.limits`: size/time limits of an export;
- :mod:`~urdfkin.viz.browser`: headless Chromium screenshots and DOM dumps; :mod:`~urdfkin.viz.devtools`:
  one browser driven over the DevTools protocol (many steps in one page);
- :mod:`~urdfkin.viz.figures`, ``figures_planar``, ``figures_3d``, ``plot2d``: matplotlib figures.
"""

from urdfkin.lazy import lazy_getattr

_LAZY = {
    "export_html": "html_export",
    "load_trajectory": "html_export",
    "build_scene": "meshcat_scene",
    "write_figures": "figures",
    "FIGURES": "figures",
    "resolve": "meshes",
    "mesh_roots": "meshes",
    "ExportLimits": "limits",
    "screenshot": "browser",
}

__all__ = list(_LAZY)


__getattr__ = lazy_getattr(__name__, _LAZY)
