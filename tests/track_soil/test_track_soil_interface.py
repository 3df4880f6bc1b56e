"""Interface boundary elements: flexibility rows against an independent brute-force k_x
integral of the soil's Green's function, the half-size solves against a dense solve, and the
convergence of the footprint stiffness with the mesh."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import simpson

from railvib.soil.green import green_wavenumber
from railvib.soil.layers import Layer, SoilProfile
from railvib.track_soil import interface as itf
from railvib.track_soil.green_table import green_table, reference_wavenumber, soil_damping

SOIL = SoilProfile((Layer(3.0, 150, 300, 1800, 0.04), Layer(7.0, 220, 440, 1900, 0.03),
                    Layer(np.inf, 300, 600, 2000, 0.02)))
HALF_WIDTH = 1.35


def _setup(frequency, n_element):
    k0 = reference_wavenumber(SOIL, frequency)
    grid = itf.interface_grid(k0, half_width=HALF_WIDTH, n_element=n_element,
                              damping=soil_damping(SOIL))
    table = green_table(SOIL, frequency, kappa_max=float(np.max(grid.kx_nodes[:, -1] / k0)))
    return grid, table


def _brute_force_rows(frequency, ky, n_element):
    """F_m = (1/π) ∫_0^K G_zz(√(k_x² + k_y²)) Δ sinc²(k_xΔ/2) cos(k_x mΔ) dk_x by Simpson's
    rule on a uniform grid 1/50 of the damped pole width near the poles and 1/40 of the
    shortest period of the factors beyond, with G evaluated directly (no table)."""
    delta = 2 * HALF_WIDTH / n_element
    k0 = 2 * np.pi * frequency / 150.0
    near = np.linspace(0.0, 2 * k0, int(2 * k0 / (0.02 * 0.5 * k0 / 50)) | 1)
    far = np.linspace(2 * k0, itf.TRUNCATION / delta,
                      int((itf.TRUNCATION / delta) / (2 * np.pi / (n_element * delta) / 40)) | 1)
    rows = []
    for kx in (near, far):
        g = green_wavenumber(SOIL, np.hypot(kx, ky), frequency).zz
        amp = g * delta * np.sinc(kx * delta / (2 * np.pi)) ** 2 / np.pi
        m = np.arange(n_element)
        rows.append(simpson(amp[None, :] * np.cos(np.outer(m * delta, kx)), x=kx, axis=1))
    return rows[0] + rows[1]


@pytest.mark.parametrize(("frequency", "ky", "n_element"),
                         [(8.0, 0.0, 12), (60.0, 0.9, 12), (60.0, 4.0, 12), (60.0, 0.9, 10)])
def test_flexibility_rows_match_a_brute_force_integral(frequency, ky, n_element):
    """n_element 10 is not a multiple of 4: the kernel's last elements take its remainder
    loop."""
    grid, table = _setup(np.array([frequency]), n_element)
    rows = itf.flexibility_rows(table, grid, np.array([0]), np.array([[ky]]))[0, 0]
    reference = _brute_force_rows(frequency, ky, n_element)
    # 1e-5: the grid's rule (1000/Δ truncation, 1e-6) and the table's spline error (~1e-6),
    # far below the 1e-3 accuracy claimed for the mobilities
    np.testing.assert_allclose(rows, reference, rtol=0, atol=1e-5 * abs(reference[0]))


def test_half_size_solves_equal_a_dense_solve_of_the_toeplitz_system():
    n_element = 10
    grid, table = _setup(np.array([40.0]), n_element)
    rows = itf.flexibility_rows(table, grid, np.array([0]), np.array([[0.3, 2.0]]))[0]
    solution = itf.solve_interface(rows, grid)
    i = np.arange(n_element)
    for p in range(2):
        dense = rows[p][np.abs(i[:, None] - i[None, :])]
        t_v = np.linalg.solve(dense, np.ones(n_element))
        t_r = np.linalg.solve(dense, grid.centres)
        # 1e-10: the same linear algebra, split by symmetry; only round-off differs
        np.testing.assert_allclose(solution.traction_vertical[p], t_v, rtol=1e-10)
        np.testing.assert_allclose(solution.traction_rocking[p], t_r, rtol=1e-10)
        assert solution.vertical[p] == pytest.approx(grid.width * t_v.sum(), rel=1e-10)
        assert solution.rocking[p] == pytest.approx(grid.width * (grid.centres @ t_r), rel=1e-10)
    # the symmetric system alone (a symmetric load): the same vertical part, no rocking part
    symmetric = itf.solve_interface(rows, grid, rocking=False)
    np.testing.assert_array_equal(symmetric.vertical, solution.vertical)
    np.testing.assert_array_equal(symmetric.traction_vertical, solution.traction_vertical)
    assert np.all(np.isnan(symmetric.rocking)) and np.all(np.isnan(symmetric.traction_rocking))


def test_footprint_stiffness_converges_with_the_mesh():
    """Refining the mesh changes S_v by less and less, at first order (the tractions of a rigid
    footprint are singular at its edges, so piecewise-constant elements converge as 1/n_e):
    the error of n_e elements is about 0.25/n_e, 1.5 % for the minimum mesh of 16."""
    frequency = np.array([100.0])
    values = []
    sizes = (8, 16, 32, 64)
    for n_element in sizes:
        grid, table = _setup(frequency, n_element)
        rows = itf.flexibility_rows(table, grid, np.array([0]), np.array([[1.0]]))[0]
        values.append(itf.solve_interface(rows, grid).vertical[0])
    values = np.array(values)
    change = np.abs(np.diff(values)) / abs(values[-1])
    assert np.all(change[1:] < change[:-1])          # monotone convergence
    order = np.log2(change[:-1] / change[1:])
    assert np.all(order > 0.8)                       # at least first order
    # error of mesh n ≈ change(n → 2n) / (1 - 2^-p) (Richardson); 0.25/n_e with margin 20 %
    error = change / (1 - 2.0 ** -order[-1])
    np.testing.assert_array_less(error[1:], 1.2 * 0.25 / np.array(sizes[1:-1]))
    assert itf.element_count(HALF_WIDTH, 100.0) == itf.MIN_ELEMENTS   # never coarser
