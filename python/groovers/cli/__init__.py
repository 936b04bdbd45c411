"""The ``groovers`` command: render a scene file, or show what its bake holds.

Usage::

    groovers render SCENE.json -o out.png [--width W] [--height H] [--antialias MODE]
                   [--aov position=pos.npy] [--aov depth=depth.exr] ... [--backend B] [--quiet]
    groovers info SCENE.json [--json] [--adapter]
    groovers info --adapter
    groovers bake-maps SCENE.json -o DIR [--resolution N] [--name NAME] [--maps LIST]
                   [--normal {opengl,directx}] [--ao-samples N] [--ao-distance D] [--mips]
                   [--quiet]
    groovers import-svg DRAWING.svg -o SCENE.json [--size SX [SY]] [--profile POINTS]
                   [--profiles TABLE.json] [--no-fit] [--quiet]
    groovers text SCENE.json TEXT --at U V --height H --profile NAME [--font F] [-o OUT.json]
                   [--material M] [--spacing S] [--line-spacing L] [--align A] [--angle DEG]
                   [--missing {error,space}] [--quiet]
    groovers export-gltf SCENE.json -o ASSET.glb [--resolution N] [--name NAME]
                   [--ao-samples N] [--ao-distance D] [--quiet]
    groovers export SCENE.json -o DIR [--force] [--quiet]
    groovers export-mesh SCENE.json -o DETAIL.glb [--tolerance T] [--quiet]

``-o`` writes the ``color`` AOV (to .png, or .npy / .exr); each ``--aov NAME=PATH`` writes
another AOV, the format chosen by the extension (.npy or .exr; .png for ``color``). Every file is
written atomically.

``bake-maps`` writes maps for engines without groovers' shader into DIR, each file named
``NAME_<map>...`` (NAME: the scene file's name without .json unless --name): the height
(NAME_height.exr, one float channel, and a 16-bit PNG), the normals (NAME_normal_gl.png or
_dx.png, 16-bit RGB, and .exr), the material index and colour ID (NAME_material.png,
NAME_material_id.png), the ambient occlusion (NAME_ao.png, rays traced through the exact
features) and the curvature (NAME_curvature.png), with NAME_maps.json (ranges, conventions,
palette, displacement settings for Blender and Unreal); --mips adds each map's mip chain.
See docs/maps.md.

``export-gltf`` writes the scene's plane as a glTF 2.0 asset (``.glb``, or a self-contained
``.gltf``): a quad with UVs and tangents whose PBR material has the baked base colour, normal and
occlusion maps embedded as PNGs (:func:`groovers.export_gltf`; docs/gltf.md).

``export`` writes the technique itself for an engine: DIR/grid.bin and DIR/data.bin (the baked
textures' texels, lossless), DIR/groovers.wgsl (the one-pass shader as one module) and
DIR/manifest.json (versions, checksums, extents, the binding interface, the scene's view)
(:func:`groovers.export`; docs/export.md). DIR is written atomically and must not exist or be
empty, unless --force replaces it.

``export-mesh`` writes the exact solid of the plane with every feature cut in or added on, as a
closed triangle mesh (``.glb`` with one primitive per material, ``.obj``, or ``.ply`` with face
colours), round caps and perturbed paths tessellated within --tolerance
(:func:`groovers.export_mesh`; docs/export-mesh.md).

``import-svg`` turns the stroked shapes of an SVG drawing into a scene file (see
:meth:`groovers.Surface.from_svg_file`): by default each stroke is a V-groove as wide as the
stroke as drawn and half as deep.

``text`` adds carved text (:func:`groovers.text`) to a scene's surface: the strokes of a Hershey
font, or the outlines of a .ttf/.otf file, swept with a profile the scene has. It writes the
scene back (or to ``-o``).

Every output path is checked before any work starts (a known extension, an existing writable
folder). Successful commands print what they wrote on stdout and nothing on stderr; ``--quiet``
prints nothing. Work that takes longer than about a second shows a progress bar on stderr when
stderr is a terminal (never with ``--quiet``); ``bake-maps`` shows the share of its ambient
occlusion done.

Exit status (also in ``groovers --help``): see :data:`EXIT_STATUS`.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from typing import NoReturn

from groovers.cli import drawing, export, info, maps, render
from groovers.cli._common import _PROG, EXIT_STATUS, _epilog, _Failure

__all__ = ["EXIT_STATUS", "main"]

#: The modules of the commands, in the order ``groovers --help`` lists them.
_MODULES = (render, info, maps, drawing, export)

#: Every command, by name.
_COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    name: run for module in _MODULES for name, run in module.COMMANDS.items()
}

#: The usage checks argparse cannot make, by command.
_CHECKS = {"render": render.check, "info": info.check}


def _parser() -> argparse.ArgumentParser:
    from groovers import __version__

    parser = _epilog(argparse.ArgumentParser(
        prog=_PROG,
        description="Render path-based surface detail (Bosch & Patow) from scene v1 files.",
    ))
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for module in _MODULES:
        module.add_parsers(commands)
    return parser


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
    check = _CHECKS.get(args.command)
    if check is not None:
        check(parser, args)
    try:
        return _COMMANDS[args.command](args)
    except _Failure as e:
        _error(str(e))
        return e.code


def _exit() -> NoReturn:  # pragma: no cover - `python -m groovers.cli`
    sys.exit(main())
