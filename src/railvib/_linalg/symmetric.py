r"""Symmetric sparse matrices by their strict upper triangle and diagonal: the product of two
matrices of one pattern with two vectors in one pass, compiled.

The time loop needs :math:`p = M x + C z` once per step, with the track's mass and damping
matrices. Their envelope (:mod:`.skyline`) holds many zeros (the foundation columns reach one
sleeper bay back for the Cholesky fill only), so the product runs over the true nonzeros: the
strict upper triangle in compressed columns (``column_start``, ``row_index``) of the union of
both patterns, and the two diagonals. Column ``j`` contributes

.. math:: y_i \mathrel{+}= A_{ij} x_j + B_{ij} z_j \;(i < j), \qquad
          y_j \mathrel{+}= A_{jj} x_j + B_{jj} z_j + \textstyle\sum_{i<j} (A_{ij} x_i + B_{ij} z_i),

the two sums kept in separate accumulators (independent chains of additions).

Notation
--------
======  ==============  ============================================  =====
A, B    a_*, b_*        the two symmetric matrices (same pattern)      any
x, z    x, z            the vectors they multiply, shape (n,)          any
y       y               the result A x + B z, shape (n,)               any
======  ==============  ============================================  =====
"""

from __future__ import annotations

import numpy as np
import scipy.sparse
from numba import uint64

from railvib._jit import jitted


def upper_pair(a, b):
    """The strict upper triangles and diagonals of the symmetric sparse `a` and `b` (n, n) on
    the union of their patterns: ``(column_start (n + 1,), row_index (nnz,), a_upper (nnz,),
    b_upper (nnz,), a_diagonal (n,), b_diagonal (n,))``."""
    a, b = scipy.sparse.csc_array(a), scipy.sparse.csc_array(b)
    pattern = scipy.sparse.csc_array(scipy.sparse.triu(abs(a) + abs(b), k=1))
    pattern.sort_indices()
    column_start = pattern.indptr.astype(np.int64)
    row_index = pattern.indices.astype(np.int64)
    columns = np.repeat(np.arange(a.shape[0]), np.diff(column_start))

    def values(m):
        return np.ascontiguousarray(np.asarray(m[row_index, columns]).ravel(), dtype=float)

    return (column_start, row_index, values(a), values(b),
            np.ascontiguousarray(a.diagonal(), dtype=float),
            np.ascontiguousarray(b.diagonal(), dtype=float))


@jitted
def multiply_pair(column_start, row_index, a_upper, b_upper, a_diagonal, b_diagonal, x, z, y):
    """Write y = A x + B z (shapes (n,)) for the symmetric A, B from :func:`upper_pair`.

    Indices are cast to unsigned integers, so numba drops its negative-index wraparound."""
    n = a_diagonal.size
    for j in range(n):
        y[j] = 0.0
    for j in range(n):
        xj = x[j]
        zj = z[j]
        sa = a_diagonal[j] * xj
        sb = b_diagonal[j] * zj
        for k in range(uint64(column_start[j]), uint64(column_start[j + 1])):
            i = uint64(row_index[k])
            a = a_upper[k]
            b = b_upper[k]
            y[i] += a * xj + b * zj
            sa += a * x[i]
            sb += b * z[i]
        y[j] += sa + sb
