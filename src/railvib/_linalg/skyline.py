r"""Symmetric matrices in skyline (column envelope) storage: factor and solve; compiled.

The time-domain track matrices are symmetric and sparse with a short envelope: rail nodes couple
only to their neighbours, and only the foundation masses reach one sleeper bay back. Column
``j`` stores its entries from row ``top[j]`` down to the diagonal, contiguously:

.. math:: A_{ij} = \mathtt{values}[\mathtt{start}[j] + i - \mathtt{top}[j]],
          \qquad \mathtt{top}[j] \le i \le j .

The Cholesky factor :math:`A = U^T U` keeps the envelope (no fill outside it), so the factor is
stored in the same layout (with reciprocal diagonal entries) and a solve costs two passes over
the envelope. scipy has no envelope
solver that numba can call, so the loops are written here.

:func:`column_pairs` groups consecutive columns with the same top (the w and θ columns of a rail
node) for the solves of the time loop (:mod:`.twisted`), which take them together: the rows
above them are read once and the two recurrences interleave.

Notation
--------
======  ==========  ==================================================  =====
A       values      matrix entries, column envelope                     any
U       factor      upper Cholesky factor, same layout                  any
top     top         first stored row of each column, shape (n,)         -
start   start       offset of each column in values, shape (n + 1,)     -
groups  groups      first column of each pair or single, (n_group + 1,) -
======  ==========  ==================================================  =====
"""

from __future__ import annotations

import numpy as np
import scipy.sparse

from railvib._jit import jitted


def envelope(matrices) -> tuple[np.ndarray, np.ndarray]:
    """``top`` (n,) and ``start`` (n + 1,) of the union envelope of sparse symmetric matrices."""
    n = matrices[0].shape[0]
    top = np.arange(n)
    for matrix in matrices:
        coo = scipy.sparse.coo_matrix(matrix)
        rows, cols = coo.row, coo.col
        upper = rows <= cols
        np.minimum.at(top, cols[upper], rows[upper])
        np.minimum.at(top, rows[~upper], cols[~upper])
    start = np.zeros(n + 1, dtype=np.int64)
    start[1:] = np.cumsum(np.arange(n) - top + 1)
    return top.astype(np.int64), start


def pack(matrix, top: np.ndarray, start: np.ndarray) -> np.ndarray:
    """The entries of the symmetric sparse `matrix` in the skyline layout (`top`, `start`)."""
    coo = scipy.sparse.coo_matrix(matrix)
    upper = coo.row <= coo.col
    rows, cols, data = coo.row[upper], coo.col[upper], coo.data[upper]
    if np.any(rows < top[cols]):
        raise ValueError("matrix entries outside the envelope")
    values = np.zeros(start[-1])
    np.add.at(values, start[cols] + rows - top[cols], data)
    return values


@jitted
def factor(values, top, start):
    """Upper Cholesky factor U (A = U^T U) of the positive definite skyline matrix `values`,
    with each diagonal entry stored as its reciprocal 1/U_jj (the solves multiply, not divide).
    """
    n = top.size
    u = values.copy()
    for j in range(n):
        tj = top[j]
        bj = start[j] - tj
        for i in range(tj, j + 1):
            bi = start[i] - top[i]
            s = u[bj + i]
            for k in range(max(top[i], tj), i):
                s -= u[bi + k] * u[bj + k]
            if i < j:
                u[bj + i] = s * u[bi + i]
            else:
                if s <= 0.0:
                    raise ValueError("skyline matrix is not positive definite")
                u[bj + j] = 1.0 / np.sqrt(s)
    return u


@jitted
def forward_substitution(u, top, start, b, x):
    """Write y = U^{-T} b into `x` for the factor `u` of :func:`factor` (shapes (n,))."""
    for j in range(top.size):
        tj = top[j]
        base = start[j] - tj
        s = b[j]
        for k in range(tj, j):
            s -= u[base + k] * x[k]
        x[j] = s * u[base + j]


@jitted
def solve(u, top, start, b, x):
    """Write the solution of U^T U x = b into `x` (shape (n,)), `u` from :func:`factor`; `b`
    is left unchanged."""
    forward_substitution(u, top, start, b, x)              # U^T y = b, y kept in x
    for j in range(top.size - 1, -1, -1):                  # U x = y
        tj = top[j]
        base = start[j] - tj
        xj = x[j] * u[base + j]
        x[j] = xj
        for k in range(tj, j):
            x[k] -= u[base + k] * xj


def column_pairs(top: np.ndarray) -> np.ndarray:
    """``groups`` (n_group + 1,) int64: the first column of each group, then n; a group is two
    consecutive columns with the same top, or one column (module docstring)."""
    n = top.size
    groups = [0]
    j = 0
    while j < n:
        j += 2 if j + 1 < n and top[j + 1] == top[j] else 1
        groups.append(j)
    return np.array(groups, dtype=np.int64)
