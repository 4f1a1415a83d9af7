"""Read back an SVG drawing: elements by class, text boxes by the renderer's font measure."""

from __future__ import annotations

from pathlib import Path

from lxml import etree

from grafcet2smv.plan.load import load_plan
from grafcet2smv.render.layout import FONT
from grafcet2smv.render.text import width
from grafcet2smv.transform.plan_to_grafcet import PlanGrafcet, plan_to_grafcet

NS = {"s": "http://www.w3.org/2000/svg"}
ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
DATA = ROOT / "tests" / "data" / "render"

Box = tuple[float, float, float, float]  # x1, y1, x2, y2


def plan_grafcet(path: Path) -> PlanGrafcet:
    """Return the GRAFCET of the plan file ``path``."""
    return plan_to_grafcet(load_plan(path).plan)


def parse(svg: str) -> etree._Element:
    """Return the SVG root, parsed strictly (a broken document raises)."""
    return etree.fromstring(svg.encode("utf-8"), etree.XMLParser(resolve_entities=False))


def classes(el: etree._Element) -> set[str]:
    """Return the classes of an element."""
    return set((el.get("class") or "").split())


def find(root: etree._Element, cls: str, tag: str = "*") -> list[etree._Element]:
    """Return the elements of ``tag`` having class ``cls``."""
    return [e for e in root.iter(f"{{{NS['s']}}}{tag}") if cls in classes(e)]


def text_box(el: etree._Element) -> Box:
    """Return the box a text element covers, with the renderer's monospace measure."""
    x, y = float(el.get("x")), float(el.get("y"))
    w = width(el.text or "", FONT)
    if el.get("text-anchor") == "middle":
        x -= w / 2
    return (x, y - FONT * 0.8, x + w, y + FONT * 0.25)


def rect_box(el: etree._Element) -> Box:
    """Return the box of a rect."""
    x, y = float(el.get("x")), float(el.get("y"))
    return (x, y, x + float(el.get("width")), y + float(el.get("height")))


def overlap(a: Box, b: Box) -> bool:
    """Return True if two boxes intersect (touching edges do not count)."""
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def inside(inner: Box, outer: Box) -> bool:
    """Return True if ``inner`` lies within ``outer``."""
    return (
        outer[0] <= inner[0]
        and inner[2] <= outer[2]
        and outer[1] <= inner[1]
        and inner[3] <= outer[3]
    )


def points(el: etree._Element) -> list[tuple[float, float]]:
    """Return the points of a polyline."""
    return [tuple(map(float, p.split(","))) for p in el.get("points").split()]  # type: ignore[misc]
