"""groovers against relief mapping, real geometry and a textured plane (issue 4).

Same as `groovers bench`; see python/groovers/bench.py. Run from a checkout after
scripts/setup.sh:  .venv/bin/python benches/frame.py [--quick] [--frames N]
"""

from groovers.bench import main

if __name__ == "__main__":
    raise SystemExit(main())
