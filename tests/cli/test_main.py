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
