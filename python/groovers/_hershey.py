"""The Hershey fonts (single-stroke, engraving fonts) as :class:`groovers._glyphs.Font`.

The glyph data come from the `Hershey-Fonts <https://pypi.org/project/Hershey-Fonts/>`_
package (MIT licence; the font data are Dr. A. V. Hershey's, digitised at the U.S. National
Bureau of Standards, in the format of James Hurt's Usenet distribution), which holds 32 fonts
and maps each onto ASCII from the space on. Its coordinates are small integers with the origin
at the glyph's centre and y pointing *down*: the normal fonts put the cap line at y = -12, the
baseline at y = 9 and the bottom of the descenders at y = 16 (21 for the script fonts), and
each glyph gives its own left and right side. Here they become y-up contours with the origin on
the baseline at the glyph's left side (:mod:`groovers._glyphs`).
"""

from __future__ import annotations

import functools
from typing import Any

from groovers._glyphs import Contour, Font, Glyph

__all__ = ["DEFAULT", "load", "names"]

#: The default font: Hershey's Roman Simplex ("futura light"), a plain single-stroke sans.
DEFAULT = "futural"

#: The fonts give no line spacing (Hershey's documentation: "the top line and bottom line,
#: which are normally used to define vertical spacing, are not given"); this many units of
#: gap go between one line's descenders and the next line's capitals.
_LINE_GAP = 4


def _package() -> Any:
    try:
        from HersheyFonts import HersheyFonts  # type: ignore[import-untyped]  # no stubs
    except ImportError:  # pragma: no cover - a declared dependency
        raise ImportError(
            "the Hershey fonts need the Hershey-Fonts package: pip install Hershey-Fonts"
        ) from None
    return HersheyFonts


@functools.cache
def names() -> tuple[str, ...]:
    """The Hershey fonts available, sorted (``futural``, ``rowmans``, ``scripts``, ...)."""
    return tuple(sorted(_package()().default_font_names))


def _glyph(g: Any, base: float) -> Glyph:
    """One glyph of the package, y up from the baseline, x from its left side."""
    contours = []
    left = g.left_offset
    for stroke in g.strokes:
        points = [(float(x - left), float(base - y)) for x, y in stroke]
        # A stroke that returns to its start is a closed path (a mitred corner there, rather
        # than two round caps on top of each other).
        closed = len(points) > 3 and points[0] == points[-1]
        if closed:
            points.pop()
        if len(set(points)) < 2:
            continue  # nothing to sweep (the fonts hold none; be safe)
        contours.append(Contour(points[0], tuple((p,) for p in points[1:]), closed))
    return Glyph(float(g.char_width), tuple(contours))


@functools.cache
def load(name: str) -> Font:
    """The Hershey font `name`.

    Raises
    ------
    ValueError
        If there is no such font (the message lists those there are).
    """
    available = names()
    if name not in available:
        raise ValueError(
            f"text font: no Hershey font {name!r}; expected one of {', '.join(available)}, or the "
            "path of a .ttf or .otf file"
        )
    package = _package()()
    package.load_default_font(name)
    options = package.render_options
    cap, base, bottom = options["cap_line"], options["base_line"], options["bottom_line"]
    table = {ch: _glyph(g, base) for ch, g in package.all_glyphs.items()}
    space = table[" "].advance if " " in table else float(base - cap) * 0.75
    return Font(
        name=name,
        kind="stroke",
        cap_height=float(base - cap),
        line_pitch=float(bottom - cap + _LINE_GAP),
        space=space,
        glyph=table.get,
    )
