"""Return the outputs whose value reads the current event's inputs, and why a reader is refused.

IEC 60848 (clause 5, continuous action with an assignment condition): the
output is 1 while its step is active and its condition holds, so an output
whose condition reads inputs follows the inputs of the current external event.
The checked Kripke structure (spec §3) has outputs "computed from X and V" and
states that keep only the inputs whose previous value edges need, so such an
output is not an atom of it: every backend refuses a property that reads one
(UNSUPPORTED, naming the output and the input), never computing it as if the
inputs were false. The model's own conditions cannot read outputs at all
(grafcet.validate), so a property is the only reader left.
"""

from __future__ import annotations

from collections.abc import Iterable

from . import hierarchy
from .expr import Expr, variables
from .model import Grafcet, VarKind


def input_outputs(g: Grafcet) -> dict[str, tuple[str, ...]]:
    """Return each output whose assignment conditions read inputs, with those inputs."""

    def build(x: Grafcet) -> dict[str, tuple[str, ...]]:
        inputs = {v.name for v in x.inputs}
        out: dict[str, set[str]] = {}
        for a in x.continuous_actions:
            read = variables(a.condition) & inputs
            if read:
                out.setdefault(a.output, set()).update(read)
        order = [v.name for v in x.inputs]
        return {o: tuple(n for n in order if n in read) for o, read in out.items()}

    return hierarchy.memo(g, "input_outputs", build)


def refusal(g: Grafcet, exprs: Iterable[Expr]) -> str:
    """Return why ``exprs`` cannot be evaluated on a state ("" if they can): an output read
    there follows the current event's inputs."""
    dependent = input_outputs(g)
    if not dependent:
        return ""
    for e in exprs:
        for name in sorted(variables(e)):
            decl = g.variable_by_name.get(name)
            if decl is not None and decl.kind == VarKind.OUTPUT and name in dependent:
                return reason(name, dependent[name])
    return ""


def reason(output: str, inputs: tuple[str, ...]) -> str:
    """Return the sentence of a refusal: the output, the inputs it reads and why."""
    names = ", ".join(repr(i) for i in inputs)
    return (
        f"output {output!r} reads input{'s' if len(inputs) > 1 else ''} {names} in its"
        " assignment condition: its value follows the current event's inputs, which a state"
        " does not hold (spec §3: outputs are computed from X and V)"
    )
