r"""Hertz contact between the wheel and the rail head.

Two bodies of the same steel touch at a point; the wheel is curved along the rail (rolling
radius :math:`R_w`, flat across), the rail head across it (crown radius :math:`R_r`, straight
along). Their relative curvatures :math:`A = 1/(2\max(R_w,R_r))`, :math:`B = 1/(2\min(R_w,R_r))`
on perpendicular axes give an elliptic contact of semi-axes :math:`a \ge b`,
:math:`e^2 = 1 - b^2/a^2`, with (Johnson, Contact Mechanics, 1985, §4.2, eqs. 4.39-4.41 with
:math:`p_0 = 3P/(2\pi a b)`)

.. math:: \frac{B}{A} = \frac{(a/b)^2 \mathsf E(e) - \mathsf K(e)}{\mathsf K(e) - \mathsf E(e)},
          \qquad a^3 = \frac{3P}{2\pi E^* A}\,\frac{\mathsf K(e) - \mathsf E(e)}{e^2},
          \qquad \delta = \frac{3P\,\mathsf K(e)}{2\pi a E^*},

so :math:`P = K_{Hz}\,\delta^{3/2}`; :math:`\mathsf K, \mathsf E` are the complete elliptic
integrals and :math:`1/E^* = 2(1-\nu^2)/E`. For :math:`R_w = R_r` it reduces to the sphere,
:math:`K_{Hz} = \tfrac43 E^* \sqrt{R_w}`.

Notation
--------
=====  =================  ===========================================  =========
K_Hz   hertz_constant     contact constant, P = K_Hz δ^{3/2}           N/m^1.5
R_w    wheel_radius       rolling radius of the wheel                  m
R_r    rail_crown_radius  transverse radius of the rail head crown     m
E      youngs_modulus     Young's modulus of wheel and rail            Pa
ν      poisson_ratio      Poisson's ratio of wheel and rail            -
δ      compression        approach of wheel and rail, > 0 in contact   m
P      force              contact force, compression > 0               N
=====  =================  ===========================================  =========
"""

from __future__ import annotations

import math

import numpy as np
import scipy.optimize
import scipy.special

from railvib._jit import jitted
from railvib.errors import InputError


def contact_ellipse_eccentricity(curvature_ratio: float) -> float:
    """Squared eccentricity e² = 1 - (b/a)² [-] for the curvature ratio B/A >= 1."""
    if curvature_ratio < 1:
        raise ValueError("curvature ratio B/A must be >= 1")
    if curvature_ratio - 1 < 1e-12:
        return 0.0

    def mismatch(m):
        K, E = scipy.special.ellipk(m), scipy.special.ellipe(m)
        return (E / (1 - m) - K) / (K - E) - curvature_ratio

    low = 1e-9                      # below it K - E loses digits; the ellipse is a circle
    if mismatch(low) >= 0:
        return 0.0
    return scipy.optimize.brentq(mismatch, low, 1 - 1e-15, xtol=1e-16, rtol=1e-15)


def hertz_constant(wheel_radius: float, rail_crown_radius: float, *,
                   youngs_modulus: float = 210e9, poisson_ratio: float = 0.3) -> float:
    """Hertz constant K_Hz [N/m^1.5] of the wheel/rail contact (module docstring).

    Examples
    --------
    >>> f"{hertz_constant(0.34, 0.3):.3g}"
    '8.7e+10'
    """
    _, _, delta = contact_ellipse(1.0, wheel_radius, rail_crown_radius,
                                  youngs_modulus=youngs_modulus, poisson_ratio=poisson_ratio)
    return float(delta**-1.5)


def contact_ellipse(load: float, wheel_radius: float, rail_crown_radius: float, *,
                    youngs_modulus: float = 210e9,
                    poisson_ratio: float = 0.3) -> tuple[float, float, float]:
    """Semi-axes a >= b [m] of the contact ellipse and the approach δ [m] under `load` [N]
    (module docstring); a lies along the axis of the larger of the two radii."""
    for name, value in (("wheel_radius", wheel_radius), ("rail_crown_radius", rail_crown_radius),
                        ("youngs_modulus", youngs_modulus)):
        if not (math.isfinite(value) and value > 0):
            unit = "Pa" if name == "youngs_modulus" else "m"
            raise InputError(name, value, "> 0 and finite", unit=unit)
    if not 0 <= poisson_ratio < 0.5:
        raise InputError("poisson_ratio", poisson_ratio, "in [0, 0.5)")
    e_star = youngs_modulus / (2 * (1 - poisson_ratio**2))
    r_a, r_b = max(wheel_radius, rail_crown_radius), min(wheel_radius, rail_crown_radius)
    A = 1 / (2 * r_a)
    m = contact_ellipse_eccentricity(r_a / r_b)
    K = scipy.special.ellipk(m)
    ratio = math.pi / 4 if m == 0 else (K - scipy.special.ellipe(m)) / m
    a = (3 * load * ratio / (2 * math.pi * e_star * A)) ** (1 / 3)
    delta = 3 * load * K / (2 * math.pi * a * e_star)
    return float(a), float(a * math.sqrt(1 - m)), float(delta)


def contact_force(compression, *, hertz_constant: float):
    """Hertz force [N]: K_Hz δ^{3/2} where the compression δ [m] is positive, else 0."""
    delta = np.asarray(compression, dtype=float)
    return hertz_constant * np.where(delta > 0, np.abs(delta), 0.0) ** 1.5


@jitted
def hertz_force_and_slope(compression, hertz_constant):
    """Force [N] and its derivative dF/dδ [N/m] at `compression` [m] (0 and 0 without
    contact)."""
    if compression <= 0.0:
        return 0.0, 0.0
    root = np.sqrt(compression)
    return hertz_constant * compression * root, 1.5 * hertz_constant * root


def linearized_contact_stiffness(load: float, *, hertz_constant: float) -> float:
    """Tangent stiffness dF/dδ [N/m] of the Hertz contact at the static `load` [N]:
    1.5 K_Hz^{2/3} P^{1/3}."""
    return 1.5 * hertz_constant ** (2 / 3) * max(load, 0.0) ** (1 / 3)
