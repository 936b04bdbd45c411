"""benches/fig7.py (issue 11 item 3, the paper's Fig. 7 and Table 1): it measures the six
scenes and writes its table, at a tiny size; docs/fig7.md shows every image and the README
links it. No timing is asserted."""

from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _load_bench():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("fig7_bench", ROOT / "benches" / "fig7.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["fig7_bench"] = module
    spec.loader.exec_module(module)
    return module


bench = _load_bench()


def test_the_panels_are_the_fig7_examples_and_the_papers_rows() -> None:
    names = [name for name, _, _ in bench.PANELS]
    assert sorted(names) == sorted(p.stem for p in (ROOT / "examples" / "fig7").glob("*.json"))
    assert [panel for _, panel, _ in bench.PANELS] == list(bench.PAPER)


def test_docs_fig7_shows_every_image_and_is_linked_from_the_readme() -> None:
    doc = (ROOT / "docs" / "fig7.md").read_text()
    for name, panel, _ in bench.PANELS:
        assert f"(images/fig7-{name}.png)" in doc
        assert (ROOT / "docs" / "images" / f"fig7-{name}.png").is_file()
        assert re.search(rf"^\| {panel} \({name}\) \|", doc, flags=re.M), panel
    assert "not comparable" in doc
    assert "(docs/fig7.md)" in (ROOT / "README.md").read_text()


@pytest.mark.gpu
def test_tiny_run_measures_every_panel() -> None:
    rows = bench.measure(size=16, frames=1, warmup=1, images=False)
    assert [r["name"] for r in rows] == [name for name, _, _ in bench.PANELS]
    for r in rows:
        assert r["fps"] > 0 and r["bytes"] >= r["record_bytes"] > 0
        assert r["grid"] == bench.PAPER[r["panel"]][2], "the scenes use the paper's grids"
    text = bench._markdown(rows, {"name": "x", "backend": "y", "device_type": "z"}, 16, 1, 1)
    assert len(re.findall(r"^\| 7 ", text, flags=re.M)) == 12  # two tables, six rows each
