r"""Layer and halfspace stiffness matrices (direct stiffness method), compiled with numba.

The method of Kausel & Roësset (1981, BSSA 71(6)) in a numerically stable form. For one plane
wave component :math:`e^{i(\omega t - k x)}` (railvib's conventions: :math:`e^{+i\omega t}`,
fields :math:`\propto e^{-i k x}`, z down) the P-SV motion in a layer is described by the
*modified* displacement vector :math:`(u_x, i u_z)` and the modified nodal force
:math:`(p_x, i p_z)`; the layer stiffness :math:`\mathbf K` (4x4, two nodes) relates them and is
symmetric (reciprocity). SH motion :math:`u_y` has a 2x2 stiffness.

Stable construction
-------------------
:math:`\mathbf K = \mathbf T \mathbf D^{-1}`, where the columns of :math:`\mathbf D` and
:math:`\mathbf T` are the nodal displacements and forces of a basis of the four solutions of the
layer. The stiffness does not depend on the basis, so the basis is chosen for stability:

* only decaying exponentials :math:`e^{-\nu \zeta}` (down-going, from the top) and
  :math:`e^{-\nu (h-\zeta)}` (up-going, from the bottom) with :math:`\Re\nu \ge 0` appear, so
  nothing overflows for any :math:`k h` (1e4 and beyond: the exponentials underflow to 0);
* the S solution is replaced by the divided difference (S − P)/(ν_s − ν_p), written with the
  factor :math:`\omega^2` cancelled analytically, which stays regular in the static limit
  ω → 0 where the P and S solutions coincide (:math:`\nu_p = \nu_s = k`);
* the layer is split into its parts symmetric and antisymmetric about the mid-plane (two 2x2
  inversions instead of one 4x4); the antisymmetric P column is divided by ν_p so that it stays
  regular when ν_p → 0, and :math:`1 - e^{-x}` is evaluated without cancellation.

The limit k → 0 (ω > 0) is regular in this basis. The point k = 0, ω = 0 (a rigid-body motion)
is singular and excluded by the callers.

Cost
----
These kernels run once per layer and (k, ω) point, so they are written for speed without
changing the result beyond round-off: the stiffnesses are symmetric, so only three entries of
each 2x2 part are formed (the two off-diagonal formulas are averaged); for a thick layer the
symmetric and antisymmetric parts come from (T0 ± T1)(D0 ± D1)^{-1} and their difference from
2 (T1 − K_s D1)(D0 − D1)^{-1} (no cancellation, two 2x2 inversions); the square root, the
exponential (set to 0 below e^{-700}, which keeps subnormal numbers out of the arithmetic) and
the reciprocal are written out without the special-case branches of the library routines
(which are kept for magnitudes beyond 1e±150), and the series of (1 − e^{−x})/x is a Horner
polynomial with real coefficients.

Notation
--------
======  ==============  ==================================================  ========
k       wavenumber      horizontal (radial) wavenumber, may be complex       rad/m
ω²      omega2          squared angular frequency                            rad²/s²
h       thickness       layer thickness                                      m
μ*      shear_modulus   complex shear modulus ρ C_s² (1 + 2iβ_s)              Pa
a_p     p_slowness2     1 / C_p*², squared complex P slowness                s²/m²
a_s     s_slowness2     1 / C_s*², squared complex S slowness                s²/m²
ν_p     -               sqrt(k² − ω² a_p), Re ≥ 0                            rad/m
ν_s     -               sqrt(k² − ω² a_s), Re ≥ 0                            rad/m
======  ==============  ==================================================  ========
"""

from __future__ import annotations

import numpy as np

from railvib._jit import jitted

__all__ = ["halfspace_stiffness_psv", "layer_stiffness_psv"]

_SERIES_LIMIT = 0.1


@jitted(fastmath=True, inline=True)
def _vertical_wavenumber(k2, omega2_slowness2):
    """sqrt(k² − ω²a) on the branch Re ≥ 0 (and Im ≥ 0 on the cut: outgoing waves).

    The principal square root written out, sqrt(z) = t + i y/(2t) with t = sqrt((|z| + x)/2)
    for x = Re z ≥ 0 (and the mirrored form for x < 0, both free of cancellation); the
    library routine is kept for |z| beyond 1e±150, where |z|² would overflow or underflow.
    """
    z = k2 - omega2_slowness2
    x = z.real
    y = z.imag
    size = abs(x) + abs(y)
    if size > 1e150 or (size < 1e-150 and size > 0.0):
        nu = np.sqrt(z)
    elif size == 0.0:
        return 0.0j
    else:
        t = np.sqrt(0.5 * (np.sqrt(x * x + y * y) + abs(x)))
        if x >= 0.0:
            return complex(t, 0.5 * y / t)
        nu = complex(0.5 * abs(y) / t, t if y >= 0.0 else -t)
    if nu.real < 0.0 or (nu.real == 0.0 and nu.imag < 0.0):
        nu = -nu
    return nu


@jitted(fastmath=True, inline=True)
def _exp_minus(x):
    """e^{−x} for Re x ≥ 0, set to exactly 0 below e^{−700} (no subnormal arithmetic)."""
    a = x.real
    if a > 700.0:
        return 0.0j
    m = np.exp(-a)
    return complex(m * np.cos(x.imag), -m * np.sin(x.imag))


@jitted(fastmath=True, inline=True)
def _reciprocal(x):
    """1/x as conj(x)/|x|² where 1e-150 < |Re x| + |Im x| < 1e150 (no branches of the general
    complex division; beyond, the library division), an exact zero (an exact pole of the
    response) mapped to 1e300."""
    a = x.real
    b = x.imag
    m = abs(a) + abs(b)
    if m > 1e-150 and m < 1e150:
        r = 1.0 / (a * a + b * b)
        return complex(a * r, -b * r)
    if m == 0.0:
        return 1e300 + 0.0j
    return 1.0 / x


@jitted(fastmath=True, inline=True)
def _small(x):
    """|Re x| + |Im x| < the series limit (a cheap norm for the thresholds)."""
    return abs(x.real) + abs(x.imag) < _SERIES_LIMIT


@jitted(fastmath=True, inline=True)
def _one_minus_exp_ratio_series(x):
    """(1 − e^{−x}) / x = Σ_{m=0}^{11} (−x)^m / (m+1)! for |x| < 0.1 (truncation < 1e-22),
    by Horner's rule with real coefficients (no complex divisions)."""
    y = -x
    t = 1.0 / 479001600.0
    t = t * y + 1.0 / 39916800.0
    t = t * y + 1.0 / 3628800.0
    t = t * y + 1.0 / 362880.0
    t = t * y + 1.0 / 40320.0
    t = t * y + 1.0 / 5040.0
    t = t * y + 1.0 / 720.0
    t = t * y + 1.0 / 120.0
    t = t * y + 1.0 / 24.0
    t = t * y + 1.0 / 6.0
    t = t * y + 0.5
    return t * y + 1.0


@jitted(fastmath=True, inline=True)
def _one_minus_exp_ratio_from(x, exp_minus_x):
    """(1 − e^{−x}) / x given e^{−x} (series for small |x|)."""
    if _small(x):
        return _one_minus_exp_ratio_series(x)
    return (1.0 - exp_minus_x) * _reciprocal(x)


@jitted(fastmath=True, inline=True)
def _psv_basis(k, omega2, p_slowness2, s_slowness2, mu):
    """Common terms of the P-SV basis: ν_p, ν_s, ν_s − ν_p and the first values of the
    regularised S solution (displacement D2 and traction T2 at its origin)."""
    k2 = k * k
    nu_p = _vertical_wavenumber(k2, omega2 * p_slowness2)
    nu_s = _vertical_wavenumber(k2, omega2 * s_slowness2)
    s = nu_s + nu_p
    da = p_slowness2 - s_slowness2
    delta = omega2 * da * _reciprocal(s)
    s_da = s * _reciprocal(da)
    rp = _reciprocal(k + nu_p)
    rs = _reciprocal(k + nu_s)
    d2x = -s_slowness2 * s_da * rs
    d2z = p_slowness2 * s_da * rp
    t2x = -mu * (omega2 * p_slowness2 * p_slowness2 * s_da * rp * rp + s)
    t2z = mu * omega2 * s_slowness2 * s_slowness2 * s_da * rs * rs
    tau1 = -2.0 * mu * k * nu_p
    tau2 = -mu * (k2 + nu_s * nu_s)
    return nu_p, nu_s, delta, d2x, d2z, t2x, t2z, tau1, tau2


@jitted(fastmath=True, inline=True)
def _t_times_inverse_d(t11, t12, t21, t22, d11, d12, d21, d22):
    """T D^{-1} for 2x2 matrices whose product is symmetric (a stiffness), symmetrised: the
    off-diagonal entries are both set to their mean. Row-major 4-tuple."""
    r = _reciprocal(d11 * d22 - d12 * d21)
    off = 0.5 * ((t12 * d11 - t11 * d12) + (t21 * d22 - t22 * d21)) * r
    return ((t11 * d22 - t12 * d21) * r, off, off, (t22 * d11 - t21 * d12) * r)


@jitted(fastmath=True, inline=True)
def _mul(a, b):
    return (a[0] * b[0] + a[1] * b[2], a[0] * b[1] + a[1] * b[3],
            a[2] * b[0] + a[3] * b[2], a[2] * b[1] + a[3] * b[3])


@jitted(fastmath=True, inline=True)
def _inv(a):
    r = _reciprocal(a[0] * a[3] - a[1] * a[2])
    return (a[3] * r, -a[1] * r, -a[2] * r, a[0] * r)


@jitted(fastmath=True, inline=True)
def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3])


@jitted(fastmath=True)
def layer_stiffness_psv(k, omega2, thickness, mu, p_slowness2, s_slowness2):
    """Sum and difference of the symmetric and antisymmetric stiffnesses of one layer.

    With K_s, K_a the 2x2 stiffnesses of the motions symmetric and antisymmetric about the
    mid-plane, the 4x4 layer matrix is K11 = (K_s + K_a)/2, K12 = (K_s − K_a) M / 2,
    K21 = M (K_s − K_a) / 2, K22 = M (K_s + K_a) M / 2 with M = diag(1, −1) [Pa·rad/m per unit
    modified displacement]. Returns K_s + K_a and K_s − K_a (row-major 4-tuples, symmetric:
    entry 2 equals entry 1; the difference is formed without cancellation for thick layers),
    then the SH pair (K_s + K_a, K_s − K_a), with K11 = K22 = (K_s + K_a)/2 and
    K12 = K21 = (K_s − K_a)/2.
    """
    h = thickness
    nu_p, nu_s, delta, d2x, d2z, t2x, t2z, tau1, tau2 = _psv_basis(
        k, omega2, p_slowness2, s_slowness2, mu)
    # S branch point of this layer (ν_s = 0): nudge it, the result is even in ν_s
    if (abs(nu_s.real) + abs(nu_s.imag)) * h < 1e-7:
        nu_s = (1e-7 / h) + 0.0j
    ep = _exp_minus(nu_p * h)
    es = _exp_minus(nu_s * h)
    gp = _one_minus_exp_ratio_from(nu_p * h, ep)
    gs = _one_minus_exp_ratio_from(nu_s * h, es)
    one_m_es = nu_s * h * gs
    x = delta * h
    if _small(x):
        e = -h * ep * _one_minus_exp_ratio_series(x)
    else:
        e = (es - ep) * _reciprocal(delta)
    if abs(ep.real) + abs(ep.imag) + abs(es.real) + abs(es.imag) < 1e-3:
        # thick layer: with (T0, D0) the face's own terms (those of a halfspace) and (T1, D1)
        # the mirrored terms of the other face, K_s = (T0 + T1)(D0 + D1)^{-1},
        # K_a = (T0 − T1)(D0 − D1)^{-1} and K_s − K_a = 2 (T1 − K_s D1)(D0 − D1)^{-1},
        # which forms the coupling, of order e^{-ν h}, without cancellation
        d1 = (k * ep, d2x * es + k * e, -nu_p * ep, -(d2z * es + nu_p * e))
        t1 = (tau1 * ep, t2x * es + tau1 * e, -tau2 * ep, -(t2z * es + tau2 * e))
        ks = _t_times_inverse_d(t1[0] - tau1, t1[1] - t2x, t1[2] - tau2, t1[3] - t2z,
                                k + d1[0], d2x + d1[1], nu_p + d1[2], d2z + d1[3])
        q = (k - d1[0], d2x - d1[1], nu_p - d1[2], d2z - d1[3])
        ka = _t_times_inverse_d(-tau1 - t1[0], -t2x - t1[1], -tau2 - t1[2], -t2z - t1[3],
                                q[0], q[1], q[2], q[3])
        c = _sub(t1, _mul(ks, d1))
        diff = _t_times_inverse_d(2.0 * c[0], 2.0 * c[1], 2.0 * c[2], 2.0 * c[3],
                                  q[0], q[1], q[2], q[3])
    else:
        # symmetric part
        ks = _t_times_inverse_d(
            -tau1 * nu_p * h * gp, -(t2x * one_m_es - tau1 * e),
            -tau2 * (1.0 + ep), -(t2z * (1.0 + es) + tau2 * e),
            k * (1.0 + ep), d2x * (1.0 + es) + k * e,
            nu_p * nu_p * h * gp, d2z * one_m_es - nu_p * e)
        # antisymmetric part (P column divided by ν_p)
        ka = _t_times_inverse_d(
            2.0 * mu * k * (1.0 + ep), -(t2x * (1.0 + es) + tau1 * e),
            -tau2 * h * gp, -(t2z * one_m_es - tau2 * e),
            k * h * gp, d2x * one_m_es - k * e,
            1.0 + ep, d2z * (1.0 + es) + nu_p * e)
        diff = _sub(ks, ka)
    total = (ks[0] + ka[0], ks[1] + ka[1], ks[2] + ka[2], ks[3] + ka[3])
    # SH: K_s = μ ν_s tanh(ν_s h/2), K_a = μ ν_s coth(ν_s h/2), written with
    # r = 1 / ((1 + e_s) h g_s) = ν_s / ((1 + e_s)(1 − e_s))
    r = _reciprocal((1.0 + es) * h * gs)
    sh_total = 2.0 * mu * (1.0 + es * es) * r
    sh_diff = -4.0 * mu * es * r
    return total, diff, sh_total, sh_diff


@jitted(fastmath=True, inline=True)
def _halfspace(k, omega2, mu, p_slowness2, s_slowness2):
    """P-SV (row-major 4-tuple, symmetric) and SH stiffness of a halfspace at its top."""
    nu_p, nu_s, _, d2x, d2z, t2x, t2z, tau1, tau2 = _psv_basis(
        k, omega2, p_slowness2, s_slowness2, mu)
    return _t_times_inverse_d(-tau1, -t2x, -tau2, -t2z, k, d2x, nu_p, d2z), mu * nu_s


@jitted(fastmath=True)
def halfspace_stiffness_psv(k, omega2, mu, p_slowness2, s_slowness2):
    """2x2 P-SV stiffness of a halfspace at its top (row-major 4-tuple)."""
    return _halfspace(k, omega2, mu, p_slowness2, s_slowness2)[0]
