"""The ``groovers`` command: render a scene file, or show what its bake holds.

Usage::

    groovers render SCENE.json -o out.png [--width W] [--height H]
                   [--aov position=pos.npy] [--aov depth=depth.exr] ... [--backend B]
    groovers info SCENE.json [--json] [--adapter]
    groovers info --adapter
    groovers bake-maps SCENE.json -o DIR [--resolution N]

``-o`` writes the ``color`` AOV (to .png, or .npy / .exr); each ``--aov NAME=PATH`` writes
another AOV, the format chosen by the extension (.npy or .exr; .png for ``color``). Every file is
written atomically.

``bake-maps`` writes height and normal maps for engines without groovers' shader into DIR:
height.exr, height.png (16-bit), normal.png (16-bit RGB, OpenGL convention: green up),
normal.exr and maps.json (the height range the PNG spans); see docs/maps.md.

Exit status: 0 on success; 2 for a usage error, a scene file that cannot be read or is invalid,
an output that cannot be written (every output's folder is checked before any work), or no GPU
adapter (the message, one line "groovers: error: ...", names the field path or says how to get
an adapter); 1 when rendering or writing an output fails. Outputs are written all or none.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import secrets
import sys
from collections.abc import Sequence
from typing import Any, NoReturn

from groovers.errors import GrooversError, NoAdapterError, SceneError
from groovers.frame import AOVS
from groovers._render import BACKENDS, MAX_IMAGE_SIZE, adapter, info, render
from groovers.maps import MAX_MAP_SIZE, bake_maps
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


def _map_size(text: str) -> int:
    n = _image_size(text)
    if n > MAX_MAP_SIZE:
        raise argparse.ArgumentTypeError(f"must be between 1 and {MAX_MAP_SIZE}, got {n}")
    return n


def _color_output(text: str) -> str:
    ext = os.path.splitext(text)[1].lower()
    if ext not in (".png", ".npy", ".exr"):
        raise argparse.ArgumentTypeError(f"{text!r}: write the colour image to .png, .npy or .exr")
    return text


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
    r.add_argument("-o", "--output", metavar="OUT.png", type=_color_output,
                   help="where to write the colour image (.png, .npy or .exr)")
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
    i.add_argument("scene", metavar="SCENE.json", nargs="?", help="scene file (version 1)")
    i.add_argument("--json", action="store_true", help="print the statistics as JSON")
    i.add_argument("--adapter", action="store_true",
                   help="show the GPU adapter that rendering with --backend auto uses")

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
    b.add_argument("--resolution", type=_map_size, default=2048, metavar="N",
                   help=f"texels on the surface's longer side, 1 to {MAX_MAP_SIZE} (default: 2048)")

    bench = commands.add_parser(
        "bench",
        help="compare with relief mapping, real geometry and a textured plane (from a checkout)",
        description="Run the comparison of benches/frame.py; `groovers bench --help` lists "
        "its options.",
        add_help=False,
    )
    bench.add_argument("bench_args", nargs=argparse.REMAINDER, help="options of the bench")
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


def _check_output(path: str) -> None:
    """Refuse, before any work, an output that cannot be written: a folder that does not
    exist or is not writable, or a path that is a folder."""
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise _Failure(f"cannot write {path}: it is a folder", 2)
    if not os.path.isdir(folder):
        raise _Failure(f"cannot write {path}: no such folder {folder}", 2)
    if not os.access(folder, os.W_OK | os.X_OK):
        raise _Failure(f"cannot write {path}: the folder {folder} is not writable", 2)


def _write_all(frame: Any, outputs: list[tuple[str, str]]) -> None:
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


def _render(args: argparse.Namespace) -> int:
    outputs: list[tuple[str, str]] = []
    if args.output is not None:
        outputs.append(("color", args.output))
    outputs.extend(args.aov)
    seen: set[str] = set()
    for _, path in outputs:
        key = os.path.normcase(os.path.abspath(path))
        if key in seen:
            raise _Failure(f"{path} is given as more than one output", 2)
        seen.add(key)
        _check_output(path)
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
    _write_all(frame, outputs)
    for name, path in outputs:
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


def _adapter_info(as_json: bool) -> None:
    try:
        a = adapter("auto")
    except NoAdapterError as e:
        raise _Failure(str(e), 2) from None
    if as_json:
        print(json.dumps({"adapter": a}, indent=2))
        return
    print(f"adapter  {a['name']} ({a['backend']}, {a['device_type']}; driver {a['driver']}; "
          f"textures up to {a['max_texture_side']} texels a side)")


def _info(args: argparse.Namespace) -> int:
    if args.adapter:
        _adapter_info(args.json)
        if args.scene is None:
            return 0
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
    out = os.path.abspath(args.output)
    existing = out
    while not os.path.exists(existing):
        existing = os.path.dirname(existing)
    if not os.path.isdir(existing):
        raise _Failure(f"cannot write the maps to {args.output}: {existing} is not a folder", 2)
    if not os.access(existing, os.W_OK | os.X_OK):
        raise _Failure(f"cannot write the maps to {args.output}: {existing} is not writable", 2)
    scene = _load(args.scene)
    try:
        maps = bake_maps(scene, args.resolution)
    except (SceneError, ValueError) as e:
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
    if argv[:1] == ["bench"]:
        # The bench has its own options; hand them over untouched.
        from groovers.bench import main as bench_main

        return bench_main(argv[1:])
    parser = _parser()
    args = parser.parse_args(argv)
    if args.command == "render" and args.output is None and not args.aov:
        parser.error("render: nothing to write; give -o OUT.png and/or --aov NAME=PATH")
    if args.command == "info" and args.scene is None and not args.adapter:
        parser.error("info: give SCENE.json, or --adapter")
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
