"""SVG drawings as surfaces: ``Surface.from_svg_file`` and ``groovers import-svg``.

The drawings are written here the way Inkscape saves them (its namespaces, a sodipodi:namedview,
layers as groups with transforms, mm units with a viewBox, relative path data), and every
expectation is worked out by hand from the SVG: where each shape must land in texture space
(page onto [0, sx] x [0, sy], y flipped), how wide its stroke is, which profile it gets.
"""

from __future__ import annotations

import json
import math
import pathlib

import numpy as np
import pytest

import groovers
from groovers import _native
from groovers.cli import main
from groovers.svg import read_svg

V = groovers.Profile([(-0.5, 0), (0, -0.5), (0.5, 0)])
SQUARE = groovers.Profile([(-0.01, 0), (-0.01, -0.01), (0.01, -0.01), (0.01, 0)])

# A 200 x 100 mm page whose viewBox is 200 x 100 user units (1 unit = 1 mm), so the texture
# rectangle is 1 x 0.5 and a point (x, y) of the page lands at (x / 200, 0.5 - y / 200).
INKSCAPE = """\
<?xml version="1.0" encoding="UTF-8" standalone="no"?>
<!-- Created with Inkscape (http://www.inkscape.org/) -->
<svg
   width="200mm"
   height="100mm"
   viewBox="0 0 200 100"
   version="1.1"
   id="svg1"
   inkscape:version="1.3.2 (091e20e, 2023-11-25)"
   sodipodi:docname="drawing.svg"
   xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"
   xmlns:sodipodi="http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"
   xmlns="http://www.w3.org/2000/svg"
   xmlns:svg="http://www.w3.org/2000/svg">
  <sodipodi:namedview
     id="namedview1"
     pagecolor="#ffffff"
     bordercolor="#000000"
     inkscape:document-units="mm"
     inkscape:zoom="0.7" />
  <defs
     id="defs1" />
  <g
     inkscape:label="Layer 1"
     inkscape:groupmode="layer"
     id="layer1"
     transform="translate(10,5)">
    <path
       style="fill:none;stroke:#000000;stroke-width:2;stroke-linecap:round"
       d="m 0,10 h 80 m -80,20 60,0"
       id="path1"
       class="crack" />
    <g
       id="g7"
       class="mortar"
       transform="matrix(2,0,0,2,100,0)">
      <line x1="0" y1="5" x2="20" y2="5" stroke="#000000" stroke-width="0.5" id="line1" />
      <polyline points="0,10 10,20 20,10" fill="none" stroke="#000000" stroke-width="0.5" />
      <rect x="2" y="25" width="16" height="8" fill="none" stroke="#000000" stroke-width="0.5"
         id="rect1" class="brick" />
    </g>
    <circle cx="40" cy="60" r="15" style="fill:none;stroke:#000000;stroke-width:1" id="circle1" />
    <path d="M 150,80 H 180" style="fill:#ff0000;stroke:none" id="filled" />
  </g>
</svg>
"""


def write(folder: pathlib.Path, text: str, name: str = "drawing.svg") -> pathlib.Path:
    path = folder / name
    path.write_text(text, encoding="utf-8")
    return path


def uv(x: float, y: float) -> tuple[float, float]:
    """Where page point (x, y) (mm, y down) of INKSCAPE lands in texture space."""
    return x / 200, 0.5 - y / 200


def same(got: object, want: object) -> None:
    """Point lists equal up to rounding (the page -> texture map is a float product)."""
    np.testing.assert_allclose(np.asarray(got, float), np.asarray(want, float), rtol=0, atol=1e-12)


def flattened(surface: groovers.Surface, size: tuple[float, float]) -> list[list[tuple[float, float]]]:
    """The polylines the core renders the surface's paths as."""
    scene = groovers.Scene(
        groovers.Camera(eye=(0.5, -0.5, 1), target=(0.5, 0.5, 0)), surface,
        mesh=groovers.Plane(size),
    )
    flat = json.loads(_native.normalize_scene(scene.to_json(), flatten=True))
    return [[(float(x), float(y)) for x, y in p["points"]] for p in flat["surface"]["paths"]]


def test_an_inkscape_file_lands_where_it_was_drawn(tmp_path: pathlib.Path) -> None:
    svg = write(tmp_path, INKSCAPE)
    drawing = read_svg(svg)
    assert drawing.size == (1.0, 0.5)
    assert drawing.page == pytest.approx((200 * 96 / 25.4, 100 * 96 / 25.4))
    # path1 has two subpaths; line, polyline, rect and circle one each; the filled path none.
    names = [s.element for s in drawing.strokes]
    assert names == ['<path id="path1">', '<path id="path1">', '<line id="line1">',
                     "<polyline> (shape 3)", '<rect id="rect1">', '<circle id="circle1">']

    surface = groovers.Surface.from_svg_file(svg, SQUARE, tolerance=1e-6)
    lines = flattened(surface, drawing.size)
    # Layer: translate(10, 5). path1: "m 0,10 h 80" then "m -80,20 60,0" (relative).
    same(lines[0], [uv(10, 15), uv(90, 15)])
    same(lines[1], [uv(10, 35), uv(70, 35)])
    # Group g7: matrix(2,0,0,2,100,0) inside the layer, so x -> 2x + 110, y -> 2y + 5.
    same(lines[2], [uv(110, 15), uv(150, 15)])
    same(lines[3], [uv(110, 25), uv(130, 45), uv(150, 25)])
    corners = [uv(114, 55), uv(146, 55), uv(146, 71), uv(114, 71)]
    same(lines[4], corners)
    assert surface.paths[4].closed
    # The circle: centre (50, 65), radius 15 mm = 0.075; every vertex on it, closed.
    cu, cv = uv(50, 65)
    radii = [math.hypot(u - cu, v - cv) for u, v in lines[5]]
    assert min(radii) == pytest.approx(0.075, abs=1e-7)
    assert max(radii) == pytest.approx(0.075, abs=1e-7)
    assert surface.paths[5].closed and len(lines[5]) > 16
    # The y axis is flipped: the top of the page (y = 15) is high v, the circle (y = 65) low.
    assert lines[0][0][1] > lines[5][0][1]


def test_stroke_widths_scale_the_profile(tmp_path: pathlib.Path) -> None:
    svg = write(tmp_path, INKSCAPE)
    surface = groovers.Surface.from_svg_file(svg, V, fit_stroke_width=True)
    # stroke-width 2 mm -> 0.01; 0.5 mm in the 2x group -> 0.005; the circle's 1 mm -> 0.005.
    assert [p.profile for p in surface.paths] == [
        "svg@0.01", "svg@0.01", "svg@0.005", "svg@0.005", "svg@0.005", "svg@0.005",
    ]
    same(surface.profiles["svg@0.01"].points, [(-0.005, 0), (0, -0.005), (0.005, 0)])
    same(surface.profiles["svg@0.005"].points, [(-0.0025, 0), (0, -0.0025), (0.0025, 0)])


def test_a_table_maps_ids_classes_and_groups_to_profiles(tmp_path: pathlib.Path) -> None:
    svg = write(tmp_path, INKSCAPE)
    wide = groovers.Profile([(-0.02, 0), (0, -0.01), (0.02, 0)])
    table = {".crack": V, ".mortar": SQUARE, "#rect1": wide, "*": SQUARE}
    surface = groovers.Surface.from_svg_file(svg, table)
    # path1 by its class; line and polyline by their group's class; rect1 by its id (before
    # its own class "brick" and its group's); the circle by "*".
    assert [p.profile for p in surface.paths] == [
        ".crack", ".crack", ".mortar", ".mortar", "#rect1", "*",
    ]
    assert list(surface.profiles) == [".crack", ".mortar", "#rect1", "*"]
    # The layer's id is a key too: everything is in layer1.
    only_layer = groovers.Surface.from_svg_file(svg, {"#layer1": V})
    assert {p.profile for p in only_layer.paths} == {"#layer1"}


def test_a_stroke_the_table_misses_is_named(tmp_path: pathlib.Path) -> None:
    svg = write(tmp_path, INKSCAPE)
    with pytest.raises(ValueError) as e:
        groovers.Surface.from_svg_file(svg, {".crack": V, ".mortar": V})
    message = str(e.value)
    assert message.startswith(f'{svg}: <circle id="circle1"> matches no profile')
    assert "'#circle1', '#layer1'" in message


def test_mirrors_and_shears_keep_arcs_on_their_ellipse(tmp_path: pathlib.Path) -> None:
    # A circle and an arc under a shear and a mirror: every vertex of the flattened path must
    # lie on the image of the circle, which here is checked by mapping it back.
    a, b, c, d, e, f = -1.0, 0.2, 0.5, 1.5, 60.0, 10.0
    svg = write(tmp_path, f"""<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100">
      <g transform="matrix({a} {b} {c} {d} {e} {f})">
        <circle cx="0" cy="20" r="12" fill="none" stroke="#000"/>
        <path d="M 12 20 A 12 12 0 0 1 0 32" fill="none" stroke="#000"/>
      </g></svg>""")
    surface = groovers.Surface.from_svg_file(svg, SQUARE, (1.0, 1.0), tolerance=1e-6)
    inverse = np.linalg.inv(np.array([[a, c], [b, d]]))
    for line in flattened(surface, (1.0, 1.0)):
        page = np.array([(100 * u, 100 * (1 - v)) for u, v in line]) - (e, f)
        local = page @ inverse.T
        radius = np.hypot(local[:, 0], local[:, 1] - 20)
        assert np.abs(radius - 12).max() < 1e-4
    # The arc runs a quarter turn from (12, 20) to (0, 32) through the side the sweep flag
    # says (sweep 1: increasing angle, y down), i.e. through (12 cos 45°, 20 + 12 sin 45°).
    arc = flattened(surface, (1.0, 1.0))[1]
    mid = np.array(arc[len(arc) // 2]) * (100, -100) + (0, 100) - (e, f)
    x, y = inverse @ mid
    assert math.atan2(y - 20, x) == pytest.approx(math.pi / 4, abs=0.05)


def test_bad_files_raise_clear_errors(tmp_path: pathlib.Path) -> None:
    with pytest.raises(FileNotFoundError):
        groovers.Surface.from_svg_file(tmp_path / "missing.svg", V)
    broken = write(tmp_path, "<svg xmlns='http://www.w3.org/2000/svg'><path", "broken.svg")
    with pytest.raises(ValueError, match="broken.svg: not an SVG file"):
        groovers.Surface.from_svg_file(broken, V)
    pageless = write(tmp_path, "<svg xmlns='http://www.w3.org/2000/svg'><path d='M 0 0 H 1' "
                     "stroke='#000'/></svg>", "pageless.svg")
    with pytest.raises(ValueError, match="neither width/height nor a viewBox"):
        groovers.Surface.from_svg_file(pageless, V)
    with pytest.raises(ValueError, match="size"):
        groovers.Surface.from_svg_file(write(tmp_path, INKSCAPE), V, size=(1, -1))
    with pytest.raises(TypeError, match="profile"):
        groovers.Surface.from_svg_file(write(tmp_path, INKSCAPE), "v")  # type: ignore[arg-type]


# -------------------------------------------------------------------------------------------
# groovers import-svg, and the round trip through a scene file and a render
# -------------------------------------------------------------------------------------------


def test_import_svg_writes_a_scene_that_reads_back(
    tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str]
) -> None:
    svg = write(tmp_path, INKSCAPE)
    out = tmp_path / "scene.json"
    assert main(["import-svg", str(svg), "-o", str(out)]) == 0
    assert capsys.readouterr().out == f"wrote {out} (6 paths from {svg} on a 1 x 0.5 plane)\n"
    scene = groovers.Scene.from_json(out)
    assert scene.mesh.size == (1.0, 0.5)
    assert (scene.render.width, scene.render.height) == (800, 400)
    expected = groovers.Surface.from_svg_file(svg, V, fit_stroke_width=True)
    # (The file also holds the flattening tolerance the core chose for each path.)
    assert [(p.d, p.profile, p.closed) for p in scene.surface.paths] == [
        (p.d, p.profile, p.closed) for p in expected.paths
    ]
    assert scene.surface.profiles == expected.profiles
    # Written with a table and the profiles as given:
    table = tmp_path / "profiles.json"
    table.write_text(json.dumps({".crack": {"points": [[-0.01, 0], [0, -0.01], [0.01, 0]]},
                                 "*": {"points": [[-0.005, 0], [0, -0.004], [0.005, 0]]}}))
    assert main(["import-svg", str(svg), "-o", str(out), "--profiles", str(table), "--no-fit",
                 "--size", "2", "-q"]) == 0
    assert capsys.readouterr().out == ""
    scene = groovers.Scene.from_json(out)
    assert scene.mesh.size == (2.0, 1.0)
    assert [p.profile for p in scene.surface.paths] == [".crack", ".crack", "*", "*", "*", "*"]
    # One profile given on the command line, fitted to the strokes.
    assert main(["import-svg", str(svg), "-o", str(out), "--profile=-1,0 0,-0.25 1,0", "-q"]) == 0
    scene = groovers.Scene.from_json(out)
    assert scene.surface.profiles["svg@0.01"].points == ((-0.005, 0.0), (0.0, -0.00125), (0.005, 0.0))


@pytest.mark.parametrize("value", ["", "1,2", "a,b c,d", "0,0 1"])
def test_import_svg_bad_profile_is_a_usage_error(
    tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str], value: str
) -> None:
    svg = write(tmp_path, INKSCAPE)
    with pytest.raises(SystemExit) as e:
        main(["import-svg", str(svg), "-o", str(tmp_path / "s.json"), f"--profile={value}"])
    assert e.value.code == 2 and "usage: groovers import-svg" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["missing.svg"], "cannot read missing.svg"),
        (["broken.svg"], "not an SVG file"),
        (["drawing.svg", "--profiles", "missing.json"], "cannot read missing.json"),
        (["drawing.svg", "--profiles", "table.json"], "matches no profile"),
        (["drawing.svg", "--size", "1", "2", "3"], "--size"),
        (["fills.svg"], "no stroked shapes"),
    ],
)
def test_import_svg_bad_input_exits_2(
    tmp_path: pathlib.Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch,
    args: list[str], words: str,
) -> None:
    monkeypatch.chdir(tmp_path)
    write(tmp_path, INKSCAPE)
    write(tmp_path, "<svg", "broken.svg")
    write(tmp_path, "<svg xmlns='http://www.w3.org/2000/svg' width='10' height='10'>"
          "<rect width='5' height='5' fill='red'/></svg>", "fills.svg")
    (tmp_path / "table.json").write_text('{".crack": {"points": [[-0.01, 0], [0.01, 0]]}}')
    assert main(["import-svg", *args, "-o", "scene.json"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("groovers: error: ") and words in err and err.count("\n") == 1
    assert not (tmp_path / "scene.json").exists()


@pytest.mark.gpu
def test_the_imported_drawing_renders_as_drawn(tmp_path: pathlib.Path) -> None:
    # A single horizontal stroke near the top of the page and a vertical one on its left: in
    # the top-down render of the imported scene, the grooves (h < 0) must be exactly there.
    svg = write(tmp_path, """<svg xmlns="http://www.w3.org/2000/svg" xmlns:inkscape=
      "http://www.inkscape.org/namespaces/inkscape" width="100mm" height="100mm"
      viewBox="0 0 100 100"><g inkscape:groupmode="layer" id="layer1" transform="translate(0 10)">
      <path d="M 20,10 H 80" stroke="#000" stroke-width="8" fill="none"/>
      <path d="m 20,30 v 50" stroke="#000" stroke-width="8" fill="none"/></g></svg>""")
    out = tmp_path / "scene.json"
    assert main(["import-svg", str(svg), "-o", str(out), "-q"]) == 0
    frame = groovers.render(groovers.Scene.from_json(out), 200, 200, aovs=("position",))
    pos = frame.position
    hit = pos[..., 3] == 1.0
    u, v, h = pos[..., 0], pos[..., 1], pos[..., 2]
    groove = hit & (h < -1e-6)
    # Page y = 20 -> v = 0.8 (top of the image); x 0.2..0.8. Page x = 20 -> u = 0.2; y 40..90
    # -> v 0.6..0.1. Half-width 0.04, plus the round caps (radius 0.04) past the ends.
    horizontal = (np.abs(v - 0.8) < 0.04) & (u > 0.16) & (u < 0.84)
    vertical = (np.abs(u - 0.2) < 0.04) & (v > 0.06) & (v < 0.64)
    assert groove.any()
    assert not (groove & ~horizontal & ~vertical).any()
    # ...and every pixel well inside a stroke is in the groove: the drawing is all there.
    inner = ((np.abs(v - 0.8) < 0.03) & (u > 0.22) & (u < 0.78)) | (
        (np.abs(u - 0.2) < 0.03) & (v > 0.12) & (v < 0.58))
    assert (groove | ~(hit & inner)).all()
    # The image is as drawn: the horizontal stroke is in the top rows, the vertical on the left.
    rows, cols = np.nonzero(groove)
    assert rows.min() < 60 and cols.min() < 60
