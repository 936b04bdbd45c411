"""The benches' own code at tiny sizes: the comparison (benches/frame.py, issue 4), where every
method renders and gets its error figures; the shimmer, antialiasing-quality and
specialisation benches. No timing is asserted."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _load(name: str):  # type: ignore[no-untyped-def]
    """benches/NAME.py as a module (the benches are not part of the package; those beside
    frame.py put benches/ on the path for their `import frame`)."""
    spec = importlib.util.spec_from_file_location(f"{name}_bench", ROOT / "benches" / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[f"{name}_bench"] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


bench = _load("frame")


@pytest.mark.gpu
def test_quick_bench_runs_every_method(tmp_path: Path) -> None:
    results = bench.run(quick=True, frames=1, warmup=1, size=32, error_size=24, out=tmp_path,
                        log=lambda _: None)
    methods = {r.method for r in results}
    assert {"groovers", "textured plane"} <= methods
    assert any(m.startswith("relief") for m in methods) and any(m.startswith("geometry") for m in methods)
    assert any(m.startswith("relief") and m.endswith("(32+8)") for m in methods)
    assert "geometry exact" in methods
    scenes = {r.scene for r in results}
    assert {"bare base", "sparse grooves + 10× off-screen", "dovetail (undercut)"} <= scenes
    assert len({(r.scene, r.distance) for r in results}) == 12, "six scenes × two distances"
    for r in results:
        assert r.frame_ms > 0 and r.bytes > 0
        assert r.color_psnr_db is not None
        if r.method != "textured plane":
            assert r.position_agreement is not None and 0 <= r.position_agreement <= 1
        assert r.ratios["frame_ms"] > 0
    # The off-screen scene's groovers frame is timed without the copies too: the same image.
    seen_only = {r.distance: r for r in results if r.method == bench.SEEN_ONLY}
    assert set(seen_only) == {"far", "close"}
    for r in results:
        if r.scene == bench.OFF_SCREEN and r.method == "groovers":
            assert seen_only[r.distance].scene == bench.OFF_SCREEN
            assert seen_only[r.distance].color_psnr_db == r.color_psnr_db
            assert seen_only[r.distance].bytes <= r.bytes
    groovers_rows = [r for r in results if r.method == "groovers"]
    assert all(r.ratios["frame_ms"] == 1 for r in groovers_rows)
    # groovers is what the tracer defines, so it agrees best on position.
    assert all(r.position_agreement is not None and r.position_agreement >= 0.99 for r in groovers_rows)
    data = json.loads((tmp_path / "results.json").read_text())
    assert len(data["results"]) == len(results) and data["meta"]["adapter"]["name"]
    table = (tmp_path / "results.md").read_text()
    assert table.count("\n| ") == len(results) + 1


@pytest.mark.gpu
def test_shimmer_bench_measures_every_mode_against_the_reference() -> None:
    shimmer = _load("shimmer")
    rows = shimmer.run(size=8, frames=3, only=["sparse grooves"])
    assert len(rows) == 1
    row = rows[0]
    for mode in shimmer.MODES:
        assert row[f"{mode}"] >= 0 and row[f"{mode} s/frame"] > 0
    for mode in shimmer.MODES[:-1]:
        assert row[f"{mode} excess"] == row[f"{mode}"] - row[f"{shimmer.MODES[-1]}"]
    # The pan moves the image: even the reference changes from frame to frame.
    assert row[f"{shimmer.MODES[-1]}"] > 0
    assert len(shimmer.markdown(rows).splitlines()) == 2 + len(rows)


@pytest.mark.gpu
def test_specialization_bench_times_both_pipelines_and_finds_them_identical() -> None:
    specialization = _load("specialization")
    rows = specialization.run(size=16, frames=1, warmup=0, check=16, only=["sparse grooves"])
    assert [r["distance"] for r in rows] == ["far", "close"]
    for row in rows:
        assert row["identical"] is True
        assert row["specialised / general"] == row["specialised ms"] / row["general ms"]


@pytest.mark.gpu
def test_antialias_quality_bench_scores_every_mode_against_the_reference() -> None:
    quality = _load("antialias_quality")
    assert "example:brick-wall" in quality.names() and "thin_grooves" in quality.names()
    rows = quality.run(["oblique_crossing"])
    assert len(rows) == 1
    row = rows[0]
    # Point sampling aliases where "auto" does not (the tests' bars sit between them).
    assert row["auto dB"] > row["none dB"] + 15 and row["auto off"] < row["none off"]
    assert len(quality.markdown(rows).splitlines()) == 2 + len(rows)
