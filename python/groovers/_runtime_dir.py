"""A private ``XDG_RUNTIME_DIR`` for processes that have none.

Creating a wgpu instance loads the Vulkan drivers, and Mesa's window-system code (lavapipe's
included) probes for a Wayland display through libwayland-client, which prints ``error:
XDG_RUNTIME_DIR is invalid or not set in the environment.`` on stderr when the variable is unset
or not an absolute path (as in containers, CI and cron jobs). groovers renders offscreen and
needs no display, so where the variable is missing it points it at an empty folder of its own:
made by :func:`tempfile.mkdtemp` (mode 0700, a fresh unpredictable name, so no other user can
place a socket in it) and removed when the process exits.

This runs when :mod:`groovers` is imported, before the native module can create an instance.
"""

from __future__ import annotations

import atexit
import os
import shutil
import sys
import tempfile
from typing import Final

__all__ = ["ensure_runtime_dir"]

_VAR: Final = "XDG_RUNTIME_DIR"


def ensure_runtime_dir() -> str | None:
    """Point ``XDG_RUNTIME_DIR`` at a private temporary folder if it is unset or not absolute.

    Returns the folder made, or None when the environment already had a usable value (or on
    Windows and macOS, whose drivers do not read it). The folder is removed at exit.
    (tests/test_cli_output.py checks the folder's mode and that it goes with the process.)
    """
    if sys.platform in ("win32", "darwin"):
        return None
    current = os.environ.get(_VAR, "")
    if current.startswith("/"):
        return None  # libwayland accepts any absolute path; a wrong one is the user's setting
    folder = tempfile.mkdtemp(prefix="groovers-runtime-")
    os.environ[_VAR] = folder
    atexit.register(shutil.rmtree, folder, ignore_errors=True)
    return folder
