"""Return the verification of mission plans against the property library (see docs/verify.md)."""

from __future__ import annotations

from .model import Finding, Outcome, PlanReport, Rule, VerifyOptions, exit_code
from .run import verify_plan

__all__ = ["Finding", "Outcome", "PlanReport", "Rule", "VerifyOptions", "exit_code", "verify_plan"]
