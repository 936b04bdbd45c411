"""The example notebook (examples/notebook.ipynb) runs, in a kernel of this environment's Python,
and its Scene, Frame and Maps display themselves as PNG images."""

from __future__ import annotations

import json
import pathlib
import sys

import pytest

nbformat = pytest.importorskip("nbformat", reason="nbformat (the test extra) reads notebooks")
nbclient = pytest.importorskip("nbclient", reason="nbclient (the test extra) runs notebooks")
pytest.importorskip("ipykernel", reason="ipykernel (the test extra) is the notebook's kernel")

NOTEBOOK = pathlib.Path(__file__).resolve().parent.parent / "examples" / "notebook.ipynb"

PNG = b"\x89PNG\r\n\x1a\n"


def _kernel(folder: pathlib.Path, monkeypatch: pytest.MonkeyPatch) -> str:
    """A kernel spec that runs ipykernel with this very interpreter (the .venv's), whatever
    "python" the PATH or the installed "python3" spec would give."""
    spec = folder / "kernels" / "groovers-test"
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "groovers tests",
        "language": "python",
    }))
    monkeypatch.setenv("JUPYTER_PATH", str(folder))
    return "groovers-test"


def test_the_notebook_is_stored_without_outputs() -> None:
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbformat.validate(nb)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code and all(not c.outputs and c.execution_count is None for c in code)


@pytest.mark.gpu
def test_the_notebook_runs_and_displays_images(
    tmp_path: pathlib.Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import base64

    nb = nbformat.read(NOTEBOOK, as_version=4)
    client = nbclient.NotebookClient(
        nb,
        kernel_name=_kernel(tmp_path / "jupyter", monkeypatch),
        timeout=600,
        resources={"metadata": {"path": str(tmp_path)}},  # the kernel's working folder
    )
    client.execute()

    code = [c for c in nb.cells if c.cell_type == "code"]
    images = []
    for cell in code:
        for out in cell.outputs:
            # Nothing on stderr (no loader noise, no warnings) and no error anywhere.
            assert out.output_type != "error", out
            assert not (out.output_type == "stream" and out.name == "stderr"), out.text
            if out.output_type == "execute_result" and "image/png" in out.data:
                images.append(base64.b64decode(out.data["image/png"]))
    # The scene preview, the frame, the maps and the scene made from an SVG drawing.
    assert len(images) == 4 and all(png[:8] == PNG for png in images)
    sizes = [(int.from_bytes(p[16:20], "big"), int.from_bytes(p[20:24], "big")) for p in images]
    assert sizes[0] == (320, 240)  # a preview: 640 x 480 scaled to 320 on the longer side
    assert sizes[1] == (480, 360)
    assert sizes[2] == (256 + 4 + 256, 256)  # 512² maps: every other texel, side by side
    assert sizes[3] == (320, 240)
    printed = "".join(o.text for o in code[1].outputs if o.output_type == "stream")
    assert printed == "(360, 480) [-1, 0, 1]\n"  # misses, stone and brass
