"""Space-domain point mobilities against Boussinesq/Cerruti, Lamb's problem (two independent
routes), the far-field Rayleigh wave, and exact invariances."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from railvib.soil import Layer, SoilProfile, halfspace_rayleigh_velocity, point_mobility
from railvib.validation.checks.references_soil import (
    PEKERIS_RAYLEIGH2,
    lamb_harmonic_displacement,
    pekeris_step,
    rayleigh_far_field,
)

CS, RHO = 100.0, 2000.0
MU = RHO * CS**2
S3 = np.sqrt(3.0)
POISSON_QUARTER = SoilProfile.homogeneous(CS, CS * S3, RHO)  # nu = 1/4: Cp = sqrt(3) Cs
QUARTER = dict(shear_velocity=CS, poisson=0.25, shear_modulus=MU)


def _displacement(soil, frequency, distance, **kw):
    f = np.atleast_1d(frequency)
    return point_mobility(soil, f, distance, **kw) / (2j * np.pi * f)


# --- static limit ------------------------------------------------------------------------------

@pytest.mark.parametrize("poisson", [0.25, 0.4])
def test_boussinesq_and_cerruti_static_limits(poisson):
    cp = CS * np.sqrt(2 * (1 - poisson) / (1 - 2 * poisson))
    soil = SoilProfile.homogeneous(CS, cp, RHO)
    r = np.array([0.5, 3.0, 10.0])
    f = 1e-4  # omega r / Cs <= 6e-5: dynamic correction of the real part ~ (omega r/C)^2
    expected = {
        "zz": (1 - poisson) / (2 * np.pi * MU * r),        # Boussinesq
        "xz": -(1 - 2 * poisson) / (4 * np.pi * MU * r),   # radial, towards the load
        "zx": (1 - 2 * poisson) / (4 * np.pi * MU * r),    # by reciprocity with "xz"
        "xx": 1 / (2 * np.pi * MU * r),                     # Cerruti, along the load
        "yy": (1 - poisson) / (2 * np.pi * MU * r),        # Cerruti, across the load
    }
    for component, value in expected.items():
        u = _displacement(soil, f, r, component=component)[:, 0]
        # the dynamic correction ~10 (omega r/C)^2 < 4e-8 (it scales as f^2: 3e-6 at 1e-3 Hz)
        np.testing.assert_allclose(u.real, value, rtol=1e-7, atol=0, err_msg=component)


def test_deep_load_tends_to_kelvin_near_the_source():
    # Kelvin: u_i = [(3 - 4 nu) delta_ij + x_i x_j / r^2] / (16 pi mu (1 - nu) r) in a full
    # space; the free surface 2c = 100 m away adds a smooth term, u r = K + C r + O(r^2), so
    # the Richardson extrapolation 2 (u r)(0.1) - (u r)(0.2) removes it
    nu, depth = 0.25, 50.0
    r = np.array([0.1, 0.2])
    for component, numerator in (("zz", 3 - 4 * nu), ("xx", 4 - 4 * nu), ("yy", 3 - 4 * nu)):
        u = _displacement(POISSON_QUARTER, 1e-4, r, component=component, source_depth=depth,
                          receiver_depth=depth)[:, 0].real
        extrapolated = 2 * u[0] * r[0] - u[1] * r[1]
        expected = numerator / (16 * np.pi * MU * (1 - nu))
        # O((r/2c)^2) = 4e-6 left by the extrapolation, 1e-9 from the dynamics at 1e-4 Hz
        assert extrapolated == pytest.approx(expected, rel=2e-5, abs=0), component


# --- Lamb's problem, harmonic vertical load: route 1, contour integral of the closed form ------

@pytest.mark.parametrize("poisson", [0.25, 0.4])
def test_lamb_harmonic_against_the_contour_integral(poisson):
    cp = CS * np.sqrt(2 * (1 - poisson) / (1 - 2 * poisson))
    soil = SoilProfile.homogeneous(CS, cp, RHO)
    r = 5.0
    f = np.array([1.6, 9.5, 28.0])  # omega r / Cs = 0.5, 3, 8.8
    ours = _displacement(soil, f, [r])[0]
    ref = np.array([lamb_harmonic_displacement(2 * np.pi * fi, r, shear_velocity=CS,
                                               poisson=poisson, shear_modulus=MU)
                    for fi in f])
    # the documented default accuracy is ~1e-4 of the response; the reference is ~1e-8
    np.testing.assert_allclose(ours, ref, rtol=3e-4, atol=0)


# --- Lamb's problem: route 2, Fourier transform of the Pekeris step response (nu = 1/4) -------

A_PEK = 3 * S3 + 5


def _pekeris_harmonic(big_omega):
    """pi mu r w/P for a harmonic load: i Omega int w_step(tau) e^{-i Omega tau} dtau, with the
    1/sqrt singularity at the Rayleigh arrival integrated by quad's algebraic weight."""
    g = np.sqrt(PEKERIS_RAYLEIGH2)
    opts = dict(epsabs=1e-13, epsrel=1e-12, limit=400)

    def cquad(fun, a, b, **kw):
        return (quad(lambda t: fun(t).real, a, b, **opts, **kw)[0]
                + 1j * quad(lambda t: fun(t).imag, a, b, **opts, **kw)[0])

    early = cquad(lambda t: pekeris_step(np.array([t]))[0] * np.exp(-1j * big_omega * t),
                  1 / S3, 1.0)
    smooth = 6 / 16 * (np.exp(-1j * big_omega * g) - np.exp(-1j * big_omega)) / (
        -1j * big_omega)
    singular = -cquad(lambda t: np.sqrt(A_PEK / (g + t)) / 16 * np.exp(-1j * big_omega * t),
                      1.0, g, weight="alg", wvar=(0, -0.5))
    return 1j * big_omega * (early + smooth + singular) + 6 / 16 * np.exp(-1j * big_omega * g)


def test_pekeris_step_response_tends_to_boussinesq():
    # the closed form itself: continuous at tau = 1, zero at the P arrival, 3/8 at the end
    assert pekeris_step(np.array([1 - 1e-12]))[0] == pytest.approx(
        pekeris_step(np.array([1.0]))[0], rel=1e-9, abs=0)
    assert abs(pekeris_step(np.array([1 / S3 + 1e-13]))[0]) < 1e-5
    assert pekeris_step(np.array([5.0]))[0] == pytest.approx(3 / 8 * 1, rel=1e-15)


@pytest.mark.parametrize(("accuracy", "rtol"), [(1.0, 3e-4), (4.0, 2e-5)])
def test_lamb_harmonic_against_the_pekeris_step_response(accuracy, rtol):
    r = 5.0
    f = np.array([0.5, 2.0, 10.0, 30.0, 60.0])
    ours = _displacement(POISSON_QUARTER, f, [r], accuracy=accuracy)[0] * np.pi * MU * r
    ref = np.array([_pekeris_harmonic(2 * np.pi * fi * r / CS) for fi in f])
    # default accuracy ~1e-4 (measured 1.2e-4); accuracy=4 converges (measured 3.6e-6)
    np.testing.assert_allclose(ours, ref, rtol=rtol, atol=0)


# --- far field: the Rayleigh pole ----------------------------------------------------------

def test_far_field_is_the_rayleigh_wave_with_sqrt_r_decay():
    f = 50.0
    omega = 2 * np.pi * f
    r = np.array([240.0, 480.0, 960.0])  # ks r = 750 to 3000
    ours = _displacement(POISSON_QUARTER, f, r)[:, 0]
    ref = rayleigh_far_field(omega, r, **QUARTER)
    # what is left is the body waves, relative to the Rayleigh wave as (ks r)^-3/2, oscillating
    # with distance: on a dense grid its envelope is 1.9e-3 at 127 m (so a test nearer than
    # ~200 m would pass or fail by where its points fall), 7e-4 at 240 m, 1e-4 at 960 m (the
    # integration itself is converged to ~1e-6 here)
    np.testing.assert_allclose(ours, ref, rtol=1.5e-3, atol=0)
    assert abs(ours[-1] / ref[-1] - 1) < 3e-4
    ratio = np.abs(ours[1:] / ours[:-1])
    np.testing.assert_allclose(ratio, np.sqrt(r[:-1] / r[1:]), rtol=1.5e-3, atol=0)


def test_damping_decays_the_rayleigh_wave_as_exp_minus_beta_omega_r_over_cr():
    beta, f = 0.001, 50.0
    omega = 2 * np.pi * f
    soil = SoilProfile.homogeneous(CS, CS * S3, RHO, shear_damping_ratio=beta)
    c_r = float(halfspace_rayleigh_velocity(CS, CS * S3))
    r = np.array([240.0, 480.0, 960.0])  # the damping alone divides the amplitude by 12
    ours = _displacement(soil, f, r)[:, 0]
    expected = np.sqrt(r[0] / r) * np.exp(-beta * omega * (r - r[0]) / c_r)
    # left: the body waves (6e-4 at 240 m undamped, damped less than the Rayleigh wave) and
    # the O(beta^3 k r) ~ 1e-5 correction of the decay rate; measured 4e-4 and 8e-4
    np.testing.assert_allclose(np.abs(ours / ours[0]), expected, rtol=1.5e-3, atol=0)
    expected = rayleigh_far_field(omega, r, **QUARTER, damping=beta)
    np.testing.assert_allclose(ours, expected, rtol=1.5e-3, atol=0)


# --- layered profiles: convergence, reciprocity, splitting ----------------------------------

LAYERED = SoilProfile((Layer(2.0, 140.0, 300.0, 1800.0, 0.03),
                       Layer(3.5, 220.0, 480.0, 1900.0, 0.02, 0.01),
                       Layer(np.inf, 400.0, 900.0, 2050.0, 0.015)))


@pytest.mark.parametrize("component", ["zz", "xz", "xx", "yy"])
def test_integration_converges_with_the_accuracy_parameter(component):
    f, r = np.array([4.0, 25.0, 90.0]), np.array([1.5, 8.0, 25.0])
    y1 = point_mobility(LAYERED, f, r, component=component)
    y2 = point_mobility(LAYERED, f, r, component=component, accuracy=2.0)
    y4 = point_mobility(LAYERED, f, r, component=component, accuracy=4.0)
    scale = np.abs(y4)
    # default within 3e-4 of the refined result, and refining shrinks the change
    assert np.all(np.abs(y1 - y4) <= 3e-4 * scale)
    assert np.max(np.abs(y2 - y4) / scale) < 0.5 * np.max(np.abs(y1 - y4) / scale)


def test_reciprocity_between_horizontal_and_vertical_loads():
    f, r = np.array([5.0, 30.0]), np.array([2.0, 12.0])
    # u_z(r) per P_x at 0 equals u_x(0) per P_z at r, which is minus the radial "xz"
    zx = point_mobility(LAYERED, f, r, component="zx")
    xz = point_mobility(LAYERED, f, r, component="xz")
    # the two use different kernels (G_zr, G_rz) on the same grid: round-off
    np.testing.assert_allclose(zx, -xz, rtol=1e-9, atol=0)


def test_reciprocity_between_depths():
    f, r = np.array([5.0, 30.0]), np.array([0.0, 3.0, 12.0])
    a = point_mobility(LAYERED, f, r, source_depth=0.0, receiver_depth=4.0)
    b = point_mobility(LAYERED, f, r, source_depth=4.0, receiver_depth=0.0)
    # same integration grid, symmetric kernels: round-off
    np.testing.assert_allclose(a, b, rtol=1e-9, atol=0)


def test_splitting_a_layer_leaves_the_mobility_unchanged():
    split = SoilProfile((Layer(0.7, 140.0, 300.0, 1800.0, 0.03),
                         Layer(1.3, 140.0, 300.0, 1800.0, 0.03), *LAYERED.layers[1:]))
    f, r = np.array([5.0, 40.0]), np.array([1.0, 10.0])
    for component in ("zz", "xx"):
        a = point_mobility(LAYERED, f, r, component=component)
        b = point_mobility(split, f, r, component=component)
        # the grid depends on material interfaces only, so only round-off differs
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=0, err_msg=component)


def test_zero_frequency_and_symmetric_components_are_zero():
    y = point_mobility(LAYERED, [0.0, 10.0], [3.0])
    assert y[0, 0] == 0 and y[0, 1] != 0
    assert np.all(point_mobility(LAYERED, [10.0], [3.0], component="xy") == 0)
