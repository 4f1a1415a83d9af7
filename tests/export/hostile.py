"""A plan whose ids and name try to break out of every exported format (tests)."""

from __future__ import annotations

import json
from pathlib import Path

HOSTILE = [
    "x; CTLSPEC FALSE",
    '</text></name></place><place id="evil">',
    "drohne-ü-飛行",
    "a\nCTLSPEC NAME p := FALSE; -- ",
    "*/ } transition t [true] { x = 1; } //",
    "{{ 7*7 }}{% raw %}",
    "b\r\u2028\u0085MODULE main",
    'q"; AG(FALSE); #',
]


def hostile_plan(folder: Path, benign: bool = False) -> Path:
    """Write the hostile plan (or the same plan with plain ids) and return its path."""
    ids = [f"c{k}" for k in range(len(HOSTILE))] if benign else HOSTILE
    plan = {
        "format": "grafcet2smv/plan@1",
        "name": "plan" if benign else "evil\nMODULE main {{ 1+1 }} </net>",
        "vehicles": [
            {"id": "v1" if benign else "v1\n-- x", "type": "UGV"},
            {"id": "v2" if benign else "</net>", "type": "UAV"},
        ],
        "missions": [
            {
                "vehicle": "v1" if benign else "v1\n-- x",
                "commands": [
                    {"id": ids[0], "command": "start"},
                    {
                        "id": ids[1],
                        "command": "driveTo",
                        "params": {"pos_x": 1.0, "pos_y": 1.0, "vel": 1.0},
                    },
                    {"id": ids[2], "command": "grab", "params": {"object": "box"}},
                    {"id": ids[3], "command": "stop"},
                ],
            },
            {
                "vehicle": "v2" if benign else "</net>",
                "commands": [
                    {"id": ids[4], "command": "takeOff", "conditions": [ids[2]]},
                    {
                        "id": ids[5],
                        "command": "flyTo",
                        "params": {"pos_x": 1.0, "pos_y": 1.0, "pos_z": 1.0, "vel": 1.0},
                    },
                    {"id": ids[6], "command": "grab", "params": {"object": "box"}},
                    {"id": ids[7], "command": "land", "conditions": [ids[3]]},
                ],
            },
        ],
    }
    path = folder / ("benign.json" if benign else "hostile.json")
    path.write_text(json.dumps(plan, ensure_ascii=False), encoding="utf-8")
    return path


def hostile_queries(target: object, ids: list[str], vehicles: tuple[str, str]) -> list[object]:
    """Return queries over the plan's ids, with ids (and texts) taken from the hostile strings."""
    from grafcet2smv.check.base import Query
    from grafcet2smv.ctl import syntax as s
    from grafcet2smv.ctl.resolve import resolve

    def q(k: int, f: s.Formula) -> Query:
        return Query(
            HOSTILE[k] + f" #{k}", resolve(f, target.grafcet, target.trace), HOSTILE[-1 - k]
        )  # type: ignore[attr-defined]

    act, done = (lambda c: s.Call("active", c)), (lambda c: s.Call("done", c))
    ended = s.And(s.Call("ended", vehicles[0]), s.Call("ended", vehicles[1]))
    return [
        q(0, s.AG(s.Not(s.And(act(ids[1]), act(ids[5]))))),
        q(1, s.EF(done(ids[3]))),
        q(2, s.AG(s.Implies(act(ids[2]), s.AF(done(ids[2]))))),
        q(3, s.AG(s.EF(ended))),
        q(4, s.EX(act(ids[0]))),
    ]
