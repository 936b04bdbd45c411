"""Reading SVG drawings (Inkscape's and others') into texture-space path data.

:func:`read_svg` parses a file with `svgelements <https://pypi.org/project/svgelements/>`_, which
resolves units (mm, in, pt ...), the ``viewBox`` and every ``transform`` of the element and its
groups, and turns ``<path>``, ``<line>``, ``<polyline>``, ``<polygon>``, ``<rect>``,
``<circle>`` and ``<ellipse>`` into path segments. Each *stroked* shape becomes one
:class:`Stroke` per subpath, whose SVG path data ``d`` is in texture coordinates:

- the drawing's page (its ``width`` x ``height``, or its ``viewBox`` when it has no size) maps
  onto the texture rectangle ``[0, sx] x [0, sy]``;
- the y axis is flipped: SVG's y points down the page and v points up the texture, so that the
  drawing, seen on the plane from the front (v up the image), appears as drawn;
- lines and Béziers keep their control points (an affine map is exact on them); elliptical arcs
  become cubic Béziers of at most 22.5° each, made in the element's own coordinates, where its
  radii and rotation are those written (after a shear or a mirror, svgelements' transformed
  arcs are not reliable). Such a Bézier is within about 7e-8 of the arc's radius of the arc.

Shapes without a stroke (``stroke: none``, e.g. filled areas) are not features and are left out.
:meth:`groovers.Surface.from_svg_file` turns the strokes into a surface.

This module depends on no other part of groovers, so that :mod:`groovers.scene` can use it.
"""

from __future__ import annotations

import dataclasses
import io
import math
import os
import xml.etree.ElementTree as ElementTree
from collections.abc import Iterator, Sequence
from typing import Any, Final

import svgelements as se  # type: ignore[import-untyped]  # no stubs, no py.typed

__all__ = ["Drawing", "Stroke", "read_svg"]

#: The largest sweep of one cubic Bézier that replaces (part of) an elliptical arc, in radians.
_ARC_PIECE: Final = math.pi / 8


@dataclasses.dataclass(frozen=True)
class Stroke:
    """One subpath of a stroked SVG shape, in texture coordinates.

    Attributes
    ----------
    d : str
        SVG path data of the subpath (commands M, L, C, Q and Z; absolute; every number the
        ``repr`` of a float), in texture coordinates (u, v), v up.
    closed : bool
        The subpath ends in ``Z``.
    width : float
        The stroke's width as drawn (transforms included), in texture units.
    element : str
        How to name the element in messages, e.g. ``<path id="path12">``.
    keys : tuple of str
        What a profile table may name it by, most specific first: ``#id`` of the element, then
        ``.class`` for each of its classes, then the same for each enclosing group from the
        nearest outwards (Inkscape layers are groups with ids).
    """

    d: str
    closed: bool
    width: float
    element: str
    keys: tuple[str, ...]


@dataclasses.dataclass(frozen=True)
class Drawing:
    """The strokes of an SVG file, mapped onto a texture rectangle.

    Attributes
    ----------
    size : (float, float)
        The texture rectangle ``(sx, sy)`` the page was mapped onto.
    page : (float, float)
        The page's size in CSS pixels (96 per inch), as svgelements resolves it.
    strokes : tuple of Stroke
        In document order.
    """

    size: tuple[float, float]
    page: tuple[float, float]
    strokes: tuple[Stroke, ...]


def _page(svg: se.SVG, path: str) -> tuple[float, float]:
    """The page size in CSS pixels; the drawing must say it (width/height or a viewBox)."""
    if svg.values.get("width") is None and svg.values.get("height") is None and svg.viewbox is None:
        raise ValueError(
            f"{path}: the <svg> element has neither width/height nor a viewBox, so the page the "
            "drawing maps onto is unknown"
        )
    w, h = float(svg.width), float(svg.height)
    if not (math.isfinite(w) and math.isfinite(h) and w > 0 and h > 0):
        raise ValueError(f"{path}: the page size must be positive, got {w:g} x {h:g} px")
    return w, h


def _texture_size(size: float | Sequence[float] | None, page: tuple[float, float]) -> tuple[float, float]:
    w, h = page
    if size is None or isinstance(size, (int, float)):
        longer = 1.0 if size is None else float(size)
        if isinstance(size, bool) or not (math.isfinite(longer) and longer > 0):
            raise ValueError(f"size: expected a positive number or (sx, sy), got {size!r}")
        scale = longer / max(w, h)
        return w * scale, h * scale
    values = tuple(size)
    if len(values) != 2:
        raise ValueError(f"size: expected a positive number or (sx, sy), got {size!r}")
    sx, sy = (float(v) for v in values)
    if not all(math.isfinite(v) and v > 0 for v in (sx, sy)):
        raise ValueError(f"size: expected positive (sx, sy), got {size!r}")
    return sx, sy


def _keys(element: se.SVGElement) -> list[str]:
    keys = []
    if element.id:
        keys.append(f"#{element.id}")
    classes = element.values.get("class")
    if isinstance(classes, str):
        keys.extend(f".{c}" for c in classes.split())
    return keys


def _describe(shape: se.Shape, number: int) -> str:
    """``<path id="path12">``, or ``<rect> (shape 3)`` for one without an id."""
    tag = {se.SimpleLine: "line", se.Polyline: "polyline", se.Polygon: "polygon",
           se.Rect: "rect", se.Circle: "circle", se.Ellipse: "ellipse"}.get(type(shape), "path")
    return f'<{tag} id="{shape.id}">' if shape.id else f"<{tag}> (shape {number})"


def _shapes(group: se.Group | se.SVG, outer: list[str]) -> Iterator[tuple[se.Shape, list[str]]]:
    """The shapes under `group` in document order, each with its ancestors' keys (nearest
    group first)."""
    for element in group:
        if isinstance(element, se.Group):
            yield from _shapes(element, _keys(element) + outer)
        elif isinstance(element, se.Shape):
            yield element, outer


def _number(x: float) -> str:
    if not math.isfinite(x):
        raise ValueError("the drawing's coordinates are not finite")
    return repr(float(x) + 0.0)  # + 0.0 turns -0.0 into 0.0


def _point(matrix: se.Matrix, p: Any) -> str:
    q = matrix.point_in_matrix_space(p)
    return f"{_number(q.x)} {_number(q.y)}"


def _subpaths(shape: se.Shape, matrix: se.Matrix) -> Iterator[tuple[str, bool]]:
    """SVG path data of each subpath of `shape` (in its own coordinates) mapped by `matrix`."""
    parts: list[str] = []
    closed = False
    for seg in se.Path(shape, transform=se.Matrix()):
        if isinstance(seg, se.Move):
            if len(parts) > 1:
                yield " ".join(parts), closed
            parts, closed = [f"M {_point(matrix, seg.end)}"], False
        elif not parts:
            continue  # svgelements starts every path with a Move; be safe about others
        elif isinstance(seg, se.Close):
            parts.append("Z")
            closed = True
        elif isinstance(seg, se.Line):
            parts.append(f"L {_point(matrix, seg.end)}")
        elif isinstance(seg, se.QuadraticBezier):
            parts.append(f"Q {_point(matrix, seg.control)} {_point(matrix, seg.end)}")
        elif isinstance(seg, se.CubicBezier):
            parts.append(
                f"C {_point(matrix, seg.control1)} {_point(matrix, seg.control2)} "
                f"{_point(matrix, seg.end)}"
            )
        elif isinstance(seg, se.Arc):
            pieces = max(1, math.ceil(abs(seg.sweep) / _ARC_PIECE))
            for c in seg.as_cubic_curves(pieces):
                parts.append(
                    f"C {_point(matrix, c.control1)} {_point(matrix, c.control2)} "
                    f"{_point(matrix, c.end)}"
                )
        else:  # pragma: no cover - svgelements has no other segment types
            raise ValueError(f"unsupported SVG segment {type(seg).__name__}")
    if len(parts) > 1:
        yield " ".join(parts), closed


def read_svg(path: str | os.PathLike[str], size: float | Sequence[float] | None = None) -> Drawing:
    """Read the stroked shapes of an SVG file as texture-space path data.

    Parameters
    ----------
    path : str or path-like
        The SVG file.
    size : float or (sx, sy), optional
        The texture rectangle the page maps onto: ``(sx, sy)``, or a number for the longer
        side with the page's proportions. Default: the longer side is 1.

    Returns
    -------
    Drawing

    Raises
    ------
    OSError
        If the file cannot be read.
    ValueError
        If it is not SVG, its page size is unknown, or `size` is not positive.

    Examples
    --------
    >>> import os, tempfile
    >>> from groovers.svg import read_svg
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     name = os.path.join(folder, "a.svg")
    ...     with open(name, "w") as f:
    ...         _ = f.write('<svg xmlns="http://www.w3.org/2000/svg" width="200" height="100">'
    ...                     '<line x1="20" y1="10" x2="180" y2="10" stroke="black" '
    ...                     'stroke-width="4"/></svg>')
    ...     drawing = read_svg(name)
    >>> drawing.size, drawing.strokes[0].d, drawing.strokes[0].width
    ((1.0, 0.5), 'M 0.1 0.45 L 0.9 0.45', 0.02)
    """
    name = os.fspath(path)
    with open(name, "rb") as f:  # OSError as it is, before svgelements sees the file
        data = f.read()
    try:
        # reify=False: shapes keep their own coordinates and their transform (viewBox and
        # groups included), so arcs are converted before any shear or mirror (see above).
        svg = se.SVG.parse(io.BytesIO(data), reify=False)
    except ElementTree.ParseError as e:
        raise ValueError(f"{name}: not an SVG file ({e})") from None
    if not isinstance(svg, se.SVG):
        raise ValueError(f"{name}: not an SVG file (no <svg> element)")
    page = _page(svg, name)
    sx, sy = _texture_size(size, page)
    # Page (CSS px, y down) -> texture (u right, v up).
    to_texture = se.Matrix(sx / page[0], 0, 0, -sy / page[1], 0, sy)
    width_scale = math.sqrt(sx / page[0] * sy / page[1])
    strokes: list[Stroke] = []
    for index, (shape, outer) in enumerate(_shapes(svg, [])):
        if shape.stroke is None or shape.stroke.value is None:
            continue  # no stroke: not a feature
        matrix = se.Matrix(shape.transform) * to_texture
        keys = tuple(_keys(shape) + outer)
        element = _describe(shape, index + 1)
        width = float(shape.implicit_stroke_width) * width_scale
        for d, closed in _subpaths(shape, matrix):
            strokes.append(Stroke(d, closed, width, element, keys))
    return Drawing((sx, sy), page, tuple(strokes))
