"""Return a CTL formula whose atoms are resolved against a GRAFCET (and its plan).

Atoms over a plan (through the trace map):
  ``active(CMD)``   the step of command CMD is active;
  ``done(CMD)``     CMD has finished: a later step of its mission is active, or the mission ended;
  ``ended(VEH)``    no step of VEH's mission is active (its final transition has fired);
  ``waiting(CMD)``  the step before CMD's is active and a condition of CMD is not yet set.
Over any GRAFCET: ``X<step>`` or ``step(NAME)`` (step variable), a variable name
(internal or output), ``var(NAME)``, ``n <= 3`` for integer variables, and the
error flags ``error``, ``conflict``, ``unstable``. Inputs are not atoms: states
are stable situations, and inputs belong to events (spec §3).
"""

from __future__ import annotations

import difflib

from ..errors import FormulaError
from ..grafcet.expr import FALSE, Cmp, Expr, IntConst, IntVar, Not, StepVar, Var, conj, disj
from ..grafcet.model import Grafcet, VarKind
from ..transform.plan_to_grafcet import TraceMap
from . import syntax as s

FLAGS = ("error", "conflict", "unstable")
PLAN_FUNCS = ("active", "done", "ended", "waiting")


def _unknown(kind: str, name: str, known: list[str]) -> FormulaError:
    close = difflib.get_close_matches(name, known, n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    return FormulaError(f"unknown {kind} {name!r}{hint}")


def plan_atom(func: str, arg: str, g: Grafcet, trace: TraceMap) -> Expr:
    """Return the state predicate of a plan atom."""
    if func == "ended":
        if arg not in trace.mission_steps:
            raise _unknown("vehicle", arg, list(trace.mission_steps))
        return conj(*(Not(StepVar(st)) for st in trace.mission_steps[arg]))
    if arg not in trace.command_step:
        raise _unknown("command", arg, list(trace.command_step))
    step = trace.command_step[arg]
    origin = trace.steps[step]
    mission = trace.mission_steps[origin.vehicle]
    if func == "active":
        return StepVar(step)
    if func == "done":
        later = mission[origin.position + 1 :]
        return disj(*(StepVar(st) for st in later), plan_atom("ended", origin.vehicle, g, trace))
    if func == "waiting":
        conds = trace.waits.get(arg, ())
        if not conds:
            return FALSE
        before = mission[origin.position - 1]
        return conj(StepVar(before), Not(conj(*(Var(trace.condition_var[d]) for d in conds))))
    raise FormulaError(f"unknown atom function {func!r}; known: {', '.join(PLAN_FUNCS)}, step, var")


def resolve(
    f: s.Formula,
    g: Grafcet,
    trace: TraceMap | None = None,
    memo: dict[s.Formula, s.Formula] | None = None,
) -> s.Formula:
    """Return ``f`` with every Name/Call/Compare replaced by a Pred or Flag.

    ``memo`` keeps the resolved atoms across the formulas of one GRAFCET (an atom
    resolves the same way wherever it is; only successes are kept).
    """

    # module-level helpers, not closures: a recursive closure is a reference cycle that
    # would keep the GRAFCET alive until the cycle collector finds it
    return _go(f, g, trace, memo)


def _go(
    x: s.Formula, g: Grafcet, trace: TraceMap | None, memo: dict[s.Formula, s.Formula] | None
) -> s.Formula:
    if isinstance(x, s.LEAVES):
        if memo is None:
            return _atom(x, g, trace)
        done = memo.get(x)
        if done is None:
            done = memo[x] = _atom(x, g, trace)
        return done
    if isinstance(x, s.UNARY):
        return type(x)(_go(x.arg, g, trace, memo))
    if isinstance(x, s.BINARY):
        return type(x)(_go(x.left, g, trace, memo), _go(x.right, g, trace, memo))
    raise TypeError(repr(x))


def _atom(x: s.Formula, g: Grafcet, trace: TraceMap | None) -> s.Formula:
    if isinstance(x, s.Call):
        if x.func == "step":
            if x.arg not in g.step_by_name:
                raise _unknown("step", x.arg, list(g.step_by_name))
            return s.Pred(StepVar(x.arg), s.to_text(x))
        if x.func == "var":
            return (
                _atom(s.Name(x.arg), g, trace) if x.arg in g.variable_by_name else _fail_var(x.arg)
            )
        if x.func in PLAN_FUNCS:
            if trace is None:
                raise FormulaError(
                    f"{x.func}(...) needs a plan; this GRAFCET has no plan behind it"
                )
            return s.Pred(plan_atom(x.func, x.arg, g, trace), s.to_text(x))
        raise FormulaError(
            f"unknown atom function {x.func!r}; known: {', '.join(PLAN_FUNCS)}, step, var"
        )
    if isinstance(x, s.Name):
        if x.name in FLAGS:
            return s.Flag(x.name)
        decl = g.variable_by_name.get(x.name)
        if decl is not None:
            if decl.kind == VarKind.INPUT:
                raise FormulaError(
                    f"{x.name!r} is an input; inputs belong to events, not states, and are not atoms"
                )
            if not decl.is_bool:
                raise FormulaError(f"{x.name!r} is an integer; compare it, e.g. '{x.name} >= 1'")
            return s.Pred(Var(x.name), x.name)
        if x.name.startswith("X") and x.name[1:] in g.step_by_name:
            return s.Pred(StepVar(x.name[1:]), x.name)
        known = (
            [f"X{n}" for n in g.step_by_name]
            + [v.name for v in g.variables if v.kind != VarKind.INPUT]
            + list(FLAGS)
        )
        raise _unknown("atom", x.name, known)
    if isinstance(x, s.Compare):
        decl = g.variable_by_name.get(x.name)
        if decl is None or decl.is_bool or decl.kind == VarKind.INPUT:
            raise FormulaError(
                f"{x.name!r} is not an integer variable that a state can be compared on"
            )
        return s.Pred(Cmp(x.op, IntVar(x.name), IntConst(x.value)), s.to_text(x))
    return x


def _fail_var(name: str) -> s.Formula:
    raise FormulaError(f"unknown variable {name!r}")
