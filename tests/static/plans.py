"""Return generated plans for the static-vs-model-checker tests: chains, cycles, fan-in/out."""

from __future__ import annotations

import random

from grafcet2smv.plan.model import Plan

NAMES = ["start", "driveTo", "grab", "drop", "wait", "stop"]


def random_plan(seed: int, max_missions: int = 3, max_len: int = 3, max_total: int = 7) -> Plan:
    """Return a random plan: 1..max_missions missions, conditions anywhere (cycles included)."""
    rng = random.Random(seed)
    n_missions = rng.randint(1 if seed % 7 == 0 else 2, max_missions)
    lengths = [rng.randint(1, max_len) for _ in range(n_missions)]
    while sum(lengths) > max_total:
        i = lengths.index(max(lengths))
        lengths[i] -= 1
    ids = [[f"m{m}c{k}" for k in range(1, n + 1)] for m, n in enumerate(lengths)]
    every = [c for cs in ids for c in cs]
    shape = seed % 4  # 0 random, 1 chain across missions, 2 fan-in, 3 fan-out
    conds: dict[str, set[str]] = {c: set() for c in every}
    if shape == 1 and n_missions > 1:
        for m in range(1, n_missions):
            a = rng.choice(ids[m - 1])
            conds[rng.choice(ids[m])].add(a)
    elif shape == 2 and n_missions > 1:
        sink = rng.choice(every)
        others = [c for c in every if c[:3] != sink[:3]]  # m<i>c<k>: other missions
        for c in rng.sample(others, min(3, len(others))):
            conds[sink].add(c)
    elif shape == 3 and n_missions > 1:
        src = rng.choice(every)
        others = [c for c in every if c[:3] != src[:3]]
        for c in rng.sample(others, min(3, len(others))):
            conds[c].add(src)
    p = 0.03 if shape else 0.1
    for c in every:
        for d in every:
            if d != c and rng.random() < p:
                conds[c].add(d)
    missions = []
    for m, cs in enumerate(ids):
        cmds = []
        for c in cs:
            cmd = {"id": c, "command": rng.choice(NAMES)}
            if conds[c]:
                cmd["conditions"] = sorted(conds[c])
            cmds.append(cmd)
        missions.append({"vehicle": f"v{m}", "commands": cmds})
    data = {
        "vehicles": [{"id": f"v{m}", "type": "UGV"} for m in range(n_missions)],
        "missions": missions,
    }
    return Plan.model_validate(data)
