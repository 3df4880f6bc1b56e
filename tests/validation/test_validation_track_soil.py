"""The track/soil checks of the validation report pass, and a deliberately broken kernel fails
them."""

from __future__ import annotations

import railvib.validation.checks  # noqa: F401  (registers the checks)
from railvib.validation import CHECKS

KEYS = [key for key in CHECKS if key.startswith("track_soil.")]


def test_every_track_soil_check_is_registered():
    assert {"track_soil.rigid_base_receptance", "track_soil.soil_only_limit",
            "track_soil.convergence_ky", "track_soil.convergence_mesh"} <= set(KEYS)


def test_pads_one_percent_too_stiff_fail_the_rigid_base_check(monkeypatch):
    from railvib.track_soil import track_model

    original = track_model.track_parameters

    def stiffer_pads(track):
        values = original(track)
        return {**values, "pad_stiffness": 1.01 * values["pad_stiffness"]}

    monkeypatch.setattr(track_model, "track_parameters", stiffer_pads)
    assert not CHECKS["track_soil.rigid_base_receptance"]().passed
