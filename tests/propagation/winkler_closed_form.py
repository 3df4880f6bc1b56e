r"""Closed forms of an infinite Euler-Bernoulli beam on a damped Winkler foundation (test helper).

.. math:: EI w'''' + m \ddot w + c \dot w + K w = F(t)\, \delta(y - y_0 - v t)

In railvib's conventions the wavenumber-domain receptance is
:math:`\tilde H(k, \omega) = 1 / (EI k^4 - m\omega^2 + i\omega c + K)`. For a load
:math:`F_0 e^{i\Omega t}` moving at v the steady state is (Frýba, *Vibration of solids and
structures under moving loads*, ch. 6, by residues)

.. math:: w = F_0 e^{i\Omega t} I(s), \quad s = y - y_0 - vt, \quad
          I(s) = \frac{1}{2\pi}\int \frac{e^{-iks}}{P(k)}\, dk, \quad
          P(k) = EI k^4 - m(\Omega + kv)^2 + ic(\Omega + kv) + K ,

and closing the contour below (s > 0) or above (s < 0) the real axis,
:math:`I(s) = \mp i \sum_{\pm\,\mathrm{Im}\,k_j < 0} e^{-ik_j s} / P'(k_j)` over the roots of
the quartic P. v = 0 and Ω = ω give the harmonic point receptance H(y, ω) of the beam.
"""

from __future__ import annotations

import numpy as np

# one implementation of the closed forms, shared with the validation report
from railvib.validation.checks.references_propagation import (
    BEAM,
    beam_mobility_table,
    moving_harmonic_velocity,
)
from railvib.validation.checks.references_propagation import (
    beam_receptance_wavenumber as receptance_wavenumber,
)
from railvib.validation.checks.references_propagation import (
    fryba_moving_response as moving_harmonic_response,
)

__all__ = ["BEAM", "beam_mobility_table", "moving_harmonic_response", "moving_harmonic_velocity",
           "point_receptance", "receptance_wavenumber"]


def point_receptance(offset, frequency, **beam):
    """H(y, ω) [m/N]: displacement at `offset` y [m] per harmonic unit force at 0, shape
    (*offset.shape, n_frequency) for `frequency` [Hz] of shape (n_frequency,)."""
    frequency = np.atleast_1d(np.asarray(frequency, dtype=float))
    out = np.empty((*np.shape(offset), frequency.size), dtype=complex)
    for n, f in enumerate(frequency):
        out[..., n] = moving_harmonic_response(offset, speed=0.0, load_omega=2 * np.pi * f,
                                               **beam)[0]
    return out
