"""A stand-in NuSMV for the batch tests: hangs (with a child) on a model that names HANG_HERE,
otherwise behaves as tests/data/backends/fake_nusmv.py in its honest mode."""

import os
import subprocess
import sys
import time
from pathlib import Path

model = Path(sys.argv[-1])
if model.exists() and "HANG_HERE" in model.read_text(errors="replace"):
    child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(300)"])
    pids = os.environ.get("FAKE_NUSMV_PIDS")
    if pids:  # the test checks that nothing is left running after the kill
        Path(pids).write_text(f"{os.getpid()} {child.pid}")
    time.sleep(300)
    sys.exit(0)
# FAKE_NUSMV_SCRIPT: where fake_nusmv.py is, for a copy of this file made elsewhere
fake = Path(
    os.environ.get("FAKE_NUSMV_SCRIPT")
    or Path(__file__).resolve().parents[1] / "backends" / "fake_nusmv.py"
)
os.execv(sys.executable, [sys.executable, str(fake), *sys.argv[1:]])
