"""Return a deadline that fixpoint loops consult between iterations (the timeout is API)."""

from __future__ import annotations

import time
from dataclasses import dataclass, field


class Timeout(Exception):
    """The deadline passed during a fixpoint computation (becomes a TIMEOUT verdict)."""


@dataclass
class Clock:
    """A start time and an optional deadline, in seconds of ``time.monotonic``."""

    timeout: float | None = None
    start: float = field(default_factory=time.monotonic)

    def elapsed(self) -> float:
        return time.monotonic() - self.start

    def tick(self) -> None:
        """Raise Timeout if the deadline has passed."""
        if self.timeout is not None and self.elapsed() > self.timeout:
            raise Timeout(f"timeout after {self.elapsed():.1f} s")
