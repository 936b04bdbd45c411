"""``groovers export`` / :func:`groovers.export` (docs/export.md): the folder's files, the
manifest (checksums, the binding interface against the WGSL, the uniform layout), the atomic
write and its refusals, the command's output, and ``examples/wgpu-viewer`` — a loader that uses
plain wgpu and no groovers crate — rendering the export exactly as :func:`groovers.render`
does."""

from __future__ import annotations

import hashlib
import json
import os
import pathlib
import re
import struct
import subprocess
from typing import Any

import numpy as np
import pytest
import scenes
from PIL import Image

import groovers
from groovers import _native
from groovers.cli import main

ROOT = pathlib.Path(__file__).resolve().parent.parent
FILES = ["grid.bin", "data.bin", "groovers.wgsl", "manifest.json"]

# The scenes the viewer is compared on: the README's example, free round caps (cones,
# half-cylinders, an asymmetric profile's seam), T-junctions, and perturbed paths (tapering
# round caps, sine-width cracks).
COMPARED = {
    "crossing-grooves": lambda: json.loads(
        (ROOT / "examples" / "crossing-grooves.json").read_text(encoding="utf-8")),
    "round_caps": lambda: scenes.round_caps("oblique"),
    "t_junction": lambda: scenes.t_junction("grazing"),
    "taper_round_caps": scenes.taper_round_caps,
    "perturbed_t_junction": scenes.perturbed_t_junction,
}


def viewer() -> pathlib.Path:
    """The wgpu-viewer binary that `cargo build` / `cargo test` (scripts/test.sh) leaves in the
    target folder's debug profile; a failure, not a skip, where it is missing."""
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    exe = target / "debug" / ("wgpu-viewer.exe" if os.name == "nt" else "wgpu-viewer")
    if not exe.is_file():
        pytest.fail(f"{exe} is missing: run `cargo build -p wgpu-viewer` first (scripts/test.sh's "
                    "`cargo test` builds it)", pytrace=False)
    return exe


def manifest(folder: pathlib.Path) -> dict[str, Any]:
    return json.loads((folder / "manifest.json").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def crossing(tmp_path_factory: pytest.TempPathFactory) -> pathlib.Path:
    out = tmp_path_factory.mktemp("export") / "crossing"
    groovers.export(ROOT / "examples" / "crossing-grooves.json", out)
    return out


@pytest.mark.gpu
@pytest.mark.parametrize("name", list(COMPARED))
def test_the_viewer_renders_what_groovers_renders(name: str, tmp_path: pathlib.Path) -> None:
    scene = COMPARED[name]()
    out = tmp_path / "export"
    groovers.export(scene, out)
    width, height = 96, 72
    png = tmp_path / "viewer.png"
    result = subprocess.run(
        [str(viewer()), str(out), "-o", str(png), "--width", str(width), "--height", str(height)],
        capture_output=True, text=True, timeout=300,
    )
    assert result.returncode == 0, result.stderr
    with Image.open(png) as im:
        seen = np.asarray(im.convert("RGBA"))
    # The exported shader is point-sampled (one ray a pixel centre), as antialias "none" is.
    expected = groovers.render(scene, width, height, antialias="none").color
    # Bit for bit: the viewer does the camera maths in f64 in groovers' order and rounds to f32
    # once, so every ray is the same.
    differ = np.argwhere((seen != expected).any(axis=2))
    assert differ.size == 0, f"{len(differ)} pixels differ, the first at (row, col) {differ[:5].tolist()}"
    assert len(np.unique(expected.reshape(-1, 4), axis=0)) > 10, "the scene shows no detail"


def test_the_folder_holds_the_four_files(crossing: pathlib.Path) -> None:
    assert sorted(p.name for p in crossing.iterdir()) == sorted(FILES)
    # Nothing staged is left beside it.
    assert [p.name for p in crossing.parent.iterdir()] == ["crossing"]


def test_the_manifest_checksums_and_sizes_match_the_files(crossing: pathlib.Path) -> None:
    m = manifest(crossing)
    assert m["groovers_export"] == 2
    assert m["format_version"] == _native.FORMAT_VERSION
    entries = [m["textures"]["grid"], m["textures"]["data"], m["shader"]]
    assert [e["file"] for e in entries] == FILES[:3]
    for e in entries:
        data = (crossing / e["file"]).read_bytes()
        assert e["bytes"] == len(data)
        assert e["sha256"] == hashlib.sha256(data).hexdigest()


def test_the_textures_are_the_bake(crossing: pathlib.Path) -> None:
    m = manifest(crossing)
    stats = groovers.info(ROOT / "examples" / "crossing-grooves.json")
    for key, stat in (("grid", "grid_texture"), ("data", "data_texture")):
        t = m["textures"][key]
        assert (t["width"], t["height"], t["format"], t["bytes"]) == (
            stats[stat]["width"], stats[stat]["height"], stats[stat]["format"],
            stats[stat]["bytes"])
        assert t["bytes"] == t["width"] * t["height"] * 16
    assert [m["extents"]["grid"]["nx"], m["extents"]["grid"]["ny"]] == list(stats["grid"])
    # Texel 0 of the data texture (little-endian f32): format version, segment count, ...
    version, segments = struct.unpack("<4f", (crossing / "data.bin").read_bytes()[:16])[:2]
    assert (version, segments) == (_native.FORMAT_VERSION, stats["segments"])
    assert m["extents"]["plane_size"] == [1.0, 1.0]
    assert m["extents"]["h_min"] == stats["slab"][0] and m["extents"]["h_max"] == stats["slab"][1]


def test_the_interface_lists_every_binding_of_the_wgsl(crossing: pathlib.Path) -> None:
    wgsl = (crossing / "groovers.wgsl").read_text(encoding="utf-8")
    declared = {
        (int(g), int(b), name)
        for g, b, name in re.findall(
            r"^@group\((\d+)\)\s*@binding\((\d+)\)\s*var(?:<[^>]*>)?\s+(\w+)", wgsl, re.M)
    }
    bindings = manifest(crossing)["shader"]["bindings"]
    assert {(b["group"], b["binding"], b["name"]) for b in bindings} == declared
    assert len(declared) == 7
    by_name = {b["name"]: b for b in bindings}
    assert by_name["frame"]["kind"] == "uniform" and by_name["frame"]["struct"] == "Frame"
    assert by_name["frame"]["stages"] == ["vertex", "fragment"]
    assert (by_name["grid_tex"]["format"], by_name["data_tex"]["format"]) == (
        "rgba32uint", "rgba32float")
    assert by_name["out_material"] == {
        "group": 0, "binding": 6, "name": "out_material", "stages": ["fragment"],
        "kind": "storage", "access": "read_write", "element": "i32", "stride": 4}


def test_the_uniform_structs_are_laid_out_as_the_wgsl_declares(crossing: pathlib.Path) -> None:
    m = manifest(crossing)
    wgsl = (crossing / "groovers.wgsl").read_text(encoding="utf-8")
    structs = m["shader"]["structs"]
    for name in ("Frame", "Light"):
        body = re.search(r"^struct " + name + r" \{(.*?)^\};", wgsl, re.M | re.S)
        assert body is not None
        fields = re.findall(r"^\s+(\w+):", body.group(1), re.M)
        assert [f["name"] for f in structs[name]["fields"]] == fields
        offsets = [f["offset"] for f in structs[name]["fields"]]
        assert offsets == sorted(offsets) and offsets[0] == 0
        last = structs[name]["fields"][-1]
        assert structs[name]["size"] == last["offset"] + last["size"]
    frame = {f["name"]: f for f in structs["Frame"]["fields"]}
    assert frame["view_proj"] == {"name": "view_proj", "type": "mat4x4<f32>", "offset": 0, "size": 64}
    assert frame["flags"]["type"] == "vec4<u32>"
    assert frame["lights"]["type"].startswith("array<Light, ")


def test_the_manifest_says_how_to_draw_and_what_to_show(crossing: pathlib.Path) -> None:
    m = manifest(crossing)
    shader = m["shader"]
    assert shader["entry_points"] == {"vs_proxy": "vertex", "fs_full": "fragment"}
    assert shader["vertex"]["draw"] == {"vertices": 6, "instances": 1}
    assert shader["vertex"]["vertex_buffers"] == []
    assert shader["fragment"]["target_format"] == "rgba8unorm"
    scene = json.loads((ROOT / "examples" / "crossing-grooves.json").read_text(encoding="utf-8"))
    view = m["view"]
    assert set(view) == {"camera", "lights", "ambient", "background", "render"}
    assert view["camera"]["eye"] == scene["camera"]["eye"]
    assert view["render"]["width"] == scene["render"]["width"]
    # The header tells an engine what to bind.
    header = (crossing / "groovers.wgsl").read_text(encoding="utf-8").split("\n\n")[0]
    for name in ("frame", "grid_tex", "data_tex", "out_material", "vs_proxy", "fs_full"):
        assert name in header


@pytest.mark.parametrize(("name", "expected"), [
    ("crossing-grooves", {"ROUND_ENDS": False, "PERTURBED": False, "AOVS": True, "ANY_LIGHTS": True}),
    ("round_caps", {"ROUND_ENDS": True, "PERTURBED": False, "AOVS": True, "ANY_LIGHTS": True}),
    ("taper_round_caps", {"ROUND_ENDS": True, "PERTURBED": True, "AOVS": True, "ANY_LIGHTS": True}),
])
def test_the_manifest_names_the_constants_the_bake_needs(
        name: str, expected: dict[str, bool], tmp_path: pathlib.Path) -> None:
    """The shader's overridable constants, as the bake needs them: an engine that sets them
    gets the pipeline without the code no feature uses; the WGSL declares each, true by
    default (right for any bake)."""
    out = tmp_path / "export"
    groovers.export(COMPARED[name](), out)
    assert manifest(out)["shader"]["constants"] == expected
    wgsl = (out / "groovers.wgsl").read_text(encoding="utf-8")
    for constant in expected:
        assert re.search(rf"^override {constant}: bool = true;", wgsl, re.M), constant


def test_an_existing_folder_is_refused_unless_forced(tmp_path: pathlib.Path) -> None:
    scene = ROOT / "examples" / "crossing-grooves.json"
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("mine", encoding="utf-8")
    with pytest.raises(FileExistsError, match="not empty.*force"):
        groovers.export(scene, out)
    assert [p.name for p in out.iterdir()] == ["keep.txt"]
    done = groovers.export(scene, out, force=True)
    assert sorted(p.name for p in out.iterdir()) == sorted(FILES)
    assert list(done.files) == FILES and done.files["grid.bin"] == (out / "grid.bin").stat().st_size
    assert [p.name for p in tmp_path.iterdir()] == ["out"]
    # An empty folder is taken as it is.
    empty = tmp_path / "empty"
    empty.mkdir()
    groovers.export(scene, empty)
    assert sorted(p.name for p in empty.iterdir()) == sorted(FILES)


def test_bad_output_paths_are_clear_errors(tmp_path: pathlib.Path) -> None:
    scene = ROOT / "examples" / "crossing-grooves.json"
    (tmp_path / "file").write_text("x", encoding="utf-8")
    with pytest.raises(NotADirectoryError, match="not a folder"):
        groovers.export(scene, tmp_path / "file")
    with pytest.raises(FileNotFoundError, match="no such folder"):
        groovers.export(scene, tmp_path / "missing" / "out")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_a_bad_scene_names_the_field(tmp_path: pathlib.Path) -> None:
    scene = json.loads((ROOT / "examples" / "crossing-grooves.json").read_text(encoding="utf-8"))
    scene["camera"]["fov_y_deg"] = -5
    with pytest.raises(groovers.SceneError, match="camera.fov_y_deg"):
        groovers.export(scene, tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_the_command_lists_what_it_wrote(tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]) -> None:
    scene = str(ROOT / "examples" / "crossing-grooves.json")
    out = tmp_path / "out"
    assert main(["export", scene, "-o", str(out)]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    lines = captured.out.splitlines()
    assert lines[0].startswith(f"exported {scene} in ")
    assert [line.rsplit(": ", 1)[0] for line in lines[1:]] == [f"wrote {out / f}" for f in FILES]
    assert f"{(out / 'data.bin').stat().st_size} bytes" in lines[2]
    # Again: refused (exit 2, before any work), then replaced with --force, quietly.
    assert main(["export", scene, "-o", str(out)]) == 2
    assert "--force" in capsys.readouterr().err
    assert main(["export", scene, "-o", str(out), "--force", "--quiet"]) == 0
    assert capsys.readouterr() == ("", "")


def test_the_command_checks_the_folder_before_reading_the_scene(
        tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["export", str(tmp_path / "no-such.json"), "-o", str(tmp_path / "a" / "b")]) == 2
    err = capsys.readouterr().err
    assert "no such folder" in err and "no-such.json" not in err
