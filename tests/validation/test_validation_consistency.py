"""The consistency checks of the validation report pass, and a lumped receptance that differs
from the one the fit used fails them."""

from __future__ import annotations

import pytest

import railvib.validation.checks  # noqa: F401  (registers the checks)
from railvib.validation import CHECKS

KEYS = [key for key in CHECKS if key.startswith("consistency.")]


def failures(result) -> str:
    """The failing comparisons of `result`, one per line, for the assertion message."""
    lines = [f"{c.quantity}: reference {c.reference:.6g}, computed {c.computed:.6g}, "
             f"error {c.error:.3g} > tolerance {c.tolerance:g}"
             for c in result.comparisons if not c.passed]
    return "\n".join(lines) or f"no comparisons: {result.note}"


@pytest.mark.slow
@pytest.mark.parametrize("key", KEYS)
def test_consistency_check_passes(key):
    result = CHECKS[key]()
    assert result.key == key and result.module == "consistency"
    assert result.plots and result.reference and result.note
    assert result.passed, failures(result)


@pytest.mark.slow
def test_a_lumped_receptance_off_by_one_percent_fails_the_fit_check(monkeypatch):
    import railvib.track

    original = railvib.track.lumped_receptance
    monkeypatch.setattr(railvib.track, "lumped_receptance",
                        lambda *args, **kwargs: 1.01 * original(*args, **kwargs))
    assert not CHECKS["consistency.foundation_fit"]().passed
