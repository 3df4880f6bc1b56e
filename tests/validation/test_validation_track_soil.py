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


def test_the_track_section_checks_are_registered():
    assert {"track_soil.floating_slab_transmissibility", "track_soil.slab_on_winkler",
            "track_soil.one_rail_superposition"} <= set(KEYS)


def test_a_resilient_layer_one_percent_too_stiff_fails_the_transmissibility_check(monkeypatch):
    from railvib.track_soil import track_model

    original = track_model.track_parameters

    def stiffer_layer(track):
        values = original(track)
        if "resilient_stiffness" in values:
            values = {**values, "resilient_stiffness": 1.01 * values["resilient_stiffness"]}
        return values

    monkeypatch.setattr(track_model, "track_parameters", stiffer_layer)
    assert not CHECKS["track_soil.floating_slab_transmissibility"]().passed


def test_slab_pads_one_percent_too_stiff_fail_the_winkler_check(monkeypatch):
    from railvib.track_soil import track_model

    original = track_model.track_response

    def stiffer_pads(track, *args, **kwargs):
        import dataclasses

        return original(dataclasses.replace(track, pad_stiffness=1.01 * track.pad_stiffness),
                        *args, **kwargs)

    monkeypatch.setattr("railvib.validation.checks.track_soil_sections.track_response",
                        stiffer_pads)
    assert not CHECKS["track_soil.slab_on_winkler"]().passed


def test_rocking_tractions_of_the_wrong_sign_fail_the_one_rail_check(monkeypatch):
    from railvib.track_soil import coupled

    original = coupled.track_response

    def flipped(*args, **kwargs):
        response = original(*args, **kwargs)
        return response._replace(base_rocking=-response.base_rocking)

    monkeypatch.setattr(coupled, "track_response", flipped)
    assert not CHECKS["track_soil.one_rail_superposition"]().passed
