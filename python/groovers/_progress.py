"""The command line's progress bar: the stages of a command, drawn by tqdm on stderr.

Baking and rendering are single native calls, so what can be shown is which stage a command is
in and for how long. :class:`Progress` shows nothing for a command that is done within `delay`
seconds (1 by default), nothing at all when it is disabled (``--quiet``, or stderr is not a
terminal), and erases its line when it closes. A background thread redraws the bar a few times
a second so that the elapsed time moves while a native call runs (they release the GIL).
"""

from __future__ import annotations

import contextlib
import shutil
import threading
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Final, TextIO

if TYPE_CHECKING:
    from tqdm import tqdm  # type: ignore[import-untyped]

__all__ = ["Progress"]

#: How often the bar is redrawn while a stage runs, in seconds.
_REDRAW: Final = 0.2


class Progress:
    """A bar of `stages` steps on `file`, shown once the work has run `delay` seconds.

    Use it as a context manager, and :meth:`stage` around each step.

    Parameters
    ----------
    stages : int
        How many steps the command has.
    enabled : bool
        False draws nothing (and does not import tqdm).
    file : text stream
        Where to draw (the CLI gives ``sys.stderr``).
    delay : float, default 1.0
        Seconds before the bar first appears.

    Examples
    --------
    >>> import io
    >>> with Progress(2, enabled=False, file=io.StringIO()) as progress:
    ...     with progress.stage("reading"):
    ...         pass
    """

    def __init__(self, stages: int, *, enabled: bool, file: TextIO, delay: float = 1.0) -> None:
        self._bar: tqdm[None] | None = None
        self._delay = delay
        # The current stage's description and share-done measure, read by the redraw thread.
        self._lock = threading.Lock()
        self._description = ""
        self._measure: Callable[[], float | None] | None = None
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        if not enabled:
            return
        from tqdm import tqdm  # only where a bar can be drawn

        size = shutil.get_terminal_size((80, 24))

        self._bar = tqdm(
            total=stages,
            file=file,
            delay=delay,
            leave=False,  # erase the line at the end: the command's own output follows
            # The terminal's size when it tells one, else 80 x 24: a pseudo-terminal nobody
            # sized says 0 x 0, where tqdm would draw nothing at all.
            ncols=size.columns,
            nrows=size.lines,
            bar_format="groovers: {desc} |{bar}| {n_fmt}/{total_fmt} [{elapsed}]",
        )
        self._thread = threading.Thread(target=self._redraw, name="groovers-progress", daemon=True)
        self._thread.start()

    def _redraw(self) -> None:
        bar = self._bar
        assert bar is not None
        while not self._stop.wait(_REDRAW):
            # tqdm draws on update() only; refresh() here keeps the elapsed time moving.
            if self._shown():
                with self._lock:
                    measure, description = self._measure, self._description
                if measure is not None:
                    share = measure()
                    if share is not None:
                        bar.set_description_str(f"{description} {100 * share:.0f} %",
                                                refresh=False)
                bar.refresh()

    def _shown(self) -> bool:
        return self._bar is not None and self._bar.format_dict["elapsed"] >= self._delay

    @contextlib.contextmanager
    def stage(self, description: str,
              measure: Callable[[], float | None] | None = None) -> Iterator[None]:
        """Show `description` while the block runs; count the step when it ends.

        `measure`, when given, tells the share of the stage done (0 to 1, or None while it
        cannot tell), and the bar shows it as a percentage after the description; it is called
        from the bar's own thread.
        """
        if self._bar is None:
            yield
            return
        with self._lock:
            self._measure, self._description = measure, description
        # Redrawn at once only once the bar shows (before that, tqdm's delay rules).
        self._bar.set_description_str(description, refresh=self._shown())
        try:
            yield
        finally:
            with self._lock:
                self._measure = None
        self._bar.update(1)

    def close(self) -> None:
        """Stop redrawing and erase the bar."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        if self._bar is not None:
            self._bar.close()

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
