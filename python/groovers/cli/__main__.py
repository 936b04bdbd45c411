"""``python -m groovers.cli``: the ``groovers`` command."""

from groovers.cli import _exit

_exit()
