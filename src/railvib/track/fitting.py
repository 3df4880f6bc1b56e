r"""The lumped foundation fitted to the rail receptance of the 2.5D track/soil model.

The one-rail time-domain track (:mod:`.assembly`) has, in the frequency domain, the rail
receptance at a rail seat

.. math:: H_l(\omega) = N^T (K + i\omega C - \omega^2 M)^{-1} N ,

computed on a finite track of :data:`FIT_BAYS` bays loaded at its middle sleeper (all
frequencies in one block-diagonal sparse solve). The target and the first guess come from the
pipeline (:mod:`railvib.pipeline.foundation`), which also caches the fit. The five foundation values
:math:`(m_f, k_f, d_f, k_c, d_c)` minimise the relative misfit to a target receptance
:math:`H_t` (the 2.5D one of the same site, both rails loaded, which is the symmetric case the
one-rail model represents),

.. math:: \min \sum_n \left|\frac{H_l(\omega_n) - H_t(\omega_n)}{H_t(\omega_n)}\right|^2,
          \qquad \epsilon = \sqrt{\frac{\sum_n |H_l - H_t|^2}{\sum_n |H_t|^2}} ,

over log-parameters (``scipy.optimize.least_squares``); ε is the reported fitting error. The
fit covers :data:`FIT_FREQUENCIES` (below 100 Hz, where the lumped model is valid).

A coupling the receptance does not determine is dropped. If setting k_c = d_c = 0 (the other
values as fitted) changes the lumped receptance by less than :data:`COUPLING_EFFECT` (relative,
measured as ε), far below the accuracy of the 2.5D target (about 2e-2, its interface mesh),
the foundation has no coupling and m_f, k_f, d_f are fitted again without it. On the default
Brussels site the fit drives k_c towards its bound (a few hundred N/m against k_f ~ 1e8 N/m, a
different value from run to run) and ε is the same without it to 1e-7. Without the coupling
the track matrix has half its bandwidth, and the time loop runs on the band solve
(:mod:`railvib._linalg.band`), about 20 % faster.

Notation
--------
=====  ===================  ==========================================  =====
m_f    mass                 foundation mass per whole sleeper           kg
k_f    stiffness            foundation stiffness to the base            N/m
d_f    damping              foundation damping to the base              N s/m
k_c    coupling_stiffness   coupling stiffness to the neighbours        N/m
d_c    coupling_damping     coupling damping to the neighbours          N s/m
H      receptance           rail displacement per unit rail force       m/N
=====  ===================  ==========================================  =====
"""

from __future__ import annotations

import math

import numpy as np
import scipy.optimize
import scipy.sparse
import scipy.sparse.linalg

from railvib.track.assembly import assemble_track, slab_decay_length
from railvib.track.support import Foundation, OneRailTrack

FIT_FREQUENCIES = np.geomspace(2.0, 100.0, 16)
"""Frequencies [Hz] of the fit: 16 per 1.7 decades up to the 100 Hz validity limit."""

COUPLING_EFFECT = 1e-4
"""Smallest relative change of the receptance that keeps a fitted coupling."""

FIT_BAYS = 40
"""Sleeper bays of the finite track used for the lumped receptance (±15 m at 0.75 m); more on
slab track, whose slab decays slower (:data:`SLAB_DECAY_LENGTHS` on either side)."""

SLAB_DECAY_LENGTHS = 8.0
"""Static decay lengths of the slowest slab (:func:`railvib.track.assembly.slab_decay_length`)
on either side of the load of the lumped receptance."""

_NAMES = ("mass", "stiffness", "damping", "coupling_stiffness", "coupling_damping")


def lumped_receptance(track, foundation: Foundation, frequency, *, n_bay: int = FIT_BAYS,
                      elements_per_bay: int = 2) -> np.ndarray:
    """Receptance H_l [m/N], shape (n_frequency,), of the one-rail lumped track at a rail seat
    over a support point (sleeper or fastening), at `frequency` [Hz] (module docstring);
    `track` of any type (:meth:`railvib.track.OneRailTrack.from_track`)."""
    one_rail = OneRailTrack.from_track(track)
    d = one_rail.support_spacing
    # at least SLAB_DECAY_LENGTHS static decay lengths of a slab on either side of the load
    n_bay = max(n_bay, 2 * math.ceil(SLAB_DECAY_LENGTHS * slab_decay_length(one_rail, foundation)
                                     / d))
    model = assemble_track(one_rail, foundation, y_start=-0.5 * n_bay * d, n_sleeper=n_bay + 1,
                           elements_per_bay=elements_per_bay)
    omega = 2 * np.pi * np.atleast_1d(np.asarray(frequency, dtype=float))
    pattern = (abs(model.stiffness) + abs(model.damping) + abs(model.mass)).tocoo()
    rows, cols = pattern.row, pattern.col

    def values(matrix):
        return np.asarray(matrix.tocsr()[rows, cols]).ravel()

    k, c, m = values(model.stiffness), values(model.damping), values(model.mass)
    n, n_f = model.n_dof, omega.size
    data = k[None, :] + 1j * omega[:, None] * c[None, :] - omega[:, None] ** 2 * m[None, :]
    offset = n * np.arange(n_f)[:, None]
    system = scipy.sparse.csc_matrix((data.ravel(), ((rows + offset).ravel(),
                                                     (cols + offset).ravel())),
                                     shape=(n * n_f, n * n_f))
    load = model.load_vector([0.0], [1.0])
    u = scipy.sparse.linalg.spsolve(system, np.tile(load, n_f).astype(complex))
    return u.reshape(n_f, n) @ load


def fit_foundation(track, frequency, receptance, *, initial: Foundation) -> Foundation:
    """The :class:`Foundation` whose lumped receptance fits `receptance` [m/N] at `frequency`
    [Hz] (module docstring), starting from `initial`; its ``fitting_error`` is ε."""
    one_rail = OneRailTrack.from_track(track)
    target = np.asarray(receptance, dtype=complex)
    start = np.array([getattr(initial, n) for n in _NAMES], dtype=float)
    start[3] = max(start[3], 0.1 * start[1])
    start[4] = max(start[4], 0.1 * start[2])
    x0 = np.log(start)
    lower = x0 - np.array([5.0, 5.0, 5.0, 12.0, 12.0])
    upper = x0 + 5.0

    def foundation(x, **extra):
        values = dict(zip(_NAMES, np.exp(x), strict=False))
        if x.size == 3:                                    # the uncoupled foundation
            values.update(coupling_stiffness=0.0, coupling_damping=0.0)
        return Foundation(**values, **extra)

    def residual(x):
        misfit = (lumped_receptance(one_rail, foundation(x), frequency) - target) / np.abs(target)
        return np.concatenate([misfit.real, misfit.imag])

    def least_squares(x_start, low, high):
        return scipy.optimize.least_squares(residual, x_start, bounds=(low, high), x_scale=1.0,
                                            xtol=1e-10, ftol=1e-12, max_nfev=400).x

    def relative(receptance, reference):
        return float(np.sqrt(np.sum(np.abs(receptance - reference) ** 2)
                             / np.sum(np.abs(target) ** 2)))

    x = least_squares(x0, lower, upper)
    coupled = lumped_receptance(one_rail, foundation(x), frequency)
    without = lumped_receptance(one_rail, foundation(x[:3]), frequency)
    if relative(without, coupled) < COUPLING_EFFECT:
        x = least_squares(x[:3], lower[:3], upper[:3])
        fitted = lumped_receptance(one_rail, foundation(x), frequency)
        return foundation(x, source="fitted", fitting_error=relative(fitted, target))
    return foundation(x, source="fitted", fitting_error=relative(coupled, target))
