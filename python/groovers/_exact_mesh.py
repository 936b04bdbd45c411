"""The exact solid of a plane's surface detail as a closed triangle mesh (docs/export-mesh.md).

docs/semantics.md reads the surface as a CSG expression over the baked segments:

    solid = ((base slab ∪ ⋃ ADD_s) − ⋃ SUB_s) ∩ the plane's column

where, in segment s's cross-section (x lateral, positive left; y height), ADD_s = R ∩ {y > 0}
and SUB_s = (R ∩ {y < 0}) ∪ ((opening × [0, top]) \\ R), the groove's wedge reaching above every
feature. Each segment's regions are swept along it between its two end lines exactly as the
bake resolved them (mitre bisectors, T-junction centrelines, butt lines: the segments come from
Rust, ``BakedSurface.geometry()``, so no end rule is decided here), and past a free round end
each half of the cross-section (x ≥ 0, x < 0) is revolved a quarter turn about the vertical axis
through the endpoint, tessellated within the asked tolerance. A perturbed segment (docs/semantics.md) is
lofted: its section scaled by its width and depth factors at stations along it, close enough
that the facets stay within the tolerance of its ruled faces. manifold3d does the booleans.

Every triangle carries a face id, kept through manifold3d's booleans, that says which surface it
lies on, so the mesh carries docs/semantics.md's materials ("Which surface is seen").
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Final

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    import manifold3d  # type: ignore[import-not-found,unused-ignore]  # no py.typed

__all__ = ["DEFAULT_TOLERANCE", "ExactMesh", "build", "cap_steps"]

#: Default largest distance, in texture units, between the tessellation of a curved surface (a
#: round cap, a perturbed path's face) and the true one (every other face is an exact plane).
DEFAULT_TOLERANCE: Final = 1e-4

#: End kinds as ``BakedSurface.geometry()`` codes them (0 free round, 1 free butt, 2 mitre,
#: 3 intersected).
_ROUND: Final = 0

#: Contour edge kinds besides a profile edge's index k ≥ 0: the line y = 0, a wedge wall, the
#: wedge's top.
_K_BASE, _K_WEDGE, _K_TOP = -1, -2, -3

#: Smallest width or depth factor a perturbed segment is swept with: where a factor reaches 0
#: (a crack's tip) the section shrinks to a sliver this thin instead of a degenerate edge
#: (docs/semantics.md has NONE there; the difference is far below any tolerance).
MIN_FACTOR: Final = 1e-6

#: A face label that is not a material: the wall a groove's wedge cuts through another feature's
#: ridge, which takes the cut feature's material (docs/semantics.md, "this rule comes first"; resolved
#: after the booleans, when it is known which ridge the wall lies in).
_WEDGE: Final = -1

Array = npt.NDArray[np.float64]
Ints = npt.NDArray[np.int64]


@dataclass(frozen=True)
class ExactMesh:
    """A closed, oriented triangle mesh of a surface's solid, in texture space (u, v, h).

    Attributes
    ----------
    vertices : (n, 3) float64
        Positions (u, v, h): on a plane, world x, y, z.
    faces : (m, 3) int64
        Triangles, counter-clockwise seen from outside the solid.
    face_material : (m,) int64
        Per triangle, the index of its material in `materials`.
    materials : list of (name, (r, g, b))
        The scene's materials in file order, with their linear diffuse colour.
    bounds : (float, float)
        The solid's lowest and highest h: the base slab's bottom and the top of the highest
        feature (0 where nothing rises above the base).
    """

    vertices: Array
    faces: Ints
    face_material: Ints
    materials: list[tuple[str, tuple[float, float, float]]]
    bounds: tuple[float, float]


@dataclass(frozen=True)
class _Section:
    """A region of a cross-section: contours (counter-clockwise outlines, clockwise holes),
    per contour edge its kind (a profile edge index, or a ``_K_*`` code), and a triangulation
    (indices into the contours' points, concatenated)."""

    contours: list[Array]
    kinds: list[Ints]
    triangles: Ints

    def points(self) -> Array:
        return np.concatenate(self.contours)


def _cross_section(contours: list[Array]) -> manifold3d.CrossSection:
    import manifold3d as m3

    return m3.CrossSection(contours)


def _edge_distance(mid: Array, a: Array, b: Array) -> Array:
    """(m, k) distances of the points `mid` to the segments a[k] → b[k]."""
    e = b - a
    t = np.einsum("mkj,kj->mk", mid[:, None, :] - a[None], e) / np.maximum(
        np.einsum("kj,kj->k", e, e), 1e-300
    )
    foot = a[None] + np.clip(t, 0.0, 1.0)[..., None] * e[None]
    return np.asarray(np.linalg.norm(mid[:, None, :] - foot, axis=-1))


def _midpoints(c: Array) -> Array:
    return 0.5 * (c + np.roll(c, -1, axis=0))


def _section(cs: manifold3d.CrossSection, kind_of: Callable[[Array], Ints]) -> _Section | None:
    """A CrossSection as a section, each edge's kind from its midpoint."""
    import manifold3d as m3

    if cs.is_empty():
        return None
    contours = [np.asarray(c, dtype=np.float64) for c in cs.to_polygons()]
    kinds = [kind_of(_midpoints(c)) for c in contours]
    triangles = np.asarray(m3.triangulate(contours), dtype=np.int64).reshape(-1, 3)
    return _Section(contours, kinds, triangles)


def _profile_sections(
    points: Array,
    opening: list[tuple[float, float]],
    top: float,
    bottom: float,
    scale: float,
    split_wedge: bool,
) -> list[tuple[_Section, bool, bool]]:
    """A profile's regions, each edge labelled with what it lies on (a profile edge, y = 0, a
    wedge wall or the wedge's top): (section, whether it is added, whether it is a wedge).

    The ADD region R ∩ {y > 0}; the SUB region (R ∩ {y < 0}) ∪ wedge as one, or with
    `split_wedge` as two, R ∩ {y < 0} and the wedge (opening × [0, top]) minus R: then the wedge's
    end walls (at a butt or T-clip line, a cap's seam), which can only be seen where they cut
    through another feature's ridge, take that ridge's material (docs/semantics.md), while the groove's
    own end walls below the base take its path's.
    """
    import manifold3d as m3

    # R is a simple polygon (a profile must not cross itself), so even-odd is non-zero once it
    # runs counter-clockwise, as CrossSection's positive fill wants.
    x, y = points[:, 0], points[:, 1]
    area = float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))
    r = _cross_section([points if area > 0 else points[::-1]])
    lo, width = float(x.min()) - scale, float(np.ptp(x)) + 2 * scale
    above = m3.CrossSection.square((width, top)).translate((lo, 0.0))
    below = m3.CrossSection.square((width, -bottom)).translate((lo, bottom))
    wedge = m3.CrossSection()
    for a, b in opening:
        wedge = wedge + m3.CrossSection.square((b - a, top)).translate((a, 0.0))
    # Clipper2 (CrossSection's booleans) rounds to a fixed grid of about 1e-8 of the
    # coordinates: edges are matched to what they came from within a few of its steps.
    tol = 1e-7 * scale

    def kind_of(mid: Array) -> Ints:
        d = _edge_distance(mid, points[:-1], points[1:])
        k = np.argmin(d, axis=1)
        kind = np.where(d[np.arange(len(mid)), k] < tol, k, _K_WEDGE)
        kind = np.where((kind < 0) & (np.abs(mid[:, 1]) < tol), _K_BASE, kind)
        kind = np.where((kind < 0) & (np.abs(mid[:, 1] - top) < tol), _K_TOP, kind)
        return kind.astype(np.int64)

    parts = [(r ^ above, True, False)]
    if split_wedge:
        parts += [(r ^ below, False, False), (wedge - r, False, True)]
    else:
        parts += [((r ^ below) + (wedge - r), False, False)]
    out = []
    for cs, added, is_wedge in parts:
        section = _section(cs, kind_of)
        if section is not None:
            out.append((section, added, is_wedge))
    return out


def _restrict(section: _Section, keep: manifold3d.CrossSection, mirror: bool) -> _Section | None:
    """`section` (mirrored x → −x first when `mirror`) ∩ `keep`; each edge keeps the kind of
    the nearest edge it came from (edges the clip makes take their neighbour's: they lie on
    a revolve's axis or where two end lines cross, and show nothing)."""
    contours, kinds = section.contours, section.kinds
    if mirror:
        # Mirroring reverses orientation: reverse the points back; edge j of the reversed
        # contour is edge n − 2 − j of the original.
        contours = [(c * [-1.0, 1.0])[::-1] for c in contours]
        kinds = [np.roll(k[::-1], -1) for k in kinds]
    a = np.concatenate(contours)
    b = np.concatenate([np.roll(c, -1, axis=0) for c in contours])
    src = np.concatenate(kinds)

    def kind_of(mid: Array) -> Ints:
        return np.asarray(src[np.argmin(_edge_distance(mid, a, b), axis=1)], dtype=np.int64)

    return _section(_cross_section(contours) ^ keep, kind_of)


def _box(x0: float, x1: float, y0: float, y1: float) -> manifold3d.CrossSection:
    import manifold3d as m3

    return m3.CrossSection.square((x1 - x0, y1 - y0)).translate((x0, y0))


def cap_steps(radius: float, tolerance: float) -> int:
    """Stations of a quarter turn beyond the first, so that every chord of a circle of
    `radius` stays within `tolerance` of its arc: radius·(1 − cos(Δθ/2)) ≤ tolerance."""
    if radius <= tolerance:
        return 1
    return max(1, math.ceil((math.pi / 2) / (2.0 * math.acos(1.0 - tolerance / radius))))


class _Builder:
    """Turns sections into manifold3d solids, handing out face ids: one per swept contour edge
    (so that manifold3d never merges two surfaces), each with the material it shows."""

    def __init__(self) -> None:
        self.face_material: list[int] = []

    def _ids(self, materials: list[int]) -> Ints:
        first = len(self.face_material)
        self.face_material.extend(materials)
        return np.arange(first, first + len(materials), dtype=np.int64)

    def sweep(
        self,
        section: _Section,
        material_of: Callable[[int], int],
        wall: int,
        place: Callable[[Array, int], Array],
        steps: int,
        axis: Ints | None,
        flip: bool,
    ) -> manifold3d.Manifold:
        """`section` swept through `steps` + 1 stations, closed at both ends.

        ``place(points, j)`` gives the section's points in 3D at station j; the points
        `axis` (on a revolve's axis) are the same at every station and shared. With stations
        along +t of a right-handed (x, y, t) frame the mesh faces outwards; `flip` reverses a
        left-handed one. The two end faces show `wall` (the path's material: a mitre, T-clip or
        butt plane, or a cap's seam).
        """
        import manifold3d as m3

        pts = section.points()
        n = len(pts)
        verts = np.concatenate([place(pts, j) for j in range(steps + 1)])
        index = np.arange(n)[None, :] + n * np.arange(steps + 1)[:, None]
        if axis is not None and axis.size:
            index[:, axis] = index[0, axis]
        tris, fids = [], []
        start = 0
        for c, kinds in zip(section.contours, section.kinds, strict=True):
            ids = self._ids([material_of(int(k)) for k in kinds])
            p = start + np.arange(len(c))
            q = start + (np.arange(len(c)) + 1) % len(c)
            for j in range(steps):
                p0, q0, p1, q1 = index[j, p], index[j, q], index[j + 1, p], index[j + 1, q]
                for t in (np.stack((p0, q0, q1), 1), np.stack((p0, q1, p1), 1)):
                    # A point on the axis makes one of the two triangles a repeat: dropped.
                    keep = (t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 0] != t[:, 2])
                    tris.append(t[keep])
                    fids.append(ids[keep])
            start += len(c)
        ends = self._ids([wall, wall])
        tris += [index[0][section.triangles[:, ::-1]], index[steps][section.triangles]]
        fids += [np.full(len(section.triangles), ends[0]), np.full(len(section.triangles), ends[1])]
        t = np.concatenate(tris)
        if flip:
            t = t[:, ::-1]
        used, inverse = np.unique(t, return_inverse=True)
        mesh = m3.Mesh64(
            vert_properties=np.ascontiguousarray(verts[used]),
            tri_verts=np.ascontiguousarray(inverse.reshape(-1, 3), dtype=np.uint64),
            face_id=np.ascontiguousarray(np.concatenate(fids), dtype=np.uint64),
        )
        return m3.Manifold(mesh)


@dataclass(frozen=True)
class _Segment:
    """One baked segment, as ``BakedSurface.geometry()`` gives it."""

    a: Array
    b: Array
    dir: Array
    left: Array
    ends: tuple[tuple[int, Array], tuple[int, Array]]
    profile: int
    material: int
    #: A perturbed segment's width and depth factors at its start and end (w0, w1, d0, d1),
    #: relative to its baked profile; None where it is not perturbed.
    scale: Array | None
    length: float

    def factors(self, t: Array) -> tuple[Array, Array]:
        """Width and depth factors at along-axis t (docs/semantics.md: linear along the segment's
        axis, clamped past its ends), floored at MIN_FACTOR."""
        assert self.scale is not None
        f = np.clip(t / self.length, 0.0, 1.0)
        w0, w1, d0, d1 = self.scale
        w, d = w0 + (w1 - w0) * f, d0 + (d1 - d0) * f
        return np.maximum(w, MIN_FACTOR), np.maximum(d, MIN_FACTOR)

    def lateral_on(self, alpha: Array, beta: Array, x: Array) -> tuple[Array, Array]:
        """Where the section point at lateral x (unscaled) lies on the line t = α + β·X of a
        perturbed segment: X = x·w(t), solved for (X, t), w linear in t between 0 and L and
        constant past them."""
        assert self.scale is not None
        w0, w1 = self.scale[:2]
        k = (w1 - w0) / self.length
        with np.errstate(divide="ignore", invalid="ignore"):
            lat = x * (w0 + k * alpha) / (1.0 - x * k * beta)
        t = alpha + beta * lat
        for edge, w in ((t < 0, w0), (t > self.length, w1)):
            lat = np.where(edge, x * max(w, MIN_FACTOR), lat)
        t = alpha + beta * lat
        return lat, t

    def t_at(self, end: int, x: Array) -> Array:
        """Along-segment t where end line `end` (0 start, 1 end) crosses lateral offset x."""
        clip = self.ends[end][1]
        n, off = clip[:2], clip[2]
        return np.asarray((off - n @ self.a - x * (n @ self.left)) / (n @ self.dir))


def _segments(geo: dict[str, Any]) -> Iterator[_Segment]:
    s = geo["segments"]
    for i in range(len(s["length"])):
        yield _Segment(
            a=s["a"][i],
            b=s["b"][i],
            dir=s["dir"][i],
            left=s["left"][i],
            ends=(
                (int(s["start_kind"][i]), s["start_clip"][i]),
                (int(s["end_kind"][i]), s["end_clip"][i]),
            ),
            profile=int(s["profile"][i]),
            material=int(s["material"][i]),
            scale=None if np.isnan(s["scale"][i]).any() else s["scale"][i],
            length=float(s["length"][i]),
        )


@dataclass(frozen=True)
class _Region:
    """One region of a profile (its ADD or its SUB) with what every segment of that profile
    sweeps the same way: the halves its round caps revolve (x ≥ 0 as it is, x < 0 mirrored to
    x ≥ 0; None where empty), each with its stations and the points on the axis."""

    section: _Section
    halves: tuple[tuple[_Section, int, Ints] | None, tuple[_Section, int, Ints] | None]
    reach: float


def _region(section: _Section, tolerance: float, scale: float) -> _Region:
    reach = float(np.abs(section.points()).max()) + scale
    halves: list[tuple[_Section, int, Ints] | None] = []
    for mirror in (False, True):
        half = _restrict(section, _box(0.0, reach, -reach, reach), mirror)
        if half is None:
            halves.append(None)
            continue
        x = half.points()[:, 0]
        axis = np.flatnonzero(np.abs(x) <= 1e-12 * scale)
        halves.append((half, cap_steps(float(x.max()), tolerance), axis))
    return _Region(section, (halves[0], halves[1]), reach)


def _pieces(
    seg: _Segment,
    region: _Region,
    material_of: Callable[[int], int],
    wall: int,
    builder: _Builder,
    scale: float,
    epsilon: float,
    tolerance: float,
    top: float,
) -> list[manifold3d.Manifold]:
    """One segment's region (its ADD or its SUB): the prism between its two end lines, and at
    each free round end the quarter turn of each half of the section (docs/semantics.md "Free end":
    past the end, a point at distance t and lateral x reads the section at (±√(x² + t²), y)).
    The end walls (a mitre, T-clip or butt plane, a cap's seam) show `wall`."""
    out = []
    section, reach = region.section, region.reach
    xs = section.points()[:, 0]
    lo, hi = float(xs.min()), float(xs.max())
    # The end lines' gap t_end(x) − t_start(x) is linear in x; where it closes inside the strip
    # (a short segment between sharp mitres) the segment owns only the side where it is open.
    # (A perturbed segment is tested and cut on its unscaled section: an approximation, in this
    # rare case only.)
    g_lo, g_hi = (float(seg.t_at(1, np.array(x)) - seg.t_at(0, np.array(x))) for x in (lo, hi))
    prism: _Section | None = section
    if min(g_lo, g_hi) <= epsilon:
        if max(g_lo, g_hi) <= epsilon:
            prism = None
        else:
            cross = lo + (epsilon - g_lo) * (hi - lo) / (g_hi - g_lo)
            keep = _box(cross, hi + scale, -reach, reach) if g_hi > g_lo else _box(
                lo - scale, cross, -reach, reach
            )
            prism = _restrict(section, keep, mirror=False)
    if prism is not None:
        if seg.scale is None:

            def place_prism(p: Array, j: int) -> Array:
                t = seg.t_at(j, p[:, 0])
                xy = seg.a + p[:, :1] * seg.left + t[:, None] * seg.dir
                return np.column_stack([xy, p[:, 1]])

            out.append(builder.sweep(prism, material_of, wall, place_prism, 1, None, False))
        else:
            out.append(_loft(seg, prism, material_of, wall, builder, tolerance, top))
    ends = zip(seg.ends, (seg.a, seg.b), (-seg.dir, seg.dir), strict=True)
    for e, ((kind, _), point, outward) in enumerate(ends):
        if kind != _ROUND:
            continue
        for mirror, half in zip((False, True), region.halves, strict=True):
            if half is None:
                continue
            cut, steps, axis = half
            u0 = -seg.left if mirror else seg.left
            # A perturbed segment's cap revolves the profile scaled at its endpoint (the wedge's
            # top stays where it is, above everything); at a factor 0 there is none.
            w_end, d_end = (1.0, 1.0) if seg.scale is None else (
                float(seg.scale[e]),
                float(seg.scale[2 + e]),
            )
            if min(w_end, d_end) <= 0:
                continue

            def place_cap(
                p: Array, j: int, u0: Array = u0, point: Array = point, outward: Array = outward,
                steps: int = steps, w: float = w_end, d: float = d_end,
            ) -> Array:
                theta = 0.5 * math.pi * j / steps
                direction = math.cos(theta) * u0 + math.sin(theta) * outward
                xy = point + w * p[:, :1] * direction
                return np.column_stack([xy, _heights(p[:, 1], d, top)])

            # (u0, up, outward) is right-handed when u0 · (up × outward) > 0; up × outward is
            # outward turned left.
            flip = float(u0 @ np.array([-outward[1], outward[0]])) < 0
            out.append(builder.sweep(cut, material_of, wall, place_cap, steps, axis, flip))
    return out


def _heights(y: Array, depth: float | Array, top: float) -> Array:
    """Section heights scaled by a depth factor, but for the wedge's top, which stays above
    every feature."""
    return np.where(_on_top(y, top), y, depth * y)


def _on_top(y: Array, top: float) -> npt.NDArray[np.bool_]:
    # Clipper2 rounds the section's points to about 1e-8 of their scale.
    return np.asarray(np.abs(y - top) <= 1e-6 * abs(top))


def _loft(
    seg: _Segment,
    section: _Section,
    material_of: Callable[[int], int],
    wall: int,
    builder: _Builder,
    tolerance: float,
    top: float,
) -> manifold3d.Manifold:
    """A perturbed segment's region between its end lines (docs/semantics.md): at along-axis t the
    section is scaled by (w(t), d(t)), so each profile edge sweeps a ruled (bilinear) surface,
    cut into stations close enough that the facets stay within `tolerance` of it."""
    assert seg.scale is not None
    pts = section.points()
    w0, w1, d0, d1 = seg.scale
    # A chord across a station interval misses the ruled surface by at most the factors'
    # change over it times the section's reach (a bilinear patch's twist, or the crease where
    # the factors stop changing past an end).
    change = max(abs(w1 - w0) * float(np.abs(pts[:, 0]).max()),
                 abs(d1 - d0) * float(np.abs(np.where(_on_top(pts[:, 1], top), 0, pts[:, 1])).max()))
    steps = max(1, math.ceil(change / tolerance))
    clip0, clip1 = seg.ends[0][1], seg.ends[1][1]

    def line(clip: Array) -> tuple[float, float]:
        # The end line as t = α + β·X (X the lateral offset).
        n, off = clip[:2], clip[2]
        nd = float(n @ seg.dir)
        return float(off - n @ seg.a) / nd, -float(n @ seg.left) / nd

    (a0, b0), (a1, b1) = line(clip0), line(clip1)

    def place(p: Array, j: int) -> Array:
        f = j / steps
        lat, t = seg.lateral_on(np.asarray(a0 + f * (a1 - a0)), np.asarray(b0 + f * (b1 - b0)), p[:, 0])
        _, depth = seg.factors(t)
        xy = seg.a + lat[:, None] * seg.left + t[:, None] * seg.dir
        return np.column_stack([xy, _heights(p[:, 1], depth, top)])

    return builder.sweep(section, material_of, wall, place, steps, None, False)


def _slab_box(
    builder: _Builder, sx: float, sy: float, z0: float, z1: float, material: int
) -> manifold3d.Manifold:
    """The box [0, sx] × [0, sy] × [z0, z1], every face showing `material`."""
    section = _section(_box(0.0, sx, z0, z1), lambda mid: np.full(len(mid), _K_BASE))
    assert section is not None

    def place(p: Array, j: int) -> Array:
        # Section (x, y) = (u, h), swept along v: (x, h, t) → (u, v, h) with v = t is
        # left-handed (u × h = −v), hence the flip.
        return np.column_stack([p[:, 0], np.full(len(p), sy * j), p[:, 1]])

    return builder.sweep(section, lambda k: material, material, place, 1, None, True)


def build(
    geo: dict[str, Any],
    tolerance: float = DEFAULT_TOLERANCE,
    progress: Callable[[int, int], None] | None = None,
) -> ExactMesh:
    """The exact mesh of a baked plane surface, from ``BakedSurface.geometry()``.

    `tolerance` bounds how far the facets of a curved surface (a round cap, a perturbed path's
    face) lie from it (texture units). `progress(done, total)` is called as segments are swept.
    """
    import manifold3d as m3

    sx, sy = (float(v) for v in geo["extent"])
    scale = max(sx, sy)
    epsilon = float(geo["epsilon"])
    base = int(geo["base_material"])
    h_min, h_max = (float(v) for v in geo["slab"])
    depth = max(h_max - h_min, 1e-3 * scale)
    # The slab reaches a tenth of the features' height range below the deepest groove, the
    # wedges as far above the highest ridge: both are outside every surface a ray can see.
    bottom, top = h_min - 0.1 * depth, h_max + 0.1 * depth
    # The wedge is swept apart only where a ridge can show its end walls.
    ridges = any(float(np.max(np.asarray(p["points"])[:, 1])) > 0 for p in geo["profiles"])
    regions = [
        [
            (_region(section, tolerance, scale), added, is_wedge)
            for section, added, is_wedge in _profile_sections(
                np.asarray(p["points"], dtype=np.float64),
                [tuple(o) for o in p["opening"]],
                top,
                bottom,
                scale,
                ridges,
            )
        ]
        for p in geo["profiles"]
    ]
    facets = [p["facet_materials"] for p in geo["profiles"]]
    builder = _Builder()
    adds: list[manifold3d.Manifold] = [_slab_box(builder, sx, sy, bottom, 0.0, base)]
    subs: list[manifold3d.Manifold] = []
    segments = list(_segments(geo))
    for i, seg in enumerate(segments):
        facet = facets[seg.profile]

        def material_of(k: int, facet: list[int | None] = facet, seg: _Segment = seg) -> int:
            if k >= 0:
                m = facet[k] if k < len(facet) else None
                return seg.material if m is None else int(m)
            return {_K_WEDGE: _WEDGE, _K_BASE: seg.material}.get(k, base)

        for region, added, is_wedge in regions[seg.profile]:
            wall = _WEDGE if is_wedge else seg.material
            into = adds if added else subs
            into += _pieces(
                seg, region, material_of, wall, builder, scale, epsilon, tolerance, top
            )
        if progress is not None:
            progress(i + 1, len(segments))
    solid = _union(adds, sx, sy)
    if subs:
        solid = solid - _union(subs, sx, sy)
    # Clipped to the plane's column (beyond it the semantics' plane has no features); its walls are
    # the base's.
    solid = solid ^ _slab_box(builder, sx, sy, bottom - depth, top + depth, base)
    mesh = solid.to_mesh64()
    vertices = np.asarray(mesh.vert_properties, dtype=np.float64)[:, :3]
    faces = np.asarray(mesh.tri_verts, dtype=np.int64)
    table = np.asarray(builder.face_material, dtype=np.int64)
    face_material = table[np.asarray(mesh.face_id, dtype=np.int64)]
    wedge = np.flatnonzero(face_material == _WEDGE)
    if wedge.size:
        face_material[wedge] = _cut_ridge_material(
            geo, segments, vertices, faces[wedge], base, scale
        )
    hi = float(vertices[:, 2].max()) if len(vertices) else 0.0
    return ExactMesh(vertices, faces, face_material, list(geo["materials"]), (bottom, max(hi, 0.0)))


#: Bits per axis of the Morton (Z-order) key `_union` sorts pieces by: a 1024 × 1024 lattice
#: over the plane, far finer than any piece.
_MORTON_BITS: Final = 10


def _morton(u: Array, v: Array) -> Ints:
    """Z-order keys of points (u, v) in [0, 1]²: the bits of the two lattice coordinates
    interleaved, so that pieces near each other on the plane sort near each other."""
    side = (1 << _MORTON_BITS) - 1
    key = np.zeros(len(u), dtype=np.int64)
    for axis, c in enumerate((u, v)):
        q = np.clip(np.floor(c * side), 0, side).astype(np.int64)
        for bit in range(_MORTON_BITS):
            key |= ((q >> bit) & 1) << (2 * bit + axis)
    return key


def _union(pieces: list[manifold3d.Manifold], sx: float, sy: float) -> manifold3d.Manifold:
    """The union of `pieces`, as a balanced binary tree over them in Z-order of their boxes'
    centres: each union is of two neighbours on the plane, so the solids united stay local
    and small until the last levels. One ``batch_boolean`` of all of them took 12.9 s at
    1,000 scratches and 156 s at 3,000, this 10.8 s and 68 s, the same solid
    (docs/export-mesh.md, "Cost").

    manifold3d evaluates lazily and would flatten nested unions into one batch, so each level
    is evaluated (``num_tri``) before the next is formed.
    """
    import manifold3d as m3

    if len(pieces) <= 2:
        return m3.Manifold.batch_boolean(pieces, m3.OpType.Add)
    boxes = np.array([p.bounding_box() for p in pieces], dtype=np.float64)
    centre = 0.5 * (boxes[:, :2] + boxes[:, 3:5])
    order = np.argsort(_morton(centre[:, 0] / sx, centre[:, 1] / sy), kind="stable")
    level = [pieces[i] for i in order]
    while len(level) > 1:
        paired = []
        for i in range(0, len(level) - 1, 2):
            united = level[i] + level[i + 1]
            united.num_tri()
            paired.append(united)
        if len(level) % 2:
            paired.append(level[-1])
        level = paired
    return level[0]


def _cut_ridge_material(
    geo: dict[str, Any], segments: list[_Segment], vertices: Array, faces: Ints, base: int,
    scale: float,
) -> Ints:
    """The material of each wedge-wall triangle: that of the lowest-index segment whose ADD
    holds a point just inside the solid behind it (the ridge the wedge cuts through)."""
    tri = vertices[faces]
    centre = tri.mean(axis=1)
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
    q = centre - 1e-6 * scale * normal
    out = np.full(len(q), base, dtype=np.int64)
    found = np.zeros(len(q), dtype=bool)
    for seg in segments:
        pts = np.asarray(geo["profiles"][seg.profile]["points"], dtype=np.float64)
        if pts[:, 1].max() <= 0:
            continue
        rel = q[:, :2] - seg.a
        x, t = rel @ seg.left, rel @ seg.dir
        inside = np.ones(len(q), dtype=bool)
        cx = x.copy()
        for end, point, sign in ((0, seg.a, -1.0), (1, seg.b, 1.0)):
            kind, clip = seg.ends[end]
            past = q[:, :2] @ clip[:2] - clip[2] < 0
            if kind == _ROUND:
                # Past a round end the section is read at (±√(x² + t'²), y).
                tp = sign * ((q[:, :2] - point) @ seg.dir)
                r = np.where(x >= 0, 1.0, -1.0) * np.hypot(x, tp)
                cx = np.where(past, r, cx)
            else:
                inside &= ~past
        inside &= _in_polygon(pts, cx, q[:, 2]) & (q[:, 2] > 0)
        del t
        new = inside & ~found
        out[new] = seg.material
        found |= inside
    return out


def _in_polygon(points: Array, x: Array, y: Array) -> npt.NDArray[np.bool_]:
    """Even-odd test of (x, y) against the profile's polygon R (closed along y = 0)."""
    a = points
    b = np.roll(points, -1, axis=0)
    inside = np.zeros(len(x), dtype=bool)
    for (ax, ay), (bx, by) in zip(a, b, strict=True):
        crosses = (ay > y) != (by > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = ax + (y - ay) * (bx - ax) / (by - ay)
        inside ^= crosses & (x < xc)
    return inside
