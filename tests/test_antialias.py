"""Antialiasing (`render.antialias`; issue 9 items 1, 2 and 4): the renderer's n x n samples and
its adaptive "auto" mode against the ground-truth tracer's reference (docs/semantics.md
"Antialiasing"; `groundtruth.reference`), the AOVs that stay point-sampled, and the setting in
the scene file, in `groovers.render` and on the command line.

Tolerances, and why: each of a supersampled pixel's samples is a point sample, on which the
renderer and the tracer agree except for rays within a small fraction of a sample's spacing of an
edge or a shadow boundary (tests/groundtruth.py's accuracy argument, at the sample's scale), and
such a sample weighs 1 / n² of its pixel. So at n = 16 a disagreement moves a pixel by a few
levels at most, at a few pixels an image: colour PSNR >= 50 dB and at most 0.5 % of the pixels
off by more than 8 levels in any channel (issue 9's bar for "auto" is 42 dB and 0.5 %). Point
sampling, held to the same reference, scores 18-26 dB with 13-26 % of the pixels off, so the
comparison can tell an antialiased image from an aliased one.

"auto" is held to issue 9's bars, 42 dB and 0.5 % off by more than 8 levels, on every test scene
of `scenes.ALL` and every example: it is an approximation (it keeps the point sample where the
pixel's footprint sees only bare base, which stands for the mean of a smoothly shaded pixel, and
elsewhere takes 64 of the reference's 256 positions, `_native.AUTO_PATTERN`), so it is held to
the issue's bar rather than the 16 x 16 renderer's 50 dB. Against the mean of the tracer's own
samples at the pattern's positions, which is what it computes, its supersampled pixels are held
to the 16 x 16 renderer's bar, and its line-sampled pixels (an isolated feature's strips,
exact coverage) to within 8 levels of the reference.
"""

from __future__ import annotations

import copy
import json
import pathlib
from typing import Any

import numpy as np
import pytest
from test_cli import write_scene

import groovers
from groovers import _native
import groundtruth
import scenes
from groovers.cli import main

#: Small images: the reference traces 16 x 16 rays a pixel.
WIDTH, HEIGHT = 32, 24
REFERENCE_SAMPLES = 16
MIN_PSNR_DB = 50.0
#: Issue 9's quality bar for "auto" (docs/semantics.md "Antialiasing").
AUTO_MIN_PSNR_DB = 42.0
MAX_OFF_SHARE = 0.005
OFF_LEVELS = 8

_SAMPLES: dict[str, np.ndarray] = {}

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"
#: The examples' scene files, by name ("example:brick-wall").
EXAMPLE_SCENES = {f"example:{p.stem}": p for p in sorted(EXAMPLES.glob("*.json"))}


def thin_grooves() -> dict[str, Any]:
    """Twenty grooves thinner than a pixel at 32 x 24, seen from straight above: nearly every
    pixel over one is line-sampled, with four to six strips (its profile has five points), more
    than the strip queue holds (one strip a pixel of the image), so the pixels that do not fit
    are sampled instead."""
    paths = [scenes._path([[0.05 + 0.045 * i, 0.1], [0.07 + 0.045 * i, 0.9]], "fine")
             for i in range(20)]
    scene = scenes._scene({"eye": [0.5, 0.5, 2.0], "target": [0.5, 0.5, 0.0], "up": [0, 1, 0],
                           "projection": "orthographic", "ortho_height": 0.8}, paths)
    scene["surface"]["profiles"]["fine"] = {
        "points": [[-0.006, 0], [-0.003, -0.004], [0, -0.008], [0.003, -0.004], [0.006, 0]]}
    return scene


def meeting_grooves(shadows: bool = True) -> dict[str, Any]:
    """A close view of a square groove crossed by a bent V groove whose mitred join lies in the
    crossing, in two materials, under a low sun and a point light: most pixels that "auto"
    line-samples see two or three of the segments' prisms (meeting.wgsl), cut along the lines
    where their facets meet and along those lines' shadows. With those cuts left out, or the
    shadows of the meeting lines that the pixel does not see, line-sampled pixels here end up
    18-56 levels off the reference (each was tried)."""
    scene = scenes._scene(scenes._persp([0.62, 0.2, 0.32], [0.5, 0.5, -0.03], fov=30.0), [
        scenes._path([[0.05, 0.5], [0.95, 0.5]], "square", "groove"),
        scenes._path([[0.3, 0.05], [0.5, 0.5], [0.7, 0.95]], "v", "ridge"),
    ])
    scene["lights"] = [{"type": "directional", "to_light": [-0.5, 0.3, 0.45], "intensity": 1.0},
                       {"type": "point", "position": [0.8, 0.2, 0.3], "intensity": 0.3}]
    scene["render"]["shadows"] = shadows
    return scene


def deep_t_junction(shadows: bool = True) -> dict[str, Any]:
    """A deep square groove, its facets of the base's material, ending at a shallow V groove
    that runs through (a T-junction), seen from in front: below the V's floor the ending groove's
    clip plane is a wall of the path's darker material, which "auto" line-samples along the lines
    where that plane meets the facets (meeting.wgsl). With the plane left out, line-sampled
    pixels along the wall's foot end up 37 levels off the reference (tried)."""
    scene = scenes._scene(scenes._persp([0.5, 0.12, 0.3], [0.5, 0.5, -0.03], fov=28.0), [
        scenes._path([[0.05, 0.55], [0.95, 0.55]], "v_shallow", "ridge"),
        scenes._path([[0.5, 0.1], [0.5, 0.55]], "deep", "groove"),
    ])
    scene["surface"]["profiles"]["deep"] = {
        "points": [[-0.04, 0], [-0.04, -0.05], [0.04, -0.05], [0.04, 0]],
        "facet_materials": ["stone", "stone", "stone"]}
    scene["lights"] = [{"type": "directional", "to_light": [-0.4, -0.5, 0.5], "intensity": 1.0},
                       {"type": "point", "position": [0.7, 0.3, 0.25], "intensity": 0.3}]
    scene["render"]["shadows"] = shadows
    return scene


def grooves_off_the_edge(shadows: bool = True) -> dict[str, Any]:
    """A deep square groove and a V groove running off the plane's sides near its corner, seen
    from inside the plane towards the corner, under a low sun from beyond the side the square
    groove runs off: the rectangle's side is a wall at the groove's end (docs/semantics.md,
    "Beyond the plane's rectangle"), whose top edge casts a shadow into the groove, and past the
    outline the rays miss. "auto" line-samples the pixels there, cut along the proxy's sides,
    the wall's lines and that edge's shadow (lines.wgsl `line_members`, meeting.wgsl)."""
    scene = scenes._scene(scenes._persp([0.78, 0.4, 0.14], [1.0, 0.52, -0.04], fov=40.0), [
        scenes._path([[0.45, 0.5], [1.2, 0.5]], "deep", "groove"),
        scenes._path([[0.85, 0.66], [1.1, 0.72]], "v", "ridge"),
    ])
    scene["surface"]["profiles"]["deep"] = {
        "points": [[-0.04, 0], [-0.04, -0.05], [0.04, -0.05], [0.04, 0]]}
    scene["lights"] = [{"type": "directional", "to_light": [0.6, 0.25, 0.35], "intensity": 0.7},
                       {"type": "point", "position": [0.85, 0.35, 0.2], "intensity": 0.2}]
    scene["render"]["shadows"] = shadows
    return scene


#: Scenes of this module's own, for "auto"'s line sampling.
LINE_SCENES = {
    "thin_grooves": thin_grooves,
    "meeting_grooves": meeting_grooves,
    "meeting_grooves_unshadowed": lambda: meeting_grooves(shadows=False),
    "deep_t_junction": deep_t_junction,
    "deep_t_junction_unshadowed": lambda: deep_t_junction(shadows=False),
    "grooves_off_the_edge": grooves_off_the_edge,
    "grooves_off_the_edge_unshadowed": lambda: grooves_off_the_edge(shadows=False),
}


def scene_named(name: str) -> dict[str, Any]:
    """A test scene of `scenes.ALL` or `LINE_SCENES`, or an example's scene file
    ("example:NAME")."""
    if name in EXAMPLE_SCENES:
        return json.loads(EXAMPLE_SCENES[name].read_text())
    if name in LINE_SCENES:
        return LINE_SCENES[name]()
    return scenes.ALL[name]()


def colour_psnr(a: np.ndarray, b: np.ndarray) -> float:
    """PSNR in dB of the RGB channels of two uint8 images (inf where they are equal)."""
    mse = float(np.mean((a[..., :3].astype(float) - b[..., :3].astype(float)) ** 2))
    return float("inf") if mse == 0 else 10 * np.log10(255.0**2 / mse)


def off_share(a: np.ndarray, b: np.ndarray) -> float:
    """Share of the pixels whose RGB differs by more than OFF_LEVELS in some channel."""
    diff = np.abs(a[..., :3].astype(int) - b[..., :3].astype(int)).max(axis=-1)
    return float((diff > OFF_LEVELS).mean())


def samples(name: str) -> np.ndarray:
    """The ground-truth tracer's 16 x 16 samples of every pixel of scene `name` (cached)."""
    if name not in _SAMPLES:
        _SAMPLES[name] = groundtruth.pixel_samples(scene_named(name), WIDTH, HEIGHT,
                                                   REFERENCE_SAMPLES)
    return _SAMPLES[name]


def reference(name: str) -> np.ndarray:
    return groundtruth.box_mean(samples(name))


@pytest.mark.gpu
@pytest.mark.parametrize("name", sorted(scenes.ALL))
def test_supersampling_agrees_with_the_reference(name: str) -> None:
    ref = reference(name)
    frame = groovers.render(scenes.ALL[name](), WIDTH, HEIGHT, antialias=REFERENCE_SAMPLES)
    psnr, off = colour_psnr(frame.color, ref), off_share(frame.color, ref)
    assert psnr >= MIN_PSNR_DB and off <= MAX_OFF_SHARE, f"{name}: {psnr:.1f} dB, {off:.2%} off"
    # The comparison has teeth: the point-sampled image of the same scene is far from it.
    point = groovers.render(scenes.ALL[name](), WIDTH, HEIGHT).color
    assert colour_psnr(point, ref) < MIN_PSNR_DB - 15, f"{name}: point sampling is not aliased?"


@pytest.mark.gpu
@pytest.mark.parametrize("name", sorted(scenes.ALL) + sorted(EXAMPLE_SCENES) + sorted(LINE_SCENES))
def test_auto_meets_the_quality_bars(name: str) -> None:
    ref = reference(name)
    frame = groovers.render(scene_named(name), WIDTH, HEIGHT, antialias="auto")
    psnr, off = colour_psnr(frame.color, ref), off_share(frame.color, ref)
    assert psnr >= AUTO_MIN_PSNR_DB and off <= MAX_OFF_SHARE, f"{name}: {psnr:.1f} dB, {off:.2%} off"


@pytest.mark.gpu
def test_auto_keeps_the_point_sample_over_bare_base() -> None:
    """Where a pixel's footprint sees only bare base, "auto" keeps its point sample exactly: on a
    surface with no paths only the pixels across the plane's outline change (the pixels within
    a pixel of a change of the hit flag, or on the image's border, where the outline may pass
    just outside the image)."""
    scene = scenes.ALL["oblique_crossing"]()
    scene["surface"]["paths"] = []
    size = (64, 48)
    point = groovers.render(scene, *size, aovs=("color", "material"))
    auto = groovers.render(scene, *size, antialias="auto").color
    changed = np.any(auto != point.color, axis=-1)
    hit = point.material >= 0
    # Within a pixel of the outline: the hit flag differs somewhere in the 3 x 3 neighbourhood.
    padded = np.pad(hit, 1, mode="edge")
    windows = [padded[1 + dy:1 + dy + size[1], 1 + dx:1 + dx + size[0]]
               for dy in (-1, 0, 1) for dx in (-1, 0, 1)]
    outline = np.any([w != hit for w in windows], axis=0)
    outline[[0, -1], :] = True
    outline[:, [0, -1]] = True
    assert changed.any(), "the outline should be antialiased"
    assert not (changed & ~outline).any()


@pytest.mark.gpu
@pytest.mark.parametrize("name", sorted(scenes.ALL) + sorted(EXAMPLE_SCENES))
def test_auto_takes_the_mean_of_its_pattern_where_it_samples(
        name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """Where "auto" supersamples a pixel (its colour is not the point sample's), the colour is
    the mean of the tracer's samples at `AUTO_PATTERN`'s positions: each sample is traced, or
    shaded by a shortcut (auto_pass.wgsl: open base), exactly as the tracer would. So the frame
    with the point-sampled pixels kept and the others taken from the pattern's mean is held to
    the 16 x 16 renderer's bar against the reference (the image's colour PSNR >= 50 dB, <= 0.5 %
    of its pixels off by more than 8 levels; a wrong shortcut moves every queued pixel along
    the plane's outline). The quality bars above hold the pattern itself to the reference.
    Line sampling is turned off here (`GROOVERS_AUTO_LINES=off`), so that every pixel that needs
    more than its point sample is sampled; the next test holds the line-sampled pixels."""
    monkeypatch.setenv("GROOVERS_AUTO_LINES", "off")
    scene = scene_named(name)
    point = groovers.render(scene, WIDTH, HEIGHT).color
    auto = groovers.render(scene, WIDTH, HEIGHT, antialias="auto").color
    sampled = np.any(auto != point, axis=-1)
    assert sampled.any(), f"{name}: nothing antialiased"
    expected = np.where(sampled[..., None],
                        groundtruth.box_mean(samples(name), _native.AUTO_PATTERN), point)
    psnr, off = colour_psnr(auto, expected), off_share(auto, expected)
    assert psnr >= MIN_PSNR_DB and off <= MAX_OFF_SHARE, f"{name}: {psnr:.1f} dB, {off:.2%} off"


@pytest.mark.gpu
@pytest.mark.parametrize("name", sorted(scenes.ALL) + sorted(EXAMPLE_SCENES) + sorted(LINE_SCENES))
def test_line_sampled_pixels_are_the_reference(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """Where "auto" line-samples a pixel (lines.wgsl: its rays see one feature's infinite
    prism, or bare base across the plane's outline), the colour is the box filter's mean up to
    the reference's own sampling: each strip of the pixel's square sees one facet under one set
    of lights (or the square's part on the plane), so its area is the exact coverage, and the reference's 16 x 16 grid splits a pixel at a straight edge within half a
    row of samples, 1/32 of the pixel, which is 8 levels at a black-to-white edge. So every
    line-sampled pixel (those that change when line sampling is turned off) is within
    OFF_LEVELS of the reference in every channel, and line sampling takes some pixels of every
    scene with a feature in the open."""
    scene = scene_named(name)
    lines = groovers.render(scene, WIDTH, HEIGHT, antialias="auto").color
    monkeypatch.setenv("GROOVERS_AUTO_LINES", "off")
    sampled = groovers.render(scene_named(name), WIDTH, HEIGHT, antialias="auto").color
    taken = np.any(lines != sampled, axis=-1)
    if name != "example:engraved-text":  # its letters are too close together at this size
        assert taken.any(), f"{name}: line sampling took no pixel"
    diff = np.abs(lines[..., :3].astype(int) - reference(name)[..., :3].astype(int)).max(axis=-1)
    assert diff[taken].max(initial=0) <= OFF_LEVELS, f"{name}: {diff[taken].max()} levels off"


#: The size at which the tiles' test is checked: a few times the quality tests' size, so that
#: a facet spans whole tiles of 4 x 4 pixels no line cuts.
TILE_TEST_SIZE = (4 * WIDTH, 4 * HEIGHT)


@pytest.mark.gpu
# Not thin_grooves: its strips overflow the strip queue, and which pixels find room (the others
# are sampled) depends on the order the pixels are queued in, tiles or not.
@pytest.mark.parametrize("name", sorted(scenes.ALL) + sorted(EXAMPLE_SCENES)
                         + sorted(set(LINE_SCENES) - {"thin_grooves"}))
@pytest.mark.parametrize("switch", ["GROOVERS_AUTO_TILES", "GROOVERS_AUTO_BLOCKS"])
def test_the_tiles_and_blocks_change_no_pixel(name: str, switch: str,
                                              monkeypatch: pytest.MonkeyPatch) -> None:
    """"auto" asks whether any line cuts a 4 x 4 tile's square before asking each of its pixels
    (auto_tiles.wgsl), and classifies the pixels of an 8 x 8 block only where the block's
    footprint is not bare (auto_classify.wgsl `cs_auto_blocks`). Every step of both tests is
    monotone in the square, so a tile no line cuts has no pixel a line cuts, a bare block has
    only bare pixels, and the image is the one the pixels' own tests give, bit for bit."""
    tiled = groovers.render(scene_named(name), *TILE_TEST_SIZE, antialias="auto").color
    monkeypatch.setenv(switch, "off")
    alone = groovers.render(scene_named(name), *TILE_TEST_SIZE, antialias="auto").color
    differ = np.any(tiled != alone, axis=-1)
    assert not differ.any(), f"{name}: {int(differ.sum())} pixels differ"


@pytest.mark.gpu
def test_auto_keeps_the_other_aovs_point_sampled() -> None:
    scene = scenes.ALL["ridge_cut_by_groove"]()
    aovs = ("color", "position", "normal", "material", "depth")
    point = groovers.render(scene, WIDTH, HEIGHT, aovs=aovs)
    auto = groovers.render(scene, WIDTH, HEIGHT, aovs=aovs, antialias="auto")
    for aov in aovs[1:]:
        assert np.array_equal(point[aov], auto[aov]), aov
    assert not np.array_equal(point.color, auto.color)


@pytest.mark.gpu
def test_coverage_of_the_plane_edge_is_antialiased() -> None:
    """Alpha averages too (1 on a hit, the background's on a miss): where the plane's edge crosses
    a pixel, its alpha is the share of its samples on the plane, as in the reference."""
    scene = scenes.ALL["oblique_crossing"]()
    scene["background"] = [0.2, 0.3, 0.4, 0.0]
    n = 4
    ref = groundtruth.reference(scene, WIDTH, HEIGHT, n)
    alpha = groovers.render(scene, WIDTH, HEIGHT, antialias=n).color[..., 3].astype(int)
    partial = (ref[..., 3] > 0) & (ref[..., 3] < 255)
    assert partial.sum() >= 10, "the plane's edge must cross some pixels"
    assert np.abs(alpha - ref[..., 3]).max() <= 1
    assert np.array_equal(alpha == 0, ref[..., 3] == 0)


@pytest.mark.gpu
@pytest.mark.parametrize("n", [2, 3])
def test_the_other_aovs_stay_point_sampled(n: int) -> None:
    """position, normal, material and depth are the centre's (for odd n the centre is a sample,
    for even n it is traced again for them alone)."""
    scene = scenes.ALL["ridge_cut_by_groove"]()
    aovs = ("color", "position", "normal", "material", "depth")
    point = groovers.render(scene, WIDTH, HEIGHT, aovs=aovs)
    smooth = groovers.render(scene, WIDTH, HEIGHT, aovs=aovs, antialias=n)
    for aov in aovs[1:]:
        assert np.array_equal(point[aov], smooth[aov]), aov
    assert not np.array_equal(point.color, smooth.color)


@pytest.mark.gpu
def test_one_sample_a_side_is_point_sampling() -> None:
    scene = scenes.ALL["oblique_crossing"]()
    point = groovers.render(scene, WIDTH, HEIGHT, aovs=("color", "depth"))
    one = groovers.render(scene, WIDTH, HEIGHT, aovs=("color", "depth"), antialias=1)
    assert np.array_equal(point.color, one.color) and np.array_equal(point.depth, one.depth)


@pytest.mark.gpu
def test_the_scene_setting_is_used_and_the_argument_overrides_it() -> None:
    d = scenes.ALL["oblique_crossing"]()
    d["render"]["antialias"] = 3
    from_file = groovers.render(d, WIDTH, HEIGHT).color
    assert np.array_equal(from_file, groovers.render(scenes.ALL["oblique_crossing"](), WIDTH,
                                                     HEIGHT, antialias=3).color)
    assert np.array_equal(groovers.render(d, WIDTH, HEIGHT, antialias="none").color,
                          groovers.render(scenes.ALL["oblique_crossing"](), WIDTH, HEIGHT).color)


def test_the_setting_round_trips_through_the_scene() -> None:
    d = scenes.ALL["oblique_crossing"]()
    for mode in (4, "auto"):
        d["render"]["antialias"] = mode
        scene = groovers.Scene.from_dict(d)
        assert scene.render.antialias == mode
        assert scene.to_dict()["render"]["antialias"] == mode
        assert groovers.Scene.from_json(scene.to_json()).render.antialias == mode
    assert groovers.Scene.from_dict(scenes.ALL["oblique_crossing"]()).render.antialias == "none"


@pytest.mark.parametrize(("value", "message"), [
    (0, "between 1 and 16, got 0"),
    (17, "between 1 and 16, got 17"),
    (2.5, "positive whole number"),
    (True, "got a boolean"),
    ("smooth", 'expected "none", "auto" or a number n'),
    (None, 'expected "none", "auto" or a number n'),
])
def test_bad_settings_name_the_field(value: Any, message: str) -> None:
    d = scenes.ALL["oblique_crossing"]()
    d["render"]["antialias"] = value
    with pytest.raises(groovers.SceneError, match=f"^render.antialias: .*{message}"):
        groovers.Scene.from_dict(d)
    with pytest.raises(groovers.SceneError, match=f"^antialias: .*{message}"):
        groovers.render(scenes.ALL["oblique_crossing"](), 8, 8, antialias=value if value is not None else [])


def test_the_limit_is_the_cores() -> None:
    assert groovers.MAX_SUPERSAMPLING == 16


@pytest.mark.gpu
@pytest.mark.parametrize("mode", ["2", "auto"])
def test_the_command_line_overrides_the_scene(tmp_path: pathlib.Path, mode: str) -> None:
    d = copy.deepcopy(scenes.ALL["oblique_crossing"]())
    d["render"].update(width=WIDTH, height=HEIGHT)
    path = write_scene(tmp_path, d)
    assert main(["render", str(path), "-o", str(tmp_path / "aa.png"), "--antialias", mode,
                 "--quiet"]) == 0
    expected = groovers.render(d, antialias=int(mode) if mode.isdigit() else mode).color
    assert not np.array_equal(expected, groovers.render(d).color)
    from PIL import Image

    with Image.open(tmp_path / "aa.png") as image:
        written = np.asarray(image.convert("RGBA"))
    assert np.array_equal(written, expected)


@pytest.mark.parametrize("text", ["0", "17", "smooth", "2.5", "Auto"])
def test_a_bad_command_line_value_is_a_usage_error(tmp_path: pathlib.Path, text: str,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    path = write_scene(tmp_path, scenes.ALL["oblique_crossing"]())
    with pytest.raises(SystemExit) as exit_info:
        main(["render", str(path), "-o", str(tmp_path / "x.png"), "--antialias", text])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert "--antialias" in err
    assert not (tmp_path / "x.png").exists()
    assert json.loads(path.read_text())  # the scene is untouched
