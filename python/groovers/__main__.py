"""``python -m groovers``: the ``groovers`` command (see :mod:`groovers.cli`)."""

from __future__ import annotations

import sys

from groovers.cli import main

if __name__ == "__main__":  # not when pytest's --doctest-modules imports this file
    sys.exit(main())
