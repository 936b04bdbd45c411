"""What the ``groovers`` command prints and when: nothing on stderr for a successful command,
outputs checked before any work, ``--quiet``, the progress bar, the exit codes in ``--help``."""

from __future__ import annotations

import io
import os
import pathlib
import stat
import subprocess
import sys

import pytest
from test_cli import bad_scene, grooved, png_size, write_scene

import groovers
from groovers import _runtime_dir
from groovers.cli import _common as cli_common
from groovers.cli import main


def run(*args: str, cwd: pathlib.Path) -> subprocess.CompletedProcess[str]:
    """``python -m groovers ARGS`` as a real process whose environment has no XDG_RUNTIME_DIR
    (as in containers, CI and cron)."""
    env = {k: v for k, v in os.environ.items() if k != "XDG_RUNTIME_DIR"}
    return subprocess.run(
        [sys.executable, "-m", "groovers", *args],
        capture_output=True, text=True, timeout=300, cwd=cwd, env=env,
    )


@pytest.mark.gpu
def test_a_successful_render_prints_nothing_on_stderr(tmp_path: pathlib.Path) -> None:
    scene = write_scene(tmp_path, grooved(width=32, height=24))
    result = run("render", str(scene), "-o", "out.png", "--aov", "depth=depth.exr", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    assert result.stdout == "wrote out.png (color, 32x24)\nwrote depth.exr (depth, 32x24)\n"
    assert png_size((tmp_path / "out.png").read_bytes()) == (32, 24)


@pytest.mark.skipif(sys.platform in ("win32", "darwin"), reason="no XDG_RUNTIME_DIR there")
def test_the_private_runtime_folder_goes_with_the_process(tmp_path: pathlib.Path) -> None:
    env = {k: v for k, v in os.environ.items() if k != "XDG_RUNTIME_DIR"}
    result = subprocess.run(
        [sys.executable, "-c", "import os, groovers; print(os.environ['XDG_RUNTIME_DIR'])"],
        capture_output=True, text=True, timeout=120, cwd=tmp_path, env=env,
    )
    assert result.returncode == 0 and result.stderr == ""
    folder = result.stdout.strip()
    assert os.path.basename(folder).startswith("groovers-runtime-")
    assert not os.path.exists(folder)


@pytest.mark.gpu
def test_other_successful_commands_print_nothing_on_stderr(tmp_path: pathlib.Path) -> None:
    scene = write_scene(tmp_path, grooved())
    for args in (["info", str(scene)], ["bake-maps", str(scene), "-o", "maps", "--resolution", "64"],
                 ["render", str(scene), "-o", "q.png", "--width", "8", "--height", "6", "-q"]):
        result = run(*args, cwd=tmp_path)
        assert result.returncode == 0 and result.stderr == "", (args, result.stderr)
    assert result.stdout == ""  # --quiet


def test_the_runtime_folder_is_private_and_only_made_when_missing(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setenv("XDG_RUNTIME_DIR", "/run/user/1000")
    assert _runtime_dir.ensure_runtime_dir() is None
    assert os.environ["XDG_RUNTIME_DIR"] == "/run/user/1000"
    for value in (None, "", "relative/path"):
        if value is None:
            monkeypatch.delenv("XDG_RUNTIME_DIR")
        else:
            monkeypatch.setenv("XDG_RUNTIME_DIR", value)
        folder = _runtime_dir.ensure_runtime_dir()
        if sys.platform in ("win32", "darwin"):
            assert folder is None
            continue
        assert folder is not None and os.environ["XDG_RUNTIME_DIR"] == folder
        mode = os.stat(folder)
        assert stat.S_ISDIR(mode.st_mode) and stat.S_IMODE(mode.st_mode) == 0o700
        assert mode.st_uid == os.getuid() and os.listdir(folder) == []
        os.rmdir(folder)


# -------------------------------------------------------------------------------------------
# Outputs are checked before any work
# -------------------------------------------------------------------------------------------


@pytest.mark.parametrize("output", ["out.jpg", "out", "out.PNG.txt"])
def test_an_unknown_output_format_is_a_usage_error(
    tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str], output: str
) -> None:
    scene = write_scene(tmp_path, grooved())
    with pytest.raises(SystemExit) as e:
        main(["render", str(scene), "-o", str(tmp_path / output)])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert "usage: groovers" in err and "write the colour image to .png, .npy or .exr" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scene.json"]


def test_outputs_are_checked_before_the_scene_is_read(
    tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # The scene is invalid too: the output's error comes first, so nothing was read or rendered.
    scene = write_scene(tmp_path, bad_scene())
    (tmp_path / "folder.png").mkdir()
    cases = [
        (["-o", str(tmp_path / "missing" / "out.png")], "no such folder"),
        (["-o", str(tmp_path / "folder.png")], "it is a folder"),
        (["-o", str(tmp_path / "a.png"), "--aov", f"color={tmp_path / 'a.png'}"], "given twice"),
        (["--aov", f"depth={tmp_path / 'missing' / 'd.npy'}"], "no such folder"),
    ]
    for args, words in cases:
        assert main(["render", str(scene), *args]) == 2
        err = capsys.readouterr().err
        assert err.startswith("groovers: error: cannot write") or "given twice" in err
        assert words in err and "surface.paths" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["folder.png", "scene.json"]


def test_bake_maps_checks_its_folder_first(
    tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scene = write_scene(tmp_path, bad_scene())
    (tmp_path / "file").write_text("")
    assert main(["bake-maps", str(scene), "-o", str(tmp_path / "file")]) == 2
    assert "it is not a folder" in capsys.readouterr().err
    (tmp_path / "maps" / "scene_height.png").mkdir(parents=True)  # scene.json: prefix "scene"
    assert main(["bake-maps", str(scene), "-o", str(tmp_path / "maps")]) == 2
    assert "scene_height.png: it is a folder" in capsys.readouterr().err
    # A folder that does not exist yet is fine (it is made): the scene's error comes next.
    assert main(["bake-maps", str(scene), "-o", str(tmp_path / "new" / "maps")]) == 2
    assert "surface.paths[1].profile" in capsys.readouterr().err
    assert not (tmp_path / "new").exists()


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() == 0,
                    reason="root may write into any folder")
def test_a_read_only_folder_is_refused(tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]) -> None:
    scene = write_scene(tmp_path, grooved())
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        assert main(["render", str(scene), "-o", str(locked / "out.png")]) == 2
        assert "is not writable" in capsys.readouterr().err
    finally:
        locked.chmod(0o700)


# -------------------------------------------------------------------------------------------
# --quiet, the progress bar, --help
# -------------------------------------------------------------------------------------------


class FakeTerminal(io.StringIO):
    """A stderr that says it is a terminal."""

    def isatty(self) -> bool:
        return True


@pytest.mark.gpu
def test_a_terminal_gets_a_progress_bar_unless_quiet(
    tmp_path: pathlib.Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    scene = write_scene(tmp_path, grooved(width=16, height=12))
    monkeypatch.setattr(cli_common, "_PROGRESS_DELAY", 0.0)  # as if the work took over a second
    terminal = FakeTerminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    assert main(["render", str(scene), "-o", str(tmp_path / "a.png")]) == 0
    drawn = terminal.getvalue()
    # (The bar is cut to the terminal's width: the path may not show whole.)
    assert "groovers: reading /" in drawn and "0/3" in drawn
    assert drawn.endswith("\r")  # the bar erases itself: the report follows on stdout
    assert capsys.readouterr().out == f"wrote {tmp_path / 'a.png'} (color, 16x12)\n"

    quiet = FakeTerminal()
    monkeypatch.setattr(sys, "stderr", quiet)
    assert main(["render", str(scene), "-o", str(tmp_path / "b.png"), "--quiet"]) == 0
    assert quiet.getvalue() == "" and capsys.readouterr().out == ""
    assert (tmp_path / "b.png").exists()

    # Not a terminal: no bar, even with no delay.
    plain = io.StringIO()
    monkeypatch.setattr(sys, "stderr", plain)
    assert main(["info", str(scene)]) == 0
    assert plain.getvalue() == ""


def test_the_occlusion_stage_shows_how_much_is_done(
    tmp_path: pathlib.Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    scene = write_scene(tmp_path, grooved(width=16, height=12))
    monkeypatch.setattr(cli_common, "_PROGRESS_DELAY", 0.0)
    terminal = FakeTerminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    # Enough occlusion work (a few seconds) for the bar's redraws to see it under way.
    assert main(["bake-maps", str(scene), "-o", str(tmp_path / "maps"), "--resolution", "256",
                 "--ao-samples", "256", "--maps", "ao"]) == 0
    drawn = terminal.getvalue()
    shares = [int(part.split(" %")[0].rsplit(" ", 1)[-1])
              for part in drawn.split("rays a texel)")[1:] if part.startswith(" ") and " %" in part]
    assert shares, drawn
    assert shares == sorted(shares) and all(0 <= p <= 100 for p in shares), shares
    capsys.readouterr()


def test_help_documents_the_exit_codes(capsys: pytest.CaptureFixture[str]) -> None:
    for command in ([], ["render"], ["info"], ["bake-maps"], ["import-svg"], ["text"]):
        with pytest.raises(SystemExit) as e:
            main([*command, "--help"])
        assert e.value.code == 0
        out = capsys.readouterr().out
        assert "exit status:\n  0  success\n  1  " in out and "\n  2  bad input" in out, command


def test_python_dash_m_groovers(tmp_path: pathlib.Path) -> None:
    result = run("--version", cwd=tmp_path)
    assert result.returncode == 0 and result.stdout == f"groovers {groovers.__version__}\n"
    result = run("info", "missing.json", cwd=tmp_path)
    assert result.returncode == 2
    assert result.stderr.startswith("groovers: error: cannot read missing.json")


@pytest.mark.gpu
@pytest.mark.skipif(sys.platform == "win32", reason="pseudo-terminals are POSIX")
def test_the_bar_reaches_a_real_terminal(tmp_path: pathlib.Path) -> None:
    # A pseudo-terminal nobody sized (0 x 0, as under CI or `script`), and no delay.
    import pty

    scene = write_scene(tmp_path, grooved(width=16, height=12))
    code = ("import sys; from groovers import cli; from groovers.cli import _common; "
            "_common._PROGRESS_DELAY = 0.0; sys.exit(cli.main(sys.argv[1:]))")
    leader, follower = pty.openpty()
    process = subprocess.Popen(
        [sys.executable, "-c", code, "render", str(scene), "-o", str(tmp_path / "a.png")],
        stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=follower, cwd=tmp_path,
    )
    os.close(follower)
    drawn = b""
    while True:
        try:
            chunk = os.read(leader, 4096)
        except OSError:  # EIO once the process has closed its end
            break
        if not chunk:
            break
        drawn += chunk
    os.close(leader)
    assert process.wait(timeout=300) == 0
    assert process.stdout is not None
    with process.stdout:
        assert process.stdout.read().startswith(b"wrote ")
    text = drawn.decode("utf-8")
    assert "groovers: reading" in text and "| 0/3 [" in text
    assert "groovers: writing" in text
    assert text.endswith("\r") and text.split("\r")[-2].strip() == ""  # erased at the end
