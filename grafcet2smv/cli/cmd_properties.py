"""``grafcet2smv properties``: list, show, lint and test the patterns of a property library."""

from __future__ import annotations

from pathlib import Path

import typer

app = typer.Typer(help="See, lint and test the property library.", no_args_is_help=True)

LIBRARY_HELP = "Property library folder (default: the shipped properties/)."


@app.command("list")
def list_(library: Path = typer.Option(None, "--library", help=LIBRARY_HELP)) -> None:
    """List the patterns: id, kind, whether in the default set, severity, title."""
    from ..library.load import load_library

    lib = load_library(library)
    width = max((len(lp.pattern.id) for lp in lib.patterns), default=2)
    for lp in lib.patterns:
        p = lp.pattern
        mark = "default" if p.default else "opt-in"
        typer.echo(f"{p.id:<{width}}  {p.kind:<10}  {mark:<7}  {p.severity:<7}  {p.title}")


@app.command("show")
def show(
    pattern_id: str = typer.Argument(..., metavar="ID", help="A pattern id."),
    library: Path = typer.Option(None, "--library", help=LIBRARY_HELP),
) -> None:
    """Show one pattern: file, selector, formula or check, assumption, rationale, examples."""
    import difflib

    from ..errors import InputError
    from ..library.load import load_library

    lib = load_library(library)
    lp = lib.get(pattern_id)
    if lp is None:
        ids = [x.pattern.id for x in lib.patterns]
        close = difflib.get_close_matches(pattern_id, ids, n=1)
        raise InputError(
            f"no pattern {pattern_id!r}" + (f" (did you mean {close[0]!r}?)" if close else "")
        )
    p = lp.pattern
    sel = p.select.model_dump(exclude_defaults=True)
    lines = [
        f"{p.id}  ({lp.path})",
        f"  title:      {p.title}",
        f"  kind:       {p.kind}{'' if p.default else ' (opt-in: not in the default set)'}",
        f"  selects:    {sel}",
    ]
    if p.formula is not None:
        lines.append(f"  formula:    {' '.join(p.formula.split())}")
    if p.check is not None:
        lines.append(f"  check:      {p.check.model_dump(exclude_defaults=True)}")
    if p.analysis is not None:
        lines.append(f"  analysis:   {p.analysis}")
    lines += [
        f"  assumption: {p.assume}",
        f"  severity:   {p.severity}",
        f"  about:      {' '.join(p.description.split())}",
        f"  rationale:  {' '.join(p.rationale.split())}",
    ]
    for ex in p.examples:
        lines.append(f"  example:    {ex.name} -> {ex.expect}")
    typer.echo("\n".join(lines))


@app.command("lint")
def lint(folder: Path = typer.Argument(None, metavar="[DIR]", help=LIBRARY_HELP)) -> None:
    """Check every pattern file: schema, categories, templates, formulas, examples."""
    from ..errors import EXIT_BAD_INPUT
    from ..library.lint import lint_library

    n, issues = lint_library(folder)
    for issue in issues:
        typer.echo(str(issue))
    typer.echo(f"{n} pattern files, {len(issues)} problems", err=True)
    raise typer.Exit(EXIT_BAD_INPUT if issues else 0)


@app.command("test")
def test(
    folder: Path = typer.Argument(None, metavar="[DIR]", help=LIBRARY_HELP),
    pattern: list[str] = typer.Option([], "--pattern", help="Only these pattern ids (repeatable)."),
    backend: str = typer.Option(
        "embedded", "--backend", help="Model checker for the ctl patterns."
    ),
    engine: str = typer.Option("auto", "--engine", help="auto, static, mc or both."),
    cross_check: bool = typer.Option(False, "--cross-check", help="Run both engines and compare."),
) -> None:
    """Run each pattern's example plans against their expected verdicts (exit 1 on a mismatch)."""
    from ..library.load import load_library
    from ..verify import VerifyOptions
    from ..verify.selftest import run_examples

    lib = load_library(folder)
    chosen = [lp for lp in lib.patterns if not pattern or lp.pattern.id in pattern]
    outcomes = run_examples(
        lib, chosen, VerifyOptions(backend=backend, engine=engine, cross_check=cross_check)
    )
    for o in outcomes:
        where = f"{o.source}:{o.line}" if o.line else o.source
        typer.echo(
            f"{'PASS' if o.passed else 'FAIL'}  {o.pattern}: {o.example}  ({o.detail})"
            + ("" if o.passed else f"  at {where}")
        )
    failed = sum(not o.passed for o in outcomes)
    typer.echo(f"{len(outcomes) - failed} passed, {failed} failed", err=True)
    raise typer.Exit(1 if failed else 0)


def register(root: typer.Typer) -> None:
    root.add_typer(app, name="properties")
