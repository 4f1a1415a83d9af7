"""Golden exports of the handover plan, byte for byte, and byte-identical across processes."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from .golden import golden_files
from .models import DATA, PLANS, ROOT


@pytest.mark.parametrize("name", sorted(golden_files()))
def test_golden(name: str) -> None:
    expected = (DATA / name).read_text(encoding="utf-8")
    assert golden_files()[name] == expected, (
        f"regenerate with: python -m tests.export.golden ({name})"
    )


def test_exports_are_byte_identical_across_processes(tmp_path: Path) -> None:
    cli = str(Path(sys.executable).parent / "grafcet2smv")
    outputs = []
    for seed in ("1", "2"):
        out = tmp_path / seed
        out.mkdir()
        env = {**os.environ, "PYTHONHASHSEED": seed}
        for to in ("smv", "gal", "pnml"):
            subprocess.run(
                [
                    cli,
                    "export",
                    str(PLANS["handover"]),
                    "--to",
                    to,
                    "-o",
                    str(out / f"h.{to}"),
                    "--backmap",
                    str(out / f"h.{to}.map.json"),
                ],
                check=True,
                env=env,
                cwd=ROOT,
                capture_output=True,
            )
        outputs.append({p.name: p.read_bytes() for p in sorted(out.iterdir())})
    assert outputs[0] == outputs[1]
    assert {"h.smv", "h.gal", "h.ctl", "h.prop", "h.pnml", "h.ReachabilityCardinality.xml"} <= set(
        outputs[0]
    )
