"""Return the shapes of a GRAFCET drawing: what the SVG template writes, in absolute coordinates."""

from __future__ import annotations

from dataclasses import dataclass

Point = tuple[float, float]


@dataclass(frozen=True)
class Label:
    """One line of text; ``anchor`` is start, middle or end."""

    x: float
    y: float
    text: str
    anchor: str = "start"
    cls: str = "text"


@dataclass(frozen=True)
class StepShape:
    """A step square (double-framed when initial) with its number."""

    name: str
    x: float
    y: float
    w: float
    h: float
    initial: bool
    label: Label
    title: str


@dataclass(frozen=True)
class ActionShape:
    """An action box to the right of a step; stored actions carry an ↑/↓ cell (IEC 60848)."""

    step: str
    x: float
    y: float
    w: float
    h: float
    lines: tuple[Label, ...]
    when: str | None  # None: continuous; "activation" or "deactivation": stored
    mark: tuple[Point, ...]  # the arrow of a stored action: shaft end points, then the head
    divider: float  # x of the line between the arrow cell and the text (stored actions)
    title: str


@dataclass(frozen=True)
class BarShape:
    """A transition: a short bar across the link, its receptivity beside it."""

    name: str
    x1: float
    x2: float
    y: float
    lines: tuple[Label, ...]
    title: str
    final: bool


@dataclass(frozen=True)
class Polyline:
    """A link, a condition arrow or a back link, as a polyline."""

    points: tuple[Point, ...]
    cls: str
    title: str = ""


@dataclass(frozen=True)
class DoubleBar:
    """The double horizontal line of a synchronisation (parallel divergence or convergence)."""

    x1: float
    x2: float
    y: float


@dataclass(frozen=True)
class Drawing:
    """Everything a diagram shows, placed."""

    width: float
    height: float
    title: Label
    heads: tuple[Label, ...]
    rules: tuple[Polyline, ...]
    steps: tuple[StepShape, ...]
    actions: tuple[ActionShape, ...]
    connectors: tuple[tuple[float, float, float], ...]  # x1, y, x2: step to its first action box
    bars: tuple[BarShape, ...]
    links: tuple[Polyline, ...]
    syncs: tuple[DoubleBar, ...]
    conditions: tuple[Polyline, ...]
    chevrons: tuple[tuple[Point, ...], ...]
    legend: tuple[Label, ...]
