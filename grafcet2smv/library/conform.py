"""Return how a plan's commands and parameters conform to a library's vocabulary.

The format fixes the types of the parameters it knows (``plan.model``); which
parameters a command needs is data in the vocabulary (spec/plan-format.md):
each category's required and optional parameters, and per vehicle type the
further required ones, those that make no sense and the commands that do not fit.
A missing required parameter is an error; an unknown command, an unknown
parameter key, an unexpected parameter or an unfit command is a warning.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass

from ..plan.model import Plan
from .load import Vocabulary

Path = tuple[str | int, ...]


@dataclass(frozen=True)
class Issue:
    """One finding about a plan, at a JSON path of the plan."""

    path: Path
    message: str
    error: bool = False


def _names(keys: tuple[str, ...] | list[str]) -> str:
    return ", ".join(keys) if keys else "none"


def conformance(plan: Plan, vocab: Vocabulary) -> list[Issue]:
    """Return the errors and warnings of a plan under ``vocab``, in plan order."""
    known_commands = sorted(vocab.index)
    out: list[Issue] = []
    for i, m in enumerate(plan.missions):
        vtype = plan.vehicle_by_id[m.vehicle].type
        rules = vocab.vehicle_types.get(vtype)
        for j, c in enumerate(m.commands):
            here: Path = ("missions", i, "commands", j)
            cat = vocab.category_of(c.command)
            if cat is None:
                close = difflib.get_close_matches(c.command, known_commands, n=1)
                hint = f" (did you mean {close[0]!r}?)" if close else ""
                out.append(
                    Issue(
                        (*here, "command"),
                        f"unknown command {c.command!r}{hint}; it is allowed, and checked"
                        f" as a {vocab.unknown} command (located at its pos_x/pos_y, else"
                        " where its vehicle's last motion took it)",
                    )
                )
            elif rules is not None and c.command in rules.unfit_commands:
                out.append(
                    Issue((*here, "command"), f"{c.command!r} does not fit a {vtype} vehicle")
                )
            if cat is None or vocab.parameters is None:
                continue  # nothing is known of an unknown command's parameters
            declared = vocab.parameters.get(cat)
            extra = rules.required_parameters.get(cat, ()) if rules is not None else ()
            required = [*(declared.required if declared else ()), *extra]
            known = {*required, *(declared.optional if declared else ())}
            missing = [k for k in dict.fromkeys(required) if k not in c.params]
            if missing:
                who = f"a {cat} command" + (f" of a {vtype}" if extra else "")
                out.append(
                    Issue(
                        (*here, "params") if c.params else here,
                        f"missing parameter {missing[0]!r}: {who} needs"
                        f" {_names(list(dict.fromkeys(required)))}",
                        error=True,
                    )
                )
            for key in c.params:
                if rules is not None and key in rules.unexpected_parameters:
                    out.append(
                        Issue(
                            (*here, "params", key),
                            f"parameter {key!r} makes no sense on a {vtype} vehicle",
                        )
                    )
                elif key not in known:
                    out.append(
                        Issue(
                            (*here, "params", key),
                            f"unknown parameter {key!r} for {c.command!r} (a {cat} command"
                            f" takes {_names(sorted(known))})",
                        )
                    )
    return out
