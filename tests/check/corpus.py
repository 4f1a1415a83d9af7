"""The conformance corpus: named cases (model, formula, assumption, expected verdict).

Every expected verdict below was derived by hand, by reasoning on the model
with docs/semantics.md (the reasoning is in the comment next to each case) —
never by running a checker. Models are small plans (tests/data/check/*.json)
and small bare GRAFCETs (tests/data/check/*.grafcet.json).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from pathlib import Path

from grafcet2smv.check.base import COMMANDS_FINISH, NO_ASSUMPTION, Query, Target
from grafcet2smv.ctl.parser import parse_ctl
from grafcet2smv.ctl.resolve import resolve

DATA = Path(__file__).resolve().parent.parent / "data" / "check"
CF, NONE = COMMANDS_FINISH, NO_ASSUMPTION
EXAMPLE = "../../../examples/package_handover.json"  # relative to DATA


@dataclass(frozen=True)
class Case:
    """One case: on ``model`` (a file in tests/data/check), ``formula`` gives ``expected``."""

    name: str
    model: str
    formula: str
    assumption: str
    expected: str  # "HOLDS" | "VIOLATED"
    why: str


def C(name: str, model: str, formula: str, expected: str, why: str, assumption: str = CF) -> Case:
    return Case(name, model, formula, assumption, expected, why)


H, V = "HOLDS", "VIOLATED"

CASES: tuple[Case, ...] = (
    # --- mini_handover.json: ugv [u_move, u_drop]; uav [a_takeoff (waits for u_drop), a_fly]
    # Steps: ugv 10 (initial), 11 u_move, 12 u_drop; uav 20 (initial), 21 a_takeoff, 22 a_fly.
    C(
        "handover-safety",
        "mini_handover.json",
        "AG !(active(u_move) & active(a_takeoff))",
        H,
        "a_takeoff needs u_dropDone, set when u_drop's step is left; u_move comes before u_drop, "
        "so whenever a_takeoff can be active the ugv is past u_move",
    ),
    C(
        "handover-safety-drop",
        "mini_handover.json",
        "AG !(active(u_drop) & active(a_takeoff))",
        H,
        "u_dropDone is set only by leaving u_drop's step, the last of the ugv: the ugv has ended",
    ),
    C(
        "handover-cond-reachable",
        "mini_handover.json",
        "EF u_dropDone",
        H,
        "finish u_move then u_drop: the stored action sets u_dropDone",
    ),
    C(
        "handover-takeoff-reachable",
        "mini_handover.json",
        "EF active(a_takeoff)",
        H,
        "the event finishing u_drop with a_takeoffFinished false stops at a_takeoff's step",
    ),
    C(
        "handover-no-deadlock",
        "mini_handover.json",
        "AG EF (ended(ugv) & ended(uav))",
        H,
        "from every reachable state the remaining commands can finish; no condition is cyclic",
    ),
    C(
        "handover-no-deadlock-none",
        "mini_handover.json",
        "AG EF (ended(ugv) & ended(uav))",
        H,
        "EF needs no fairness: the same paths exist without the assumption",
        NONE,
    ),
    C(
        "handover-af-fair",
        "mini_handover.json",
        "AF (ended(ugv) & ended(uav))",
        H,
        "on fair paths each active command step is eventually left (its only extra condition, "
        "u_dropDone, is set for good once the ugv ends)",
    ),
    C(
        "handover-af-none",
        "mini_handover.json",
        "AF (ended(ugv) & ended(uav))",
        V,
        "without the assumption u_move may never finish (u_moveFinished false forever)",
        NONE,
    ),
    C(
        "handover-response-fair",
        "mini_handover.json",
        "AG (active(u_move) -> AF done(u_move))",
        H,
        "justice on u_move's step: u_moveFinished infinitely often while it is active "
        "fires its exit",
    ),
    C(
        "handover-response-none",
        "mini_handover.json",
        "AG (active(u_move) -> AF done(u_move))",
        V,
        "the path staying in u_move forever is allowed without fairness",
        NONE,
    ),
    C(
        "handover-initial-stable",
        "mini_handover.json",
        "X10 & X20",
        H,
        "the initial situation is a state although t10 (receptivity 1) is firable in it",
    ),
    C(
        "handover-initial-left",
        "mini_handover.json",
        "AX !X10",
        H,
        "every event fires t10 (receptivity 1): step 10 is never active again",
    ),
    C(
        "handover-initial-never-again",
        "mini_handover.json",
        "EF (X10 & EX X10)",
        V,
        "X10 holds only in the initial state, and no event keeps it",
    ),
    C(
        "handover-initial-only",
        "mini_handover.json",
        "AG (X10 -> X20)",
        H,
        "X10 only in the initial state, where X20 holds too",
    ),
    C(
        "handover-ex-start",
        "mini_handover.json",
        "EX active(u_move)",
        H,
        "the first event with u_moveFinished false fires t10 and stops at u_move",
    ),
    C(
        "handover-ax-start",
        "mini_handover.json",
        "AX active(u_move)",
        V,
        "with u_moveFinished true the first event passes u_move (to u_drop or further)",
    ),
    C(
        "handover-ex-end",
        "mini_handover.json",
        "EX ended(ugv)",
        H,
        "u_moveFinished and u_dropFinished both true: the first event passes both steps",
    ),
    C(
        "handover-ex-everything",
        "mini_handover.json",
        "EX (ended(ugv) & ended(uav))",
        H,
        "all four Finished true: ugv passes its steps, u_dropDone is set on the way, uav follows "
        "in the same transient evolution and ends too",
    ),
    C(
        "handover-au-fair",
        "mini_handover.json",
        "A[!active(a_takeoff) U done(u_drop)]",
        H,
        "a_takeoff cannot start before u_drop is done, and u_drop is eventually done on fair paths",
    ),
    C(
        "handover-au-none",
        "mini_handover.json",
        "A[!active(a_takeoff) U done(u_drop)]",
        V,
        "without fairness done(u_drop) may never come",
        NONE,
    ),
    C(
        "handover-waiting",
        "mini_handover.json",
        "EF waiting(a_takeoff)",
        H,
        "the uav's initial step is active while u_dropDone is unset (e.g. in the initial state)",
    ),
    C(
        "handover-eg-fair",
        "mini_handover.json",
        "EF EG active(u_move)",
        V,
        "staying in u_move forever needs u_moveFinished false forever: not fair",
    ),
    C(
        "handover-eg-none",
        "mini_handover.json",
        "EF EG active(u_move)",
        H,
        "without fairness the ugv may stay in u_move forever",
        NONE,
    ),
    C(
        "handover-no-error",
        "mini_handover.json",
        "AG !error",
        H,
        "a plan only ever writes 1 to its condition variables: no conflict, and chains "
        "cannot cycle",
    ),
    C(
        "handover-output",
        "mini_handover.json",
        "AG (u_dropCmd <-> active(u_drop))",
        H,
        "the output of a command is the continuous action of its step",
    ),
    # --- examples/package_handover.json (the paper's use case): ugv start, to_package, grab,
    # to_handover, drop, home, stop; uav takeoff (waits for ugv_drop), to_handover, grab,
    # to_target, drop, home, land
    C(
        "example-handover-safety",
        EXAMPLE,
        "AG !(active(ugv_to_handover) & active(uav_to_handover))",
        H,
        "uav_to_handover comes after uav_takeoff, which waits for ugv_drop, after ugv_to_handover",
    ),
    C(
        "example-grab-after-drop",
        EXAMPLE,
        "AG !(active(ugv_drop) & active(uav_grab))",
        H,
        "uav_grab needs ugv_dropDone, set when ugv_drop's step is left",
    ),
    C(
        "example-takeoff-condition",
        EXAMPLE,
        "EF ugv_dropDone",
        H,
        "the ugv finishes its first five commands",
    ),
    C(
        "example-takeoff-order",
        EXAMPLE,
        "AG (active(uav_takeoff) -> done(ugv_drop))",
        H,
        "uav_takeoff's step is entered only with ugv_dropDone",
    ),
    C(
        "example-parallel",
        EXAMPLE,
        "EF (active(ugv_home) & active(uav_grab))",
        H,
        "after the drop the missions run in parallel: ugv_homeFinished false, the uav goes on",
    ),
    C(
        "example-ex",
        EXAMPLE,
        "EX active(uav_takeoff)",
        H,
        "one event finishing the ugv's first five commands, with uav_takeoffFinished false",
    ),
    C(
        "example-uav-ends-fair",
        EXAMPLE,
        "AF ended(uav)",
        H,
        "on fair paths the ugv reaches ugv_drop's end, then every uav command finishes",
    ),
    C("example-uav-ends-none", EXAMPLE, "AF ended(uav)", V, "ugv_start may never finish", NONE),
    # --- mutual_wait.json: ugv [u0, u1 (waits for a1)]; uav [a0, a1 (waits for u1)]
    C(
        "deadlock-cond",
        "mutual_wait.json",
        "EF u1Done",
        V,
        "u1's step is entered only when a1Done is set, which needs a1's step, which needs u1Done",
    ),
    C(
        "deadlock-never-ends",
        "mutual_wait.json",
        "AG EF (ended(ugv) & ended(uav))",
        V,
        "already from the initial state neither mission can end",
    ),
    C(
        "deadlock-starts",
        "mutual_wait.json",
        "EF (active(u0) & active(a0))",
        H,
        "both first commands start (their transitions have receptivity 1)",
    ),
    C(
        "deadlock-stuck-fair",
        "mutual_wait.json",
        "AF done(u0)",
        V,
        "leaving u0's step needs u0Finished & a1Done; a1Done never comes, so even the fair path "
        "(u0Finished true forever) stays: deadlock is a verdict, not a crash",
    ),
    C(
        "deadlock-waiting",
        "mutual_wait.json",
        "EF EG waiting(u1)",
        H,
        "u0's step active and a1Done unset forever, on a fair path",
    ),
    C("deadlock-never-active", "mutual_wait.json", "AG !active(a1)", H, "a1 would need u1Done"),
    # --- chain_fair.json: ugv [u1, u2 (waits for a1)]; uav [a1]
    C(
        "fair-wait-done",
        "chain_fair.json",
        "AF done(u2)",
        H,
        "a1 finishes (justice), a1Done is set for good, then u1's exit u1Finished & a1Done fires "
        "at the next event with u1Finished (infinitely often), then u2 finishes",
    ),
    C(
        "fair-wait-done-none",
        "chain_fair.json",
        "AF done(u2)",
        V,
        "without fairness a1 may never finish, and u1's step never be left",
        NONE,
    ),
    C(
        "fair-ended",
        "chain_fair.json",
        "AF ended(uav)",
        H,
        "a1 finishes on fair paths and its transition is final",
    ),
    C(
        "fair-not-stuck",
        "chain_fair.json",
        "EF EG !ended(ugv)",
        V,
        "every fair path ends the ugv (see fair-wait-done)",
    ),
    C(
        "fair-stuck-none",
        "chain_fair.json",
        "EF EG !ended(ugv)",
        H,
        "without fairness the ugv can stay in u1 forever",
        NONE,
    ),
    C(
        "fair-ag-af",
        "chain_fair.json",
        "AG AF (ended(ugv) & ended(uav))",
        H,
        "from every state, fair paths end both missions",
    ),
    C(
        "fair-order",
        "chain_fair.json",
        "AG (active(u2) -> done(a1))",
        H,
        "u2's step is entered only when a1Done, set on leaving a1's step",
    ),
    # --- transient.grafcet.json: 1 -t1(a)-> 2 -t2(1)-> 3 -t3(b)-> 1 (a cycle)
    C(
        "transient-never-active",
        "transient.grafcet.json",
        "EF X2",
        V,
        "t2 has receptivity 1: whenever 2 is activated the same transient evolution leaves it; "
        "error sinks keep the situation the event started from (1 or 3), never 2",
    ),
    C(
        "transient-target",
        "transient.grafcet.json",
        "EF X3",
        H,
        "a true, b false: 1 -> 2 -> 3 and stable at 3",
    ),
    C(
        "transient-unstable",
        "transient.grafcet.json",
        "EF unstable",
        H,
        "a and b true from 1: 1 -> 2 -> 3 -> 1 revisits the situation 1",
    ),
    C(
        "transient-ag-unstable",
        "transient.grafcet.json",
        "AG !unstable",
        V,
        "see transient-unstable",
    ),
    C(
        "transient-sink-keeps",
        "transient.grafcet.json",
        "AG EF X1",
        V,
        "from the stable 3, a and b true cycle 3 -> 1 -> 2 -> 3: the unstable sink keeps "
        "X3 forever",
    ),
    C(
        "transient-back",
        "transient.grafcet.json",
        "AG ((X3 & !error) -> EX X1)",
        H,
        "b true, a false from 3: t3 fires, t1 does not, stable at 1",
    ),
    C(
        "transient-back-sink",
        "transient.grafcet.json",
        "AG (X3 -> EX X1)",
        V,
        "the unstable sink reached from 3 keeps X3 and has no other successor than itself",
    ),
    C(
        "transient-sink-forever",
        "transient.grafcet.json",
        "AG (unstable -> AX unstable)",
        H,
        "an error sink has one successor, itself",
    ),
    C(
        "transient-sink-situation",
        "transient.grafcet.json",
        "AG (unstable -> (X1 | X3))",
        H,
        "the sink's situation is the stable one the failing event started from",
    ),
    # --- conflict.grafcet.json: 1 -t1(a)-> {2, 3}; on activation 2: v := 1, 3: v := 0
    C(
        "conflict-reachable",
        "conflict.grafcet.json",
        "EF conflict",
        H,
        "t1 activates 2 and 3 at once: two stored actions write 1 and 0 to v in one firing",
    ),
    C("conflict-ag", "conflict.grafcet.json", "AG !error", V, "see conflict-reachable"),
    C(
        "conflict-never-written",
        "conflict.grafcet.json",
        "EF v",
        V,
        "the only firing that writes v conflicts; the sink keeps v = 0",
    ),
    C("conflict-ex", "conflict.grafcet.json", "EX conflict", H, "the event with a true"),
    C(
        "conflict-ax",
        "conflict.grafcet.json",
        "AX conflict",
        V,
        "the event with a false is a self-loop",
    ),
    C("conflict-eg", "conflict.grafcet.json", "EG !conflict", H, "a false forever"),
    C(
        "conflict-sink",
        "conflict.grafcet.json",
        "AG (conflict -> AX conflict)",
        H,
        "error sinks keep their flag forever",
    ),
    C("conflict-not-unstable", "conflict.grafcet.json", "EF unstable", V, "t1 fires at most once"),
    # --- agree.grafcet.json: the same with both actions writing 1: no conflict
    C(
        "agree-no-conflict",
        "agree.grafcet.json",
        "AG !conflict",
        H,
        "two stored actions writing the same value are not a conflict",
    ),
    C("agree-written", "agree.grafcet.json", "EF (v & X2 & X3)", H, "a true: {2, 3} with v = 1"),
    # --- counter.grafcet.json: n in 0..2, init 0;
    #     1 -t1(a)-> 2 (on activation n := n + 1) -t2(b)-> 1;
    #     output o while 1 is active and n = 2
    C(
        "counter-reach-2",
        "counter.grafcet.json",
        "EF n = 2",
        H,
        "a, then b, then a: n = 2 at step 2",
    ),
    C(
        "counter-in-range",
        "counter.grafcet.json",
        "AG n <= 2",
        H,
        "the firing that would write 3 is a range error; the sink keeps the old value",
    ),
    C(
        "counter-range",
        "counter.grafcet.json",
        "EF conflict",
        H,
        "a third activation of 2 writes 3 outside 0..2: a range error, reported like a conflict",
    ),
    C(
        "counter-not-unstable",
        "counter.grafcet.json",
        "EF unstable",
        V,
        "a and b true: 1 -> 2 -> 1 -> ... n grows each time, so no situation repeats before the "
        "range error",
    ),
    C("counter-output", "counter.grafcet.json", "EF o", H, "a, b, a, b: step 1 with n = 2"),
    C(
        "counter-first",
        "counter.grafcet.json",
        "AG (X2 -> n >= 1)",
        H,
        "each activation of 2 increments n",
    ),
    C("counter-zero", "counter.grafcet.json", "EF (X2 & n = 0)", V, "see counter-first"),
    C(
        "counter-ex-range",
        "counter.grafcet.json",
        "EX conflict",
        H,
        "a and b true from the initial state: n goes 1, 2, then 3 within one event",
    ),
    # --- sync.grafcet.json: 1 -t1(a)-> {2, 3}; 2 -t2(b)-> 4; 3 -t3(c)-> 5; {4, 5} -t4(1)-> 6
    C(
        "sync-join-transient",
        "sync.grafcet.json",
        "EF (X4 & X5)",
        V,
        "t4 (receptivity 1) fires in the evolution that makes 4 and 5 active together",
    ),
    C("sync-end", "sync.grafcet.json", "EF X6", H, "a, b, c"),
    C(
        "sync-order",
        "sync.grafcet.json",
        "AG (X4 -> X3)",
        H,
        "4 is stable only while 5 is not active; then 3 still is (5 comes only from 3)",
    ),
    C("sync-parallel", "sync.grafcet.json", "EF (X2 & X5)", H, "a then c: 2 and 5 active"),
    C(
        "sync-ex",
        "sync.grafcet.json",
        "EX X6",
        H,
        "a, b, c true in the first event: 1 -> {2,3} -> {4,5} -> 6",
    ),
    C("sync-ax", "sync.grafcet.json", "AX X6", V, "a false: the first event fires nothing"),
    C(
        "sync-au",
        "sync.grafcet.json",
        "A[!X6 U (X2 | X4)]",
        V,
        "the first event can go straight to 6 (a, b, c true)",
    ),
    # --- selection.grafcet.json: 1 -t1(a)-> 2, 1 -t2(b)-> 3: a non-exclusive selection
    C(
        "selection-both",
        "selection.grafcet.json",
        "EF (X2 & X3)",
        H,
        "a and b true: every firable transition fires, both branches become active",
    ),
    C(
        "selection-exclusive",
        "selection_exclusive.grafcet.json",
        "EF (X2 & X3)",
        V,
        "receptivities a and !a & b are exclusive",
    ),
    C(
        "selection-exclusive-either",
        "selection_exclusive.grafcet.json",
        "AG (X1 | X2 | X3)",
        H,
        "the token is always somewhere",
    ),
    # --- edges.grafcet.json: 1 -t1(rise(a))-> 2 -t2(b)-> 1
    C(
        "edges-no-retrigger",
        "edges.grafcet.json",
        "AG (X1 -> EX X2)",
        V,
        "2 -> 1 with a and b true leaves a_prev = 1: from that state rise(a) needs a to fall first",
    ),
    C(
        "edges-held",
        "edges.grafcet.json",
        "EF (X1 & AX X1)",
        H,
        "the state (1, a_prev = 1) of edges-no-retrigger",
    ),
    C(
        "edges-unstable",
        "edges.grafcet.json",
        "EF unstable",
        H,
        "from (1, a_prev = 0) with a and b: rise(a) stays true during the transient evolution, "
        "1 -> 2 -> 1 revisits",
    ),
    C(
        "edges-first",
        "edges.grafcet.json",
        "EX X2",
        H,
        "a true, b false from the initial state (a_prev = 0)",
    ),
)


@cache
def target(model: str) -> Target:
    """Return the Target of a corpus model file."""
    from grafcet2smv.grafcet.io import load_grafcet
    from grafcet2smv.plan.load import load_plan
    from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet

    path = DATA / model
    if model.endswith(".grafcet.json"):
        return Target(load_grafcet(path))
    return Target.of_plan(plan_to_grafcet(load_plan(path).plan))


def query(case: Case) -> Query:
    """Return the resolved query of a case."""
    t = target(case.model)
    return Query(case.name, resolve(parse_ctl(case.formula), t.grafcet, t.trace), case.formula)


def groups() -> dict[tuple[str, str], list[Case]]:
    """Return the cases grouped by (model, assumption), in corpus order."""
    out: dict[tuple[str, str], list[Case]] = {}
    for c in CASES:
        out.setdefault((c.model, c.assumption), []).append(c)
    return out
