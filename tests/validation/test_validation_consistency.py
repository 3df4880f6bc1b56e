"""A lumped receptance that differs from the one the fit used fails the consistency check."""

from __future__ import annotations

import pytest

import railvib.validation.checks  # noqa: F401  (registers the checks)
from railvib.validation import CHECKS


@pytest.mark.slow
def test_a_lumped_receptance_off_by_one_percent_fails_the_fit_check(monkeypatch):
    import railvib.track

    original = railvib.track.lumped_receptance
    monkeypatch.setattr(railvib.track, "lumped_receptance",
                        lambda *args, **kwargs: 1.01 * original(*args, **kwargs))
    assert not CHECKS["consistency.foundation_fit"]().passed
