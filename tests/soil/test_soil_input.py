"""Bad input to the soil module: one clear InputError naming the field (and the layer)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from railvib.errors import InputError
from railvib.soil import (
    Layer,
    SoilProfile,
    green_wavenumber,
    point_mobility,
    rayleigh_dispersion,
)

GOOD = dict(thickness=2.0, shear_wave_velocity=150.0, compression_wave_velocity=300.0,
            density=1800.0)


@pytest.mark.parametrize(("field", "value", "allowed"), [
    ("thickness", 0.0, "> 0"),
    ("thickness", float("nan"), "> 0"),
    ("shear_wave_velocity", -1.0, "> 0"),
    ("compression_wave_velocity", 0.0, "> 0"),
    ("density", -5.0, "> 0"),
    ("shear_damping_ratio", -0.01, "in [0, 1)"),
    ("shear_damping_ratio", 1.0, "in [0, 1)"),
    ("compression_damping_ratio", 1.5, "in [0, 1)"),
])
def test_layer_rejects_bad_values_naming_the_field(field, value, allowed):
    with pytest.raises(InputError) as info:
        Layer(**{**GOOD, field: value})
    assert info.value.field == field
    assert allowed in str(info.value)


@pytest.mark.parametrize("ratio", [math.sqrt(4.0 / 3.0), 1.0, 0.5])
def test_poisson_ratio_outside_minus_one_to_half_is_rejected(ratio):
    # (C_p/C_s)^2 <= 4/3 means Poisson's ratio <= -1
    with pytest.raises(InputError) as info:
        Layer(**{**GOOD, "compression_wave_velocity": ratio * 150.0})
    assert info.value.field == "compression_wave_velocity"
    assert "Poisson" in str(info.value)


def test_poisson_ratio_just_inside_the_range_is_accepted():
    layer = Layer(**{**GOOD, "compression_wave_velocity": 150.0 * math.sqrt(4 / 3) * 1.001})
    assert -1.0 < layer.poisson_ratio < -0.98


def test_non_numbers_are_rejected():
    with pytest.raises(InputError) as info:
        Layer(**{**GOOD, "density": "heavy"})
    assert info.value.field == "density"


def test_compression_damping_defaults_to_shear_damping():
    assert Layer(**GOOD, shear_damping_ratio=0.04).compression_damping_ratio == 0.04


def test_from_values_prefixes_the_layer_index():
    with pytest.raises(InputError) as info:
        SoilProfile.from_values([GOOD, {**GOOD, "density": -5.0}])
    assert info.value.field == "layers[1].density"
    assert str(info.value) == "layers[1].density = -5 [kg/m^3]: must be > 0 and finite"


def test_from_values_unknown_and_missing_keys():
    with pytest.raises(InputError, match=r"layers\[0\]\.colour"):
        SoilProfile.from_values([{**GOOD, "colour": "brown"}])
    with pytest.raises(InputError, match=r"layers\[0\]\.density"):
        SoilProfile.from_values([{k: v for k, v in GOOD.items() if k != "density"}])


def test_from_values_halfspace_needs_no_thickness():
    values = [GOOD, {k: v for k, v in GOOD.items() if k != "thickness"}]
    assert SoilProfile.from_values(values).layers[1].thickness == math.inf


def test_only_the_halfspace_may_be_unbounded():
    with pytest.raises(InputError) as info:
        SoilProfile((Layer(**{**GOOD, "thickness": math.inf}), Layer(**GOOD)))
    assert info.value.field == "layers[0].thickness"


def test_profile_needs_layers():
    with pytest.raises(InputError, match="layers"):
        SoilProfile(())
    with pytest.raises(InputError, match=r"layers\[0\]"):
        SoilProfile(("not a layer",))


SOIL = SoilProfile.homogeneous(150.0, 300.0, 1800.0, 0.02)


def test_distance_zero_at_the_source_depth_is_the_static_singularity():
    with pytest.raises(InputError) as info:
        point_mobility(SOIL, [10.0], [0.0, 5.0])
    assert info.value.field == "distance"
    assert "static singularity" in str(info.value)


def test_distance_zero_below_the_source_is_allowed():
    y = point_mobility(SOIL, [10.0], [0.0], receiver_depth=2.0)
    assert np.all(np.isfinite(y)) and abs(y[0, 0]) > 0


@pytest.mark.parametrize("call", [
    lambda: point_mobility(SOIL, [-1.0, 10.0], [5.0]),
    lambda: green_wavenumber(SOIL, 1.0, -3.0),
    lambda: rayleigh_dispersion(SOIL, [-2.0]),
])
def test_negative_frequencies_are_rejected(call):
    with pytest.raises(InputError) as info:
        call()
    assert info.value.field == "frequency"
    assert info.value.unit == "Hz"


@pytest.mark.parametrize(("kwargs", "field"), [
    (dict(distance=[-1.0]), "distance"),
    (dict(source_depth=-0.5), "source_depth"),
    (dict(receiver_depth=float("inf")), "receiver_depth"),
    (dict(component="zq"), "component"),
    (dict(accuracy=0.0), "accuracy"),
])
def test_point_mobility_bad_arguments(kwargs, field):
    args = dict(distance=[5.0]) | kwargs
    distance = args.pop("distance")
    with pytest.raises(InputError) as info:
        point_mobility(SOIL, [10.0], distance, **args)
    assert info.value.field == field


def test_green_rejects_the_static_rigid_body_point_and_negative_wavenumbers():
    with pytest.raises(InputError, match="radial_wavenumber"):
        green_wavenumber(SOIL, 0.0, 0.0)
    with pytest.raises(InputError, match="radial_wavenumber"):
        green_wavenumber(SOIL, -1.0, 5.0)


def test_rayleigh_dispersion_needs_a_positive_mode_count():
    with pytest.raises(InputError, match="n_modes"):
        rayleigh_dispersion(SOIL, [10.0], n_modes=0)


def test_mobility_plot_has_one_line_per_distance(tmp_path):
    from railvib.report.point_mobility import plot_point_mobility

    f = np.linspace(0.0, 50.0, 11)
    r = [2.0, 8.0]
    fig = plot_point_mobility(f, r, point_mobility(SOIL, f, r), title="test")
    ax = fig.axes[0]
    assert len(ax.get_lines()) == 2
    assert "m/s/N" in ax.get_ylabel()
    fig.savefig(tmp_path / "mobility.png")
    assert (tmp_path / "mobility.png").stat().st_size > 0
