"""How groovers objects show themselves in Jupyter (``_repr_png_``), and the maps' files read
back with an independent EXR reader (OpenEXR, the ``maps`` extra)."""

from __future__ import annotations

import importlib
import io
import pathlib

import numpy as np
import pytest
from conftest import top_down_scene

import groovers
from groovers.scene import PREVIEW_SIZE

render_module = importlib.import_module("groovers._render")


def grooved() -> groovers.Scene:
    d = top_down_scene()
    d["surface"]["profiles"] = {"v": {"points": [[-0.05, 0], [0, -0.04], [0.05, 0]]}}
    d["surface"]["paths"] = [{"points": [[0.2, 0.5], [0.8, 0.5]], "profile": "v"}]
    d["render"].update(width=1000, height=500)
    return groovers.Scene.from_dict(d)


def decode(png: bytes) -> np.ndarray:
    from PIL import Image  # independent of the core's encoder

    with Image.open(io.BytesIO(png)) as im:
        return np.asarray(im.convert("RGBA"))


@pytest.mark.gpu
def test_a_scene_shows_a_small_preview_render() -> None:
    scene = grooved()
    png = scene._repr_png_()
    assert png is not None
    picture = decode(png)
    # 1000 x 500 scaled to PREVIEW_SIZE on the longer side.
    assert picture.shape == (PREVIEW_SIZE // 2, PREVIEW_SIZE, 4)
    expected = groovers.render(scene, PREVIEW_SIZE, PREVIEW_SIZE // 2).color
    assert np.array_equal(picture, expected)


def test_without_an_adapter_a_scene_shows_its_repr(monkeypatch: pytest.MonkeyPatch) -> None:
    def no_adapter(*args: object, **kwargs: object) -> groovers.Frame:
        raise groovers.NoAdapterError("no adapter here")

    monkeypatch.setattr(render_module, "render", no_adapter)
    assert grooved()._repr_png_() is None  # Jupyter then falls back to the text repr


def test_maps_show_height_beside_normals() -> None:
    maps = groovers.bake_maps(grooved(), 600)  # 600 x 600 texels: every 3rd is shown
    picture = decode(maps._repr_png_())
    assert picture.shape == (200, 200 + 4 + 200, 4)
    lo, hi = maps.h_range
    height = maps.height[1::3, 1::3]
    gray = np.clip(np.rint((height - lo) / (hi - lo) * 255), 0, 255)
    assert np.array_equal(picture[:, :200, 0], gray) and np.array_equal(picture[:, :200, 2], gray)
    normal = np.clip(np.rint((maps.normal[1::3, 1::3] + 1) / 2 * 255), 0, 255)
    assert np.array_equal(picture[:, 204:, :3], normal)
    assert (picture[:, 200:204, 3] == 0).all() and (picture[:, :200, 3] == 255).all()
    # The groove (v = 0.5, u 0.2..0.8) is there: darker than the base in the middle row.
    assert picture[100, 100, 0] < picture[10, 100, 0] == 255


def test_the_exr_maps_read_back_exactly(tmp_path: pathlib.Path) -> None:
    OpenEXR = pytest.importorskip("OpenEXR", reason="OpenEXR (the maps extra) reads EXR files")
    maps = groovers.bake_maps(grooved(), 128)
    paths = maps.save(tmp_path, "g")
    with OpenEXR.File(paths["g_height.exr"]) as f:
        channels = f.channels()
        assert list(channels) == ["Y"], "one channel, not an RGB copy"
        y = np.array(channels["Y"].pixels)
    assert y.dtype == np.float32 and y.shape == maps.shape
    assert np.array_equal(y, maps.height)
    with OpenEXR.File(paths["g_normal_gl.exr"]) as f:
        assert np.array_equal(f.channels()["RGB"].pixels, maps.normal)
