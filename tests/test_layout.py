"""The package's one way in and its layers (README, Architecture): subpackages reachable after a bare
``import urdfkin``, and no module importing a layer above its own."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "urdfkin"

FRESH = """
import sys
import urdfkin
assert "pinocchio" not in sys.modules and "numba" not in sys.modules, "import urdfkin must stay cheap"
assert callable(urdfkin.ik.solve) and callable(urdfkin.control.joint_path) and callable(urdfkin.viz.export_html)
names = dir(urdfkin)
for name in ("ik", "control", "viz", "workspace", "lie", "kernels", "model", "load", "validate", "from_dh", "to_dh", "Chain"):
    assert name in names, name
print("ok")
"""


def test_subpackages_work_after_a_bare_import():
    out = subprocess.run([sys.executable, "-c", FRESH], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]


def _urdfkin_imports(path: Path) -> set[str]:
    """Absolute names of the urdfkin modules ``path`` imports (relative imports resolved)."""
    tree = ast.parse(path.read_text())
    package = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts[:-1])
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("urdfkin")}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            if module.startswith("urdfkin"):
                found |= {module} | {f"{module}.{a.name}" for a in node.names}
    return found


# layer → the urdfkin modules it may import (prefixes)
ALLOWED = {
    "urdfkin/lie": ("urdfkin.lie", "urdfkin.errors", "urdfkin.constants"),
    "urdfkin/kernels": ("urdfkin.kernels", "urdfkin.constants"),
}
FORBIDDEN_BELOW_CLI = ("urdfkin.cli",)


@pytest.mark.parametrize("folder", sorted(ALLOWED))
def test_the_lower_layers_import_nothing_above_them(folder):
    for path in sorted((PACKAGE.parent / folder).glob("*.py")):
        for name in _urdfkin_imports(path):
            assert name.startswith(ALLOWED[folder]), f"{path.name} imports {name}"


def test_no_library_module_imports_the_cli():
    for path in sorted(PACKAGE.rglob("*.py")):
        if "cli" in path.relative_to(PACKAGE).parts or path.name == "__main__.py":
            continue
        for name in _urdfkin_imports(path):
            assert not name.startswith(FORBIDDEN_BELOW_CLI), f"{path.relative_to(PACKAGE)} imports {name}"


@pytest.mark.parametrize("module", ["urdfkin", "urdfkin.cli"])
def test_python_dash_m_runs_the_command(module):
    """``python -m urdfkin`` and ``python -m urdfkin.cli`` both run the urdfkin command."""
    out = subprocess.run([sys.executable, "-m", module, "info", "planar_2r"], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0 and "chain: base_link -> tool, 2 joints, RR" in out.stdout, out.stderr[-2000:]
