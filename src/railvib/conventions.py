r"""The conventions of railvib, stated once.

Units
    SI everywhere inside (m, s, kg, N, Pa, Hz for ``frequency``, rad/s for ``omega``).
    km/h, mm/s and dB appear only at the edges: scenario comments, CLI output and reports.

Axes
    ``y`` along the track, positive in the direction of travel; ``x`` horizontal and transverse;
    ``z`` vertical and **positive downwards**, as usual in soil dynamics: depths are positive, and
    a downward load gives a positive displacement. The ground surface is ``z = 0``.
    Components are named ``"x"``, ``"y"``, ``"z"`` in that order (:data:`COMPONENTS`).

Time dependence
    Harmonic quantities vary as :math:`\exp(+i\omega t)`. The time Fourier transform and its
    inverse are

    .. math:: \hat x(\omega) = \int x(t)\, e^{-i\omega t}\, dt, \qquad
              x(t) = \frac{1}{2\pi}\int \hat x(\omega)\, e^{+i\omega t}\, d\omega .

    With this convention damping gives a *positive* imaginary part of the complex Lamé parameters,
    :math:`\mu^* = \mu(1 + 2 i \beta)`, and a velocity is :math:`i\omega` times a displacement.

Wavenumber along the track
    .. math:: \tilde u(k_y) = \int u(y)\, e^{+i k_y y}\, dy, \qquad
              u(y) = \frac{1}{2\pi}\int \tilde u(k_y)\, e^{-i k_y y}\, dk_y ,

    so that a wave :math:`e^{i(\omega t - k y)}` travelling towards +y sits at :math:`k_y = +k`.
    The same sign and :math:`2\pi` placement hold for :math:`k_x`.

Rails
    The two rails are at :math:`x = \pm w/2` (gauge w). A defect on one rail
    (``rails = "one"``) is on the rail at :math:`x = +w/2`, so receivers with x > 0 are on the
    defect's side (:data:`RAILS`).

Arrays
    Time or frequency is the last axis. Labelled results use fixed dimension names: ``time``,
    ``frequency``, ``receiver``, ``component``, ``band``, ``wheel``, ``case``.

Levels
    Velocity levels in dB re :data:`VELOCITY_REFERENCE` (1e-9 m/s, ISO 1683); VdB re
    :data:`VDB_REFERENCE` (1 µin/s = 2.54e-8 m/s, FTA).
"""

from __future__ import annotations

import numpy as np

from railvib.quantities import Quantity

DEPTH = Quantity(unit="m", ge=0, description="depth below the ground surface")
"""A depth z: at or below the ground surface."""

COMPONENTS = ("x", "y", "z")
"""Component names, in this order, for every 3-component quantity."""

RAILS = {"both": "the same profile on each rail", "one": "on the rail at x = +gauge/2 only"}
"""Which rails a defect is on, by the scenario's word (``rails = "both"`` or ``"one"``)."""

GRAVITY = 9.81
"""Acceleration of gravity [m/s^2]."""

VELOCITY_REFERENCE = 1e-9
"""Reference velocity of velocity levels in dB [m/s] (ISO 1683)."""

VDB_REFERENCE = 2.54e-8
"""Reference velocity of VdB, 1 micro-inch per second [m/s] (FTA manual)."""


def time_to_frequency(signal, time_step: float, *, n_fft: int | None = None, axis: int = -1):
    r"""Spectrum :math:`\hat x(\omega)` of a real signal sampled every `time_step` [s].

    Approximates :math:`\int x(t) e^{-i\omega t} dt` (the railvib convention) by ``dt * rfft``,
    zero-padded to `n_fft` samples. The unit of the result is the unit of `signal` times s, on the
    frequencies of :func:`fft_frequencies` ``(n_fft, time_step)``.

    Examples
    --------
    >>> x = np.zeros(8); x[0] = 1.0 / 0.5          # a unit impulse sampled at dt = 0.5 s
    >>> np.allclose(time_to_frequency(x, 0.5), 1.0)
    True
    """
    signal = np.asarray(signal, dtype=float)
    n = signal.shape[axis] if n_fft is None else n_fft
    return time_step * np.fft.rfft(signal, n=n, axis=axis)


def frequency_to_time(spectrum, time_step: float, n_fft: int, *, axis: int = -1):
    r"""Real signal :math:`x(t)` from its one-sided spectrum, the inverse of
    :func:`time_to_frequency` (``irfft / dt``) [unit of spectrum / s]."""
    return np.fft.irfft(np.asarray(spectrum), n=n_fft, axis=axis) / time_step


def fft_frequencies(n_fft: int, time_step: float):
    """Frequencies [Hz] of the one-sided spectrum of `n_fft` samples every `time_step` [s]."""
    return np.fft.rfftfreq(n_fft, d=time_step)
