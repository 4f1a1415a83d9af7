import subprocess
import sys

from grafcet2smv import __version__
from grafcet2smv.cli.main import main


def test_version(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"grafcet2smv {__version__}"


def test_help_lists_commands(capsys):
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    for cmd in ("convert", "schema", "summary"):
        assert cmd in out
    assert "Exit codes" in out


def test_unknown_command_is_a_usage_error(capsys):
    assert main(["frobnicate"]) == 2


def test_help_does_not_import_heavy_libraries():
    code = (
        "import sys; from grafcet2smv.cli.main import main; main(['--help']);"
        "heavy = [m for m in ('dd', 'pybullet', 'matplotlib', 'owlready2', 'shapely') if m in sys.modules];"
        "print('HEAVY:' + ','.join(heavy))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip().splitlines()[-1] == "HEAVY:"


def test_static_verify_of_a_plan_does_not_import_the_bdd_checker(tmp_path):
    # the bare-GRAFCET analyses (dd, networkx) are imported only for a GRAFCET model
    from pathlib import Path

    plan = Path(__file__).resolve().parents[2] / "examples" / "package_handover.json"
    code = (
        "import sys; from grafcet2smv.cli.main import main;"
        f"code = main(['verify', '--engine', 'static', '--no-cache', {str(plan)!r}]);"
        "heavy = [m for m in ('dd', 'networkx') if m in sys.modules];"
        "print('EXIT:%d HEAVY:%s' % (code, ','.join(heavy)))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=tmp_path
    ).stdout
    assert out.strip().splitlines()[-1] == "EXIT:0 HEAVY:"


def test_verify_in_process_leaves_the_collector_as_it_was(capsys):
    import gc
    from pathlib import Path

    plan = Path(__file__).resolve().parents[2] / "examples" / "same_target.json"
    assert gc.isenabled()
    assert main(["verify", "--no-cache", str(plan)]) == 1  # the command pauses it meanwhile
    assert gc.isenabled()
    from grafcet2smv.cli import ending

    assert ending._KEPT == []  # the reports kept from teardown are let go in-process
    assert "some properties are violated" in capsys.readouterr().out
    gc.disable()
    try:
        assert main(["verify", "--no-cache", str(plan)]) == 1
        assert not gc.isenabled()  # paused by the caller: left paused
    finally:
        gc.enable()


def test_verify_ends_without_teardown_with_its_whole_report_and_exit_code(tmp_path):
    """The console entry point ends verify with os._exit: the output must be flushed first."""
    import json
    from pathlib import Path

    examples = Path(__file__).resolve().parents[2] / "examples"
    cmd = [sys.executable, "-m", "grafcet2smv", "verify", "--no-cache"]
    text = subprocess.run([*cmd, str(examples / "same_target.json")], capture_output=True, text=True)
    assert text.returncode == 1
    assert text.stdout.endswith("some properties are violated\n")
    out = subprocess.run(
        [*cmd, "-f", "json", str(examples / "package_handover.json")], capture_output=True, text=True
    )
    assert out.returncode == 0 and json.loads(out.stdout)["plans"][0]["properties"]
    from tests.library.test_fast_instantiate import pipeline

    big = tmp_path / "big.json"
    big.write_text(json.dumps(pipeline(30, 12).to_json_data()))
    piped = subprocess.run(  # a report far larger than a pipe's buffer, read by a slow reader
        f"{' '.join(cmd)} -f json {big} | (sleep 0.5; cat)",
        shell=True,
        capture_output=True,
        text=True,
    )
    assert len(piped.stdout) > 150_000  # a pipe holds 64 KiB
    assert len(json.loads(piped.stdout)["plans"][0]["properties"]) > 150
    written = tmp_path / "r.json"
    res = subprocess.run([*cmd, "-f", "json", "-o", str(written), str(examples / "mutual_wait.json")])
    assert res.returncode == 1 and json.loads(written.read_text())["plans"]
    bad = subprocess.run([*cmd, str(tmp_path / "missing.json")], capture_output=True, text=True)
    assert bad.returncode == 2 and bad.stderr.startswith("error:")
