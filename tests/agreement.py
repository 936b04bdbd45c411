"""Comparison of a render against the ground-truth tracer, AOV by AOV (docs/testing.md).

Tolerances (stated once, here): a pixel agrees in position when |Δu|, |Δv| and |Δh| are all
≤ 1e-3 texture units and both hit or both miss; in material when the indices are equal; in normal
when every component is within 1e-3; in colour when every channel is within 2 of 255 (the shader
computes in f32 and the GPU rounds its unorm target, the tracer in f64). Only pixels away from
discontinuities count: the tracer's `discontinuity_mask` (radius 1), which includes shadow edges.

Features are often a small part of an image, so agreement is also reported over the compared
pixels where the tracer sees a feature (not the bare base: `surface_id` ≠ 0), where a wrong
cap or join cannot hide among many correct base pixels.

The mask leaves out every pixel of a thin wall (all its pixels lie next to an edge), so shading
is also held pixel by pixel where the renderer hit, masked or not: its colour against the
tracer's shading of the renderer's own hit (`groundtruth.shade_hits`: the renderer's point,
normal and material, the tracer's lights and shadow rays), within the same 2 levels
(`shading_agreement`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

POSITION_TOL = 1e-3
NORMAL_TOL = 1e-3
COLOR_TOL = 2


@dataclass(frozen=True)
class Agreement:
    """Fractions of the compared pixels that agree, per AOV."""

    compared: int
    position: float
    material: float
    normal: float
    color: float
    #: Compared pixels where the tracer sees a feature.
    feature_pixels: int
    #: Fraction of those that agree in position, material and normal at once.
    feature: float

    def as_dict(self) -> dict[str, float]:
        return {"compared": self.compared, "position": self.position, "material": self.material,
                "normal": self.normal, "color": self.color, "feature_pixels": self.feature_pixels,
                "feature": self.feature}


def compare(render: dict[str, np.ndarray], truth: dict[str, np.ndarray]) -> Agreement:
    """How far `render` (groovers' AOVs) agrees with `truth` (groundtruth.trace's)."""
    from groundtruth import discontinuity_mask

    keep = ~discontinuity_mask(truth, radius=1)
    n = int(keep.sum())
    hit_r = render["material"] >= 0
    hit_t = truth["material"] >= 0
    same_hit = hit_r == hit_t
    dpos = np.abs(render["position"][..., :3] - truth["position"][..., :3]).max(axis=-1)
    dnrm = np.abs(render["normal"][..., :3] - truth["normal"][..., :3]).max(axis=-1)
    dcol = _colour_difference(render["color"], truth["color"])
    frac = lambda ok: float((ok & keep).sum()) / max(n, 1)  # noqa: E731
    pos_ok = same_hit & (dpos <= POSITION_TOL)
    nrm_ok = same_hit & (dnrm <= NORMAL_TOL)
    mat_ok = render["material"] == truth["material"]
    feature = keep & hit_t & (truth["surface_id"] != 0)
    nf = int(feature.sum())
    return Agreement(
        compared=n,
        position=frac(pos_ok),
        material=frac(mat_ok),
        normal=frac(nrm_ok),
        color=frac(dcol <= COLOR_TOL),
        feature_pixels=nf,
        feature=float((feature & pos_ok & nrm_ok & mat_ok).sum()) / max(nf, 1),
    )


def shading_agreement(color: np.ndarray, shaded: np.ndarray, held: np.ndarray) -> float:
    """The fraction of the pixels `held` (those `groundtruth.shade_hits` holds for) whose
    colour `color` (H, W, ≥ 3) is within COLOR_TOL in every channel of `shaded`, the tracer's
    shading of the same hits."""
    d = _colour_difference(color[..., :3], shaded[..., :3])
    return float(((d <= COLOR_TOL) & held).sum()) / max(int(held.sum()), 1)


def _colour_difference(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Per pixel, the largest difference in any channel of two uint8 images."""
    return np.abs(a.astype(int) - b.astype(int)).max(axis=-1)
