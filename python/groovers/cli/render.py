"""``groovers render``: a scene file to a PNG, and other AOVs to .npy / .exr."""

from __future__ import annotations

import argparse
import contextlib
import os
import secrets
from collections.abc import Callable, Sequence
from typing import Any

from groovers import _native
from groovers._render import BACKENDS, render
from groovers.cli._common import (
    _Failure,
    _check_outputs,
    _epilog,
    _image_size,
    _load,
    _progress,
    _quiet,
    _say,
)
from groovers.errors import GrooversError, NoAdapterError, SceneError
from groovers.frame import AOVS
from groovers.scene import Scene


def add_parsers(commands: Any) -> None:
    """The ``render`` subcommand's arguments."""
    r = _epilog(commands.add_parser(
        "render",
        help="render a scene to PNG (and other AOVs to .npy / .exr)",
        description="Render SCENE.json; -o writes the colour image, --aov NAME=PATH the others.",
    ))
    r.add_argument("scene", metavar="SCENE.json", help="scene file (version 1)")
    r.add_argument("-o", "--output", type=_color_output, metavar="OUT.png",
                   help="where to write the colour image (.png, or .npy / .exr)")
    r.add_argument("--width", type=_image_size, metavar="W", help="image width (default: the scene's)")
    r.add_argument("--height", type=_image_size, metavar="H", help="image height (default: the scene's)")
    r.add_argument(
        "--aov",
        type=_aov_output,
        action="append",
        default=[],
        metavar="NAME=PATH",
        help=f"also write AOV NAME ({', '.join(AOVS)}) to PATH (.npy or .exr); repeatable",
    )
    r.add_argument(
        "--antialias",
        type=_antialias,
        metavar="MODE",
        help='"none" (one ray a pixel), "auto" (rays only where the pixel\'s footprint meets '
             'detail) or n: the mean of n x n rays a pixel (default: the scene\'s)',
    )
    r.add_argument("--backend", choices=BACKENDS, default="auto", help="wgpu backend (default: auto)")
    _quiet(r)


def check(parser: argparse.ArgumentParser, args: argparse.Namespace) -> None:
    """Usage errors argparse cannot see: a render with nothing to write."""
    if args.output is None and not args.aov:
        parser.error("render: nothing to write; give -o OUT.png and/or --aov NAME=PATH")


def _antialias(text: str) -> str | int:
    """``render --antialias``: "none", "auto", or a whole number n of samples per pixel side,
    as the scene file's ``render.antialias`` takes them (the core checks the range)."""
    mode: str | int = int(text) if text.strip().lstrip("+-").isdigit() else text
    try:
        _native.check_antialias(mode, "antialias")
    except SceneError as e:
        raise argparse.ArgumentTypeError(str(e).removeprefix("antialias: ")) from None
    return mode


def _aov_output(text: str) -> tuple[str, str]:
    name, sep, path = text.partition("=")
    if not sep or not name or not path:
        raise argparse.ArgumentTypeError(f"expected NAME=PATH, e.g. depth=depth.exr, got {text!r}")
    if name not in AOVS:
        raise argparse.ArgumentTypeError(
            f"unknown AOV {name!r}; expected one of: {', '.join(AOVS)}"
        )
    ext = os.path.splitext(path)[1].lower()
    if ext not in (".npy", ".exr", ".png"):
        raise argparse.ArgumentTypeError(f"{path!r}: write AOVs to .npy or .exr files")
    if ext == ".png" and name != "color":
        raise argparse.ArgumentTypeError(
            f"{path!r}: a PNG holds the 'color' AOV only; write {name!r} to .npy or .exr"
        )
    return name, path


def _color_output(path: str) -> str:
    """``render -o``: the colour image's file, checked by its extension."""
    if os.path.splitext(path)[1].lower() not in (".png", ".npy", ".exr"):
        raise argparse.ArgumentTypeError(f"{path!r}: write the colour image to .png, .npy or .exr")
    return path


def _render(args: argparse.Namespace) -> int:
    outputs: list[tuple[str, str]] = []
    if args.output is not None:
        outputs.append(("color", args.output))
    outputs.extend(args.aov)
    _check_outputs([path for _, path in outputs])
    with _progress(args, 3) as progress:
        with progress.stage(f"reading {args.scene}"):
            scene = _load(args.scene)
        with progress.stage("baking and rendering"):
            frame = _render_frame(args, scene, tuple(dict.fromkeys(n for n, _ in outputs)))
        with progress.stage("writing"):
            _save(frame, outputs)
    for name, path in outputs:
        _say(args, f"wrote {path} ({name}, {frame.width}x{frame.height})")
    return 0


def _render_frame(args: argparse.Namespace, scene: Scene, aovs: tuple[str, ...]) -> Any:
    try:
        return render(scene, args.width, args.height, aovs=aovs, backend=args.backend,
                      antialias=args.antialias)
    except NoAdapterError as e:
        raise _Failure(str(e), 2) from None
    except SceneError as e:
        raise _Failure(f"{args.scene}: {e}", 2) from None
    except GrooversError as e:
        raise _Failure(f"rendering failed: {e}", 1) from None
    except ValueError as e:  # e.g. the scene's own render size is out of range
        raise _Failure(f"{args.scene}: {e}", 2) from None


def _save(frame: Any, outputs: Sequence[tuple[str, str]]) -> None:
    """Write every output or none: each goes to a temporary file beside it first, and only
    when all are written are they moved into place (a failure removes the temporary files)."""
    staged: list[tuple[str, str]] = []
    try:
        for name, path in outputs:
            folder, base = os.path.split(os.path.abspath(path))
            ext = os.path.splitext(base)[1]
            tmp = os.path.join(folder, f".{base}.{secrets.token_hex(6)}.partial{ext}")
            staged.append((tmp, path))
            try:
                frame.save(tmp, name)
            except (OSError, GrooversError) as e:
                detail = e.strerror if isinstance(e, OSError) and e.strerror else str(e)
                raise _Failure(f"cannot write {path}: {detail}", 1) from None
        for tmp, path in staged:
            os.replace(tmp, path)
    finally:
        for tmp, _ in staged:
            with contextlib.suppress(OSError):
                os.unlink(tmp)



#: The commands of this module, by name.
COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {"render": _render}
