"""CTL formulas the export tests compare with the embedded checker (tests)."""

from __future__ import annotations

from grafcet2smv.check.base import Query, Target
from grafcet2smv.ctl.parser import parse_ctl
from grafcet2smv.ctl.resolve import resolve
from grafcet2smv.library import default_queries

PLAN_EXTRA = {
    "handover": [
        "EX active(ugv_start)",
        "AX active(ugv_start)",
        "AG (active(ugv_drop) -> EX done(ugv_drop))",
        "AG (active(ugv_drop) -> AX (active(ugv_drop) | done(ugv_drop)))",
        "E[!done(ugv_drop) U active(uav_takeoff)]",
        "A[!active(uav_takeoff) U done(ugv_drop)]",
        "EG !ended(ugv)",
        "AG (waiting(uav_takeoff) -> AF active(uav_takeoff))",
        "EF (active(ugv_home) & active(uav_land))",
        "AG !(ugv_dropCmd & uav_grabCmd)",
    ],
    "mutual_wait": ["EF active(a_grab)", "AG EF ended(a)", "EG !ended(a)", "AF ended(b)"],
    "three_vehicles": ["A[!active(usv_go) U done(uav_up)]", "EF (active(usv_go) & active(uav_go))"],
}
GRAFCET_CTL = {
    "sync": ["AG (X2 <-> X3)", "AG (X4 -> AX (X4 | X1))", "EF o", "AG EF X1", "EG X1", "AF X4"],
    "selection": ["EF conflict", "AG (n <= 1)", "EF (X2 & X3)", "AG (X4 -> EX X1)", "A[X1 U X4]"],
    "conflict": ["EF conflict", "AG !error", "EF (X4 & v)", "AG (conflict -> X0)", "EX conflict"],
    "unstable": ["EF unstable", "AG (unstable -> X1)", "EF X3", "AG !X2", "EX EX X3"],
    "unstable_tail": [
        "EF unstable",
        "AG !error",
        "EF conflict",
        "AG (unstable -> X0)",
        "EX unstable",
        "AX !unstable",
        "EF (X3 & m)",
        "E[!unstable U X3]",
        "A[!X3 U unstable]",
        "EG !X3",
        "AF X1",
        "AG (unstable -> AX unstable)",
        "EF (unstable & EX (unstable & m))",
        "AG (error -> AG error)",
        "EF (X1 & EX unstable)",
    ],
    "edges": ["EF X2", "AG EF X1", "EX X2", "AG (X2 -> EX X1)", "E[X1 U X2]", "AG X1", "AX X2"],
}


def queries_for(target: Target, plan: str | None, texts: list[str]) -> list[Query]:
    """Return the default queries of ``plan`` (None: none) plus the resolved ``texts``."""
    qs = (
        list(default_queries(target.plan_grafcet))
        if plan is not None and target.plan_grafcet
        else []
    )
    for k, text in enumerate(texts):
        qs.append(Query(f"extra{k}", resolve(parse_ctl(text), target.grafcet, target.trace), text))
    return qs
