"""Outline fonts (TrueType, OpenType/CFF) as :class:`groovers._glyphs.Font`, read with fontTools.

Each glyph's outline is drawn through a fontTools pen into closed contours of lines, quadratic
and cubic Béziers with the font's own control points (TrueType's implied on-curve points made
explicit), so nothing is approximated here: the curves are flattened when the scene is loaded,
within the paths' ``tolerance`` (docs/semantics.md, "Curves").

Contours run with the ink on their left: TrueType (``glyf``) outlines are clockwise around the
ink by convention and are reversed; CFF outlines are counter-clockwise already. So a one-sided
profile whose points have x >= 0 cuts into the letters, and one with x <= 0 around them.

Metrics: the cap height is the ``OS/2`` table's ``sCapHeight``, else the top of the glyph of
"H", else the ascender; the line pitch is ``hhea``'s ascender - descender + line gap; the
advances are ``hmtx``'s (no kerning).
"""

from __future__ import annotations

import functools
import io
import os
from typing import Any

from groovers._glyphs import Contour, Font, Glyph, Point, Segment

__all__ = ["load"]


def _fonttools() -> Any:
    try:
        import fontTools.ttLib  # type: ignore[import-untyped]  # no stubs
    except ImportError:  # pragma: no cover - a declared dependency
        raise ImportError("outline fonts need fontTools: pip install fonttools") from None
    return fontTools.ttLib


def _contour_pen() -> Any:
    """A fontTools pen class that collects :class:`Contour` objects."""
    from fontTools.pens.basePen import BasePen  # type: ignore[import-untyped]

    class ContourPen(BasePen):  # type: ignore[misc]  # an untyped base
        def __init__(self, glyph_set: Any) -> None:
            super().__init__(glyph_set)
            self.contours: list[Contour] = []
            self._start: Point | None = None
            self._segments: list[Segment] = []

        def _flush(self, closed: bool) -> None:
            if closed and self._segments and self._segments[-1] == (self._start,):
                self._segments.pop()  # a line back to the start: the same as closing
            if self._start is not None and self._segments:
                self.contours.append(Contour(self._start, tuple(self._segments), closed))
            self._start, self._segments = None, []

        def _moveTo(self, pt: Point) -> None:
            self._flush(False)  # a contour left open without endPath (not in valid fonts)
            self._start = (float(pt[0]), float(pt[1]))

        def _lineTo(self, pt: Point) -> None:
            self._segments.append(((float(pt[0]), float(pt[1])),))

        def _qCurveToOne(self, pt1: Point, pt2: Point) -> None:
            self._segments.append(tuple((float(x), float(y)) for x, y in (pt1, pt2)))

        def _curveToOne(self, pt1: Point, pt2: Point, pt3: Point) -> None:
            self._segments.append(tuple((float(x), float(y)) for x, y in (pt1, pt2, pt3)))

        def _closePath(self) -> None:
            self._flush(True)

        def _endPath(self) -> None:
            self._flush(False)

    return ContourPen


def _cap_height(font: Any, glyph_set: Any, cmap: dict[int, str]) -> float:
    os2 = font.get("OS/2")
    if os2 is not None and getattr(os2, "sCapHeight", 0) > 0:  # OS/2 version 2 and later
        return float(os2.sCapHeight)
    if ord("H") in cmap:
        from fontTools.pens.boundsPen import BoundsPen  # type: ignore[import-untyped]

        pen = BoundsPen(glyph_set)
        glyph_set[cmap[ord("H")]].draw(pen)
        if pen.bounds is not None and pen.bounds[3] > 0:
            return float(pen.bounds[3])
    return float(font["hhea"].ascent)


@functools.cache
def _load(path: str, mtime_ns: int) -> Font:
    """:func:`load` of a file as it was at `mtime_ns` (a changed file is read again)."""
    ttlib = _fonttools()
    with open(path, "rb") as f:  # OSError as it is; and no file left open by fontTools
        data = f.read()
    try:
        font = ttlib.TTFont(io.BytesIO(data), lazy=True)
        cmap = font.getBestCmap()
        glyph_set = font.getGlyphSet()
        hmtx, hhea = font["hmtx"], font["hhea"]
    except Exception as e:  # fontTools raises many kinds on a file that is not a font
        raise ValueError(
            f"text font: {path} cannot be read as a TrueType or OpenType font: {e}"
        ) from None
    if not cmap:
        raise ValueError(f"text font: {path} maps no characters to glyphs (no usable cmap table)")
    from fontTools.pens.reverseContourPen import ReverseContourPen  # type: ignore[import-untyped]

    reverse = "glyf" in font  # TrueType contours are clockwise around the ink
    contour_pen = _contour_pen()
    cap = _cap_height(font, glyph_set, cmap)
    if not cap > 0:
        raise ValueError(
            f"text font: {path} gives no cap height (OS/2, 'H' and ascender all <= 0)"
        )

    @functools.cache
    def glyph(ch: str) -> Glyph | None:
        name = cmap.get(ord(ch))
        if name is None:
            return None
        pen = contour_pen(glyph_set)
        try:
            # lazy=True: a damaged glyph shows only now, when it is drawn.
            glyph_set[name].draw(ReverseContourPen(pen) if reverse else pen)
            advance = float(hmtx[name][0])
        except Exception as e:
            raise ValueError(
                f"text font: {path}: glyph {name!r} (for {ch!r}) cannot be read: {e}"
            ) from None
        return Glyph(advance, tuple(pen.contours))

    space_name = cmap.get(ord(" "))
    space = float(hmtx[space_name][0]) if space_name is not None else cap * 0.75
    return Font(
        name=path,
        kind="outline",
        cap_height=cap,
        line_pitch=float(hhea.ascent - hhea.descent + hhea.lineGap),
        space=space,
        glyph=glyph,
    )


def load(path: str | os.PathLike[str]) -> Font:
    """The outline font in file `path` (.ttf, .otf; the first font of a collection).

    Raises
    ------
    OSError
        If the file cannot be read.
    ValueError
        If it is not a font fontTools can read, or has no character map.
    """
    name = os.fspath(path)
    return _load(name, os.stat(name).st_mtime_ns)
