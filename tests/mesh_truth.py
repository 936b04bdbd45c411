"""Real geometry for the mesh tests (issue 10 item 4): the built-in cylinder's side and sphere
displaced by the exact height function and ray-marched in the world, with no tangent plane.

A world point p is solid when texture point (u(p), v(p), d(p) / s(p)) is, by groundtruth's rules
(docs/semantics.md), where (u, v) is the base surface's parametrisation at the foot of p
(docs/scene-format.md "Mesh": u = r·φ, v = z + H/2 on the cylinder; u = r·φ, v = r·θ from the
south pole on the sphere), d the distance from the base surface along its normal, and s the
height scale there: the mean of |∂P/∂u| and |∂P/∂v| (1 on the cylinder's side, (sin θ + 1) / 2
on the sphere). Analytic surfaces in f64, not the renderer's triangles or tangent frames.

The cylinder's caps are flat and bare here (no features): rays that meet them are marked, and
the tests leave them out.
"""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np

import groundtruth

#: Bisection steps after the march brackets the first solid point.
BISECTIONS = 40


def _extent(mesh: dict[str, Any]) -> tuple[float, float]:
    r = float(mesh["radius"])
    if mesh["type"] == "sphere":
        return 2 * math.pi * r, math.pi * r
    return 2 * math.pi * r + 4 * r, max(float(mesh["height"]), 2 * r)


def _texture(mesh: dict[str, Any], p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(texture points (N, 3), on a cap (N,)) of world points p (N, 3)."""
    r = float(mesh["radius"])
    phi = np.mod(np.arctan2(p[:, 1], p[:, 0]), 2 * math.pi)
    if mesh["type"] == "sphere":
        rho = np.linalg.norm(p, axis=1)
        theta = np.arccos(np.clip(-p[:, 2] / np.maximum(rho, 1e-300), -1, 1))
        scale = (np.sin(theta) + 1) / 2
        x = np.column_stack([r * phi, r * theta, (rho - r) / scale])
        return x, np.zeros(len(p), bool)
    half = float(mesh["height"]) / 2
    rho = np.hypot(p[:, 0], p[:, 1])
    x = np.column_stack([r * phi, p[:, 2] + half, rho - r])
    return x, np.abs(p[:, 2]) > half


def _slab(scene: dict[str, Any]) -> tuple[float, float]:
    ys = [0.0] + [float(q[1]) for prof in scene["surface"].get("profiles", {}).values()
                  for q in prof["points"]]
    return min(ys), max(ys)


def _bounds(mesh: dict[str, Any], o: np.ndarray, d: np.ndarray, outer: float
            ) -> tuple[np.ndarray, np.ndarray]:
    """Each ray's parameter range inside the mesh's bounding solid of radius `outer`."""
    if mesh["type"] == "sphere":
        b = np.einsum("ij,ij->i", o, d)
        c = np.einsum("ij,ij->i", o, o) - outer * outer
        disc = b * b - c
        root = np.sqrt(np.maximum(disc, 0))
        lo, hi = -b - root, -b + root
        return np.where(disc > 0, lo, np.inf), np.where(disc > 0, hi, -np.inf)
    a = d[:, 0] ** 2 + d[:, 1] ** 2
    b = o[:, 0] * d[:, 0] + o[:, 1] * d[:, 1]
    c = o[:, 0] ** 2 + o[:, 1] ** 2 - outer * outer
    disc = b * b - a * c
    root = np.sqrt(np.maximum(disc, 0))
    lo = (-b - root) / np.maximum(a, 1e-300)
    hi = (-b + root) / np.maximum(a, 1e-300)
    # Clipped to the slab of z the cylinder (and its caps' margin) spans.
    half = float(mesh["height"]) / 2 + outer - float(mesh["radius"])
    dz = np.where(np.abs(d[:, 2]) < 1e-300, 1e-300, d[:, 2])
    za, zb = (-half - o[:, 2]) / dz, (half - o[:, 2]) / dz
    lo = np.maximum(lo, np.minimum(za, zb))
    hi = np.minimum(hi, np.maximum(za, zb))
    ok = (disc > 0) & (a > 1e-300) & (lo < hi)
    return np.where(ok, lo, np.inf), np.where(ok, hi, -np.inf)


def trace(scene: dict[str, Any], width: int, height: int, step: float) -> dict[str, np.ndarray]:
    """The displaced mesh of `scene` (a cylinder or a sphere) seen through each pixel's central
    ray: "position" (H, W, 4), the hit's texture point and 1 (zeros on a miss); "hit", "cap"
    (H, W) bools; "depth" (H, W), the distance along the ray (inf on a miss); "cos" (H, W), the
    cosine between the ray and the base surface's normal at the hit. Marched in steps of `step`
    (world units), then bisected."""
    mesh = scene["mesh"]
    plane = copy.deepcopy(scene)
    plane["mesh"] = {"type": "plane", "size": list(_extent(mesh))}
    surface = groundtruth._Surface(plane)
    h_lo, h_hi = _slab(scene)
    r = float(mesh["radius"])
    outer = r + max(h_hi, 0.0) + 4 * step

    def solid(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        x, cap = _texture(mesh, p)
        inside = surface.solid(x) & ~cap
        if mesh["type"] == "cylinder":
            # The caps: flat and bare, solid within the radius and the height.
            half = float(mesh["height"]) / 2
            in_cap = cap & (np.hypot(p[:, 0], p[:, 1]) <= r) & (np.abs(p[:, 2]) <= half)
            inside |= in_cap
        return inside, cap

    o, d = groundtruth._camera_rays(scene["camera"], width, height)
    lo, hi = _bounds(mesh, o, d, outer)
    n = len(o)
    t_hit = np.full(n, np.inf)
    active = np.flatnonzero(np.isfinite(lo))
    t = lo.copy()
    while active.size:
        p = o[active] + d[active] * t[active, None]
        inside, _ = solid(p)
        found = active[inside]
        # Bracketed in (t − step, t]: the point a step back was air (or the march's start,
        # outside every solid).
        if found.size:
            a = np.maximum(t[found] - step, lo[found])
            b = t[found].copy()
            for _ in range(BISECTIONS):
                m = 0.5 * (a + b)
                s, _ = solid(o[found] + d[found] * m[:, None])
                b = np.where(s, m, b)
                a = np.where(s, a, m)
            t_hit[found] = b
        active = active[~inside]
        t[active] += step
        active = active[t[active] <= hi[active]]

    hit = np.isfinite(t_hit)
    p = o + d * np.where(hit, t_hit, 0)[:, None]
    x, cap = _texture(mesh, p)
    position = np.zeros((n, 4))
    position[hit, :3] = x[hit]
    position[hit, 3] = 1
    if mesh["type"] == "sphere":
        normal = p / np.maximum(np.linalg.norm(p, axis=1), 1e-300)[:, None]
    else:
        normal = np.column_stack([p[:, 0], p[:, 1], np.zeros(n)])
        normal /= np.maximum(np.linalg.norm(normal, axis=1), 1e-300)[:, None]
    cos = np.abs(np.einsum("ij,ij->i", normal, d))
    shape = (height, width)
    return {
        "position": position.reshape(*shape, 4),
        "hit": hit.reshape(shape),
        "cap": (hit & cap).reshape(shape),
        "depth": np.where(hit, t_hit, np.inf).reshape(shape),
        "cos": np.where(hit, cos, 0).reshape(shape),
    }
