"""Return paths of the authorable assets: templates/, properties/, runtime/.

In a wheel they live in ``grafcet2smv/_data/``; in a source checkout (editable
install) they are the top-level folders of the repository. A user can always
point the CLI at their own copies instead.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

ASSET_DIRS = ("templates", "properties", "runtime")


def asset_dir(name: str) -> Path:
    """Return the folder of the shipped asset ``name`` (one of ASSET_DIRS)."""
    if name not in ASSET_DIRS:
        raise ValueError(f"unknown asset folder {name!r}")
    packaged = Path(str(files("grafcet2smv"))) / "_data" / name
    if packaged.is_dir():
        return packaged
    return Path(__file__).resolve().parent.parent / name
