"""Return Python's cycle collector paused for a block (where long-lived objects are made)."""

from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def collector_paused() -> Iterator[None]:
    """Pause the cycle collector while the block runs; resume it after, if it was on.

    A block that allocates mostly objects that live on (a large plan's model, the
    command modules' imports) would have each full collection rescan all of them.
    Reference counting still frees what is dropped; cycles wait for the collector.
    """
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()
