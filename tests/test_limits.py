"""Resource limits are checked before work (issue 14): refused inputs name the field and the
limit, and the peak memory of a process refusing them stays under 256 MiB (measured in a fresh
subprocess each: its VmHWM on Linux, since getrusage's ru_maxrss survives exec and would count
the pytest process it was forked from; getrusage elsewhere)."""

from __future__ import annotations

import copy
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import groovers
from groovers import _render as render_module
from conftest import MINIMAL

HERE = Path(__file__).resolve().parent
PEAK_LIMIT_MIB = 256

_WIDE = {
    "profiles": {"w": {"points": [[-1, 0], [0, -0.01], [1, 0]]}},
    "paths": [{"points": [[0, 0.15 * k], [1, 0.15 * k]], "profile": "w"} for k in range(1, 6)],
    "grid": [4096, 4096],
}

REFUSED = {
    "grid 16384 x 16384": ("groovers.info(scene(grid=[16384, 16384]))", "surface.grid"),
    "5 plane-wide paths on 4096 x 4096": (f"groovers.info(scene(**{_WIDE!r}))", "surface.paths"),
    "render 16384 x 16384": ("groovers.render(scene(), 16384, 16384)", "width x height"),
    "maps 16384": ("groovers.bake_maps(scene(), 16384)", "resolution"),
}


def _peak(call: str) -> tuple[float, str]:
    script = textwrap.dedent(f"""
        import copy, resource, sys
        sys.path.insert(0, {str(HERE)!r})
        import groovers
        from conftest import MINIMAL
        def scene(**surface):
            d = copy.deepcopy(MINIMAL)
            d["surface"].update(surface)
            return d
        try:
            {call}
            print("accepted")
        except (groovers.SceneError, ValueError) as e:
            print(f"{{type(e).__name__}}: {{e}}")
        try:
            with open("/proc/self/status") as f:
                hwm = [line for line in f if line.startswith("VmHWM:")][0]
            print(int(hwm.split()[1]) / 1024)
        except OSError:
            print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=120, check=True)
    message, peak = done.stdout.strip().splitlines()[-2:]
    return float(peak), message


@pytest.mark.parametrize("name", list(REFUSED))
def test_refused_inputs_stay_under_the_memory_limit(name: str) -> None:
    call, field = REFUSED[name]
    peak, message = _peak(call)
    assert field in message and "accepted" not in message, message
    assert peak < PEAK_LIMIT_MIB, f"{name}: peak {peak:.0f} MiB ({message})"


def test_the_largest_grid_is_accepted() -> None:
    d = copy.deepcopy(MINIMAL)
    d["surface"]["grid"] = [4096, 4096]
    groovers.Scene.from_dict(d)
    d["surface"]["grid"] = [16384, 1024]
    groovers.Scene.from_dict(d)
    d["surface"]["grid"] = [16384, 1025]
    with pytest.raises(groovers.SceneError, match=r"^surface.grid: .*2\^24"):
        groovers.Scene.from_dict(d)


def test_an_image_beyond_the_adapters_buffers_is_refused_before_work() -> None:
    """The adapter's largest buffer bounds a frame (16 bytes a pixel for position and normal);
    asking for one pixel more is a ValueError naming the bound, not a GPU validation error."""
    a = groovers.adapter()
    most = int(a["max_image_pixels"])
    assert 0 < most <= render_module.MAX_IMAGE_PIXELS
    if most == render_module.MAX_IMAGE_PIXELS:
        pytest.skip("this adapter's buffers hold MAX_IMAGE_PIXELS")
    w = min(int(a["max_texture_side"]), groovers.MAX_IMAGE_SIZE)
    h = most // w + 1
    assert w * h <= render_module.MAX_IMAGE_PIXELS
    with pytest.raises(ValueError, match=rf"at most {most} pixels on this adapter"):
        groovers.render(MINIMAL, w, h)
