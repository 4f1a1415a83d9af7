"""Return the ``grafcet2smv`` command-line application.

Exit codes: 0 ok (all properties hold), 1 a property is violated, 2 bad input,
3 tool error or an inconclusive verdict (UNKNOWN, TIMEOUT, MEMOUT, TOOL_ERROR).
Every command module imports heavy libraries (dd, pybullet, matplotlib) inside
its function, so ``grafcet2smv --help`` stays fast.
"""

from __future__ import annotations

import importlib

import typer

from .. import __version__
from ..collector import collector_paused
from ..errors import EXIT_TOOL_ERROR, Grafcet2SmvError
from .ending import finish, release

# Explicit registry: each module has ``register(app)``. Order is the --help order.
COMMAND_MODULES = (
    "verify",
    "check",
    "export",
    "render",
    "convert",
    "import",
    "schema",
    "summary",
    "properties",
    "backends",
    "simulate",
    "rules",
    "report",
)

HELP = """Verify mission plans of autonomous vehicles through GRAFCET (IEC 60848) models.

A plan (JSON or timepoint listing) becomes a GRAFCET; the GRAFCET is checked
against the property library (CTL model checking, structural and static
analyses), exported to SMV, GAL or PNML, drawn, or simulated.

Exit codes: 0 ok, 1 a property is violated, 2 bad input, 3 tool error or
inconclusive verdict.
"""

app = typer.Typer(
    name="grafcet2smv",
    help=HELP,
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"grafcet2smv {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """Verify mission plans of autonomous vehicles through GRAFCET models."""


def _register() -> None:
    # no cycle collection meanwhile: the command modules' imports (pydantic's models among
    # them) make objects that live on, which each collection would scan again
    with collector_paused():
        _import_commands()


def _import_commands() -> None:
    for name in COMMAND_MODULES:
        try:
            module = importlib.import_module(f"{__package__}.cmd_{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"{__package__}.cmd_{name}":
                continue  # a command whose module is not there yet
            raise
        module.register(app)


_register()


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; map known errors to their exit code with one line on stderr."""
    try:
        return _dispatch(argv)
    finally:
        release()


def _dispatch(argv: list[str] | None) -> int:
    try:
        rv = app(args=argv, standalone_mode=False)
    except Grafcet2SmvError as exc:
        typer.echo(f"error: {exc}", err=True)
        return exc.exit_code
    except typer.Exit as exc:
        return int(exc.exit_code or 0)
    except typer.Abort:
        typer.echo("aborted", err=True)
        return EXIT_TOOL_ERROR
    except KeyboardInterrupt:
        typer.echo("interrupted", err=True)
        return 130
    except Exception as exc:  # a click usage error (typer vendors click) or a bug
        show = getattr(exc, "show", None)
        code = getattr(exc, "exit_code", None)
        if callable(show) and isinstance(code, int):
            show()
            return code
        raise
    return rv if isinstance(rv, int) else 0


def run() -> None:
    """Entry point: exit with main()'s code (without teardown when the command allows it)."""
    finish(_dispatch(None))


if __name__ == "__main__":  # pragma: no cover
    run()
