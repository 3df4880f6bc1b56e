r"""The compiled time loop of the vehicle/track interaction (Newmark, Newton on the contact).

Both the track and the vehicle are integrated with Newmark's average acceleration rule
(:math:`\beta = 1/4`, :math:`\gamma = 1/2`: second order, unconditionally stable, no numerical
damping). Track (linear, constant matrices):

.. math:: A\,u_{n+1} = p_n + \sum_i N_i F_i, \quad A = K + \tfrac{2}{\Delta t} C
          + \tfrac{4}{\Delta t^2} M,\quad p_n = M(\tfrac{4}{\Delta t^2}u_n + \tfrac4{\Delta t}
          \dot u_n + \ddot u_n) + C(\tfrac2{\Delta t} u_n + \dot u_n),

with A factored once (Cholesky). Writing
:math:`u_{n+1} = A^{-1}p_n + A^{-1}\sum N_i F_i`, the rail displacement under wheel i is
:math:`z_i = N_i^T A^{-1} p_n + \sum_j G_{ij} F_j` with the dynamic compliance
:math:`G_{ij} = N_i^T A^{-1} N_j`, read from the rows of :math:`A^{-1}` at the rail degrees of
freedom (computed once); the same rows add the response to the converged forces. Those rows
fall off within a few metres of their dof, so they are kept in windows of consecutive dofs
(:mod:`railvib.dynamics.compliance`: the entries dropped are below 1e-18 of each row's peak,
the results are those of the full rows to round-off). Each step costs one product
:math:`M x + C y` over the true nonzeros of both matrices
(:mod:`railvib._linalg.symmetric`), one solve of the twisted factor of A
(:mod:`railvib._linalg.twisted`: the left and right halves of the track substituted side by
side, the columns of a rail node in pairs), and
``4 n_wheel`` window updates; nothing is allocated inside the loop, and the history vectors of
the next step are formed in the same pass as the Newmark update.

Vehicle (nonlinear, compiled by :mod:`railvib.vehicle`): :math:`M_v(q)\ddot q = f(q, \dot q,
F)`. The unknowns of each step, the vehicle accelerations and the contact forces, solve

.. math:: M_v(q)\ddot q - f = 0, \qquad F_i - K_{Hz}\langle\delta_i\rangle^{3/2} = 0,
          \qquad \delta_i = z^w_i(q) - z^0_i - z_i + r_i(y_i),

by Newton's method with the exact Hertz slope and the vehicle's tangent matrices fixed at their
static values: :math:`M_{eff} = M + \gamma\Delta t C + \beta\Delta t^2 K`, and the contact
jacobian :math:`W_0` at the start (a wheel's height moves with the vehicle's coordinates
through cosines of its small rotations, so W changes by their square; the residuals use the
exact contact positions, so only the convergence rate, not the solution, depends on it, and
the Newton iterations per step are reported). Eliminating the accelerations leaves an ``n_wheel``
system per iteration, whose product :math:`W_0 M_{eff}^{-1} B` is formed once:

.. math:: [I + H'(G - \beta\Delta t^2 W_0 M_{eff}^{-1} B)]\,\Delta F = -R_2
          - H'\beta\Delta t^2 W_0 M_{eff}^{-1} R_1,\qquad
          \Delta\ddot q = M_{eff}^{-1}(B\,\Delta F - R_1).

Notation
--------
=====  ===============  ====================================================  =========
u      track_state      track degrees of freedom, z down                      m, rad
q      coordinates      vehicle coordinates                                   m, rad
F      force            contact force per wheel, compression > 0              N
δ      compression      contact compression                                   m
r      irregularity     growth of the compression from defects                m
z^w    position         wheel contact point height (vehicle), z down          m
z^0    reference        contact point height on the rigid level rail          m
N      shape            consistent load vector of the contact point           -, m
G      compliance       dynamic compliance of the rail at the contacts        m/N
A⁻¹_r  rail_window      rows of A^{-1} at the rail dofs, in windows           m/N, 1/N
W      jacobian         d z^w / d q (W_0: at the start)                       -
B      force_jacobian   d f / d F                                             -
H'     slope            dF/dδ of the Hertz law                                N/m
=====  ===============  ====================================================  =========
"""

from __future__ import annotations

import numpy as np
from numba import types, uint64

from railvib._jit import jitted
from railvib._linalg.symmetric import multiply_pair
from railvib._linalg.twisted import solve_twisted
from railvib.contact.hertz import hertz_force_and_slope
from railvib.track.beam import shape_functions

BETA, GAMMA = 0.25, 0.5
"""Newmark parameters of the average acceleration rule."""

_A1, _A2 = types.float64[::1], types.float64[:, ::1]
MASS_AND_FORCE = types.FunctionType(types.void(_A1, _A1, _A1, _A1, _A1, _A2, _A1))
WHEEL_CONTACT = types.FunctionType(types.void(_A1, _A1, _A1, _A1, _A1, _A2))
"""First-class function types of the vehicle's compiled functions: the loop takes them as
arguments without losing numba's disk cache."""


@jitted
def _solve_small(S, b, n):
    """Solve S x = b (n x n) in place by Gaussian elimination with partial pivoting; b -> x."""
    for k in range(n):
        p = k
        for i in range(k + 1, n):
            if abs(S[i, k]) > abs(S[p, k]):
                p = i
        if p != k:
            for j in range(n):
                S[k, j], S[p, j] = S[p, j], S[k, j]
            b[k], b[p] = b[p], b[k]
        for i in range(k + 1, n):
            f = S[i, k] / S[k, k]
            for j in range(k, n):
                S[i, j] -= f * S[k, j]
            b[i] -= f * b[k]
    for k in range(n - 1, -1, -1):
        s = b[k]
        for j in range(k + 1, n):
            s -= S[k, j] * b[j]
        b[k] = s / S[k, k]


@jitted
def _locate(y, y0, h, n_element):
    s = (y - y0) / h
    e = int(np.floor(s))
    if e < 0:
        e = 0
    if e > n_element - 1:
        e = n_element - 1
    return e, min(max(s - e, 0.0), 1.0)


_I1, _I2, _F, _I = types.int64[::1], types.int64[:, ::1], types.float64, types.int64
SIGNATURE = types.int64(
    MASS_AND_FORCE, WHEEL_CONTACT, _A1, _A1,
    _A1, _A1, _A1, _A2, _A2, _A1,
    _A1, _I1, _I1, _I1, _A1, _I1, _I1, _I1, _I, _I, _A2, _I, _A2, _I, _A2, _A1,
    _A2, _A2, _A2, _A2,
    _I1, _I1, _A1, _A1, _A1, _A1, _I2, _F, _F,
    _A1, _A1, _A1, _A2, _I1, _I1,
    _A1, _A2, _F, _F,
    _A1, _F, _F, _I, _A1,
    _I2, _A2, _F, _I,
    _A2, _A2, _A2, _A2, _I1, types.float64[:, :, ::1])
"""Explicit signature of :func:`integrate`: with the vehicle functions typed as first-class
functions, numba caches the compiled loop on disk like any other."""


@jitted(SIGNATURE)
def integrate(mass_and_force, wheel_contact, params, laws,
              q, qdot, qddot, effective_inverse, force_jacobian, reference,
              lu, ltop, lstart, lgroups, ru, rtop, rstart, rgroups, n_left, n_separator,
              border_left, left_row, border_right, right_row, separator, twisted_scale,
              band_left, band_left_back, band_right, band_right_back,
              column_start, row_index, mass_upper, damping_upper,
              mass_diagonal, damping_diagonal, element_dofs, element_length, y_track,
              u, udot, uddot, rail_window, window_start, rail_index,
              hertz, irregularity, grid_start, grid_spacing,
              wheel_start, speed, dt, n_step, force,
              record_dofs, record_coefficients, tolerance, max_iterations,
              out_force, out_wheel, out_rail, out_irregularity, out_iterations, out_records):
    """Integrate `n_step` steps of `dt` [s] from the state given (updated in place).

    Returns the number of steps whose Newton iterations did not converge. Outputs, column
    ``n`` at time ``n dt`` (column 0 is the start): ``out_force`` (n_wheel, n_step + 1) [N],
    ``out_wheel`` and ``out_rail`` (wheel and rail displacement at the contact, z down [m]),
    ``out_irregularity`` [m], ``out_iterations`` (n_step + 1,), ``out_records`` (n_record, 3,
    n_step + 1) [N]: pad, ballast and base force of the recorded sleepers, whose (rail w,
    sleeper, foundation) dofs are `record_dofs` and whose (k_p, d_p, k_b, d_b, k_f, d_f) are
    `record_coefficients`.
    """
    n_v, n_w, n = q.size, force.size, u.size
    n_element = element_dofs.shape[0]
    c0, c1, c2 = 4.0 / dt**2, 2.0 / dt, 4.0 / dt
    bdt2, gdt = BETA * dt * dt, GAMMA * dt
    n_grid = irregularity.shape[1]
    x = np.empty(n)
    yv = np.empty(n)
    p = np.empty(n)
    unew = np.empty(n)
    width = rail_window.shape[1]
    shapes = np.empty((n_w, 4))
    dofs = np.empty((n_w, 4), dtype=np.int64)
    zfree = np.empty(n_w)
    G = np.empty((n_w, n_w))
    r = np.empty(n_w)
    q_star = np.empty(n_v)
    v_star = np.empty(n_v)
    q1 = np.empty(n_v)
    v1 = np.empty(n_v)
    a1 = qddot.copy()
    Mv = np.empty((n_v, n_v))
    fv = np.empty(n_v)
    R1 = np.empty(n_v)
    tmp = np.empty(n_v)
    pos = np.empty(n_w)
    vel = np.empty(n_w)
    W = np.empty((n_w, n_v))
    P = effective_inverse @ force_jacobian                  # (n_v, n_w)
    W0 = np.empty((n_w, n_v))
    wheel_contact(q, qdot, params, pos, vel, W0)
    WP = W0 @ P                                             # (n_w, n_w), fixed
    S = np.empty((n_w, n_w))
    rhs = np.empty(n_w)
    slope = np.empty(n_w)
    scale = max(np.max(np.abs(force)), 1.0)
    failures = 0
    n_rec = record_dofs.shape[0]
    for j in range(n):
        x[j] = c0 * u[j] + c2 * udot[j] + uddot[j]
        yv[j] = c1 * u[j] + udot[j]

    for step in range(n_step + 1):
        t = step * dt
        # -- where the wheels are: shape functions, irregularity ---------------------------
        for i in range(n_w):
            yi = wheel_start[i] + speed * t
            e, xi = _locate(yi, y_track, element_length, n_element)
            shape_functions(xi, element_length, shapes[i])
            for a in range(4):
                dofs[i, a] = element_dofs[e, a]
            s = (yi - grid_start) / grid_spacing
            k = min(max(int(np.floor(s)), 0), n_grid - 2)
            w = min(max(s - k, 0.0), 1.0)
            r[i] = (1.0 - w) * irregularity[i, k] + w * irregularity[i, k + 1]
        if step > 0:
            # -- track history and free response ------------------------------------------
            multiply_pair(column_start, row_index, mass_upper, damping_upper, mass_diagonal,
                          damping_diagonal, x, yv, p)
            solve_twisted(lu, ltop, lstart, lgroups, ru, rtop, rstart, rgroups, n_left,
                          n_separator, border_left, left_row, border_right, right_row,
                          separator, twisted_scale, band_left, band_left_back, band_right,
                          band_right_back, p, unew)           # the free response
            for i in range(n_w):
                s = 0.0
                for a in range(4):
                    s += shapes[i, a] * unew[dofs[i, a]]
                zfree[i] = s
                for j in range(i, n_w):                       # G is symmetric
                    s = 0.0
                    for a in range(4):
                        ra = uint64(rail_index[dofs[i, a]])
                        w0 = window_start[ra]
                        for b in range(4):
                            k = dofs[j, b] - w0
                            if 0 <= k < width:
                                s += shapes[i, a] * shapes[j, b] * rail_window[ra, uint64(k)]
                    G[i, j] = s
                    G[j, i] = s
            # -- vehicle predictor and Newton iterations ----------------------------------
            for j in range(n_v):
                q_star[j] = q[j] + dt * qdot[j] + bdt2 * qddot[j]
                v_star[j] = qdot[j] + gdt * qddot[j]
                a1[j] = qddot[j]
            converged = False
            iteration = 0
            while iteration < max_iterations:
                iteration += 1
                for j in range(n_v):
                    q1[j] = q_star[j] + bdt2 * a1[j]
                    v1[j] = v_star[j] + gdt * a1[j]
                mass_and_force(q1, v1, force, params, laws, Mv, fv)
                wheel_contact(q1, v1, params, pos, vel, W)
                for j in range(n_v):
                    s = -fv[j]
                    for k in range(n_v):
                        s += Mv[j, k] * a1[k]
                    R1[j] = s
                for j in range(n_v):
                    s = 0.0
                    for k in range(n_v):
                        s += effective_inverse[j, k] * R1[k]
                    tmp[j] = s
                for i in range(n_w):
                    delta = pos[i] - reference[i] - zfree[i] + r[i]
                    for j in range(n_w):
                        delta -= G[i, j] * force[j]
                    h, h_slope = hertz_force_and_slope(delta, hertz[i])
                    slope[i] = h_slope
                    s = 0.0
                    for k in range(n_v):
                        s += W0[i, k] * tmp[k]
                    rhs[i] = -(force[i] - h) - slope[i] * bdt2 * s
                for i in range(n_w):
                    for j in range(n_w):
                        S[i, j] = slope[i] * (G[i, j] - bdt2 * WP[i, j])
                    S[i, i] += 1.0
                _solve_small(S, rhs, n_w)
                change_f = 0.0
                for i in range(n_w):
                    force[i] += rhs[i]
                    change_f = max(change_f, abs(rhs[i]))
                change_q = 0.0
                for j in range(n_v):
                    s = -tmp[j]
                    for k in range(n_w):
                        s += P[j, k] * rhs[k]
                    a1[j] += s
                    change_q = max(change_q, abs(s) * bdt2)
                if change_f <= tolerance * scale and change_q <= 1e-14:
                    converged = True
                    break
            if not converged:
                failures += 1
            out_iterations[step] = iteration
            # -- track update with the converged forces -----------------------------------
            for i in range(n_w):
                for a in range(4):
                    row = uint64(rail_index[dofs[i, a]])
                    c = shapes[i, a] * force[i]
                    w0 = uint64(window_start[row])
                    for k in range(uint64(width)):             # unsigned: no wraparound
                        unew[w0 + k] += c * rail_window[row, k]
            for j in range(n):
                du = unew[j] - u[j]
                a_new = c0 * du - c2 * udot[j] - uddot[j]
                udot[j] = c1 * du - udot[j]
                uddot[j] = a_new
                u[j] = unew[j]
                x[j] = c0 * unew[j] + c2 * udot[j] + a_new          # history of the next step
                yv[j] = c1 * unew[j] + udot[j]
            for j in range(n_v):
                q[j] = q_star[j] + bdt2 * a1[j]
                qdot[j] = v_star[j] + gdt * a1[j]
                qddot[j] = a1[j]
        # -- record -------------------------------------------------------------------------
        wheel_contact(q, qdot, params, pos, vel, W)
        for i in range(n_w):
            s = 0.0
            for a in range(4):
                s += shapes[i, a] * u[dofs[i, a]]
            out_force[i, step] = force[i]
            out_wheel[i, step] = pos[i] - reference[i]
            out_rail[i, step] = s
            out_irregularity[i, step] = r[i]
        for m in range(n_rec):
            w, sl, fd = record_dofs[m, 0], record_dofs[m, 1], record_dofs[m, 2]
            c = record_coefficients[m]
            out_records[m, 0, step] = c[0] * (u[w] - u[sl]) + c[1] * (udot[w] - udot[sl])
            out_records[m, 1, step] = c[2] * (u[sl] - u[fd]) + c[3] * (udot[sl] - udot[fd])
            out_records[m, 2, step] = c[4] * u[fd] + c[5] * udot[fd]
    return failures
