"""What a validation check is: comparisons against a reference, with the curves to plot.

A check is a function with no arguments, registered with :func:`check`, that computes railvib's
result and the reference (a closed form, a published value or an independent code) and returns
a :class:`CheckResult`: the comparisons (reference, computed, error, tolerance) and the curves of
its figure. The test suite asserts that every registered check passes; the validation report
(:mod:`railvib.validation.report`) shows the same results as figures and tables. Results are
plain data (numbers, arrays, strings), so they can be written to JSON and plotted anywhere.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

__all__ = ["CHECKS", "CheckResult", "Comparison", "Curve", "Plot", "check"]


@dataclass(frozen=True)
class Comparison:
    """One compared quantity.

    ``error`` is measured as ``measure`` says: "relative" (|computed − reference| / |reference|,
    or a norm of it for a curve, said in ``quantity``), "absolute" (in ``unit``) or "dB".
    """

    quantity: str
    """What is compared, e.g. "Rayleigh speed at ν = 0.25"."""
    reference: float
    computed: float
    error: float
    tolerance: float
    unit: str = ""
    """Unit of reference and computed (and of the error when measure is "absolute")."""
    measure: str = "relative"

    @property
    def passed(self) -> bool:
        return bool(np.isfinite(self.error) and self.error <= self.tolerance)


@dataclass(frozen=True)
class Curve:
    """One line of a figure; ``role`` is "reference" (drawn as markers or a dashed line) or
    "railvib" (a solid line)."""

    label: str
    x: np.ndarray
    y: np.ndarray
    role: str = "railvib"


@dataclass(frozen=True)
class Plot:
    """One panel: curves on labelled axes (labels carry the units, e.g. "frequency [Hz]")."""

    xlabel: str
    ylabel: str
    curves: tuple[Curve, ...]
    xscale: str = "linear"
    yscale: str = "linear"
    title: str = ""


@dataclass(frozen=True)
class CheckResult:
    """The outcome of one check."""

    key: str
    """Dotted name, module first: "soil.rayleigh_speed"."""
    module: str
    title: str
    reference: str
    """The reference: formula, source or independent code, in a sentence or two."""
    comparisons: tuple[Comparison, ...]
    plots: tuple[Plot, ...] = ()
    note: str = ""
    """Why the tolerance is what it is, and anything a reader should know."""
    wall_s: float = field(default=0.0, compare=False)

    @property
    def passed(self) -> bool:
        return bool(self.comparisons) and all(c.passed for c in self.comparisons)


CHECKS: dict[str, Callable[[], CheckResult]] = {}
"""Registered checks by key, in registration order (modules import in pipeline order)."""


def check(key: str) -> Callable[[Callable[[], CheckResult]], Callable[[], CheckResult]]:
    """Register a check function under `key` (module first, "soil.rayleigh_speed")."""

    def register(function: Callable[[], CheckResult]) -> Callable[[], CheckResult]:
        if key in CHECKS:
            raise ValueError(f"validation check {key!r} is registered twice")
        CHECKS[key] = function
        return function

    return register
