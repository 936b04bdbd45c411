"""The ``groovers`` command line (run in-process through groovers.cli.main, and once as a real
process to see the exit status and that no traceback is printed)."""

from __future__ import annotations

import json
import pathlib
import subprocess
import sys
from typing import Any

import numpy as np
import pytest
from conftest import top_down_scene

import groovers
from groovers.cli import main


def write_scene(folder: pathlib.Path, d: dict[str, Any], name: str = "scene.json") -> pathlib.Path:
    path = folder / name
    path.write_text(json.dumps(d, indent=2), encoding="utf-8")
    return path


def grooved(**render: Any) -> dict[str, Any]:
    d = top_down_scene()
    d["surface"]["profiles"] = {"v": {"points": [[-0.05, 0], [0, -0.04], [0.05, 0]]}}
    d["surface"]["paths"] = [
        {"points": [[0.5, 0.1], [0.5, 0.9]], "profile": "v"},
        {"points": [[0.1, 0.5], [0.9, 0.5]], "profile": "v"},
    ]
    d["render"].update(render)
    return d


def bad_scene() -> dict[str, Any]:
    d = grooved()
    d["surface"]["paths"][1]["profile"] = "w"
    return d


def png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    return width, height


# -------------------------------------------------------------------------------------------
# render
# -------------------------------------------------------------------------------------------


@pytest.mark.gpu
def test_render_writes_png_and_aovs(tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]) -> None:
    scene = write_scene(tmp_path, grooved())
    out = tmp_path / "out.png"
    code = main([
        "render", str(scene), "-o", str(out), "--width", "32", "--height", "24",
        "--aov", f"position={tmp_path / 'pos.npy'}",
        "--aov", f"material={tmp_path / 'mat.npy'}",
        "--aov", f"depth={tmp_path / 'depth.exr'}",
        "--aov", f"normal={tmp_path / 'normal.npy'}",
    ])
    assert code == 0
    assert png_size(out.read_bytes()) == (32, 24)
    position = np.load(tmp_path / "pos.npy")
    assert position.shape == (24, 32, 4) and position.dtype == np.float32
    material = np.load(tmp_path / "mat.npy")
    assert material.shape == (24, 32) and material.dtype == np.int32
    assert set(np.unique(material)) == {-1, 0}
    assert np.load(tmp_path / "normal.npy").shape == (24, 32, 4)
    assert (tmp_path / "depth.exr").read_bytes()[:4] == b"\x76\x2f\x31\x01"
    stdout = capsys.readouterr().out
    assert f"wrote {out} (color, 32x24)" in stdout
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "depth.exr", "mat.npy", "normal.npy", "out.png", "pos.npy", "scene.json",
    ]


@pytest.mark.gpu
def test_render_size_defaults_to_the_scenes(tmp_path: pathlib.Path) -> None:
    scene = write_scene(tmp_path, grooved(width=20, height=10))
    assert main(["render", str(scene), "-o", str(tmp_path / "a.png")]) == 0
    assert png_size((tmp_path / "a.png").read_bytes()) == (20, 10)
    assert main(["render", str(scene), "-o", str(tmp_path / "b.png"), "--width", "12"]) == 0
    assert png_size((tmp_path / "b.png").read_bytes()) == (12, 10)


@pytest.mark.gpu
def test_render_only_aovs(tmp_path: pathlib.Path) -> None:
    scene = write_scene(tmp_path, grooved(width=16, height=12))
    assert main(["render", str(scene), "--aov", f"depth={tmp_path / 'd.npy'}"]) == 0
    depth = np.load(tmp_path / "d.npy")
    assert depth.shape == (12, 16) and np.isposinf(depth).any() and np.isfinite(depth).any()


@pytest.mark.gpu
def test_render_into_a_missing_folder_fails_cleanly(
    tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scene = write_scene(tmp_path, grooved(width=8, height=6))
    code = main(["render", str(scene), "-o", str(tmp_path / "missing" / "out.png")])
    assert code == 2  # bad input, found before rendering
    err = capsys.readouterr().err
    assert err.startswith("groovers: error: cannot write ") and "Traceback" not in err
    assert "no such folder" in err
    assert not (tmp_path / "missing").exists()


def test_render_bad_scene_exits_2_with_the_field_path(
    tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scene = write_scene(tmp_path, bad_scene())
    out = tmp_path / "out.png"
    assert main(["render", str(scene), "-o", str(out)]) == 2
    captured = capsys.readouterr()
    assert captured.err.startswith(f"groovers: error: {scene}: surface.paths[1].profile: ")
    assert "Traceback" not in captured.err and captured.out == ""
    assert not out.exists()


def test_render_non_finite_number_exits_2(tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = json.dumps(grooved()).replace('"ortho_height": 2.0', '"ortho_height": NaN')
    scene = tmp_path / "scene.json"
    scene.write_text(text, encoding="utf-8")
    assert main(["render", str(scene), "-o", str(tmp_path / "out.png")]) == 2
    assert "camera.ortho_height: expected a finite number, got NaN" in capsys.readouterr().err


@pytest.mark.skipif(sys.platform == "darwin", reason="Metal exists here")
def test_render_without_adapter_exits_2(tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]) -> None:
    scene = write_scene(tmp_path, grooved(width=8, height=6))
    out = tmp_path / "out.png"
    assert main(["render", str(scene), "-o", str(out), "--backend", "metal"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("groovers: error: ") and len(err.strip()) > len("groovers: error: ")
    assert not out.exists()


@pytest.mark.parametrize(
    "args",
    [
        [],
        ["paint", "scene.json"],
        ["render"],
        ["render", "scene.json"],  # nothing to write
        ["render", "scene.json", "-o", "out.png", "--width", "0"],
        ["render", "scene.json", "-o", "out.png", "--height", "tall"],
        ["render", "scene.json", "-o", "out.png", "--width", "16385"],
        ["render", "scene.json", "--aov", "depth"],
        ["render", "scene.json", "--aov", "albedo=a.npy"],
        ["render", "scene.json", "--aov", "depth=depth.tiff"],
        ["render", "scene.json", "--aov", "depth=depth.png"],
        ["render", "scene.json", "-o", "out.png", "--backend", "opengl"],
        ["info"],
        ["info", "scene.json", "--yaml"],
    ],
)
def test_usage_errors_exit_2(args: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(args)
    assert info.value.code == 2
    assert "usage: groovers" in capsys.readouterr().err


def test_help_and_version(capsys: pytest.CaptureFixture[str]) -> None:
    for args in (["--help"], ["render", "--help"], ["info", "--help"]):
        with pytest.raises(SystemExit) as info:
            main(args)
        assert info.value.code == 0
    assert "--aov NAME=PATH" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        main(["--version"])
    assert capsys.readouterr().out.strip() == f"groovers {groovers.__version__}"


# -------------------------------------------------------------------------------------------
# info
# -------------------------------------------------------------------------------------------


def test_info_prints_the_figures(tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]) -> None:
    scene = write_scene(tmp_path, grooved())
    assert main(["info", str(scene)]) == 0
    out = capsys.readouterr().out
    stats = groovers.info(groovers.Scene.from_json(scene))
    nx, ny = stats["grid"]
    lines = {line.split("  ", 1)[0]: line.split("  ", 1)[1].strip() for line in out.splitlines()}
    assert lines["grid"].startswith(f"{nx} x {ny} cells")
    assert lines["segments"] == str(stats["segments"]) == "2"
    assert lines["non-empty cells"] == f"{stats['nonempty_cells']} of {nx * ny}"
    assert lines["longest list"] == f"{stats['longest_list']} segments"
    assert lines["mean list"].startswith(f"{stats['mean_list']:.3g} segments")
    for key in ("grid_texture", "data_texture"):
        t = stats[key]
        line = lines[key.replace("_", " ")]
        assert line.startswith(f"{t['width']} x {t['height']} {t['format']}, ")
        assert f"{t['bytes']} bytes" in line
    assert lines["format version"] == str(stats["format_version"])
    assert "bake time" in lines


def test_info_json(tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]) -> None:
    scene = write_scene(tmp_path, grooved())
    assert main(["info", str(scene), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    stats = groovers.info(groovers.Scene.from_json(scene))
    del printed["bake_seconds"], stats["bake_seconds"]  # the cache may hold another bake's time
    assert printed == json.loads(json.dumps(stats))


def test_info_bad_scene_exits_2(tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]) -> None:
    scene = write_scene(tmp_path, bad_scene())
    assert main(["info", str(scene)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"groovers: error: {scene}: surface.paths[1].profile: ")


@pytest.mark.parametrize(
    ("content", "words"),
    [
        (None, "cannot read"),
        (b"", "expected a JSON object"),
        (b"[1, 2]", "expected a JSON object"),
        (b'{"groovers_scene": 1,', "not valid JSON"),
        (b"\xff\xfe{", "not UTF-8"),
    ],
)
def test_unreadable_scene_files_exit_2(
    tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str], content: bytes | None, words: str
) -> None:
    scene = tmp_path / "scene.json"
    if content is not None:
        scene.write_bytes(content)
    assert main(["info", str(scene)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("groovers: error: ") and words in err


def test_as_a_process_errors_have_no_traceback(tmp_path: pathlib.Path) -> None:
    scene = write_scene(tmp_path, bad_scene())
    result = subprocess.run(
        [sys.executable, "-m", "groovers.cli", "render", str(scene), "-o", str(tmp_path / "o.png")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 2
    assert result.stderr.startswith("groovers: error: ") and "surface.paths[1].profile" in result.stderr
    assert "Traceback" not in result.stderr
