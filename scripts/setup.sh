#!/usr/bin/env bash
# Sets up a development checkout of groovers: system packages (Mesa's lavapipe, a Vulkan driver
# that runs on the CPU, for machines without a GPU), a virtual environment in .venv with the
# Python tools, and groovers built into it (release build, in place).
#
# Needs: a Rust toolchain (cargo; https://rustup.rs) and Python >= 3.11. Debian/Ubuntu packages
# are installed with apt-get when it is there (as root, or through sudo).
set -euo pipefail
cd "$(dirname "$0")/.."

apt_install() {
    command -v apt-get >/dev/null 2>&1 || return 0
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    local missing=()
    for pkg in "$@"; do
        dpkg -s "$pkg" >/dev/null 2>&1 || missing+=("$pkg")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    echo "setup: installing ${missing[*]}"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
}

apt_install mesa-vulkan-drivers libvulkan1

PYTHON=${PYTHON:-python3}
if ! "$PYTHON" -c "import venv, ensurepip" >/dev/null 2>&1; then
    apt_install python3-venv
fi
command -v cargo >/dev/null 2>&1 || { echo "setup: cargo not found; install Rust from https://rustup.rs" >&2; exit 1; }

[ -x .venv/bin/python ] || "$PYTHON" -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
# The runtime dependencies and the test extra of pyproject.toml (tests/test_packaging.py checks
# that this list keeps up with it).
.venv/bin/python -m pip install -q "maturin>=1.9.4,<2" "numpy>=1.24" "svgelements>=1.9" "tqdm>=4.66" \
    "Hershey-Fonts>=2.1" "fonttools>=4.40" "pygltflib>=1.16" "manifold3d>=3.0" \
    "pytest>=8" "mypy>=1.10" "pillow>=10" "OpenEXR>=3.2" "ipykernel>=6.29" "nbformat>=5.10" \
    "nbclient>=0.10" "hypothesis>=6.100" "jsonschema>=4.18" \
    "pypng>=0.20220715" "trimesh>=4.0" "rtree>=1.0"
# In place (the extension lands in python/groovers/), so the tests run against this checkout.
# The `baselines` feature adds the comparison baselines (crates/groovers-baselines) as
# groovers._native._baselines, for benches/frame.py and tests/test_baselines.py; a plain build
# (`pip install .`, the wheel) leaves them out.
# maturin reports each step and pip each requirement it already has: kept in a log, which is
# shown only when the build fails.
echo "setup: building groovers (release; several minutes the first time)"
log=$(mktemp)
if ! PIP_QUIET=1 .venv/bin/maturin develop --release --quiet --features baselines >"$log" 2>&1; then
    cat "$log" >&2
    rm -f "$log"
    echo "setup: building groovers failed (above)" >&2
    exit 1
fi
rm -f "$log"
echo "setup: done; groovers is installed in .venv (try: .venv/bin/groovers --help)"
