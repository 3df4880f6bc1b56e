"""Rayleigh wave velocity and layered dispersion curves against independent solutions."""

from __future__ import annotations

import numpy as np
import pytest

from railvib.soil import (
    Layer,
    SoilProfile,
    green_wavenumber,
    halfspace_rayleigh_velocity,
    rayleigh_dispersion,
)
from railvib.validation.checks.references_soil import disba_phase_velocities, rayleigh_ratio

POISSON = [-0.8, -0.3, 0.0, 0.25, 1 / 3, 0.45, 0.49]


def _cp(cs, poisson):
    return cs * np.sqrt(2 * (1 - poisson) / (1 - 2 * poisson))


@pytest.mark.parametrize("poisson", POISSON)
def test_rayleigh_velocity_against_poissons_ratio(poisson):
    cs = 180.0
    expected = rayleigh_ratio(poisson) * cs
    # both are root-finding results to ~1e-15; 1e-12 covers the cubic's conditioning
    assert halfspace_rayleigh_velocity(cs, _cp(cs, poisson)) == pytest.approx(
        expected, rel=1e-12, abs=0)
    soil = SoilProfile.homogeneous(cs, _cp(cs, poisson), 1900.0)
    c = rayleigh_dispersion(soil, [3.0, 40.0])
    # the halfspace is not dispersive; bisection stops at ~1e-13 of the velocity grid step
    np.testing.assert_allclose(c[0], expected, rtol=1e-10, atol=0)


def test_the_green_function_has_its_pole_at_the_rayleigh_wavenumber():
    cs, poisson, f = 150.0, 0.3, 20.0
    k_r = 2 * np.pi * f / (rayleigh_ratio(poisson) * cs)
    soil = SoilProfile.homogeneous(cs, _cp(cs, poisson), 1800.0)
    eps = 1e-7 * k_r
    g = green_wavenumber(soil, k_r + np.array([-eps, eps]), f).zz
    far = green_wavenumber(soil, 0.9 * k_r, f).zz
    # a simple pole: G ~ c/(k - k_R) flips sign and is ~1e6 larger 1e-7 away than 0.1 away
    assert np.sign(g[0].real) == -np.sign(g[1].real)
    assert np.all(np.abs(g) > 1e5 * abs(far))


SOFT_OVER_STIFF = (Layer(4.0, 150.0, 320.0, 1800.0), Layer(np.inf, 400.0, 800.0, 2000.0))
LOW_VELOCITY_LAYER = (Layer(2.5, 260.0, 520.0, 1900.0), Layer(3.0, 120.0, 300.0, 1750.0),
                      Layer(np.inf, 450.0, 900.0, 2050.0))


@pytest.mark.parametrize(("layers", "n_modes"), [(SOFT_OVER_STIFF, 3),
                                                 (LOW_VELOCITY_LAYER, 2)])
def test_layered_dispersion_matches_disba_dunkin(layers, n_modes):
    frequency = np.array([2.0, 6.0, 12.0, 25.0, 40.0, 70.0, 100.0])
    ours = rayleigh_dispersion(SoilProfile(layers), frequency, n_modes=n_modes)
    # disba's root search with dc = 1e-5 km/s returns mode 1 twice at 40 Hz for
    # SOFT_OVER_STIFF, the reference's dc = 1e-4 does not
    ref = disba_phase_velocities(layers, frequency, n_modes)
    # the same modes exist (cut-offs agree) ...
    np.testing.assert_array_equal(np.isnan(ours), np.isnan(ref))
    # ... at the same velocities: disba refines its roots to ~1e-7 km/s = 1e-4 m/s
    np.testing.assert_allclose(ours, ref, rtol=2e-6, atol=0)


def test_fundamental_mode_tends_to_the_rayleigh_velocity_of_the_top_layer():
    top = SOFT_OVER_STIFF[0]
    c = rayleigh_dispersion(SoilProfile(SOFT_OVER_STIFF), [400.0])[0, 0]
    # wavelength/h ~ 0.1: the halfspace is felt through exp(-2 pi h/lambda) ~ 1e-20
    expected = halfspace_rayleigh_velocity(top.shear_wave_velocity,
                                           top.compression_wave_velocity)
    assert c == pytest.approx(expected, rel=1e-9, abs=0)


def test_splitting_a_layer_leaves_the_dispersion_unchanged():
    split = (Layer(1.3, 150.0, 320.0, 1800.0), Layer(2.7, 150.0, 320.0, 1800.0),
             SOFT_OVER_STIFF[1])
    frequency = np.array([5.0, 20.0, 60.0])
    a = rayleigh_dispersion(SoilProfile(SOFT_OVER_STIFF), frequency, n_modes=3)
    b = rayleigh_dispersion(SoilProfile(split), frequency, n_modes=3)
    # roots of the same function to bisection precision
    np.testing.assert_allclose(a, b, rtol=1e-11, atol=0)


def test_bessel_functions_of_complex_argument_match_scipy():
    import scipy.special as sp

    from railvib.soil.bessel import bessel_j01, bessel_j01_real

    z = (np.linspace(0.0, 400.0, 2001)[:, None] + 1j * np.array([0.0, 0.5, 2.0])).ravel()
    values = np.array([bessel_j01(v) for v in z])
    scale = np.exp(np.abs(z.imag)) / np.sqrt(np.maximum(np.abs(z), 1.0))
    # series below |z| = 12 (cancellation ~1e-12 of e^{|Im z|}), Hankel's expansion above
    for order in (0, 1):
        assert np.all(np.abs(values[:, order] - sp.jv(order, z)) <= 1e-11 * scale)
    x = np.linspace(0.0, 400.0, 4001)
    real = np.array([bessel_j01_real(v) for v in x])
    # the same expansions in real arithmetic
    assert np.all(np.abs(real[:, 0] - sp.j0(x)) <= 1e-11 / np.sqrt(np.maximum(x, 1.0)))
    assert np.all(np.abs(real[:, 1] - sp.j1(x)) <= 1e-11 / np.sqrt(np.maximum(x, 1.0)))


def test_a_higher_mode_is_found_just_above_its_cut_off():
    """A mode is born at the shear velocity of the halfspace: 0.01 Hz above its cut-off it is
    2.5 mm/s below it, past the last sample of a uniform velocity grid (3.7e-4 of the range
    short of it), so the grid closes in on that velocity geometrically."""
    layers = (Layer(5.0, 150.0, 300.0, 1800.0), Layer(np.inf, 300.0, 600.0, 2000.0))
    ours = rayleigh_dispersion(SoilProfile(layers), [22.16], n_modes=3)[2, 0]
    # disba at this one frequency, with a root-search step (1e-6 km/s) below that 2.5 mm/s;
    # over several frequencies its mode tracking returns the mode below instead
    ref = disba_phase_velocities(layers, np.array([22.16]), 3, dc=1e-6)[2, 0]
    assert 299.99 < ours < 300.0
    # disba refines its roots to ~1e-7 km/s = 1e-4 m/s: 2e-6 relative
    assert ours == pytest.approx(ref, rel=2e-6, abs=0)
