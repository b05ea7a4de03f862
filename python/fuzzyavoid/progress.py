"""Progress of a long task on the command line: the episode of ``fuzzyavoid run`` and the
frames of a GIF or MP4.

Always on a stream of its own, stderr by default, never stdout (which ``--json`` keeps for its
one object). With tqdm installed (``pip install 'fuzzyavoid[progress]'``) a bar; without it a
plain line every :data:`PLAIN_INTERVAL` seconds and one at the end. A task shows nothing until
it has run ``delay`` seconds, so that a quick one stays silent.
"""

from __future__ import annotations

import sys
import time
from types import TracebackType
from typing import Any, Callable, TextIO

__all__ = ["PLAIN_INTERVAL", "RUN_DELAY", "Progress"]

#: Seconds (wall time) between two plain progress lines.
PLAIN_INTERVAL = 2.0
#: An episode shows its progress once it has run this many seconds (wall time).
RUN_DELAY = 2.0


class Progress:
    """Progress toward ``total`` (in ``unit``, e.g. simulated seconds or frames), labelled
    ``desc``, on ``stream`` (default ``sys.stderr``), amounts shown with ``decimals``
    decimals; nothing when ``enabled`` is false, and nothing before ``delay`` seconds.

    Use :meth:`update_to` with the amount done so far and :meth:`close` at the end (or use it
    as a context manager). ``clock`` (seconds, monotonic) is for tests."""

    def __init__(
        self,
        total: float,
        *,
        desc: str,
        unit: str,
        stream: TextIO | None = None,
        enabled: bool = True,
        decimals: int = 0,
        delay: float = 0.0,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.total = float(total)
        self.desc = desc
        self.unit = unit
        self.stream = sys.stderr if stream is None else stream
        self.enabled = enabled
        self.decimals = int(decimals)
        self.delay = float(delay)
        self.done = 0.0
        self.shown = False
        self._clock = clock
        self._start = clock()
        self._next_line = self._start + self.delay
        self._bar: Any = None
        self._tqdm: Any = None
        if enabled:
            try:
                from tqdm import tqdm  # optional: pip install 'fuzzyavoid[progress]'
            except ImportError:
                pass
            else:
                self._tqdm = tqdm

    def __enter__(self) -> Progress:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def line(self) -> str:
        """The plain progress line: ``run.gif: 30/151 frames, 4 s``."""
        elapsed = self._clock() - self._start
        d = self.decimals
        return f"{self.desc}: {self.done:.{d}f}/{self.total:.{d}f} {self.unit}, {elapsed:.0f} s"

    def update_to(self, done: float, total: float | None = None) -> None:
        """Record that ``done`` (in the unit) of the total (or of a new ``total``) is done."""
        self.done = float(done)
        if total is not None:
            self.total = float(total)
            if self._bar is not None:
                self._bar.total = self.total
        if not self.enabled:
            return
        now = self._clock()
        if now < self._start + self.delay:
            return
        if self._tqdm is not None:
            if self._bar is None:
                self._bar = self._tqdm(
                    total=self.total,
                    file=self.stream,
                    desc=self.desc,
                    unit=self.unit,
                    bar_format=(
                        f"{{desc}}: {{percentage:3.0f}}%|{{bar}}| {{n:.{self.decimals}f}}/"
                        f"{{total:.{self.decimals}f}} {{unit}} [{{elapsed}}<{{remaining}}]"
                    ),
                )
                self.shown = True
            self._bar.update(self.done - self._bar.n)
        elif now >= self._next_line:
            self._print()
            self._next_line = now + PLAIN_INTERVAL

    def _print(self) -> None:
        print(self.line(), file=self.stream)
        self.stream.flush()
        self.shown = True

    def close(self, total: float | None = None) -> None:
        """Finish: the bar (or a last plain line, when any was shown) at ``done`` out of
        ``total`` (default: the total given at the start; an episode that ends early closes at
        the time it ended)."""
        if total is not None:
            self.total = float(total)
        if self._bar is not None:
            self._bar.total = self.total
            self._bar.update(self.done - self._bar.n)
            self._bar.close()
            self._bar = None
        elif self.enabled and self.shown and self._tqdm is None:
            self._print()
        self.enabled = False
