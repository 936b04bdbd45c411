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
import contextlib
import dataclasses
import json
import os
import secrets
import sys
from collections.abc import Sequence
from typing import Any, Final, NoReturn

from groovers import _native
from groovers._progress import Progress
from groovers.errors import GrooversError, NoAdapterError, SceneError
from groovers.frame import AOVS
from groovers._export import export
from groovers._render import BACKENDS, MAX_IMAGE_SIZE, adapter, info, render
from groovers.gltf import GLTF_EXTENSIONS, gltf_document, write_gltf
from groovers.mesh_export import DEFAULT_TOLERANCE as DEFAULT_MESH_TOLERANCE
from groovers.mesh_export import MESH_EXTENSIONS, exact_mesh, write_mesh
from groovers.maps import (
    DEFAULT_AO_SAMPLES,
    MAP_KINDS,
    MAX_AO_SAMPLES,
    MAX_MAP_SIZE,
    NORMAL_CONVENTIONS,
    Maps,
    map_files,
)
from groovers.maps import _bake_maps as _bake_maps_counted
from groovers.scene import (
    Camera,
    DirectionalLight,
    Plane,
    Profile,
    RenderSettings,
    Scene,
    Surface,
)

__all__ = ["EXIT_STATUS", "main"]

_PROG = "groovers"

#: What the exit codes mean; printed at the end of every command's ``--help``.
EXIT_STATUS: Final = """\
exit status:
  0  success
  1  the work itself failed (rendering on the GPU, or writing a file that had been checked)
  2  bad input: a usage error, a scene or SVG file that cannot be read or is invalid (the
     message names the field), an output path that cannot be written (checked before any
     work), or no GPU adapter (the message says how to get one)"""

#: Seconds of work before the progress bar appears.
_PROGRESS_DELAY = 1.0

#: The profile `import-svg` sweeps each stroke with by default: a V-groove across the unit
#: strip, half as deep as wide (scaled to each stroke's width unless --no-fit).
_DEFAULT_SVG_PROFILE: Final = ((-0.5, 0.0), (0.0, -0.5), (0.5, 0.0))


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


def _antialias(text: str) -> str | int:
    """``render --antialias``: "none", "auto", or a whole number n of samples per pixel side, as the
    scene file's ``render.antialias`` takes them (the core checks the range)."""
    mode: str | int = int(text) if text.strip().lstrip("+-").isdigit() else text
    try:
        _native.check_antialias(mode, "antialias")
    except SceneError as e:
        raise argparse.ArgumentTypeError(str(e).removeprefix("antialias: ")) from None
    return mode


def _map_size(text: str) -> int:
    n = _image_size(text)
    if n > MAX_MAP_SIZE:
        raise argparse.ArgumentTypeError(f"must be between 1 and {MAX_MAP_SIZE}, got {n}")
    return n


def _map_list(text: str) -> tuple[str, ...]:
    kinds = tuple(k.strip() for k in text.split(",") if k.strip())
    for kind in kinds:
        if kind not in MAP_KINDS:
            raise argparse.ArgumentTypeError(
                f"unknown map {kind!r}; expected some of {','.join(MAP_KINDS)}")
    if not kinds:
        raise argparse.ArgumentTypeError("expected at least one map")
    return kinds


def _ao_samples(text: str, lowest: int = 1) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number of rays, got {text!r}") from None
    if not lowest <= n <= MAX_AO_SAMPLES:
        raise argparse.ArgumentTypeError(f"must be between {lowest} and {MAX_AO_SAMPLES}, got {n}")
    return n


def _ao_samples_or_none(text: str) -> int:
    """``export-gltf --ao-samples``: as for bake-maps, but 0 (no occlusion) is allowed."""
    return _ao_samples(text, 0)


def _positive(text: str) -> float:
    value = _finite(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be positive, got {text!r}")
    return value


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


def _gltf_output(path: str) -> str:
    """``export-gltf -o``: a .glb or .gltf file."""
    if os.path.splitext(path)[1].lower() not in GLTF_EXTENSIONS:
        raise argparse.ArgumentTypeError(f"{path!r}: write the asset to a .glb or .gltf file")
    return path


def _mesh_output(path: str) -> str:
    """``export-mesh -o``: a .glb, .obj or .ply file."""
    if os.path.splitext(path)[1].lower() not in MESH_EXTENSIONS:
        raise argparse.ArgumentTypeError(
            f"{path!r}: write the mesh to a {', '.join(MESH_EXTENSIONS)} file")
    return path


def _scene_output(path: str) -> str:
    """``import-svg -o``: a scene file, which must be named ``.json``."""
    if os.path.splitext(path)[1].lower() != ".json":
        raise argparse.ArgumentTypeError(f"{path!r}: write the scene to a .json file")
    return path


def _finite(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not abs(x) < float("inf"):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text!r}")
    return x


def _svg_size(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (x > 0 and x < float("inf")):
        raise argparse.ArgumentTypeError(f"must be positive and finite, got {text!r}")
    return x


def _profile_points(text: str) -> Profile:
    """``--profile="-0.5,0 0,-0.5 0.5,0"``: the points of a profile, x,y pairs (with ``=``,
    as the value starts with a minus sign)."""
    points = []
    for pair in text.split():
        x, sep, y = pair.partition(",")
        try:
            points.append((float(x), float(y)))
        except ValueError:
            sep = ""
        if not sep:
            raise argparse.ArgumentTypeError(
                f"expected x,y pairs separated by spaces, e.g. '-0.5,0 0,-0.5 0.5,0', got {text!r}"
            )
    if len(points) < 2:
        raise argparse.ArgumentTypeError(f"a profile needs at least 2 points, got {text!r}")
    return Profile(points)


class _HelpFormatter(argparse.HelpFormatter):
    """Wraps descriptions as usual, but prints the exit codes as they are laid out."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        if text == EXIT_STATUS:
            return text
        return super()._fill_text(text, width, indent)


def _epilog(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """`parser` with the exit codes at the end of its --help."""
    parser.epilog = EXIT_STATUS
    parser.formatter_class = _HelpFormatter
    return parser


def _quiet(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "-q", "--quiet", action="store_true",
        help="print nothing but errors (no list of files written, no progress bar)",
    )


def _parser() -> argparse.ArgumentParser:
    from groovers import __version__

    parser = _epilog(argparse.ArgumentParser(
        prog=_PROG,
        description="Render path-based surface detail (Bosch & Patow) from scene v1 files.",
    ))
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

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
        help='"none" (one ray a pixel), "auto" (rays only where the pixel\'s footprint meets detail) '
             'or n: the mean of n x n rays a pixel (default: the scene\'s)',
    )
    r.add_argument("--backend", choices=BACKENDS, default="auto", help="wgpu backend (default: auto)")
    _quiet(r)

    i = _epilog(commands.add_parser(
        "info",
        help="bake a scene and show its grid and texture statistics",
        description="Bake SCENE.json's surface and print the grid size, segment counts and "
        "texture sizes.",
    ))
    i.add_argument("scene", metavar="SCENE.json", nargs="?", help="scene file (version 1)")
    i.add_argument("--json", action="store_true", help="print the statistics as JSON")
    i.add_argument("--adapter", action="store_true",
                   help="show the GPU adapter that rendering with --backend auto uses")

    b = _epilog(commands.add_parser(
        "bake-maps",
        help="bake height, normal, material, occlusion and curvature maps for engines",
        description="Bake SCENE.json's surface into maps seen from above and write them into "
        "DIR as NAME_height.exr (one float channel), NAME_height.png (16-bit), "
        "NAME_normal_gl.png (16-bit RGB; _dx with --normal directx), NAME_normal_gl.exr, "
        "NAME_material.png (index), NAME_material_id.png (colour ID, sRGB), NAME_ao.png, "
        "NAME_curvature.png and NAME_maps.json (docs/maps.md).",
    ))
    b.add_argument("scene", metavar="SCENE.json", help="scene file (version 1)")
    b.add_argument("-o", "--output", metavar="DIR", required=True,
                   help="folder to write the maps into (created if missing)")
    b.add_argument("--resolution", type=_map_size, default=2048, metavar="N",
                   help=f"texels on the surface's longer side, 1 to {MAX_MAP_SIZE} (default: 2048)")
    b.add_argument("--name", metavar="NAME",
                   help="prefix of every file name (default: the scene file's name without .json)")
    b.add_argument("--maps", type=_map_list, default=MAP_KINDS, metavar="LIST",
                   help=f"comma-separated maps to bake and write (default: {','.join(MAP_KINDS)})")
    b.add_argument("--normal", choices=tuple(NORMAL_CONVENTIONS), default="opengl",
                   help="normal-map convention: opengl (green up: Blender, glTF, Unity, Godot) or "
                   "directx (green down: Unreal); default: opengl")
    _occlusion_arguments(b, zero=None)
    b.add_argument("--mips", action="store_true",
                   help="also write each map's mip chain down to 1x1 (NAME_<map>_mip<k>.<ext>)")
    _quiet(b)

    _import_svg_parser(commands)
    _text_parser(commands)
    _export_gltf_parser(commands)
    _export_parser(commands)
    _export_mesh_parser(commands)

    return parser


def _occlusion_arguments(parser: argparse.ArgumentParser, zero: str | None) -> None:
    """``--ao-samples`` (from 1, or from 0 meaning `zero` where that is given) and
    ``--ao-distance``, for the commands that bake ambient occlusion."""
    lowest = "1" if zero is None else f"0 ({zero})"
    parser.add_argument("--ao-samples", type=_ao_samples if zero is None else _ao_samples_or_none,
                        default=DEFAULT_AO_SAMPLES, metavar="N",
                        help=f"ambient-occlusion rays a texel, {lowest} to {MAX_AO_SAMPLES} "
                        f"(default: {DEFAULT_AO_SAMPLES})")
    parser.add_argument("--ao-distance", type=_positive, metavar="D",
                        help="how far an occlusion ray looks, in texture units (default: 8 x "
                        "the surface's height range)")


def _import_svg_parser(commands: Any) -> None:
    """The ``import-svg`` subcommand's arguments."""
    points = " ".join(f"{x:g},{y:g}" for x, y in _DEFAULT_SVG_PROFILE)
    s = _epilog(commands.add_parser(
        "import-svg",
        help="make a scene file from the stroked shapes of an SVG drawing (e.g. Inkscape's)",
        description="Read DRAWING.svg (units, viewBox, transforms, groups; path, line, "
        "polyline, polygon, rect, circle and ellipse) and write a scene whose features are its "
        "stroked shapes, y flipped so that it appears as drawn, seen from above. By default "
        "every stroke is a V-groove exactly as wide as the stroke as drawn.",
    ))
    s.add_argument("svg", metavar="DRAWING.svg", help="the SVG file")
    s.add_argument("-o", "--output", type=_scene_output, metavar="SCENE.json", required=True,
                   help="the scene file to write")
    s.add_argument("--size", type=_svg_size, nargs="+", metavar="S",
                   help="the plane's size: SX SY, or one number for the longer side "
                   "(default: 1 on the longer side, the page's proportions)")
    s.add_argument("--profile", type=_profile_points, metavar="POINTS",
                   help=f"the profile of every stroke as x,y pairs, e.g. --profile='{points}' "
                   "(the default: a V-groove across the unit strip)")
    s.add_argument("--profiles", metavar="TABLE.json",
                   help='profiles by element: a JSON object of "#id", ".class" or "*" to '
                   '{"points": [[x, y], ...]} (an id or class of the element or of a group '
                   "around it; see Surface.from_svg_file)")
    s.add_argument("--no-fit", dest="fit", action="store_false",
                   help="use the profiles as given (texture units) instead of scaling each to "
                   "its stroke's width")
    _quiet(s)


def _text_parser(commands: Any) -> None:
    """The ``text`` subcommand's arguments."""
    from groovers.fonts import DEFAULT_FONT

    t = _epilog(commands.add_parser(
        "text",
        help="add carved text (a Hershey single-stroke font, or a .ttf/.otf file) to a scene",
        description="Lay TEXT out from U V (the first line's baseline) with capitals H high and "
        "add its strokes (a Hershey font) or outlines (a .ttf or .otf file, for a one-sided "
        "profile: the ink is on each path's left) to SCENE.json's surface as paths swept with "
        "the scene's profile NAME. Writes SCENE.json back, or OUT.json with -o. '\\n' in TEXT "
        "(as typed: backslash, n) starts a new line.",
    ))
    t.add_argument("scene", metavar="SCENE.json", help="scene file (version 1)")
    t.add_argument("text", metavar="TEXT", help="the text to carve")
    t.add_argument("--at", type=_finite, nargs=2, metavar=("U", "V"), required=True,
                   help="where the first line's baseline starts (texture units)")
    t.add_argument("--height", type=_svg_size, metavar="H", required=True,
                   help="the height of a capital letter (texture units)")
    t.add_argument("--profile", metavar="NAME", required=True,
                   help="a profile of the scene to sweep every stroke or outline with")
    t.add_argument("--font", default=DEFAULT_FONT, metavar="F",
                   help=f"a Hershey font ({DEFAULT_FONT}, rowmans, scripts, gothiceng, ...; see "
                   "groovers.fonts.hershey_fonts()) or a .ttf/.otf file "
                   f"(default: {DEFAULT_FONT})")
    t.add_argument("-o", "--output", type=_scene_output, metavar="OUT.json",
                   help="write the scene here instead of back to SCENE.json")
    t.add_argument("--material", metavar="M",
                   help="a material of the scene for the text (default: the base material)")
    t.add_argument("--spacing", type=_finite, default=0.0, metavar="S",
                   help="extra space after each character (texture units; default: 0)")
    t.add_argument("--line-spacing", type=_svg_size, metavar="L",
                   help="baseline to baseline (texture units; default: the font's)")
    t.add_argument("--align", choices=("left", "center", "right"), default="left",
                   help="which end (or the middle) of each line U V is (default: left)")
    t.add_argument("--angle", type=_finite, default=0.0, metavar="DEG",
                   help="turn the text about U V, degrees counter-clockwise (default: 0)")
    t.add_argument("--missing", choices=("error", "space"), default="error",
                   help="a character the font lacks: an error, or a gap (default: error)")
    _quiet(t)


def _export_gltf_parser(commands: Any) -> None:
    """The ``export-gltf`` subcommand's arguments."""
    g = _epilog(commands.add_parser(
        "export-gltf",
        help="write the plane and its baked maps as a glTF 2.0 asset (.glb or .gltf)",
        description="Bake SCENE.json's maps and write its plane as a glTF 2.0 asset: a quad "
        "(Y up: u -> +X, v -> -Z) with normals, tangents and UVs, and a PBR material whose "
        "base colour (sRGB), normal (OpenGL convention) and occlusion/roughness/metallic "
        "textures are embedded 8-bit PNGs (docs/gltf.md). ASSET.glb is binary glTF; "
        "ASSET.gltf is JSON with everything in a data: URI.",
    ))
    g.add_argument("scene", metavar="SCENE.json", help="scene file (version 1)")
    g.add_argument("-o", "--output", type=_gltf_output, metavar="ASSET.glb", required=True,
                   help="the file to write: .glb (binary) or .gltf (self-contained JSON)")
    g.add_argument("--resolution", type=_map_size, default=1024, metavar="N",
                   help=f"texels on the textures' longer side, 1 to {MAX_MAP_SIZE} "
                   "(default: 1024)")
    g.add_argument("--name", metavar="NAME",
                   help="the name of the node, mesh and material (default: the scene file's "
                   "name without .json)")
    _occlusion_arguments(g, zero="no occlusion texture")
    _quiet(g)


def _export_parser(commands: Any) -> None:
    """The ``export`` subcommand's arguments."""
    e = _epilog(commands.add_parser(
        "export",
        help="write the baked textures, the WGSL shader and a manifest for an engine",
        description="Bake SCENE.json and write, into the new folder DIR, grid.bin and data.bin "
        "(the grid and data textures' texels as uploaded, little-endian), groovers.wgsl (the "
        "one-pass renderer as one WGSL module, its header saying what to bind) and "
        "manifest.json (format versions, each file's size and SHA-256, the extents, the binding "
        "interface with byte offsets, the draw call, the scene's camera, lights and render "
        "settings): docs/export.md. The folder is written atomically.",
    ))
    e.add_argument("scene", metavar="SCENE.json", help="scene file (version 1)")
    e.add_argument("-o", "--output", metavar="DIR", required=True,
                   help="the folder to write (it must not exist, or be empty)")
    e.add_argument("--force", action="store_true",
                   help="replace DIR if it exists, and everything in it")
    _quiet(e)


def _export_mesh_parser(commands: Any) -> None:
    """The ``export-mesh`` subcommand's arguments."""
    m = _epilog(commands.add_parser(
        "export-mesh",
        help="write the exact mesh of the plane and its features (.glb, .obj or .ply)",
        description="Build the exact solid of SCENE.json's plane with every feature cut in or "
        "added on (swept profiles and booleans) and write it as a closed triangle mesh: .glb "
        "(Y up, one primitive per material), .obj (z up, geometry) or .ply (z up, face "
        "colours). Plane meshes only (docs/export-mesh.md).",
    ))
    m.add_argument("scene", metavar="SCENE.json", help="scene file (version 1)")
    m.add_argument("-o", "--output", type=_mesh_output, metavar="DETAIL.glb", required=True,
                   help="the file to write: .glb, .obj or .ply")
    m.add_argument("--tolerance", type=_positive, default=DEFAULT_MESH_TOLERANCE, metavar="T",
                   help="largest distance between the facets of a curved surface (a round cap, "
                   "a perturbed path's face) and the true surface, texture units "
                   f"(default: {DEFAULT_MESH_TOLERANCE:g})")
    _quiet(m)


def _check_file_output(path: str) -> None:
    """Raise a _Failure (exit 2) unless `path` can be written: its folder exists and is
    writable, and it is not itself a folder."""
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise _Failure(f"cannot write {path}: it is a folder", 2)
    if not os.path.isdir(folder):
        raise _Failure(f"cannot write {path}: no such folder {folder}", 2)
    if not os.access(folder, os.W_OK | os.X_OK):
        raise _Failure(f"cannot write {path}: the folder {folder} is not writable", 2)


def _check_outputs(paths: Sequence[str]) -> None:
    """Check every output file before any work starts; two outputs may not share a file."""
    seen: dict[str, str] = {}
    for path in paths:
        real = os.path.realpath(path)
        if real in seen:
            raise _Failure(f"{path} is given twice as an output (also as {seen[real]})", 2)
        seen[real] = path
        _check_file_output(path)


def _check_output_folder(folder: str, files: Sequence[str]) -> None:
    """A folder to write `files` into: an existing writable one (where none of them is a
    folder), or one that can be created (its nearest existing parent is a writable folder)."""
    if os.path.exists(folder):
        if not os.path.isdir(folder):
            raise _Failure(f"cannot write into {folder}: it is not a folder", 2)
        if not os.access(folder, os.W_OK | os.X_OK):
            raise _Failure(f"cannot write into {folder}: it is not writable", 2)
        for name in files:
            if os.path.isdir(os.path.join(folder, name)):
                raise _Failure(f"cannot write {os.path.join(folder, name)}: it is a folder", 2)
        return
    parent = os.path.dirname(os.path.abspath(folder))
    while not os.path.exists(parent):
        parent = os.path.dirname(parent)
    if not os.path.isdir(parent) or not os.access(parent, os.W_OK | os.X_OK):
        raise _Failure(f"cannot create {folder}: {parent} is not a writable folder", 2)


def _progress(args: argparse.Namespace, stages: int) -> Progress:
    """The progress bar of a command: on stderr, only where stderr is a terminal, never with
    --quiet."""
    enabled = not getattr(args, "quiet", False) and sys.stderr.isatty()
    return Progress(stages, enabled=enabled, file=sys.stderr, delay=_PROGRESS_DELAY)


def _say(args: argparse.Namespace, line: str) -> None:
    """Print a line of a command's report on stdout, unless --quiet."""
    if not getattr(args, "quiet", False):
        print(line)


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
          f"textures up to {a['max_texture_side']} texels a side; images up to "
          f"{a['max_image_pixels']} pixels)")


def _info(args: argparse.Namespace) -> int:
    if args.adapter:
        _adapter_info(args.json)
        if args.scene is None:
            return 0
    with _progress(args, 2) as progress:
        with progress.stage(f"reading {args.scene}"):
            scene = _load(args.scene)
        with progress.stage("baking"):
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


def _map_names(args: argparse.Namespace) -> tuple[str, list[str]]:
    """The file-name prefix and every file bake-maps may write (each mip level's too, as the
    level count is known only once the size is)."""
    name = _scene_name(args)
    try:
        files = map_files(name, maps=args.maps, normal=args.normal, levels=14 if args.mips else 1)
    except ValueError as e:
        raise _Failure(f"--name: {e}", 2) from None
    return name, files


def _bake_stage(args: argparse.Namespace, scene: Scene, progress: Progress, ao_samples: int) -> Maps:
    """Bake `scene`'s maps at ``--resolution`` (with `ao_samples` occlusion rays a texel, 0 for
    none, as far as ``--ao-distance``) as a stage of `progress` that shows the share of the
    occlusion done."""
    what = f"baking maps (occlusion: {ao_samples} rays a texel)" if ao_samples else "baking maps"
    ao_rows = _native.WorkCounter()

    def share() -> float | None:
        return ao_rows.done / ao_rows.total if ao_rows.total else None

    with progress.stage(what, measure=share):
        try:
            return _bake_maps_counted(scene, args.resolution, ao_samples=ao_samples,
                                      ao_distance=args.ao_distance, ao_progress=ao_rows)
        except (SceneError, ValueError) as e:
            raise _Failure(f"{args.scene}: {e}", 2) from None
        except GrooversError as e:
            raise _Failure(f"baking maps failed: {e}", 1) from None


def _baked_line(args: argparse.Namespace, maps: Maps) -> str:
    """The report's first line: what was baked, how long it took, the occlusion's rays."""
    rows, cols = maps.shape
    seconds = f" in {maps.seconds:.3g} s" if maps.seconds is not None else ""
    occlusion = f" (ambient occlusion: {maps.ao_samples} rays a texel)" if maps.ao_samples else ""
    return f"baked {cols}x{rows} maps of {args.scene}{seconds}{occlusion}"


def _scene_name(args: argparse.Namespace) -> str:
    """``--name``, or the scene file's name without .json."""
    if args.name is not None:
        return str(args.name)
    name = os.path.basename(str(args.scene))
    return name[:-5] if name.lower().endswith(".json") else name


def _bake_maps(args: argparse.Namespace) -> int:
    name, files = _map_names(args)
    _check_output_folder(args.output, files)
    ao = "ao" in args.maps
    with _progress(args, 3) as progress:
        with progress.stage(f"reading {args.scene}"):
            scene = _load(args.scene)
        maps = _bake_stage(args, scene, progress, args.ao_samples if ao else 0)
        with progress.stage("writing" + (" (and mip chains)" if args.mips else "")):
            try:
                paths = maps.save(args.output, name, maps=args.maps, normal=args.normal,
                                  mips=args.mips)
            except (OSError, GrooversError) as e:
                detail = e.strerror if isinstance(e, OSError) and e.strerror else str(e)
                raise _Failure(f"cannot write the maps to {args.output}: {detail}", 1) from None
    _say(args, _baked_line(args, maps))
    for path in paths.values():
        _say(args, f"wrote {path}")
    lo, hi = maps.h_range
    if "height" in args.maps:
        _say(args, f"{name}_height.png: h = {lo:.6g} + {hi - lo:.6g} * value / 65535 (h_min "
             f"{lo:.6g} -> 0, h_max {hi:.6g} -> 65535)")
    if "normal" in args.maps:
        green = "+y = +v: green up" if args.normal == "opengl" else "+y = -v: green down"
        _say(args, f"normals: tangent space, {args.normal} convention (+x = +u, {green}), "
             "n = value / 65535 * 2 - 1")
    return 0


def _export_gltf(args: argparse.Namespace) -> int:
    _check_outputs([args.output])
    name = _scene_name(args)
    if not name.strip():
        raise _Failure("--name: expected a non-empty name", 2)
    with _progress(args, 4) as progress:
        with progress.stage(f"reading {args.scene}"):
            scene = _load(args.scene)
        maps = _bake_stage(args, scene, progress, args.ao_samples)
        with progress.stage("making the glTF document"):
            document = gltf_document(scene, maps, name=name)
        with progress.stage("writing"):
            try:
                write_gltf(document, args.output)
            except OSError as e:
                raise _Failure(f"cannot write {args.output}: {e.strerror or e}", 1) from None
    rows, cols = maps.shape
    kind = "binary glTF" if args.output.lower().endswith(".glb") else "glTF JSON"
    textures = "base colour, normal, occlusion/roughness/metallic" if maps.ao is not None else \
        "base colour, normal, roughness/metallic"
    _say(args, _baked_line(args, maps))
    _say(args, f"wrote {args.output} ({kind} 2.0: the {scene.mesh.size[0]:.6g} x "
         f"{scene.mesh.size[1]:.6g} plane, {cols}x{rows} textures: {textures})")
    return 0


def _check_export_folder(folder: str, force: bool) -> None:
    """Raise a _Failure (exit 2) unless an export can be written as `folder`: the core's rules
    (absent, or an empty folder, or any folder with --force; its parent exists), and the parent,
    where the export is staged, writable."""
    try:
        _native.check_export_target(folder, force)
    except OSError as e:
        raise _Failure(str(e).replace("force=True / --force", "--force"), 2) from None
    parent = os.path.dirname(os.path.abspath(folder))
    if not os.access(parent, os.W_OK | os.X_OK):
        raise _Failure(f"cannot export to {folder}: the folder {parent} is not writable", 2)


def _export(args: argparse.Namespace) -> int:
    _check_export_folder(args.output, args.force)
    with _progress(args, 2) as progress:
        with progress.stage(f"reading {args.scene}"):
            scene = _load(args.scene)
        with progress.stage("baking and writing"):
            try:
                done = export(scene, args.output, force=args.force)
            except OSError as e:
                raise _Failure(str(e), 1) from None
            except SceneError as e:
                raise _Failure(f"{args.scene}: {e}", 2) from None
            except GrooversError as e:
                raise _Failure(f"exporting failed: {e}", 1) from None
    _say(args, f"exported {args.scene} in {done.seconds:.3g} s")
    for path, size in zip(done.paths(), done.files.values()):
        _say(args, f"wrote {path}: {_bytes(size)}")
    return 0


def _export_mesh(args: argparse.Namespace) -> int:
    _check_outputs([args.output])
    with _progress(args, 3) as progress:
        with progress.stage(f"reading {args.scene}"):
            scene = _load(args.scene)
        with progress.stage("building the mesh"):
            try:
                mesh = exact_mesh(scene, args.tolerance)
            except ValueError as e:  # not a plane
                raise _Failure(f"{args.scene}: {e}", 2) from None
        with progress.stage("writing"):
            try:
                write_mesh(mesh, args.output)
            except OSError as e:
                raise _Failure(f"cannot write {args.output}: {e.strerror or e}", 1) from None
    used = len(set(mesh.face_material.tolist()))
    _say(args, f"wrote {args.output} ({len(mesh.faces)} triangles, {len(mesh.vertices)} "
         f"vertices, {used} materials; curved surfaces within {args.tolerance:g})")
    return 0


def _svg_profiles(args: argparse.Namespace) -> Profile | dict[str, Profile]:
    """The profile (or table) that --profile / --profiles give, or the default V-groove."""
    if args.profiles is None:
        return args.profile if args.profile is not None else Profile(_DEFAULT_SVG_PROFILE)
    if args.profile is not None:
        raise _Failure("give --profile or --profiles, not both", 2)
    try:
        with open(args.profiles, encoding="utf-8") as f:
            table = json.load(f)
    except OSError as e:
        raise _Failure(f"cannot read {args.profiles}: {e.strerror or e}", 2) from None
    except ValueError as e:  # JSONDecodeError and UnicodeDecodeError
        raise _Failure(f"{args.profiles}: not a JSON file ({e})", 2) from None
    if not isinstance(table, dict) or not table:
        raise _Failure(f'{args.profiles}: expected an object of "#id", ".class" or "*" to '
                       'profiles', 2)
    out: dict[str, Profile] = {}
    for key, value in table.items():
        if not isinstance(value, dict) or set(value) - {"points", "facet_materials"} \
                or "points" not in value:
            raise _Failure(f'{args.profiles}: {key}: expected {{"points": [[x, y], ...]}}', 2)
        try:
            out[key] = Profile(value["points"], value.get("facet_materials"))
        except (TypeError, ValueError) as e:
            raise _Failure(f"{args.profiles}: {key}: {e}", 2) from None
    return out


def _svg_scene(surface: Surface, size: tuple[float, float]) -> Scene:
    """The surface on a plane of `size`, seen from straight above with v up the image (so the
    drawing appears as drawn) and lit from the upper left, 800 pixels on the longer side."""
    sx, sy = size
    longer = max(sx, sy)
    width, height = (800, max(1, round(800 * sy / sx))) if sx >= sy else (
        max(1, round(800 * sx / sy)), 800)
    return Scene(
        camera=Camera(eye=(sx / 2, sy / 2, 2 * longer), target=(sx / 2, sy / 2, 0.0),
                      up=(0.0, 1.0, 0.0), projection="orthographic",
                      ortho_height=1.05 * sy),
        surface=surface,
        lights=[DirectionalLight((-0.4, 0.5, 0.75))],
        ambient=(0.15, 0.15, 0.15),
        mesh=Plane(size),
        render=RenderSettings(width, height),
    )


def _import_svg(args: argparse.Namespace) -> int:
    from groovers.svg import read_svg

    _check_outputs([args.output])
    if args.size is not None and len(args.size) > 2:
        raise _Failure("--size: give SX SY, or one number for the longer side", 2)
    size = None if args.size is None else (args.size[0] if len(args.size) == 1 else args.size)
    profiles = _svg_profiles(args)
    with _progress(args, 2) as progress:
        with progress.stage(f"reading {args.svg}"):
            try:
                drawing = read_svg(args.svg, size)
                surface = Surface._from_drawing(
                    drawing, args.svg, profiles, fit_stroke_width=args.fit, materials=None,
                    base_material=None, material=None, cap="round", tolerance=None)
            except OSError as e:
                raise _Failure(f"cannot read {args.svg}: {e.strerror or e}", 2) from None
            except ValueError as e:  # not SVG, no page size, a stroke no profile matches
                raise _Failure(str(e), 2) from None
            if not surface.paths:
                raise _Failure(f"{args.svg}: no stroked shapes to make features of", 2)
            try:
                scene = _svg_scene(surface, drawing.size)
            except SceneError as e:  # e.g. a profile that crosses itself
                raise _Failure(f"{args.svg}: {e}", 2) from None
        with progress.stage("writing"):
            try:
                scene.to_json(args.output)
            except OSError as e:
                raise _Failure(f"cannot write {args.output}: {e.strerror or e}", 1) from None
    sx, sy = drawing.size
    _say(args, f"wrote {args.output} ({len(surface.paths)} paths from {args.svg} on a "
         f"{sx:.6g} x {sy:.6g} plane)")
    return 0


def _text(args: argparse.Namespace) -> int:
    from groovers.fonts import text

    output = args.scene if args.output is None else args.output
    _check_outputs([output])
    scene = _load(args.scene)
    if args.profile not in scene.surface.profiles:
        have = ", ".join(repr(k) for k in scene.surface.profiles) or "none"
        raise _Failure(f"--profile: {args.scene} has no profile {args.profile!r} (it has "
                       f"{have})", 2)
    if args.material is not None and args.material not in scene.surface.materials:
        have = ", ".join(repr(k) for k in scene.surface.materials)
        raise _Failure(f"--material: {args.scene} has no material {args.material!r} (it has "
                       f"{have})", 2)
    try:
        paths = text(args.text.replace("\\n", "\n"), at=args.at, height=args.height,
                     profile=args.profile, font=args.font, material=args.material,
                     spacing=args.spacing, line_spacing=args.line_spacing, align=args.align,
                     angle_deg=args.angle, missing=args.missing)
    except OSError as e:
        raise _Failure(f"cannot read {args.font}: {e.strerror or e}", 2) from None
    except ValueError as e:  # an unknown font or character
        raise _Failure(str(e).replace("pass missing='space'", "give --missing space"), 2) from None
    if not paths:
        raise _Failure(f"TEXT {args.text!r} has nothing to carve (only spaces)", 2)
    surface = dataclasses.replace(scene.surface, paths=(*scene.surface.paths, *paths))
    try:
        scene = dataclasses.replace(scene, surface=surface)
    except SceneError as e:  # e.g. a stroke too short for the plane's precision
        raise _Failure(f"{args.scene}: {e}", 2) from None
    try:
        scene.to_json(output)
    except OSError as e:
        raise _Failure(f"cannot write {output}: {e.strerror or e}", 1) from None
    _say(args, f"wrote {output} ({len(paths)} paths of text in {args.font} added to "
         f"{args.scene})")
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
    if args.command == "info" and args.scene is None and not args.adapter:
        parser.error("info: give SCENE.json, or --adapter")
    try:
        if args.command == "render":
            return _render(args)
        if args.command == "bake-maps":
            return _bake_maps(args)
        if args.command == "import-svg":
            return _import_svg(args)
        if args.command == "text":
            return _text(args)
        if args.command == "export-gltf":
            return _export_gltf(args)
        if args.command == "export":
            return _export(args)
        if args.command == "export-mesh":
            return _export_mesh(args)
        return _info(args)
    except _Failure as e:
        _error(str(e))
        return e.code


def _exit() -> NoReturn:  # pragma: no cover - `python -m groovers.cli`
    sys.exit(main())


if __name__ == "__main__":  # pragma: no cover
    _exit()
