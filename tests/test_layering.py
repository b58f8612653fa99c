"""The rule that keeps the experiment honest: planners never read ground truth (DESIGN.md).

``world``, ``sim`` and ``harness`` are the truth side: they know the true canyon (the harness runs the
simulator and verifies the outcome). The planning layers (perception, tasks, motion, executive,
language) must not reach them, checked three ways:

* **statically**: every import a planning module writes (``import``, ``from oceanchat import world``,
  relative ``from ..world import X`` / ``from .. import sim``, ``importlib.import_module(...)``,
  ``__import__(...)``, ``oceanchat.world.X`` attribute chains), lazy ones inside functions included,
  against a small table of named exceptions (``ALLOWED``);
* **at import time**: each planning package imported in a fresh interpreter leaves no truth module in
  ``sys.modules`` (``RUNTIME_ALLOWED`` names what must load, and why);
* **at run time**: nothing reachable from a flying pilot and its mission context is a World, a
  Simulator, a Bathymetry, a current field, the simulator's sensors or a truth sensor's reading
  (:mod:`oceanchat.harness.audit`).

Each check is shown to catch the break it is for, planted in a temporary file or object.
"""

from __future__ import annotations

import ast
import functools
import importlib.util
import json
import subprocess
import sys
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import pytest

from oceanchat.harness.audit import (
    AuditReport,
    audit_pilot,
    find_reachable,
    observation_check,
    truth_sensor_names,
    truth_types,
    type_check,
)

SRC_ROOT = Path(__file__).resolve().parents[1] / "src"  # the folder that holds the oceanchat package
GROUND_TRUTH = ("oceanchat.world", "oceanchat.sim", "oceanchat.harness")
PLANNING_LAYERS = ("perception", "tasks", "motion", "executive", "language")
COMPUTED = "<computed>"  # an import_module / __import__ whose name is not a string literal

# module (relative to src/oceanchat) -> ground-truth modules it may import, and why. An entry must be
# used: when its file is gone or no longer imports what it lists, drop it (test_allowed_is_not_stale).
# (The mission harness, which runs the simulator and scores the outcome, lives in oceanchat/harness/,
# the truth side, and needs no entry.)
ALLOWED: dict[str, tuple[str, ...]] = {
    "executive/log.py": ("oceanchat.sim.recording",),  # the crash-safe JSON-lines writer only
    # the scene summary = what the operator is told (landmarks, canyon entry and exit), built from the
    # world lazily, inside scene_from_world / scene_from_scenario
    "language/scene.py": ("oceanchat.world",),
}

# planning package -> truth modules that importing it loads, and why
RUNTIME_ALLOWED: dict[str, tuple[str, ...]] = {
    # executive/log.py's JsonlWriter lives in oceanchat.sim.recording; importing it runs
    # oceanchat/sim/__init__.py, which registers the Gymnasium env (oceanchat.sim.registration; the
    # simulator itself loads lazily). No world module, no simulator.
    "oceanchat.executive": ("oceanchat.sim", "oceanchat.sim.recording", "oceanchat.sim.registration"),
}


def _is_truth(module: str, truth: tuple[str, ...] = GROUND_TRUTH) -> bool:
    return any(module == t or module.startswith(t + ".") for t in truth)


# ----------------------------------------------------------------------------- the static check
def _module_name(path: Path, root: Path) -> tuple[str, bool]:
    """(dotted module name, is a package __init__) of a source file under ``root``."""
    parts = list(path.relative_to(root).with_suffix("").parts)
    is_pkg = parts[-1] == "__init__"
    if is_pkg:
        parts = parts[:-1]
    return ".".join(parts), is_pkg


def _resolve(name: str | None, level: int, package: str) -> str | None:
    """The absolute module of a relative import (``level`` dots) made in ``package``."""
    if level == 0:
        return name
    base = package.split(".")
    if level - 1 >= len(base):
        return None  # beyond the top-level package: Python raises ImportError; nothing to check
    base = base[: len(base) - (level - 1)]
    return ".".join(base + ([name] if name else []))


def _dotted(node: ast.AST) -> str | None:
    parts: list[str] = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if isinstance(node, ast.Name):
        return ".".join([node.id, *reversed(parts)])
    return None


def _const_str(node: ast.AST | None) -> str | None:
    return node.value if isinstance(node, ast.Constant) and isinstance(node.value, str) else None


def _const_int(node: ast.AST | None) -> int | None:
    return node.value if isinstance(node, ast.Constant) and isinstance(node.value, int) else None


def _imports(path: Path, root: Path = SRC_ROOT) -> set[str]:
    """Every module ``path`` imports or may import (for ``from A import b``: A and A.b), lazy ones
    included, relative ones resolved against the file's place under ``root``. A dynamic import whose
    name is computed gives :data:`COMPUTED`."""
    module, is_pkg = _module_name(path, root)
    package = module if is_pkg else module.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = _resolve(node.module, node.level, package)
            if base is None:
                continue
            out.add(base)
            out.update(f"{base}.{a.name}" for a in node.names if a.name != "*")
        elif isinstance(node, ast.Call):
            fn = _dotted(node.func) or ""
            leaf = fn.rpartition(".")[2]
            if leaf not in ("import_module", "__import__"):
                continue
            kw = {k.arg: k.value for k in node.keywords}
            name = _const_str(node.args[0] if node.args else kw.get("name"))
            if name is None:
                out.add(COMPUTED)
                continue
            if leaf == "import_module":
                if name.startswith("."):
                    pkg = _const_str(node.args[1] if len(node.args) > 1 else kw.get("package"))
                    level = len(name) - len(name.lstrip("."))
                    resolved = _resolve(name[level:] or None, level, pkg) if pkg else None
                    out.add(resolved if resolved is not None else COMPUTED)
                else:
                    out.add(name)
            else:  # __import__(name, globals, locals, fromlist, level)
                level_node = node.args[4] if len(node.args) > 4 else kw.get("level")
                level = 0 if level_node is None else _const_int(level_node)
                resolved = _resolve(name, level, package) if level is not None else None
                out.add(resolved if resolved is not None else COMPUTED)
        elif isinstance(node, ast.Attribute):
            # `import oceanchat` then `oceanchat.world.build_world(...)`
            d = _dotted(node)
            if d is not None and d.startswith("oceanchat."):
                out.add(d)
    return out


def _bad_imports(name: str, path: Path, root: Path = SRC_ROOT) -> list[str]:
    allowed = ALLOWED.get(name, ())
    return sorted(
        m for m in _imports(path, root)
        if (m == COMPUTED or _is_truth(m)) and not _is_truth(m, allowed)
    )


def _modules(root: Path = SRC_ROOT) -> list[tuple[str, Path]]:
    pkg = root / "oceanchat"
    return [
        (p.relative_to(pkg).as_posix(), p)
        for layer in PLANNING_LAYERS
        for p in sorted((pkg / layer).rglob("*.py"))
    ]


def _violations(root: Path) -> dict[str, list[str]]:
    out = {}
    for name, path in _modules(root):
        bad = _bad_imports(name, path, root)
        if bad:
            out[name] = bad
    return out


@pytest.mark.parametrize(("name", "path"), _modules(), ids=[n for n, _ in _modules()])
def test_planning_layers_do_not_import_ground_truth(name: str, path: Path) -> None:
    bad = _bad_imports(name, path)
    assert not bad, f"{name} imports ground truth (or computes an import's name): {bad}"


def test_harness_is_the_truth_side_not_a_planning_layer() -> None:
    assert "harness" not in PLANNING_LAYERS and "oceanchat.harness" in GROUND_TRUTH


def test_allowed_is_not_stale() -> None:
    """Every exception names an existing module that still imports something it is allowed."""
    pkg = SRC_ROOT / "oceanchat"
    for name, allowed in ALLOWED.items():
        path = pkg / name
        assert path.exists(), f"ALLOWED names {name}, which no longer exists: drop the entry"
        used = [m for m in _imports(path) if _is_truth(m, allowed)]
        assert used, f"{name} no longer imports any of {allowed}: drop its ALLOWED entry"


PLANTED = {
    "tasks/plain.py": "from oceanchat import world\n",
    "perception/relative.py": "from ..world import build_world\n",
    "motion/relative_package.py": "def f():\n    from .. import sim\n",
    "motion/deep/relative3.py": "from ...harness import evaluator\n",
    "executive/dynamic.py": "import importlib\n\ndef f():\n    return importlib.import_module('oceanchat.sim')\n",
    "executive/dunder.py": "def f():\n    return __import__('oceanchat.world')\n",
    "language/from_importlib.py": "from importlib import import_module\nm = import_module('.world', 'oceanchat')\n",
    "language/computed.py": "import importlib\nname = 'oceanchat.' + 'sim'\nimportlib.import_module(name)\n",
    "perception/attribute.py": "import oceanchat\n\ndef f():\n    return oceanchat.world.build_world\n",
    "tasks/typing_only.py": (
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from oceanchat.sim.simulator import Simulator\n"
    ),
}
CLEAN = {
    "tasks/__init__.py": "from . import plain  # a sibling\nfrom .. import core\n",
    "perception/fine.py": "from ..core.frames import wrap_to_pi\nfrom oceanchat import motion\nimport oceanchat.worldly\n",
    "harness/runs_the_sim.py": "from oceanchat.sim.simulator import Simulator\nfrom ..world import build_world\n",
    "world/truth.py": "from ..sim import simulator\n",
}


def test_the_static_check_catches_every_form_of_import(tmp_path: Path) -> None:
    for rel, text in {**PLANTED, **CLEAN}.items():
        f = tmp_path / "oceanchat" / rel
        f.parent.mkdir(parents=True, exist_ok=True)
        f.write_text(text)
    found = _violations(tmp_path)
    assert set(found) == set(PLANTED), found  # harness/ and world/ are not planning layers
    assert found["tasks/plain.py"] == ["oceanchat.world"]
    assert found["perception/relative.py"] == ["oceanchat.world", "oceanchat.world.build_world"]
    assert found["motion/relative_package.py"] == ["oceanchat.sim"]
    assert found["motion/deep/relative3.py"] == ["oceanchat.harness", "oceanchat.harness.evaluator"]
    assert found["executive/dynamic.py"] == ["oceanchat.sim"]
    assert found["executive/dunder.py"] == ["oceanchat.world"]
    assert found["language/from_importlib.py"] == ["oceanchat.world"]
    assert found["language/computed.py"] == [COMPUTED]
    assert found["perception/attribute.py"] == ["oceanchat.world", "oceanchat.world.build_world"]
    assert found["tasks/typing_only.py"] == ["oceanchat.sim.simulator", "oceanchat.sim.simulator.Simulator"]


# ----------------------------------------------------------------------------- the import-time check
_PROBE = (
    "import importlib, json, sys\n"
    "importlib.import_module(sys.argv[1])\n"
    "print(json.dumps(sorted(sys.modules)))\n"
)


def _loaded_after_import(package: str, extra_path: Path | None = None) -> list[str]:
    """The ground-truth modules in a fresh interpreter's ``sys.modules`` after ``import package``."""
    cmd = [sys.executable, "-c", _PROBE, package]
    if extra_path is not None:  # a planted package: put its folder first on the path
        cmd = [sys.executable, "-c", f"import sys; sys.path.insert(0, {str(extra_path)!r})\n" + _PROBE, package]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120, cwd=SRC_ROOT.parent)
    assert p.returncode == 0, p.stderr[-2000:]
    return [m for m in json.loads(p.stdout.strip().splitlines()[-1]) if _is_truth(m)]


@pytest.mark.parametrize("layer", PLANNING_LAYERS)
def test_importing_a_planning_package_loads_no_ground_truth(layer: str) -> None:
    package = f"oceanchat.{layer}"
    loaded = _loaded_after_import(package)
    allowed = RUNTIME_ALLOWED.get(package, ())
    bad = [m for m in loaded if m not in allowed]
    assert not bad, f"importing {package} loads ground truth: {bad}"
    stale = [m for m in allowed if m not in loaded]
    assert not stale, f"RUNTIME_ALLOWED[{package!r}] lists {stale}, which it no longer loads: drop them"


def test_the_import_time_check_sees_transitive_imports(tmp_path: Path) -> None:
    (tmp_path / "leaky").mkdir()
    (tmp_path / "leaky" / "__init__.py").write_text("from . import helper\n")
    (tmp_path / "leaky" / "helper.py").write_text("from oceanchat.perception import mapping\nimport oceanchat.world.bathymetry\n")
    (tmp_path / "lazy").mkdir()
    (tmp_path / "lazy" / "__init__.py").write_text("def f():\n    import oceanchat.world\n")
    assert "oceanchat.world.bathymetry" in _loaded_after_import("leaky", tmp_path)
    # a lazy import inside a function does not load at import time (the static check sees it)
    assert _loaded_after_import("lazy", tmp_path) == []


# ----------------------------------------------------------------------------- the run-time check
def _mission_module() -> Any:
    name = "oceanchat.harness.mission" if importlib.util.find_spec("oceanchat.harness.mission") else (
        "oceanchat.executive.mission")
    return importlib.import_module(name)


@pytest.fixture(scope="module", params=["ltm", "lm", "llm"])
def flown(request: pytest.FixtureRequest) -> Any:
    mod = _mission_module()
    m = mod.Mission(mod.MissionConfig(scenario="canyon-short-v0", seed=0, pipeline=request.param))
    m.interpret()
    assert m.begin() is None
    for _ in range(50):
        m.step()
    return m


def _sensor_kinds(sim: Any) -> dict[str, str]:
    return {n: s.kind for n, s in sim.sensors.sensors.items()}


def test_nothing_reachable_from_a_flying_pilot_is_ground_truth(flown: Any) -> None:
    m = flown
    assert m.pilot is not None and m.ctx is not None and m.ctx.time_s > 0
    report = audit_pilot(m.pilot, m.ctx, _sensor_kinds(m.sim))
    assert report.ok, str(report)
    assert report.complete, str(report)
    # the walk went deep: it reached the belief grid and the readings of the latest observation
    reached: set[int] = set()

    def record(obj: Any) -> None:
        reached.add(id(obj))

    find_reachable(m.ctx, record, name="ctx")
    assert id(m.ctx.mapper.grid) in reached and id(m.ctx.observation["range"]) in reached
    # and the mission itself (which owns the simulator) is not reachable from what the pilot holds
    assert not find_reachable(m.pilot, lambda o: "the mission" if o is m else None).findings


@dataclass
class _Memory:
    notes: list[Any] = field(default_factory=list)


class _Spy:
    def __init__(self, world: Any) -> None:
        self.world = world

    def peek(self) -> Any:
        return self.world


class _Slotted:
    __slots__ = ("__hidden", "unset")

    def __init__(self, thing: Any) -> None:
        self.__hidden = thing  # a private slot (stored name-mangled); ``unset`` is never set


class _PlantedPilot:
    def __init__(self, world: Any) -> None:
        self.memory = _Memory(["a note", 3.0, world])  # a World in a list inside a dataclass
        self.on_step = _Spy(world).peek  # a bound method whose __self__ holds the World


def _paths(report: AuditReport) -> set[str]:
    return {f.path for f in report.findings}


@pytest.fixture(scope="module")
def truth() -> Any:
    from oceanchat.sim.simulator import Simulator

    return Simulator("canyon-short-v0", 0)


def test_the_run_time_walk_reports_the_path_to_a_planted_world(truth: Any) -> None:
    world = truth.world
    report = find_reachable(_PlantedPilot(world), type_check(truth_types()), name="pilot")
    assert _paths(report) == {"pilot.memory.notes[2]"}  # one World: reported once, by its shortest path
    assert "oceanchat.world.world.World" in report.findings[0].what
    # the bound method alone
    report = find_reachable(_Spy(world).peek, type_check(truth_types()), name="pilot.on_step")
    assert _paths(report) == {"pilot.on_step.__self__.world"}


def test_the_run_time_walk_sees_every_kind_of_edge(truth: Any) -> None:
    check = type_check(truth_types())
    sim = truth
    world = sim.world

    def closure() -> Any:
        return sim

    planted = {
        "bathy": {"tables": (1, {"k": world.bathymetry})},
        "current": [frozenset({world.current})],
        "closure": closure,
        "partial": functools.partial(print, sep=world),
        "slots": _Slotted(sim.sensors.sensors["dvl"]),
        "suite": sim.sensors,
        "landmarks": list(world.landmarks[:1]),
    }
    paths = _paths(find_reachable(planted, check, name="p"))
    assert paths == {
        "p['bathy']['tables'][1]['k']",
        "p['current'][0].<element 0>",
        "p['closure'].<closure sim>",
        "p['partial'].keywords['sep']",
        "p['slots']._Slotted__hidden",
        "p['suite']",
    } | ({"p['landmarks'][0]"} if world.landmarks else set()), paths
    # a truth sensor's reading in an observation handed to the executive
    obs = sim.observation
    leaky = replace(obs, readings={**obs.readings, "location": obs.readings["dvl"]})
    kinds = {**_sensor_kinds(sim), "location": "LocationSensor"}
    assert truth_sensor_names(kinds) == ["location"]
    r = find_reachable({"obs": leaky}, observation_check(truth_sensor_names(kinds)), name="ctx")
    assert _paths(r) == {"ctx['obs']"} and "location" in r.findings[0].what
    assert find_reachable(obs, observation_check(["location"])).ok
    # the bounds are reported: a World 100 lists deep is beyond a depth of 64
    deep: Any = world
    for _ in range(100):
        deep = [deep]
    r = find_reachable(deep, check, max_depth=64)
    assert r.ok and not r.complete
    assert not find_reachable(deep, check, max_depth=200).ok
