"""Carved text: the characters of a string as :class:`~groovers.Path` features.

:func:`text` lays a string out in texture space and returns one path per stroke or contour:

- **Single-stroke (engraving) fonts** — the Hershey fonts, from the
  `Hershey-Fonts <https://pypi.org/project/Hershey-Fonts/>`_ package — give the centrelines
  an engraving tool follows: open or closed polylines, for a groove profile such as a V. The
  points are the font's own integer coordinates, scaled and moved, and nothing else.
- **Outline fonts** — a TrueType or OpenType file, read with
  `fontTools <https://pypi.org/project/fonttools/>`_ — give closed paths around each
  letter's ink, as SVG path data with the font's own Béziers, for a *one-sided* profile: the
  ink is on each path's left, so a profile with x >= 0 cuts into the letters (a border inside
  them, or with a wide enough profile the whole letter), one with x <= 0 around them.

See docs/text.md for the metrics and the Hershey fonts' acknowledgement.
"""

from __future__ import annotations

import math
import numbers
import os
import unicodedata
from collections.abc import Callable, Iterable, Sequence
from typing import Literal

from groovers import _hershey
from groovers._glyphs import Contour, Font, Glyph
from groovers.scene import Cap, Path

__all__ = ["DEFAULT_FONT", "OUTLINE_SUFFIXES", "hershey_fonts", "text"]

#: The font :func:`text` uses by default: Hershey's Roman Simplex, a plain single-stroke sans.
DEFAULT_FONT = _hershey.DEFAULT

#: File name endings that make `font` a file rather than a Hershey font's name.
OUTLINE_SUFFIXES = (".ttf", ".otf", ".ttc", ".otc")

Align = Literal["left", "center", "right"]
Missing = Literal["error", "space"]


def hershey_fonts() -> tuple[str, ...]:
    """The names of the Hershey fonts :func:`text` can use, sorted.

    Examples
    --------
    >>> from groovers.fonts import hershey_fonts
    >>> "futural" in hershey_fonts() and "scripts" in hershey_fonts()
    True
    """
    return _hershey.names()


def _finite(value: object, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"text {what}: expected a number, got {type(value).__name__}")
    x = float(value)
    if not math.isfinite(x):
        raise ValueError(f"text {what}: must be a finite number, got {x!r}")
    return x


def _point(value: object, what: str) -> tuple[float, float]:
    # Any iterable of two numbers: a tuple, a list, a numpy array.
    if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        raise TypeError(f"text {what}: expected (u, v), got {type(value).__name__}")
    items = tuple(value)
    if len(items) != 2:
        raise ValueError(f"text {what}: expected (u, v), got {len(items)} numbers")
    return _finite(items[0], f"{what}[0]"), _finite(items[1], f"{what}[1]")


def _load(font: str | os.PathLike[str]) -> Font:
    if isinstance(font, os.PathLike) or (
        isinstance(font, str) and (font.lower().endswith(OUTLINE_SUFFIXES) or os.sep in font
                                   or "/" in font)
    ):
        from groovers import _outline  # fontTools is imported only for outline fonts

        return _outline.load(font)
    if not isinstance(font, str):
        raise TypeError(f"text font: expected a Hershey font's name or a file path, got "
                        f"{type(font).__name__}")
    return _hershey.load(font)


def _number(x: float) -> str:
    return repr(x + 0.0)  # + 0.0 turns -0.0 into 0.0


def text(
    string: str,
    at: Sequence[float] = (0.0, 0.0),
    height: float = 0.1,
    profile: str = "v",
    font: str | os.PathLike[str] = DEFAULT_FONT,
    *,
    material: str | None = None,
    spacing: float = 0.0,
    line_spacing: float | None = None,
    align: Align = "left",
    angle_deg: float = 0.0,
    cap: Cap = "round",
    tolerance: float | None = None,
    missing: Missing = "error",
) -> list[Path]:
    """The paths that carve `string` into a surface, in a single-stroke or an outline font.

    Each stroke of a single-stroke (Hershey) font becomes an open or closed polyline path, the
    font's own points scaled and moved; each contour of an outline font (a .ttf or .otf file)
    a closed path of the font's own lines and Béziers, with the letter's ink on its left, for
    a one-sided profile. Add the paths to a :class:`~groovers.Surface` with the profile named
    `profile` (and the material `material`) in it.

    Parameters
    ----------
    string : str
        The text. ``"\\n"`` starts a new line (``"\\r\\n"`` too); other control characters
        are errors.
    at : (u, v), default (0, 0)
        Where the first line's baseline starts (for ``align="left"``; its middle or end for
        ``"center"`` or ``"right"``), in texture units.
    height : float, default 0.1
        The height of a capital letter above the baseline, in texture units (positive). The
        font is scaled by ``height / cap height``: for the Hershey fonts 21 font units (a
        capital runs from y = -12 to the baseline at y = 9).
    profile : str, default "v"
        The name of the profile every path uses (a V or round groove for a single-stroke
        font, a one-sided profile for an outline font).
    font : str or path-like, default "futural"
        A Hershey font's name (:func:`hershey_fonts`; e.g. ``"futural"``, ``"rowmans"``,
        ``"scripts"``, ``"gothiceng"``), or the path of a TrueType or OpenType file (a path
        object, or a string ending in .ttf/.otf/.ttc/.otc or containing a ``/``).
    material : str, optional
        The material of every path; default the surface's base material.
    spacing : float, default 0
        Extra space after each character (tracking), in texture units; negative tightens.
    line_spacing : float, optional
        Baseline to baseline of consecutive lines, in texture units (positive); lines run
        downwards (towards -v). Default the font's: for the Hershey fonts their bottom line to
        cap line plus 4 units (32 units, about 1.52 `height`, for ``futural``), for outline
        fonts ``hhea``'s ascender - descender + line gap.
    align : {"left", "center", "right"}, default "left"
        Which point of each line's width `at` is: its start, middle or end (each line aligned
        on its own). A line's width is the sum of its characters' advances plus `spacing`
        between them.
    angle_deg : float, default 0
        Turns the whole text about `at` by this many degrees, counter-clockwise (from +u
        towards +v).
    cap : {"round", "butt"}, default "round"
        The free ends of a single-stroke font's open strokes (see :class:`~groovers.Path`).
    tolerance : float, optional
        For an outline font's curves: the largest distance between a curve and its polyline
        (:class:`~groovers.Path`); default the surface's (a quarter of its narrowest profile).
    missing : {"error", "space"}, default "error"
        What a character the font has no glyph for does: raise ValueError naming it, or
        leave a gap as wide as a space.

    Returns
    -------
    list of Path
        In reading order: line by line, character by character, each glyph's strokes or
        contours in the font's order. Spaces make no paths (an empty list for blank text).

    Raises
    ------
    ValueError
        A bad number (``height`` <= 0, a NaN...), an unknown Hershey font, a file that is not
        a font, a character the font lacks (with ``missing="error"``) or a control character;
        the message starts with ``text`` and the argument.
    OSError
        If an outline font's file cannot be read.

    Examples
    --------
    >>> import groovers

    With a `height` of 21, the cap height of the Hershey fonts, texture units are font units:

    >>> paths = groovers.text("HI", at=(0, 0), height=21, profile="v")
    >>> len(paths), paths[0].points  # H's left stem, from the cap line down to the baseline
    (4, ((4.0, 21.0), (4.0, 0.0)))
    >>> [p.points[0][0] for p in paths]  # H's strokes, then I's (H advances 22 units)
    [4.0, 18.0, 4.0, 26.0]
    """
    if not isinstance(string, str):
        raise TypeError(f"text string: expected a str, got {type(string).__name__}")
    u0, v0 = _point(at, "at")
    size = _finite(height, "height")
    if not size > 0:
        raise ValueError(f"text height: must be positive, got {size!r}")
    track = _finite(spacing, "spacing")
    turn = math.radians(_finite(angle_deg, "angle_deg"))
    if not isinstance(profile, str):
        raise TypeError(f"text profile: expected a profile's name, got {type(profile).__name__}")
    if material is not None and not isinstance(material, str):
        raise TypeError(f"text material: expected a material's name, got {type(material).__name__}")
    if align not in ("left", "center", "right"):
        raise ValueError(f"text align: expected 'left', 'center' or 'right', got {align!r}")
    if missing not in ("error", "space"):
        raise ValueError(f"text missing: expected 'error' or 'space', got {missing!r}")
    loaded = _load(font)
    scale = size / loaded.cap_height
    if line_spacing is None:
        pitch = loaded.line_pitch * scale
    else:
        pitch = _finite(line_spacing, "line_spacing")
        if not pitch > 0:
            raise ValueError(f"text line_spacing: must be positive, got {pitch!r}")

    cos, sin = math.cos(turn), math.sin(turn)

    def place(x: float, y: float) -> tuple[float, float]:
        # Layout coordinates (texture units, from `at`) turned about `at`, then moved there.
        return (u0 + x * cos - y * sin + 0.0, v0 + x * sin + y * cos + 0.0)

    paths: list[Path] = []
    offset = 0
    for row, line in enumerate(string.replace("\r\n", "\n").split("\n")):
        glyphs = _glyphs(line, offset, loaded, missing)
        offset += len(line) + 1
        advances = [(g.advance if g is not None else loaded.space) * scale for g in glyphs]
        width = sum(advances) + track * max(len(glyphs) - 1, 0)
        pen = {"left": 0.0, "center": -width / 2, "right": -width}[align]
        baseline = -row * pitch
        for glyph, advance in zip(glyphs, advances):
            if glyph is not None:
                def to_texture(x: float, y: float, pen: float = pen) -> tuple[float, float]:
                    # Font units from the glyph's origin -> layout -> texture coordinates.
                    return place(pen + x * scale, baseline + y * scale)

                paths.extend(_path(c, to_texture, profile, material, cap, tolerance)
                             for c in glyph.contours)
            pen += advance + track
    return paths


def _glyphs(line: str, offset: int, font: Font, missing: Missing) -> list[Glyph | None]:
    """The glyphs of one line (None: a gap of a space), its characters checked; `offset` is
    the index of its first character in the text, for messages."""
    glyphs = []
    for i, ch in enumerate(line):
        if unicodedata.category(ch) == "Cc":
            raise ValueError(f"text string: control character {ch!r} at index {offset + i} "
                             "(only '\\n' is allowed, to start a new line)")
        glyph = font.glyph(ch)
        if glyph is None and missing == "error":
            raise ValueError(
                f"text string: font {font.name} has no glyph for {ch!r} (U+{ord(ch):04X}) at "
                f"index {offset + i}; pass missing='space' to leave a gap"
            )
        glyphs.append(glyph)
    return glyphs


def _path(
    contour: Contour,
    place: Callable[[float, float], tuple[float, float]],
    profile: str,
    material: str | None,
    cap: Cap,
    tolerance: float | None,
) -> Path:
    """One contour in texture coordinates: a polyline path, or SVG path data with curves."""
    if contour.is_polyline:
        points = [place(*contour.start), *(place(*s[0]) for s in contour.segments)]
        return Path(points, profile, material, contour.closed, cap)
    parts = ["M " + " ".join(_number(c) for c in place(*contour.start))]
    for segment in contour.segments:
        command = "LQC"[len(segment) - 1]
        parts.append(command + " " + " ".join(_number(c) for p in segment for c in place(*p)))
    if contour.closed:
        parts.append("Z")
    return Path(None, profile, material, cap=cap, d=" ".join(parts), tolerance=tolerance)
