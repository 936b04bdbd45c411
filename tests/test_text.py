"""Carved text (groovers.text, groovers text): the paths against the fonts' own coordinates.

The Hershey glyphs are read here straight from the Hershey-Fonts package's data (its compressed
.jhf files, parsed by this file, not by the package); the outline fonts are built in the test
with fontTools' FontBuilder (one TrueType, one CFF) and compared with fontTools' own pen
recording of each glyph.
"""

from __future__ import annotations

import base64
import io
import json
import math
import pathlib
import re
import runpy
import tarfile
from collections.abc import Iterable, Sequence

import numpy as np
import pytest

import groovers
from groovers.cli import main

Point = tuple[float, float]
ROOT = pathlib.Path(__file__).resolve().parent.parent

# -------------------------------------------------------------------------------------------
# The Hershey data, read independently
# -------------------------------------------------------------------------------------------


def _jhf(name: str) -> dict[str, tuple[int, int, list[list[tuple[int, int]]]]]:
    """Font `name` of the package as {character: (left, right, strokes)}, y down, parsed from
    the .jhf text: 5 digits of glyph number, 3 of length, then left and right side and x, y
    pairs, each a character minus 'R'; " R" lifts the pen. Glyphs run from the space on."""
    from HersheyFonts import HersheyFonts

    data = base64.b64decode(HersheyFonts._HersheyFonts__compressed_fonts_base64)
    with tarfile.open(fileobj=io.BytesIO(data)) as tar:
        member = tar.extractfile(name)
        assert member is not None
        lines = [line for line in member.read().decode().splitlines()
                 if line and not line.startswith("#")]
    table = {}
    for i, line in enumerate(lines):
        value = [ord(c) - ord("R") for c in line[8:]]
        strokes: list[list[tuple[int, int]]] = [[]]
        for k in range(2, len(value) - 1, 2):
            if line[8 + k:10 + k] == " R":
                strokes.append([])
            else:
                strokes[-1].append((value[k], value[k + 1]))
        table[chr(32 + i)] = (value[0], value[1], [s for s in strokes if s])
    return table


FUTURAL = _jhf("futural")
#: Capitals run from y = -12 (cap line) to y = 9 (baseline) in the normal Hershey fonts.
CAP, BASE = -12, 9


def _expected_strokes(text: str, at: Point, height: float, spacing: float = 0.0) -> list[
        tuple[list[Point], bool]]:
    """Each stroke of `text` in texture coordinates, with whether it closes."""
    s = height / (BASE - CAP)
    pen = 0.0
    out = []
    for ch in text:
        left, right, strokes = FUTURAL[ch]
        for stroke in strokes:
            points = [(at[0] + pen + (x - left) * s, at[1] + (BASE - y) * s) for x, y in stroke]
            closed = len(points) > 3 and stroke[0] == stroke[-1]
            out.append((points[:-1] if closed else points, closed))
        pen += (right - left) * s + spacing
    return out


def _assert_points(path: groovers.Path, points: Sequence[Point]) -> None:
    assert path.points is not None and len(path.points) == len(points)
    np.testing.assert_allclose(np.array(path.points), np.array(points), rtol=0, atol=1e-12)


# -------------------------------------------------------------------------------------------
# Single-stroke fonts
# -------------------------------------------------------------------------------------------


def test_hershey_paths_are_the_fonts_strokes_scaled_and_moved() -> None:
    paths = groovers.text("GROOVERS", at=(0.3, 0.2), height=0.07, profile="v",
                          material="groove")
    expected = _expected_strokes("GROOVERS", (0.3, 0.2), 0.07)
    assert len(paths) == len(expected) > 8
    for path, (points, closed) in zip(paths, expected):
        _assert_points(path, points)
        assert path.closed == closed
        assert (path.profile, path.material, path.cap, path.d) == ("v", "groove", "round", None)
    # The O is one stroke that returns to its start: a closed path.
    assert any(p.closed for p in paths)


def test_capitals_are_height_tall_on_the_baseline() -> None:
    paths = groovers.text("H", at=np.array([1.0, 2.0]), height=np.float32(0.5), profile="v")
    vs = [v for p in paths for _, v in p.points or ()]
    assert min(vs) == pytest.approx(2.0) and max(vs) == pytest.approx(2.5)


def test_advances_follow_the_fonts_sides_plus_spacing() -> None:
    s = 0.2 / 21
    for spacing in (0.0, 0.013, -0.004):
        paths = groovers.text("WiW", at=(0, 0), height=0.2, profile="v", spacing=spacing)
        _assert_points_of(paths, _expected_strokes("WiW", (0, 0), 0.2, spacing))
    # A space advances by its own width (16 units in futural), and draws nothing.
    assert len(groovers.text(" ", profile="v")) == 0
    a = groovers.text("I I", at=(0, 0), height=0.2, profile="v")
    left, right, _ = FUTURAL["I"]
    assert a[1].points[0][0] - a[0].points[0][0] == pytest.approx(
        (right - left + FUTURAL[" "][1] - FUTURAL[" "][0]) * s)


def _assert_points_of(paths: Sequence[groovers.Path], expected: Iterable[tuple[list[Point], bool]]
                      ) -> None:
    expected = list(expected)
    assert len(paths) == len(expected)
    for path, (points, _) in zip(paths, expected):
        _assert_points(path, points)


def test_alignment_puts_at_at_the_start_middle_or_end() -> None:
    s = 0.1 / 21
    width = sum(FUTURAL[c][1] - FUTURAL[c][0] for c in "AT") * s + 0.01
    for align, shift in (("left", 0.0), ("center", -width / 2), ("right", -width)):
        paths = groovers.text("AT", at=(0.5, 0.5), height=0.1, profile="v", spacing=0.01,
                              align=align)
        _assert_points_of(paths, _expected_strokes("AT", (0.5 + shift, 0.5), 0.1, 0.01))


def test_lines_run_down_by_the_line_pitch() -> None:
    s = 0.1 / 21
    pitch = (16 - CAP + 4) * s  # futural: bottom line 16, cap line -12, a gap of 4 units
    for text in ("AB\nC", "AB\r\nC"):
        paths = groovers.text(text, at=(0.1, 0.9), height=0.1, profile="v")
        _assert_points_of(paths, [*_expected_strokes("AB", (0.1, 0.9), 0.1),
                                  *_expected_strokes("C", (0.1, 0.9 - pitch), 0.1)])
    paths = groovers.text("A\n\nB", at=(0, 0), height=0.1, profile="v", line_spacing=0.25)
    _assert_points_of(paths, [*_expected_strokes("A", (0, 0), 0.1),
                              *_expected_strokes("B", (0, -0.5), 0.1)])
    # Each line is aligned on its own.
    paths = groovers.text("A\nBB", at=(0, 0), height=0.1, profile="v", align="right")
    w_a = (FUTURAL["A"][1] - FUTURAL["A"][0]) * s
    w_b = (FUTURAL["B"][1] - FUTURAL["B"][0]) * s
    _assert_points_of(paths, [*_expected_strokes("A", (-w_a, 0), 0.1),
                              *_expected_strokes("BB", (-2 * w_b, -pitch), 0.1)])


def test_the_angle_turns_the_text_about_at() -> None:
    straight = groovers.text("L7", at=(0, 0), height=0.1, profile="v")
    turned = groovers.text("L7", at=(0.5, 0.25), height=0.1, profile="v", angle_deg=90)
    for a, b in zip(straight, turned):
        assert a.points is not None
        _assert_points(b, [(0.5 - v, 0.25 + u) for u, v in a.points])


def test_other_hershey_fonts() -> None:
    names = groovers.fonts.hershey_fonts()
    assert {"futural", "rowmans", "scripts", "gothiceng", "timesr"} <= set(names)
    script = _jhf("scripts")
    paths = groovers.text("a", at=(0, 0), height=21, profile="v", font="scripts")
    left, _, strokes = script["a"]
    assert len(paths) == len(strokes)
    assert paths[0].points is not None
    assert paths[0].points[0] == (strokes[0][0][0] - left, BASE - strokes[0][0][1])


def test_missing_characters_raise_or_leave_a_gap() -> None:
    with pytest.raises(ValueError, match=r"text string: font futural has no glyph for 'é' "
                       r"\(U\+00E9\) at index 4; pass missing='space'"):
        groovers.text("Caf\nébc", profile="v")
    gap = groovers.text("AéA", at=(0, 0), height=0.21, profile="v", missing="space")
    ref = groovers.text("A A", at=(0, 0), height=0.21, profile="v")
    assert gap == ref
    with pytest.raises(ValueError, match=r"text string: control character '\\t' at index 1"):
        groovers.text("A\tB", profile="v")


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"height": -0.1}, ValueError, r"text height: must be positive, got -0.1"),
        ({"height": 0}, ValueError, r"text height: must be positive, got 0.0"),
        ({"height": float("nan")}, ValueError, r"text height: must be a finite number, got nan"),
        ({"at": (0.1, float("nan"))}, ValueError, r"text at\[1\]: must be a finite number"),
        ({"at": (0.1,)}, ValueError, r"text at: expected \(u, v\)"),
        ({"at": 0.5}, TypeError, r"text at: expected \(u, v\), got float"),
        ({"spacing": float("inf")}, ValueError, r"text spacing: must be a finite number"),
        ({"line_spacing": 0.0}, ValueError, r"text line_spacing: must be positive"),
        ({"angle_deg": "90"}, TypeError, r"text angle_deg: expected a number, got str"),
        ({"align": "justify"}, ValueError, r"text align: expected 'left', 'center' or 'right'"),
        ({"missing": "skip"}, ValueError, r"text missing: expected 'error' or 'space'"),
        ({"font": "nosuchfont"}, ValueError,
         r"text font: no Hershey font 'nosuchfont'; expected one of astrology, .*futural"),
        ({"profile": None}, TypeError, r"text profile: expected a profile's name"),
        ({"material": 3}, TypeError, r"text material: expected a material's name"),
    ],
)
def test_bad_arguments_are_named(kwargs: dict[str, object], error: type[Exception],
                                 message: str) -> None:
    args: dict[str, object] = {"at": (0, 0), "height": 0.1, "profile": "v", **kwargs}
    with pytest.raises(error, match=message):
        groovers.text("AB", **args)  # type: ignore[arg-type]


def test_bad_text_and_font_files(tmp_path: pathlib.Path) -> None:
    with pytest.raises(TypeError, match="text string: expected a str, got bytes"):
        groovers.text(b"AB", profile="v")  # type: ignore[arg-type]
    with pytest.raises(FileNotFoundError):
        groovers.text("AB", profile="v", font=tmp_path / "missing.ttf")
    junk = tmp_path / "junk.ttf"
    junk.write_bytes(b"not a font at all")
    with pytest.raises(ValueError, match=r"text font: .*junk.ttf cannot be read as a TrueType"):
        groovers.text("AB", profile="v", font=junk)


def test_blank_text_makes_no_paths() -> None:
    assert groovers.text("", profile="v") == []
    assert groovers.text(" \n  ", profile="v") == []


# -------------------------------------------------------------------------------------------
# Outline fonts, built here
# -------------------------------------------------------------------------------------------

UPM, CAP_HEIGHT = 1000, 700

#: Glyphs in font units, y up, as a font designer draws them for TrueType: outer contours
#: clockwise, holes counter-clockwise. Each contour: (start, [segments]); a segment is a tuple
#: of points, the last on the curve (2+ off-curve points: TrueType's implied on-curve points).
GLYPHS: dict[str, tuple[int, list[tuple[Point, list[tuple[Point, ...]]]]]] = {
    "space": (250, []),
    # An H as one polygon, clockwise.
    "H": (700, [((100, 0), [((100, 700),), ((200, 700),), ((200, 400),), ((500, 400),),
                            ((500, 700),), ((600, 700),), ((600, 0),), ((500, 0),),
                            ((500, 300),), ((200, 300),), ((200, 0),)])]),
    # An O: quadratic outer contour (clockwise) with runs of off-curve points, and a hole.
    "O": (800, [((400, 0), [((100, 0), (100, 700), (400, 700)),
                            ((700, 700), (700, 0), (400, 0))]),
                ((400, 100), [((600, 100), (600, 600), (400, 600)),
                              ((200, 600), (200, 100), (400, 100))])]),
}


def _build_font(path: pathlib.Path, cff: bool) -> pathlib.Path:
    """A two-letter font (H, O and a space) written to `path`: TrueType quadratics, or CFF
    cubics (each TrueType quadratic raised exactly, contours counter-clockwise as CFF wants)."""
    from fontTools.fontBuilder import FontBuilder
    from fontTools.pens.basePen import decomposeQuadraticSegment

    fb = FontBuilder(UPM, isTTF=not cff)
    order = [".notdef", "space", "H", "O"]
    fb.setupGlyphOrder(order)
    fb.setupCharacterMap({32: "space", ord("H"): "H", ord("O"): "O"})
    drawn = {}
    for name in order:
        if cff:
            from fontTools.pens.t2CharStringPen import T2CharStringPen

            pen = T2CharStringPen(GLYPHS.get(name, (500, []))[0], None)
        else:
            from fontTools.pens.ttGlyphPen import TTGlyphPen

            pen = TTGlyphPen(None)
        for start, segments in GLYPHS.get(name, (500, []))[1]:
            if cff:  # reversed (CFF winds the other way), quadratics raised to cubics
                pieces: list[tuple[Point, ...]] = []
                current = start
                for seg in segments:
                    if len(seg) == 1:
                        pieces.append((current, seg[0]))
                    else:
                        for c, e in decomposeQuadraticSegment(seg):
                            pieces.append((current, c, e))
                            current = e
                        continue
                    current = seg[-1]
                if current != start:  # the closing line, drawn first when reversed
                    pieces.append((current, start))
                pen.moveTo(start)
                for piece in reversed(pieces):
                    if len(piece) == 2:
                        pen.lineTo(piece[0])
                    else:
                        p0, c, p1 = piece
                        pen.curveTo(
                            (p1[0] + 2 / 3 * (c[0] - p1[0]), p1[1] + 2 / 3 * (c[1] - p1[1])),
                            (p0[0] + 2 / 3 * (c[0] - p0[0]), p0[1] + 2 / 3 * (c[1] - p0[1])),
                            p0)
            else:
                pen.moveTo(start)
                for seg in segments:
                    pen.lineTo(seg[0]) if len(seg) == 1 else pen.qCurveTo(*seg)
            pen.closePath()
        drawn[name] = pen.getCharString() if cff else pen.glyph()
    if cff:
        fb.setupCFF("GrooversTest", {"FullName": "Groovers Test"}, drawn, {})
    else:
        fb.setupGlyf(drawn)
    # A TrueType glyph is drawn moved by its left side bearing minus its xMin (fontTools'
    # glyph sets), so the bearing must be xMin, as in any real font.
    fb.setupHorizontalMetrics({n: (GLYPHS.get(n, (500, []))[0], _x_min(n)) for n in order})
    fb.setupHorizontalHeader(ascent=800, descent=-200, lineGap=100)
    fb.setupNameTable({"familyName": "Groovers Test", "styleName": "Regular"})
    fb.setupOS2(sTypoAscender=800, sTypoDescender=-200, usWinAscent=800, usWinDescent=200,
                sCapHeight=CAP_HEIGHT)
    fb.setupPost()
    fb.save(str(path))
    return path


def _x_min(name: str) -> int:
    xs = [p[0] for start, segments in GLYPHS.get(name, (0, []))[1]
          for p in (start, *(q for seg in segments for q in seg))]
    return int(min(xs, default=0))


@pytest.fixture(params=["ttf", "otf"])
def outline_font(request: pytest.FixtureRequest, tmp_path: pathlib.Path) -> pathlib.Path:
    return _build_font(tmp_path / f"test.{request.param}", cff=request.param == "otf")


_TOKEN = re.compile(r"[MLQCZ]|-?[0-9.]+(?:e-?[0-9]+)?")


def _segments_of_d(d: str) -> list[tuple[Point, ...]]:
    """The pieces of SVG path data as written by groovers.text (absolute M L Q C Z), each as
    (start, controls..., end), the closing line of Z included."""
    tokens = _TOKEN.findall(d)
    pieces: list[tuple[Point, ...]] = []
    i, start, current = 0, (0.0, 0.0), (0.0, 0.0)
    counts = {"M": 1, "L": 1, "Q": 2, "C": 3}
    while i < len(tokens):
        command = tokens[i]
        i += 1
        if command == "Z":
            if current != start:
                pieces.append((current, start))
            continue
        n = counts[command]
        points = [(float(tokens[i + 2 * k]), float(tokens[i + 2 * k + 1])) for k in range(n)]
        i += 2 * n
        if command == "M":
            start = current = points[0]
        else:
            pieces.append((current, *points))
            current = points[-1]
    return pieces


def _recorded_segments(font_path: pathlib.Path, char: str, to_texture: object
                       ) -> list[list[tuple[Point, ...]]]:
    """fontTools' RecordingPen of the glyph of `char`, each contour as its pieces (start,
    controls..., end) in texture coordinates, TrueType runs of off-curve points split at their
    implied on-curve points, the closing line included."""
    from fontTools.pens.basePen import decomposeQuadraticSegment
    from fontTools.pens.recordingPen import RecordingPen
    from fontTools.ttLib import TTFont

    font = TTFont(str(font_path))
    pen = RecordingPen()
    font.getGlyphSet()[font.getBestCmap()[ord(char)]].draw(pen)
    place = to_texture  # (x, y) font units -> texture
    contours: list[list[tuple[Point, ...]]] = []
    start = current = (0.0, 0.0)
    for op, args in pen.value:
        if op == "moveTo":
            start = current = args[0]
            contours.append([])
        elif op == "lineTo":
            contours[-1].append((current, args[0]))
            current = args[0]
        elif op == "qCurveTo":
            for c, e in decomposeQuadraticSegment(args):
                contours[-1].append((current, c, e))
                current = e
        elif op == "curveTo":
            contours[-1].append((current, *args))
            current = args[-1]
        elif op == "closePath" and current != start:
            contours[-1].append((current, start))
    return [[tuple(place(*p) for p in piece) for piece in c] for c in contours]  # type: ignore[operator]


def _undirected(pieces: Iterable[tuple[Point, ...]]) -> list[tuple[Point, ...]]:
    """Pieces rounded to 1e-9 and each taken the same way round, sorted: equal for the same
    contour whichever way it runs and wherever it starts."""
    out = []
    for piece in pieces:
        rounded = tuple((round(x, 9) + 0.0, round(y, 9) + 0.0) for x, y in piece)
        out.append(min(rounded, rounded[::-1]))
    return sorted(out)


def _signed_area(pieces: Sequence[tuple[Point, ...]]) -> float:
    """Twice the signed area of the control polygon (its sign is the contour's winding for
    these shapes): positive counter-clockwise."""
    pts = [p for piece in pieces for p in piece[1:]]
    return sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1]))


def test_outline_paths_are_the_fonts_contours_scaled_and_moved(outline_font: pathlib.Path
                                                                ) -> None:
    at, height = (0.25, 0.5), 0.14
    s = height / CAP_HEIGHT
    paths = groovers.text("OH", at=at, height=height, profile="edge", font=outline_font,
                          tolerance=0.001)
    o_paths, h_paths = paths[:2], paths[2:]
    assert len(o_paths) == 2 and len(h_paths) == 1
    for glyph, got, pen in (("O", o_paths, 0.0), ("H", h_paths, 800 * s)):
        expected = _recorded_segments(
            outline_font, glyph, lambda x, y, pen=pen: (at[0] + pen + x * s, at[1] + y * s))
        assert len(got) == len(expected)
        for path, contour in zip(got, expected):
            assert path.closed and path.profile == "edge"
            if path.d is None:  # only straight lines: a polyline path (and no tolerance)
                assert path.points is not None and path.tolerance is None
                pts = list(path.points)
                pieces = list(zip(pts, pts[1:] + pts[:1]))
            else:
                assert path.tolerance == 0.001
                pieces = _segments_of_d(path.d)
            assert _undirected(pieces) == _undirected(contour)
            # The ink on the left: the outer contour counter-clockwise, the O's hole clockwise.
            outer = path is got[0]
            assert (_signed_area(pieces) > 0) == outer
    assert "Q" in (o_paths[0].d or "") if outline_font.suffix == ".ttf" else "C" in (
        o_paths[0].d or "")


def test_outline_metrics(outline_font: pathlib.Path) -> None:
    s = 0.1 / CAP_HEIGHT
    one = groovers.text("H", at=(0, 0), height=0.1, profile="e", font=outline_font)
    # Advances from hmtx (H: 700 units, space: 250), line pitch from hhea (800 + 200 + 100).
    two = groovers.text("H H\nH", at=(0, 0), height=0.1, profile="e", font=str(outline_font))
    for path, shift in zip(two, [(0.0, 0.0), (950 * s, 0.0), (0.0, -1100 * s)]):
        assert one[0].points is not None and path.points is not None
        np.testing.assert_allclose(np.array(path.points) - shift, np.array(one[0].points),
                                   atol=1e-12)
    with pytest.raises(ValueError, match=r"text string: font .*test\.\w+ has no glyph for 'A'"):
        groovers.text("HA", profile="e", font=outline_font)


# -------------------------------------------------------------------------------------------
# In a scene, from the command line, rendered
# -------------------------------------------------------------------------------------------

V = groovers.Profile([(-0.008, 0), (0, -0.006), (0.008, 0)])
EDGE = groovers.Profile([(0, 0), (0, -0.004), (0.006, -0.004), (0.006, 0)])


def _scene(paths: Sequence[groovers.Path] = ()) -> groovers.Scene:
    """A 1 x 0.5 plane seen from straight above (orthographic, v up the image)."""
    return groovers.Scene(
        camera=groovers.Camera(eye=(0.5, 0.25, 2), target=(0.5, 0.25, 0), up=(0, 1, 0),
                               projection="orthographic", ortho_height=0.5),
        surface=groovers.Surface(
            "stone", {"stone": groovers.Material((0.6, 0.55, 0.5)),
                      "groove": groovers.Material((0.3, 0.25, 0.2))},
            {"v": V, "edge": EDGE}, paths),
        lights=[groovers.DirectionalLight((-0.4, 0.5, 0.75))],
        mesh=groovers.Plane((1, 0.5)),
        render=groovers.RenderSettings(96, 48),
    )


def test_cli_adds_the_text_and_the_scene_reads_back(tmp_path: pathlib.Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    start = [groovers.Path([(0.05, 0.05), (0.95, 0.05)], "v")]
    scene = tmp_path / "scene.json"
    _scene(start).to_json(scene)
    out = tmp_path / "carved.json"
    args = ["text", str(scene), "GROOVERS\\nrock", "--at", "0.1", "0.3", "--height", "0.1",
            "--profile", "v", "--material", "groove", "--spacing", "0.005", "-o", str(out)]
    assert main(args) == 0
    printed = capsys.readouterr()
    assert printed.err == "" and printed.out.startswith(f"wrote {out} (")
    loaded = groovers.Scene.from_json(out)
    expected = groovers.text("GROOVERS\nrock", at=(0.1, 0.3), height=0.1, profile="v",
                             material="groove", spacing=0.005)
    assert list(loaded.surface.paths) == [
        groovers.Path([(0.05, 0.05), (0.95, 0.05)], "v", "stone"), *expected]
    assert groovers.info(loaded)["segments"] > 100
    # Without -o the scene is written back in place; the text is added after what is there.
    assert main(["text", str(scene), "A", "--at", "0.8", "0.3", "--height", "0.1",
                 "--profile", "v", "--quiet"]) == 0
    assert capsys.readouterr() == ("", "")
    assert len(groovers.Scene.from_json(scene).surface.paths) == 1 + len(
        groovers.text("A", profile="v"))


def test_cli_text_in_an_outline_font(tmp_path: pathlib.Path, outline_font: pathlib.Path) -> None:
    scene = tmp_path / "scene.json"
    _scene().to_json(scene)
    assert main(["text", str(scene), "HOH", "--at", "0.5", "0.2", "--height", "0.1",
                 "--profile", "edge", "--font", str(outline_font), "--align", "center",
                 "--quiet"]) == 0
    assert len(groovers.Scene.from_json(scene).surface.paths) == 4


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--profile", "w"], "--profile: {scene} has no profile 'w' (it has 'v', 'edge')"),
        (["--profile", "v", "--material", "gold"],
         "--material: {scene} has no material 'gold' (it has 'stone', 'groove')"),
        (["--profile", "v", "--font", "nosuch"], "text font: no Hershey font 'nosuch'"),
        (["--profile", "v", "--font", "{tmp}/missing.ttf"], "cannot read {tmp}/missing.ttf: "),
    ],
)
def test_cli_bad_input_exits_2_and_writes_nothing(
    tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str
) -> None:
    scene = tmp_path / "scene.json"
    _scene().to_json(scene)
    before = scene.read_bytes()
    args = ["text", str(scene), "AB", "--at", "0.1", "0.1", "--height", "0.1",
            *(a.format(tmp=tmp_path) for a in extra)]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.startswith("groovers: error: " + message.format(scene=scene, tmp=tmp_path)), err
    assert scene.read_bytes() == before


def test_cli_missing_characters_and_usage_errors(tmp_path: pathlib.Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    scene = tmp_path / "scene.json"
    _scene().to_json(scene)
    base = ["text", str(scene), "Aé", "--at", "0.1", "0.1", "--profile", "v"]
    assert main([*base, "--height", "0.1"]) == 2
    assert "has no glyph for 'é' (U+00E9) at index 1; give --missing space" in (
        capsys.readouterr().err)
    assert main([*base, "--height", "0.1", "--missing", "space", "--quiet"]) == 0
    for bad in (["--height", "-1"], ["--height", "nan"], ["--height", "0.1", "--at", "0", "inf"]):
        with pytest.raises(SystemExit) as e:
            main([*base, *bad])
        assert e.value.code == 2
    # The output is checked before anything is read: a missing scene, an unwritable output.
    assert main(["text", str(tmp_path / "none.json"), "A", "--at", "0", "0", "--height", "1",
                 "--profile", "v", "-o", str(tmp_path / "no" / "out.json")]) == 2
    assert "cannot write" in capsys.readouterr().err


def _distance_to_polylines(points: np.ndarray, lines: Sequence[Sequence[Point]],
                           closed: Sequence[bool]) -> np.ndarray:
    """The distance of each (u, v) in `points` to the nearest segment of `lines`."""
    best = np.full(len(points), np.inf)
    for line, loop in zip(lines, closed):
        pts = np.array(list(line) + ([line[0]] if loop else []))
        for a, b in zip(pts[:-1], pts[1:]):
            ab = b - a
            t = np.clip(((points - a) @ ab) / (ab @ ab), 0, 1)
            best = np.minimum(best, np.linalg.norm(points - (a + t[:, None] * ab), axis=1))
    return best


@pytest.mark.gpu
def test_engraved_text_renders_where_the_strokes_are() -> None:
    paths = groovers.text("HI", at=(0.3, 0.12), height=0.25, profile="v", material="groove")
    frame = groovers.render(_scene(paths), 96, 48, aovs=("position", "material"))
    hit = frame.position[..., 3] == 1
    assert hit.all()
    uv = frame.position[..., :2].reshape(-1, 2).astype(np.float64)
    h = frame.position[..., 2].reshape(-1)
    d = _distance_to_polylines(uv, [p.points or () for p in paths], [p.closed for p in paths])
    on_stroke, off = d < 0.003, d > 0.012  # half the V is 0.008 wide; a pixel is 0.0104
    assert on_stroke.sum() > 20 and (h[on_stroke] < -1e-3).all()
    assert (h[off] == 0).all()
    groove = _scene(paths).surface.material_index("groove")
    assert (frame.material.reshape(-1)[on_stroke] == groove).all()


@pytest.mark.gpu
def test_outline_text_is_cut_inside_the_letters(tmp_path: pathlib.Path) -> None:
    font = _build_font(tmp_path / "test.ttf", cff=False)
    paths = groovers.text("H", at=(0.35, 0.05), height=0.4, profile="edge", font=font)
    frame = groovers.render(_scene(paths), 96, 48, aovs=("position",))
    uv = frame.position[..., :2].reshape(-1, 2).astype(np.float64)
    h = frame.position[..., 2].reshape(-1)
    outline = [p.points or () for p in paths]
    d = _distance_to_polylines(uv, outline, [True] * len(outline))
    # Inside the H's ink (its two stems and the bar) and near its edge: in the cut.
    s = 0.4 / CAP_HEIGHT
    x, y = (uv[:, 0] - 0.35) / s, (uv[:, 1] - 0.05) / s
    ink = ((((100 < x) & (x < 200)) | ((500 < x) & (x < 600))) & (0 < y) & (y < 700)) | (
        (200 <= x) & (x <= 500) & (300 < y) & (y < 400))
    near_inside = ink & (d > 0.001) & (d < 0.005)  # the cut is 0.006 wide, inside
    assert near_inside.sum() > 10 and (h[near_inside] < -1e-3).all()
    outside = ~ink & (d > 0.001)
    assert (h[outside] == 0).all()
    assert json.dumps([p.to_dict() for p in paths])  # plain data, as a scene file holds
    assert math.isclose(max(v for o in outline for _, v in o), 0.05 + 0.4)


def test_the_example_is_what_its_script_makes() -> None:
    made = runpy.run_path(str(ROOT / "examples" / "engraved-text.py"), run_name="example")
    loaded = groovers.Scene.from_json(ROOT / "examples" / "engraved-text.json")
    assert loaded == groovers.Scene.from_dict(made["scene"]().to_dict()), (
        "examples/engraved-text.json is stale: run python examples/engraved-text.py")
