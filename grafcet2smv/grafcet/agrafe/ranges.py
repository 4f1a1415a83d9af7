"""Return the ranges of imported integer variables: given (``--int-range``) or exact from the model.

A range is taken from the model only where it is exact (docs/import.md):

- an internal integer that every stored action sets to a constant ranges over
  [min, max] of those constants and its initial value 0;
- an integer input that is only compared with constants (never assigned,
  never in arithmetic, never compared with another variable) ranges over
  [min c - 1, max c + 1]: every cell of the partition of the integers by the
  constants is represented, so every combination of comparison outcomes is.

Any other integer needs ``--int-range NAME=LO..HI``.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

from ...errors import InputError
from ..expr import Cmp, Expr, IntConst, IntExpr, IntVar, walk
from ..model import IntRange

_RANGE = re.compile(r"([^=\s]+)=(-?[0-9]{1,18})\.\.(-?[0-9]{1,18})")


def parse_int_ranges(specs: Sequence[str]) -> dict[str, IntRange]:
    """Return the ranges of ``--int-range NAME=LO..HI`` options; bad syntax or LO > HI is an error."""
    out: dict[str, IntRange] = {}
    for spec in specs:
        m = _RANGE.fullmatch(spec.strip())
        if m is None:
            raise InputError(f"--int-range {spec!r}: expected NAME=LO..HI, e.g. n=0..7")
        name, lo, hi = m.group(1), int(m.group(2)), int(m.group(3))
        if lo > hi:
            raise InputError(f"--int-range {spec!r}: the range is empty ({lo} > {hi})")
        if name in out:
            raise InputError(f"--int-range {name}: given twice")
        out[name] = IntRange(lo, hi)
    return out


@dataclass
class IntUsage:
    """How the model uses one integer variable."""

    assigned: set[int] = field(default_factory=set)  # constants stored actions set
    assigned_other: bool = False  # some stored action sets a non-constant
    compared: set[int] = field(default_factory=set)  # constants it is compared with
    other_use: bool = False  # in arithmetic, compared with a non-constant, assigned elsewhere


def collect_usage(
    int_vars: Iterable[str],
    conditions: Iterable[Expr | IntExpr],
    assignments: Iterable[tuple[str, IntExpr | Expr]],
) -> dict[str, IntUsage]:
    """Return the usage of each integer variable in ``conditions`` and stored ``assignments``."""
    usage = {v: IntUsage() for v in int_vars}

    def read(e: Expr | IntExpr) -> None:
        direct: set[int] = set()  # ids of IntVar nodes compared with a constant
        for node in walk(e):
            if isinstance(node, Cmp):
                for a, b in ((node.left, node.right), (node.right, node.left)):
                    if isinstance(a, IntVar) and isinstance(b, IntConst) and a.name in usage:
                        usage[a.name].compared.add(b.value)
                        direct.add(id(a))
        for node in walk(e):
            if isinstance(node, IntVar) and id(node) not in direct and node.name in usage:
                usage[node.name].other_use = True

    for c in conditions:
        read(c)
    for var, value in assignments:
        if var in usage:
            if isinstance(value, IntConst):
                usage[var].assigned.add(value.value)
            else:
                usage[var].assigned_other = True
        read(value)
    return usage


def infer_range(kind: str, u: IntUsage, init: int = 0) -> IntRange | None:
    """Return the exact range of an integer of ``kind`` with usage ``u``, or None if there is none."""
    if kind == "internal":
        if u.assigned_other:
            return None
        values = u.assigned | {init}
        return IntRange(min(values), max(values))
    if kind == "input":
        if u.assigned or u.assigned_other or u.other_use:
            return None
        if not u.compared:
            return IntRange(0, 0)  # read nowhere: its value matters to nothing
        return IntRange(min(u.compared) - 1, max(u.compared) + 1)
    return None


def check_given(
    given: Mapping[str, IntRange], int_vars: Iterable[str], all_vars: Iterable[str]
) -> None:
    """Refuse ``--int-range`` names that are not integer variables of the model."""
    ints, names = set(int_vars), set(all_vars)
    for name in given:
        if name not in ints:
            why = "is Boolean" if name in names else "names no variable of the model"
            known = ", ".join(sorted(ints)) or "none"
            raise InputError(f"--int-range {name}: {why} (integer variables: {known})")
