"""``python -m groovers.cli``: the ``groovers`` command."""

from groovers.cli import _exit

if __name__ == "__main__":  # not when pytest's --doctest-modules imports this file
    _exit()
