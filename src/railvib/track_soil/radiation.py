r"""The radiated field: displacements at receivers from the interface tractions, per k_y.

With the tractions t_j(k_y) on the footprint elements, the load transform is
:math:`\tilde P(k_x, k_y) = \sum_j t_j \hat N_j(k_x)` and the displacement at a receiver
(x_r, z_r) in the (x, k_y) domain is

.. math:: \tilde u_c(x_r, k_y) = \frac{1}{2\pi}\int \tilde G_{cz}(k_x, k_y, z_r)\,
          \tilde P(k_x, k_y)\, e^{-ik_x x_r}\, dk_x ,

with :math:`\tilde G_{zz}`, :math:`\tilde G_{xz} = \tilde G_{rz} k_x/k_r`,
:math:`\tilde G_{yz} = \tilde G_{rz} k_y/k_r` (the integral representation of paper eq. 8 for
tractions on a flat surface). The k_x panels are those of the interface band on [0, 1.3 k_0],
then geometric panels (ratio 1.5, where G changes on the scale of k) and uniform panels no
wider than 2/b (so that the element phases e^{ik_x x_j}, |x_j| < b, are
resolved by the 8-point rule) up to K = max(2.6 k_0, 20/D), D the smallest clearance of a
receiver from the footprint (horizontal distance to its edge or depth); the factor
e^{−ik_x x_r} is integrated exactly (Filon–Gauss), so far receivers cost no more nodes.
One compiled kernel does it all per (frequency, k_y) pair (one pair per thread): the load
transform from tabulated 2cos(k_x x_j), 2sin(k_x x_j), the Green's functions of each receiver
depth (evaluated once per node), the sums over the nodes and the tail terms.

Beyond K the integrand is not negligible in the quasi-static range (G ~ 1/k does not decay and
the footprint's transform decays slowly): writing the load transform by element edges ξ_e,
:math:`\tilde P = (ik_x)^{-1}\sum_e c_e e^{ik_x\xi_e}` (c_e = t_{e−1} − t_e), the tail
:math:`\int_K^\infty a(k) e^{ikd} dk = -a(K) e^{iKd}/(id) + O(a/(K d^2))` is added by its
two endpoint terms, :math:`e^{iKd}[-a/(id) + a'/(id)^2]`; with K |d| ≥ 20 the neglected
term is 1.5 % of the tail at most (a ∝ k^{-2}: relative 3!/(K d)²), and the tail a small part.

Notation
--------
=====  ============  ==============================================  =======
x_r    receivers     receiver abscissa from the track centre line     m
z_r    -             receiver depth                                   m
D      clearance     distance of a receiver from the footprint         m
=====  ============  ==============================================  =======
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba as nb
import numpy as np

from railvib.track_soil import interface
from railvib.track_soil.green_table import (
    KAPPA_SPLIT,
    MIN_DAMPING,
    GreenTable,
    spline_value,
    table_interval,
)
from railvib.track_soil.quadrature import filon_weights, gauss_panels

__all__ = ["ReceiverGrid", "radiated_field", "receiver_grid"]

CLEARANCE_FACTOR = 20.0
_STEP = 1e-3  # relative step of the derivative of the tail amplitude
"""The k_x integral of the radiated field runs to CLEARANCE_FACTOR / D at least."""


class ReceiverGrid(NamedTuple):
    """The k_x grid of the radiated field and its factors.

    kx_nodes (n_frequency, n_node) [rad/m]; centres of the elements (n_e,) [m]; kx_end, the
    end K of the grid (n_frequency, 1) [rad/m]; edge_distance d = ξ_e − x_r (element edge minus
    receiver, 1 where d = 0), shape (n_e + 1, n_receiver) [m]; edge_factor e^{iKd}/(id),
    shape (n_frequency, n_e + 1, n_receiver) [1/m]; element_factor Δ sinc(k_xΔ/2) (shape of
    the nodes) [m]; weight_even, weight_odd: Re(W⁻ + W⁺) and Im(W⁻ − W⁺) of the Filon weights
    W∓ of e^{∓ik_x x_r} (W⁻ = conj W⁺), shape (n_frequency, n_node, n_receiver) [rad/m];
    phase_cos, phase_sin: 2 cos(k_x x_j) and 2 sin(k_x x_j) for the centres x_j of the left
    half of the mesh, shape (n_frequency, n_node, n_e/2); edge_factor_2 = edge_factor / (id),
    same shape as edge_factor [1/m²].
    """

    kx_nodes: np.ndarray
    centres: np.ndarray
    kx_end: np.ndarray
    edge_distance: np.ndarray
    edge_factor: np.ndarray
    element_factor: np.ndarray
    weight_even: np.ndarray
    weight_odd: np.ndarray
    phase_cos: np.ndarray
    phase_sin: np.ndarray
    edge_factor_2: np.ndarray


def receiver_grid(reference_wavenumber, receiver_x, *, half_width: float, n_element: int,
                  clearance: float, damping: float) -> ReceiverGrid:
    """The k_x grid of the radiated field (see the module docstring)."""
    k0 = np.asarray(reference_wavenumber, float)
    beta = max(damping, MIN_DAMPING)
    n_band = math.ceil(KAPPA_SPLIT / (interface.BAND_PANEL_WIDTH * beta))
    width = 2.0 / half_width
    rows = []
    for k_ref in k0:
        band = np.linspace(0.0, KAPPA_SPLIT * k_ref, n_band + 1)
        k_end = max(2.0 * KAPPA_SPLIT * k_ref, CLEARANCE_FACTOR / clearance)
        # geometric (ratio 1.5) while narrower than 2/b, then uniform: G varies on the scale
        # of k itself above the band, the element phases on the scale 1/b
        k_geo = min(max(2.0 * width, band[-1]), k_end)
        n_geo = max(1, math.ceil(math.log(k_geo / band[-1]) / math.log(1.5)))
        geo = band[-1] * (k_geo / band[-1]) ** (np.arange(1, n_geo + 1) / n_geo)
        n_rest = math.ceil((k_end - k_geo) / width)
        rest = np.linspace(k_geo, k_end, n_rest + 1)[1:] if n_rest > 0 else np.zeros(0)
        rows.append(np.concatenate([band, geo, rest]))
    n_edge = max(len(r) for r in rows)
    edges = np.array([np.pad(r, (0, n_edge - len(r)), mode="edge") for r in rows])
    nodes, _ = gauss_panels(edges)
    delta = 2.0 * half_width / n_element
    x0 = -half_width + 0.5 * delta
    x = np.asarray(receiver_x, float)
    k_end = edges[:, -1:]
    d = (-half_width + delta * np.arange(n_element + 1))[:, None] - x[None, :]
    # an edge right above a receiver at depth: its tail decays as e^{-Kz} < e^{-40}, drop it
    safe = np.where(np.abs(d) > 1e-9, d, 1.0)
    edge_factor = np.where(np.abs(d) > 1e-9,
                           np.exp(1j * k_end[:, :, None] * safe) / (1j * safe), 0.0)
    minus = filon_weights(edges, -x).transpose(0, 2, 1)
    plus = filon_weights(edges, x).transpose(0, 2, 1)
    centres = x0 + delta * np.arange(n_element)
    phase = nodes[:, :, None] * centres[None, None, : n_element // 2]
    return ReceiverGrid(
        kx_nodes=nodes, centres=centres,
        kx_end=np.ascontiguousarray(k_end), edge_distance=safe,
        edge_factor=edge_factor,
        element_factor=delta * np.sinc(nodes * delta / (2.0 * np.pi)),
        weight_even=np.ascontiguousarray((minus + plus).real),
        weight_odd=np.ascontiguousarray((minus - plus).imag),
        phase_cos=np.ascontiguousarray(2.0 * np.cos(phase)),
        phase_sin=np.ascontiguousarray(2.0 * np.sin(phase)),
        edge_factor_2=np.ascontiguousarray(edge_factor / (1j * safe[None])))


def radiated_field(table: GreenTable, grid: ReceiverGrid, receiver_tables, freq_index, ky,
                   tractions) -> np.ndarray:
    """Displacements ũ(x_r, k_y) at the receivers for a chunk of frequencies.

    Parameters
    ----------
    table, grid
        Green's-function tables and the receiver k_x grid.
    receiver_tables : int array, shape (n_receiver, 2)
        Table indices (G_zz, G_rz) at each receiver's depth.
    freq_index : int array, shape (n_chunk,)
    ky : array, shape (n_chunk, n_pair) [rad/m]
    tractions : complex array, shape (n_chunk, n_pair, n_e) [N/m² per unit force, k_y domain]

    Returns
    -------
    ndarray
        Complex, shape (n_chunk, n_pair, n_receiver, 3) [m²/N] (x, y, z components).
    """
    fi = np.ascontiguousarray(freq_index, dtype=np.int64)
    ky = np.ascontiguousarray(ky, dtype=float)
    depth_tables, depth_index = np.unique(np.asarray(receiver_tables, dtype=np.int64), axis=0,
                                          return_inverse=True)
    out = np.empty((*ky.shape, depth_index.size, 3), dtype=complex)
    _field_kernel(table.coefficients, table.end_value, table.kappa, table.step, table.n_uniform,
                  table.reference_wavenumber, np.ascontiguousarray(depth_tables),
                  np.ascontiguousarray(depth_index.ravel(), dtype=np.int64), fi, ky,
                  np.ascontiguousarray(tractions, dtype=complex), grid.kx_nodes,
                  grid.element_factor, grid.phase_cos, grid.phase_sin, grid.weight_even,
                  grid.weight_odd, grid.kx_end, grid.edge_factor, grid.edge_factor_2, out)
    return out


@nb.njit(cache=True, inline="always")
def _green_pair(coefficients, end_value, kappa_nodes, step, n_uniform, i_zz, i_rz, f, k_r, k0):
    """(G_zz, G_rz / k_r) at k_r: H_zz/k_r and H_rz/k_r² [m³/N, m²/N]."""
    kappa = k_r / k0
    i_k = table_interval(kappa_nodes, step, n_uniform, kappa)
    g_zz = spline_value(coefficients, end_value, kappa_nodes, i_zz, f, i_k, kappa) / k_r
    g_rz = spline_value(coefficients, end_value, kappa_nodes, i_rz, f, i_k, kappa) / (k_r * k_r)
    return g_zz, g_rz


@nb.njit(cache=True, parallel=True)
def _field_kernel(coefficients, end_value, kappa_nodes, step, n_uniform, reference,
                  depth_tables, depth_index, freq_index, ky, tractions, kx_nodes,
                  element_factor, phase_cos, phase_sin, weight_even, weight_odd, kx_end,
                  edge_factor, edge_factor_2, out):
    """``out[q, p, r, c]``: the k_x integral of the module docstring, per (frequency, k_y) pair:
    load transform P(±k_x) from the symmetric and antisymmetric halves of the tractions,
    Σ_n [W⁻ G_c(k_x) P(k_x) + W⁺ G_c(−k_x) P(−k_x)], and the tail beyond K by its two endpoint
    terms; G_x(−k) = −G_x(k), G_y and G_z even."""
    n_q, n_p = ky.shape
    n_node = kx_nodes.shape[1]
    n_e = tractions.shape[2]
    half = n_e // 2
    n_depth = depth_tables.shape[0]
    n_rec = depth_index.shape[0]
    for qp in nb.prange(n_q * n_p):
        q = qp // n_p
        p = qp % n_p
        f = freq_index[q]
        k0 = reference[f]
        kyv = ky[q, p]
        t = tractions[q, p]
        sym = np.empty(half, dtype=np.complex128)
        anti = np.empty(half, dtype=np.complex128)
        has_anti = False
        for j in range(half):
            sym[j] = 0.5 * (t[j] + t[n_e - 1 - j])
            anti[j] = 0.5 * (t[j] - t[n_e - 1 - j])
            if anti[j] != 0:
                has_anti = True
        acc = np.zeros((n_rec, 3), dtype=np.complex128)
        g_zz_c = np.empty(n_depth, dtype=np.complex128)
        g_rz_c = np.empty(n_depth, dtype=np.complex128)
        for n in range(n_node):
            kx = kx_nodes[f, n]
            # P(±k_x) = F (P_s ± i Q_a): symmetric and antisymmetric parts of the transform
            p_sym = 0j
            q_anti = 0j
            for j in range(half):
                p_sym += sym[j] * phase_cos[f, n, j]
            if has_anti:
                for j in range(half):
                    q_anti += anti[j] * phase_sin[f, n, j]
            p_sym *= element_factor[f, n]
            q_anti *= element_factor[f, n]
            k_r = math.hypot(kx, kyv)
            for d in range(n_depth):
                gz, gr = _green_pair(coefficients, end_value, kappa_nodes, step, n_uniform,
                                     depth_tables[d, 0], depth_tables[d, 1], f, k_r, k0)
                g_zz_c[d] = gz
                g_rz_c[d] = gr
            # with W⁻ = conj(W⁺): W⁻P(k) + W⁺P(−k) = C P_s − D Q_a and
            # W⁻P(k) − W⁺P(−k) = i (D P_s + C Q_a), C = Re(W⁻ + W⁺), D = Im(W⁻ − W⁺)
            for r in range(n_rec):
                d = depth_index[r]
                c_w = weight_even[f, n, r]
                d_w = weight_odd[f, n, r]
                even = c_w * p_sym - d_w * q_anti
                odd = d_w * p_sym + c_w * q_anti
                gr = g_rz_c[d]
                acc[r, 0] += gr * kx * odd
                acc[r, 1] += gr * even
                acc[r, 2] += g_zz_c[d] * even
        for r in range(n_rec):
            acc[r, 0] *= 1j
            acc[r, 1] *= kyv
        # the tail beyond K: edge coefficients c_e = t_{e-1} - t_e (t_{-1} = t_{n_e} = 0)
        k_end = kx_end[f, 0]
        amp = np.empty((3, 3), dtype=np.complex128)                   # (point, component)
        for r in range(n_rec):
            plus1 = 0j
            minus1 = 0j
            plus2 = 0j
            minus2 = 0j
            for e in range(n_e + 1):
                c = (t[e - 1] if e > 0 else 0j) - (t[e] if e < n_e else 0j)
                e1 = edge_factor[f, e, r]
                e2 = edge_factor_2[f, e, r]
                plus1 += c * e1
                minus1 += c * e1.conjugate()
                plus2 += c * e2
                minus2 += c * e2.conjugate()
            d = depth_index[r]
            for i_point in range(3):
                if i_point == 1:
                    k = k_end * (1.0 - _STEP)
                elif i_point == 2:
                    k = k_end * (1.0 + _STEP)
                else:
                    k = k_end
                k_r = math.hypot(k, kyv)
                gz, gr = _green_pair(coefficients, end_value, kappa_nodes, step, n_uniform,
                                     depth_tables[d, 0], depth_tables[d, 1], f, k_r, k0)
                amp[i_point, 0] = gr * k / (1j * k)
                amp[i_point, 1] = gr * kyv / (1j * k)
                amp[i_point, 2] = gz / (1j * k)
            for c in range(3):
                parity = -1.0 if c == 0 else 1.0
                a = amp[0, c]
                da = (amp[2, c] - amp[1, c]) / (2.0 * _STEP * k_end)
                acc[r, c] += -a * (plus1 - parity * minus1) + da * (plus2 - parity * minus2)
        for r in range(n_rec):
            for c in range(3):
                out[q, p, r, c] = acc[r, c] / (2.0 * np.pi)
