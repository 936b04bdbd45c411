"""Device loss and adapter choice (issue 14): a lost device fails one render and the next
one opens a new device; backend "auto" says which adapter it chose, and a fall-back to OpenGL
is a warning, not silent."""

from __future__ import annotations

import importlib
import json
import warnings
from typing import Any

import numpy as np
import pytest

import groovers
from conftest import top_down_scene
from groovers.cli import main

render_module = importlib.import_module("groovers._render")


@pytest.mark.gpu
def test_a_lost_device_fails_one_render_and_the_next_recovers() -> None:
    scene = top_down_scene()
    before = groovers.render(scene, aovs=("color", "depth"))
    lost = render_module._renderer("auto")
    lost._lose_device()
    with pytest.raises(groovers.RenderError, match="device was lost"):
        groovers.render(scene, aovs=("color", "depth"))
    assert lost.lost is not None
    after = groovers.render(scene, aovs=("color", "depth"))
    assert render_module._renderer("auto") is not lost
    np.testing.assert_array_equal(after.color, before.color)
    np.testing.assert_array_equal(after.depth, before.depth)


@pytest.mark.gpu
def test_adapter_names_the_one_auto_uses() -> None:
    a = groovers.adapter()
    assert a == render_module._renderer("auto").adapter_info()
    assert a["backend"] in ("Vulkan", "Metal", "Dx12", "Gl")
    assert isinstance(a["name"], str) and a["name"]


@pytest.mark.gpu
def test_cli_info_adapter(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["info", "--adapter"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("adapter  ") and groovers.adapter()["name"] in out
    assert main(["info", "--adapter", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["adapter"] == groovers.adapter()


def test_cli_info_needs_a_scene_or_adapter(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as e:
        main(["info"])
    assert e.value.code == 2
    assert capsys.readouterr().err.strip().endswith("error: info: give SCENE.json, or --adapter")


class _GlOnly:
    """A stand-in Renderer that landed on OpenGL."""

    lost = None

    def __init__(self, backend: str) -> None:
        self.backend = backend

    def adapter_info(self) -> dict[str, Any]:
        return {"name": "fake GL", "backend": "Gl", "driver": "", "device_type": "Cpu",
                "max_texture_side": 4096}


def test_falling_back_to_gl_warns(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(render_module, "Renderer", _GlOnly)
    monkeypatch.setattr(render_module, "_renderers", {})
    with pytest.warns(groovers.AdapterWarning, match="OpenGL on 'fake GL'"):
        render_module._renderer("auto")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        render_module._renderer("auto")  # once per renderer
        render_module._renderer("gl")  # asked for: no warning
