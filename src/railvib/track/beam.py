r"""Euler-Bernoulli rail elements: stiffness, consistent mass and Hermite shape functions.

Each element of length :math:`h` has the nodal displacements
:math:`(w_a, \theta_a, w_b, \theta_b)` with :math:`\theta = \partial w/\partial y` (w positive
down, as z). Inside the element, at :math:`\xi = (y - y_a)/h \in [0, 1]`,

.. math:: w(\xi) = N_1 w_a + N_2 \theta_a + N_3 w_b + N_4 \theta_b, \quad
          N_1 = 1 - 3\xi^2 + 2\xi^3,\; N_2 = h(\xi - 2\xi^2 + \xi^3),\;
          N_3 = 3\xi^2 - 2\xi^3,\; N_4 = h(\xi^3 - \xi^2),

which is exact for the static beam between loads. A point force F at :math:`\xi` loads the four
nodal values with :math:`F N_i(\xi)` (consistent load).

Notation
--------
=====  =====================  ==================================  ======
EI     bending_stiffness      bending stiffness of one rail       N m^2
m      mass_per_length        mass of one rail per metre          kg/m
h      length                 element length                      m
ξ      xi                     local coordinate in the element     -
=====  =====================  ==================================  ======
"""

from __future__ import annotations

import numpy as np

from railvib._jit import jitted


def element_stiffness(*, bending_stiffness: float, length: float) -> np.ndarray:
    """Element stiffness matrix (4, 4) [N/m, N, N m] of a rail element."""
    EI, h = bending_stiffness, length
    return EI / h**3 * np.array([[12.0, 6 * h, -12.0, 6 * h],
                                 [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                                 [-12.0, -6 * h, 12.0, -6 * h],
                                 [6 * h, 2 * h * h, -6 * h, 4 * h * h]])


def element_mass(*, mass_per_length: float, length: float) -> np.ndarray:
    """Consistent element mass matrix (4, 4) [kg, kg m, kg m^2] of a rail element."""
    m, h = mass_per_length, length
    return m * h / 420.0 * np.array([[156.0, 22 * h, 54.0, -13 * h],
                                     [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                     [54.0, 13 * h, 156.0, -22 * h],
                                     [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])


@jitted
def shape_functions(xi, length, out):
    """Write the Hermite shape functions (4,) at local coordinate `xi` of an element of
    `length` [m] into `out`."""
    x2 = xi * xi
    x3 = x2 * xi
    out[0] = 1.0 - 3.0 * x2 + 2.0 * x3
    out[1] = length * (xi - 2.0 * x2 + x3)
    out[2] = 3.0 * x2 - 2.0 * x3
    out[3] = length * (x3 - x2)
