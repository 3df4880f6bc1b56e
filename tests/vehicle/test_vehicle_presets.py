"""Public API of the vehicle presets: names, overrides, errors, tables; the compile cache."""

from __future__ import annotations

import dataclasses
import sys

import numpy as np
import pytest
from vehicle_layouts import quarter_vehicle_layout

import railvib.vehicle.equations
from railvib.errors import InputError
from railvib.vehicle import Vehicle, preset, preset_description, preset_names
from railvib.vehicle.compile import cache_directory, compiled_module, layout_key, write_atomic
from railvib.vehicle.reading import layout_from_dict


def test_preset_names_and_descriptions():
    assert preset_names() == ["coach", "metro", "single_wheel", "t2000"]
    for name in preset_names():
        text = preset_description(name)
        assert text and "\n" not in text


def test_unknown_preset_lists_the_presets():
    with pytest.raises(InputError, match=r"vehicle = 'tgv'.*one of: coach, metro, single_wheel"):
        preset("tgv")


def test_every_parameter_has_a_source_or_an_estimate(t2000, coach):
    for vehicle in (t2000, coach, preset("metro"), preset("single_wheel")):
        for row in vehicle.parameter_table():
            assert row["source"] and row["unit"] and row["description"]


def test_t2000_published_facts(t2000):
    # 22.8 m long (the drawing length of the three bodies), 6 axles, about 34 t empty.
    p = t2000.parameter_values
    np.testing.assert_allclose(2 * p["end_body_length"] + p["centre_body_length"], 22.8,
                               rtol=1e-14)
    assert t2000.compiled.n_wheel == 6
    assert 33.7e3 <= 2 * t2000.total_mass <= 35.7e3
    np.testing.assert_allclose(t2000.wheel_positions, [0, -1.8, -9.4, -11.2, -18.8, -20.6],
                               rtol=0, atol=1e-12)
    assert t2000.unsprung_mass.tolist() == [700.0, 500.0, 700.0, 700.0, 500.0, 700.0]
    np.testing.assert_allclose(t2000.wheel_radius, 0.34, rtol=0)


def test_override_changes_one_parameter_without_recompiling(coach):
    module = compiled_module(coach.layout)
    bigger = preset("coach", wheel_radius=0.45, car_body_mass=40000.0)
    assert bigger.compiled.mass_matrix_and_force is module.mass_matrix_and_force
    np.testing.assert_allclose(bigger.wheel_radius, 0.45, rtol=0)
    ratio = bigger.static_wheel_loads().sum() / coach.static_wheel_loads().sum()
    p = coach.parameter_values
    expected = (40000.0 + 2 * p["bogie_mass"] + 4 * p["wheelset_mass"]) / (
        p["car_body_mass"] + 2 * p["bogie_mass"] + 4 * p["wheelset_mass"])
    np.testing.assert_allclose(ratio, expected, rtol=1e-12)


def test_bad_overrides_and_loading_are_input_errors():
    with pytest.raises(InputError, match="a parameter name, one of: bogie_height"):
        preset("coach", wheel_diameter=0.9)
    with pytest.raises(InputError, match=r"car_body_mass = -1 \[kg\]: must be > 0"):
        preset("coach", car_body_mass=-1.0)
    with pytest.raises(InputError, match=r"primary_stiffness = 0 \[N/m\]: must be > 0"):
        preset("coach", primary_stiffness=0.0)
    with pytest.raises(InputError, match=r"radius = 0 \[m\]: must be > 0"):
        preset("coach", wheel_radius=0.0)
    with pytest.raises(InputError, match="one of: empty, crush, normal"):
        preset("coach", loading="full")


def test_from_file_reads_a_toml_layout(tmp_path):
    from railvib.vehicle.library import _FOLDER

    path = tmp_path / "my_wheel.toml"
    path.write_text((_FOLDER / "single_wheel.toml").read_text())
    vehicle = Vehicle.from_file(path, static_load=30000.0)
    np.testing.assert_allclose(vehicle.static_wheel_loads(), [30000.0 + 650.0 * 9.81],
                               rtol=1e-14)


def test_describe_and_drawing(t2000, tmp_path):
    text = t2000.describe()
    for word in ("front_body", "pitch_front_body", "secondary_centre_front", "wheel_6",
                 "half vehicle"):
        assert word in text
    import matplotlib

    from railvib.report.vehicle_drawing import draw_side_view

    matplotlib.use("Agg")
    ax = draw_side_view(t2000)
    ax.figure.savefig(tmp_path / "t2000.png")
    assert (tmp_path / "t2000.png").stat().st_size > 0


def test_cache_is_written_once_and_read_without_symbolic_work(tmp_path, monkeypatch):
    monkeypatch.setenv("RAILVIB_CACHE", str(tmp_path))
    layout = dataclasses.replace(quarter_vehicle_layout(), name="quarter_cache_check",
                                 description="cache check")
    layout = dataclasses.replace(layout, loads=())
    key = layout_key(layout)
    name = f"railvib_vehicle_{key}"
    sys.modules.pop(name, None)
    first = compiled_module(layout)
    path = cache_directory() / f"{name}.py"
    assert path.parent == tmp_path / "vehicle" and path.is_file()
    assert f'LAYOUT_KEY = "{key}"' in path.read_text()
    # A second process (simulated: module forgotten) must not derive anything.
    sys.modules.pop(name)

    def no_symbolic_work(layout):
        raise AssertionError("derive() called although the layout is cached")

    monkeypatch.setattr(railvib.vehicle.equations, "derive", no_symbolic_work)
    second = compiled_module(layout)
    assert second is not first and second.N_COORDINATE == 2
    # Two writers of the same key: the file stays whole and no temporary file is left.
    text = path.read_text()
    write_atomic(path, text)
    write_atomic(path, text)
    assert path.read_text() == text
    assert [p.name for p in path.parent.glob(".tmp-*")] == []


def test_cache_key_ignores_parameter_values_but_not_structure():
    base = quarter_vehicle_layout()
    assert layout_key(quarter_vehicle_layout(m_s=9999.0)) == layout_key(base)
    other = dataclasses.replace(base, force_elements=(
        dataclasses.replace(base.force_elements[0], direction="line"),))
    assert layout_key(other) != layout_key(base)


def _quarter_dict():
    from vehicle_layouts import parameters

    return {
        "name": "bad", "description": "bad layouts",
        "parameters": parameters(m_s=1000.0, k_s=1e5, radius=0.3),
        "coordinates": [{"name": "z_s"}],
        "bodies": [{"name": "sprung", "mass": "m_s", "pitch_inertia": 0.0,
                    "chain": [["translate_z", "z_s"]]}],
        "force_elements": [],
        "wheels": [{"name": "w", "body": "sprung", "point": [0, 0], "radius": "radius"}],
    }


@pytest.mark.parametrize(("change", "message"), [
    (lambda d: d["bodies"][0].update(colour="red"), "bodies.colour = 'red'.*is not a field"),
    (lambda d: d["bodies"][0].update(chain=[["twist_x", "z_s"]]), r"chain\[0\].*kind one of"),
    (lambda d: d["coordinates"].append({"name": "unused"}), "unused.*not used in any body chain"),
    (lambda d: d["bodies"][0].update(mass="m_s * gravity"), "built from the names"),
    (lambda d: d["bodies"][0].update(mass="__import__('os')"), "numbers, parameter names"),
    (lambda d: d["wheels"][0].update(body="bogie"), "wheels.w.body = 'bogie'.*one of: ground"),
    (lambda d: d["parameters"]["m_s"].update(source="a book"), "either a source or an estimate"),
])
def test_bad_layouts_are_input_errors(change, message):
    data = _quarter_dict()
    change(data)
    with pytest.raises(InputError, match=message):
        Vehicle(layout_from_dict(data))


def test_wheels_must_be_listed_front_to_rear():
    data = _quarter_dict()
    data["bodies"][0]["chain"].insert(0, ["translate_y", 1.0])
    data["wheels"].append({"name": "front", "body": "sprung", "point": [2.0, 0],
                           "radius": "radius"})
    with pytest.raises(InputError, match="listed from the front"):
        Vehicle(layout_from_dict(data))


def test_an_unsupported_body_is_an_input_error():
    # A second, free body with no spring: the static equations are singular.
    data = _quarter_dict()
    data["coordinates"].append({"name": "z_free"})
    data["bodies"].append({"name": "free", "mass": "m_s", "pitch_inertia": 0.0,
                           "chain": [["translate_z", "z_free"]]})
    with pytest.raises(InputError, match="must be supported"):
        Vehicle(layout_from_dict(data)).static_wheel_loads()


def test_wheels_are_named_by_axle_and_the_bogie_that_carries_them():
    from railvib.vehicle.layout import wheel_labels
    from railvib.vehicle.library import preset_layout

    assert wheel_labels(preset_layout("t2000")) == [
        "axle 1 (front bogie)", "axle 2 (front bogie)", "axle 3 (centre bogie)",
        "axle 4 (centre bogie)", "axle 5 (rear bogie)", "axle 6 (rear bogie)"]
    assert wheel_labels(preset_layout("coach"))[1:3] == ["axle 2 (front bogie)",
                                                         "axle 3 (rear bogie)"]
    assert wheel_labels(preset_layout("single_wheel")) == ["axle 1"]   # hung from a load only
