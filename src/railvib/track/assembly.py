r"""The finite-element track of the time-domain model: one rail on discrete sleepers, pads,
ballast and the coupled lumped-mass foundation.

.. math:: M \ddot u + C \dot u + K u = \sum_i N(y_i)\, F_i(t)

Rail: Euler-Bernoulli elements (:mod:`.beam`), ``elements_per_bay`` per sleeper bay, free ends.
At every sleeper node the rail rests on a pad (k_p, d_p) on half a sleeper (m_s), on half the
ballast (k_b, d_b) on the foundation mass (m_f + m_b), which rests on (k_f, d_f) and is coupled
to its neighbours by (k_c, d_c) (all one-rail values, :class:`.OneRailTrack`). The rail loss
factor η_r becomes stiffness-proportional damping :math:`C_r = (\eta_r/\omega_r) K_r`, exact at
:data:`RAIL_DAMPING_FREQUENCY`. A factor per sleeper on k_p and k_b models a stiffer or softer
support (a crossing, a transition).

Degrees of freedom, node by node along the track: (w, θ) of the rail node, then, at a sleeper
node, the sleeper and the foundation mass. The matrices are stored as skylines
(:mod:`railvib._linalg.skyline`), whose envelope reaches one bay back only at the foundation
masses.

Notation
--------
=====  ===================  =======================================  ======
d      sleeper_spacing      distance between sleepers                m
h      element_length       rail element length, d / n_e             m
n_e    elements_per_bay     rail elements per sleeper bay            -
u      displacement         degrees of freedom, z down               m, rad
N      shape_functions      consistent load vector of a point force  -, m
f_j    support_factor       factor on k_p and k_b at sleeper j       -
=====  ===================  =======================================  ======
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from railvib._linalg import skyline
from railvib.track.beam import element_mass, element_stiffness, shape_functions
from railvib.track.support import Foundation, OneRailTrack

RAIL_DAMPING_FREQUENCY = 100.0
"""Frequency [Hz] at which the stiffness-proportional rail damping has the rail loss factor."""


@dataclasses.dataclass(frozen=True)
class TrackModel:
    """The assembled one-rail track (see the module docstring)."""

    track: OneRailTrack
    foundation: Foundation
    y_start: float                 # m, first sleeper and first rail node
    element_length: float          # m
    elements_per_bay: int
    element_dofs: np.ndarray       # (n_element, 4) int64: w_a, θ_a, w_b, θ_b
    sleeper_positions: np.ndarray  # (n_sleeper,) m
    sleeper_dofs: np.ndarray       # (n_sleeper, 3) int64: rail w, sleeper, foundation
    support_factor: np.ndarray     # (n_sleeper,) -
    mass: scipy.sparse.csc_matrix
    damping: scipy.sparse.csc_matrix
    stiffness: scipy.sparse.csc_matrix
    top: np.ndarray                # (n_dof,) skyline
    start: np.ndarray              # (n_dof + 1,) skyline

    @property
    def n_dof(self) -> int:
        """Number of degrees of freedom."""
        return self.mass.shape[0]

    @property
    def n_element(self) -> int:
        return self.element_dofs.shape[0]

    @property
    def y_end(self) -> float:
        """Position of the last sleeper and rail node [m]."""
        return float(self.sleeper_positions[-1])

    @property
    def rail_dofs(self) -> np.ndarray:
        """Indices of the rail (w, θ) degrees of freedom, ascending."""
        return np.unique(self.element_dofs)

    def skyline(self, matrix) -> np.ndarray:
        """`matrix` (sparse, same pattern) in this model's skyline layout."""
        return skyline.pack(matrix, self.top, self.start)

    def load_vector(self, positions, forces) -> np.ndarray:
        """Consistent nodal load vector (n_dof,) of point forces `forces` [N, down] at rail
        `positions` [m]."""
        f = np.zeros(self.n_dof)
        n = np.empty(4)
        for y, force in zip(np.atleast_1d(positions), np.atleast_1d(forces), strict=True):
            e, xi = self.locate(y)
            shape_functions(xi, self.element_length, n)
            np.add.at(f, self.element_dofs[e], force * n)
        return f

    def locate(self, y: float) -> tuple[int, float]:
        """Element index and local coordinate ξ of rail position `y` [m]."""
        s = (y - self.y_start) / self.element_length
        if not -1e-9 <= s <= self.n_element + 1e-9:
            raise ValueError(f"position {y:g} m is off the track "
                             f"[{self.y_start:g}, {self.y_end:g}] m")
        e = min(max(math.floor(s), 0), self.n_element - 1)
        return e, s - e

    def rail_displacement(self, u, positions) -> np.ndarray:
        """Rail displacement [m] at `positions` [m] from the nodal vector `u` (n_dof,)."""
        n = np.empty(4)
        out = []
        for y in np.atleast_1d(positions):
            e, xi = self.locate(y)
            shape_functions(xi, self.element_length, n)
            out.append(n @ u[self.element_dofs[e]])
        return np.array(out)

    def static_displacement(self, positions, forces) -> np.ndarray:
        """Static nodal displacement (n_dof,) [m, rad] under point `forces` [N] at
        `positions` [m]."""
        return scipy.sparse.linalg.spsolve(self.stiffness, self.load_vector(positions, forces))


def assemble_track(track: OneRailTrack, foundation: Foundation, *, y_start: float,
                   n_sleeper: int, elements_per_bay: int,
                   support_factor=None) -> TrackModel:
    """Assemble the track with `n_sleeper` sleepers from `y_start` [m], `elements_per_bay`
    rail elements per bay and an optional `support_factor` (n_sleeper,) on pads and ballast."""
    d, n_e = track.sleeper_spacing, int(elements_per_bay)
    if n_sleeper < 2 or n_e < 1:
        raise ValueError("need at least 2 sleepers and 1 element per bay")
    h = d / n_e
    factor = np.ones(n_sleeper) if support_factor is None else np.asarray(support_factor, float)
    n_node = (n_sleeper - 1) * n_e + 1
    node_dof = np.empty(n_node, dtype=np.int64)
    sleeper_dofs = np.empty((n_sleeper, 3), dtype=np.int64)
    index = 0
    for i in range(n_node):
        node_dof[i] = index
        index += 2
        if i % n_e == 0:
            sleeper_dofs[i // n_e] = (node_dof[i], index, index + 1)
            index += 2
    n_dof = index
    element_dofs = np.stack([node_dof[:-1], node_dof[:-1] + 1, node_dof[1:], node_dof[1:] + 1],
                            axis=1)

    rows, cols, m_val, c_val, k_val = [], [], [], [], []

    def add(dofs, m, c, k):
        r, cc = np.meshgrid(dofs, dofs, indexing="ij")
        rows.append(r.ravel())
        cols.append(cc.ravel())
        m_val.append(np.broadcast_to(m, r.shape).ravel())
        c_val.append(np.broadcast_to(c, r.shape).ravel())
        k_val.append(np.broadcast_to(k, r.shape).ravel())

    ke = element_stiffness(bending_stiffness=track.rail_bending_stiffness, length=h)
    me = element_mass(mass_per_length=track.rail_mass_per_length, length=h)
    ce = track.rail_loss_factor / (2 * np.pi * RAIL_DAMPING_FREQUENCY) * ke
    for dofs in element_dofs:
        add(dofs, me, ce, ke)
    link = np.array([[1.0, -1.0], [-1.0, 1.0]])
    zero2 = np.zeros((2, 2))
    half = 0.5
    for j, (w, s, f) in enumerate(sleeper_dofs):
        add(np.array([w, s]), zero2, track.pad_damping * link,
            factor[j] * track.pad_stiffness * link)
        add(np.array([s, f]), zero2, track.ballast_damping * link,
            factor[j] * track.ballast_stiffness * link)
        add(np.array([s]), np.array([[track.sleeper_mass]]), np.zeros((1, 1)), np.zeros((1, 1)))
        add(np.array([f]), np.array([[half * foundation.mass + track.ballast_mass]]),
            np.array([[half * foundation.damping]]), np.array([[half * foundation.stiffness]]))
        if j + 1 < n_sleeper:
            f_next = sleeper_dofs[j + 1, 2]
            add(np.array([f, f_next]), zero2, half * foundation.coupling_damping * link,
                half * foundation.coupling_stiffness * link)
    rows, cols = np.concatenate(rows), np.concatenate(cols)

    def sparse(values):
        return scipy.sparse.csc_matrix((np.concatenate(values), (rows, cols)),
                                       shape=(n_dof, n_dof))

    M, C, K = sparse(m_val), sparse(c_val), sparse(k_val)
    top, start = skyline.envelope([M, C, K])
    return TrackModel(track=track, foundation=foundation, y_start=float(y_start),
                      element_length=h, elements_per_bay=n_e, element_dofs=element_dofs,
                      sleeper_positions=y_start + d * np.arange(n_sleeper),
                      sleeper_dofs=sleeper_dofs, support_factor=factor, mass=M, damping=C,
                      stiffness=K, top=top, start=start)


def elements_per_bay(track: OneRailTrack, *, maximum_frequency: float,
                     elements_per_wavelength: float = 8.0) -> int:
    """Rail elements per sleeper bay so that the free bending wavelength of the rail at
    `maximum_frequency` [Hz], :math:`2\\pi (EI/(m\\omega^2))^{1/4}`, spans at least
    `elements_per_wavelength` elements."""
    omega = 2 * np.pi * maximum_frequency
    wavelength = 2 * np.pi * (track.rail_bending_stiffness
                              / (track.rail_mass_per_length * omega**2)) ** 0.25
    return max(1, math.ceil(elements_per_wavelength * track.sleeper_spacing / wavelength))
