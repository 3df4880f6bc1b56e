"""The soil checks of the validation report pass, and a deliberately broken kernel fails them."""

from __future__ import annotations

import railvib.validation.checks  # noqa: F401  (registers the checks)
from railvib.validation import CHECKS

KEYS = [key for key in CHECKS if key.startswith("soil.")]


def test_every_soil_module_check_is_registered():
    assert {"soil.rayleigh_speed", "soil.halfspace_flexibility", "soil.boussinesq",
            "soil.lamb_harmonic", "soil.lamb_step", "soil.far_field",
            "soil.dispersion_soft_layer", "soil.dispersion_low_velocity_layer",
            "soil.layer_resonance"} <= set(KEYS)


def test_a_green_function_off_by_one_percent_fails_its_checks(monkeypatch):
    from railvib.soil import green

    original = green.evaluate
    monkeypatch.setattr(green, "evaluate", lambda *args: 1.01 * original(*args))
    for key in ("soil.halfspace_flexibility", "soil.layer_resonance"):
        assert not CHECKS[key]().passed, key


def test_a_point_mobility_off_by_a_tenth_of_a_percent_fails_lambs_problem(monkeypatch):
    from railvib.soil import point_load

    original = point_load._displacement
    monkeypatch.setattr(point_load, "_displacement",
                        lambda *args: 1.001 * original(*args))
    for key in ("soil.lamb_harmonic", "soil.far_field"):
        assert not CHECKS[key]().passed, key
