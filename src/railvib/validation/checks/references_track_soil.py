r"""Independent references for the track-section checks, written from the theory (not from
railvib's section equations or its k_y quadrature).

Two-beam track on a Winkler support (rail on pads on a slab beam on springs S_v, slab rocking
on S_θ; Knothe & Grassie 1993, Vehicle Syst. Dyn. 22, for the beam-on-support model).
Per metre of track, with ξ = k_y⁴, A_r = EI_r(1 + iη_r), A_s = EI_s(1 + iη_s), a unit force on
each rail (symmetric) gives

.. math:: \tilde u_r(\xi) = \frac{A_s\xi + n_0}{(A_r\xi + r_0)(A_s\xi + n_0) - 2\bar k_p^2},
          \quad r_0 = \bar k_p - m_r\omega^2,\; n_0 = 2\bar k_p + S_v - m_s\omega^2,

and ±1 on the rails (antisymmetric, the slab rocks without bending)
:math:`\tilde u_a = M/((A_r\xi + r_0)M - 2\bar k_p^2 a^2)`, M = 2k̄_p a² − J ω² + S_θ. Both are
rational in k_y, decaying as k_y⁻⁴; the inverse transform
:math:`u(y) = \frac{1}{2\pi}\int \tilde u\, e^{-ik_y y} dk_y` is the sum of the residues at the
poles k_j in the upper half-plane (the four fourth roots of each root ξ_j of the denominator,
found by :func:`numpy.roots`): :math:`u(y) = i\sum_j N(\xi_j)\, e^{ik_j|y|} / (D'(\xi_j)\,
4k_j^3)`.

Mass on a spring (a rigid floating slab, the rails' mass included, on a layer k̄ + iωc̄ over a
rigid base): force transmissibility :math:`T = (\bar k + i\omega\bar c)/(\bar k + i\omega\bar c
- m\omega^2)`, natural frequency :math:`f_0 = \sqrt{\bar k/m}/2\pi`, |T| = 1 at √2 f_0 for any
damping, and |T| falls as (f_0/f)², 40 dB per decade, well above f_0 while ωc̄ ≪ k̄ (the
single-degree-of-freedom isolator of the vibration texts, e.g. Den Hartog, *Mechanical
Vibrations*, 1956, ch. 3). With the rails on their pads k̄_p above the slab, the two-mass
isolator of :func:`two_mass_transmissibility`.

Notation
--------
=====  ==================  ==========================================  =========
ξ      -                   k_y⁴                                        rad⁴/m⁴
k̄_p    pad                 pad stiffness under one rail per metre      N/m^2
S_v    support_vertical    Winkler stiffness under the slab            N/m^2
S_θ    support_rocking     rocking Winkler stiffness                   N m/m
J      slab_inertia        rocking inertia of the slab per metre       kg m^2/m
k̄, c̄   stiffness, damping  resilient layer per metre                   N/m^2, N s/m^2
m      mass                slab and rails per metre                    kg/m
=====  ==================  ==========================================  =========
"""

from __future__ import annotations

import numpy as np

FOURTH_ROOTS_OF_UNITY = np.array([1.0, 1j, -1.0, -1j])


def _residue_sum(numerator, denominator, distance):
    """i Σ N(ξ_j) e^{ik_j|y|} / (D'(ξ_j) 4 k_j³) over the poles k_j (Im > 0) of N(k⁴)/D(k⁴),
    N and D polynomial coefficients in ξ (highest first), simple roots."""
    total = 0j
    for xi in np.roots(denominator):
        slope = np.polyval(np.polyder(denominator), xi)
        for k in xi**0.25 * FOURTH_ROOTS_OF_UNITY:
            if k.imag > 0:
                total += np.polyval(numerator, xi) * np.exp(1j * k * abs(distance)) / (
                    slope * 4.0 * k**3)
    return 1j * total


def two_beam_receptance(frequency, *, rail_bending_stiffness, rail_mass_per_length,
                        rail_loss_factor, pad, slab_bending_stiffness, slab_mass_per_length,
                        slab_loss_factor, slab_inertia, support_vertical, support_rocking,
                        half_gauge, load="both_rails", distance=0.0):
    """Rail displacement [m/N] at `distance` [m] along the track from a unit force on each rail
    ("both_rails") or on the rail at x = +a ("one_rail"), shape of `frequency` [Hz]; `pad`,
    `support_vertical`, `support_rocking` are per metre, complex, one per frequency. One
    frequency at a time (a reference, not a kernel)."""
    omega = 2.0 * np.pi * np.asarray(frequency, float)
    a_r = rail_bending_stiffness * (1.0 + 1j * rail_loss_factor)
    a_s = slab_bending_stiffness * (1.0 + 1j * slab_loss_factor)
    out = np.empty(omega.size, dtype=complex)
    for i, w in enumerate(omega):
        k_p = pad[i]
        r0 = k_p - rail_mass_per_length * w * w
        n0 = 2.0 * k_p + support_vertical[i] - slab_mass_per_length * w * w
        symmetric = _residue_sum(np.array([a_s, n0]),
                                 np.array([a_r * a_s, a_r * n0 + a_s * r0, r0 * n0 - 2 * k_p**2]),
                                 distance)
        if load == "both_rails":
            out[i] = symmetric
            continue
        m = 2.0 * k_p * half_gauge**2 - slab_inertia * w * w + support_rocking[i]
        antisymmetric = _residue_sum(np.array([m]),
                                     np.array([a_r * m, r0 * m - 2 * k_p**2 * half_gauge**2]),
                                     distance)
        out[i] = 0.5 * (symmetric + antisymmetric)
    return out


def mass_spring_transmissibility(frequency, *, stiffness, damping, mass):
    """Force transmissibility of a mass [kg/m] on a spring–damper [N/m^2, N s/m^2] over a rigid
    base, per metre of track, complex, shape of `frequency` [Hz]."""
    omega = 2.0 * np.pi * np.asarray(frequency, float)
    spring = stiffness + 1j * omega * damping
    return spring / (spring - mass * omega**2)


def two_mass_transmissibility(frequency, *, pad, rail_mass, stiffness, damping, mass):
    """Force transmissibility of the rails (mass [kg/m]) on their pads (`pad` [N/m^2], complex,
    one per frequency) on the slab (`mass` [kg/m]) on a spring–damper over a rigid base, per
    metre: the two-mass isolator k̄ k̄_p / ((k̄_p − m_r ω²)(k̄_p + k̄ − m ω²) − k̄_p²),
    k̄ = stiffness + iω damping; shape of `frequency` [Hz]."""
    omega = 2.0 * np.pi * np.asarray(frequency, float)
    spring = stiffness + 1j * omega * damping
    return spring * pad / ((pad - rail_mass * omega**2) * (pad + spring - mass * omega**2)
                           - pad * pad)


def mass_spring_frequency(*, stiffness, mass):
    """Natural frequency f_0 = √(k/m)/2π [Hz] of a mass [kg/m] on a spring [N/m^2]."""
    return float(np.sqrt(stiffness / mass) / (2.0 * np.pi))
