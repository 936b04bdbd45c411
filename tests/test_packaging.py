"""Packaging: the metadata, the license files, what the sdist holds, and that the development
setup installs what pyproject.toml declares."""

from __future__ import annotations

import pathlib
import re
import shutil
import subprocess
import tarfile
import tomllib

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))


def test_metadata() -> None:
    project = PYPROJECT["project"]
    assert project["readme"] == "README.md"
    assert project["license"] == "MIT OR Apache-2.0"
    assert project["license-files"] == ["LICENSE-MIT", "LICENSE-APACHE"]
    assert "groovers developers" in (ROOT / "LICENSE-MIT").read_text(encoding="utf-8")
    apache = (ROOT / "LICENSE-APACHE").read_text(encoding="utf-8")
    assert apache.lstrip().startswith("Apache License\n") and "END OF TERMS AND CONDITIONS" in apache
    # PEP 639: with a license expression, no "License ::" classifiers.
    assert not [c for c in project["classifiers"] if c.startswith("License ::")]
    assert {"maps", "notebook", "test"} <= set(project["optional-dependencies"])
    # No placeholder addresses anywhere in the metadata.
    for name in ("pyproject.toml", "Cargo.toml", *(str(p.relative_to(ROOT)) for p in
                 ROOT.glob("crates/*/Cargo.toml"))):
        assert "example.invalid" not in (ROOT / name).read_text(encoding="utf-8"), name


def test_setup_installs_the_declared_dependencies() -> None:
    setup = (ROOT / "scripts" / "setup.sh").read_text(encoding="utf-8")
    wanted = [*PYPROJECT["project"]["dependencies"], *PYPROJECT["project"]["optional-dependencies"]["test"]]
    missing = [req for req in wanted if f'"{req}"' not in setup]
    assert not missing, f"scripts/setup.sh does not install {missing}"


def _included_by_the_crates() -> set[str]:
    """Files that the crates' Rust sources include (include_str!/include_bytes!), as paths from
    the repository root."""
    found = set()
    for source in ROOT.glob("crates/*/src/**/*.rs"):
        for rel in re.findall(r'include_(?:str|bytes)!\("([^"]+)"\)', source.read_text(encoding="utf-8")):
            found.add(str((source.parent / rel).resolve().relative_to(ROOT)))
    return found


def test_the_sdist_holds_what_the_build_includes(tmp_path: pathlib.Path) -> None:
    maturin = shutil.which("maturin", path=str(ROOT / ".venv" / "bin")) or shutil.which("maturin")
    if maturin is None:
        pytest.skip("maturin (scripts/setup.sh installs it) builds the sdist")
    included = _included_by_the_crates()
    assert {"crates/groovers-gpu/shaders/surface/common.wgsl",
            "crates/groovers-baselines/src/relief/relief.wgsl"} <= included
    subprocess.run([maturin, "sdist", "--out", str(tmp_path)], cwd=ROOT, check=True,
                   capture_output=True)
    (sdist,) = tmp_path.glob("groovers-*.tar.gz")
    with tarfile.open(sdist) as tar:
        names = {name.split("/", 1)[1] for name in tar.getnames() if "/" in name}
    missing = included - names
    assert not missing, f"the sdist lacks {sorted(missing)}"
    assert {"README.md", "LICENSE-MIT", "LICENSE-APACHE", "examples/crossing-grooves.json"} <= names
