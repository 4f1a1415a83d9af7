"""Generate benchmark plans: N vehicles × M commands, each mission chained to the previous one.

    .venv/bin/python bench/generate.py 8 20 > /tmp/plan-8x20.json

Mission k (k ≥ 1) has one command that waits for a command of mission k-1
(its middle command waits for the previous mission's middle command, a
handover), so the missions form a chain of conditions. Motion targets lie on a
circle per vehicle; the middle command of mission k drives to the point where
mission k-1's middle command was, so those pairs are at the same place.
"""

from __future__ import annotations

import argparse
import json
import math
import sys


def generate(n: int, m: int, links: int = 1) -> dict[str, object]:
    """Return the JSON data of an N×M plan with ``links`` chained conditions per mission."""
    if n < 1 or m < 1:
        raise ValueError("need at least one vehicle and one command")
    vehicles = []
    missions = []
    mid = m // 2
    for k in range(n):
        kind = "UAV" if k % 2 else "UGV"
        vid = f"{kind.lower()}{k}"
        vehicles.append({"id": vid, "type": kind})
        cmds: list[dict[str, object]] = []
        for j in range(m):
            cid = f"{vid}_c{j}"
            if j == 0:
                cmd: dict[str, object] = {
                    "id": cid,
                    "command": "takeOff" if kind == "UAV" else "start",
                }
            elif j == m - 1 and m > 2:
                cmd = {"id": cid, "command": "land" if kind == "UAV" else "stop"}
            else:
                angle = 2 * math.pi * j / m
                x, y = round(10 * k + 3 * math.cos(angle), 3), round(3 * math.sin(angle), 3)
                if j == mid and k > 0:  # meet the previous vehicle where its middle command went
                    pa = 2 * math.pi * mid / m
                    x, y = round(10 * (k - 1) + 3 * math.cos(pa), 3), round(3 * math.sin(pa), 3)
                params: dict[str, object] = {"pos_x": x, "pos_y": y, "vel": 1.0}
                if kind == "UAV":
                    params["pos_z"] = 2.0
                cmd = {
                    "id": cid,
                    "command": "flyTo" if kind == "UAV" else "driveTo",
                    "params": params,
                }
            cmds.append(cmd)
        if k > 0:
            prev = missions[-1]["commands"]
            for link in range(links):
                j = min(m - 1, mid + link)
                cmds[j]["conditions"] = [prev[min(m - 1, mid + link)]["id"]]  # type: ignore[index]
        missions.append({"vehicle": vid, "commands": cmds})
    return {
        "format": "grafcet2smv/plan@1",
        "name": f"bench-{n}x{m}",
        "safety_distance": 0.5,
        "vehicles": vehicles,
        "missions": missions,
    }


def pipeline(n: int, m: int, every: int = 3) -> dict[str, object]:
    """Return the pipeline shape: command i of vehicle j waits for command i of vehicle j-1.

    The links are at every ``every``-th command (i = every-1, 2*every-1, ...), so an N×M
    pipeline has (N-1)·⌊M/every⌋ handovers: the hard shape for symbolic checkers.
    """
    data = generate(n, m, links=0)
    missions = data["missions"]
    assert isinstance(missions, list)
    for k in range(1, n):
        cmds, prev = missions[k]["commands"], missions[k - 1]["commands"]
        for i in range(every - 1, m, every):
            cmds[i]["conditions"] = [prev[i]["id"]]
    data["name"] = f"pipeline-{n}x{m}"
    return data


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("vehicles", type=int)
    ap.add_argument("commands", type=int)
    ap.add_argument("--links", type=int, default=1, help="chained conditions per mission")
    ap.add_argument(
        "--pipeline", action="store_true", help="the pipeline shape (a handover every 3rd command)"
    )
    args = ap.parse_args(argv)
    data = (
        pipeline(args.vehicles, args.commands)
        if args.pipeline
        else generate(args.vehicles, args.commands, args.links)
    )
    json.dump(data, sys.stdout, indent=1)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
