"""Green's-function tables: the row evaluation used inside the k_x integrals (interval walk
along a row of nodes, cubic in real arithmetic) against the single-value lookup and against
scipy's evaluation of the same spline."""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline

from railvib.soil.green import green_wavenumber
from railvib.soil.layers import Layer, SoilProfile
from railvib.track_soil.green_table import (
    green_table,
    kappa_grid,
    reference_wavenumber,
    row_intervals,
    spline_row,
    table_interval,
)

SOIL = SoilProfile((Layer(3.0, 150, 300, 1800, 0.04), Layer(np.inf, 300, 600, 2000, 0.02)))
KAPPA_MAX = 50.0


def _rows():
    """A nondecreasing row (as the k_x nodes at one k_y) and a shuffled one, both spanning the
    uniform part, the geometric part and beyond the table's end, with the nodes themselves."""
    kappa, _, _ = kappa_grid(SOIL, KAPPA_MAX)
    rng = np.random.default_rng(3)
    row = np.sort(np.concatenate([rng.uniform(0.0, 1.3, 300), rng.uniform(1.3, 1.2 * kappa[-1], 300),
                                  kappa[::7]]))
    return row, rng.permutation(row)


def test_row_intervals_hold_each_value_and_equal_the_single_value_lookup():
    kappa, step, n_uniform = kappa_grid(SOIL, KAPPA_MAX)
    for row in _rows():
        index = np.empty(row.size, dtype=np.int64)
        row_intervals(kappa, step, n_uniform, row, index)
        single = np.array([table_interval(kappa, step, n_uniform, x) for x in row])
        beyond = row >= kappa[-1]
        np.testing.assert_array_equal(index == -1, beyond)
        inside = index[~beyond]
        # the interval holds the value: nodes[i] <= κ < nodes[i+1] (to one rounding of κ/step)
        slack = 1e-12 * kappa[-1]
        assert np.all(kappa[inside] <= row[~beyond] + slack)
        assert np.all(row[~beyond] < kappa[inside + 1] + slack)
        np.testing.assert_array_equal(index, single)


def test_spline_row_equals_scipys_evaluation_of_the_same_spline():
    frequency = np.array([20.0, 90.0])
    table = green_table(SOIL, frequency, kappa_max=KAPPA_MAX, tables=(("zz", 0.0), ("rz", 1.0)))
    k0 = reference_wavenumber(SOIL, frequency)
    row, _ = _rows()
    index = np.empty(row.size, dtype=np.int64)
    row_intervals(table.kappa, table.step, table.n_uniform, row, index)
    scale = 1.0 / (1.0 + row)
    for i_table, (component, depth) in enumerate((("zz", 0.0), ("rz", 1.0))):
        for i_freq in range(frequency.size):
            k = table.kappa * k0[i_freq]
            h = getattr(green_wavenumber(SOIL, k, frequency[i_freq], receiver_depth=depth),
                        component) * k
            reference = np.where(row < table.kappa[-1],
                                 CubicSpline(table.kappa, h)(np.minimum(row, table.kappa[-1])),
                                 h[-1]) * scale
            out_re, out_im = np.empty(row.size), np.empty(row.size)
            spline_row(table.coefficients, table.end_value, table.kappa, i_table, i_freq, index,
                       row, scale, out_re, out_im)
            # 1e-12: the same cubic in another order of operations (round-off only)
            np.testing.assert_allclose(out_re + 1j * out_im, reference, rtol=0,
                                       atol=1e-12 * np.abs(reference).max())
