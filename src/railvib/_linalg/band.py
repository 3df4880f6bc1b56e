r"""The substitutions of the twisted solve (:mod:`.twisted`) for a factor of half-bandwidth 5 at
most, as dense rows with the last five unknowns in registers.

The skyline substitutions loop over each column's entries, two to five of them on the track:
the loops' overhead, not the arithmetic, sets their speed. A track without foundation coupling
has a half-bandwidth of 5 (the rail node, its rotation, the sleeper, the ballast and the
foundation of a sleeper bay), so each unknown of the unit factor :math:`\tilde U` is

.. math:: z_j = b_j - \sum_{d=1}^{5} \tilde U_{j-d,j}\, z_{j-d} \quad\text{(forward)},\qquad
          x_j = w_j - \sum_{d=1}^{5} \tilde U_{j,j+d}\, x_{j+d} \quad\text{(back)},

with absent entries stored as zeros, summed from the farthest term so that only the last
multiply-add waits for the unknown just found. Both parts of the twisted factor are substituted
in one loop (two chains the processor overlaps). A factor with a longer column (the coupling
between neighbouring foundation masses reaches 12 dofs back) keeps the skyline loops.

Notation
--------
======  ==============  ======================================================  =====
Ũ       unit            unit upper factor of one part, skyline (:mod:`.skyline`)  any
F       forward         F[j, d-1] = Ũ[j-d, j], shape (n_part, 5)                  any
B       backward        B[j, d-1] = Ũ[j, j+d], shape (n_part, 5)                  any
======  ==============  ======================================================  =====
"""

from __future__ import annotations

import numpy as np
from numba import uint64

from railvib._jit import jitted

__all__ = ["BAND", "backward_pair", "band_rows", "forward_pair"]

BAND = 5
"""Half-bandwidth the dense rows hold (the kernels below are written for it)."""


def band_rows(unit, top, start) -> tuple[np.ndarray, np.ndarray] | None:
    """``(forward, backward)`` rows of the unit factor of one part (module docstring), each of
    shape (n, BAND); None when a column reaches more than BAND rows above its diagonal."""
    n = top.size
    height = np.arange(n) - top
    if n and height.max() > BAND:
        return None
    forward = np.zeros((n, BAND))
    for j in range(n):                                     # a few entries per column, once
        for k in range(int(top[j]), j):
            forward[j, j - k - 1] = unit[start[j] + k - top[j]]
    backward = np.zeros((n, BAND))
    for d in range(1, min(BAND, n - 1) + 1):
        backward[: n - d, d - 1] = forward[d:, d - 1]
    return forward, backward


@jitted
def forward_pair(left, right, b, x):
    """Ũ^T z = b on both parts: the left part's dofs 0..m-1 upwards and the right part's dofs
    n-1, n-2, ... (its own order); writes z into `x` (shape (n,)), reads `b`."""
    m = uint64(left.shape[0])
    n_right = uint64(right.shape[0])
    last = uint64(b.size - 1)
    a1 = a2 = a3 = a4 = a5 = 0.0
    c1 = c2 = c3 = c4 = c5 = 0.0
    for t in range(max(m, n_right)):
        if t < m:
            v = ((b[t] - left[t, 4] * a5 - left[t, 3] * a4)
                 - (left[t, 2] * a3 + left[t, 1] * a2)) - left[t, 0] * a1
            x[t] = v
            a5, a4, a3, a2, a1 = a4, a3, a2, a1, v
        if t < n_right:
            k = last - t
            v = ((b[k] - right[t, 4] * c5 - right[t, 3] * c4)
                 - (right[t, 2] * c3 + right[t, 1] * c2)) - right[t, 0] * c1
            x[k] = v
            c5, c4, c3, c2, c1 = c4, c3, c2, c1, v


@jitted
def backward_pair(left, right, x):
    """Ũ x = w on both parts, in place in `x` (shape (n,)), from the separator outwards."""
    m = uint64(left.shape[0])
    n_right = uint64(right.shape[0])
    last = uint64(x.size - 1)
    one = uint64(1)
    a1 = a2 = a3 = a4 = a5 = 0.0
    c1 = c2 = c3 = c4 = c5 = 0.0
    for t in range(max(m, n_right)):
        if t < m:
            j = m - one - t
            v = ((x[j] - left[j, 4] * a5 - left[j, 3] * a4)
                 - (left[j, 2] * a3 + left[j, 1] * a2)) - left[j, 0] * a1
            x[j] = v
            a5, a4, a3, a2, a1 = a4, a3, a2, a1, v
        if t < n_right:
            r = n_right - one - t
            k = last - r
            v = ((x[k] - right[r, 4] * c5 - right[r, 3] * c4)
                 - (right[r, 2] * c3 + right[r, 1] * c2)) - right[r, 0] * c1
            x[k] = v
            c5, c4, c3, c2, c1 = c4, c3, c2, c1, v
