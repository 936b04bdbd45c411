"""What the ``groovers`` commands share: the exit codes, the failure they exit with, argument
types used by several commands, the checks of output paths made before any work, progress bars
and the report on stdout, and reading a scene file."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from typing import Final

from groovers._progress import Progress
from groovers._render import MAX_IMAGE_SIZE
from groovers.errors import SceneError
from groovers.scene import Scene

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


def _finite(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not abs(x) < float("inf"):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text!r}")
    return x


def _positive(text: str) -> float:
    value = _finite(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be positive, got {text!r}")
    return value


def _svg_size(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (x > 0 and x < float("inf")):
        raise argparse.ArgumentTypeError(f"must be positive and finite, got {text!r}")
    return x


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


def _bytes(n: int) -> str:
    size = float(n)
    for unit in ("bytes", "KiB", "MiB", "GiB"):
        if size < 1024 or unit == "GiB":
            return f"{n} bytes" if unit == "bytes" else f"{size:.1f} {unit} ({n} bytes)"
        size /= 1024
    raise AssertionError("unreachable")  # pragma: no cover


def _scene_name(args: argparse.Namespace) -> str:
    """``--name``, or the scene file's name without .json."""
    if args.name is not None:
        return str(args.name)
    name = os.path.basename(str(args.scene))
    return name[:-5] if name.lower().endswith(".json") else name
