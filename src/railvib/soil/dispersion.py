r"""Rayleigh-wave dispersion of a layered halfspace from the zeros of the stiffness determinant.

With the damping set to zero and a real wavenumber :math:`k = \omega / c` above the shear
wavenumber of the halfspace (:math:`c < C_{s,\text{hs}}`: waves that do not leak into the
halfspace), the assembled P-SV stiffness of :mod:`railvib.soil.stiffness` is real, and its
determinant vanishes exactly at the phase velocities c of the free Rayleigh modes.

Method: the layers are split into sub-layers thinner than 0.45 shear wavelengths at the highest
frequency, so that no sub-layer has a clamped-face resonance and the determinant has no poles
(see :func:`_without_layer_resonances`); the determinant is sampled on a grid of phase
velocities between 0.5 min C_s and C_{s,hs} for every frequency (one compiled call; the last
samples close in on C_{s,hs} geometrically, where a higher mode starts at its cut-off), each sign
change is refined by vectorised bisection, and a sign change is kept only if the determinant is
small there (a safeguard against poles). Mode m is the (m+1)-th root in increasing c.

Notation
--------
=====  ==========  ==================================  =====
f      frequency   frequency                           Hz
c      -           phase velocity of a mode            m/s
=====  ==========  ==================================  =====
"""

from __future__ import annotations

import numpy as np

from railvib.errors import InputError
from railvib.soil.assembly import psv_determinant
from railvib.soil.green import _check_frequency
from railvib.soil.layers import Layer, SoilProfile, discretize
from railvib.soil.rayleigh import halfspace_rayleigh_velocity

__all__ = ["rayleigh_dispersion"]

_N_VELOCITY = 1200
_N_BISECTION = 48
_APPROACH, _N_APPROACH = 0.1, 10
"""Extra velocity samples below C_s of the halfspace: its distance from the last uniform
sample, times 0.1, 0.01, ... (ten of them, down to 1e-10 of that distance)."""


def rayleigh_dispersion(soil: SoilProfile, frequency, n_modes: int = 1) -> np.ndarray:
    """Phase velocities of the Rayleigh modes of `soil` (damping ignored).

    Parameters
    ----------
    soil
        The soil profile.
    frequency
        Frequencies [Hz], shape (n_frequency,), >= 0. At 0 Hz the fundamental mode is the
        Rayleigh velocity of the halfspace.
    n_modes
        Number of modes (1 = the fundamental mode only).

    Returns
    -------
    ndarray
        Phase velocities [m/s], shape (n_modes, n_frequency); NaN where a mode does not exist
        (below its cut-off frequency, or leaky: faster than the shear wave of the halfspace).
    """
    f = _check_frequency(np.atleast_1d(frequency))
    if f.ndim != 1:
        raise InputError("frequency", None, "a 1-D array")
    if isinstance(n_modes, bool) or not isinstance(n_modes, int | np.integer) or n_modes < 1:
        raise InputError("n_modes", n_modes, "an integer >= 1")
    profile = discretize(_without_layer_resonances(soil.undamped(), float(f.max())))
    cs = np.sqrt(1.0 / profile.s_slowness2.real)
    cp = np.sqrt(1.0 / profile.p_slowness2.real)
    out = np.full((n_modes, f.size), np.nan)
    out[0, f == 0.0] = halfspace_rayleigh_velocity(cs[-1], cp[-1])
    positive = np.flatnonzero(f > 0.0)
    if positive.size == 0:
        return out
    omega = 2.0 * np.pi * f[positive]
    # velocity grid, with an irrational offset so that no sample hits a layer velocity exactly
    u = (np.arange(_N_VELOCITY) + 0.5 + 0.1 * (np.sqrt(2.0) - 1.0)) / _N_VELOCITY
    c_low, c_high = 0.5 * cs.min(), cs[-1]
    c = c_low + (c_high - c_low) * u
    # a higher mode is born at the halfspace shear velocity: samples closing in on it
    # geometrically find a mode just above its cut-off (the uniform grid stops 3.7e-4 short)
    c = np.concatenate([c, c_high - (c_high - c[-1]) * _APPROACH ** np.arange(1, _N_APPROACH + 1)])
    det = _determinant(profile, omega[:, None], c[None, :])
    change = np.signbit(det[:, :-1]) != np.signbit(det[:, 1:])
    i_freq, i_c = np.nonzero(change)
    if i_freq.size == 0:
        return out
    a, b = c[i_c], c[i_c + 1]
    fa = det[i_freq, i_c]
    bound = np.minimum(np.abs(fa), np.abs(det[i_freq, i_c + 1]))
    w = omega[i_freq]
    for _ in range(_N_BISECTION):
        m = 0.5 * (a + b)
        fm = _determinant(profile, w, m)
        left = np.signbit(fm) == np.signbit(fa)
        a = np.where(left, m, a)
        fa = np.where(left, fm, fa)
        b = np.where(left, b, m)
    root = 0.5 * (a + b)
    is_root = np.abs(_determinant(profile, w, root)) <= bound
    i_freq, root = i_freq[is_root], root[is_root]
    # mode number = rank of the root among the roots of its frequency (sorted by c already)
    first = np.searchsorted(i_freq, np.arange(positive.size))
    rank = np.arange(i_freq.size) - first[i_freq]
    keep = rank < n_modes
    out[rank[keep], positive[i_freq[keep]]] = root[keep]
    return out


def _without_layer_resonances(soil: SoilProfile, frequency_max: float) -> SoilProfile:
    """Split every layer into identical sub-layers thinner than 0.45 shear wavelengths.

    A layer clamped on both faces has no free vibration while h sqrt(k_s² − k²) < π (its
    strain energy is at least μ (k² + π²/h²) ∫|u|², Poincaré), so the stiffness of such a
    sub-layer has no pole and the determinant of the assembled system has no pole either:
    every sign change is then a mode, and a mode is never hidden next to a pole. Splitting
    leaves the determinant's zeros unchanged.
    """
    layers = []
    for layer in soil.layers[:-1]:
        wavelength = layer.shear_wave_velocity / max(frequency_max, 1e-300)
        n = max(1, int(np.ceil(layer.thickness / (0.45 * wavelength))))
        layers += [Layer(layer.thickness / n, layer.shear_wave_velocity,
                         layer.compression_wave_velocity, layer.density)] * n
    return SoilProfile((*layers, soil.layers[-1]))


def _determinant(profile, omega, velocity):
    """Real P-SV stiffness determinant at k = ω/c (broadcast shapes)."""
    omega, velocity = np.broadcast_arrays(omega, velocity)
    k = (omega / velocity).ravel().astype(complex)
    out = np.empty(k.size, dtype=complex)
    psv_determinant(k, (omega**2).ravel(), profile.thickness, profile.shear_modulus,
                    profile.p_slowness2, profile.s_slowness2, out)
    return out.real.reshape(omega.shape)
