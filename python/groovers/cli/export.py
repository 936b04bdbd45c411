"""``groovers export`` (the technique itself for an engine: textures, WGSL, manifest) and
``groovers export-mesh`` (the exact triangle mesh of the detail)."""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable
from typing import Any

from groovers import _native
from groovers._export import export
from groovers.cli._common import (
    _Failure,
    _bytes,
    _check_outputs,
    _epilog,
    _load,
    _positive,
    _progress,
    _quiet,
    _say,
)
from groovers.errors import GrooversError, SceneError
from groovers.mesh_export import DEFAULT_TOLERANCE as DEFAULT_MESH_TOLERANCE
from groovers.mesh_export import MESH_EXTENSIONS, exact_mesh, write_mesh


def add_parsers(commands: Any) -> None:
    """The ``export`` and ``export-mesh`` subcommands' arguments."""
    _export_parser(commands)
    _export_mesh_parser(commands)


def _mesh_output(path: str) -> str:
    """``export-mesh -o``: a .glb, .obj or .ply file."""
    if os.path.splitext(path)[1].lower() not in MESH_EXTENSIONS:
        raise argparse.ArgumentTypeError(
            f"{path!r}: write the mesh to a {', '.join(MESH_EXTENSIONS)} file")
    return path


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



#: The commands of this module, by name.
COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    "export": _export,
    "export-mesh": _export_mesh,
}
