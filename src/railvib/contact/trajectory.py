r"""The wheel-centre trajectory over the rail profile, and the irregularity seen by each wheel.

A rigid wheel of radius R cannot follow a step edge: its centre rides on the upper envelope of
the rail profile h(y) widened by the wheel's circle (geometric filtering),

.. math:: c(y) = \max_{|s| \le s_{max}} \Big[ h(y + s) - \big(R - \sqrt{R^2 - s^2}\big) \Big],

so over a step up of height H the centre follows a circular arc over the last
:math:`\sqrt{2RH - H^2}` before the edge. The irregularity of wheel i, the amount by which the
contact compression grows, is

.. math:: r_i(y) = c_{R_i}(y) + c_d(y) - \Delta r_i(y),

with :math:`c_d` the direct wheel-centre offsets (crossings) and :math:`\Delta r_i` the radius
loss of a wheel flat on that wheel. The contact point is taken below the wheel centre, where the
rail displacement is interpolated.

Notation
--------
=====  ============  ==================================================  =====
h      height        rail-head height on the grid, up positive           m
c      trajectory    wheel-centre height over the rail, up positive      m
r_i    irregularity  growth of the contact compression of wheel i        m
Δ      spacing       grid spacing                                        m
=====  ============  ==================================================  =====
"""

from __future__ import annotations

import math

import numpy as np

from railvib._jit import jitted

GRID_SPACING = 2.5e-4
"""Spacing [m] of the irregularity grid: the circle of a 0.3 m wheel is interpolated to 3e-8 m
(Δ²/(8R)) and a step edge is placed to within 0.25 mm (0.03 ms at 30 km/h)."""


@jitted
def envelope(height, spacing, radius, half_window):
    """c(y) on the grid (module formula) for `height` (n,) [m], `spacing` [m], `radius` [m],
    searching `half_window` grid points on each side."""
    n = height.size
    drop = np.empty(half_window + 1)
    for k in range(half_window + 1):
        s = min(k * spacing, radius)
        drop[k] = radius - np.sqrt(radius * radius - s * s)
    out = height.copy()
    for i in range(n):
        best = height[i]
        lo = max(0, i - half_window)
        hi = min(n - 1, i + half_window)
        for j in range(lo, hi + 1):
            v = height[j] - drop[abs(j - i)]
            if v > best:
                best = v
        out[i] = best
    return out


def wheel_centre_trajectory(height, *, spacing: float, wheel_radius: float):
    """Wheel-centre height c [m] over the rail `height` (n,) [m] sampled every `spacing` [m].

    Examples
    --------
    >>> c = wheel_centre_trajectory(np.r_[np.zeros(400), np.full(400, 1e-3)], spacing=1e-4,
    ...                             wheel_radius=0.3)
    >>> bool(abs(c[399] - (1e-3 - (0.3 - (0.3**2 - 1e-8) ** 0.5))) < 1e-12)
    True
    """
    height = np.ascontiguousarray(height, dtype=float)
    span = float(height.max() - height.min()) if height.size else 0.0
    reach = math.sqrt(max(2 * wheel_radius * span - span * span, 0.0)) if span > 0 else 0.0
    half_window = min(math.ceil(min(reach, wheel_radius) / spacing) + 1, height.size)
    if span == 0.0:
        return height.copy()
    return envelope(height, float(spacing), float(wheel_radius), half_window)


def irregularities(defects, *, y_start: float, y_end: float, wheel_radius,
                   spacing: float = GRID_SPACING) -> tuple[np.ndarray, np.ndarray]:
    """Grid positions (n,) [m] and the irregularity r_i (n_wheel, n) [m] of every wheel (module
    formula) over [`y_start`, `y_end`] for the `defects` (rail defects and wheel flats)."""
    from railvib.contact.wheel_flat import WheelFlat

    radius = np.atleast_1d(np.asarray(wheel_radius, dtype=float))
    n = math.ceil((y_end - y_start) / spacing) + 1
    y = y_start + spacing * np.arange(n)
    height = np.zeros(n)
    direct = np.zeros(n)
    flats = []
    for defect in defects:
        if isinstance(defect, WheelFlat):
            flats.append(defect)
        else:
            height += defect.rail_height(y)
            direct += defect.centre_offset(y)
    out = np.empty((radius.size, n))
    cache: dict[float, np.ndarray] = {}
    for i, R in enumerate(radius):
        if R not in cache:
            cache[R] = wheel_centre_trajectory(height, spacing=spacing, wheel_radius=R)
        out[i] = cache[R] + direct
    for flat in flats:
        i = flat.wheel - 1
        if i >= radius.size:
            from railvib.errors import InputError

            raise InputError("defect.wheel", flat.wheel, f"<= {radius.size} (the number of "
                             "wheels on one rail)")
        out[i] -= flat.radius_reduction(y, wheel_radius=radius[i])
    return y, out
