from pathlib import Path

import pytest

from grafcet2smv.ctl import syntax as s
from grafcet2smv.ctl.parser import parse_ctl
from grafcet2smv.ctl.resolve import resolve
from grafcet2smv.errors import FormulaError
from grafcet2smv.grafcet.expr import evaluate
from grafcet2smv.plan.load import load_plan
from grafcet2smv.transform.plan_to_grafcet import plan_to_grafcet

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def handover():
    return plan_to_grafcet(load_plan(ROOT / "examples" / "package_handover.json").plan)


def pred(f):
    assert isinstance(f, s.Pred)
    return f.expr


def holds(pg, text, active, env=None):
    e = pred(resolve(parse_ctl(text), pg.grafcet, pg.trace))
    return evaluate(e, {"ugv_dropDone": False, **(env or {})}, set(active))


def test_active_is_the_command_step(handover):
    assert holds(handover, "active(ugv_drop)", {"15", "20"})
    assert not holds(handover, "active(ugv_drop)", {"16", "20"})


def test_done_means_a_later_step_or_the_end(handover):
    assert not holds(handover, "done(ugv_drop)", {"15", "20"})
    assert holds(handover, "done(ugv_drop)", {"16", "20"})
    assert holds(handover, "done(ugv_drop)", {"20"})  # the UGV mission has ended
    assert not holds(handover, "done(ugv_drop)", {"10", "20"})


def test_ended_and_waiting(handover):
    assert holds(handover, "ended(ugv)", {"21"}) and not holds(handover, "ended(ugv)", {"17"})
    assert holds(handover, "waiting(uav_takeoff)", {"20"})
    assert not holds(handover, "waiting(uav_takeoff)", {"20"}, {"ugv_dropDone": True})
    assert not holds(handover, "waiting(uav_to_handover)", {"21"})  # no condition: never waiting


def test_flags_steps_and_variables(handover):
    f = resolve(parse_ctl("EF error | X15 & ugv_dropDone"), handover.grafcet, handover.trace)
    assert isinstance(f.left.arg, s.Flag)


@pytest.mark.parametrize(
    "text, msg",
    [
        ("AG active(ugv_dorp)", "did you mean 'ugv_drop'"),
        ("ended(ufo)", "unknown vehicle"),
        ("ugv_dropFinished", "is an input"),
        ("frobnicate(ugv_drop)", "unknown atom function"),
        ("X99", "unknown atom"),
    ],
)
def test_unknown_atoms_are_errors(handover, text, msg):
    with pytest.raises(FormulaError, match=msg):
        resolve(parse_ctl(text), handover.grafcet, handover.trace)


def test_plan_atoms_need_a_plan(handover):
    with pytest.raises(FormulaError, match="needs a plan"):
        resolve(parse_ctl("active(ugv_drop)"), handover.grafcet, None)
