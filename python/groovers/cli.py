"""The ``groovers`` command: render a scene file, or show what its bake holds.

Usage::

    groovers render SCENE.json -o out.png [--width W] [--height H]
                   [--aov position=pos.npy] [--aov depth=depth.exr] ... [--backend B]
    groovers info SCENE.json [--json]
    groovers bake-maps SCENE.json -o DIR [--resolution N]

``-o`` writes the ``color`` AOV (to .png, or .npy / .exr); each ``--aov NAME=PATH`` writes
another AOV, the format chosen by the extension (.npy or .exr; .png for ``color``). Every file is
written atomically.

``bake-maps`` writes height and normal maps for engines without groovers' shader into DIR:
height.exr, height.png (16-bit), normal.png (16-bit RGB, OpenGL convention: green up),
normal.exr and maps.json (the height range the PNG spans); see docs/maps.md.

Exit status: 0 on success; 2 for a usage error, a scene file that cannot be read or is invalid,
or no GPU adapter (the message, "groovers: error: ...", names the field path or says how to get
an adapter); 1 when rendering or writing an output fails.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Sequence
from typing import Any, NoReturn

from groovers.errors import GrooversError, NoAdapterError, SceneError
from groovers.frame import AOVS
from groovers._render import BACKENDS, MAX_IMAGE_SIZE, info, render
from groovers.maps import bake_maps
from groovers.scene import Scene

__all__ = ["main"]

_PROG = "groovers"


class _Failure(Exception):
    """An error to print as "groovers: error: ..." and exit with `code`."""

    def __init__(self, message: str, code: int) -> None:
        super().__init__(message)
        self.code = code


def _image_size(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number of pixels, got {text!r}") from None
    if not 1 <= n <= MAX_IMAGE_SIZE:
        raise argparse.ArgumentTypeError(f"must be between 1 and {MAX_IMAGE_SIZE}, got {n}")
    return n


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


def _parser() -> argparse.ArgumentParser:
    from groovers import __version__

    parser = argparse.ArgumentParser(
        prog=_PROG,
        description="Render path-based surface detail (Bosch & Patow) from scene v1 files.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    r = commands.add_parser(
        "render",
        help="render a scene to PNG (and other AOVs to .npy / .exr)",
        description="Render SCENE.json; -o writes the colour image, --aov NAME=PATH the others.",
    )
    r.add_argument("scene", metavar="SCENE.json", help="scene file (version 1)")
    r.add_argument("-o", "--output", metavar="OUT.png", help="where to write the colour image")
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
    r.add_argument("--backend", choices=BACKENDS, default="auto", help="wgpu backend (default: auto)")

    i = commands.add_parser(
        "info",
        help="bake a scene and show its grid and texture statistics",
        description="Bake SCENE.json's surface and print the grid size, segment counts and "
        "texture sizes.",
    )
    i.add_argument("scene", metavar="SCENE.json", help="scene file (version 1)")
    i.add_argument("--json", action="store_true", help="print the statistics as JSON")

    b = commands.add_parser(
        "bake-maps",
        help="bake height and normal maps (EXR and 16-bit PNG) for engines without the shader",
        description="Bake SCENE.json's surface into height, normal and material maps seen from "
        "above, and write height.exr, height.png (16-bit), normal.png (16-bit RGB, OpenGL "
        "convention: green up), normal.exr and maps.json into DIR.",
    )
    b.add_argument("scene", metavar="SCENE.json", help="scene file (version 1)")
    b.add_argument("-o", "--output", metavar="DIR", required=True,
                   help="folder to write the maps into (created if missing)")
    b.add_argument("--resolution", type=_image_size, default=2048, metavar="N",
                   help="texels on the surface's longer side (default: 2048)")
    return parser


def _load(path: str) -> Scene:
    try:
        # A file name, always (Scene.from_json would also take JSON text).
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise _Failure(f"cannot read {path}: {e.strerror or e}", 2) from None
    except UnicodeDecodeError as e:
        raise _Failure(f"cannot read {path}: not UTF-8 text ({e.reason})", 2) from None
    if not text.lstrip().startswith("{"):
        raise _Failure(f"{path}: expected a JSON object", 2)
    try:
        return Scene.from_json(text)
    except SceneError as e:
        raise _Failure(f"{path}: {e}", 2) from None


def _render(args: argparse.Namespace) -> int:
    outputs: list[tuple[str, str]] = []
    if args.output is not None:
        outputs.append(("color", args.output))
    outputs.extend(args.aov)
    scene = _load(args.scene)
    aovs = tuple(dict.fromkeys(name for name, _ in outputs))
    try:
        frame = render(scene, args.width, args.height, aovs=aovs, backend=args.backend)
    except NoAdapterError as e:
        raise _Failure(str(e), 2) from None
    except SceneError as e:
        raise _Failure(f"{args.scene}: {e}", 2) from None
    except GrooversError as e:
        raise _Failure(f"rendering failed: {e}", 1) from None
    except ValueError as e:  # e.g. the scene's own render size is out of range
        raise _Failure(f"{args.scene}: {e}", 2) from None
    for name, path in outputs:
        try:
            frame.save(path, name)
        except (OSError, GrooversError) as e:
            detail = e.strerror if isinstance(e, OSError) and e.strerror else str(e)
            raise _Failure(f"cannot write {path}: {detail}", 1) from None
        print(f"wrote {path} ({name}, {frame.width}x{frame.height})")
    return 0


def _bytes(n: int) -> str:
    size = float(n)
    for unit in ("bytes", "KiB", "MiB", "GiB"):
        if size < 1024 or unit == "GiB":
            return f"{n} bytes" if unit == "bytes" else f"{size:.1f} {unit} ({n} bytes)"
        size /= 1024
    raise AssertionError("unreachable")  # pragma: no cover


def _texture(t: Any) -> str:
    return f"{t['width']} x {t['height']} {t['format']}, {_bytes(int(t['bytes']))}"


def _info(args: argparse.Namespace) -> int:
    scene = _load(args.scene)
    try:
        stats = info(scene)
    except SceneError as e:
        raise _Failure(f"{args.scene}: {e}", 2) from None
    if args.json:
        print(json.dumps(stats, indent=2))
        return 0
    nx, ny = stats["grid"]
    cw, ch = stats["cell_size"]
    rows = [
        ("scene", args.scene),
        ("grid", f"{nx} x {ny} cells of {cw:.4g} x {ch:.4g}"),
        ("segments", f"{stats['segments']}"),
        ("non-empty cells", f"{stats['nonempty_cells']} of {nx * ny}"),
        ("longest list", f"{stats['longest_list']} segments"),
        ("mean list", f"{stats['mean_list']:.3g} segments (over non-empty cells)"),
        ("grid texture", _texture(stats["grid_texture"])),
        ("data texture", _texture(stats["data_texture"])),
        *(
            [("height range", f"{stats['slab'][0]:.4g} to {stats['slab'][1]:.4g}")]
            if "slab" in stats
            else []
        ),
        ("format version", f"{stats['format_version']}"),
        ("bake time", f"{stats['bake_seconds'] * 1000:.3g} ms"),
    ]
    width = max(len(k) for k, _ in rows)
    for k, v in rows:
        print(f"{k:<{width}}  {v}")
    return 0


def _bake_maps(args: argparse.Namespace) -> int:
    scene = _load(args.scene)
    try:
        maps = bake_maps(scene, args.resolution)
    except SceneError as e:
        raise _Failure(f"{args.scene}: {e}", 2) from None
    except GrooversError as e:
        raise _Failure(f"baking maps failed: {e}", 1) from None
    try:
        paths = maps.save(args.output)
    except (OSError, GrooversError) as e:
        detail = e.strerror if isinstance(e, OSError) and e.strerror else str(e)
        raise _Failure(f"cannot write the maps to {args.output}: {detail}", 1) from None
    rows, cols = maps.shape
    seconds = f" in {maps.seconds:.3g} s" if maps.seconds is not None else ""
    print(f"baked {cols}x{rows} maps of {args.scene}{seconds}")
    for path in paths.values():
        print(f"wrote {path}")
    lo, hi = maps.h_range
    print(f"height.png: h = {lo:.6g} + {hi - lo:.6g} * value / 65535 (h_min {lo:.6g} -> 0, "
          f"h_max {hi:.6g} -> 65535)")
    print("normal.png: tangent space, OpenGL convention (+x = +u, +y = +v: green up), "
          "n = value / 65535 * 2 - 1")
    return 0


def _error(message: str) -> None:
    print(f"{_PROG}: error: {message}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``groovers`` command with `argv` (default ``sys.argv[1:]``); return the exit status.

    Usage errors exit through argparse (``SystemExit(2)``), as usual.

    Examples
    --------
    >>> from groovers.cli import main
    >>> main(["info", "no-such-scene.json"])
    2
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = _parser()
    args = parser.parse_args(argv)
    if args.command == "render" and args.output is None and not args.aov:
        parser.error("render: nothing to write; give -o OUT.png and/or --aov NAME=PATH")
    try:
        if args.command == "render":
            return _render(args)
        if args.command == "bake-maps":
            return _bake_maps(args)
        return _info(args)
    except _Failure as e:
        _error(str(e))
        return e.code


def _exit() -> NoReturn:  # pragma: no cover - `python -m groovers.cli`
    sys.exit(main())


if __name__ == "__main__":  # pragma: no cover
    _exit()
