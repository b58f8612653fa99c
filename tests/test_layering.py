"""The rule that keeps the experiment honest: planners never read ground truth.

``world`` and ``sim`` know the true canyon. The planning layers may import neither (nor anything that
imports them), except the executive's mission harness, which runs the simulator and scores the outcome,
and the language layer's scene-summary builder, which summarises what the operator is told (landmarks,
canyon entry and exit). The check reads every module's imports, including lazy ones inside functions.
"""

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "oceanchat"
GROUND_TRUTH = ("oceanchat.world", "oceanchat.sim")
PLANNING_LAYERS = ("perception", "tasks", "motion", "executive", "language")
# module -> ground-truth packages it may import, and why
ALLOWED = {
    "executive/mission.py": GROUND_TRUTH,  # the harness: runs the simulator, scores the outcome
    "executive/log.py": ("oceanchat.sim.recording",),  # crash-safe JSON-lines writer only
    "executive/commands.py": GROUND_TRUTH,  # the CLI: builds the scenario
    "language/scene.py": ("oceanchat.world",),  # scene summary = what the operator is told
    "language/commands.py": ("oceanchat.world",),
}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.add(node.module)
        elif isinstance(node, ast.Call) and getattr(node.func, "attr", "") == "import_module" and node.args:
            arg = node.args[0]
            if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                out.add(arg.value)
    return out


def _modules():
    for layer in PLANNING_LAYERS:
        for path in sorted((SRC / layer).rglob("*.py")):
            yield path.relative_to(SRC).as_posix(), path


@pytest.mark.parametrize(("name", "path"), list(_modules()), ids=[n for n, _ in _modules()])
def test_planning_layers_do_not_import_ground_truth(name, path):
    allowed = ALLOWED.get(name, ())
    bad = [
        m
        for m in _imports(path)
        if m.startswith(GROUND_TRUTH) and not any(m == a or m.startswith(a + ".") for a in allowed)
    ]
    assert not bad, f"{name} imports ground truth: {bad}"


def test_the_check_sees_lazy_imports(tmp_path):
    f = tmp_path / "m.py"
    f.write_text(
        "def f():\n    from oceanchat.world import build_world\n    import importlib\n"
        "    importlib.import_module('oceanchat.sim')\n"
    )
    assert {"oceanchat.world", "oceanchat.sim"} <= _imports(f)
