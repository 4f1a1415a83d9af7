"""Return the facts of a bare GRAFCET's analyses, computed exactly on BDDs from the micro-step.

The Kripke structure (spec §3) is not built as an event function: composing the
micro-step with itself until the transient evolution ends grows with every
internal variable a stored action writes far from where it is read. Instead one
least fixpoint runs over *points* (situation, previous inputs, inputs): the
situations that transient evolutions pass through, with the event's inputs
(``event.MicroStep``, the compiled grafcet.relation, is the only step
relation used). From a point where something fires and the micro-step is no
error, the micro-step leads to the next point (same inputs); from a point where
nothing fires (the evolution ended: a stable situation), the next external
event leads to the same situation with any inputs (the previous inputs, where
edges are read, become the ended event's). It starts from the initial situation
with every input vector. An evolution that ends in a conflict, a range error or a
cycle is an error sink of the Kripke structure and has no next event: its points
are not expanded. So:

- ``stable``: the reachable stable states: the initial one, and each ended
  point with its inputs as the previous ones; a step is reachable iff
  ``stable ∧ X_s`` is not empty, two steps are active together iff
  ``∃(other bits). stable ∧ X_s ∧ X_t`` is not empty (one conjunction per pair
  on the projection of ``stable`` to the step bits);
- ``points``: the transient situations with their inputs; a transition can fire
  iff its guard (``Fired(t)``) holds at some point (its firing may be the error
  that ends the evolution); a variable has a race iff its writes conflict at
  some point (per variable, from the micro-step);
- unstable: the points on a cycle of micro-steps (the greatest set of firing,
  error-free points closed under the micro-step image) are not empty;
- dead: a stable state from whose situation no inputs, after no previous inputs,
  fire anything (its successors are the same situation with any previous inputs,
  so such a state never evolves, and a state without it reaches one that fires).

The points fixpoint is breadth first with one partial grafcet, chained with two or
more (``build_facts``). Witnesses are paths of events from the initial state, found
backwards through its rings (each step back a micro-step or an event, to an earlier
ring), inputs chosen false wherever that still works; the last event of a witness
is followed to its end on the concrete values (a stable state or an error sink).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import cached_property

from ...grafcet import expr as ex
from ...grafcet import relation
from ...grafcet.model import Grafcet, StoredAction
from ..verdict import Trace, TraceState
from .bdd import Manager, Node, and_exists, count_states, pick_low
from .clock import Clock
from .encoding import ERR_CONFLICT, ERR_RANGE, ERR_UNSTABLE, Encoding, encode
from .event import MicroStep, micro_step

State = dict[str, bool]
FIRST = "F.first"  # a point bit: this point is the first micro-step of its external event


def pick_bits(bdd: Manager, u: Node, bits: Iterable[str]) -> State:
    """Return an assignment of ``bits`` inside the non-empty ``u``: each false where it can be
    (first in the manager's order, where the package shows its graph; else in ``bits``'s)."""
    path = pick_low(bdd, u)
    if path is not None:
        return {b: path.get(b, False) for b in bits}
    out: State = {}  # pragma: no cover - another BDD package
    free = set(bits) - set(bdd.support(u))
    for b in bits:
        if b in free:  # u does not read it: false works
            out[b] = False
            continue
        low = bdd.let({b: False}, u)
        if low != bdd.false:
            out[b], u = False, low
        else:
            out[b], u = True, bdd.let({b: True}, u)
    return out


class Rings:
    """The rings of a points fixpoint, with the witnesses' questions: which ring first meets
    a set, and a point of a ring inside a set."""

    def __init__(self, bdd: Manager) -> None:
        self.bdd = bdd
        self.rings: list[Node] = []
        self._blocks: list[Node] | None = None

    def __len__(self) -> int:
        return len(self.rings)

    def append(self, u: Node) -> None:
        self.rings.append(u)
        self._blocks = None

    def ring(self, k: int) -> Node:
        return self.rings[k]

    def meets(self, k: int, u: Node) -> bool:
        return self.rings[k] & u != self.bdd.false

    def first(self, u: Node) -> int | None:
        """Return the index of the first ring that meets ``u`` (None: no ring does).

        A binary search over the unions of blocks of rings, then a scan of one block."""
        bdd, rings = self.bdd, self.rings
        if self._blocks is None:
            blocks, acc = [], bdd.false
            for k, r in enumerate(rings):
                acc |= r
                if k % RING_BLOCK == RING_BLOCK - 1 or k == len(rings) - 1:
                    blocks.append(acc)
            self._blocks = blocks
        blocks = self._blocks
        if not blocks or blocks[-1] & u == bdd.false:
            return None
        lo, hi = 0, len(blocks) - 1  # the first block whose union meets u
        while lo < hi:
            mid = (lo + hi) // 2
            if blocks[mid] & u != bdd.false:
                hi = mid
            else:
                lo = mid + 1
        start = lo * RING_BLOCK
        return next(k for k in range(start, start + RING_BLOCK) if rings[k] & u != bdd.false)

    def pick(self, k: int, u: Node, bits: Iterable[str]) -> State:
        """Return a point of ring ``k`` inside ``u`` (each bit false where it can be)."""
        return pick_bits(self.bdd, self.rings[k] & u, bits)


@dataclass
class BareFacts:
    """The points, their rings and the stable states of one GRAFCET; sets on demand."""

    g: Grafcet
    enc: Encoding
    micro: MicroStep
    clock: Clock
    rings: Rings
    points: Node
    stable: Node  # the reachable stable states (situation and previous inputs; no error)
    primed: dict[str, str] = field(default_factory=dict)  # the primed copy of each point bit
    moves: Node = None  # some transition fires (the micro-step's guards)
    first: bool = False  # stored actions on events: points carry the FIRST bit
    _steps_only: Node | None = field(default=None, repr=False)
    _sched: list[tuple[Node, set[str]]] | None = field(default=None, repr=False)
    _unread: set[str] | None = field(default=None, repr=False)
    init: Node = None  # the points of the first event: the initial situation, any inputs

    @property
    def bdd(self) -> Manager:
        return self.enc.bdd

    def count(self, u: Node) -> int | None:
        """Return the number of states in ``u`` (None: too many to count exactly)."""
        return count_states(self.bdd, u, len(self.enc.state_bits))

    @property
    def point_bits(self) -> tuple[str, ...]:
        """Return the bits of a point: the state bits, the inputs, and FIRST where it exists."""
        enc = self.enc
        return (*enc.state_bits, *enc.input_bits, *((FIRST,) if self.first else ()))

    @cached_property
    def inputs_in_range(self) -> Node:
        """Return the input vectors whose integer codes are in range (one code per value)."""
        u = self.bdd.true
        for lo, hi, bits in self.enc.int_inputs.values():
            u &= _codes_upto(self.bdd, bits, hi - lo)
        return u

    @cached_property
    def prev_to_input(self) -> dict[str, str]:
        """Return each previous-input bit's input bit (Boolean inputs and integer codes)."""
        return prev_input_bits(self.enc)

    @property
    def go(self) -> Node:
        """Return the points whose micro-step fires and is not an error."""
        return self.micro.fires & ~self.micro.error

    @property
    def ended(self) -> Node:
        return self.points & ~self.micro.fires

    # -- steps and pairs --------------------------------------------------------------------

    @property
    def steps_only(self) -> Node:
        """Return the projection of the stable states onto the step bits."""
        if self._steps_only is None:
            steps = set(self.enc.steps.values())
            others = [b for b in self.enc.state_bits if b not in steps]
            self._steps_only = self.bdd.exist(others, self.stable) if others else self.stable
        return self._steps_only

    def concurrent_pairs(self) -> frozenset[frozenset[str]]:
        """Return the pairs of steps active together in some reachable stable situation."""
        bdd, enc = self.bdd, self.enc
        names = [s.name for s in self.g.steps]
        S = self.steps_only
        out: set[frozenset[str]] = set()
        for i, a in enumerate(names):
            self.clock.tick()
            Sa = S & enc.active(a)
            if Sa == bdd.false:
                continue
            for b in names[i + 1 :]:
                if Sa & enc.active(b) != bdd.false:
                    out.add(frozenset((a, b)))
        return frozenset(out)

    def maximal_situations(self, limit: int) -> tuple[int | None, list[frozenset[str]]]:
        """Return how many step sets of stable situations are maximal under inclusion, and up
        to ``limit`` of them (least first in the BDD order)."""
        bdd, enc = self.bdd, self.enc
        S = self.steps_only
        bits = list(enc.steps.values())
        primed = {b: enc.primed[b] for b in bits}
        Sp = bdd.let(primed, S)
        sub, bigger = bdd.true, bdd.false
        for b in bits:
            x, xp = enc.var(b), enc.var(primed[b])
            sub &= ~x | xp
            bigger |= xp & ~x
        above = and_exists(bdd, Sp, sub & bigger, set(primed.values()))
        M = S & ~above
        n = count_states(bdd, M, len(bits))
        found: list[frozenset[str]] = []
        rest = M
        name_of = {b: s for s, b in enc.steps.items()}
        while rest != bdd.false and len(found) < limit:
            self.clock.tick()
            st = pick_bits(bdd, rest, bits)
            found.append(frozenset(name_of[b] for b, v in st.items() if v))
            rest &= ~bdd.cube(st)
        return n, found

    def project_steps(self, u: Node) -> frozenset[str]:
        """Return the active steps of one state of the non-empty ``u``."""
        st = pick_bits(self.bdd, u, self.enc.state_bits)
        return frozenset(s for s, b in self.enc.steps.items() if st[b])

    def steps_cube(self, steps: frozenset[str]) -> Node:
        """Return the states whose active steps are exactly ``steps``."""
        return self.bdd.cube({b: s in steps for s, b in self.enc.steps.items()})

    # -- points -----------------------------------------------------------------------------

    def can_fire(self, transition: str) -> Node:
        """Return the points at which ``transition`` fires."""
        return self.points & self.micro.fired[transition]

    def race(self, variable: str) -> Node:
        """Return the points whose micro-step writes ``variable`` in conflict."""
        u = self.micro.conflicts.get(variable)
        return self.bdd.false if u is None else self.points & u & ~self.micro.clash

    def out_of_range(self, variable: str) -> Node:
        """Return the points whose micro-step writes ``variable`` out of range."""
        u = self.micro.ranges.get(variable)
        return self.bdd.false if u is None else self.points & u & ~self.micro.clash

    def transient_steps(self) -> frozenset[str]:
        """Return the steps active at some point (stable or within an evolution)."""
        P = self.points
        return frozenset(
            s.name for s in self.g.steps if P & self.enc.active(s.name) != self.bdd.false
        )

    def cycles(self) -> Node:
        """Return the points on a cycle of micro-steps (an unstable evolution passes them)."""
        Y = self.points & self.go
        while True:
            self.clock.tick()
            new = Y & _micro_image(self, Y)
            if new == Y:
                return Y
            Y = new

    def dead(self) -> Node:
        """Return the stable states whose situation nothing ever fires from (any inputs, any
        previous inputs)."""
        bdd, enc = self.bdd, self.enc
        if self.first:
            return self._dead_after_events()
        free = [*enc.input_bits, *self.prev_to_input]
        some = bdd.exist(free, self.micro.fires) if free else self.micro.fires
        return self.stable & ~some

    def _dead_after_events(self) -> Node:
        """Return the stable states from which no path of points reaches a firing transition.

        A stored action on an event can change a variable while nothing fires, so a quiet
        situation may lead to another: the points from which a firing is reachable are a
        least fixpoint backwards (a micro-step back by composition, an event back by
        renaming the previous inputs to the inputs of the ended point)."""
        bdd, enc, m = self.bdd, self.enc, self.micro
        P, go, ended = self.points, self.go, self.ended
        prev_to_input = self.prev_to_input
        L = frontier = P & self.moves
        # every point that fires is live from the start: a micro-step back can only add a
        # point that runs an event action and fires nothing, whose successors are ``after``
        # (so only those of the frontier need composing back)
        acting = P & go & ~self.moves
        after = _micro_image(self, acting) if acting != bdd.false else bdd.false
        while frontier != bdd.false:
            self.clock.tick()
            near = frontier & after
            back = acting & bdd.let(m.next, near) if near != bdd.false else bdd.false
            at_first = bdd.exist([FIRST], frontier & bdd.var(FIRST))
            if enc.input_bits:
                at_first = bdd.exist(list(enc.input_bits), at_first)
            if prev_to_input:
                at_first = bdd.let(prev_to_input, at_first)
            back |= ended & at_first
            frontier = P & back & ~L
            L |= frontier
        live = bdd.exist([FIRST], L & bdd.var(FIRST))
        if enc.input_bits:
            live = bdd.exist(list(enc.input_bits), live)
        return self.stable & ~live

    # -- witnesses --------------------------------------------------------------------------

    def as_points(self, states: Node) -> Node:
        """Return the ended points whose stable state (inputs as previous ones) is in ``states``."""
        p2i = self.prev_to_input
        if not p2i:
            return self.ended & states
        renamed = self.bdd.let(p2i, states)
        return self.ended & renamed

    def trace_to_stable(self, states: Node, kind: str = "witness") -> Trace | None:
        """Return a trace from the initial state into the stable states ``states``, or None."""
        if self.enc.initial & states != self.bdd.false:
            return Trace(kind, (self._decode(self._initial()),), None)
        found = self.transient_trace(self.as_points(states), kind)
        return found[0] if found else None

    def _initial(self) -> State:
        return pick_bits(self.bdd, self.enc.initial, self.enc.state_bits)

    def _decode(self, st: State, ins: State | None = None) -> TraceState:
        return self.enc.decode(st, ins)

    def transient_trace(self, target: Node, kind: str = "witness") -> tuple[Trace, int] | None:
        """Return a trace whose last event passes through a point of ``target``, and the
        micro-step (0: the first) of that event at which it does; None if no point is in it.

        From a point of the first ring ``target`` meets, back to a point of the first event:
        each step back goes to a predecessor (by a micro-step, same inputs, or by an event
        from an ended point) in the earliest ring that has one, which is before the point's
        own (it was added as an image of earlier points)."""
        bdd, enc, f = self.bdd, self.enc, self.micro
        hit = self.rings.first(target)
        if hit is None:
            return None
        bits = self.point_bits
        point = self.rings.pick(hit, target, bits)
        back = [(point, False)]  # (point, reached by an event)
        keys = list(f.next)
        p2i = self.prev_to_input
        while self.init & bdd.cube(point) == bdd.false:
            self.clock.tick()
            # a micro-step predecessor (same inputs) in an earlier ring is in the one before
            # (each ring's micro-step image is in the rings after it)
            fixed = {b: v for b, v in point.items() if b not in f.next}
            by_micro = self.rings.ring(hit - 1) & bdd.cube(fixed) if hit else bdd.false
            if by_micro != bdd.false:
                by_micro &= self.go
            for b in keys:
                if by_micro == bdd.false:
                    break
                by_micro &= f.next[b] if point[b] else ~f.next[b]
            same = {b: point[b] for b in enc.state_bits if b not in p2i}
            same.update({i: point[p] for p, i in p2i.items()})
            by_event = ~f.fires & bdd.cube(same) if point.get(FIRST, True) else None
            j_event = self.rings.first(by_event) if by_event is not None else None
            event = by_micro == bdd.false or (j_event is not None and j_event < hit - 1)
            j = j_event if event else hit - 1
            assert j is not None and j < hit, "a point without an earlier predecessor"
            back[-1] = (point, event)
            point = self.rings.pick(j, by_event if event else by_micro, bits)
            hit = j
            back.append((point, False))
        back.reverse()  # back[0] is a point of ring 0; back[k][1]: reached from back[k-1] by an event
        states = [self._decode(self._initial())]
        micro_index = 0
        for k, (_, by_event) in enumerate(back):
            if by_event:  # the event before it ended at back[k - 1]
                prev = back[k - 1][0]
                ins = {b: prev[b] for b in enc.input_bits}
                st = {b: prev[b] for b in enc.state_bits}
                st.update({p: prev[i] for p, i in self.prev_to_input.items()})
                states.append(self._decode(st, ins))
                micro_index = 0
            elif k:
                micro_index += 1
        start = states[-1]
        last = back[-1][0]
        states.append(self._finish(last, start, micro_index))
        return Trace(kind, tuple(states), None), micro_index

    def _finish(self, point: State, start: TraceState, done: int) -> TraceState:
        """Return the Kripke state the last event of a trace leads to, from ``point`` (the
        ``done``-th micro-step of that event, from the stable state ``start``): followed on
        the concrete values to stability, an error or a revisited situation."""
        bdd, enc, f = self.bdd, self.enc, self.micro
        ins = {b: point[b] for b in enc.input_bits}
        cur = dict(point)
        seen = {tuple(sorted(cur.items()))}
        kind: str | None = None
        while True:
            self.clock.tick()
            here = bdd.cube(cur)  # one point, every bit given: a function holds there iff
            if f.fires & here == bdd.false:  # its conjunction with it is not empty
                break
            if f.error & here != bdd.false:
                kind = "range" if f.range_first & here != bdd.false else "conflict"
                break
            nxt = dict(cur)
            for b, u in f.next.items():
                nxt[b] = u & here != bdd.false
            cur = nxt
            key = tuple(sorted(cur.items()))
            if key in seen:
                kind = "unstable"
                break
            seen.add(key)
        if kind is None:
            st = {b: cur[b] for b in enc.state_bits}
            st.update({p: ins[i] for p, i in self.prev_to_input.items()})
            return self._decode(st, ins)
        return TraceState(start.active, start.values, kind, self._decode(cur, ins).inputs)


def prev_input_bits(enc: Encoding) -> dict[str, str]:
    """Return each previous-input bit of ``enc`` with the input bit it takes at an event."""
    out = {p: enc.inputs[n] for n, p in enc.prevs.items()}
    for n, (_, _, bits) in enc.int_prevs.items():
        out.update(zip(bits, enc.int_inputs[n][2], strict=True))
    return out


def _codes_upto(bdd: Manager, bits: tuple[str, ...], top: int) -> Node:
    """Return the binary codes (LSB first) of 0..top over ``bits`` (one node per bit)."""
    le = bdd.true  # the code's bits below j are at most top's bits below j
    for j, b in enumerate(bits):
        x = bdd.var(b)
        le = (~x | le) if (top >> j) & 1 else (~x & le)
    return le


# the witnesses' search for the first ring meeting a set: unions of this many rings
RING_BLOCK = 16

# a cluster of the micro-step's parts grows up to this many nodes (bench/agrafe_check.py)
CLUSTER_NODES = 20_000


def _owners(f: BareFacts) -> dict[str, int]:
    """Return, for each bit the micro-step writes, the index of the partial grafcet it belongs
    to: its step's, or the partial of the first step whose stored action writes it."""
    g, enc = f.g, f.enc
    index = {p.name: j for j, p in enumerate(g.partials)}
    where = g.partial_of
    owner: dict[str, int] = {}
    for s, b in enc.steps.items():
        if s in where:
            owner[b] = index[where[s]]
    for a in g.stored_actions:
        if a.step not in where:
            continue
        v = a.variable
        bits = [enc.bools[v]] if v in enc.bools else list(enc.ints[v][2]) if v in enc.ints else []
        for b in bits:
            owner.setdefault(b, index[where[a.step]])
    return owner


def _schedule(f: BareFacts) -> list[tuple[Node, set[str]]]:
    """Return the clusters of the parts ``v' ↔ f_v`` of the micro-step, with the bits to
    quantify after each.

    The parts are taken partial grafcet by partial grafcet (a partial's steps and the
    variables its actions write: their next values read mostly its own bits and inputs), and
    consecutive parts are conjoined while the cluster stays under ``CLUSTER_NODES``: a point
    set meets a few clusters instead of one part per bit."""
    if f._sched is None:
        bdd, enc, m = f.bdd, f.enc, f.micro
        owner = _owners(f)
        keys = sorted(m.next, key=lambda b: owner.get(b, len(owner) + 1))  # stable: by partial
        parts: list[Node] = []
        group: list[int | None] = []
        for b in keys:
            t = bdd.apply("<->", enc.var(f.primed[b]), m.next[b])
            here = owner.get(b)
            if parts and group[-1] == here:
                both = parts[-1] & t
                if len(both) <= CLUSTER_NODES:
                    parts[-1] = both
                    continue
            parts.append(t)
            group.append(here)
        last: dict[str, int] = {}
        for j, t in enumerate(parts):
            for v in bdd.support(t):
                if v in m.next:
                    last[v] = j
        f._sched = [(t, {v for v, j2 in last.items() if j2 == j}) for j, t in enumerate(parts)]
    return f._sched


def _micro_image(f: BareFacts, P: Node) -> Node:
    """Return the points one micro-step after the points ``P`` (their inputs kept)."""
    bdd, m = f.bdd, f.micro
    sched = _schedule(f)
    if f._unread is None:  # the written bits no cluster reads: quantified first
        used = set().union(*(bdd.support(t) for t, _ in sched)) if sched else set()
        f._unread = set(m.next) - used
    first = f._unread & set(bdd.support(P))
    if first:
        P = bdd.exist(first, P)
    for t, q in sched:
        P = and_exists(bdd, P, t, q)
    return bdd.let({f.primed[b]: b for b in m.next}, P)


def _event_image(f: BareFacts, E: Node) -> Node:
    """Return the points of the next event after the ended points ``E`` (any inputs)."""
    bdd, enc = f.bdd, f.enc
    p2i = f.prev_to_input
    if p2i:
        E = bdd.exist(list(p2i), E)
        E = bdd.let({i: p for p, i in p2i.items()}, E)
    E = bdd.exist(list(enc.input_bits), E) & f.inputs_in_range if enc.input_bits else E
    return bdd.exist([FIRST], E) & bdd.var(FIRST) if f.first else E


def _with_first(bdd: Manager, m: MicroStep, m0: MicroStep) -> MicroStep:
    """Return the micro-step of a point: ``m0`` (the first of the event, stored actions on
    events run, it goes on when one runs even if nothing fires) where FIRST holds, else ``m``;
    FIRST is false after it."""
    F = bdd.var(FIRST)

    def pick(u0: Node, u: Node) -> Node:
        return bdd.ite(F, u0, u)

    nxt = {
        b: pick(m0.next.get(b, bdd.var(b)), m.next.get(b, bdd.var(b))) for b in {*m.next, *m0.next}
    }
    nxt[FIRST] = bdd.false

    def per(a: dict[str, Node], b: dict[str, Node]) -> dict[str, Node]:
        return {v: pick(a.get(v, bdd.false), b.get(v, bdd.false)) for v in {*a, *b}}

    return MicroStep(
        nxt,
        pick(m0.fires | m0.acts, m.fires),
        pick(m0.error, m.error),
        pick(m0.range_first, m.range_first),
        per(m0.fired, m.fired),
        per(m0.conflicts, m.conflicts),
        per(m0.ranges, m.ranges),
        pick(m0.clash, m.clash),
        m0.acts & F,
    )


def _sift_pairs(bdd: Manager) -> None:
    """Reorder the variables once by sifting (the encoding's order places a flag next to the
    step that writes it, far from the transitions that read it), then put each primed bit
    back right after its own, for the image's renaming."""
    try:
        bdd.reorder()
        level = {v: bdd.level_of_var(v) for v in bdd.vars}
        order: list[str] = []
        for v in sorted((v for v in bdd.vars if not v.endswith("'")), key=level.__getitem__):
            order.append(v)
            if v + "'" in level:
                order.append(v + "'")
        bdd.reorder({v: i for i, v in enumerate(order)})
    except (AttributeError, TypeError):  # pragma: no cover - a BDD package without it
        pass


# re-sift during the points fixpoint when the points' BDD has grown this many times since
# the last sifting, above a floor of nodes (small models never pay for it), while the
# manager (the rings kept for the witnesses included) is below a ceiling, past which a
# sifting costs more than it saves (bench/agrafe_check.py, docs/performance.md)
SIFT_FLOOR, SIFT_GROWTH, SIFT_CEILING = 2_500, 4, 1_000_000


def _configure(bdd: Manager, **options: bool) -> None:
    try:
        bdd.configure(**options)
    except (AttributeError, TypeError, ValueError):  # pragma: no cover - another BDD package
        pass


def _input_groups(f: BareFacts) -> list[Node]:
    """Return, for each partial grafcet (when there are two or more), the input vectors in
    which only the inputs it reads may be true (integer inputs: at ``lo``), once each; none
    where a single group would allow every input."""
    g, enc, bdd = f.g, f.enc, f.bdd
    if len(g.partials) < 2 or not enc.input_bits:
        return []
    where = g.partial_of
    reads: dict[str, set[str]] = {p.name: set() for p in g.partials}
    for t in g.transitions:  # a transition belongs to its (first) upstream step's partial
        if t.pre and t.pre[0] in where:
            reads[where[t.pre[0]]] |= ex.variables(t.receptivity)
    for a in g.actions:
        if a.step in where:
            reads[where[a.step]] |= ex.variables(a.condition)
            if isinstance(a, StoredAction):
                reads[where[a.step]] |= ex.variables(a.value)
    bits_of: dict[str, tuple[str, ...]] = {n: (b,) for n, b in enc.inputs.items()}
    bits_of.update({n: bits for n, (_, _, bits) in enc.int_inputs.items()})
    out: list[Node] = []
    seen: set[frozenset[str]] = set()
    for p in g.partials:
        mine = frozenset(b for n in reads[p.name] for b in bits_of.get(n, ()))
        if mine in seen or len(mine) == len(enc.input_bits):
            continue
        seen.add(mine)
        out.append(bdd.cube({b: False for b in enc.input_bits if b not in mine}))
    return out


def build_facts(g: Grafcet, clock: Clock) -> BareFacts:
    """Return the points and stable states of ``g`` (EncodingError: not representable).

    The points are a least fixpoint. With one partial grafcet, or none, it is computed
    breadth first: each ring one micro-step or one event further. With two or more, it is
    *chained*: the events in which only one partial's inputs are true are saturated group
    after group (one station moves while the others wait), until no group adds a point;
    then the events with every input, from every stable state at once, and again, until a
    pass with every input adds nothing. A breadth-first ring holds every combination of
    the micro-step depths that partials evolving side by side are at (the events it
    continues started at different rings), which grows as the product of the stations
    enclosed by one coordinator (docs/performance.md); a chained ring holds one station's
    depths, or one depth of every event. Every point added is an image of reachable points,
    and the result is closed under the micro-step and every event: the same least fixpoint,
    in another order. A ring is the set of points one image added; a point's predecessor
    is in an earlier ring, not always the one before (``transient_trace``).
    """
    first = relation.derive(g).first
    enc = encode(g)
    bdd = enc.bdd
    _configure(bdd, reordering=True)  # "something fires" is large in the encoding's order
    try:
        micro = moves = micro_step(enc)
        if first:
            # stored actions on events run in the first micro-step of an event only
            # (docs/semantics.md): a point says whether it is that micro-step
            bdd.declare(FIRST, FIRST + "'")
            micro = _with_first(bdd, micro, micro_step(enc, first=True))
    finally:
        _configure(bdd, reordering=False)
    _sift_pairs(bdd)
    primed = dict(enc.primed)
    if first:
        primed[FIRST] = FIRST + "'"
    facts = BareFacts(
        g, enc, micro, clock, Rings(bdd), bdd.false, bdd.false, primed, moves.fires, first
    )
    go, quiet = facts.go, ~micro.fires
    init = enc.initial & facts.inputs_in_range & (bdd.var(FIRST) if first else bdd.true)
    facts.init = init
    rings = facts.rings
    Z = bdd.false
    sifted = SIFT_FLOOR

    def saturate(allowed: Node) -> bool:
        """Add the points of the events whose inputs are in ``allowed``; say if any was new."""
        nonlocal Z, sifted
        frontier = (_event_image(facts, Z & quiet) | init) & allowed & ~Z
        added = False
        while frontier != bdd.false:
            clock.tick()
            Z |= frontier
            rings.append(frontier)
            added = True
            if SIFT_GROWTH * sifted < len(Z) and len(bdd) <= SIFT_CEILING:
                # the order chosen for the micro-step does not suit the growing point sets
                # (their inputs, met far from the steps that read them): sift again
                _sift_pairs(bdd)
                sifted = max(len(Z), SIFT_FLOOR)
            new = _micro_image(facts, frontier & go)
            new |= _event_image(facts, frontier & quiet) & allowed
            frontier = new & ~Z
        return added

    groups = _input_groups(facts)
    while True:
        while sum(saturate(a) for a in groups):  # every group, again while one adds
            pass
        if not saturate(bdd.true):
            break
    facts.points = Z
    ended = Z & quiet
    p2i = facts.prev_to_input
    if p2i:
        ended = bdd.exist(list(p2i), ended)
        ended = bdd.let({i: p for p, i in p2i.items()}, ended)
    free = [*enc.input_bits, *((FIRST,) if first else ())]
    stable = enc.initial | (bdd.exist(free, ended) if free else ended)
    facts.stable = stable
    return facts


__all__ = ["ERR_CONFLICT", "ERR_RANGE", "ERR_UNSTABLE", "BareFacts", "build_facts", "pick_bits"]
