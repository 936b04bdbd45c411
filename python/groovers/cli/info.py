"""``groovers info``: what a scene's bake holds, and the GPU adapter."""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable
from typing import Any

from groovers._render import adapter, info
from groovers.cli._common import _Failure, _bytes, _epilog, _load, _progress
from groovers.errors import NoAdapterError, SceneError


def add_parsers(commands: Any) -> None:
    """The ``info`` subcommand's arguments."""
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


def check(parser: argparse.ArgumentParser, args: argparse.Namespace) -> None:
    """Usage errors argparse cannot see: info about nothing."""
    if args.scene is None and not args.adapter:
        parser.error("info: give SCENE.json, or --adapter")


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



#: The commands of this module, by name.
COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {"info": _info}
