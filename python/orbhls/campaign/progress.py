"""A progress bar on stderr: runs done, failed and the time left (no dependency)."""

from __future__ import annotations

import sys
import time
from typing import TextIO


def _clock(seconds: float) -> str:
    s = int(round(seconds))
    return f"{s // 3600:d}:{s % 3600 // 60:02d}:{s % 60:02d}"


class Progress:
    """Counts the run-methods of a campaign and draws a bar.

    On a terminal the bar is redrawn in place; otherwise one line is written at each tenth
    of the work and at the end.

    Parameters
    ----------
    total
        Run-methods to do in this invocation (those skipped on resume excluded).
    enabled
        ``False``: count only, draw nothing.
    stream
        Where to draw (default ``sys.stderr``).
    """

    def __init__(self, total: int, enabled: bool = True, stream: TextIO | None = None) -> None:
        self.total = total
        self.done = 0
        self.failed = 0
        self.enabled = enabled
        self.stream = stream if stream is not None else sys.stderr
        self.start = time.monotonic()
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._shown_tenth = -1

    def update(self, failed: bool) -> None:
        """Counts one finished run-method (``failed``: not ``ok``) and redraws."""
        self.done += 1
        self.failed += int(failed)
        self.draw()

    def line(self) -> str:
        """The bar as text."""
        width = 30
        frac = self.done / self.total if self.total else 1.0
        bar = "#" * int(round(frac * width))
        elapsed = time.monotonic() - self.start
        left = elapsed / self.done * (self.total - self.done) if self.done else float("nan")
        eta = _clock(left) if left == left else "?"
        return (
            f"[{bar:<{width}}] {self.done}/{self.total} runs done, {self.failed} failed, {eta} left"
        )

    def draw(self) -> None:
        """Writes the bar (if enabled)."""
        if not self.enabled:
            return
        if self._tty:
            end = "\n" if self.done == self.total else ""
            self.stream.write("\r" + self.line() + end)
        else:
            tenth = self.done * 10 // self.total if self.total else 10
            if tenth == self._shown_tenth:
                return
            self._shown_tenth = tenth
            self.stream.write(self.line() + "\n")
        self.stream.flush()
