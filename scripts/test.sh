#!/usr/bin/env bash
# Runs the whole test suite: the Rust tests (core, shader validation with naga, GPU crate) and
# pytest (API, validation, CLI, renders against the ground-truth tracer). Run scripts/setup.sh
# first. Set GROOVERS_REQUIRE_GPU=1 to make render tests fail, not skip, without a GPU adapter.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --quiet
.venv/bin/python -m pytest -q "$@"
