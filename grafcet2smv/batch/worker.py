"""Verify one plan in its own process: read a job (JSON) on stdin, print the report (JSON).

    python -m grafcet2smv.batch.worker < job.json

The job is ``{"plan": PATH, "options": {VerifyOptions fields}}``; the answer is
``{"report": <codec data>}`` or ``{"error": {"exit_code": 2, "message": ...}}``
for bad input. Anything else on stdout, or none, is a crashed worker.
"""

from __future__ import annotations

import json
import signal
import sys
from dataclasses import asdict
from typing import Any

from ..errors import Grafcet2SmvError
from ..verify.model import VerifyOptions


def job(plan: str, options: VerifyOptions) -> str:
    """Return the stdin text of a worker job."""
    return json.dumps({"plan": plan, "options": asdict(options)})


def _stop(signum: int, frame: object) -> None:
    """Turn the batch's SIGTERM into an exception, so that the runner kills the
    model checker this worker started (it runs in a session of its own)."""
    raise SystemExit(128 + signum)


def main() -> int:
    signal.signal(signal.SIGTERM, _stop)
    data: dict[str, Any] = json.loads(sys.stdin.read())
    opts = data["options"]
    opts["properties"] = tuple(opts.get("properties", ()))
    from ..verify import verify_plan
    from ..verify.codec import encode_report

    try:
        report = verify_plan(data["plan"], VerifyOptions(**opts))
    except Grafcet2SmvError as exc:
        print(json.dumps({"error": {"exit_code": exc.exit_code, "message": str(exc)}}))
        return 0
    print(json.dumps({"report": encode_report(report)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
