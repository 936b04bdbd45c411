#!/usr/bin/env bash
# Checks that the source distribution is complete: builds the sdist from this checkout, builds a
# wheel from that sdist alone (pip, in its isolated build environment, in a fresh Cargo target
# folder), installs the wheel into a fresh virtual environment outside the checkout, and renders
# an example scene shipped in the sdist from a folder outside the checkout. Nothing but the sdist
# is taken from the checkout, so a file the build needs that the sdist misses fails here.
#
# Needs scripts/setup.sh first (for maturin in .venv), a Rust toolchain, and PyPI and crates.io
# (the wheel's build and runtime dependencies). One release build of everything: minutes.
set -euo pipefail

# All in one function, which bash reads whole before running it: editing this file while it
# runs (it takes minutes) cannot shift what bash reads next.
main() {
    root=$(cd "$(dirname "$0")/.." && pwd)
    PYTHON=${PYTHON:-python3}

    work=$(mktemp -d "${TMPDIR:-/tmp}/groovers-sdist.XXXXXX")
    trap 'rm -rf "$work"' EXIT
    # Run from outside the checkout, and let nothing of it leak in through the environment.
    cd "$work"
    unset PYTHONPATH VIRTUAL_ENV CARGO_TARGET_DIR XDG_RUNTIME_DIR

    echo "check-sdist: building the sdist"
    (cd "$root" && .venv/bin/maturin sdist --out "$work/dist" 2>&1 | tail -n 1)
    sdist=$(echo "$work"/dist/groovers-*.tar.gz)
    [ -f "$sdist" ] || { echo "check-sdist: no sdist was built" >&2; exit 1; }

    echo "check-sdist: fresh virtual environment in $work/venv"
    "$PYTHON" -m venv "$work/venv"
    py="$work/venv/bin/python"
    "$py" -m pip install -q --upgrade pip

    echo "check-sdist: building a wheel from $(basename "$sdist")"
    CARGO_TARGET_DIR="$work/target" "$py" -m pip wheel --no-deps --wheel-dir "$work/wheels" "$sdist"
    wheel=$(echo "$work"/wheels/groovers-*.whl)

    echo "check-sdist: installing $(basename "$wheel")"
    "$py" -m pip install "$wheel"

    # The example comes out of the sdist, not the checkout.
    mkdir "$work/src" "$work/run"
    tar -xzf "$sdist" -C "$work/src"
    example=$(echo "$work"/src/groovers-*/examples/crossing-grooves.json)
    cd "$work/run"
    "$py" - "$work/venv" <<'PY'
import os, sys
import groovers
where = os.path.realpath(groovers.__file__)
venv = os.path.realpath(sys.argv[1])
if not where.startswith(venv + os.sep):
    sys.exit(f"check-sdist: groovers was imported from {where}, not from the fresh environment")
print(f"check-sdist: groovers {groovers.__version__} from {where}")
PY
    echo "check-sdist: groovers render (XDG_RUNTIME_DIR unset; stderr must stay empty)"
    "$work/venv/bin/groovers" render "$example" -o crossing-grooves.png --width 160 --height 120 \
        2>"$work/stderr.txt"
    if [ -s "$work/stderr.txt" ]; then
        echo "check-sdist: the render wrote to stderr:" >&2
        cat "$work/stderr.txt" >&2
        exit 1
    fi
    "$py" -m groovers info "$example" >/dev/null
    "$py" - <<'PY'
with open("crossing-grooves.png", "rb") as f:
    head = f.read(24)
assert head[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
size = int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")
assert size == (160, 120), size
print(f"check-sdist: rendered a {size[0]}x{size[1]} PNG with the wheel built from the sdist")
PY
}

main "$@"
