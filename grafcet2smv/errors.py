"""Return the project's exception hierarchy: one root, each also a matching built-in.

Exceptions are for bad input and bugs; verdicts are values (see ``check.verdict``).
The CLI maps every ``Grafcet2SmvError`` to its ``exit_code`` and prints one line.
"""

from __future__ import annotations

EXIT_OK = 0
EXIT_VIOLATED = 1
EXIT_BAD_INPUT = 2
EXIT_TOOL_ERROR = 3


class Grafcet2SmvError(Exception):
    """Root of every error grafcet2smv raises on purpose."""

    exit_code = EXIT_TOOL_ERROR


class InputError(Grafcet2SmvError, ValueError):
    """Bad input, with where it is: a file, a JSON path and/or a line and column."""

    exit_code = EXIT_BAD_INPUT

    def __init__(
        self,
        message: str,
        *,
        source: str | None = None,
        path: str | None = None,
        line: int | None = None,
        column: int | None = None,
    ) -> None:
        self.message = message
        self.source = source
        self.path = path
        self.line = line
        self.column = column
        super().__init__(self.render())

    def render(self) -> str:
        """Return ``file:line:col: json.path: message`` with the parts that are known."""
        where = []
        if self.source:
            loc = self.source
            if self.line is not None:
                loc += f":{self.line}"
                if self.column is not None:
                    loc += f":{self.column}"
            where.append(loc)
        elif self.line is not None:
            where.append(f"line {self.line}" + (f", column {self.column}" if self.column else ""))
        if self.path:
            where.append(self.path)
        return ": ".join([*where, self.message])

    def located(self, source: str) -> InputError:
        """Return this error with the file name filled in."""
        if self.source is None:
            self.source = source
            self.args = (self.render(),)
        return self


class PlanError(InputError):
    """A mission plan that is malformed or inconsistent."""


class PlanSyntaxError(PlanError):
    """A plan whose text (JSON or timepoint listing) does not parse."""


class ModelError(InputError):
    """A GRAFCET model that is structurally invalid."""


class FormulaError(InputError):
    """A property formula that does not parse or names an unknown atom."""


class ExportError(Grafcet2SmvError):
    """A model or property that an export format cannot represent soundly."""

    exit_code = EXIT_BAD_INPUT


class ToolError(Grafcet2SmvError, RuntimeError):
    """An internal failure or an external tool that could not be used."""
