"""``groovers bake-maps`` (height, normal, material, occlusion and curvature maps for engines)
and ``groovers export-gltf`` (the plane and those maps as a glTF 2.0 asset)."""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable
from typing import Any

from groovers import _native
from groovers._progress import Progress
from groovers.cli._common import (
    _Failure,
    _check_output_folder,
    _check_outputs,
    _epilog,
    _image_size,
    _load,
    _positive,
    _progress,
    _quiet,
    _say,
    _scene_name,
)
from groovers.errors import GrooversError, SceneError
from groovers.gltf import GLTF_EXTENSIONS, gltf_document, write_gltf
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
from groovers.scene import Plane, Scene


def add_parsers(commands: Any) -> None:
    """The ``bake-maps`` and ``export-gltf`` subcommands' arguments."""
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
    _export_gltf_parser(commands)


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


def _gltf_output(path: str) -> str:
    """``export-gltf -o``: a .glb or .gltf file."""
    if os.path.splitext(path)[1].lower() not in GLTF_EXTENSIONS:
        raise argparse.ArgumentTypeError(f"{path!r}: write the asset to a .glb or .gltf file")
    return path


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
    # gltf_document made a document of a plane only (it refuses other meshes).
    sx, sy = scene.mesh.size if isinstance(scene.mesh, Plane) else (0.0, 0.0)
    _say(args, f"wrote {args.output} ({kind} 2.0: the {sx:.6g} x {sy:.6g} plane, {cols}x{rows} "
         f"textures: {textures})")
    return 0



#: The commands of this module, by name.
COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    "bake-maps": _bake_maps,
    "export-gltf": _export_gltf,
}
