"""The indicator validation checks pass, and fail when an indicator kernel is broken."""

from __future__ import annotations

import numpy as np

import railvib.indicators.running
import railvib.indicators.weighting
import railvib.validation.checks  # registers every check
from railvib.validation.check import CHECKS

KEYS = [k for k in CHECKS if k.startswith("indicators.")]


def test_every_indicator_check_is_registered():
    assert set(KEYS) == {"indicators.weightings", "indicators.third_octave_bands",
                         "indicators.filter_bank_class_1", "indicators.running_rms",
                         "indicators.levels"}


def test_a_weighting_off_by_one_percent_fails_its_check(monkeypatch):
    original = railvib.indicators.weighting.weighting_response
    monkeypatch.setattr(railvib.indicators.weighting, "weighting_response",
                        lambda name, frequency: 1.01 * original(name, frequency))
    result = CHECKS["indicators.weightings"]()
    assert not result.passed
    # the table comparison sees it (1 % is more than a unit of the last digit at most entries)
    assert not result.comparisons[0].passed


def test_a_running_mean_square_off_by_one_percent_fails_its_check(monkeypatch):
    original = railvib.indicators.running.running_mean_square
    monkeypatch.setattr(railvib.indicators.running, "running_mean_square",
                        lambda *args, **kwargs: 1.01 * original(*args, **kwargs))
    result = CHECKS["indicators.running_rms"]()
    assert not result.passed
    # the RMS is off by 0.5 %: every comparison (tolerances 1e-3 and below) fails
    assert not any(c.passed for c in result.comparisons)
    assert np.all([c.error > 4e-3 for c in result.comparisons])
