"""groovers.render, Frame and its outputs.

Tests marked ``gpu`` render (small images: the GPU in CI is lavapipe, on the CPU); the others
check arguments, frames built from arrays, and file output, and need no adapter.
"""

from __future__ import annotations

import copy
import dataclasses
import importlib
import os
import pathlib
import struct
import sys
import zlib
from typing import Any

import numpy as np
import pytest
from conftest import top_down_scene

import groovers
from groovers import Camera, Frame, MissingAOVError, NoAdapterError, Scene

render_module = importlib.import_module("groovers._render")

W, H = 64, 48
HIT_COLS = slice(20, 44)  # see conftest.top_down_scene
HIT_ROWS = slice(12, 36)


def srgb8(linear: float) -> int:
    """docs/semantics.md's output encoding of one linear channel."""
    c = min(max(linear, 0.0), 1.0)
    s = 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055
    return int(np.floor(255 * s + 0.5))


def hit_mask() -> np.ndarray:
    mask = np.zeros((H, W), bool)
    mask[HIT_ROWS, HIT_COLS] = True
    return mask


def expected_uv() -> tuple[np.ndarray, np.ndarray]:
    i = np.arange(W) + 0.5
    j = np.arange(H) + 0.5
    u = 0.5 + (2 * i / W - 1) * (W / H) * 1.0
    v = 0.5 + (1 - 2 * j / H) * 1.0
    return np.broadcast_to(u[None, :], (H, W)), np.broadcast_to(v[:, None], (H, W))


def grooved_scene(material_order: tuple[str, str] = ("stone", "groove")) -> dict[str, Any]:
    """top_down_scene with a V-groove along u = 0.5 (v from 0.1 to 0.9) of material "groove"."""
    d = top_down_scene()
    mats = {
        "stone": {"diffuse": [0.6, 0.4, 0.2], "specular": [0, 0, 0], "shininess": 1},
        "groove": {"diffuse": [0.1, 0.1, 0.1], "specular": [0, 0, 0], "shininess": 1},
    }
    d["surface"]["materials"] = {name: mats[name] for name in material_order}
    d["surface"]["profiles"] = {"v": {"points": [[-0.05, 0], [0, -0.04], [0.05, 0]]}}
    d["surface"]["paths"] = [{"points": [[0.5, 0.1], [0.5, 0.9]], "profile": "v", "material": "groove"}]
    return d


def read_png(data: bytes) -> np.ndarray:
    """Decode an 8-bit RGBA PNG with a from-the-spec reader (every chunk CRC checked)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind = data[pos + 4 : pos + 8]
        body = data[pos + 8 : pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length : pos + 12 + length])
        assert zlib.crc32(kind + body) == crc, f"bad CRC in {kind!r}"
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    assert pos == len(data), "bytes after IEND"
    assert header is not None
    width, height, depth, color_type, _, _, interlace = header
    assert (depth, color_type, interlace) == (8, 6, 0), "expected 8-bit RGBA, not interlaced"
    raw = zlib.decompress(idat)
    stride = width * 4
    assert len(raw) == height * (stride + 1)
    out = np.zeros((height, stride), np.int32)
    prev = np.zeros(stride, np.int32)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = np.frombuffer(raw, np.uint8, stride, y * (stride + 1) + 1).astype(np.int32)
        cur = np.zeros(stride, np.int32)
        for x in range(stride):
            a = cur[x - 4] if x >= 4 else 0
            b = prev[x]
            c = prev[x - 4] if x >= 4 else 0
            if kind == 0:
                pred = 0
            elif kind == 1:
                pred = a
            elif kind == 2:
                pred = b
            elif kind == 3:
                pred = (a + b) // 2
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            else:
                raise AssertionError(f"unknown filter {kind}")
            cur[x] = (line[x] + pred) & 0xFF
        out[y] = cur
        prev = cur
    return out.reshape(height, width, 4).astype(np.uint8)


def some_frame() -> Frame:
    rng = np.random.default_rng(7)
    return Frame(
        {
            "color": rng.integers(0, 256, (5, 7, 4), dtype=np.uint8),
            "depth": rng.random((5, 7), dtype=np.float32),
            "material": rng.integers(-1, 3, (5, 7), dtype=np.int32),
        }
    )


# -------------------------------------------------------------------------------------------
# Frames (no GPU)
# -------------------------------------------------------------------------------------------


def test_frame_holds_its_aovs_in_design_order() -> None:
    frame = Frame({"depth": np.zeros((2, 3), np.float32), "color": np.zeros((2, 3, 4), np.uint8)})
    assert frame.aovs == ("color", "depth") == tuple(frame)
    assert (frame.width, frame.height, len(frame)) == (3, 2, 2)
    assert frame["color"] is frame.color and "depth" in frame and "normal" not in frame
    assert repr(frame) == "<Frame 3x2 aovs=('color', 'depth')>"


@pytest.mark.parametrize("name", ["position", "normal", "material", "depth"])
def test_missing_aov_says_how_to_ask_for_it(name: str) -> None:
    frame = Frame({"color": np.zeros((2, 3, 4), np.uint8)})
    with pytest.raises(MissingAOVError) as info:
        getattr(frame, name)
    message = str(info.value)
    assert f"'{name}'" in message and f"aovs=('color', '{name}')" in message
    with pytest.raises(KeyError):  # MissingAOVError is a KeyError: frame.get() works
        frame[name]
    assert frame.get(name) is None
    assert isinstance(info.value, groovers.GrooversError)


def test_unknown_aov_name() -> None:
    frame = some_frame()
    with pytest.raises(MissingAOVError) as info:
        frame["colour"]
    assert "'colour'" in str(info.value) and "color, position" in str(info.value)


@pytest.mark.parametrize(
    "arrays",
    [
        {"color": np.zeros((2, 3, 3), np.uint8)},
        {"color": np.zeros((2, 3, 4), np.float32)},
        {"material": np.zeros((2, 3), np.int64)},
        {"depth": np.zeros((2, 3, 1), np.float32)},
        {"color": np.zeros((2, 3, 4), np.uint8), "depth": np.zeros((3, 2), np.float32)},
        {"albedo": np.zeros((2, 3, 4), np.float32)},
        {},
    ],
)
def test_frame_checks_its_arrays(arrays: dict[str, np.ndarray]) -> None:
    with pytest.raises(ValueError):
        Frame(arrays)


def test_png_is_valid_and_exact(tmp_path: pathlib.Path) -> None:
    frame = some_frame()
    data = frame._repr_png_()
    assert data is not None
    np.testing.assert_array_equal(read_png(data), frame.color)
    target = tmp_path / "out.png"
    frame.save_png(target)
    np.testing.assert_array_equal(read_png(target.read_bytes()), frame.color)
    assert Frame({"depth": frame.depth})._repr_png_() is None


def test_save_png_over_an_existing_file(tmp_path: pathlib.Path) -> None:
    target = tmp_path / "out.png"
    target.write_bytes(b"old")
    some_frame().save_png(str(target))
    assert target.read_bytes()[:4] == b"\x89PNG"
    assert [p.name for p in tmp_path.iterdir()] == ["out.png"]


def test_save_png_into_a_missing_folder_leaves_nothing(tmp_path: pathlib.Path) -> None:
    with pytest.raises(FileNotFoundError):
        some_frame().save_png(tmp_path / "missing" / "out.png")
    assert list(tmp_path.iterdir()) == []


def test_a_failing_write_leaves_no_temporary_file(tmp_path: pathlib.Path) -> None:
    (tmp_path / "out.png").mkdir()  # a folder where the file should go: os.replace fails
    with pytest.raises(OSError):
        some_frame().save_png(tmp_path / "out.png")
    assert [p.name for p in tmp_path.iterdir()] == ["out.png"]
    assert list((tmp_path / "out.png").iterdir()) == []


def test_a_write_interrupted_midway_keeps_the_old_file(
    tmp_path: pathlib.Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    target = tmp_path / "depth.npy"
    target.write_bytes(b"old")

    def broken_save(f: Any, array: Any, allow_pickle: bool = False) -> None:
        f.write(b"\x93NUMPY half a file")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(np, "save", broken_save)
    with pytest.raises(OSError, match="No space"):
        some_frame().save_npy(target, "depth")
    assert target.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["depth.npy"]


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX permission bits")
def test_written_files_get_the_usual_permissions(tmp_path: pathlib.Path) -> None:
    umask = os.umask(0o022)
    try:
        some_frame().save_png(tmp_path / "out.png")
    finally:
        os.umask(umask)
    assert (tmp_path / "out.png").stat().st_mode & 0o777 == 0o644


def test_save_npy_and_exr(tmp_path: pathlib.Path) -> None:
    frame = some_frame()
    frame.save_npy(tmp_path / "depth.npy", "depth")
    np.testing.assert_array_equal(np.load(tmp_path / "depth.npy"), frame.depth)
    frame.save(tmp_path / "material.npy", "material")
    assert np.load(tmp_path / "material.npy").dtype == np.int32
    for aov in ("depth", "material", "color"):
        frame.save_exr(tmp_path / f"{aov}.exr", aov)
        assert (tmp_path / f"{aov}.exr").read_bytes()[:4] == b"\x76\x2f\x31\x01"  # EXR magic
    with pytest.raises(FileNotFoundError):
        frame.save_exr(tmp_path / "missing" / "depth.exr", "depth")
    assert not (tmp_path / "missing").exists()
    with pytest.raises(ValueError, match="PNG holds the 'color' AOV only"):
        frame.save(tmp_path / "depth.png", "depth")
    with pytest.raises(ValueError, match=".png, .npy or .exr"):
        frame.save(tmp_path / "depth.tiff", "depth")
    with pytest.raises(MissingAOVError):
        frame.save_npy(tmp_path / "normal.npy", "normal")
    assert not (tmp_path / "normal.npy").exists()


# -------------------------------------------------------------------------------------------
# render() arguments (checked before anything is rendered: no GPU)
# -------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "error", "words"),
    [
        ({"aovs": ("color", "albedo")}, ValueError, "unknown AOV 'albedo'"),
        ({"aovs": ()}, ValueError, "aovs is empty"),
        ({"width": 0}, ValueError, "width must be between 1 and 16384"),
        ({"height": -1}, ValueError, "height must be between 1 and 16384"),
        ({"width": 16385}, ValueError, "width must be between 1 and 16384"),
        ({"width": 64.0}, TypeError, "width must be an integer"),
        ({"height": True}, TypeError, "height must be an integer"),
        ({"backend": "opengl"}, ValueError, "unknown backend 'opengl'"),
    ],
)
def test_render_checks_its_arguments(kwargs: dict[str, Any], error: type, words: str) -> None:
    with pytest.raises(error) as info:
        groovers.render(top_down_scene(), **kwargs)
    assert words in str(info.value)


def test_render_wants_a_scene() -> None:
    with pytest.raises(TypeError):
        groovers.render(42)  # type: ignore[arg-type]


def test_render_reports_scene_errors_with_the_path() -> None:
    d = top_down_scene()
    d["surface"]["base_material"] = "marble"
    with pytest.raises(groovers.SceneError) as info:
        groovers.render(d, 8, 6)
    assert str(info.value).startswith("surface.base_material: ")


@pytest.mark.skipif(sys.platform == "darwin", reason="Metal exists here")
def test_a_backend_without_adapter_raises_no_adapter_error() -> None:
    with pytest.raises(NoAdapterError) as info:
        groovers.render(top_down_scene(), 8, 6, backend="metal")
    assert str(info.value)  # says how to get one
    assert isinstance(info.value, RuntimeError)
    assert "metal" not in render_module._renderers


def test_info_reports_the_bake() -> None:
    stats = groovers.info(grooved_scene())
    assert {
        "grid", "cell_size", "segments", "nonempty_cells", "longest_list", "mean_list",
        "grid_texture", "data_texture", "format_version", "bake_seconds",
    } <= set(stats)
    assert stats["segments"] == 1
    nx, ny = stats["grid"]
    assert 0 < stats["nonempty_cells"] <= nx * ny
    assert stats["longest_list"] == 1 and stats["mean_list"] == pytest.approx(1.0)
    for texture in ("grid_texture", "data_texture"):
        t = stats[texture]
        assert {"width", "height", "format", "bytes"} <= set(t) and t["bytes"] > 0
    bare = groovers.info(top_down_scene())
    assert (bare["segments"], bare["nonempty_cells"], bare["longest_list"]) == (0, 0, 0)


def test_bakes_are_cached_by_surface_and_mesh() -> None:
    scene = Scene.from_dict(grooved_scene())
    baked = render_module._baked(scene)
    moved = dataclasses.replace(scene, camera=Camera((0.5, -0.5, 1), (0.5, 0.5, 0)),
                                ambient=(0.1, 0.1, 0.1), lights=())
    assert render_module._baked(moved) is baked
    other = copy.deepcopy(grooved_scene())
    other["mesh"]["size"] = [2.0, 1.0]
    assert render_module._baked(Scene.from_dict(other)).id != baked.id


# -------------------------------------------------------------------------------------------
# Rendering
# -------------------------------------------------------------------------------------------


@pytest.mark.gpu
def test_each_aov_shape_dtype_and_values() -> None:
    d = top_down_scene()
    d["lights"] = [{"type": "directional", "to_light": [0, 0, 1], "intensity": 1.0}]
    d["surface"]["materials"]["stone"] = {"diffuse": [0.3, 0.2, 0.1], "specular": [0.1, 0.1, 0.1], "shininess": 8}
    frame = groovers.render(d, W, H, aovs=groovers.AOVS)
    assert frame.aovs == groovers.AOVS
    assert (frame.width, frame.height) == (W, H)
    hit, miss = hit_mask(), ~hit_mask()

    color = frame.color
    assert color.shape == (H, W, 4) and color.dtype == np.uint8
    # Ambient 0.5 x diffuse + diffuse (N.L = 1) + specular (N.H = 1), clamped, sRGB.
    want_hit = [srgb8(0.5 * c + c + 0.1) for c in (0.3, 0.2, 0.1)] + [255]
    want_miss = [srgb8(0.2), srgb8(0.4), srgb8(0.6), 128]
    assert np.abs(color[hit].astype(int) - want_hit).max() <= 1
    assert np.abs(color[miss].astype(int) - want_miss).max() <= 1

    position = frame.position
    assert position.shape == (H, W, 4) and position.dtype == np.float32
    u, v = expected_uv()
    np.testing.assert_allclose(position[..., 0][hit], u[hit], atol=1e-4)
    np.testing.assert_allclose(position[..., 1][hit], v[hit], atol=1e-4)
    np.testing.assert_allclose(position[..., 2][hit], 0.0, atol=1e-5)
    assert (position[..., 3][hit] == 1.0).all()
    assert (position[miss] == 0.0).all()

    normal = frame.normal
    assert normal.shape == (H, W, 4) and normal.dtype == np.float32
    np.testing.assert_allclose(normal[hit], np.broadcast_to([0, 0, 1, 1], normal[hit].shape), atol=1e-5)
    assert (normal[miss] == 0.0).all()

    material = frame.material
    assert material.shape == (H, W) and material.dtype == np.int32
    assert (material[hit] == 0).all() and (material[miss] == -1).all()

    depth = frame.depth
    assert depth.shape == (H, W) and depth.dtype == np.float32
    np.testing.assert_allclose(depth[hit], 1.0, atol=1e-4)  # orthographic: from the image plane
    assert np.isposinf(depth[miss]).all()


@pytest.mark.gpu
def test_only_the_asked_aovs_come_back() -> None:
    frame = groovers.render(top_down_scene(), 16, 12, aovs=["depth", "material", "depth"])
    assert frame.aovs == ("material", "depth")
    with pytest.raises(MissingAOVError):
        frame.color
    assert groovers.render(top_down_scene(), 16, 12, aovs="normal").aovs == ("normal",)


@pytest.mark.gpu
def test_frame_getitem_and_png(tmp_path: pathlib.Path) -> None:
    frame = groovers.render(top_down_scene(), W, H)
    assert frame.aovs == ("color",)
    assert frame["color"] is frame.color
    png = frame._repr_png_()
    assert png is not None
    np.testing.assert_array_equal(read_png(png), frame.color)
    frame.save_png(tmp_path / "out.png")
    np.testing.assert_array_equal(read_png((tmp_path / "out.png").read_bytes()), frame.color)


@pytest.mark.gpu
def test_size_defaults_to_the_scenes_render_settings(tmp_path: pathlib.Path) -> None:
    d = top_down_scene()
    d["render"]["width"], d["render"]["height"] = 24, 10
    assert groovers.render(d).color.shape == (10, 24, 4)
    assert groovers.render(d, width=12).color.shape == (10, 12, 4)
    path = tmp_path / "scene.json"
    Scene.from_dict(d).to_json(path)
    assert groovers.render(path, height=6).color.shape == (6, 24, 4)
    assert groovers.render(str(path), 8, 4).color.shape == (4, 8, 4)


@pytest.mark.gpu
def test_material_aov_follows_scene_order() -> None:
    # Columns 31 and 32 see u = 0.479 and 0.521, inside the groove's opening (|x| < 0.05).
    for order in (("stone", "groove"), ("groove", "stone")):
        frame = groovers.render(grooved_scene(order), W, H, aovs=("material", "position"))
        groove, stone = order.index("groove"), order.index("stone")
        assert (frame.material[20:28, 31:33] == groove).all()
        assert (frame.position[20:28, 31:33, 2] < 0).all()  # inside the groove
        assert (frame.material[HIT_ROWS, 20:26] == stone).all()
        assert (frame.material[~hit_mask()] == -1).all()


@pytest.mark.gpu
def test_another_camera_rebakes_and_reuploads_nothing() -> None:
    d = grooved_scene()
    d["surface"]["paths"][0]["points"] = [[0.5, 0.15], [0.5, 0.85]]  # a surface no other test has
    scene = Scene.from_dict(d)
    renderer = render_module._renderer("auto")
    before = renderer.uploads
    first = groovers.render(scene, 32, 24, aovs=("color", "depth"))
    assert renderer.uploads == before + 1  # a new surface is uploaded once
    baked_id = render_module._baked(scene).id

    moved = dataclasses.replace(
        scene,
        camera=Camera(eye=(0.5, -0.4, 0.9), target=(0.5, 0.5, 0.0), fov_y_deg=50),
        lights=[groovers.PointLight((0.3, 0.3, 0.8))],
        background=(1.0, 1.0, 1.0, 1.0),
    )
    second = groovers.render(moved, 40, 30, aovs=("color", "depth"))
    again = groovers.render(scene, 32, 24, aovs=("color", "depth"))
    assert renderer.uploads == before + 1
    assert render_module._baked(moved).id == baked_id
    assert second.color.shape == (30, 40, 4)
    assert not np.array_equal(first.depth, second.depth[:24, :32])
    np.testing.assert_array_equal(first.color, again.color)  # deterministic


@pytest.mark.gpu
def test_renderer_reports_its_adapter(gpu: groovers.Renderer) -> None:
    a = gpu.adapter_info()
    assert {"name", "backend", "driver", "device_type"} <= set(a)
    assert all(isinstance(a[k], str) for k in ("name", "backend", "driver", "device_type"))
