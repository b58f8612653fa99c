"""Lazy package exports: importing a package (for `oceanchat --help`, a scenario read) does not import
the heavy modules behind its names, and every exported name still resolves."""

from __future__ import annotations

import importlib
import subprocess
import sys

import pytest

LAZY_PACKAGES = ("oceanchat.world", "oceanchat.vehicle", "oceanchat.web")


def test_reading_a_scenario_imports_neither_trimesh_nor_scipy_nor_numba() -> None:
    code = ("import sys, oceanchat.world, oceanchat.vehicle, oceanchat.web; "
            "from oceanchat.world.scenario import get_scenario; get_scenario('reef-survey-v0'); "
            "print(sorted(m for m in ('trimesh', 'scipy.spatial', 'scipy.ndimage', 'numba', 'fastapi') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]", out


@pytest.mark.parametrize("package", LAZY_PACKAGES)
def test_every_exported_name_resolves_and_an_unknown_one_says_so(package: str) -> None:
    mod = importlib.import_module(package)
    assert sorted(mod.__all__) == sorted(dir(mod))
    for name in mod.__all__:
        assert getattr(mod, name) is not None, name
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        mod.nope  # noqa: B018
