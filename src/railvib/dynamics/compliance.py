r"""The rows of the inverse effective track matrix at the rail degrees of freedom, kept where
they are above round-off.

Each time step adds the track's response to the contact forces, :math:`A^{-1} N_i F_i`, whose
entries are rows of :math:`A^{-1}` (A is symmetric) at the rail dofs of the wheel's element.
:math:`A = K + \tfrac{2}{\Delta t} C + \tfrac{4}{\Delta t^2} M` is dominated by its mass term
(:math:`\Delta t` is tens of microseconds), so a row falls off along the rail like the static
deflection of a beam on a foundation of stiffness :math:`4m/\Delta t^2` per metre: by a factor
:math:`e^{-\beta|y|}` with :math:`\beta = (m/(EI\,\Delta t^2))^{1/4}`, about 12 per metre for the
default case. Entries smaller than :data:`WINDOW_TOLERANCE` times the largest of their row are
dropped: a row is stored as a window of consecutive dofs (all rows one width) with its first dof.
A dropped term changes a displacement by less than :data:`WINDOW_TOLERANCE` of the dynamic
response under the wheel, a hundredth of the double-precision round-off of the sum it belongs
to, so the results are those of the full rows to round-off; the per-step work and memory fall
from ``n_rail x n_dof`` to ``n_rail x width`` (a few metres of track).

Notation
--------
======  ==============  ====================================================  =========
A       factor_values   effective track matrix (its skyline Cholesky factor)  N/m
W       window          rows of A^{-1} in their windows, (n_rail, width)      m/N, 1/N
s       window_start    first dof of each window, (n_rail,)                   -
ε       tolerance       relative size of the dropped entries                  -
======  ==============  ====================================================  =========
"""

from __future__ import annotations

import numpy as np

from railvib._linalg import skyline

WINDOW_TOLERANCE = 1e-18
"""Entries of a row of A^{-1} below this fraction of the row's largest are dropped (module
docstring): a hundredth of the double-precision epsilon, so the w and θ entries of a row (whose
units differ by metres, ~10 per metre here) stay far below round-off too."""


def rail_inverse_windows(factor_values, top, start, rail_dofs, *,
                         tolerance: float = WINDOW_TOLERANCE,
                         max_bytes: float = 2e9) -> tuple[np.ndarray, np.ndarray]:
    """``(window, window_start)``: the rows of A^{-1} at `rail_dofs` (n_rail,), from the
    skyline factor (`factor_values`, `top`, `start`) of A, each kept on the consecutive dofs
    where it exceeds `tolerance` times its largest entry (module docstring).

    ``window[r, k] = A^{-1}[rail_dofs[r], window_start[r] + k]`` [m/N, 1/N, rad/(N m)];
    `window` (n_rail, width) with one width for all rows (the widest), zero outside each row's
    own window; `window_start` (n_rail,) int64 with ``window_start + width <= n_dof``.
    """
    n = top.size
    e = np.zeros(n)
    x = np.empty(n)
    rows, bounds = [], []
    for dof in rail_dofs:
        e[dof] = 1.0
        skyline.solve(factor_values, top, start, e, x)
        e[dof] = 0.0
        keep = np.flatnonzero(np.abs(x) > tolerance * np.abs(x).max())
        lo, hi = int(keep[0]), int(keep[-1]) + 1
        rows.append(x[lo:hi].copy())
        bounds.append(lo)
    width = max(r.size for r in rows)
    if len(rows) * width * 8 > max_bytes:
        raise ValueError(f"the rail rows of the inverse track matrix need "
                         f"{len(rows) * width * 8 / 1e9:.1f} GB")
    window = np.zeros((len(rows), width))
    window_start = np.empty(len(rows), dtype=np.int64)
    for r, (row, lo) in enumerate(zip(rows, bounds, strict=True)):
        s = min(lo, n - width)
        window_start[r] = s
        window[r, lo - s:lo - s + row.size] = row
    return window, window_start
