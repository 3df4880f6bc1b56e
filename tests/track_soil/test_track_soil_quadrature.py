"""Quadrature rules: Filon–Gauss weights and the adaptive k_y integrator, against closed forms."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.special as sp

from railvib.track_soil.quadrature import (
    BESSEL_SWITCH,
    GAUSS_ORDER,
    filon_weights,
    gauss_panels,
    integrate_adaptive,
    spherical_bessel_orders,
)


@pytest.mark.parametrize("distance", [0.0, 0.7, 30.0, 300.0, -45.0])
def test_filon_weights_integrate_an_exponential_amplitude(distance):
    edges = np.linspace(0.0, 10.0, 11)
    nodes, _ = gauss_panels(edges)
    value = filon_weights(edges, [distance])[0] @ np.exp(-nodes)
    exact = (1 - np.exp((-1 + 1j * distance) * 10)) / (1 - 1j * distance)
    # 1e-8: e^{-k} on unit panels is a degree-7 polynomial to ~1e-10, whatever the oscillation
    assert abs(value / exact - 1) < 1e-8


def test_filon_weights_are_exact_for_polynomials_times_the_oscillation():
    edges = np.array([1.0, 3.0])
    nodes, _ = gauss_panels(edges)
    d = 5.0
    value = filon_weights(edges, [d])[0] @ nodes**3
    # ∫ k³ e^{ikd} dk by parts, exactly
    def antiderivative(k):
        e = np.exp(1j * k * d) / (1j * d)
        return e * (k**3 - 3 * k**2 / (1j * d) + 6 * k / (1j * d) ** 2 - 6 / (1j * d) ** 3)
    exact = antiderivative(3.0) - antiderivative(1.0)
    # 1e-12: exact up to round-off (the weights come from spherical Bessel sums)
    assert abs(value / exact - 1) < 1e-12


def test_spherical_bessel_orders_match_scipy_in_every_regime():
    x = np.concatenate([[0.0, 1e-12, 1e-6, BESSEL_SWITCH, -BESSEL_SWITCH],
                        np.nextafter(BESSEL_SWITCH, [0.0, 20.0]),
                        np.linspace(-30.0, 30.0, 6001), np.geomspace(1e-3, 1e5, 2000)])
    reference = np.stack([sp.spherical_jn(l, np.abs(x)) * np.sign(x) ** l
                          for l in range(GAUSS_ORDER)], axis=1)
    # 1e-14 absolute (|j_l| <= 1): round-off of the recurrences and of the series (the
    # series of j_7, j_8 at |x| = 8 cancels a factor ~20; observed 1e-15)
    np.testing.assert_allclose(spherical_bessel_orders(x), reference, rtol=0, atol=1e-14)


@pytest.mark.parametrize("distance", [0.0, 1e-7, 0.4, 7.99, 8.01, -8.01, 25.0])
def test_filon_weights_are_exact_for_degree_seven_on_both_sides_of_the_bessel_switch(distance):
    """On the panel [1, 3] (half-width 1) the argument of the moments is h d = d, so the
    distances straddle the switch between the two evaluations of j_l; a degree-7 amplitude is
    interpolated exactly by the 8 nodes, so the weights must give the integral itself."""
    edges = np.array([1.0, 3.0])
    nodes, _ = gauss_panels(edges)

    def amplitude(k):
        return k**7 - 2.0 * k**3 + 1.0

    value = filon_weights(edges, [distance])[0] @ amplitude(nodes)
    # the reference: a 120-point Gauss rule of the whole integrand, exact for degree 239 (the
    # oscillation at |d| <= 25 is a polynomial of degree ~70 to round-off on the panel)
    t, w = np.polynomial.legendre.leggauss(120)
    k = 2.0 + t
    exact = np.sum(w * amplitude(k) * np.exp(1j * k * distance))
    # 1e-12: exact up to round-off on both sides of the switch
    assert abs(value / exact - 1) < 1e-12


def test_adaptive_integral_of_a_rational_function_over_half_the_axis():
    a = np.array([0.5, 1.0, 3.0])
    edges = np.linspace(0, 1, 3)[None, :] * (4 * a[:, None])

    def integrand(i, k):
        return (1 / (k**4 + a[i] ** 4) + 0j)[:, None]

    result = integrate_adaptive(integrand, edges, 4 * a, blocks=[np.array([0])], tolerance=1e-10)
    exact = np.pi / (2 * np.sqrt(2) * a**3)
    # 1e-10: the requested tolerance
    np.testing.assert_allclose(result.value[:, 0].real, exact, rtol=1e-10, atol=0)


def test_adaptive_integral_resolves_a_sharp_peak_and_bounds_its_error():
    eps = np.array([1e-2, 1e-4])
    edges = np.tile(np.linspace(0, 3, 3), (2, 1))

    def integrand(i, k):
        return (1 / ((k - 1.3) ** 2 + eps[i] ** 2) + 0j)[:, None] / (1 + k**4)[:, None]

    result = integrate_adaptive(integrand, edges, np.array([3.0, 3.0]), blocks=[np.array([0])],
                                tolerance=1e-7)
    # reference: the Lorentzian in closed form times a smooth factor, by a fine Gauss rule
    # on a grid refined around the peak
    fine = np.concatenate([np.linspace(0, 1.3, 4001), 1.3 + np.geomspace(1e-7, 1.7, 4000),
                           np.linspace(3.0, 200, 8001)[1:]])
    nodes, weights = gauss_panels(fine)
    for i in range(2):
        reference = np.sum(weights / ((nodes - 1.3) ** 2 + eps[i] ** 2) / (1 + nodes**4))
        reference += 1 / (3 * 200.0**3)              # tail beyond 200: ∫ k^-6 dk
        # the error estimate bounds the true error, which meets the tolerance
        error = abs(result.value[i, 0] - reference) / reference
        assert error < 1e-7
        assert error <= result.error[i, 0] / reference + 1e-9
