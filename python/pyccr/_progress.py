"""A plain-text progress bar on stderr (no dependency): ``Robot.workspace(..., progress=True)``."""

from __future__ import annotations

import sys
import time
from typing import Optional, TextIO


class ProgressBar:
    """Callable(done, total) that redraws one line ``label [#####.....]  42 %  4,200,000 / 10,000,000  12 s``.

    On a terminal the line is redrawn in place (carriage return); otherwise (a log file, a
    pipe) a line is written at most every ``every`` seconds and at the end, so logs stay short.
    """

    def __init__(self, label: str = "", width: int = 30, stream: Optional[TextIO] = None, every: float = 5.0):
        self.label = label
        self.width = width
        self.stream = stream if stream is not None else sys.stderr
        self.every = every
        self.start = time.monotonic()
        self.last = -float("inf")
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())

    def line(self, done: int, total: int) -> str:
        """The text for done of total."""
        fraction = done / total if total > 0 else 1.0
        filled = int(round(self.width * fraction))
        bar = "#" * filled + "." * (self.width - filled)
        elapsed = time.monotonic() - self.start
        head = f"{self.label} " if self.label else ""
        return f"{head}[{bar}] {100 * fraction:3.0f} %  {done:,} / {total:,}  {elapsed:.0f} s"

    def __call__(self, done: int, total: int) -> bool:
        now = time.monotonic()
        final = done >= total
        if self.tty:
            self.stream.write("\r" + self.line(done, total) + ("\n" if final else ""))
        elif final or now - self.last >= self.every:
            self.stream.write(self.line(done, total) + "\n")
            self.last = now
        self.stream.flush()
        return True
