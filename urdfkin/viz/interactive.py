"""Interactive pages: joint sliders, with the product-of-exponentials forward kinematics computed in
the browser by a small script (``interactive.js``, package data, ~20 KB) that moves the Meshcat nodes
with the viewer's own ``set_transform`` commands (no second 3D engine, no server, no network).

The page embeds the chain (JSON, :func:`page_data`): the screw axes ξ̄_i (m, 6), the home pose M, the
link homes, the coupling θ_i = multiplier_i q[index_i] + offset_i, the joints' names, types and limits,
how every URDF link node moves (:mod:`urdfkin.viz.link_motion`), the configuration it opens at
(``home``, :mod:`urdfkin.viz.shown`) and the median manipulability over random configurations within
the limits (the scale of the singularity warning).  The script computes, as ``Chain.fk``,
``Chain.link_poses`` and ``Chain.jacobian(q, "space")`` do,

    T(q) = exp(ξ̄_1 θ_1) ⋯ exp(ξ̄_m θ_m) M,   link i: P_i(q) · link_homes[i],   J column k = Σ_{i: index_i = k} multiplier_i Ad_{P_{i−1}} ξ̄_i,

and shows the tool pose (position, roll-pitch-yaw, 4×4), the 6×n space Jacobian and the manipulability
w (:mod:`urdfkin.dexterity`, of the world-aligned Jacobian) in the panel beside the scene.

Contract for tests and tools: the page writes ``{"q": [...], "T": [[...]], "J": [[...]], "w": ...}``
(JSON, every double in full precision) into the element ``#urdfkin-state`` whenever q changes; it reads
``#q=v1,v2,...`` (radians/meters) on open and when the fragment changes, and writes it back (a short
while after the last slider move).  A malformed fragment leaves the page at ``home`` with a visible
message in ``#urdfkin-message``.
"""

from __future__ import annotations

import html
import json
from importlib import resources

import numpy as np

from urdfkin.chain import UNBOUNDED_SAMPLE_RANGE
from urdfkin.errors import UrdfkinError

from urdfkin.viz import scene_parts as parts
from urdfkin.viz.link_motion import motion_data, plan_link_motion

SCRIPT_FILE = "interactive.js"
MAX_SCRIPT_BYTES = 50 * 1024
"""The issue's budget for the added JavaScript."""
REFERENCE_SAMPLES, REFERENCE_SEED = 256, 0
"""Random configurations within the limits whose median manipulability scales the warning."""

WARN_FRACTION = 0.1
"""w below this fraction of that median is shown in the warning colour ("near a singularity")."""
PANEL_WIDTH = "min(400px, 42vw)"


def script_source() -> str:
    """The page's JavaScript (package data ``urdfkin/viz/interactive.js``)."""
    text = resources.files("urdfkin.viz").joinpath(SCRIPT_FILE).read_text(encoding="utf-8")
    if "</script" in text.lower():
        raise UrdfkinError(f"{SCRIPT_FILE} contains '</script' and cannot be inlined")
    return text


def _rows(T) -> list:
    return [[float(x) for x in row] for row in np.asarray(T, float)]


def _finite_or_none(x: float):
    return float(x) if np.isfinite(x) else None


def _reference_manipulability(chain) -> float:
    """Median w over REFERENCE_SAMPLES random configurations within the limits (seeded)."""
    from urdfkin.dexterity import manipulability

    if chain.n == 0:
        return 0.0
    Q = chain.sample(REFERENCE_SAMPLES, np.random.default_rng(REFERENCE_SEED))
    w, _ = manipulability(chain.jacobian(Q, "world_aligned"))
    return float(np.median(w))


def page_data(posed, node_path, root_offset, size: float, shown) -> dict:
    """The JSON-ready data of the page's sliders for the scene of ``posed`` (a
    :class:`~urdfkin.viz.meshcat_scene.PosedRobot` with a chain).

    Args:
        node_path: link name → Meshcat path of its node.
        root_offset: (3,) the translation of the scene's root node (−centre of the robot).
        size: the robot's extent (m), for the camera.
        shown: the :class:`~urdfkin.viz.shown.ShownConfiguration` the page opens at (``home``).
    """
    from urdfkin.viz.meshcat_scene import ROOT, VIEW_DIRECTION

    chain = posed.chain
    c = chain.coupling
    motion = plan_link_motion(chain, posed.document, posed.poses, posed.Q[0])
    joints = []
    for k, (name, kind) in enumerate(zip(chain.joint_names, chain.joint_types)):
        lo, hi = float(chain.lower[k]), float(chain.upper[k])
        joints.append({"name": name, "type": kind, "continuous": bool(chain.continuous[k]),
                       "lower": _finite_or_none(lo), "upper": _finite_or_none(hi),
                       "min": lo if np.isfinite(lo) else -UNBOUNDED_SAMPLE_RANGE,
                       "max": hi if np.isfinite(hi) else UNBOUNDED_SAMPLE_RANGE})
    return {
        "name": chain.name, "base": chain.base, "tip": chain.tip, "n": chain.n, "m": chain.m,
        "joints": joints,
        "factors": [str(f) for f in chain.factor_names],
        "S": _rows(chain.screw_axes), "M": _rows(chain.home), "link_homes": [_rows(H) for H in chain.link_homes],
        "index": [int(i) for i in c.variable_index], "multiplier": [float(a) for a in c.multiplier],
        "offset": [float(b) for b in c.offset],
        "home": [float(x) for x in shown.q], "home_how": shown.how,
        "home_text": shown.sentence(chain, "Home (shown on open)"),
        **motion_data(motion, node_path),
        "tool": f"{ROOT}/tool", "root": ROOT, "root_offset": [float(x) for x in root_offset],
        "view": [float(x) for x in VIEW_DIRECTION], "size": float(size),
        "w_ref": _reference_manipulability(chain), "w_samples": REFERENCE_SAMPLES, "warn_fraction": WARN_FRACTION,
        "colors": [f"#{parts.AXIS_COLORS[i % len(parts.AXIS_COLORS)]:06x}" for i in range(chain.m)],
    }


def data_block(data: dict) -> str:
    """The data as a non-executed ``<script type="application/json">`` block (no '<' left raw)."""
    text = json.dumps(data, allow_nan=False, separators=(",", ":")).replace("<", "\\u003c")
    return f'<script type="application/json" id="urdfkin-data">{text}</script>\n'


STYLE = f"""
body {{ margin: 0; display: flex; font: 13px/1.35 system-ui, sans-serif; color: #1d2330; background: #f4f5f8; }}
#urdfkin-scene {{ flex: 1 1 auto; position: relative; min-width: 0; height: 100vh; }}
#meshcat-pane {{ width: 100%; height: 100vh; overflow: hidden; }}
#urdfkin-panel {{ flex: 0 0 {PANEL_WIDTH}; height: 100vh; overflow-y: auto; box-sizing: border-box;
  padding: 8px 10px; border-left: 1px solid #c9ccd6; background: #f4f5f8; }}
#urdfkin-panel h1 {{ font-size: 15px; margin: 0 0 4px; }}
#urdfkin-panel h2 {{ font-size: 12px; margin: 10px 0 3px; text-transform: uppercase; letter-spacing: .04em; color: #515a6e; }}
#urdfkin-message {{ background: #fde2e1; color: #8a1111; border: 1px solid #e08080; padding: 5px 7px; margin: 6px 0;
  border-radius: 3px; }}
#urdfkin-message[hidden] {{ display: none; }}
.uk-row {{ display: grid; grid-template-columns: 12px minmax(60px, 8em) 1fr 7.4em; gap: 5px; align-items: center; margin: 2px 0; }}
.uk-row span {{ white-space: nowrap; }}
.uk-row label {{ overflow: hidden; text-overflow: ellipsis; white-space: nowrap; }}
.uk-row input[type=range] {{ width: 100%; margin: 0; }}
.uk-row input[type=number] {{ width: calc(100% - 1.3em); box-sizing: border-box; font: inherit; text-align: right; }}
.uk-swatch {{ display: inline-block; width: 11px; height: 11px; border-radius: 2px; }}
.uk-out input[type=number] {{ background: #fde2e1; }}
.uk-buttons button {{ font: inherit; margin: 2px 4px 2px 0; padding: 2px 9px; }}
table.uk-num {{ border-collapse: collapse; font: 12px/1.3 ui-monospace, monospace; }}
table.uk-num td, table.uk-num th {{ padding: 1px 5px; text-align: right; }}
table.uk-num th {{ color: #515a6e; font-weight: normal; }}
.uk-wide {{ overflow-x: auto; }}
#urdfkin-summary {{ font: 12px/1.3 system-ui, sans-serif; }}
#urdfkin-summary th {{ text-align: left; white-space: nowrap; vertical-align: top; padding-left: 0; }}
#urdfkin-summary td {{ text-align: left; }}
#urdfkin-w.uk-warn {{ background: #d62728; color: white; padding: 1px 5px; border-radius: 3px; }}
#urdfkin-limits.uk-warn {{ color: #a31515; font-weight: 600; }}
.uk-legend div {{ margin: 1px 0; }}
.uk-note {{ color: #515a6e; font-size: 12px; }}
"""


def _e(text) -> str:
    return html.escape(str(text), quote=True)


def _summary_table(summary) -> str:
    if not summary:
        return ""
    rows = "".join(f"<tr><th>{_e(k)}</th><td>{_e(v)}</td></tr>" for k, v in summary)
    return f'<h2>Report</h2>\n<table class="uk-num uk-summary" id="urdfkin-summary">{rows}</table>\n'


def _slider_rows(data: dict) -> str:
    out = []
    for k, j in enumerate(data["joints"]):
        factors = [i for i, v in enumerate(data["index"]) if v == k]
        swatches = "".join(f'<span class="uk-swatch" style="background:{data["colors"][i]}"></span>' for i in factors[:1])
        unit = "m" if j["type"] == "P" else "°"
        lo = "−∞" if j["lower"] is None else f'{j["lower"]:.4g}'
        hi = "∞" if j["upper"] is None else f'{j["upper"]:.4g}'
        limits = f"limits [{lo}, {hi}] {'m' if j['type'] == 'P' else 'rad'}" + (
            " (continuous: slider ±π)" if j["continuous"] else "")
        out.append(
            f'<div class="uk-row" id="urdfkin-row-{k}" title="{_e(j["name"])}: {_e(limits)}">{swatches}'
            f'<label for="urdfkin-slider-{k}">{_e(j["name"])}</label>'
            f'<input type="range" id="urdfkin-slider-{k}" data-k="{k}" min="{j["min"]!r}" max="{j["max"]!r}" step="any">'
            f'<span><input type="number" id="urdfkin-value-{k}" data-k="{k}" step="any" aria-label="{_e(j["name"])} in {unit}"> {unit}</span>'
            "</div>")
    return "\n".join(out)


def _legend(data: dict) -> str:
    rows = []
    for i, (name, color, k, a, b) in enumerate(zip(data["factors"], data["colors"], data["index"], data["multiplier"],
                                                    data["offset"])):
        joint = data["joints"][k]
        shape = "arrow (prismatic, along v)" if joint["type"] == "P" else "line (revolute axis)"
        coupling = "" if (a == 1 and b == 0 and name == joint["name"]) else f' — θ = {a:g}·{_e(joint["name"])} + {b:g}'
        rows.append(f'<div><span class="uk-swatch" style="background:{color}"></span> axis {i + 1}: '
                    f'{_e(name)}, {shape}{coupling}</div>')
    rows.append('<div><span class="uk-swatch" style="background:#e41a1c"></span><span class="uk-swatch" '
                'style="background:#4daf4a"></span><span class="uk-swatch" style="background:#377eb8"></span> '
                'base and tool frames: x, y, z</div>')
    return "\n".join(rows)


def _matrix_table(table_id: str, rows: int, cols: int, row_names=None, col_names=None) -> str:
    head = "" if col_names is None else "<tr><th></th>" + "".join(f"<th>{_e(c)}</th>" for c in col_names) + "</tr>"
    body = "".join("<tr>" + (f"<th>{_e(row_names[r])}</th>" if row_names else "") + "<td>–</td>" * cols + "</tr>"
                   for r in range(rows))
    return f'<table class="uk-num" id="{table_id}">{head}{body}</table>'


def panel_html(data: dict, summary=None) -> str:
    """The panel beside the scene (static HTML; the script fills in the numbers)."""
    n = data["n"]
    cols = [f"q{k + 1}" for k in range(n)]
    return f"""<div id="urdfkin-panel">
<h1>{_e(data["name"])}: {_e(data["base"])} → {_e(data["tip"])}</h1>
<div class="uk-note" id="urdfkin-caption">{_e(data["home_text"])}</div>
<div id="urdfkin-message" role="alert" hidden></div>
{_summary_table(summary)}<h2>Joints</h2>
<div class="uk-note">Revolute joints in degrees, prismatic in metres; the link <code>#q=…</code> is in radians/metres.</div>
<div class="uk-buttons"><button id="urdfkin-home" type="button" title="{_e(data["home_how"])}">home</button><button id="urdfkin-random" type="button">random within limits</button><button id="urdfkin-zero" type="button">zero</button></div>
<div id="urdfkin-limits">–</div>
{_slider_rows(data)}
<h2>Tool pose T_base_tip(q)</h2>
<div>position <span id="urdfkin-position">–</span> m</div>
<div>roll, pitch, yaw <span id="urdfkin-rpy">–</span>° <span class="uk-note">(R = Rz(yaw) Ry(pitch) Rx(roll))</span></div>
{_matrix_table("urdfkin-T", 4, 4)}
<h2>Space Jacobian J<sup>s</sup>(q), 6×{n}</h2>
<div class="uk-wide">{_matrix_table("urdfkin-J", 6, n, ["ωx", "ωy", "ωz", "vx", "vy", "vz"], cols)}</div>
<h2>Manipulability</h2>
<div>w = <span id="urdfkin-w">–</span> <span class="uk-note" id="urdfkin-w-note"></span></div>
<div class="uk-note">w = √det(J Jᵀ) of the world-aligned Jacobian (for n &lt; 6: the product of its n singular values);
warning colour below {WARN_FRACTION:g}× the median over {data["w_samples"]} random configurations within the limits
({data["w_ref"]:.4g}).</div>
<h2>Screw axes (moved by the joints before them)</h2>
<div class="uk-legend">{_legend(data)}</div>
<pre id="urdfkin-state" hidden></pre>
</div>
"""
