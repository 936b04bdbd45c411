"""Outputs are checked before rendering and written all or none; temporary files are unique
per write and removed on failure (issue 14)."""

from __future__ import annotations

import json
import os
import threading
from pathlib import Path

import numpy as np
import pytest

import groovers
from conftest import top_down_scene
from groovers.cli import main


@pytest.fixture
def scene_file(tmp_path: Path) -> Path:
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(top_down_scene()), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--aov", "position=missing/p.npy"], "no such folder"),
        (["--aov", "depth=out.png"], "'depth'"),
        (["--aov", "depth=d.npy", "--aov", "position=d.npy"], "given twice as an output"),
        (["--aov", "depth=."], ""),
    ],
)
def test_a_bad_output_fails_before_anything_is_written(
    tmp_path: Path, scene_file: Path, capsys: pytest.CaptureFixture[str], extra: list[str],
    message: str, monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.chdir(tmp_path)
    try:
        code = main(["render", str(scene_file), "-o", "out.png", *extra])
    except SystemExit as e:  # argparse's usage errors
        code = int(e.code or 0)
    assert code == 2
    err = capsys.readouterr().err
    assert message in err
    assert "Traceback" not in err
    assert sorted(os.listdir(tmp_path)) == ["scene.json"]


def test_an_unknown_extension_fails_before_rendering(
    tmp_path: Path, scene_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as e:
        main(["render", str(scene_file), "-o", str(tmp_path / "out.jpg")])
    assert e.value.code == 2
    assert "write the colour image to .png, .npy or .exr" in capsys.readouterr().err


@pytest.mark.gpu
def test_a_failed_write_leaves_no_output_and_no_temporary_file(
    tmp_path: Path, scene_file: Path, capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    real_save = groovers.Frame.save

    def failing_save(self: groovers.Frame, path: str, aov: str | None = None) -> None:
        if aov == "depth":
            raise OSError(28, "No space left on device")
        real_save(self, path, aov)

    monkeypatch.setattr(groovers.Frame, "save", failing_save)
    code = main(["render", str(scene_file), "-o", str(tmp_path / "out.png"),
                 "--aov", f"depth={tmp_path / 'depth.exr'}"])
    assert code == 1
    assert "No space left on device" in capsys.readouterr().err
    assert sorted(os.listdir(tmp_path)) == ["scene.json"]


@pytest.mark.gpu
def test_all_outputs_are_written(tmp_path: Path, scene_file: Path) -> None:
    assert main(["render", str(scene_file), "-o", str(tmp_path / "out.png"),
                 "--aov", f"depth={tmp_path / 'depth.exr'}",
                 "--aov", f"position={tmp_path / 'p.npy'}"]) == 0
    assert sorted(os.listdir(tmp_path)) == ["depth.exr", "out.png", "p.npy", "scene.json"]


def test_threads_saving_one_exr_do_not_collide(tmp_path: Path) -> None:
    frame = groovers.Frame({"depth": np.arange(64 * 48, dtype=np.float32).reshape(48, 64)})
    target = tmp_path / "depth.exr"
    errors: list[BaseException] = []

    def save() -> None:
        try:
            for _ in range(10):
                frame.save(target, "depth")
        except BaseException as e:  # noqa: BLE001 - collected for the assertion
            errors.append(e)

    threads = [threading.Thread(target=save) for _ in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert os.listdir(tmp_path) == ["depth.exr"]


def test_a_failed_exr_write_leaves_no_temporary_file(tmp_path: Path) -> None:
    frame = groovers.Frame({"depth": np.ones((2, 3), np.float32)})
    (tmp_path / "taken.exr").mkdir()
    with pytest.raises(OSError, match="Is a directory"):
        frame.save(tmp_path / "taken.exr", "depth")  # a folder: the rename fails
    assert os.listdir(tmp_path) == ["taken.exr"]
