"""Track cross-sections: presets, validation with one-line errors, smeared values."""

from __future__ import annotations

import dataclasses

import pytest

from railvib.errors import InputError
from railvib.scenario import preset_names, preset_values
from railvib.track_soil import TRACK_TYPES, track_from_values


def _ballasted(**overrides):
    values = preset_values("track", "ballasted_tram_54e1")
    values.update(overrides)
    return track_from_values(values)


@pytest.mark.parametrize("name", preset_names("track"))
def test_every_track_preset_builds(name):
    track = track_from_values(preset_values("track", name))
    kind = preset_values("track", name)["type"]
    assert type(track) is TRACK_TYPES[kind]
    assert track.footprint_width > track.gauge


def test_field_names_are_those_of_the_scenario_schema():
    import typing

    from railvib.scenario.track import TrackSection

    ignored = {"preset", "description", "type", "foundation"}
    sections = typing.get_args(typing.get_args(TrackSection)[0])
    assert {s.model_fields["type"].annotation.__args__[0] for s in sections} == set(TRACK_TYPES)
    for section in sections:
        cls = TRACK_TYPES[section.model_fields["type"].annotation.__args__[0]]
        schema = set(section.model_fields) - ignored
        assert schema == {f.name for f in dataclasses.fields(cls)}


def test_smeared_values_divide_by_the_spacing():
    track = _ballasted()
    d = track.sleeper_spacing
    assert track.pad_stiffness_per_length == pytest.approx(track.pad_stiffness / d, rel=1e-15)
    assert track.ballast_damping_per_length == pytest.approx(track.ballast_damping / d, rel=1e-15)
    assert track.sleeper_mass_per_length == pytest.approx(track.sleeper_mass / d, rel=1e-15)
    slab = track_from_values(preset_values("track", "embedded_tram_grooved"))
    assert slab.pad_stiffness_per_length == pytest.approx(
        slab.pad_stiffness / slab.fastening_spacing, rel=1e-15)
    assert slab.slab_inertia_per_length == pytest.approx(
        slab.slab_mass_per_length * slab.slab_width**2 / 12, rel=1e-15)


@pytest.mark.parametrize(("field", "value", "message"), [
    ("pad_stiffness", -1.0, "pad_stiffness = -1 [N/m]: must be > 0"),
    ("rail_loss_factor", 1.5, "rail_loss_factor = 1.5: must be in [0, 1)"),
    ("sleeper_length", 1.0, "sleeper_length = 1 [m]: must be > gauge = 1.435 m"),
    ("sleeper_width", 0.9, "sleeper_width = 0.9 [m]: must be < sleeper_spacing = 0.75 m"),
    ("ballast_mass", "heavy", "ballast_mass = 'heavy' [kg]: must be a real number"),
])
def test_bad_values_give_one_line_errors(field, value, message):
    with pytest.raises(InputError) as error:
        _ballasted(**{field: value})
    assert str(error.value).startswith(f"track.{message}")
    assert "\n" not in str(error.value)


def test_scenario_keys_that_are_not_physics_are_ignored_and_unknown_keys_rejected():
    track = _ballasted(preset="ballasted_tram_54e1", description="x", foundation=None)
    assert track == _ballasted()
    with pytest.raises(InputError, match=r"track\.sleeper_colour"):
        _ballasted(sleeper_colour="grey")
    values = preset_values("track", "ballasted_tram_54e1")
    del values["pad_stiffness"]
    with pytest.raises(InputError, match=r"track\.pad_stiffness.*is required"):
        track_from_values(values)


def test_sections_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        _ballasted().pad_stiffness = 1.0
