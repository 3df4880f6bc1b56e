"""Independent references for the one-rail track of every type: the same cross-sections with
every support smeared along the track, solved in the wavenumber domain and integrated over k_y
(one rail's share, as the 2.5D model's symmetric load case), and the classical closed forms."""

from __future__ import annotations

import numpy as np
import scipy.integrate

from railvib.track.assembly import RAIL_DAMPING_FREQUENCY

OMEGA_R = 2 * np.pi * RAIL_DAMPING_FREQUENCY


def bending(beam_stiffness, mass, loss_factor, k, omega):
    """Dynamic stiffness per metre of a beam, EI (1 + i η ω/ω_r) k⁴ - m ω² (the damping law of
    the time-domain mesh: stiffness-proportional, η at ω_r)."""
    return beam_stiffness * (1 + 1j * loss_factor * omega / OMEGA_R) * k**4 - mass * omega**2


def beam_receptance(matrix, omega, *, scale):
    """(1/π) ∫_0^∞ [matrix(k)^{-1}]_00 dk: the point receptance [m/N] of the first beam of a
    chain of beams and layers whose dynamic stiffness per metre is ``matrix(k)`` (n, n).
    `scale` [m/N] sets the absolute tolerance of the integral (1e-10 of it: the receptances
    are ~1e-9 m/N, far below quad's default 1.5e-8)."""
    def u(k):
        a = matrix(k)
        e = np.zeros(a.shape[0])
        e[0] = 1.0
        return np.linalg.solve(a, e.astype(complex))[0]

    parts = [scipy.integrate.quad(lambda k, p=p: getattr(u(k), p), 0, np.inf,
                                  epsabs=1e-10 * scale, epsrel=1e-10, limit=800)[0]
             for p in ("real", "imag")]
    return (parts[0] + 1j * parts[1]) / np.pi


def winkler_receptance(*, bending_stiffness, dynamic_stiffness):
    """Point receptance [m/N] of an infinite beam EI k⁴ + s on a Winkler bed, with
    s = k_w + iω c_w - m ω² per metre (complex): 1/(2√2 EI^{1/4} s^{3/4})."""
    s = complex(dynamic_stiffness)
    return 1.0 / (2.0 * np.sqrt(2.0) * bending_stiffness**0.25 * s**0.75)
