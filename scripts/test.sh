#!/usr/bin/env bash
# Runs the whole test suite: the Rust tests (core, shader validation with naga, GPU crate, the
# wgpu-viewer example) and pytest (API, validation, CLI, renders against the ground-truth
# tracer). `cargo test` comes first: it builds target/debug/wgpu-viewer, which
# tests/test_export.py runs on exported scenes. Run scripts/setup.sh
# first. Set GROOVERS_REQUIRE_GPU=1 to make render tests fail, not skip, without a GPU adapter.
set -euo pipefail
cd "$(dirname "$0")/.."
# The Rust GPU tests make wgpu instances with no Python around them to give the Vulkan loader a
# runtime folder (python/groovers/_runtime_dir.py), so without one the loader's window-system
# code complains on stderr: give them a private one (mktemp -d: mode 0700).
if [ -z "${XDG_RUNTIME_DIR:-}" ]; then
    XDG_RUNTIME_DIR=$(mktemp -d "${TMPDIR:-/tmp}/groovers-runtime-XXXXXX")
    export XDG_RUNTIME_DIR
    trap 'rm -rf "$XDG_RUNTIME_DIR"' EXIT
fi
cargo test --quiet
.venv/bin/python -m pytest -q "$@"
