"""Specialised pipelines (issue 7; crates/groovers-gpu/src/specialization.rs) give the images of
the general pipeline bit for bit.

A surface none of whose features has a round cap, or is perturbed, is traced by pipelines
compiled without that code, a colour-only frame by pipelines without the AOV writes, and a frame
lit by one directional light alone by pipelines that shade with that light only (WGSL
`override` constants). Every AOV of every frame must be the
general pipeline's (``GROOVERS_SPECIALIZE=off``), exactly: what is dropped is code whose
condition is false for every segment. The scenes cover each specialisation (neither part,
round caps only, both), the one- and two-pass renderers, "auto" antialiasing (its line and
sample passes), supersampling and a mesh.
"""

from __future__ import annotations

import json
import pathlib
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import groovers
from groovers import _render as render_module
import scenes

ROOT = pathlib.Path(__file__).resolve().parent.parent
AOVS = ("color", "position", "normal", "material", "depth")


def _example(name: str) -> Callable[[], dict[str, Any]]:
    path = ROOT / "examples" / name

    def load() -> dict[str, Any]:
        scene: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
        # Mesh files are named relative to the scene file.
        if isinstance(scene.get("mesh"), dict) and "file" in scene["mesh"]:
            scene["mesh"]["file"] = str(path.parent / scene["mesh"]["file"])
        return scene

    return load


#: Scene, and the (round_ends, perturbed) parts its surface needs.
SCENES: dict[str, tuple[Callable[[], dict[str, Any]], tuple[bool, bool]]] = {
    "oblique_crossing": (scenes.oblique_crossing, (False, False)),
    "ridge_cut_by_groove": (scenes.ridge_cut_by_groove, (False, False)),
    "butt_ends": (lambda: scenes.butt_ends("grazing"), (False, False)),
    "closed_one_sided": (lambda: scenes.closed_one_sided("oblique"), (False, False)),
    # Free ends take round caps unless the path says otherwise: the joints that end at the
    # plane's edge.
    "small_brick_wall": (lambda: scenes.small_brick_wall("grazing"), (True, False)),
    "t_junction": (lambda: scenes.t_junction("oblique"), (True, False)),
    "round_caps": (lambda: scenes.round_caps("grazing"), (True, False)),
    "closed_loop_step": (scenes.closed_loop_step, (False, True)),
    "taper_round_caps": (scenes.taper_round_caps, (True, True)),
    "crossing-grooves": (_example("crossing-grooves.json"), (False, False)),
    "dovetail-grazing": (_example("dovetail-grazing.json"), (False, False)),
    "free-scratches": (_example("free-scratches.json"), (True, False)),
    "fluted-column": (_example("meshes/fluted-column.json"), (True, False)),
}

#: Renderers per setting: the setting is read when a renderer uploads a surface.
_RENDERERS: dict[str, dict[str, Any]] = {}


def _render(scene: dict[str, Any], specialize: bool, monkeypatch: pytest.MonkeyPatch,
            aovs: tuple[str, ...] = AOVS, **kw: Any) -> groovers.Frame:
    with monkeypatch.context() as m:
        if specialize:
            m.delenv("GROOVERS_SPECIALIZE", raising=False)
        else:
            m.setenv("GROOVERS_SPECIALIZE", "off")
        m.setattr(render_module, "_renderers", _RENDERERS.setdefault(str(specialize), {}))
        return groovers.render(scene, 40, 30, aovs=aovs, **kw)


def _assert_same(a: groovers.Frame, b: groovers.Frame) -> None:
    for aov in AOVS:
        x, y = np.asarray(a[aov]), np.asarray(b[aov])
        differ = ~((x == y) | (np.isnan(x) & np.isnan(y)))
        assert not differ.any(), f"{aov}: {int(differ.sum())} values differ"


#: The meshes' scenes, which have one renderer of their own (the plane's one and two passes
#: do not apply).
MESHES = {"fluted-column"}


@pytest.mark.gpu
@pytest.mark.parametrize(("name", "passes"), [
    (name, passes) for name in sorted(SCENES) for passes in ("one", "two")
    if passes == "one" or name not in MESHES])
def test_specialised_pipelines_render_the_general_image(
        name: str, passes: str, monkeypatch: pytest.MonkeyPatch) -> None:
    make, _ = SCENES[name]
    monkeypatch.setenv("GROOVERS_PASSES", passes)
    general = _render(make(), False, monkeypatch)
    specialised = _render(make(), True, monkeypatch)
    _assert_same(general, specialised)
    assert len(np.unique(general.color.reshape(-1, 4), axis=0)) > 10, "the scene shows no detail"
    # Colour alone: the pipelines without the AOV writes.
    colour_only = _render(make(), True, monkeypatch, aovs=("color",))
    assert np.array_equal(colour_only.color, general.color)


#: Scenes lit again by one directional light alone (the test scenes have a point light too),
#: whose frames are shaded by the pipelines for one directional light (`ANY_LIGHTS` false).
ONE_SUN = ["oblique_crossing", "small_brick_wall", "closed_loop_step", "taper_round_caps",
           "fluted-column"]


@pytest.mark.gpu
@pytest.mark.parametrize(("name", "passes"), [
    (name, passes) for name in ONE_SUN for passes in ("one", "two")
    if passes == "one" or name not in MESHES])
def test_one_directional_light_renders_the_general_image(
        name: str, passes: str, monkeypatch: pytest.MonkeyPatch) -> None:
    make, _ = SCENES[name]
    monkeypatch.setenv("GROOVERS_PASSES", passes)

    def one_sun() -> dict[str, Any]:
        scene = make()
        scene["lights"] = [{"type": "directional", "to_light": [0.3, -0.5, 0.8],
                            "color": [1, 0.9, 0.8], "intensity": 0.9}]
        return scene

    general = _render(one_sun(), False, monkeypatch)
    specialised = _render(one_sun(), True, monkeypatch)
    _assert_same(general, specialised)
    colour_only = _render(one_sun(), True, monkeypatch, aovs=("color",))
    assert np.array_equal(colour_only.color, general.color)
    if name not in MESHES:  # ("auto" is written for the plane)
        auto = _render(one_sun(), True, monkeypatch, aovs=("color",), antialias="auto")
        assert np.array_equal(auto.color, _render(one_sun(), False, monkeypatch, aovs=("color",),
                                                  antialias="auto").color)


@pytest.mark.gpu
@pytest.mark.parametrize(
    "name", ["crossing-grooves", "butt_ends", "small_brick_wall", "closed_loop_step"])
@pytest.mark.parametrize("antialias", ["auto", 2])
def test_specialised_antialiasing_renders_the_general_image(
        name: str, antialias: str | int, monkeypatch: pytest.MonkeyPatch) -> None:
    make, _ = SCENES[name]
    general = _render(make(), False, monkeypatch, antialias=antialias)
    specialised = _render(make(), True, monkeypatch, antialias=antialias)
    _assert_same(general, specialised)
    colour_only = _render(make(), True, monkeypatch, aovs=("color",), antialias=antialias)
    assert np.array_equal(colour_only.color, general.color)


@pytest.mark.parametrize("name", sorted(SCENES))
def test_the_specialisation_is_what_the_features_need(name: str, tmp_path: pathlib.Path) -> None:
    """What a surface's pipelines keep, as the export's manifest reports it (the same
    `Specialization::needed_by` the renderer uses)."""
    make, (round_ends, perturbed) = SCENES[name]
    scene = make()
    if name in MESHES:
        # The export is of the plane; what the features need does not depend on the mesh.
        scene["mesh"] = {"type": "plane", "size": [1, 1]}
    groovers.export(scene, tmp_path / "export")
    manifest = json.loads((tmp_path / "export" / "manifest.json").read_text(encoding="utf-8"))
    assert manifest["shader"]["constants"] == {
        "ROUND_ENDS": round_ends, "PERTURBED": perturbed, "AOVS": True, "ANY_LIGHTS": True}
