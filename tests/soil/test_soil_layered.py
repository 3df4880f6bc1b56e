"""A layer over a halfspace against an independent potential solution, and the kernels' own
elementary functions against the library routines.

The reference solves the boundary-value problem of Helmholtz potentials directly (six
amplitudes for P-SV, three for SH) with only decaying exponentials, written from the wave
equation, not from the stiffness matrices of the code. Its wavenumbers run from k h ≪ 1 to well
past the point where the code ends the system at an opaque layer (min Re ν h > 30), so they
check that shortcut too: had it been taken too early, the waves reflected at the halfspace,
e^{-2νh} relative, would be missing.
"""

from __future__ import annotations

import numpy as np
import pytest

from railvib.soil import Layer, SoilProfile, green_wavenumber
from railvib.soil.stiffness import _exp_minus, _one_minus_exp_ratio_series, _vertical_wavenumber

TOP = Layer(2.0, 150.0, 320.0, 1850.0, shear_damping_ratio=0.03)
BELOW = Layer(np.inf, 300.0, 600.0, 2000.0, shear_damping_ratio=0.02,
              compression_damping_ratio=0.01)


def _waves(layer: Layer, k, omega):
    mu = layer.complex_shear_modulus
    m = layer.complex_p_wave_modulus
    nu_p = np.sqrt(k**2 - layer.density * omega**2 / m + 0j)
    nu_s = np.sqrt(k**2 - layer.density * omega**2 / mu + 0j)
    return mu, m - 2 * mu, nu_p, nu_s


def _fields(mu, lam, k, s_p, s_s, factor):
    """Rows (u_x, u_z, σ_xz, σ_zz) of a P term exp(s_p z) and an S term exp(s_s z) of the
    potentials φ, ψ (u = grad φ + curl(ψ e_y), fields ~ exp(-i k x)), times `factor`."""
    p = np.array([-1j * k, s_p, -2j * mu * k * s_p, lam * (s_p**2 - k**2) + 2 * mu * s_p**2])
    s = np.array([-s_s, -1j * k, -mu * (s_s**2 + k**2), -2j * mu * k * s_s])
    return p * factor[0], s * factor[1]


def _layer_over_halfspace(k, omega):
    """Surface (zz, rz, zr, rr, tt) of TOP over BELOW for surface loads, from potentials."""
    h = TOP.thickness
    mu, lam, nu_p, nu_s = _waves(TOP, k, omega)
    mu2, lam2, nu_p2, nu_s2 = _waves(BELOW, k, omega)
    ep, es = np.exp(-nu_p * h), np.exp(-nu_s * h)
    # amplitudes: P down exp(-ν_p z), P up exp(-ν_p (h - z)), S down, S up, then the
    # halfspace's P and S exp(-ν (z - h)); unknown order (P_d, P_u, S_d, S_u, P_h, S_h)
    pd0, sd0 = _fields(mu, lam, k, -nu_p, -nu_s, (1.0, 1.0))
    pu0, su0 = _fields(mu, lam, k, nu_p, nu_s, (ep, es))
    pdh, sdh = _fields(mu, lam, k, -nu_p, -nu_s, (ep, es))
    puh, suh = _fields(mu, lam, k, nu_p, nu_s, (1.0, 1.0))
    ph, sh = _fields(mu2, lam2, k, -nu_p2, -nu_s2, (1.0, 1.0))
    scale = np.array([1.0, 1.0, 1.0 / (abs(mu) * k), 1.0 / (abs(mu) * k)])
    a = np.zeros((6, 6), dtype=complex)
    a[0:2, 0:4] = np.stack([pd0, pu0, sd0, su0], axis=1)[2:4] * scale[2:4, None]
    a[2:6, 0:4] = np.stack([pdh, puh, sdh, suh], axis=1) * scale[:, None]
    a[2:6, 4:6] = -np.stack([ph, sh], axis=1) * scale[:, None]
    rhs = np.zeros((6, 2), dtype=complex)
    rhs[0:2, :] = -np.eye(2) * scale[2]  # σ_xz(0) = -P_x, σ_zz(0) = -P_z
    amp = np.linalg.solve(a, rhs)
    disp = np.stack([pd0, pu0, sd0, su0], axis=1)[0:2]
    flex = disp @ amp[0:4]  # (u_x, u_z) per (P_x, P_z)
    # SH: u_y = C_d exp(-ν_s z) + C_u exp(-ν_s (h - z)), C_h exp(-ν_s2 (z - h)) below
    b = np.array([[-mu * nu_s, mu * nu_s * es, 0.0],
                  [es, 1.0, -1.0],
                  [-mu * nu_s * es, mu * nu_s, mu2 * nu_s2]])
    c = np.linalg.solve(b, np.array([-1.0, 0.0, 0.0]))
    tt = c[0] + c[1] * es
    return flex[1, 1], flex[0, 1], flex[1, 0], flex[0, 0], tt


@pytest.mark.parametrize("frequency", [3.0, 40.0, 120.0])
def test_layer_over_halfspace_matches_the_potential_solution(frequency):
    soil = SoilProfile((TOP, BELOW))
    omega = 2 * np.pi * frequency
    # k h from 0.04 to 100: through the Rayleigh poles (fine linear part), then every k h
    # up to far past min Re ν h = 30 (geometric part)
    k = np.concatenate([np.linspace(0.02, 2.0 * omega / 150.0, 60), np.geomspace(0.02, 50.0, 100)])
    g = green_wavenumber(soil, k, frequency)
    ref = np.array([_layer_over_halfspace(kk, omega) for kk in k])
    scale = np.abs(ref[:, 0]) + np.abs(ref[:, 3])  # rz, zr vanish at k -> 0: zz + rr scale
    # round-off of two damped (pole-free) double-precision solves, ~1e-13, plus the reference's
    # own loss where ω ≪ k C_s: there its P and S potentials become alike and the 6x6 system
    # loses about (k C_s / ω)² digits of 1e-16 (the code's regularised basis does not)
    tol = 1e-13 + 1e-14 * (k * TOP.shear_wave_velocity / omega) ** 2
    for j, name in enumerate(("zz", "rz", "zr", "rr", "tt")):
        size = np.abs(ref[:, 4]) if name == "tt" else scale
        err = np.abs(getattr(g, name) - ref[:, j]) / size
        assert np.all(err < tol), (name, np.max(err / tol))


def test_elementary_functions_match_the_library_routines():
    rng = np.random.default_rng(7)
    z = np.concatenate([rng.normal(size=200) * 10.0 ** rng.uniform(-140, 140, 200)
                        + 1j * rng.normal(size=200) * 10.0 ** rng.uniform(-140, 140, 200),
                        [-4.0 + 0j, -4.0 - 0j, 9.0 + 0j, 1e200 + 1e199j, 1e-200 - 3e-201j]])
    nu = np.array([_vertical_wavenumber(x, 0.0) for x in z])
    ref = np.sqrt(z)
    ref = np.where((ref.real < 0) | ((ref.real == 0) & (ref.imag < 0)), -ref, ref)
    # a few ulp: the written-out root has two real square roots and one division
    np.testing.assert_allclose(nu, ref, rtol=4e-16, atol=0)
    assert np.all(nu.real >= 0) and nu[0 + 200].imag > 0 and nu[201].imag > 0
    x = rng.uniform(0, 0.07, 50) * np.exp(2j * np.pi * rng.uniform(size=50))
    series = np.array([_one_minus_exp_ratio_series(v) for v in x])
    # reference -expm1(-x)/x is accurate to ~1 ulp; the series truncation is < 1e-22
    np.testing.assert_allclose(series, -np.expm1(-x) / x, rtol=1e-15, atol=0)
    w = np.concatenate([rng.uniform(0, 700, 50) + 1j * rng.uniform(-1e3, 1e3, 50),
                        [700.5 + 1j, 1e4 + 0j]])
    e = np.array([_exp_minus(v) for v in w])
    # the product of a real exponential and sin/cos: ~2 ulp; zero below e^{-700}
    np.testing.assert_allclose(e[:50], np.exp(-w[:50]), rtol=1e-15, atol=0)
    assert np.all(e[50:] == 0)
