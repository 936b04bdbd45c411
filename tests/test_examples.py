"""Every scene in examples/ (and its subfolders, e.g. examples/fig7/) is valid and renders
(small), showing its features; the generated ones are up to date with their generators."""

from __future__ import annotations

import json
import runpy
from pathlib import Path

import numpy as np
import pytest

import groovers

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted((ROOT / "examples").rglob("*.json"))


def _id(path: Path) -> str:
    return path.relative_to(ROOT / "examples").with_suffix("").as_posix()


def test_there_are_examples() -> None:
    assert len(EXAMPLES) >= 6
    # The paper's Fig. 7, one scene a panel (docs/fig7.md).
    assert len([p for p in EXAMPLES if p.parent.name == "fig7"]) == 6


def test_fig7_scenes_are_those_make_fig7_writes() -> None:
    made = runpy.run_path(str(ROOT / "examples" / "fig7" / "make_fig7.py"), run_name="example")
    assert sorted(made["SCENES"]) == sorted(p.stem for p in EXAMPLES if p.parent.name == "fig7")
    for name, make in made["SCENES"].items():
        stored = json.loads((ROOT / "examples" / "fig7" / f"{name}.json").read_text())
        assert stored == json.loads(json.dumps(make())), (
            f"examples/fig7/{name}.json is stale: run python examples/fig7/make_fig7.py")


def test_mesh_scenes_are_those_make_meshes_writes() -> None:
    made = runpy.run_path(str(ROOT / "examples" / "meshes" / "make_meshes.py"), run_name="example")
    folder = ROOT / "examples" / "meshes"
    assert sorted(made["SCENES"]) == sorted(p.stem for p in EXAMPLES if p.parent == folder)
    for name, make in made["SCENES"].items():
        stored = json.loads((folder / f"{name}.json").read_text())
        assert stored == json.loads(json.dumps(make())), (
            f"examples/meshes/{name}.json is stale: run python examples/meshes/make_meshes.py")


@pytest.mark.gpu
@pytest.mark.parametrize("path", EXAMPLES, ids=_id)
def test_example_renders(path: Path) -> None:
    frame = groovers.render(path, 96, 72, aovs=("color", "position"))
    hit = frame.position[..., 3] == 1
    assert hit.mean() > 0.3, "the surface fills much of the view"
    assert np.any(np.abs(frame.position[..., 2][hit]) > 1e-3), "features are seen"
