"""The maximum service speed of the vehicle presets: labelled values, and a scenario speed above
it warned about (m/s and km/h), far above it refused."""

from __future__ import annotations

import copy
import dataclasses
import tomllib

import pytest

from _shared import DEFAULT_DATA
from railvib.errors import InputError
from railvib.scenario import scenario_from_dict
from railvib.vehicle import preset_names
from railvib.vehicle.library import _FOLDER, preset_layout
from railvib.vehicle.reading import layout_from_dict
from railvib.vehicle.service_speed import SPEED_ERROR_FACTOR, check_speed, maximum_speed

T2000_MAXIMUM = 70.0 / 3.6
"""The T2000's maximum service speed [m/s]: 70 km/h (FACTS.md, Wikipedia EN/FR)."""


def test_every_preset_has_a_maximum_speed_with_its_source_or_an_estimate_label():
    for name in preset_names():
        speed = preset_layout(name).maximum_speed
        assert speed is not None, name
        assert speed.unit in ("km/h", "m/s") and speed.value > 0, name
        assert bool(speed.source) != bool(speed.estimate), name
    tram = preset_layout("t2000").maximum_speed
    assert (tram.value, tram.unit) == (70.0, "km/h") and "T2000" in tram.source
    assert maximum_speed(preset_layout("t2000")) == pytest.approx(T2000_MAXIMUM, rel=1e-12, abs=0)


def test_at_or_below_the_maximum_speed_nothing_is_said():
    tram = preset_layout("t2000")
    assert check_speed(8.333, tram) is None
    assert check_speed(T2000_MAXIMUM, tram) is None


def test_above_the_maximum_a_warning_gives_both_speeds_in_m_s_and_km_h():
    tram = preset_layout("t2000")
    warning = check_speed(25.0, tram)
    assert warning.startswith("speed 25 m/s (90 km/h) is above the maximum service speed of the "
                              "t2000 (70 km/h = 19.4 m/s)")
    # up to the error factor it stays a warning
    assert check_speed(SPEED_ERROR_FACTOR * T2000_MAXIMUM, tram) is not None


def test_far_above_the_maximum_the_speed_is_refused_in_one_line():
    tram = preset_layout("t2000")
    with pytest.raises(InputError) as error:
        check_speed(1.001 * SPEED_ERROR_FACTOR * T2000_MAXIMUM, tram)
    message = str(error.value)
    assert message.startswith("analysis.speed = 29.") and "[m/s]: must be <= 29.2 m/s (105 km/h)" \
        in message and "\n" not in message


def test_a_scenario_with_a_speed_in_km_h_by_mistake_fails_validation():
    data = copy.deepcopy(DEFAULT_DATA)
    data["analysis"]["speed"] = 50.0                      # meant as km/h: 180 km/h
    with pytest.raises(InputError, match=r"^analysis\.speed = 50 \[m/s\]: must be <= 29\.2 m/s"):
        scenario_from_dict(data)
    data["analysis"]["speed"] = 25.0                      # above 70 km/h, below 1.5 x: valid
    assert scenario_from_dict(data).analysis.speed == 25.0


def _t2000_data() -> dict:
    return tomllib.loads((_FOLDER / "t2000.toml").read_text())


def test_a_layout_without_a_maximum_speed_is_not_checked():
    data = _t2000_data()
    del data["maximum_speed"]
    layout = layout_from_dict(data)
    assert layout.maximum_speed is None and check_speed(140.0, layout) is None


@pytest.mark.parametrize(("change", "message"), [
    ({"unit": "mph"}, "vehicle.t2000.maximum_speed = 70 [mph]: must be > 0 in one of: m/s, km/h"),
    ({"value": -1.0}, "vehicle.t2000.maximum_speed = -1 [km/h]: must be > 0"),
    ({"estimate": "a guess"}, "vehicle.t2000.maximum_speed = 70: is missing either a source or "
                              "an estimate label"),
])
def test_a_bad_maximum_speed_in_a_layout_is_an_input_error(change, message):
    data = _t2000_data()
    data["maximum_speed"].update(change)
    with pytest.raises(InputError) as error:
        layout_from_dict(data)
    assert str(error.value).startswith(message)


def test_the_maximum_speed_does_not_change_the_compiled_structure():
    layout = preset_layout("t2000")
    assert dataclasses.replace(layout, maximum_speed=None).structure_key() == layout.structure_key()


def test_the_library_shows_the_maximum_speed_with_its_source(t2000):
    assert "maximum service speed 70 km/h (19.4 m/s); source: Wikipedia" in t2000.describe()
