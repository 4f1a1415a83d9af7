"""A stand-in for the NuSMV binary, for end-to-end tests of the adapter (never a checker).

It prints what NuSMV 2.5.4 prints (banner, then one verdict line per spec of
the model file in batch order: CTLSPECs, then INVARSPECs) with verdicts and
traces chosen by the test through environment variables:

  FAKE_NUSMV_MODE     honest (default) | garbage | hang | syntax | crash | oom
  FAKE_NUSMV_FALSE    comma-separated property names printed as false
  FAKE_NUSMV_TRACE    a file whose text is printed after each false verdict
  FAKE_NUSMV_TOOL     the tool name in the banner (NuSMV)
"""

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

BANNER = "\n".join(
    [
        "*** This is {tool} 2.5.4 (compiled on Sun Dec 13 08:04:56 UTC 2026)",
        "*** Enabled addons are: compass ",
        "*** For more information on NuSMV see <http://nusmv.fbk.eu>",
        "*** or email to <nusmv-users@list.fbk.eu>.",
        "*** Please report bugs to <nusmv-users@fbk.eu>",
        "",
        "*** Copyright (c) 2010, Fondazione Bruno Kessler",
        "",
        "*** This version of NuSMV is linked to the CUDD library version 2.4.1",
        "*** Copyright (c) 1995-2004, Regents of the University of Colorado",
        "",
        "",
    ]
)


def main() -> int:
    mode = os.environ.get("FAKE_NUSMV_MODE", "honest")
    model = Path(sys.argv[-1])
    sys.stdout.write(BANNER.format(tool=os.environ.get("FAKE_NUSMV_TOOL", "NuSMV")))
    sys.stdout.flush()
    if mode == "garbage":
        sys.stdout.write("\x00\x17 spec is true?\n-- specification is maybe\n")
        return 0
    if mode == "hang":
        subprocess.Popen([sys.executable, "-c", "import time; time.sleep(120)"])
        time.sleep(120)
        return 0
    if mode == "syntax":
        sys.stderr.write(
            f'\nfile {model.name}: line 4: at token "CTLSPEC": syntax error\n\n\n'
            f"file {model.name}: line 4: Parser error\n\nNuSMV terminated by a signal\n"
        )
        return 1
    if mode == "oom":
        sys.stderr.write("Out of memory allocating 4194304 bytes\n")
        return 1
    text = model.read_text()
    specs = re.findall(r"^(CTLSPEC|INVARSPEC) NAME (\w+) := (.*);\s*$", text, re.M)
    specs.sort(key=lambda s: s[0] != "CTLSPEC")  # batch order: CTL, then invariants
    false = set(filter(None, os.environ.get("FAKE_NUSMV_FALSE", "").split(",")))
    trace = os.environ.get("FAKE_NUSMV_TRACE")
    for n, (kind, name, formula) in enumerate(specs):
        word = "specification" if kind == "CTLSPEC" else "invariant"
        verdict = "false" if name in false else "true"
        # NuSMV re-prints the formula: drop doubled parentheses around atoms
        printed = formula.replace("((", "(").replace("))", ")")
        print(f"-- {word} {printed}  is {verdict}")
        if verdict == "false" and trace:
            print("-- as demonstrated by the following execution sequence")
            print(Path(trace).read_text().replace("@", str(n + 1)), end="")
        if mode == "crash" and n == 0:
            sys.stdout.flush()
            os.kill(os.getpid(), signal.SIGSEGV)
    return 0


if __name__ == "__main__":
    sys.exit(main())
