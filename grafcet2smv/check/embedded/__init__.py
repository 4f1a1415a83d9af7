"""Return the embedded symbolic checker (the default backend); only this package touches BDDs."""

from .checker import EmbeddedChecker

__all__ = ["EmbeddedChecker"]
