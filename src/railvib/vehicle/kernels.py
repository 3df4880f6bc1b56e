r"""Force laws of the suspension elements, compiled; and the packing of their numbers.

The tension of element *e* (positive when the element is stretched) is

.. math:: N_e = k_e s_e + c_e \dot s_e \quad\text{(linear)},\qquad
          N_e = \mathcal{T}_e(s_e) + c_e \dot s_e \quad\text{(table)},

where :math:`\mathcal{T}_e` interpolates a force–extension table linearly and continues it with
its end slopes (a bump stop is a table that is flat over the clearance).

All element numbers travel in one float array `laws` (numbers only, so that the compiled time
loop can take it): ``laws[0]`` is the number of elements, ``laws[1 + e]`` the offset of element
*e*'s record ``[kind, k, c, n_table, s_0 .. s_{n-1}, N_0 .. N_{n-1}]`` (kind 0: linear,
1: table).

Notation
--------
=====  =========  ==============================  =====
s_e    extension  extension from q = 0            m
ṡ_e    rate       extension rate                  m/s
k_e    stiffness  linear stiffness                N/m
c_e    damping    viscous damping                 N s/m
N_e    tension    element force, tension > 0      N
=====  =========  ==============================  =====
"""

from __future__ import annotations

import numpy as np

from railvib._jit import jitted

LINEAR, TABLE = 0, 1


def pack_laws(elements: list[tuple[float, float, tuple | None]]) -> np.ndarray:
    """Pack ``(stiffness [N/m], damping [N s/m], table or None)`` per element into `laws`."""
    header = [float(len(elements))] + [0.0] * len(elements)
    records: list[float] = []
    for e, (stiffness, damping, table) in enumerate(elements):
        header[1 + e] = float(1 + len(elements) + len(records))
        if table is None:
            records += [LINEAR, stiffness, damping, 0.0]
        else:
            extensions, forces = (np.asarray(t, dtype=float) for t in table)
            records += [TABLE, 0.0, damping, float(extensions.size), *extensions, *forces]
    return np.asarray(header + records, dtype=float)


@jitted
def element_tension(laws, e, extension, rate):
    """Tension [N] of element `e` at `extension` [m] and `rate` [m/s]."""
    start = int(laws[1 + e])
    kind = int(laws[start])
    stiffness, damping = laws[start + 1], laws[start + 2]
    if kind == LINEAR:
        return stiffness * extension + damping * rate
    n = int(laws[start + 3])
    s0 = start + 4
    f0 = s0 + n
    i = 0
    while i < n - 2 and extension > laws[s0 + i + 1]:
        i += 1
    slope = (laws[f0 + i + 1] - laws[f0 + i]) / (laws[s0 + i + 1] - laws[s0 + i])
    return laws[f0 + i] + slope * (extension - laws[s0 + i]) + damping * rate
