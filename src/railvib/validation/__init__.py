"""Validation: every physics check as a comparison against an independent reference.

:func:`run_validation` runs the registered checks (:mod:`railvib.validation.checks`);
:func:`build_report` writes them as an HTML page with figures (``railvib validation``,
``make validation``). The test suite asserts that each check passes.
"""

from railvib.validation.check import CHECKS, CheckResult, Comparison, Curve, Plot, check
from railvib.validation.report import build_report, run_validation

__all__ = ["CHECKS", "CheckResult", "Comparison", "Curve", "Plot", "build_report", "check",
           "run_validation"]
