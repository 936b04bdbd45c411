"""Glyphs as :func:`groovers.text` lays them out: contours in the font's own units.

Both kinds of font become the same data here, so that the layout in :mod:`groovers.fonts` is
written once: :mod:`groovers._hershey` (single-stroke fonts) and :mod:`groovers._outline`
(TrueType and OpenType through fontTools) each make a :class:`Font` whose glyphs hold their
contours with the y axis pointing *up* and the origin on the baseline at the glyph's pen
position, in font units. This module depends on no other part of groovers.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Literal, TypeAlias

__all__ = ["Contour", "Font", "Glyph", "Point", "Segment"]

Point: TypeAlias = tuple[float, float]

#: One piece of a contour after the previous point: ``(end,)`` a line, ``(control, end)`` a
#: quadratic Bézier, ``(control1, control2, end)`` a cubic Bézier.
Segment: TypeAlias = tuple[Point, ...]


@dataclasses.dataclass(frozen=True)
class Contour:
    """One stroke (single-stroke font) or one outline contour (outline font).

    Attributes
    ----------
    start : (x, y)
        The first point.
    segments : tuple of Segment
        The pieces after `start`, each ending where the next begins.
    closed : bool
        The contour returns to `start` (a final straight line when the last piece ends
        elsewhere).
    """

    start: Point
    segments: tuple[Segment, ...]
    closed: bool

    @property
    def is_polyline(self) -> bool:
        """Every piece is a straight line."""
        return all(len(s) == 1 for s in self.segments)


@dataclasses.dataclass(frozen=True)
class Glyph:
    """A character's drawing: its contours and how far it moves the pen, in font units."""

    advance: float
    contours: tuple[Contour, ...]


@dataclasses.dataclass(frozen=True)
class Font:
    """A loaded font, as the layout needs it.

    Attributes
    ----------
    name : str
        How messages name it: the Hershey font's name, or the file.
    kind : {"stroke", "outline"}
        Single-stroke contours (centrelines, open or closed), or closed outlines whose ink
        lies on their left (outer contours counter-clockwise with y up, holes clockwise).
    cap_height : float
        The height of a capital letter above the baseline, in font units (what ``height``
        scales to).
    line_pitch : float
        Baseline to baseline of consecutive lines, in font units.
    space : float
        The advance of a space, in font units (for ``missing="space"``).
    glyph : callable
        The glyph of one character, or None where the font has none.
    """

    name: str
    kind: Literal["stroke", "outline"]
    cap_height: float
    line_pitch: float
    space: float
    glyph: Callable[[str], Glyph | None]
