"""Return the Boolean encoding of a GRAFCET's Kripke structure for the embedded checker.

State bits: one per step (X_s), one per Boolean internal variable, a binary
code per bounded integer, the previous value of each input whose edge or Prev
is read (spec §3: a state holds the inputs of the last event where edges need
them), and three error bits (conflict-or-range, range, unstable). Input bits
belong to events, not states: one per Boolean input, a binary code per integer
input, whose codes past the range's top read as the top (every code is an
in-range value, so quantifying the bits ranges over exactly the range). The variable order keeps each step next to the internal
variables its actions write and the inputs its downstream transitions read, so
a plan's mission is one contiguous block; each state bit is followed by its
primed copy (used only for forward images).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property

from ...grafcet.collapse import Collapsed
from ...grafcet.expr import (
    Add,
    And,
    Cmp,
    Const,
    Expr,
    Falling,
    IntConst,
    IntExpr,
    IntVar,
    Not,
    Or,
    Prev,
    Rising,
    StepVar,
    Sub,
    Var,
    variables,
)
from ...grafcet.model import Grafcet, VarKind
from ...grafcet.outputs import input_outputs, reason
from ...grafcet.semantics import CONFLICT, RANGE, UNSTABLE, edge_reads
from ..verdict import TraceState
from .bdd import Manager, Node, new_manager

ERR_CONFLICT, ERR_RANGE, ERR_UNSTABLE = "E.conflict", "E.range", "E.unstable"


class EncodingError(ValueError):
    """A model feature the encoding cannot represent (reported as UNSUPPORTED)."""


@dataclass
class Encoding:
    """The BDD variables of a GRAFCET and how to read them back."""

    bdd: Manager
    grafcet: Grafcet
    steps: dict[str, str]
    bools: dict[str, str]
    ints: dict[str, tuple[int, int, tuple[str, ...]]]  # name -> (lo, hi, bits LSB first)
    inputs: dict[str, str]
    prevs: dict[str, str]
    state_bits: tuple[str, ...]
    input_bits: tuple[str, ...]
    primed: dict[str, str] = field(default_factory=dict)
    # integer inputs and the previous values of those whose Prev is read: name -> (lo, hi, bits)
    int_inputs: dict[str, tuple[int, int, tuple[str, ...]]] = field(default_factory=dict)
    int_prevs: dict[str, tuple[int, int, tuple[str, ...]]] = field(default_factory=dict)
    # positional encoding of chains (grafcet.collapse): step -> (its chain's bits MSB first, code)
    positions: dict[str, tuple[tuple[str, ...], int]] = field(default_factory=dict)
    collapsed: Collapsed | None = None
    _active: dict[str, Node] = field(default_factory=dict, repr=False)

    def var(self, bit: str) -> Node:
        return self.bdd.var(bit)

    def code(self, bits: tuple[str, ...], k: int) -> dict[str, bool]:
        """Return the assignment of a chain's position bits (MSB first) to position ``k``."""
        n = len(bits)
        return {b: bool((k >> (n - 1 - j)) & 1) for j, b in enumerate(bits)}

    def active(self, step: str) -> Node:
        """Return X_step as a function of the state bits."""
        pos = self.positions.get(step)
        if pos is None:
            return self.var(self.steps[step])
        hit = self._active.get(step)
        if hit is None:
            bits, k = pos
            hit = self.bdd.cube(self.code(bits, k)) if bits else self.bdd.true
            self._active[step] = hit
        return hit

    @cached_property
    def situation_bits(self) -> tuple[str, ...]:
        """Return the bits a micro-step changes: steps and internal variables."""
        ints = [b for _, _, bits in self.ints.values() for b in bits]
        chains = [b for bits in self.chain_bits for b in bits]
        return (*self.steps.values(), *chains, *self.bools.values(), *ints)

    @cached_property
    def chain_bits(self) -> tuple[tuple[str, ...], ...]:
        """Return the position bits of each chain (positional encoding), in chain order."""
        seen: dict[tuple[str, ...], None] = {}
        for bits, _ in self.positions.values():
            seen.setdefault(bits, None)
        return tuple(seen)

    @cached_property
    def error(self) -> Node:
        return self.var(ERR_CONFLICT) | self.var(ERR_UNSTABLE)

    @cached_property
    def outputs(self) -> dict[str, Node]:
        """Return each output as a function of the state (its continuous actions); one whose
        condition reads inputs has none (grafcet.outputs) and is left out."""
        dependent = input_outputs(self.grafcet)
        out = {v.name: self.bdd.false for v in self.grafcet.outputs if v.name not in dependent}
        for a in self.grafcet.continuous_actions:
            if a.output in out:
                out[a.output] = out[a.output] | (self.active(a.step) & self.bool_of(a.condition))
        return out

    @cached_property
    def initial(self) -> Node:
        """Return the initial state: X = S0, internals at their initial values, no error."""
        g = self.grafcet
        assignment: dict[str, bool] = {b: False for b in self.state_bits}
        for s, bit in self.steps.items():
            assignment[bit] = s in g.initial_steps
        for s in g.initial_steps:
            if s in self.positions:
                assignment.update(self.code(*self.positions[s]))
        for v in g.internals:
            if v.name in self.bools:
                assignment[self.bools[v.name]] = bool(v.init)
            else:
                assignment.update(self.int_code(v.name, int(v.init)))
        return self.bdd.cube(assignment)

    def int_code(self, name: str, value: int) -> dict[str, bool]:
        """Return the bit assignment of an integer value."""
        lo, _, bits = self.ints[name]
        code = value - lo
        return {b: bool((code >> j) & 1) for j, b in enumerate(bits)}

    def int_values(self, name: str) -> dict[int, Node]:
        """Return, for each value of an integer variable, the states where it has that value."""
        lo, hi, bits = self.ints[name]
        return (
            {k: self.bdd.cube(self.int_code(name, k)) for k in range(lo, hi + 1)}
            if bits
            else {lo: self.bdd.true}
        )

    def clamped(self, lo: int, hi: int, bits: tuple[str, ...]) -> dict[int, Node]:
        """Return, for each value of lo..hi, where a binary code (LSB first) reads it; the
        codes past hi - lo read as hi."""
        if not bits:
            return {lo: self.bdd.true}
        out: dict[int, Node] = {}
        below = self.bdd.false
        for k in range(lo, hi):
            code = k - lo
            out[k] = self.bdd.cube({b: bool((code >> j) & 1) for j, b in enumerate(bits)})
            below |= out[k]
        out[hi] = ~below
        return out

    def bool_of(self, e: Expr) -> Node:
        """Return the BDD of a Boolean expression over state and input bits."""
        bdd = self.bdd
        if isinstance(e, Const):
            return bdd.true if e.value else bdd.false
        if isinstance(e, StepVar):
            return self.active(e.step)
        if isinstance(e, Var):
            if e.name in self.inputs:
                return self.var(self.inputs[e.name])
            if e.name in self.bools:
                return self.var(self.bools[e.name])
            if e.name in self.outputs:
                return self.outputs[e.name]
            dependent = input_outputs(self.grafcet)
            if e.name in dependent:
                raise EncodingError(reason(e.name, dependent[e.name]))
            raise EncodingError(f"{e.name!r} is not a Boolean variable of the model")
        if isinstance(e, Rising | Falling):
            now, before = self.var(self.inputs[e.name]), self.var(self.prevs[e.name])
            return now & ~before if isinstance(e, Rising) else before & ~now
        if isinstance(e, Prev):
            if e.name not in self.prevs:
                raise EncodingError(f"prev({e.name}): {e.name!r} is not a Boolean input")
            return self.var(self.prevs[e.name])
        if isinstance(e, Not):
            return ~self.bool_of(e.arg)
        if isinstance(e, And):
            acc = bdd.true
            for a in e.args:
                acc &= self.bool_of(a)
            return acc
        if isinstance(e, Or):
            acc = bdd.false
            for a in e.args:
                acc |= self.bool_of(a)
            return acc
        if isinstance(e, Cmp):
            ops = {
                "=": int.__eq__,
                "!=": int.__ne__,
                "<": int.__lt__,
                "<=": int.__le__,
                ">": int.__gt__,
                ">=": int.__ge__,
            }
            op = ops[e.op]
            left, right = self.int_of(e.left), self.int_of(e.right)
            acc = bdd.false
            for x, u in left.items():
                for y, v in right.items():
                    if op(x, y):
                        acc |= u & v
            return acc
        raise TypeError(f"not a Boolean expression: {e!r}")

    def int_of(self, e: IntExpr) -> dict[int, Node]:
        """Return an integer term as a map value -> the BDD where the term has that value."""
        if isinstance(e, IntConst):
            return {e.value: self.bdd.true}
        if isinstance(e, IntVar):
            if e.name in self.int_inputs:
                return self.clamped(*self.int_inputs[e.name])
            if e.name not in self.ints:
                raise EncodingError(f"{e.name!r} is not an integer variable")
            return self.int_values(e.name)
        if isinstance(e, Prev):
            if e.name not in self.int_prevs:
                raise EncodingError(f"prev({e.name}): {e.name!r} is not an integer input")
            return self.clamped(*self.int_prevs[e.name])
        if isinstance(e, Add | Sub):
            left, right = self.int_of(e.left), self.int_of(e.right)
            out: dict[int, Node] = {}
            for x, u in left.items():
                for y, v in right.items():
                    k = x + y if isinstance(e, Add) else x - y
                    out[k] = out.get(k, self.bdd.false) | (u & v)
            return out
        raise TypeError(f"not an integer term: {e!r}")

    def read_int(self, lo: int, hi: int, bits: tuple[str, ...], a: Mapping[str, bool]) -> int:
        """Return the value that a code reads (codes past the range read as its top)."""
        return min(hi, lo + sum(1 << j for j, b in enumerate(bits) if a.get(b, False)))

    def decode(
        self, assignment: Mapping[str, bool], inputs: Mapping[str, bool] | None = None
    ) -> TraceState:
        """Return the trace state of an assignment of the state bits (and of the event's inputs)."""
        g = self.grafcet
        active = frozenset(s for s, b in self.steps.items() if assignment.get(b, False)) | {
            s
            for s, (bits, k) in self.positions.items()
            if sum(1 << (len(bits) - 1 - j) for j, b in enumerate(bits) if assignment.get(b)) == k
        }
        values: list[tuple[str, bool | int]] = []
        for v in g.internals:
            if v.name in self.bools:
                values.append((v.name, bool(assignment.get(self.bools[v.name], False))))
            else:
                lo, _, bits = self.ints[v.name]
                values.append(
                    (
                        v.name,
                        lo + sum(1 << j for j, b in enumerate(bits) if assignment.get(b, False)),
                    )
                )
        error = None
        if assignment.get(ERR_UNSTABLE):
            error = UNSTABLE
        elif assignment.get(ERR_RANGE):
            error = RANGE
        elif assignment.get(ERR_CONFLICT):
            error = CONFLICT
        ins: tuple[tuple[str, bool | int], ...] = ()
        if inputs is not None:
            read: dict[str, bool | int] = {
                n: bool(inputs.get(b, False)) for n, b in self.inputs.items()
            }
            read.update({n: self.read_int(*r, inputs) for n, r in self.int_inputs.items()})
            ins = tuple((v.name, read[v.name]) for v in g.inputs if v.name in read)
        return TraceState(active, tuple(values), error, ins)


# an integer is encoded value by value (its comparisons, reads and writes): past this many
# values the encoding alone would outlast any timeout, so the checker refuses it
MAX_INT_VALUES = 4096


def _width(name: str, lo: int, hi: int) -> int:
    """Return the bits of the binary code of ``lo..hi`` (EncodingError past MAX_INT_VALUES)."""
    if hi - lo + 1 > MAX_INT_VALUES:
        raise EncodingError(
            f"integer {name!r} has {hi - lo + 1} values ({lo}..{hi}): the embedded checker"
            f" encodes integers value by value, up to {MAX_INT_VALUES:,} values; give a"
            " narrower range (--int-range) or use an export to NuSMV"
        )
    return max(0, (hi - lo).bit_length())


def _order(g: Grafcet) -> list[tuple[str, str]]:
    """Return (kind, name) in BDD order: each step, what it writes, what its exits read."""
    placed: set[tuple[str, str]] = set()
    order: list[tuple[str, str]] = []
    edges = edge_reads(g)
    kinds = {v.name: v.kind for v in g.variables}

    def put(kind: str, name: str) -> None:
        if (kind, name) not in placed:
            placed.add((kind, name))
            order.append((kind, name))
            if kind == "input" and name in edges:
                put("prev", name)

    for s in g.steps:
        put("step", s.name)
        for a in g.stored_actions:
            if a.step == s.name:
                put("internal", a.variable)
        read: set[str] = set()
        for t in g.downstream(s.name):
            read |= variables(t.receptivity)
        for a in g.stored_actions:
            if a.step == s.name:
                read |= variables(a.value)
        for v in g.variables:  # declaration order, deterministic
            if v.name in read and kinds[v.name] == VarKind.INPUT:
                put("input", v.name)
    for v in g.variables:
        if v.kind == VarKind.INTERNAL:
            put("internal", v.name)
        elif v.kind == VarKind.INPUT:
            put("input", v.name)
    return order


def encode(g: Grafcet, bdd: Manager | None = None, collapsed: Collapsed | None = None) -> Encoding:
    """Return the encoding of ``g`` with its BDD variables declared in a good order.

    With ``collapsed`` (``g`` is in the class of grafcet.collapse), each chain of
    steps is one binary-coded position instead of one bit per step: only the
    situations with one token per chain exist, which are all a collapsed event reaches.
    """
    bdd = bdd if bdd is not None else new_manager()
    positions: dict[str, tuple[tuple[str, ...], int]] = {}
    if collapsed is not None:
        for ci, ch in enumerate(collapsed.chains):
            width = max(0, (ch.positions - 1).bit_length())
            bits = tuple(f"C{ci}.{j}" for j in range(width))
            for k, st in enumerate(ch.steps):
                positions[st] = (bits, k)
    steps: dict[str, str] = {}
    bools: dict[str, str] = {}
    ints: dict[str, tuple[int, int, tuple[str, ...]]] = {}
    inputs: dict[str, str] = {}
    prevs: dict[str, str] = {}
    int_inputs: dict[str, tuple[int, int, tuple[str, ...]]] = {}
    int_prevs: dict[str, tuple[int, int, tuple[str, ...]]] = {}
    state_bits: list[str] = [ERR_CONFLICT, ERR_RANGE, ERR_UNSTABLE]
    declared: list[str] = []
    for kind, name in _order(g):
        if kind == "step" and name in positions:
            bits, k = positions[name]
            if k == 0:
                state_bits.extend(bits)
        elif kind == "step":
            steps[name] = f"X.{name}"
            state_bits.append(steps[name])
        elif kind == "internal":
            decl = g.variable_by_name[name]
            if decl.is_bool:
                bools[name] = f"V.{name}"
                state_bits.append(bools[name])
            else:
                rng = decl.type
                assert not isinstance(rng, str)
                width = _width(name, rng.lo, rng.hi)
                bits = tuple(f"V.{name}.{j}" for j in range(width))
                ints[name] = (rng.lo, rng.hi, bits)
                state_bits.extend(bits)
        elif kind == "input":
            rng = g.variable_by_name[name].type
            if isinstance(rng, str):
                inputs[name] = f"I.{name}"
            else:
                width = _width(name, rng.lo, rng.hi)
                bits = tuple(f"I.{name}.{j}" for j in range(width))
                int_inputs[name] = (rng.lo, rng.hi, bits)
        else:
            rng = g.variable_by_name[name].type
            if isinstance(rng, str):
                prevs[name] = f"P.{name}"
                state_bits.append(prevs[name])
            else:
                width = _width(name, rng.lo, rng.hi)
                bits = tuple(f"P.{name}.{j}" for j in range(width))
                int_prevs[name] = (rng.lo, rng.hi, bits)
                state_bits.extend(bits)
    # declaration order: state bits interleaved with their primed copies, inputs where placed
    primed = {b: b + "'" for b in state_bits}
    by_kind = {("step", n): [steps[n]] for n in steps}
    by_kind.update(
        {("step", n): list(bits) if k == 0 else [] for n, (bits, k) in positions.items()}
    )
    by_kind.update({("internal", n): [bools[n]] for n in bools})
    by_kind.update({("internal", n): list(ints[n][2]) for n in ints})
    by_kind.update({("input", n): [inputs[n]] for n in inputs})
    by_kind.update({("input", n): list(int_inputs[n][2]) for n in int_inputs})
    by_kind.update({("prev", n): [prevs[n]] for n in prevs})
    by_kind.update({("prev", n): list(int_prevs[n][2]) for n in int_prevs})
    for b in (ERR_CONFLICT, ERR_RANGE, ERR_UNSTABLE):
        declared += [b, primed[b]]
    for key in _order(g):
        for b in by_kind[key]:
            declared.append(b)
            if b in primed:
                declared.append(primed[b])
    bdd.declare(*declared)
    return Encoding(
        bdd=bdd,
        grafcet=g,
        steps=steps,
        bools=bools,
        ints=ints,
        inputs=inputs,
        prevs=prevs,
        state_bits=tuple(state_bits),
        input_bits=(*inputs.values(), *(b for _, _, bits in int_inputs.values() for b in bits)),
        primed=primed,
        int_inputs=int_inputs,
        int_prevs=int_prevs,
        positions=positions,
        collapsed=collapsed,
    )
