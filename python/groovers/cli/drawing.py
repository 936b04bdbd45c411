"""``groovers import-svg`` (a scene from the stroked shapes of an SVG drawing) and ``groovers
text`` (carved text added to a scene)."""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
from collections.abc import Callable
from typing import Any, Final

from groovers.cli._common import (
    _Failure,
    _check_outputs,
    _epilog,
    _finite,
    _load,
    _progress,
    _quiet,
    _say,
    _svg_size,
)
from groovers.errors import SceneError
from groovers.scene import Camera, DirectionalLight, Plane, Profile, RenderSettings, Scene, Surface


def add_parsers(commands: Any) -> None:
    """The ``import-svg`` and ``text`` subcommands' arguments."""
    _import_svg_parser(commands)
    _text_parser(commands)


#: The profile `import-svg` sweeps each stroke with by default: a V-groove across the unit
#: strip, half as deep as wide (scaled to each stroke's width unless --no-fit).
_DEFAULT_SVG_PROFILE: Final = ((-0.5, 0.0), (0.0, -0.5), (0.5, 0.0))


def _scene_output(path: str) -> str:
    """``import-svg -o``: a scene file, which must be named ``.json``."""
    if os.path.splitext(path)[1].lower() != ".json":
        raise argparse.ArgumentTypeError(f"{path!r}: write the scene to a .json file")
    return path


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



#: The commands of this module, by name.
COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    "import-svg": _import_svg,
    "text": _text,
}
