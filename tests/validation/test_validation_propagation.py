"""The propagation validation checks pass, and fail when a propagation kernel is broken."""

from __future__ import annotations

import pytest

import railvib.propagation.fixed_source
import railvib.propagation.moving_source
import railvib.validation.checks  # registers every check
from railvib.validation.check import CHECKS

KEYS = [k for k in CHECKS if k.startswith("propagation.")]


def test_every_propagation_check_is_registered():
    assert set(KEYS) == {"propagation.fixed_source_impulse",
                         "propagation.moving_load_winkler_beam",
                         "propagation.moving_halfspace_static_kernel",
                         "propagation.moving_halfspace_low_speed"}


def test_a_fixed_source_transfer_off_by_one_percent_fails_its_check(monkeypatch):
    original = railvib.propagation.fixed_source._transfer_on_fft_grid
    monkeypatch.setattr(railvib.propagation.fixed_source, "_transfer_on_fft_grid",
                        lambda *args: 1.01 * original(*args))
    result = CHECKS["propagation.fixed_source_impulse"]()
    assert not result.passed, "a 1 % error must exceed the 1e-6 tolerance"


@pytest.mark.parametrize("key", ["propagation.moving_load_winkler_beam",
                                 "propagation.moving_halfspace_static_kernel"])
def test_a_moving_source_off_by_one_percent_fails_its_check(monkeypatch, key):
    original = railvib.propagation.moving_source._to_time
    monkeypatch.setattr(railvib.propagation.moving_source, "_to_time",
                        lambda *args: 1.01 * original(*args))
    result = CHECKS[key]()
    assert not result.passed
