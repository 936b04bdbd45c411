"""The package's typing surface: __all__, py.typed, and the native stubs checked against the
built module with mypy.stubtest (STYLE.md: stubs are checked, not trusted)."""

from __future__ import annotations

import importlib
import inspect
import os
import pathlib
import subprocess
import sys

import pytest

import groovers

PACKAGE = pathlib.Path(groovers.__file__).parent
MODULES = ["groovers", "groovers.errors", "groovers.scene", "groovers.frame", "groovers._render",
           "groovers.maps", "groovers.cli", "groovers.fonts", "groovers.gltf",
           "groovers._export"]


@pytest.mark.parametrize("name", MODULES)
def test_all_is_explicit_and_complete(name: str) -> None:
    module = importlib.import_module(name)
    exported = module.__all__
    assert len(set(exported)) == len(exported)
    for symbol in exported:
        assert hasattr(module, symbol), f"{name}.__all__ names {symbol!r}, which is missing"
    public = {
        k for k, v in vars(module).items()
        if not k.startswith("_")
        and (inspect.isclass(v) or inspect.isfunction(v))
        and getattr(v, "__module__", None) == name
    }
    assert public <= set(exported), f"public but not in {name}.__all__: {public - set(exported)}"


def test_every_public_object_is_documented() -> None:
    for symbol in groovers.__all__:
        obj = getattr(groovers, symbol)
        if inspect.isclass(obj) or inspect.isfunction(obj):
            assert inspect.getdoc(obj), f"groovers.{symbol} has no docstring"


def test_exception_hierarchy() -> None:
    assert issubclass(groovers.SceneError, groovers.GrooversError)
    assert issubclass(groovers.SceneError, ValueError)
    assert issubclass(groovers.NoAdapterError, RuntimeError)
    assert issubclass(groovers.RenderError, RuntimeError)
    assert issubclass(groovers.MissingAOVError, KeyError)
    for cls in (groovers.SceneError, groovers.NoAdapterError, groovers.RenderError,
                groovers.MissingAOVError):
        assert issubclass(cls, groovers.GrooversError)
    from groovers import _native, errors

    assert errors.SceneError is _native.SceneError


def test_the_package_is_typed() -> None:
    assert (PACKAGE / "py.typed").is_file()
    assert (PACKAGE / "_native.pyi").is_file()


def test_native_stubs_match_the_module(tmp_path: pathlib.Path) -> None:
    pytest.importorskip("mypy", reason="mypy (the test extra) checks the stubs")
    result = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "groovers._native"],
        capture_output=True,
        text=True,
        timeout=300,
        # Run elsewhere so that mypy's cache lands in tmp_path; MYPYPATH finds the stubs.
        cwd=tmp_path,
        env={**os.environ, "MYPYPATH": str(PACKAGE.parent)},
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_the_package_passes_mypy_strict(tmp_path: pathlib.Path) -> None:
    """The annotations are held to what they claim: ``mypy --strict`` over the whole package
    (with the native stubs)."""
    pytest.importorskip("mypy", reason="mypy (the test extra) checks the annotations")
    result = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--cache-dir", str(tmp_path / "cache"),
         str(PACKAGE)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stdout + result.stderr
