"""Thread safety (issue 14): render, bake_maps and info from many threads, cold and warm
surfaces mixed, never deadlock and give the serial runs' results.

Before the fix, four threads rendering cold surfaces hung in 4 runs of 9: the renderer's
upload cache lock was held across the GIL's release for the upload, while another thread held
the GIL and waited for that lock. The mix runs in a subprocess under a timeout, so a deadlock
fails the test instead of hanging CI.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.gpu

HERE = Path(__file__).resolve().parent


def test_a_mix_from_many_threads_matches_serial_runs() -> None:
    env = dict(os.environ, PYTHONPATH=str(HERE))
    try:
        done = subprocess.run(
            [sys.executable, str(HERE / "threads_mix.py"), "8", "8"],
            capture_output=True, text=True, timeout=150, env=env,
        )
    except subprocess.TimeoutExpired as e:
        pytest.fail(f"the threads did not finish in 150 s (a deadlock?): {e.stderr!r}")
    assert done.returncode == 0, done.stderr[-3000:]
    assert done.stdout.startswith("ok 8 96"), done.stdout
