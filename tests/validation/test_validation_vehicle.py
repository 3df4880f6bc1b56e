"""The vehicle validation checks pass, and fail when the vehicle model is broken."""

from __future__ import annotations

import railvib.validation.checks  # registers every check
import railvib.vehicle.model
from railvib.validation.check import CHECKS

KEYS = [k for k in CHECKS if k.startswith("vehicle.")]


def test_every_vehicle_check_is_registered():
    assert set(KEYS) == {"vehicle.kanes_method", "vehicle.natural_frequencies"}


def test_a_stiffness_one_percent_too_high_fails_the_frequency_check(monkeypatch):
    original = railvib.vehicle.model.Vehicle._stiffness
    monkeypatch.setattr(railvib.vehicle.model.Vehicle, "_stiffness",
                        lambda self, q, load: 1.01 * original(self, q, load))
    result = CHECKS["vehicle.natural_frequencies"]()
    assert not result.passed
    assert not any(c.passed for c in result.comparisons)   # every frequency moves by 0.5 %
