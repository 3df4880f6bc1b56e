"""The vehicle validation checks pass, and fail when the vehicle model is broken."""

from __future__ import annotations

import pytest

import railvib.validation.checks  # registers every check
import railvib.vehicle.model
from railvib.validation.check import CHECKS

KEYS = [k for k in CHECKS if k.startswith("vehicle.")]


def failures(result) -> str:
    return "\n".join(f"{c.quantity}: reference {c.reference:.6g}, computed {c.computed:.6g}, "
                     f"error {c.error:.3g} > tolerance {c.tolerance:.3g}"
                     for c in result.comparisons if not c.passed)


def test_every_vehicle_check_is_registered():
    assert set(KEYS) == {"vehicle.kanes_method", "vehicle.natural_frequencies"}


# the KanesMethod reference (sympy) and the compile of its layout take ~9 s on a loaded machine
@pytest.mark.parametrize("key", [pytest.param(k, marks=pytest.mark.slow)
                                 if k == "vehicle.kanes_method" else k for k in KEYS])
def test_check_passes(key):
    result = CHECKS[key]()
    assert result.key == key and result.module == "vehicle"
    assert result.reference and result.note and result.plots and result.comparisons
    assert result.passed, failures(result)


def test_a_stiffness_one_percent_too_high_fails_the_frequency_check(monkeypatch):
    original = railvib.vehicle.model.Vehicle._stiffness
    monkeypatch.setattr(railvib.vehicle.model.Vehicle, "_stiffness",
                        lambda self, q, load: 1.01 * original(self, q, load))
    result = CHECKS["vehicle.natural_frequencies"]()
    assert not result.passed
    assert not any(c.passed for c in result.comparisons)   # every frequency moves by 0.5 %
