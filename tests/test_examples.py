"""Every scene in examples/ is valid and renders (small), showing its features."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import groovers

EXAMPLES = sorted((Path(__file__).resolve().parent.parent / "examples").glob("*.json"))


def test_there_are_examples() -> None:
    assert len(EXAMPLES) >= 6


@pytest.mark.gpu
@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_example_renders(path: Path) -> None:
    frame = groovers.render(path, 96, 72, aovs=("color", "position"))
    hit = frame.position[..., 3] == 1
    assert hit.mean() > 0.3, "the surface fills much of the view"
    assert np.any(np.abs(frame.position[..., 2][hit]) > 1e-3), "features are seen"
