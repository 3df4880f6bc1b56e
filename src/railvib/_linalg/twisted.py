r"""The effective track matrix solved from both ends at once: a twisted skyline factor, compiled.

A triangular solve is a chain of dependent operations (each unknown needs the one before), so
its speed is set by the latency of that chain, not by the arithmetic. The track is a line: cut
it by a few consecutive dofs S (the separator) into a left part L (dofs below S) and a right
part R (above S) that share no matrix entry. L is factored from its first dof up, R from its
last dof down (the Cholesky factor of R in reversed order), so both factors end at S:

.. math:: A = \begin{pmatrix} A_{LL} & 0 & A_{LS} \\ 0 & A_{RR} & A_{RS} \\
          A_{SL} & A_{SR} & A_{SS}\end{pmatrix},\quad A_{LL} = U_L^T U_L,\;
          J A_{RR} J = U_R^T U_R,\quad B_L = U_L^{-T} A_{LS},\; B_R = U_R^{-T} J A_{RS},

.. math:: A_{SS} - B_L^T B_L - B_R^T B_R = U_S^T U_S ,

with J the reversal. :math:`B_L` is nonzero only in the last rows of L (a forward substitution
carries a right-hand side downwards only) and :math:`B_R` in the rows of R next to S, so they
are stored as small dense blocks. A solve runs the two substitutions of L and R side by side (two
independent chains that the processor overlaps), then the small dense system on S, then the two
back substitutions side by side. It is the Cholesky solve of A in another order of
elimination: exact, with round-off of the same size.

The factors of L and R are stored with a unit diagonal, :math:`U = D\tilde U`
(:math:`D = \mathrm{diag}\,U_{jj}`): the substitutions then chain one multiply-add per dof
instead of a multiply-add and a multiply, and the two scalings by :math:`D^{-1}` (before the
separator, and before the back substitutions) are plain vector products off the chain: 7 %
faster on a 744-dof track (5.8 to 5.4 us a solve; 6.9 to 6.5 us with the foundation coupling,
whose long columns keep their dot products). The loop overhead of the short skyline columns
(2 to 5 entries) is then most of the cost: where both factors have a half-bandwidth of 5 at
most (a track without foundation coupling), the substitutions run on dense rows with the last
unknowns in registers (:mod:`.band`), which solves the 904-dof default track in about 3.5 us
instead of 6; the coupling's columns of 12 entries keep the skyline loops.

Notation
--------
======  ==============  ==================================================  =====
A       matrix          symmetric positive definite sparse matrix, (n, n)   any
m       n_left          number of dofs of L (dofs 0 .. m-1)                 -
s       n_separator     number of dofs of S (dofs m .. m+s-1)               -
U_L     left            skyline factor of L (:mod:`.skyline` layout)        any
U_R     right           skyline factor of R, reversed order                 any
B_L     border_left     rows ``left_row ..`` of B_L, (m - left_row, s)      any
B_R     border_right    rows ``right_row ..`` of B_R (reversed order)       any
U_S     separator       upper Cholesky factor of the Schur complement       any
D⁻¹     scale           1/U_jj of every dof of L and R (1 on S), (n,)       any
======  ==============  ==================================================  =====
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numpy as np
import scipy.sparse
from numba import types, uint64

from railvib._jit import jitted, named_tuple_type
from railvib._linalg import band, skyline


class TwistedArrays(NamedTuple):
    """The arrays and sizes of a :class:`TwistedFactor` that :func:`solve_twisted` reads
    (notation table; the skyline layout of :mod:`.skyline`, the band rows of :mod:`.band`)."""

    left_unit: np.ndarray        # Ũ_L, unit diagonal
    left_top: np.ndarray
    left_start: np.ndarray
    left_groups: np.ndarray
    right_unit: np.ndarray       # Ũ_R, unit diagonal, reversed order
    right_top: np.ndarray
    right_start: np.ndarray
    right_groups: np.ndarray
    n_left: int
    n_separator: int
    border_left: np.ndarray
    left_row: int
    border_right: np.ndarray
    right_row: int
    separator: np.ndarray
    scale: np.ndarray
    band_left: np.ndarray        # forward rows of Ũ_L, or (0, 5): the skyline loops
    band_left_back: np.ndarray   # backward rows of Ũ_L
    band_right: np.ndarray       # forward rows of Ũ_R
    band_right_back: np.ndarray  # backward rows of Ũ_R


_F1, _I1, _F2, _I = types.float64[::1], types.int64[::1], types.float64[:, ::1], types.int64
TWISTED_ARRAYS = named_tuple_type(
    TwistedArrays, left_unit=_F1, left_top=_I1, left_start=_I1, left_groups=_I1,
    right_unit=_F1, right_top=_I1, right_start=_I1, right_groups=_I1, n_left=_I, n_separator=_I,
    border_left=_F2, left_row=_I, border_right=_F2, right_row=_I, separator=_F2, scale=_F1,
    band_left=_F2, band_left_back=_F2, band_right=_F2, band_right_back=_F2)
"""Numba type of :class:`TwistedArrays` (for explicit signatures of its callers)."""


@dataclasses.dataclass(frozen=True)
class TwistedFactor:
    """The factor of :func:`twisted_factor`; :meth:`arrays` gives what :func:`solve_twisted`
    reads."""

    n_left: int
    n_separator: int
    left: tuple          # (values, top, start, groups) of U_L
    right: tuple         # (values, top, start, groups) of U_R, reversed order
    border_left: np.ndarray
    left_row: int
    border_right: np.ndarray
    right_row: int
    separator: np.ndarray
    scale: np.ndarray    # 1/U_jj per dof of A (1 on S)
    band: tuple          # (forward, backward) rows of U_L, then of U_R (:mod:`.band`); or
                         # four (0, 5) arrays: the skyline loops

    def arrays(self) -> TwistedArrays:
        return TwistedArrays(*self.left, *self.right, self.n_left, self.n_separator,
                             self.border_left, self.left_row, self.border_right, self.right_row,
                             self.separator, self.scale, *self.band)

    @property
    def banded(self) -> bool:
        """The substitutions run on the dense rows of :mod:`.band`."""
        return self.band[0].shape[0] == self.n_left and self.n_left > 0


def _separator(top: np.ndarray) -> tuple[int, int]:
    """``(m, s)``: a separator of s consecutive dofs from m near the middle (no column
    j >= m + s reaches a row below m) that balances the two chains and keeps S short."""
    n = top.size
    best, best_cost = (n, 0), None
    for m in range(max(1, n // 2 - 32), min(n - 1, n // 2 + 32)):
        below = np.flatnonzero(top < m)                    # the last column reaching below m
        s = max(int(below.max()) + 1 - m, 0)
        cost = max(m, n - m - s) + 2 * s                   # the longer chain, and S's work
        if best_cost is None or cost < best_cost:
            best, best_cost = (m, s), cost
    return best


def _forward(values, top, start, columns: np.ndarray) -> np.ndarray:
    """U^{-T} applied to each column of the dense `columns` (n, k)."""
    out = np.empty_like(columns)
    x = np.empty(columns.shape[0])
    for c in range(columns.shape[1]):
        skyline.forward_substitution(values, top, start, np.ascontiguousarray(columns[:, c]), x)
        out[:, c] = x
    return out


def _skyline_factor(matrix) -> tuple:
    top, start = skyline.envelope([matrix])
    values = skyline.factor(skyline.pack(matrix, top, start), top, start)
    return values, top, start, skyline.column_pairs(top)


def _unit_diagonal(values, top, start) -> tuple[np.ndarray, np.ndarray]:
    """``(unit, inverse_diagonal)``: the factor of :func:`skyline.factor` (whose diagonal holds
    1/U_jj) as the unit upper factor Ũ = D⁻¹U (entry (k, j) divided by U_kk; the diagonal
    keeps 1/U_jj, which the solve does not read) and 1/U_jj, shape (n,)."""
    n = top.size
    inverse_diagonal = values[start[:-1] + np.arange(n) - top]
    column = np.repeat(np.arange(n), np.diff(start))
    row = top[column] + (np.arange(values.size) - start[column])
    unit = np.where(row < column, values * inverse_diagonal[row], values)
    return unit, inverse_diagonal


def twisted_factor(matrix) -> TwistedFactor:
    """Factor the symmetric positive definite sparse `matrix` (n, n) (module docstring)."""
    A = scipy.sparse.csr_array(matrix)
    n = A.shape[0]
    top, _ = skyline.envelope([A])
    if n < 8:
        m, s = n, 0
    else:
        m, s = _separator(top)
    left = slice(0, m)
    reverse = np.arange(n - 1, m + s - 1, -1)              # R in reversed order
    sep = np.arange(m, m + s)
    U_L = _skyline_factor(A[left][:, left])
    n_right = reverse.size
    if n_right:
        U_R = _skyline_factor(A[reverse][:, reverse])
    else:
        U_R = (np.zeros(0), np.zeros(0, dtype=np.int64), np.zeros(1, dtype=np.int64),
               np.zeros(1, dtype=np.int64))
    if s:
        B_L = _forward(*U_L[:3], A[left][:, sep].toarray())
        B_R = (_forward(*U_R[:3], A[reverse][:, sep].toarray()) if n_right
               else np.zeros((0, s)))
    else:
        B_L, B_R = np.zeros((m, 0)), np.zeros((n_right, 0))
    schur = A[sep][:, sep].toarray() - B_L.T @ B_L - B_R.T @ B_R
    U_S = np.linalg.cholesky(schur).T if s else np.zeros((0, 0))
    scale = np.ones(n)
    unit_left, scale[:m] = _unit_diagonal(*U_L[:3])
    U_L = (unit_left, *U_L[1:])
    if n_right:
        unit_right, scale[reverse] = _unit_diagonal(*U_R[:3])
        U_R = (unit_right, *U_R[1:])
    rows = [band.band_rows(*U_L[:3]), band.band_rows(*U_R[:3]) if n_right
            else (np.zeros((0, band.BAND)),) * 2]
    if any(r is None for r in rows):
        rows = [(np.zeros((0, band.BAND)),) * 2] * 2
    nonzero_left = np.flatnonzero(np.any(B_L != 0.0, axis=1))
    nonzero_right = np.flatnonzero(np.any(B_R != 0.0, axis=1))
    left_row = int(nonzero_left[0]) if nonzero_left.size else m
    right_row = int(nonzero_right[0]) if nonzero_right.size else n_right
    return TwistedFactor(n_left=m, n_separator=s, left=U_L, right=U_R,
                         border_left=np.ascontiguousarray(B_L[left_row:]), left_row=left_row,
                         border_right=np.ascontiguousarray(B_R[right_row:]),
                         right_row=right_row, separator=np.ascontiguousarray(U_S),
                         scale=scale, band=(*rows[0], *rows[1]))


@jitted
def solve_twisted(factor, b, x):
    """Write the solution of A x = b into `x` (shape (n,)), A factored by
    :func:`twisted_factor` (`factor`: its :meth:`TwistedFactor.arrays`); `b` is left unchanged.
    Dof ``n - 1 - k`` of A is dof ``k`` of the reversed right part.

    The substitutions of L and R run on the dense band rows (:mod:`.band`) where the factor
    has them, else on the skyline columns (:func:`_forward_skyline`,
    :func:`_backward_skyline`)."""
    (lu, ltop, lstart, lgroups, ru, rtop, rstart, rgroups, m, s, border_left, left_row,
     border_right, right_row, separator, scale, band_left, band_left_back, band_right,
     band_right_back) = factor
    n = b.size
    banded = band_left.shape[0] == m and m > 0
    if banded:                                             # Ũ^T (D y) = b, both parts
        band.forward_pair(band_left, band_right, b, x)
    else:
        _forward_skyline(lu, ltop, lstart, lgroups, ru, rtop, rstart, rgroups, b, x)
    for i in range(n):                                     # y = D^{-1} (D y) on L and R
        x[i] *= scale[i]
    n_bl = border_left.shape[0]
    n_br = border_right.shape[0]
    for c in range(s):                                     # the separator: U_S^T y_S = t
        acc = b[m + c]
        for r in range(n_bl):
            acc -= border_left[r, c] * x[left_row + r]
        for r in range(n_br):
            acc -= border_right[r, c] * x[n - 1 - (right_row + r)]
        for k in range(c):
            acc -= separator[k, c] * x[m + k]
        x[m + c] = acc / separator[c, c]
    for c in range(s - 1, -1, -1):                         # U_S x_S = y_S
        acc = x[m + c]
        for k in range(c + 1, s):
            acc -= separator[c, k] * x[m + k]
        x[m + c] = acc / separator[c, c]
    for r in range(n_bl):                                  # y -= B x_S on both parts
        acc = 0.0
        for c in range(s):
            acc += border_left[r, c] * x[m + c]
        x[left_row + r] -= acc
    for r in range(n_br):
        acc = 0.0
        for c in range(s):
            acc += border_right[r, c] * x[m + c]
        x[n - 1 - (right_row + r)] -= acc
    for i in range(n):                                     # Ũ x = D^{-1} y (S: scale 1)
        x[i] *= scale[i]
    if banded:
        band.backward_pair(band_left_back, band_right_back, x)
    else:
        _backward_skyline(lu, ltop, lstart, lgroups, ru, rtop, rstart, rgroups, x)


@jitted
def _forward_skyline(lu, ltop, lstart, lgroups, ru, rtop, rstart, rgroups, b, x):
    """U^T y = b on both parts, by skyline columns (a rail node's two columns together), the
    unit factors of L and R (`lu`, `ru`) in the skyline layout (`*top`, `*start`, `*groups`);
    writes y (scaled by D, :func:`solve_twisted`) on L and R into `x`.

    The skyline indices are cast to unsigned integers: numba then drops its negative-index
    wraparound, which took a fifth of the time of these short loops."""
    one = uint64(1)
    last = uint64(b.size - 1)
    n_gl = lgroups.size - 1
    n_gr = rgroups.size - 1
    for t in range(max(n_gl, n_gr)):
        if t < n_gl:
            j = uint64(lgroups[t])
            tj = uint64(ltop[j])
            if lgroups[t + 1] - lgroups[t] == 2:
                b0 = uint64(lstart[j]) - tj
                b1 = uint64(lstart[j + one]) - tj
                s0 = b[j]
                s1 = b[j + one]
                for k in range(tj, j):
                    xk = x[k]
                    s0 -= lu[b0 + k] * xk
                    s1 -= lu[b1 + k] * xk
                x[j] = s0
                x[j + one] = s1 - lu[b1 + j] * s0
            else:
                base = uint64(lstart[j]) - tj
                s_ = b[j]
                for k in range(tj, j):
                    s_ -= lu[base + k] * x[k]
                x[j] = s_
        if t < n_gr:
            j = uint64(rgroups[t])
            tj = uint64(rtop[j])
            if rgroups[t + 1] - rgroups[t] == 2:
                b0 = uint64(rstart[j]) - tj
                b1 = uint64(rstart[j + one]) - tj
                s0 = b[last - j]
                s1 = b[last - j - one]
                for k in range(tj, j):
                    xk = x[last - k]
                    s0 -= ru[b0 + k] * xk
                    s1 -= ru[b1 + k] * xk
                x[last - j] = s0
                x[last - j - one] = s1 - ru[b1 + j] * s0
            else:
                base = uint64(rstart[j]) - tj
                s_ = b[last - j]
                for k in range(tj, j):
                    s_ -= ru[base + k] * x[last - k]
                x[last - j] = s_


@jitted
def _backward_skyline(lu, ltop, lstart, lgroups, ru, rtop, rstart, rgroups, x):
    """Ũ x = D^{-1} y on both parts, in place in `x`, by skyline columns from the separator
    outwards (unsigned indices as in :func:`_forward_skyline`)."""
    one = uint64(1)
    last = uint64(x.size - 1)
    n_gl = lgroups.size - 1
    n_gr = rgroups.size - 1
    for t in range(max(n_gl, n_gr)):
        if t < n_gl:
            g = n_gl - 1 - t
            j = uint64(lgroups[g])
            tj = uint64(ltop[j])
            if lgroups[g + 1] - lgroups[g] == 2:
                b0 = uint64(lstart[j]) - tj
                b1 = uint64(lstart[j + one]) - tj
                x1 = x[j + one]
                x0 = x[j] - lu[b1 + j] * x1
                x[j] = x0
                for k in range(tj, j):
                    x[k] -= lu[b0 + k] * x0 + lu[b1 + k] * x1
            else:
                base = uint64(lstart[j]) - tj
                xj = x[j]
                for k in range(tj, j):
                    x[k] -= lu[base + k] * xj
        if t < n_gr:
            g = n_gr - 1 - t
            j = uint64(rgroups[g])
            tj = uint64(rtop[j])
            if rgroups[g + 1] - rgroups[g] == 2:
                b0 = uint64(rstart[j]) - tj
                b1 = uint64(rstart[j + one]) - tj
                x1 = x[last - j - one]
                x0 = x[last - j] - ru[b1 + j] * x1
                x[last - j] = x0
                for k in range(tj, j):
                    x[last - k] -= ru[b0 + k] * x0 + ru[b1 + k] * x1
            else:
                base = uint64(rstart[j]) - tj
                xj = x[last - j]
                for k in range(tj, j):
                    x[last - k] -= ru[base + k] * xj
