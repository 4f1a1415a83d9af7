"""Run the CLI, and check the shape of a bad-input answer.

``cli`` runs ``main`` in this process: under pytest the stack is deeper than a
user's run, so a walk that fits here fits there too; an exception that escapes
``main`` (what a user would see as a traceback) fails the test. ``cli_process``
runs a real ``python -m grafcet2smv`` for the exit status a shell sees.
"""

from __future__ import annotations

import contextlib
import io
import subprocess
import sys
from pathlib import Path

from grafcet2smv.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
HANDOVER = str(ROOT / "examples" / "package_handover.json")
HANDOVER_LISTING = ROOT / "examples" / "package_handover.txt"
PRESS = ROOT / "examples" / "press_cell.grafcet.json"


def cli(*args: str) -> tuple[int, str, str]:
    """Return exit code, stdout and stderr of ``grafcet2smv ARGS``, run in this process."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(args))
    return code, out.getvalue(), err.getvalue()


def cli_process(*args: str) -> tuple[int, str, str]:
    """Return exit code, stdout and stderr of ``python -m grafcet2smv ARGS`` (a fresh process)."""
    r = subprocess.run(
        [sys.executable, "-m", "grafcet2smv", *args],
        capture_output=True,
        text=True,
        encoding="utf-8",
        errors="backslashreplace",
        cwd=ROOT,
        timeout=600,
    )
    return r.returncode, r.stdout, r.stderr


def one_error(code: int, err: str, *fragments: str) -> str:
    """Assert exit 2 and exactly one ``error:`` line holding ``fragments``, no traceback."""
    assert "Traceback" not in err, err
    assert code == 2, err
    errors = [line for line in err.splitlines() if line.startswith("error:")]
    assert len(errors) == 1, err
    for f in fragments:
        assert f in errors[0], errors[0]
    return errors[0]


def no_crash(code: int, err: str) -> None:
    """Assert a verdict (0 or 1) without a traceback."""
    assert "Traceback" not in err, err
    assert code in (0, 1), err
