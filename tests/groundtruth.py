"""Independent ground-truth ray tracer for groovers scene files (docs/scene-format.md and docs/semantics.md).

This module is written from docs/scene-format.md and docs/semantics.md alone and shares no code or method with the renderer
(crates/, shaders/): the renderer intersects rays with profile facets analytically, cell by cell;
this tracer *classifies points*.  Along each camera ray it evaluates the §3 CSG rule

    over all segments that cover a point: any SUB -> air; else any ADD -> solid; else solid iff h < 0

at densely spaced samples, bisects the first air -> solid interval to ~1e-11 x the surface size,
and then asks which primitive of which segment changed state across that final bracket to know
the surface seen (material, normal).  Shadow rays are sampled the same way.

Accuracy argument (sample spacing `step`, see `_sample_step`): a ray can only be misjudged where
its chord through some solid region in front of the true hit is shorter than `step`.  For the
polyhedral (and revolved) solids of §3 that happens only within about `step` of an edge of a solid
seen edge-on, i.e. at an occlusion or shadow boundary: a ray passing a convex edge at
perpendicular distance rho, entering one face at grazing angle b, has a chord of about
rho / (sin b cos b) >= 2 rho, so only rays with rho < step / 2 can be misjudged (a factor
1 / tan(phi / 2) more for a solid wedge of interior angle phi).  `step` is at most 1/4 of the
smallest pixel footprint on the surface, so those rays lie within 1/8 pixel of the boundary, where
`discontinuity_mask` (radius >= 1) excludes the pixels from comparisons.  `step` is also at most
1/8 of the smallest feature dimension (profile edge, strip and opening width, height extent,
segment length), so that no feature, however much smaller than a pixel, is stepped over whole.
Everywhere else the hit is exact to the bisection tolerance and material and normal are exact.

Perturbations (/work/shared/DESIGN.md §8, written from that contract alone).  A path's width and
depth factors W(s), D(s) are evaluated exactly (linear, sine, poly) at the path parameter s each
segment interpolates along its own axis (clamped: past an end, that end's s).  A point is
classified by testing the unscaled profile at (x / W, y / D); a factor <= 0 makes the segment NONE
there (no wedge, no cap).  The lateral reach of a segment, the strip of the T-junction test and
the slab (h_top, h_low) use the path's largest factors over [0, 1] (`_Factor._extremes`).  A hit's
normal is the gradient of the scaled surface: a profile edge e_x·(x'/W - p_x) + e_y·(h/D - p_y) = 0
or a wedge wall x'/W = b, differentiated along the path too (W and D change with the along-axis
coordinate t through ds/dt = (s_end - s_start)/L inside the segment, 0 past its ends).

The solid is then no longer polyhedral: each cross-section is the profile polygon scaled by
(W, D), so faces are ruled surfaces curving along the path.  The argument above carries over: near
a curved convex silhouette of radius of curvature r_c the misjudged rays lie within about
step^2 / (8 r_c) of it, closer than near a sharp edge.  The feature dimensions become those of the
profile scaled at the path's smallest factors, each floored at `_FLOOR` = 1/16 of that factor's
largest value (so that a factor reaching 0 does not drive the step to nothing), plus the length
along the path of half a sine period (path length / 2k) or of a poly's wiggle (path length /
(2 x degree)).  Where a factor falls below its floor (a crack's tip, a sine touching 0) the scaled
feature can be thinner than 8 x step and the guarantee fails: a tip thinner than the step may be
stepped over whole (seen through, or its shadow lost).  `_Surface.thin_boxes` encloses every
place where a perturbed segment's smallest scaled dimension is below 8 x step (found on 1025
samples of each segment's axis, padded by a sample spacing and a step, and extended over an end's
cap or mitre region when it reaches that end), and `trace` marks "unresolved" every pixel whose
primary ray (up to its hit) or any of whose shadow rays passes through one; `discontinuity_mask`
marks those pixels, so comparisons leave them out.  (Seen straight down a crack's tip is usually
still exact, since samples are placed just either side of h = 0, but no claim is made there.)

Only plane meshes are supported, and only `points` paths (no SVG `d` curves).  Besides the AOVs of
docs/semantics.md ("Frames and AOVs"), `trace` returns "lit" (whether each light reaches the hit),
"surface_id" (which primitive was hit) and "unresolved" (pixels through a perturbed feature's
too-thin places), both used by `discontinuity_mask`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["trace", "shade_hits", "reference", "discontinuity_mask"]

_MAX_SAMPLES_PER_CHUNK = 1_500_000

# surface_id codes: base plane, and per segment k: 100 + 100*k + code, where code is the profile
# edge index (< 50) or one of the wall codes below (wedge walls: 50 + opening boundary index).
_SID_BASE = 0
_CODE_WEDGE, _CODE_START, _CODE_END, _CODE_SEAM, _CODE_RECT = 50, 90, 91, 92, 93
# A perturbed segment's profile edge or wedge wall hit past its ends (cap, mitre, T-clip or butt
# region, where that end's s applies and the normal has no along-path term) adds this, so that the
# crease at the end's line (a jump in the normal within one surface) counts as a discontinuity.
_SID_PAST_END = 10**8


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _slab(o: np.ndarray, d: np.ndarray, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    """Parameter interval [t0, t1] where o + t·d lies in [lo, hi] (empty: t0 > t1)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = (lo - o) / d, (hi - o) / d
    inside = (o >= lo) & (o <= hi)
    par = d == 0
    tmin = np.where(par, np.where(inside, -np.inf, np.inf), np.minimum(t1, t2))
    tmax = np.where(par, np.where(inside, np.inf, -np.inf), np.maximum(t1, t2))
    return tmin, tmax


# --------------------------------------------------------------------------------------------
# Profiles
# --------------------------------------------------------------------------------------------


class _Profile:
    """A profile polyline, its polygon R, opening and strip (docs/semantics.md "Profile")."""

    def __init__(self, name: str, spec: dict):
        pts = np.asarray(spec["points"], dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 2:
            raise ValueError(f"surface.profiles.{name}.points: need at least two [x, y] points")
        if pts[0, 1] != 0 or pts[-1, 1] != 0 or not pts[0, 0] < pts[-1, 0]:
            raise ValueError(f"surface.profiles.{name}.points: must start and end on y = 0 "
                             "with x_first < x_last")
        self.points = pts
        self.edges = [(pts[i], pts[i + 1]) for i in range(len(pts) - 1)]
        facets = spec.get("facet_materials")
        self.facets = list(facets) if facets is not None else [None] * len(self.edges)
        if len(self.facets) != len(self.edges):
            raise ValueError(f"surface.profiles.{name}.facet_materials: need one entry per edge")
        # "Closing it along y = 0 from the last point back to the first gives the polygon R".
        self._ring = self.edges + [(pts[-1], pts[0])]
        self._crossing = [(p, q) for p, q in self._ring if p[1] != q[1]]
        self.x_min, self.x_max = float(pts[:, 0].min()), float(pts[:, 0].max())
        self.y_min, self.y_max = float(pts[:, 1].min()), float(pts[:, 1].max())
        self.r_max = max(abs(self.x_min), abs(self.x_max))
        self.opening = self._opening()
        nrm = []
        for p, q in self.edges:
            v = q - p
            nrm.append(np.array([-v[1], v[0]]) / math.hypot(v[0], v[1]))
        self.edge_normals = np.array(nrm)

    def _opening(self) -> list[tuple[float, float]]:
        """Intervals of x where "the point just below y = 0 is inside R" (docs/semantics.md)."""
        breaks = set()
        for p, q in self._ring:
            for r in (p, q):
                if r[1] == 0:
                    breaks.add(float(r[0]))
            if (p[1] < 0 < q[1]) or (q[1] < 0 < p[1]):
                breaks.add(float(p[0] - p[1] * (q[0] - p[0]) / (q[1] - p[1])))
        breaks = sorted(breaks)
        out: list[tuple[float, float]] = []
        for a, b in zip(breaks, breaks[1:]):
            xm = 0.5 * (a + b)
            # Even-odd count for (xm, 0-): an edge crosses the line y = -delta (delta -> 0+)
            # exactly when one end has y >= 0 and the other y < 0.
            inside = False
            for p, q in self._ring:
                if (p[1] >= 0) != (q[1] >= 0):
                    if xm < p[0] - p[1] * (q[0] - p[0]) / (q[1] - p[1]):
                        inside = not inside
            if inside:
                if out and out[-1][1] == a:
                    out[-1] = (out[-1][0], b)
                else:
                    out.append((a, b))
        return out

    def inside(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Even-odd inside test of cross-section points (x, y) against R."""
        ins = np.zeros(x.shape, dtype=bool)
        for p, q in self._crossing:
            crosses = (p[1] > y) != (q[1] > y)
            xc = p[0] + (y - p[1]) * (q[0] - p[0]) / (q[1] - p[1])
            ins ^= crosses & (x < xc)
        return ins

    def in_opening(self, x: np.ndarray) -> np.ndarray:
        """Whether lateral offsets x lie in the opening."""
        res = np.zeros(x.shape, dtype=bool)
        for a, b in self.opening:
            res |= (x > a) & (x < b)
        return res

    def dims(self, w=None, d=None) -> list:
        """The profile's feature dimensions (edge lengths, strip and opening widths, height
        extents), scaled by width factor w and depth factor d (scalars or arrays alike) when
        given."""
        if w is None:
            out = [math.hypot(*(q - r)) for r, q in self.edges]
            out += [self.x_max - self.x_min] + [b - a for a, b in self.opening]
            return out + [v for v in (self.y_max, -self.y_min) if v > 0]
        out = [np.hypot(w * (q[0] - r[0]), d * (q[1] - r[1])) for r, q in self.edges]
        out += [w * (self.x_max - self.x_min)] + [w * (b - a) for a, b in self.opening]
        out += [d * v for v in (self.y_max, -self.y_min) if v > 0]
        return out

    def nearest_edge(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Index of the profile edge (not the closing edge) nearest to each point (x, y)."""
        best = np.full(x.shape, np.inf)
        idx = np.zeros(x.shape, dtype=np.int64)
        for j, (p, q) in enumerate(self.edges):
            v = q - p
            u = np.clip(((x - p[0]) * v[0] + (y - p[1]) * v[1]) / (v @ v), 0.0, 1.0)
            dist = np.hypot(x - p[0] - u * v[0], y - p[1] - u * v[1])
            better = dist < best
            best = np.where(better, dist, best)
            idx = np.where(better, j, idx)
        return idx


# --------------------------------------------------------------------------------------------
# Perturbations (DESIGN §8 "Perturbations")
# --------------------------------------------------------------------------------------------

#: Floor of the factors used for the sample step, relative to the path's largest factor: where a
#: factor falls below it the feature may be thinner than the step allows (module docstring).
_FLOOR = 1.0 / 16.0


class _Factor:
    """A width or depth factor F(s), s in [0, 1] the path's arc-length parameter:
    linear a + (b - a)·s, sine m + a·sin(2π·k·s + φ), poly Σ cᵢ·sⁱ (evaluated exactly)."""

    def __init__(self, spec: dict, where: str):
        if not isinstance(spec, dict) or len(spec) != 1:
            raise ValueError(f"{where}: expected one of linear, sine, poly")
        (self.kind, arg), = spec.items()
        if self.kind == "linear":
            self.a, self.b = (float(v) for v in arg)
        elif self.kind == "sine":
            self.m, self.amp = float(arg["mean"]), float(arg["amplitude"])
            self.k, self.phase = float(arg["periods"]), float(arg.get("phase", 0.0))
        elif self.kind == "poly":
            self.c = np.asarray(arg, dtype=float)
            if self.c.ndim != 1 or self.c.size < 1:
                raise ValueError(f"{where}.poly: need at least one coefficient")
        else:
            raise ValueError(f"{where}: unknown kind {self.kind!r}")
        self.lo, self.hi = self._extremes()

    def __call__(self, s):
        s = np.asarray(s, dtype=float)
        if self.kind == "linear":
            return self.a + (self.b - self.a) * s
        if self.kind == "sine":
            return self.m + self.amp * np.sin(2 * math.pi * self.k * s + self.phase)
        out = np.zeros_like(s)
        for c in self.c[::-1]:  # Horner
            out = out * s + c
        return out

    def deriv(self, s):
        """dF/ds."""
        s = np.asarray(s, dtype=float)
        if self.kind == "linear":
            return np.full_like(s, self.b - self.a)
        if self.kind == "sine":
            w = 2 * math.pi * self.k
            return self.amp * w * np.cos(w * s + self.phase)
        out = np.zeros_like(s)
        for i in range(len(self.c) - 1, 0, -1):
            out = out * s + i * self.c[i]
        return out

    def identically_zero(self) -> bool:
        """F(s) = 0 for every s in [0, 1], decided from the parameters: linear a = b = 0; poly all
        cᵢ = 0; sine m = a = 0, or k = 0 and m + a·sin(φ) = 0 (in f64)."""
        if self.kind == "linear":
            return self.a == 0 and self.b == 0
        if self.kind == "poly":
            return bool(np.all(self.c == 0))
        return (self.m == 0 and self.amp == 0) or (
            self.k == 0 and self.m + self.amp * math.sin(self.phase) == 0)

    def _extremes(self) -> tuple[float, float]:
        """(min, max) of F over [0, 1]: the endpoints and the stationary points inside (sine:
        exactly; a sine whose range covers a full period, |k| >= 1, spans m ± |a|), plus a dense
        sample with local refinement as a safety net for poly."""
        if self.kind == "linear":
            return min(self.a, self.b), max(self.a, self.b)
        if self.kind == "sine":
            if abs(self.k) >= 1:
                return self.m - abs(self.amp), self.m + abs(self.amp)
            cand = [0.0, 1.0]
            if self.k != 0:
                w = 2 * math.pi * self.k
                # Stationary points: w·s + φ = π/2 + n·π.
                lo_th, hi_th = sorted((self.phase, w + self.phase))
                n0 = math.ceil((lo_th - math.pi / 2) / math.pi)
                n1 = math.floor((hi_th - math.pi / 2) / math.pi)
                cand += [(math.pi / 2 + n * math.pi - self.phase) / w for n in range(n0, n1 + 1)]
            v = self(np.clip(np.asarray(cand), 0.0, 1.0))
            return float(v.min()), float(v.max())
        s = np.linspace(0.0, 1.0, 4097)
        cand = [s]
        if len(self.c) > 2:
            d = np.array([i * self.c[i] for i in range(len(self.c) - 1, 0, -1)])
            nz = np.flatnonzero(d != 0)
            if nz.size:
                r = np.roots(d[nz[0]:])
                r = r[np.abs(r.imag) <= 1e-6 * (1 + np.abs(r.real))].real
                cand.append(r[(r >= -1e-9) & (r <= 1 + 1e-9)])
        s = np.clip(np.concatenate(cand), 0.0, 1.0)
        # Local refinement (Newton on F') of the best samples.
        v = self(s)
        for arg in (np.argmin(v), np.argmax(v)):
            x = float(s[arg])
            for _ in range(30):
                d1 = float(self.deriv(x))
                h = 1e-6
                d2 = (float(self.deriv(min(x + h, 1.0))) - float(self.deriv(max(x - h, 0.0)))) / (2 * h)
                if d2 == 0:
                    break
                x = min(1.0, max(0.0, x - d1 / d2))
            s = np.append(s, x)
        v = self(s)
        return float(v.min()), float(v.max())


def _perturb(path: dict, where: str) -> tuple[_Factor | None, _Factor | None]:
    """The path's (width, depth) factors; None where absent (factor 1)."""
    spec = path.get("perturb") or {}
    w = spec.get("width")
    d = spec.get("depth")
    return (None if w is None else _Factor(w, f"{where}.perturb.width"),
            None if d is None else _Factor(d, f"{where}.perturb.depth"))


# --------------------------------------------------------------------------------------------
# Segments and their ends
# --------------------------------------------------------------------------------------------


@dataclass
class _End:
    """How a segment ends (docs/semantics.md "Segments, joins, ends").

    kind "round": a free end whose cap is the revolved profile (no bounding plane).
    kinds "mitre", "tclip", "butt": the segment owns the points X with (X - P)·c <= 0.
    """

    kind: str
    P: np.ndarray | None = None
    c: np.ndarray | None = None


class _Segment:
    """One path segment swept with its profile."""

    def __init__(self, index, path, A, B, profile, material, facet_materials):
        self.index, self.path = index, path
        self.A, self.B = A, B
        v = B - A
        self.L = float(np.hypot(v[0], v[1]))
        self.d = v / self.L
        self.n = np.array([-self.d[1], self.d[0]])  # positive x is to the left of travel
        self.profile = profile
        self.material = material
        self.facet_materials = facet_materials
        self.ends: list[_End | None] = [None, None]
        self.s_lo = self.s_hi = 0.0
        # Perturbation (DESIGN §8): the path's width and depth factors (None: factor 1), the path
        # parameter at the segment's two ends, and the path's largest factors.
        self.wf = self.df = None
        self.p0, self.p1 = 0.0, 1.0
        self.W_max = self.D_max = 1.0
        self.perturbed = False
        self.R = profile.r_max  # lateral reach: the profile's r_max scaled by W_max

    def perturb(self, wf, df, p0, p1):
        """Carry the path's factors; the segment's own parameter runs from p0 to p1."""
        self.wf, self.df, self.p0, self.p1 = wf, df, p0, p1
        self.perturbed = wf is not None or df is not None
        self.W_max = wf.hi if wf is not None else 1.0
        self.D_max = df.hi if df is not None else 1.0
        self.R = self.profile.r_max * self.W_max

    def param(self, s):
        """Path parameter at along-segment coordinates s: "a point whose projection on the
        segment's axis lies at distance t from its start (clamped to [0, L]) has s = s_start +
        t/L·(s_end - s_start)"; and dσ/ds (0 past the ends, where that end's parameter applies)."""
        u = np.clip(s, 0.0, self.L) / self.L
        sig = self.p0 + u * (self.p1 - self.p0)
        dsig = np.where((s > 0) & (s < self.L), (self.p1 - self.p0) / self.L, 0.0)
        return sig, dsig

    def scale(self, s):
        """Width and depth factors at along-segment coordinates s, and their derivatives along
        the segment's axis (d/ds through the parameter)."""
        sig, dsig = self.param(s)
        one, zero = np.ones_like(sig), np.zeros_like(sig)
        W = self.wf(sig) if self.wf is not None else one
        D = self.df(sig) if self.df is not None else one
        Ws = self.wf.deriv(sig) * dsig if self.wf is not None else zero
        Ds = self.df.deriv(sig) * dsig if self.df is not None else zero
        return W, D, Ws, Ds

    def point(self, e: int) -> np.ndarray:
        """The vertex at end e (0 = start, 1 = end)."""
        return self.B if e else self.A

    def into(self, e: int) -> np.ndarray:
        """Unit direction along the segment pointing into the vertex at end e."""
        return self.d if e else -self.d

    def set_bounds(self) -> None:
        """Conservative along-path range [s_lo, s_hi] outside which the segment is NONE."""
        R = self.R
        bounds = []
        for e, end in enumerate(self.ends):
            if end.kind == "round":
                bounds.append(self.L + R if e else -R)
            else:
                # On the plane (X - P)·c = 0 at lateral |x| <= R: extreme s of the owned side.
                bounds.append(((end.P - self.A) @ end.c + R * abs(self.n @ end.c))
                              / (self.d @ end.c))
        self.s_lo, self.s_hi = bounds

    def ray_span(self, O: np.ndarray, D: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Parameter interval of rays O + t·D inside the box |x| <= r_max, s_lo <= s <= s_hi
        outside which the segment is NONE."""
        s0, x0 = self.local(O)
        ds = D[:, 0] * self.d[0] + D[:, 1] * self.d[1]
        dx = D[:, 1] * self.d[0] - D[:, 0] * self.d[1]
        a0, b0 = _slab(s0, ds, self.s_lo, self.s_hi)
        a1, b1 = _slab(x0, dx, -self.R, self.R)
        return np.maximum(a0, a1), np.minimum(b0, b1)

    def local(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Along-path s and lateral x (left positive) of points X."""
        du = X[:, 0] - self.A[0]
        dv = X[:, 1] - self.A[1]
        return du * self.d[0] + dv * self.d[1], dv * self.d[0] - du * self.d[1]

    def section(self, X, s, lat):
        """Cross-section x' of points, with the cap zone (-1 start cap, +1 end cap, 0 body)
        and the side sign.

        docs/semantics.md, round cap: "Past the end, at distance t > 0 along the path's direction and
        lateral offset x, use the cross-section point (+sqrt(x^2 + t^2), y) for x >= 0 and
        (-sqrt(x^2 + t^2), y) for x < 0."
        """
        zone = np.zeros(s.shape, dtype=np.int8)
        if self.ends[0].kind == "round":
            zone[s < 0] = -1
        if self.ends[1].kind == "round":
            zone[s > self.L] = 1
        t = np.where(zone < 0, -s, np.where(zone > 0, s - self.L, 0.0))
        sign = np.where(lat >= 0, 1.0, -1.0)
        xs = np.where(zone != 0, sign * np.hypot(lat, t), lat)
        return xs, zone, sign

    def owns(self, e: int, X: np.ndarray) -> np.ndarray:
        """Whether end e's rule leaves points X to this segment."""
        end = self.ends[e]
        if end.kind == "round":
            return np.ones(len(X), dtype=bool)
        return (X[:, 0] - end.P[0]) * end.c[0] + (X[:, 1] - end.P[1]) * end.c[1] <= 0

    def classify(self, X, s, lat, inrect=None, detail=False):
        """ADD/SUB masks of points X (docs/semantics.md "Classification"); with detail, every
        ingredient too, so that `_Surface.identify` can tell which primitive separates two
        points."""
        h = X[:, 2]
        ok0, ok1 = self.owns(0, X), self.owns(1, X)
        xs, zone, sign = self.section(X, s, lat)
        if self.perturbed:
            # "The segment's profile at the point is scaled: (x, y) -> (width(s)·x, depth(s)·y)":
            # test the unscaled profile at (x / width, y / depth).  "Where a factor is 0 the
            # segment classifies as NONE (its wedge vanishes too)."
            W, D, _, _ = self.scale(s)
            live = (W > 0) & (D > 0)
            xu = xs / np.where(live, W, 1.0)
            ins = self.profile.inside(xu, h / np.where(live, D, 1.0)) & live
            opn = self.profile.in_opening(xu) & live
        else:
            ins = self.profile.inside(xs, h)
            opn = self.profile.in_opening(xs)
        cov = ok0 & ok1
        if inrect is not None:
            cov &= inrect
        # "ADD if (x, y) is inside R and y > 0"
        add_here = ins & (h > 0)
        # "SUB if (x, y) is inside R and y < 0, or if y >= 0 and x is in the opening and the
        # point is not ADD (the groove's wedge extends upward ...)"
        sub_here = (ins & (h < 0)) | ((h >= 0) & opn & ~add_here)
        add, sub = cov & add_here, cov & sub_here
        if not detail:
            return add, sub
        return dict(add=add, sub=sub, ok0=ok0, ok1=ok1, inrect=inrect, zone=zone, sign=sign,
                    ins=ins, opn=opn)

    def gradient(self, X, s, lat):
        """Horizontal gradient of the cross-section coordinate x' at points X (N, 2)."""
        xs, zone, sign = self.section(X, s, lat)
        g = np.tile(self.n, (len(X), 1))
        cap = zone != 0
        if cap.any():
            E = np.where((zone[cap] < 0)[:, None], self.A, self.B)
            rho = X[cap, :2] - E
            r = np.linalg.norm(rho, axis=1, keepdims=True)
            g[cap] = sign[cap, None] * rho / np.maximum(r, 1e-300)
        return xs, g


# --------------------------------------------------------------------------------------------
# The surface: segments, end rules, point classification, surface identification
# --------------------------------------------------------------------------------------------


class _Surface:
    """Texture-space geometry of a scene's surface (plane mesh only)."""

    def __init__(self, scene: dict):
        mesh = scene["mesh"]
        if mesh.get("type") != "plane":
            raise NotImplementedError(f"groundtruth tracer: mesh type {mesh.get('type')!r}")
        self.sx, self.sy = (float(v) for v in mesh["size"])
        self.size = max(self.sx, self.sy)
        # "eps = 1e-6 x the surface's size, max(sx, sy) for a plane"
        self.eps = 1e-6 * self.size
        surf = scene["surface"]
        self.material_names = list(surf["materials"].keys())
        self.materials = [surf["materials"][k] for k in self.material_names]
        mat_index = {k: i for i, k in enumerate(self.material_names)}
        self.base_material = mat_index[surf["base_material"]]
        profiles = {k: _Profile(k, v) for k, v in surf.get("profiles", {}).items()}

        self.segments: list[_Segment] = []
        paths = []  # per path: (segment indices, closed, cap)
        for p, path in enumerate(surf.get("paths", [])):
            if "points" not in path:
                raise NotImplementedError(f"groundtruth tracer: surface.paths[{p}]: only "
                                          "`points` paths are supported")
            pts = [np.asarray(q, dtype=float) for q in path["points"]]
            # "Consecutive duplicate points are dropped, as is a closed path's repeated first
            # point."
            pts = [q for i, q in enumerate(pts) if i == 0 or not np.array_equal(q, pts[i - 1])]
            closed = bool(path.get("closed", False))
            if closed and len(pts) > 1 and np.array_equal(pts[-1], pts[0]):
                pts.pop()
            prof = profiles[path["profile"]]
            mat = mat_index[path.get("material", surf["base_material"])]
            facets = [mat if f is None else mat_index[f] for f in prof.facets]
            wf, df = _perturb(path, f"surface.paths[{p}]")
            if any(f is not None and f.identically_zero() for f in (wf, df)):
                # A factor identically 0 on [0, 1]: no geometry and no part in any T-junction
                # test, as if the path were not in the file (an empty entry keeps the numbering).
                paths.append(([], False, "round"))
                continue
            n_seg = len(pts) if closed and len(pts) > 1 else len(pts) - 1
            ends = [(pts[i], pts[(i + 1) % len(pts)]) for i in range(max(n_seg, 0))]
            # Arc-length parameter at the vertices: cumulative length over the total, 0 at the
            # first point and 1 at the last (a closed path reaches 1 back at its first point).
            cum = np.concatenate([[0.0], np.cumsum([float(np.hypot(*(b - a))) for a, b in ends])])
            ks = []
            for i, (A, B) in enumerate(ends):
                k = len(self.segments)
                seg = _Segment(k, p, A, B, prof, mat, facets)
                if wf is not None or df is not None:
                    seg.perturb(wf, df, cum[i] / cum[-1], 1.0 if i == len(ends) - 1 else
                                cum[i + 1] / cum[-1])
                self.segments.append(seg)
                ks.append(k)
            paths.append((ks, closed, path.get("cap", "round")))
        self._decide_ends(paths)
        for seg in self.segments:
            seg.set_bounds()

        # h_top: "the highest protrusion h_top"; the slab between the lowest and highest
        # feature heights (base plane included), each path's profile scaled by its largest
        # depth factor.
        self.h_top = max([0.0] + [s.profile.y_max * s.D_max for s in self.segments])
        self.h_low = min([0.0] + [s.profile.y_min * s.D_max for s in self.segments])
        dims = [s.L for s in self.segments]
        seen = set()
        for s in self.segments:
            if not s.perturbed:
                if id(s.profile) not in seen:
                    seen.add(id(s.profile))
                    dims += s.profile.dims()
                continue
            # The smallest scaled dimensions where the factors are positive, with a floor of
            # _FLOOR x the path's largest factor (thinner places: `thin_boxes`).
            w = max(s.wf.lo, _FLOOR * s.wf.hi) if s.wf is not None else 1.0
            d = max(s.df.lo, _FLOOR * s.df.hi) if s.df is not None else 1.0
            dims += [float(v) for v in s.profile.dims(w, d)]
            # A sine's half period along the path (a bulge of the wall), a poly's length over
            # twice its degree: so that no wiggle along the path is stepped over whole.
            for f in (s.wf, s.df):
                if f is not None and f.kind == "sine" and f.k != 0 and f.amp != 0:
                    dims.append(s.L / abs(s.p1 - s.p0) / (2 * abs(f.k)))
                elif f is not None and f.kind == "poly" and len(f.c) > 2:
                    dims.append(s.L / abs(s.p1 - s.p0) / (2 * (len(f.c) - 1)))
        self.feature_size = min(dims) if dims else self.size

    # -- docs/semantics.md "Segments, joins, ends" ----------------------------------------------------

    def _decide_ends(self, paths) -> None:
        """Give every segment end its rule, "decided in this order": join, intersected end,
        free end."""
        segs, eps = self.segments, self.eps
        no_t: set[tuple[int, int]] = set()  # free ends of a mitre-limited join
        free_points: list[list[np.ndarray]] = [[] for _ in paths]

        def join(a, b, P):
            # "with unit directions d1 (in) and d2 (out) at vertex P and b = normalise(d1 + d2),
            # the incoming segment owns the points with (X - P)·b <= 0 and the outgoing one those
            # with (X - P)·b >= 0".  With e1, e2 the directions pointing into P, d1 = e1 and
            # d2 = -e2.
            e1, e2 = segs[a[0]].into(a[1]), segs[b[0]].into(b[1])
            # Interior angle theta between the two segments: cos(theta) = e1·e2.
            sin_half = math.sqrt(max(0.0, (1.0 - float(e1 @ e2)) / 2.0))
            if 4.0 * sin_half < 1.0:
                # "A join whose mitre ratio 1/sin(theta/2) exceeds 4 ... becomes two free ends
                # (not tested for T-junctions)."
                no_t.update([a, b])
                free_points[segs[a[0]].path].append(P)
                free_points[segs[b[0]].path].append(P)
                return
            c = _unit(e1 - e2)
            segs[a[0]].ends[a[1]] = _End("mitre", P, c)
            segs[b[0]].ends[b[1]] = _End("mitre", P, -c)

        # Joins at "an interior vertex of a path (every vertex of a closed path)".
        for ks, closed, _ in paths:
            pairs = list(zip(ks, ks[1:]))
            if closed and len(ks) >= 2:
                pairs.append((ks[-1], ks[0]))
            for a, b in pairs:
                join((a, 1), (b, 0), segs[a].B)

        # Joins where "exactly two path endpoints coincide within eps"; P is their midpoint.
        endpoints = []
        for ks, closed, _ in paths:
            if ks and not closed:
                endpoints += [(ks[0], 0), (ks[-1], 1)]
        pos = [segs[k].point(e) for k, e in endpoints]
        near = [[j for j in range(len(pos)) if j != i and np.linalg.norm(pos[i] - pos[j]) <= eps]
                for i in range(len(pos))]
        joined = set()
        for i, nb in enumerate(near):
            if len(nb) == 1 and near[nb[0]] == [i] and i < nb[0]:
                join(endpoints[i], endpoints[nb[0]], 0.5 * (pos[i] + pos[nb[0]]))
                joined.update([i, nb[0]])
        pending = []
        for i, (k, e) in enumerate(endpoints):
            if i not in joined:
                free_points[segs[k].path].append(pos[i])
                pending.append((k, e))

        # Intersected ends (T-junctions).
        for k, e in pending:
            seg = segs[k]
            E = seg.point(e)
            best, best_dist = None, math.inf
            for other in segs:
                if other.path == seg.path:
                    continue
                # "... and farther than eps from that path's own free endpoints"
                if any(np.linalg.norm(E - F) <= eps for F in free_points[other.path]):
                    continue
                s, x = (float(v[0]) for v in other.local(E[None, :]))
                # "on some segment of it with 0 <= s <= L and x_min <= x <= x_max"
                # The strip of a perturbed path uses its largest width factor over [0, 1].
                if (-eps <= s <= other.L + eps
                        and other.profile.x_min * other.W_max - eps <= x
                        <= other.profile.x_max * other.W_max + eps
                        and abs(x) < best_dist - eps):  # nearest; ties: the lower index
                    best, best_dist = other, abs(x)
            if best is not None:
                across = float(seg.into(e) @ best.n)
                # "An ending segment parallel to that line gets a free end instead."
                if abs(across) > 1e-6:
                    # "stops exactly at the centreline line of the nearest such segment ...
                    # with no cap"
                    seg.ends[e] = _End("tclip", best.A, best.n * math.copysign(1.0, across))
                    continue
            no_t.add((k, e))

        # Free ends with the path's cap.
        for ks, _, cap in paths:
            if cap not in ("round", "butt"):
                raise ValueError(f"path cap {cap!r}: expected 'round' or 'butt'")
            for k in ks:
                for e in (0, 1):
                    if (k, e) in no_t:
                        seg = segs[k]
                        segs[k].ends[e] = (_End("round") if cap == "round" else
                                           _End("butt", seg.point(e), seg.into(e)))

    # -- point classification ------------------------------------------------------------------

    def in_rect(self, X: np.ndarray) -> np.ndarray:
        """Whether points lie over the plane's rectangle; beyond it the texture space is bare
        base (no features)."""
        return (X[:, 0] >= 0) & (X[:, 0] <= self.sx) & (X[:, 1] >= 0) & (X[:, 1] <= self.sy)

    def solid(self, X: np.ndarray) -> np.ndarray:
        """Solid/air state of points X (N, 3) by docs/semantics.md: "Over all segments that cover a
        point: any SUB -> air; else any ADD -> solid; else solid iff h < 0"."""
        inrect = self.in_rect(X)
        add = np.zeros(len(X), dtype=bool)
        sub = np.zeros(len(X), dtype=bool)
        for seg in self.segments:
            s, lat = seg.local(X)
            idx = np.flatnonzero(inrect & (np.abs(lat) <= seg.R)
                                 & (s >= seg.s_lo) & (s <= seg.s_hi))
            if idx.size:
                a, b = seg.classify(X[idx], s[idx], lat[idx])
                add[idx] |= a
                sub[idx] |= b
        return ~sub & (add | (X[:, 2] < 0))

    def identify(self, Xa, Xs, D):
        """Material index, unit normal (facing the ray) and surface id of hits bracketed by an
        air point Xa and a solid point Xs a hair apart along rays D (docs/semantics.md "Which surface
        is seen")."""
        n = len(Xa)
        Xm = 0.5 * (Xa + Xs)
        mat = np.full(n, self.base_material, dtype=np.int32)
        nrm = np.tile([0.0, 0.0, 1.0], (n, 1))
        sid = np.full(n, _SID_BASE, dtype=np.int64)
        if self.segments:
            ra, rs = self.in_rect(Xa), self.in_rect(Xs)
            ev_a = [seg.classify(Xa, *seg.local(Xa), inrect=ra, detail=True)
                    for seg in self.segments]
            ev_s = [seg.classify(Xs, *seg.local(Xs), inrect=rs, detail=True)
                    for seg in self.segments]
            sub_a = np.array([e["sub"] for e in ev_a])
            sub_s = np.array([e["sub"] for e in ev_s])
            add_a = np.array([e["add"] for e in ev_a])
            add_s = np.array([e["add"] for e in ev_s])
            was_sub = sub_a.any(axis=0)
            # The segments whose change makes the point solid: those that stop subtracting
            # (when the air came from a SUB), else those that start adding.  With no such
            # segment the base plane was crossed.
            cand = np.where(was_sub, sub_a & ~sub_s, add_s & ~add_a)
            has = cand.any(axis=0)
            # "Where coincident surfaces of several segments could claim a hit, the lowest
            # index wins."
            first = cand.argmax(axis=0)
            for k, seg in enumerate(self.segments):
                idx = np.flatnonzero(has & (first == k))
                if idx.size:
                    a = {key: v[idx] for key, v in ev_a[k].items()}
                    b = {key: v[idx] for key, v in ev_s[k].items()}
                    mat[idx], nrm[idx], sid[idx] = self._primitive(seg, Xm[idx], a, b)
            # "A hit on the wall that one feature's wedge cuts through another's ridge has the
            # cut feature's material, and this rule comes first": air from a subtraction, solid
            # from an addition.
            cut = np.flatnonzero(was_sub & add_s.any(axis=0))
            if cut.size:
                by = add_s[:, cut].argmax(axis=0)
                mat[cut] = [self.segments[j].material for j in by]
        flip = np.einsum("ij,ij->i", nrm, D) > 0  # "flipped to face the incoming ray"
        nrm[flip] *= -1
        return mat, nrm, sid

    def _primitive(self, seg, X, a, b):
        """Which primitive of `seg` separates the air state `a` from the solid state `b`."""
        n = len(X)
        mat = np.full(n, seg.material, dtype=np.int32)
        nrm = np.zeros((n, 3))
        code = np.full(n, -1, dtype=np.int64)
        s, lat = seg.local(X)
        xs, g = seg.gradient(X, s, lat)

        def claim(mask, c, normal2d):
            m = mask & (code < 0)
            code[m] = c
            nrm[m, :2] = normal2d[m] if normal2d.ndim == 2 else normal2d
            nrm[m, 2] = 0.0

        # The plane rectangle's edge, where a feature runs off the plane: docs/semantics.md is silent;
        # docs/semantics.md makes it a wall of the bare base beyond (base material).
        rect = a["inrect"] != b["inrect"]
        if rect.any():
            dist = np.stack([np.abs(X[:, 0]), np.abs(X[:, 0] - self.sx),
                             np.abs(X[:, 1]), np.abs(X[:, 1] - self.sy)], axis=1)
            axis_n = np.array([[1.0, 0], [1, 0], [0, 1], [0, 1]])[dist.argmin(axis=1)]
            claim(rect, _CODE_RECT, axis_n)
            mat[rect & (code == _CODE_RECT)] = self.base_material
        # "Any other wall (a mitre, T-clip or butt plane, or the seam where a round cap's two
        # halves meet) has its segment's path material."
        for e, c in ((0, _CODE_START), (1, _CODE_END)):
            if seg.ends[e].kind != "round":
                claim(a[f"ok{e}"] != b[f"ok{e}"], c, seg.ends[e].c)
        seam = (a["zone"] != 0) & (a["zone"] == b["zone"]) & (a["sign"] != b["sign"])
        claim(seam, _CODE_SEAM, seg.n)
        # The wedge's vertical wall over a boundary of the opening (its material is set by the
        # wedge-cut rule in `identify`); one surface id per boundary.
        wedge = (a["opn"] != b["opn"]) & (a["ins"] == b["ins"]) & (code < 0)
        h = X[:, 2]
        if seg.perturbed:
            # "Normals are those of the scaled, curved surface (its gradient, the change along
            # the path included)".  With W, D the factors at the point and W_s, D_s their
            # derivatives along the segment's axis (0 past the ends), a wedge wall is
            # x'/W = b and a profile edge with unit normal (e_x, e_y) through (p_x, p_y) is
            # G = e_x·(x'/W - p_x) + e_y·(h/D - p_y) = 0, x' the cross-section coordinate
            # (gradient g): grad G = e_x/W·g + e_y/D·z - (e_x·x'·W_s/W² + e_y·h·D_s/D²)·d.
            W, D, Ws, Ds = seg.scale(s)
            W, D = np.where(W > 0, W, 1.0), np.where(D > 0, D, 1.0)
            xu, hu = xs / W, h / D
            gw = g / W[:, None] - (xs * Ws / W**2)[:, None] * seg.d
        else:
            xu, hu, gw = xs, h, g
        claim(wedge, _CODE_WEDGE, gw)
        if wedge.any():
            bounds = np.ravel(seg.profile.opening)
            code[wedge] += np.abs(xu[wedge, None] - bounds).argmin(axis=1)
        # The rest: a profile edge, or that edge revolved in a round cap, "has that feature's
        # material, or the profile's facet_materials[k] for edge k when given".
        edge = code < 0
        if edge.any():
            j = seg.profile.nearest_edge(xu[edge], hu[edge])
            en = seg.profile.edge_normals[j]
            if seg.perturbed:
                e = np.flatnonzero(edge)
                along = -(en[:, 0] * xs[e] * Ws[e] / W[e]**2 + en[:, 1] * h[e] * Ds[e] / D[e]**2)
                nrm[edge] = np.column_stack([(en[:, :1] / W[e, None]) * g[e]
                                             + along[:, None] * seg.d, en[:, 1] / D[e]])
            else:
                nrm[edge] = np.column_stack([en[:, :1] * g[edge], en[:, 1]])
            code[edge] = j
            mat[edge] = np.asarray(seg.facet_materials)[j]
        sid = 100 + 100 * seg.index + code
        if seg.perturbed:
            sid = np.where((code < _CODE_START) & ((s < 0) | (s > seg.L)), sid + _SID_PAST_END, sid)
        return mat, _unit(nrm), sid

    # -- perturbed features thinner than the sample step allows ----------------------------------

    def thin_boxes(self, step: float) -> list:
        """Boxes (segment, along-path range [t0, t1], lateral half-width r) enclosing the places
        where a perturbed segment's smallest scaled dimension is below 8 x `step` (a factor of 0
        included): a crack's tip, where a thin feature may be stepped over (module docstring).
        Found on 1025 samples of each segment's axis, padded by one sample spacing and `step`;
        a range reaching an end of the axis extends over that end's region (cap or mitre)."""
        boxes = []
        n = 1025
        for seg in self.segments:
            if not seg.perturbed:
                continue
            t = np.linspace(0.0, seg.L, n)
            W, D, _, _ = seg.scale(t)
            m = np.min(np.stack(np.broadcast_arrays(*seg.profile.dims(W, D))), axis=0)
            idx = np.flatnonzero(~(m >= 8 * step))
            if not idx.size:
                continue
            cut = np.flatnonzero(np.diff(idx) > 1)
            dt = seg.L / (n - 1)
            for i0, i1 in zip(idx[np.r_[0, cut + 1]], idx[np.r_[cut, idx.size - 1]]):
                t0 = seg.s_lo - step if i0 == 0 else t[i0] - dt - step
                t1 = seg.s_hi + step if i1 == n - 1 else t[i1] + dt + step
                r = seg.profile.r_max * float(np.max(W[max(i0 - 1, 0):i1 + 2])) + step
                boxes.append((seg, t0, t1, r))
        return boxes

    def crosses(self, boxes, O, D, t0, t1, step):
        """Whether rays O + t·D, t in [t0, t1], pass through any of `boxes` (heights: the slab
        widened by `step`)."""
        out = np.zeros(len(O), dtype=bool)
        if not boxes or not len(O):
            return out
        a2, b2 = _slab(O[:, 2], D[:, 2], self.h_low - step, self.h_top + step)
        for seg, lo, hi, r in boxes:
            s0, x0 = seg.local(O)
            ds = D[:, 0] * seg.d[0] + D[:, 1] * seg.d[1]
            dx = D[:, 1] * seg.d[0] - D[:, 0] * seg.d[1]
            a0, b0 = _slab(s0, ds, lo, hi)
            a1, b1 = _slab(x0, dx, -r, r)
            out |= (np.maximum.reduce([a0, a1, a2, t0]) <= np.minimum.reduce([b0, b1, b2, t1]))
        return out

    # -- rays ----------------------------------------------------------------------------------

    def rect_span(self, O, D):
        """Ray parameter interval over which (x, y) lies in the plane's rectangle."""
        lo0, hi0 = _slab(O[:, 0], D[:, 0], 0.0, self.sx)
        lo1, hi1 = _slab(O[:, 1], D[:, 1], 0.0, self.sy)
        return np.maximum(lo0, lo1), np.minimum(hi0, hi1)

    def slab_end(self, O, D, ta):
        """Where a ray leaves the slab [h_low, h_top] (just beyond it); for level rays, just
        past the rectangle, beyond which nothing changes."""
        eta = self.eps
        dz = D[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            tb = np.where(dz > 0, (self.h_top + eta - O[:, 2]) / dz,
                          (self.h_low - eta - O[:, 2]) / dz)
        level = dz == 0
        if level.any():
            _, rout = self.rect_span(O[level], D[level])
            tb[level] = np.where(rout >= ta[level], rout + 2 * eta, ta[level])
        return tb

    def march(self, O, D, ta, tb, step, first_hit):
        """Sample rays O + t·D on [ta, tb].

        Samples are spaced at most `step` apart wherever the ray passes over some segment's
        bounding box (inside the rectangle), the only places where a segment can be other than
        NONE, and are added at ta, tb and just either side of the rectangle's edges and of h = 0,
        the only other places where the state can change.  With first_hit, returns (hit, t_air,
        t_solid) for the first air -> solid pair of samples; otherwise whether any sample is
        solid.
        """
        n, K = len(O), len(self.segments)
        eta = self.eps
        rin, rout = self.rect_span(O, D)
        lo, hi = np.maximum(ta, rin), np.minimum(tb, rout)
        span0 = np.empty((n, K))
        span1 = np.empty((n, K))
        for k, seg in enumerate(self.segments):
            a, b = seg.ray_span(O, D)
            span0[:, k], span1[:, k] = np.maximum(a, lo), np.minimum(b, hi)
        cnt = np.where(span1 > span0, np.ceil((span1 - span0) / step) + 1, 0).astype(np.int64)
        dt = np.where(cnt > 1, (span1 - span0) / np.maximum(cnt - 1, 1), 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            tz = np.where(D[:, 2] != 0, -O[:, 2] / D[:, 2], np.nan)
        keys = np.stack([ta, tb, rin - eta, rin + eta, rout - eta, rout + eta,
                         tz - eta, tz + eta], axis=1)
        with np.errstate(invalid="ignore"):
            kvalid = np.isfinite(keys) & (keys >= ta[:, None]) & (keys <= tb[:, None])
        csum = np.cumsum(cnt.sum(axis=1) + kvalid.sum(axis=1))

        hit = np.zeros(n, dtype=bool)
        t_air = np.zeros(n)
        t_solid = np.zeros(n)
        r0 = 0
        while r0 < n:
            base = csum[r0 - 1] if r0 else 0
            r1 = max(r0 + 1, int(np.searchsorted(csum, base + _MAX_SAMPLES_PER_CHUNK, "right")))
            c = cnt[r0:r1].ravel()
            pair = np.repeat(np.arange(c.size), c)
            j = np.arange(pair.size) - np.repeat(np.cumsum(c) - c, c)
            t = span0[r0:r1].ravel()[pair] + j * dt[r0:r1].ravel()[pair]
            kr, kc = np.nonzero(kvalid[r0:r1])
            ray = np.concatenate([pair // max(K, 1), kr])
            t = np.concatenate([t, keys[r0:r1][kr, kc]])
            order = np.lexsort((t, ray))
            ray, t = ray[order], t[order]
            state = self.solid(O[r0:r1][ray] + t[:, None] * D[r0:r1][ray])
            if first_hit:
                trans = np.flatnonzero(state[1:] & ~state[:-1] & (ray[1:] == ray[:-1])) + 1
                rays, at = np.unique(ray[trans], return_index=True)
                hit[r0 + rays] = True
                t_air[r0 + rays] = t[trans[at] - 1]
                t_solid[r0 + rays] = t[trans[at]]
            else:
                hit[r0 + np.unique(ray[state])] = True
            r0 = r1
        if first_hit:
            return hit, t_air, t_solid
        return hit

    def bisect(self, O, D, lo, hi):
        """Shrink air/solid brackets [lo, hi] along rays to 1e-11 x the surface size."""
        tol = 1e-11 * self.size
        for _ in range(80):
            if not np.any(hi - lo > tol):
                break
            mid = 0.5 * (lo + hi)
            st = self.solid(O + mid[:, None] * D)
            hi = np.where(st, mid, hi)
            lo = np.where(st, lo, mid)
        return lo, hi


# --------------------------------------------------------------------------------------------
# Camera, lights, shading
# --------------------------------------------------------------------------------------------


def _camera_rays(cam: dict, W: int, H: int):
    """Ray origins and unit directions (H*W, 3), row-major from the top row (docs/scene-format.md)."""
    eye = np.asarray(cam["eye"], dtype=float)
    f = _unit(np.asarray(cam["target"], dtype=float) - eye)
    right = np.cross(f, np.asarray(cam.get("up", [0, 0, 1]), dtype=float))
    if np.linalg.norm(right) < 1e-12:
        raise ValueError("camera.up: parallel to the view direction")
    right = _unit(right)
    up = np.cross(right, f)
    ndc_x = 2 * (np.arange(W) + 0.5) / W - 1
    ndc_y = 1 - 2 * (np.arange(H) + 0.5) / H
    NX, NY = (a[..., None] for a in np.meshgrid(ndc_x, ndc_y))
    proj = cam.get("projection")
    if proj == "perspective":
        th = math.tan(math.radians(float(cam["fov_y_deg"])) / 2)
        D = _unit(f + NX * (W / H) * th * right + NY * th * up)
        O = np.broadcast_to(eye, D.shape)
    elif proj == "orthographic":
        hh = float(cam["ortho_height"]) / 2
        O = eye + NX * (W / H) * hh * right + NY * hh * up
        D = np.broadcast_to(f, O.shape)
    else:
        raise ValueError(f"camera.projection: {proj!r}")
    return np.ascontiguousarray(O.reshape(-1, 3)), np.ascontiguousarray(D.reshape(-1, 3))


def _pixel_footprint(cam: dict, H: int, dist: np.ndarray) -> float:
    """Smallest world size of a pixel on the surface, given the distances to it."""
    if cam.get("projection") == "orthographic":
        return float(cam["ortho_height"]) / H
    th = math.tan(math.radians(float(cam["fov_y_deg"])) / 2)
    return float(dist.min()) * 2 * th / H if dist.size else math.inf


def _sample_step(surf: _Surface, footprint: float) -> float:
    """Sample spacing along rays: at most 1/8 of the smallest feature dimension and 1/4 of the
    smallest pixel footprint (module docstring), but no finer than 1e-5 x the surface size."""
    return max(min(surf.feature_size / 8, footprint / 4), 1e-5 * surf.size)


def srgb_encode(linear: np.ndarray) -> np.ndarray:
    """Linear RGB -> uint8 sRGB: "clamp to [0, 1], the standard sRGB curve,
    uint8 = floor(255·c + 0.5)" (docs/semantics.md "Shading")."""
    c = np.clip(np.asarray(linear, dtype=float), 0.0, 1.0)
    c = np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)
    return np.floor(255 * c + 0.5).astype(np.uint8)


def _lights(scene: dict):
    out = []
    for i, lt in enumerate(scene.get("lights", [])):
        col = np.asarray(lt.get("color", [1, 1, 1]), dtype=float) * float(lt.get("intensity", 1.0))
        if lt["type"] == "directional":
            out.append(("directional", _unit(np.asarray(lt["to_light"], dtype=float)), col))
        elif lt["type"] == "point":
            out.append(("point", np.asarray(lt["position"], dtype=float), col))
        else:
            raise ValueError(f"lights[{i}].type: {lt['type']!r}")
    return out


def _render_settings(scene: dict) -> dict:
    """The scene's `render` block with its defaults (docs/scene-format.md)."""
    return {"width": 640, "height": 480, "shadows": True, **scene.get("render", {})}


def _primary_rays(surf: "_Surface", cam: dict, H: int, O: np.ndarray, D: np.ndarray):
    """Which of the rays (O, D) can meet the surface, where each enters and leaves the slab, and
    the sample step (module docstring): (indices, t in, t out, step)."""
    # The proxy: "the mesh lifted to the highest protrusion h_top; a primary ray that does not
    # cross it misses".  A ray whose origin is at or below h_top starts at its origin.
    eta = surf.eps
    oz, dz = O[:, 2], D[:, 2]
    above = oz > surf.h_top
    with np.errstate(divide="ignore", invalid="ignore"):
        tp = (surf.h_top - oz) / dz
    P = O + np.where(np.isfinite(tp), tp, 0)[:, None] * D
    crosses = (dz < 0) & (P[:, 0] >= 0) & (P[:, 0] <= surf.sx) & (P[:, 1] >= 0) & (P[:, 1] <= surf.sy)
    cand = np.flatnonzero(~above | crosses)
    with np.errstate(divide="ignore", invalid="ignore"):
        ta = np.where(above, np.maximum(0.0, (surf.h_top + eta - oz) / dz), 0.0)[cand]
    tb = surf.slab_end(O[cand], D[cand], ta)
    # Distances to the proxy bound the pixel footprint from below; rays starting inside the slab
    # use the feature size instead of their zero distance.
    step = _sample_step(surf, _pixel_footprint(cam, H, np.maximum(ta, surf.feature_size)))
    return cand, ta, tb, step


def _shade(scene: dict, surf: "_Surface", render: dict, X, Xa, nrm, mat, D, step, thin):
    """The colour of hits X of rays of direction D (normals nrm, materials mat), with each
    shadow ray traced from Xa, a point just off X on the air side: linear RGB before clamping,
    whether each light reaches each hit, and the hits whose shadow rays pass a perturbed
    feature's too-thin places (`thin`, see `trace`)."""
    # Shading: "ambient·diffuse + sum over lights with N·L > 0 that reach the point ... of
    # intensity·colour·(diffuse·(N·L) + specular·max(0, N·H)^shininess), with V = -ray
    # direction, H = normalise(L + V), point lights scaled by 1/d^2".
    props = surf.materials
    diffuse = np.array([m["diffuse"] for m in props], dtype=float)[mat]
    specular = np.array([m.get("specular", [0, 0, 0]) for m in props], dtype=float)[mat]
    shininess = np.array([float(m.get("shininess", 1)) for m in props])[mat]
    ambient = np.asarray(scene.get("ambient", [0, 0, 0]), dtype=float)
    rgb = ambient * diffuse
    lights = _lights(scene)
    lit = np.zeros((len(X), len(lights)), dtype=bool)
    unresolved = np.zeros(len(X), dtype=bool)
    offset = 1e-5 * surf.size  # shadow rays start this far along L, off the surface
    for li, (kind, vec, col) in enumerate(lights):
        if kind == "directional":
            L = np.tile(vec, (len(X), 1))
            dist = np.full(len(X), np.inf)
            scale = np.ones(len(X))
        else:
            to = vec - X
            dist = np.linalg.norm(to, axis=1)
            L = to / dist[:, None]
            scale = 1.0 / dist**2
        NL = np.einsum("ij,ij->i", nrm, L)
        reach = NL > 0
        if render["shadows"] and reach.any():
            r = np.flatnonzero(reach)
            sta = np.full(r.size, offset)
            stb = np.minimum(surf.slab_end(Xa[r], L[r], sta), dist[r])
            reach[r] = ~surf.march(Xa[r], L[r], sta, stb, step, first_hit=False)
            if thin:
                unresolved[r] |= surf.crosses(thin, Xa[r], L[r], sta, stb, step)
        Hv = _unit(L - D)
        NH = np.maximum(0.0, np.einsum("ij,ij->i", nrm, Hv))
        term = diffuse * NL[:, None] + specular * np.power(NH[:, None], shininess[:, None])
        rgb = rgb + np.where(reach[:, None], col * scale[:, None] * term, 0.0)
        lit[:, li] = reach
    return rgb, lit, unresolved


# --------------------------------------------------------------------------------------------
# Public API
# --------------------------------------------------------------------------------------------


def trace(scene: dict, width: int | None = None, height: int | None = None) -> dict[str, np.ndarray]:
    """Render a scene v1 dict (docs/scene-format.md) and return its AOVs (docs/semantics.md, "Frames and AOVs").

    Returns "color" (H, W, 4) uint8 sRGB, "position" (H, W, 4) float32 (u, v, h, 1; zeros on a
    miss), "normal" (H, W, 4) float32 (unit world normal facing the viewer, 1; zeros on a
    miss), "material" (H, W) int32 (index in the scene's `materials` order, -1 on a miss),
    "depth" (H, W) float32 (distance along the ray from its origin, +inf on a miss), "lit"
    (H, W, n_lights) bool (N·L > 0 and, with `render.shadows`, unshadowed) and "surface_id"
    (H, W) int64 (which primitive was hit, -1 on a miss; see `discontinuity_mask`), "unresolved"
    (H, W) bool (the primary ray or a shadow ray passes where a perturbed feature is thinner than
    the sample step allows: module docstring), and "linear" (H, W, 4) float64, each ray's colour before encoding: linear RGB clamped to [0, 1]
    and alpha (the background's on a miss; what `reference` averages).
    width/height default to scene["render"].  Only plane meshes are supported.
    """
    surf = _Surface(scene)
    render = _render_settings(scene)
    W = int(width if width is not None else render["width"])
    H = int(height if height is not None else render["height"])
    O, D = _camera_rays(scene["camera"], W, H)
    npix = W * H
    cand, ta, tb, step = _primary_rays(surf, scene["camera"], H, O, D)
    Oc, Dc = O[cand], D[cand]

    hit, lo, hi = surf.march(Oc, Dc, ta, tb, step, first_hit=True)
    # Rays through a perturbed feature's too-thin places (module docstring): "unresolved".
    thin = surf.thin_boxes(step)
    unresolved = np.zeros(npix, dtype=bool)
    if thin:
        unresolved[cand] = surf.crosses(thin, Oc, Dc, ta, np.where(hit, hi + step, tb), step)
    hits = cand[hit]
    Oh, Dh = Oc[hit], Dc[hit]
    lo, hi = surf.bisect(Oh, Dh, lo[hit], hi[hit])
    Xa, Xs = Oh + lo[:, None] * Dh, Oh + hi[:, None] * Dh
    mat, nrm, sid = surf.identify(Xa, Xs, Dh)
    thit = 0.5 * (lo + hi)
    X = Oh + thit[:, None] * Dh

    rgb, reach, shadow_unresolved = _shade(scene, surf, render, X, Xa, nrm, mat, Dh, step, thin)
    unresolved[hits] |= shadow_unresolved
    lights = _lights(scene)
    lit = np.zeros((npix, len(lights)), dtype=bool)
    lit[hits] = reach

    bg = np.asarray(scene.get("background", [0, 0, 0, 1]), dtype=float)
    # Each ray's colour before encoding, "clamped to [0, 1] before averaging" (docs/semantics.md
    # "Antialiasing"): what `reference` box-filters.
    linear = np.empty((npix, 4))
    linear[:, :3] = np.clip(bg[:3], 0, 1)
    linear[:, 3] = np.clip(bg[3], 0, 1)
    linear[hits, :3] = np.clip(rgb, 0, 1)
    linear[hits, 3] = 1
    color = np.empty((npix, 4), dtype=np.uint8)
    color[:, :3] = srgb_encode(bg[:3])
    color[:, 3] = np.floor(255 * np.clip(bg[3], 0, 1) + 0.5)
    color[hits, :3] = srgb_encode(rgb)
    color[hits, 3] = 255

    position = np.zeros((npix, 4), dtype=np.float32)
    position[hits, :3] = X
    position[hits, 3] = 1
    normal = np.zeros((npix, 4), dtype=np.float32)
    normal[hits, :3] = nrm
    normal[hits, 3] = 1
    material = np.full(npix, -1, dtype=np.int32)
    material[hits] = mat
    depth = np.full(npix, np.inf, dtype=np.float32)
    depth[hits] = thit
    surface_id = np.full(npix, -1, dtype=np.int64)
    surface_id[hits] = sid
    return {
        "color": color.reshape(H, W, 4),
        "position": position.reshape(H, W, 4),
        "normal": normal.reshape(H, W, 4),
        "material": material.reshape(H, W),
        "depth": depth.reshape(H, W),
        "lit": lit.reshape(H, W, len(lights)),
        "surface_id": surface_id.reshape(H, W),
        "linear": linear.reshape(H, W, 4),
        "unresolved": unresolved.reshape(H, W),
    }


def shade_hits(scene: dict, found: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The colour this tracer gives to the hits another renderer found: each pixel's point,
    normal and material as `found` gives them (AOVs "position", "normal", "material" of a frame
    of `found`'s size, of `scene`'s camera), shaded by this tracer's rules with its own shadow
    rays.

    Where the renderer found the right surface this is the colour it must show, wherever the
    pixel lies: next to a discontinuity too, where `discontinuity_mask` leaves the pixel out of
    the other comparisons (a thin wall is all edge pixels). Each shadow ray starts at the last
    point in air before the found one along the pixel's ray (as `trace`'s start from the air
    side of their bracket): the found point may lie just inside the solid (rounded in f32, or
    within a perturbed feature's tolerance), and the ray came to it through air. Returns the sRGB
    colour (H, W, 3) and the pixels it holds for: those the renderer hit, with air within
    1e-3 × the surface size back along the ray, and no shadow ray through a perturbed feature's
    too-thin places (`trace`).
    """
    surf = _Surface(scene)
    H, W = found["material"].shape
    O, D = _camera_rays(scene["camera"], W, H)
    _, _, _, step = _primary_rays(surf, scene["camera"], H, O, D)
    mat = found["material"].reshape(-1)
    hits = np.flatnonzero(mat >= 0)
    X = found["position"].reshape(-1, 4)[hits, :3].astype(float)
    nrm = found["normal"].reshape(-1, 4)[hits, :3].astype(float)
    nrm = nrm / np.linalg.norm(nrm, axis=1, keepdims=True)
    Dh = D[hits]
    # The first of these steps back along the ray that reaches air.
    Xa = X.copy()
    in_air = ~surf.solid(Xa)
    for back in (1e-6, 1e-5, 1e-4, 1e-3):
        todo = np.flatnonzero(~in_air)
        if todo.size == 0:
            break
        Xb = X[todo] - back * surf.size * Dh[todo]
        air = ~surf.solid(Xb)
        Xa[todo[air]] = Xb[air]
        in_air[todo[air]] = True
    rgb, _, unresolved = _shade(scene, surf, _render_settings(scene), X, Xa, nrm, mat[hits],
                                Dh, step, surf.thin_boxes(step))
    color = np.zeros((H * W, 3), dtype=np.uint8)
    color[hits] = srgb_encode(rgb)
    held = np.zeros(H * W, dtype=bool)
    held[hits] = in_air & ~unresolved
    return color.reshape(H, W, 3), held.reshape(H, W)


def reference(scene: dict, width: int | None = None, height: int | None = None,
              samples: int = 16) -> np.ndarray:
    """The antialiased colour (H, W, 4) uint8 of docs/semantics.md "Antialiasing": the box-filtered
    mean of `samples` x `samples` stratified rays a pixel, each clamped in linear RGBA first, then
    sRGB-encoded (alpha as floor(255·a + 0.5)). `box_mean(pixel_samples(...))`."""
    return box_mean(pixel_samples(scene, width, height, samples))


def pixel_samples(scene: dict, width: int | None = None, height: int | None = None,
                  samples: int = 16) -> np.ndarray:
    """(H, n, W, n, 4): the clamped linear RGBA of every pixel's n x n stratified sample rays
    (n = `samples`), sample (a, b) of pixel (i, j) at [j, b, i, a].

    Sample (a, b) of pixel (i, j) lies at (i + (a + 1/2)/n, j + (b + 1/2)/n) in pixel units,
    which is the centre of pixel (n·i + a, n·j + b) of the image n times larger each way (the
    camera's aspect ratio is the same), so the rays are `trace`'s at that size, and so is the
    sample spacing along them: fine enough for every sample, not only for every pixel.
    """
    render = {"width": 640, "height": 480, **scene.get("render", {})}
    W = int(width if width is not None else render["width"])
    H = int(height if height is not None else render["height"])
    n = int(samples)
    return trace(scene, W * n, H * n)["linear"].reshape(H, n, W, n, 4)


def box_mean(samples: np.ndarray, pattern: Sequence[int] | None = None) -> np.ndarray:
    """The (H, W, 4) uint8 box-filtered mean of `pixel_samples`' (H, n, W, n, 4) samples,
    sRGB-encoded (alpha as floor(255·a + 0.5)): over all n x n of each pixel, or with `pattern`
    over those only, each given as b·n + a (how "auto" antialiasing samples a pixel it
    supersamples: ``groovers._native.AUTO_PATTERN``)."""
    H, n, W, _, _ = samples.shape
    if pattern is None:
        mean = samples.mean(axis=(1, 3))
    else:
        picked = np.asarray(pattern)
        # Two index arrays around a slice: numpy puts their axis first, (len(pattern), H, W, 4).
        mean = samples[:, picked // n, :, picked % n].mean(axis=0)
    out = np.empty((H, W, 4), dtype=np.uint8)
    out[..., :3] = srgb_encode(mean[..., :3])
    out[..., 3] = np.floor(255 * mean[..., 3] + 0.5)
    return out


def discontinuity_mask(aovs: dict, radius: int = 1) -> np.ndarray:
    """(H, W) bool: True at pixels within `radius` pixels of a discontinuity.

    A pair of 4-neighbours is discontinuous where their hit flags differ or, both hitting,
    where their materials differ, where "lit" differs for any light (when present), where
    their surfaces differ ("surface_id" when present, else normals differing by more than
    1e-3 in any component), or where depth jumps more than the smooth change predicts: the
    neighbour lies off the pair's mean tangent plane by more than 5 % of their distance.  Both
    pixels of such a pair are marked, and so is every pixel "unresolved" (when present: a
    perturbed feature's too-thin place, module docstring); the marks are dilated by `radius`
    (square).
    """
    mat = aovs["material"]
    H, W = mat.shape
    hit = mat >= 0
    pos = aovs["position"][..., :3].astype(float)
    nrm = aovs["normal"][..., :3].astype(float)
    mark = np.zeros((H, W), dtype=bool)
    for ax in (0, 1):
        a = (slice(None, -1), slice(None)) if ax == 0 else (slice(None), slice(None, -1))
        b = (slice(1, None), slice(None)) if ax == 0 else (slice(None), slice(1, None))
        both = hit[a] & hit[b]
        bad = hit[a] != hit[b]
        bad |= both & (mat[a] != mat[b])
        if "lit" in aovs:
            bad |= (aovs["lit"][a] != aovs["lit"][b]).any(axis=-1)
        if "surface_id" in aovs:
            bad |= both & (aovs["surface_id"][a] != aovs["surface_id"][b])
        else:
            bad |= both & (np.abs(nrm[a] - nrm[b]).max(axis=-1) > 1e-3)
        chord = pos[b] - pos[a]
        mean_n = nrm[a] + nrm[b]
        mean_n /= np.maximum(np.linalg.norm(mean_n, axis=-1, keepdims=True), 1e-30)
        off = np.abs(np.einsum("...i,...i->...", chord, mean_n))
        bad |= both & (off > 0.05 * np.linalg.norm(chord, axis=-1))
        mark[a] |= bad
        mark[b] |= bad
    if "unresolved" in aovs:
        mark |= aovs["unresolved"]
    out = mark.copy()
    for dy in range(-radius, radius + 1):
        for dx in range(-radius, radius + 1):
            src = mark[max(0, -dy):H - max(0, dy), max(0, -dx):W - max(0, dx)]
            out[max(0, dy):H - max(0, -dy), max(0, dx):W - max(0, -dx)] |= src
    return out
