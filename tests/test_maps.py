"""Height and normal map baking (issue 4, item 1): API, files, CLI, and agreement with the
ground-truth tracer seen from straight above.

The tracer (tests/groundtruth.py), given an orthographic camera looking straight down with
ortho_height = sy and as many pixels as the map has texels, traces a vertical ray through each
texel centre: its hit is the exact top surface of docs/semantics.md. Heights must agree within 1e-4 and
normals within 1e-3 (each component), and materials exactly, on at least 99 % of the pixels away
from the tracer's discontinuity_mask (and of the feature pixels among them). The scenes are those
the render tests use, their profiles scaled up so that features span many texels of a 128² map.
"""

from __future__ import annotations

import copy
import json
import os
import struct
import zlib
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import groovers
import groundtruth
import scenes
from groovers import _native
from groovers.cli import main

HEIGHT_TOL = 1e-4
NORMAL_TOL = 1e-3
EXR_MAGIC = b"\x76\x2f\x31\x01"


def _surface_scene(paths: list[dict[str, Any]], size: tuple[float, float] = (1.0, 1.0)) -> dict[str, Any]:
    scene = scenes._scene(scenes._persp([0.5, -0.5, 0.9], [0.5, 0.5, 0.0]), paths)
    scene["mesh"] = {"type": "plane", "size": list(size)}
    return scene


def _v_groove_scene() -> dict[str, Any]:
    return _surface_scene([scenes._path([[0.1, 0.8], [0.9, 0.8]], "v")])


def _top_down(scene: dict[str, Any]) -> dict[str, Any]:
    """`scene` seen from straight above by the orthographic camera that images the plane's
    rectangle exactly: pixel (i, j) of a W x H image (sx / W = sy / H) looks at the texel
    centre of the maps."""
    sx, sy = scene["mesh"]["size"]
    s = copy.deepcopy(scene)
    s["camera"] = {"eye": [sx / 2, sy / 2, 1.0], "target": [sx / 2, sy / 2, 0.0], "up": [0, 1, 0],
                   "projection": "orthographic", "ortho_height": sy}
    s["lights"] = []
    return s


def _scaled(scene: dict[str, Any], k: float) -> dict[str, Any]:
    """`scene` with every profile scaled by `k` (widths and heights), so that its features span
    enough texels of a small map to be compared away from their edges."""
    s = copy.deepcopy(scene)
    for profile in s["surface"]["profiles"].values():
        profile["points"] = [[k * x, k * y] for x, y in profile["points"]]
    return s


def _read_png16(path: str | os.PathLike[str]) -> np.ndarray:
    """Decode a non-interlaced 16-bit gray or RGB PNG with zlib alone: (H, W) or (H, W, 3)."""
    data = Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat = 8, b""
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            width, height, depth, color_type, _, _, interlace = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    assert depth == 16 and interlace == 0, (depth, interlace)
    channels = {0: 1, 2: 3}[color_type]
    bpp = 2 * channels
    stride = width * bpp
    raw = zlib.decompress(idat)
    rows = np.zeros((height, stride), np.uint8)
    prev = [0] * stride
    for j in range(height):
        f = raw[j * (stride + 1)]
        line = raw[j * (stride + 1) + 1:(j + 1) * (stride + 1)]
        cur = [0] * stride
        for k in range(stride):
            a = cur[k - bpp] if k >= bpp else 0
            b = prev[k]
            c = prev[k - bpp] if k >= bpp else 0
            if f == 0:
                pred = 0
            elif f == 1:
                pred = a
            elif f == 2:
                pred = b
            elif f == 3:
                pred = (a + b) // 2
            else:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            cur[k] = (line[k] + pred) & 0xFF
        rows[j] = cur
        prev = cur
    values = rows.view(">u2").astype(np.uint16)
    return values.reshape(height, width) if channels == 1 else values.reshape(height, width, 3)


# ---------------------------------------------------------------------------------------------
# API


def test_shapes_dtypes_and_conventions() -> None:
    maps = groovers.bake_maps(_v_groove_scene(), 48)
    assert isinstance(maps, groovers.Maps)
    assert maps.shape == (48, 48)
    assert maps.height.shape == (48, 48) and maps.height.dtype == np.float32
    assert maps.normal.shape == (48, 48, 3) and maps.normal.dtype == np.float32
    assert maps.material.shape == (48, 48) and maps.material.dtype == np.int32
    assert maps.h_range == (-0.04, 0.0)
    assert maps.seconds is not None and maps.seconds >= 0
    np.testing.assert_allclose(np.linalg.norm(maps.normal, axis=-1), 1.0, atol=1e-6)
    # The groove runs along v = 0.8: row 0 is the top (v = 1), so it lies in the upper rows.
    v = 1.0 - (np.arange(48) + 0.5) / 48
    rows_in_groove = np.flatnonzero(maps.height[:, 24] < 0)
    assert np.all(np.abs(v[rows_in_groove] - 0.8) < 0.05)
    expected = np.where(np.abs(v - 0.8) < 0.05, -0.04 + 0.8 * np.abs(v - 0.8), 0.0)
    np.testing.assert_allclose(maps.height[:, 24], expected, atol=1e-6)
    # Green up: just below the centreline (smaller v, larger row) the facet faces +v.
    below, above = rows_in_groove[v[rows_in_groove] < 0.8], rows_in_groove[v[rows_in_groove] > 0.8]
    assert np.all(maps.normal[below, 24, 1] > 0) and np.all(maps.normal[above, 24, 1] < 0)
    groove = list(scenes.MATERIALS).index("groove")
    assert set(np.unique(maps.material[rows_in_groove, 24])) == {groove}
    assert np.all(maps.material[maps.height == 0] == 0)


def test_resolution_follows_the_extent() -> None:
    scene = _surface_scene([scenes._path([[0.2, 0.5], [1.8, 0.5]], "v")], size=(2.0, 1.0))
    assert groovers.bake_maps(scene, 64).shape == (32, 64)
    assert groovers.bake_maps(scene, (10, 7)).shape == (7, 10)
    tall = _surface_scene([], size=(1.0, 3.0))
    assert groovers.bake_maps(tall, 30).shape == (30, 10)
    for bad in (0, 16385, (0, 4), (4, 5, 6)):
        with pytest.raises(ValueError):
            groovers.bake_maps(scene, bad)  # type: ignore[arg-type]
    for bad in (2.5, "64", True):
        with pytest.raises(TypeError):
            groovers.bake_maps(scene, bad)  # type: ignore[arg-type]


def test_a_baked_surface_is_taken_as_is() -> None:
    scene = _v_groove_scene()
    baked = groovers.BakedSurface(json.dumps(scene))
    a = groovers.bake_maps(baked, (20, 16))
    b = groovers.bake_maps(scene, (20, 16))
    np.testing.assert_array_equal(a.height, b.height)
    np.testing.assert_array_equal(a.normal, b.normal)
    raw = _native.bake_maps(baked, 20, 16)
    assert raw["height"].shape == (16, 20) and raw["normal"].shape == (16, 20, 3)
    assert raw["material"].dtype == np.int32 and tuple(raw["slab"]) == (-0.04, 0.0)
    with pytest.raises(ValueError):
        _native.bake_maps(baked, 0, 16)


def test_the_occlusion_counts_its_rows_as_they_finish() -> None:
    baked = groovers.BakedSurface(json.dumps(_v_groove_scene()))
    rows = _native.WorkCounter()
    assert (rows.done, rows.total) == (0, 0)
    _native.bake_maps(baked, 20, 16, 2, None, 0, rows)
    assert (rows.done, rows.total) == (16, 16)
    # No occlusion: nothing to count, and a counter used before starts again at 0.
    _native.bake_maps(baked, 20, 16, 0, None, 0, rows)
    assert (rows.done, rows.total) == (0, 0)


def test_a_bare_surface_is_flat() -> None:
    maps = groovers.bake_maps(_surface_scene([]), 8)
    assert np.all(maps.height == 0) and np.all(maps.material == 0)
    assert np.all(maps.normal == np.float32([0, 0, 1]))
    assert maps.h_range == (0.0, 0.0)
    assert np.all(maps.height_png16() == 0)


def test_an_undercut_shows_its_top_surface() -> None:
    """Over a dovetail's overhang the base is seen, the floor only under the mouth."""
    maps = groovers.bake_maps(_surface_scene([scenes._path([[0.05, 0.5], [0.95, 0.5]], "dovetail")]), 200)
    v = 1.0 - (np.arange(200) + 0.5) / 200
    x = np.abs(v - 0.5)
    column = maps.height[:, 100]
    assert np.all(column[x < 0.03] == np.float32(-0.05))
    assert np.all(column[x > 0.03] == 0.0)
    assert (x > 0.03).sum() > (x > 0.06).sum(), "some rows lie over the overhang"


# ---------------------------------------------------------------------------------------------
# Files


def _pypng(path: str | os.PathLike[str]) -> tuple[np.ndarray, dict[str, Any], set[bytes]]:
    """A PNG read with pypng (independent of the core's encoder): its samples ((H, W) or
    (H, W, C)), pypng's info (bit depth, gamma, ...) and the chunk types it holds."""
    import png  # pypng

    with open(path, "rb") as f:
        kinds = {kind for kind, _ in png.Reader(file=f).chunks()}
    with open(path, "rb") as f:
        width, height, rows, info = png.Reader(file=f).read()
        values = np.vstack([np.asarray(r) for r in rows])
    planes = info["planes"]
    values = values.reshape(height, width, planes) if planes > 1 else values.reshape(height, width)
    return values, info, kinds


def _exr_channels(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    OpenEXR = pytest.importorskip("OpenEXR", reason="OpenEXR (the maps extra) reads EXR files")
    with OpenEXR.File(os.fspath(path)) as f:
        return {k: np.array(c.pixels) for k, c in f.channels().items()}


def _two_feature_maps(size: int | tuple[int, int] = 40, **kw: Any) -> groovers.Maps:
    return groovers.bake_maps(_surface_scene([
        scenes._path([[0.1, 0.3], [0.9, 0.35]], "ridge", "ridge"),
        scenes._path([[0.2, 0.9], [0.7, 0.1]], "v", cap="round"),
    ]), size, **kw)


def test_save_writes_named_tagged_files(tmp_path: Path) -> None:
    maps = _two_feature_maps(ao_samples=8)
    out = tmp_path / "maps"
    paths = maps.save(out, "wall")
    assert list(paths) == groovers.maps.map_files("wall")
    assert paths["wall_normal_gl.png"] == str(out / "wall_normal_gl.png")
    assert sorted(os.listdir(out)) == sorted(paths), "no temporary files"
    lo, hi = maps.h_range
    assert (lo, hi) == (-0.04, 0.04)

    # Data maps: 16-bit, tagged linear (gAMA 1.0), no sRGB chunk.
    height16, info, kinds = _pypng(out / "wall_height.png")
    assert info["bitdepth"] == 16 and info["greyscale"] and info["gamma"] == 1.0
    assert b"sRGB" not in kinds and b"cHRM" in kinds
    np.testing.assert_array_equal(height16, maps.height_png16())
    np.testing.assert_array_equal(height16, _read_png16(out / "wall_height.png"))
    decoded = lo + (hi - lo) * height16.astype(np.float64) / 65535
    assert np.abs(decoded - maps.height).max() <= 0.5 * (hi - lo) / 65535 + 1e-9
    assert np.all(height16[maps.height == 0] == 32768), "the base: (0 - h_min) / (h_max - h_min) = 1/2"

    normal16, info, kinds = _pypng(out / "wall_normal_gl.png")
    assert normal16.shape == (40, 40, 3) and info["bitdepth"] == 16 and info["gamma"] == 1.0
    np.testing.assert_array_equal(normal16, maps.normal_png16())
    assert np.abs(normal16 / 65535 * 2 - 1 - maps.normal).max() <= 1.0 / 65535 + 1e-6

    # The material index (8-bit, linear) and the colour ID (8-bit RGB, sRGB).
    index, info, kinds = _pypng(out / "wall_material.png")
    assert info["bitdepth"] == 8 and info["greyscale"] and info["gamma"] == 1.0
    np.testing.assert_array_equal(index, maps.material)
    assert set(np.unique(index)) == {0, 1, 2}, "stone, groove, ridge"
    colour, info, kinds = _pypng(out / "wall_material_id.png")
    assert info["bitdepth"] == 8 and colour.shape == (40, 40, 3) and b"sRGB" in kinds
    assert abs(info["gamma"] - 1 / 2.2) < 1e-4, "the sRGB chunk's gAMA fallback"
    meta = json.loads((out / "wall_maps.json").read_text())
    palette = {p["index"]: p for p in meta["palette"]}
    assert [palette[k]["name"] for k in sorted(palette)] == [m[0] for m in maps.materials]
    for k in np.unique(index):
        np.testing.assert_array_equal(colour[index == k], np.tile(palette[int(k)]["id_colour"], ((index == k).sum(), 1)))
    assert len({tuple(p["id_colour"]) for p in meta["palette"]}) == len(palette), "distinct colours"

    ao16, info, _ = _pypng(out / "wall_ao.png")
    assert info["bitdepth"] == 16 and info["gamma"] == 1.0
    assert maps.ao is not None and np.abs(ao16 / 65535 - maps.ao).max() <= 0.5 / 65535 + 1e-7
    curvature16, info, _ = _pypng(out / "wall_curvature.png")
    assert np.abs(curvature16 / 65535 - maps.curvature).max() <= 0.5 / 65535 + 1e-7

    # Single-channel height EXR, RGB normal EXR, read with OpenEXR.
    channels = _exr_channels(out / "wall_height.exr")
    assert list(channels) == ["Y"]
    np.testing.assert_array_equal(channels["Y"], maps.height)
    np.testing.assert_array_equal(_exr_channels(out / "wall_normal_gl.exr")["RGB"], maps.normal)

    assert (meta["h_min"], meta["h_max"], meta["width"], meta["height"]) == (lo, hi, 40, 40)
    assert meta["maps"]["normal"]["convention"] == "opengl" and "green up" in meta["maps"]["normal"]["tangent_space"]
    assert meta["maps"]["ao"]["samples"] == 8 and meta["maps"]["ao"]["max_distance"] == pytest.approx(8 * (hi - lo))
    blender = meta["displacement"]["blender"]["png"]
    assert (blender["midlevel"], blender["scale"]) == (pytest.approx(0.5), pytest.approx(0.08))
    unreal = meta["displacement"]["unreal"]["png"]
    assert (unreal["center"], unreal["magnitude"]) == (blender["midlevel"], blender["scale"])
    # The displacement settings decode the PNG: (value - midlevel) * scale = h.
    np.testing.assert_allclose((height16 / 65535 - blender["midlevel"]) * blender["scale"],
                               maps.height, atol=1e-6)


def test_directx_normals_flip_green(tmp_path: Path) -> None:
    maps = _two_feature_maps(24)
    paths = maps.save(tmp_path, "m", maps=("normal",), normal="directx")
    assert list(paths) == ["m_normal_dx.png", "m_normal_dx.exr", "m_maps.json"]
    dx, _, _ = _pypng(tmp_path / "m_normal_dx.png")
    gl = maps.normal_png16("opengl").astype(np.int64)
    np.testing.assert_array_equal(dx[..., [0, 2]], gl[..., [0, 2]])
    assert np.abs(dx[..., 1].astype(np.int64) - (65535 - gl[..., 1])).max() <= 1
    np.testing.assert_array_equal(_exr_channels(tmp_path / "m_normal_dx.exr")["RGB"][..., 1],
                                  -maps.normal[..., 1])
    meta = json.loads((tmp_path / "m_maps.json").read_text())
    assert "green down" in meta["maps"]["normal"]["tangent_space"] and "displacement" not in meta
    with pytest.raises(ValueError, match="normal"):
        maps.save(tmp_path, "m", normal="vulkan")
    with pytest.raises(ValueError, match="'ao' was not baked"):
        maps.save(tmp_path, "m", maps=("ao",))
    with pytest.raises(ValueError, match="name"):
        maps.save(tmp_path, "a/b")


def test_mip_chain_is_area_filtered_and_renormalised(tmp_path: Path) -> None:
    maps = _two_feature_maps((40, 25), ao_samples=4)
    levels = maps.mips()
    assert [m.shape for m in levels] == [(12, 20), (6, 10), (3, 5), (1, 2), (1, 1)]
    # An even side averages pairs; the odd 25 rows fold into 12 with three-texel footprints.
    first = levels[0]
    h = maps.height.astype(np.float64)
    w = 25 / 12
    rows = np.zeros((12, 25))
    for i in range(12):
        for k in range(25):
            rows[i, k] = max(0.0, min((i + 1) * w, k + 1) - max(i * w, k)) / w
    cols = np.kron(np.eye(20), [0.5, 0.5])
    np.testing.assert_allclose(first.height, rows @ h @ cols.T, atol=1e-6)
    assert np.isclose(levels[-1].height[0, 0], h.mean(), atol=1e-6), "1x1 is the mean"
    for level in levels:
        np.testing.assert_allclose(np.linalg.norm(level.normal, axis=-1), 1.0, atol=1e-6)
        assert level.ao is not None and level.ao.shape == level.shape
    paths = maps.save(tmp_path, "w", mips=True)
    assert len(paths) == 1 + 6 * 8
    y = _exr_channels(tmp_path / "w_height_mip1.exr")["Y"]
    np.testing.assert_array_equal(y, first.height)
    index, _, _ = _pypng(tmp_path / "w_material_mip2.png")
    np.testing.assert_array_equal(index, levels[1].material)
    assert json.loads((tmp_path / "w_maps.json").read_text())["mip_levels"] == 6


def test_curvature_marks_creases_and_rims() -> None:
    # A V along u at v = 0.5 (half-width 0.05): its floor crease is concave, its rims convex.
    maps = groovers.bake_maps(_surface_scene([scenes._path([[0.0, 0.5], [1.0, 0.5]], "v", cap="butt")]), 200)
    c = maps.curvature[:, 100]
    v = 1 - (np.arange(200) + 0.5) / 200
    assert np.all(c[np.abs(v - 0.5) > 0.06] == 0.5), "flat base"
    assert c[np.abs(v - 0.5) < 0.006].max() < 0.4, "the floor crease: 0.5 - 0.25 * 0.625"
    assert c[np.abs(np.abs(v - 0.5) - 0.05) < 0.005].min() > 0.55, "the rims: 0.5 + 0.25 * 0.3125"
    assert np.all((maps.curvature >= 0) & (maps.curvature <= 1))


def test_ambient_occlusion_agrees_with_an_independent_estimate() -> None:
    """A slot's floor: the closed form a / sqrt(a^2 + d^2) on its centre line (both walls, for
    a texel off it), and texels checked against rays marched through the ground-truth tracer's
    solid() (tests/groundtruth.py) in random cosine-weighted directions."""
    scene = _surface_scene([{"points": [[0.0, 0.5], [1.0, 0.5]], "profile": "square", "cap": "butt"}])
    maps = groovers.bake_maps(scene, 50, ao_samples=256, ao_distance=10.0)
    assert maps.ao is not None and maps.ao_samples == 256 and maps.ao_distance == 10.0
    square = scene["surface"]["profiles"]["square"]["points"]
    a = max(x for x, _ in square)
    d = -min(y for _, y in square)
    row = 24  # v = 1 - 24.5 / 50 = 0.51
    off = 1 - (row + 0.5) / 50 - 0.5
    assert off < a
    expected = 0.5 * ((a - off) / np.hypot(a - off, d) + (a + off) / np.hypot(a + off, d))
    assert np.abs(maps.ao[row, 15:35] - expected).max() < 0.03
    assert np.all(maps.ao[5] == 1.0), "the open base"

    surf = groundtruth._Surface(scene)
    rng = np.random.default_rng(3)
    for i, j in ((25, row), (25, 20), (10, 26)):
        x = np.array([(i + 0.5) / 50, 1 - (j + 0.5) / 50, float(maps.height[j, i])])
        n = maps.normal[j, i].astype(np.float64)
        r, phi = np.sqrt(rng.random(400)), 2 * np.pi * rng.random(400)
        local = np.stack([r * np.cos(phi), r * np.sin(phi), np.sqrt(1 - r * r)], axis=-1)
        assert np.allclose(n, (0, 0, 1)), "the floor and the base face up"
        steps = np.linspace(1e-4, 0.5, 2000)
        points = x + 1e-6 * n + local[:, None, :] * steps[None, :, None]
        blocked = surf.solid(points.reshape(-1, 3)).reshape(400, -1).any(axis=1)
        marched = 1 - blocked.mean()
        assert abs(marched - maps.ao[j, i]) < 0.08, ((i, j), marched, maps.ao[j, i])


def test_write_png16_checks_its_input(tmp_path: Path) -> None:
    gray = np.arange(12, dtype=np.uint16).reshape(3, 4) * 5000
    _native.write_png16(tmp_path / "g.png", gray)
    np.testing.assert_array_equal(_read_png16(tmp_path / "g.png"), gray)
    rgb = (np.arange(2 * 3 * 3, dtype=np.uint16) * 3000).reshape(2, 3, 3)
    _native.write_png16(str(tmp_path / "c.png"), rgb[:, ::-1])  # not contiguous
    np.testing.assert_array_equal(_read_png16(tmp_path / "c.png"), rgb[:, ::-1])
    with pytest.raises(ValueError):
        _native.write_png16(tmp_path / "f.png", gray.astype(np.float32))  # type: ignore[arg-type]
    with pytest.raises(ValueError):
        _native.write_png16(tmp_path / "four.png", np.zeros((2, 2, 4), np.uint16))
    with pytest.raises(OSError):
        _native.write_png16(tmp_path / "missing" / "x.png", gray)
    assert sorted(os.listdir(tmp_path)) == ["c.png", "g.png"]


def test_cli_bake_maps(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "groove.json"
    path.write_text(json.dumps(_v_groove_scene()))
    out = tmp_path / "out"
    assert main(["bake-maps", str(path), "-o", str(out), "--resolution", "32", "--ao-samples", "4"]) == 0
    captured = capsys.readouterr()
    text = captured.out
    assert captured.err == ""
    assert "32x32" in text and "-0.04" in text and "green up" in text and "4 rays a texel" in text
    names = groovers.maps.map_files("groove")
    assert sorted(os.listdir(out)) == sorted(names), "named after the scene file"
    assert _read_png16(out / "groove_height.png").shape == (32, 32)
    # --name, --normal, --maps, --mips, --quiet.
    assert main(["bake-maps", str(path), "-o", str(out), "--resolution", "16", "--name", "g",
                 "--normal", "directx", "--maps", "height,normal", "--mips", "--quiet"]) == 0
    captured = capsys.readouterr()
    assert captured.out == captured.err == ""
    expected = groovers.maps.map_files("g", maps=("height", "normal"), normal="directx", levels=5)
    assert set(expected) <= set(os.listdir(out)) and "g_ao.png" not in os.listdir(out)
    meta = json.loads((out / "g_maps.json").read_text())
    assert meta["maps"]["normal"]["convention"] == "directx" and meta["mip_levels"] == 5
    for bad, words in ((["--maps", "height,shine"], "unknown map 'shine'"),
                       (["--ao-samples", "0"], "between 1 and"),
                       (["--normal", "vulkan"], "invalid choice")):
        with pytest.raises(SystemExit) as e:
            main(["bake-maps", str(path), "-o", str(out), *bad])
        assert e.value.code == 2 and words in capsys.readouterr().err
    assert main(["bake-maps", str(path), "-o", str(out), "--name", "a/b"]) == 2
    assert "--name" in capsys.readouterr().err
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({**_v_groove_scene(), "groovers_scene": 7}))
    assert main(["bake-maps", str(bad), "-o", str(out)]) == 2
    assert "groovers_scene" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["bake-maps", str(path)])  # -o is required


# ---------------------------------------------------------------------------------------------
# Agreement with the ground-truth tracer

CASES = {
    "oblique_crossing": scenes.oblique_crossing,  # two V grooves crossing
    "ridge_cut_by_groove": scenes.ridge_cut_by_groove,
    "dovetail_grazing": scenes.dovetail_grazing,  # crossing undercuts
    "ortho_oblique_mixed": scenes.ortho_oblique_mixed,  # grooves, a ridge, a mitred dovetail
    "ortho_top_down": scenes.ortho_top_down,  # mitres, a closed path, butt ends
    **{name: (lambda f=scenes.ISSUE3_CASES[name]: f("oblique"))
       for name in ("round_caps", "t_junction", "small_brick_wall", "ends_in_a_ridge",
                    "joined_paths", "mitre_limit", "closed_one_sided")},
    "round_capped_dovetail": lambda: _surface_scene([
        {"points": [[0.2, 0.3], [0.75, 0.4]], "profile": "dovetail", "cap": "round"},
        {"points": [[0.25, 0.7], [0.7, 0.65]], "profile": "ridge", "material": "ridge", "cap": "round"},
    ]),
    "wide_plane": lambda: _surface_scene([
        scenes._path([[0.2, 0.5], [1.8, 0.6]], "v", cap="round"),
        scenes._path([[1.0, 0.1], [1.05, 0.53]], "square"),
        scenes._path([[0.3, 0.2], [0.7, 0.85]], "ridge", "ridge"),
    ], size=(2.0, 1.0)),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_maps_agree_with_ground_truth(name: str) -> None:
    scene = _top_down(_scaled(CASES[name](), 2.0))
    sx, sy = scene["mesh"]["size"]
    width, height = (128, 128) if sx == sy else (128, 64)
    maps = groovers.bake_maps(scene, (width, height))
    truth = groundtruth.trace(scene, width, height)
    assert np.all(truth["material"] >= 0), "the camera sees exactly the plane"
    # The tracer's pixel centres are the texel centres.
    i, j = np.meshgrid(np.arange(width), np.arange(height))
    np.testing.assert_allclose(truth["position"][..., 0], (i + 0.5) * sx / width, atol=1e-6)
    np.testing.assert_allclose(truth["position"][..., 1], sy - (j + 0.5) * sy / height, atol=1e-6)

    keep = ~groundtruth.discontinuity_mask(truth, radius=1)
    n = keep.sum()
    assert n > 0.5 * width * height
    features = keep & (truth["surface_id"] != 0)
    assert features.sum() >= 100, "the features are seen"
    height_ok = np.abs(maps.height - truth["position"][..., 2]) <= HEIGHT_TOL
    normal_ok = np.abs(maps.normal - truth["normal"][..., :3]).max(axis=-1) <= NORMAL_TOL
    material_ok = maps.material == truth["material"]
    for what, ok in (("height", height_ok), ("normal", normal_ok), ("material", material_ok)):
        frac = (ok & keep).sum() / n
        assert frac >= 0.99, f"{name}: {what} agrees on only {frac:.4f} of {n} pixels"
        feature_frac = (ok & features).sum() / features.sum()
        assert feature_frac >= 0.99, f"{name}: {what} agrees on only {feature_frac:.4f} of the feature pixels"
        # Even at the discontinuities (where the tracer itself may step over a sliver).
        assert ok.mean() >= 0.99, f"{name}: {what} agrees on only {ok.mean():.4f} of all pixels"


def test_bad_occlusion_arguments_are_named() -> None:
    scene = _v_groove_scene()
    for kw, error in (({"ao_samples": True}, TypeError), ({"ao_samples": -1}, ValueError),
                      ({"ao_samples": 5000}, ValueError), ({"ao_samples": 2.0}, TypeError),
                      ({"ao_samples": 4, "ao_distance": 0.0}, ValueError),
                      ({"ao_samples": 4, "ao_distance": float("nan")}, ValueError)):
        with pytest.raises(error, match="ao_"):
            groovers.bake_maps(scene, 8, **kw)
    flat = groovers.bake_maps(_surface_scene([]), 8, ao_samples=4)
    assert flat.ao is not None and np.all(flat.ao == 1.0), "nothing occludes a bare plane"
