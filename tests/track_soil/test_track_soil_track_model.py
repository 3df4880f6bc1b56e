"""The condensed cross-section equations of every track type against the full linear system of
the two rails and the nodes under them, assembled here degree of freedom by degree of freedom
(both rails separately, so the load split and the lever arms are checked too); the ballasted
equations without under-sleeper pad and mat are today's, to the last bit; the static rigid-base
receptance with the springs in series is the closed-form beam on a Winkler support."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from railvib.scenario import preset_values
from railvib.track_soil import track_from_values, track_receptance
from railvib.track_soil.track_model import rigid_base_force, track_parameters, track_response

RNG = np.random.default_rng(7)
KY = RNG.uniform(0.0, 6.0, 300)
OMEGA = 2 * np.pi * RNG.uniform(1.0, 500.0, 300)
SOIL_V = (2e8 + RNG.normal(size=300) * 5e7) * (1 + 0.05j)
SOIL_T = SOIL_V * RNG.uniform(0.1, 1.0, 300)


def _preset(name, **changes):
    track = track_from_values(preset_values("track", name))
    return dataclasses.replace(track, **changes) if changes else track


def _todays_ballasted(track, ky, w, s_v=None, s_t=None):
    """The ballasted equations as they were before under-sleeper pads and mats (copied from
    the module at that time): rail, sleeper, ballast bottom."""
    p = track_parameters(track)
    w2 = w * w
    d_r = (p["rail_bending_stiffness"] * (1.0 + 1j * p["rail_loss_factor"]) * ky**4
           - p["rail_mass_per_length"] * w2)
    k_p = p["pad_stiffness"] + 1j * w * p["pad_damping"]
    k_b = p["ballast_stiffness"] + 1j * w * p["ballast_damping"]
    m_s = p["sleeper_mass"] + 0.5 * p["ballast_mass"]
    m_b = 0.5 * p["ballast_mass"]
    j_s = p["sleeper_inertia"] + 0.5 * p["ballast_mass"] * p["sleeper_length"]**2 / 12.0
    j_b = 0.5 * p["ballast_mass"] * p["footprint_width"]**2 / 12.0
    k_bt = k_b * p["sleeper_length"]**2 / 12.0
    a = p["half_gauge"]
    if s_v is None:
        q = 2.0 * k_p + k_b - m_s * w2
        q_t = 2.0 * k_p * a * a + k_bt - j_s * w2
    else:
        s_b = k_b - m_b * w2 + s_v
        s_bt = k_bt - j_b * w2 + s_t
        q = 2.0 * k_p + k_b - m_s * w2 - k_b * k_b / s_b
        q_t = 2.0 * k_p * a * a + k_bt - j_s * w2 - k_bt * k_bt / s_bt
    u_r = 1.0 / (d_r + k_p - 2.0 * k_p * k_p / q)
    u_a = 1.0 / (d_r + k_p - 2.0 * k_p * k_p * a * a / q_t)
    if s_v is None:
        return u_r, 0 * u_r, u_a, 0 * u_a
    return (u_r, k_b * (2.0 * k_p * u_r / q) / s_b, u_a,
            k_bt * (2.0 * k_p * a * u_a / q_t) / s_bt)


@pytest.mark.parametrize("name", ["ballasted_tram_54e1", "ballasted_mainline_60e1"])
@pytest.mark.parametrize("on_soil", [False, True])
def test_without_pad_and_mat_the_equations_are_todays_to_the_last_bit(name, on_soil):
    track = _preset(name, ballast_mass=150.0)   # a ballast mass, so every term is there
    soil = (SOIL_V, SOIL_T) if on_soil else (None, None)
    new = track_response(track, KY, OMEGA, *soil)
    for value, old in zip(new, _todays_ballasted(track, KY, OMEGA, *soil), strict=True):
        assert np.array_equal(value, old)


# --- the full system, assembled by degree of freedom -------------------------------------

def _nodes(track, ky, w):
    """(vertical self term, rocking self term) of each node under the rails, and the
    (vertical, rocking) spring below each node but the last, written from the physical
    description of each track type (sections.py), per metre of track."""
    p = track_parameters(track)
    w2 = w * w
    if "sleeper_mass" in p:
        m_b, length, width = p["ballast_mass"], p["sleeper_length"], p["footprint_width"]
        k_b = p["ballast_stiffness"] + 1j * w * p["ballast_damping"]
        usp = p["under_sleeper_pad_stiffness"] + 1j * w * p["under_sleeper_pad_damping"]
        mat = p["ballast_mat_stiffness"] + 1j * w * p["ballast_mat_damping"]
        top_on_sleeper = 0.0 if track.has_under_sleeper_pad else 0.5 * m_b
        selfs = [(-(p["sleeper_mass"] + top_on_sleeper) * w2,
                  -(p["sleeper_inertia"] + top_on_sleeper * length**2 / 12) * w2)]
        springs = []
        if track.has_under_sleeper_pad:
            springs.append((usp, usp * length**2 / 12))
            selfs.append((-0.5 * m_b * w2, -0.5 * m_b * length**2 / 12 * w2))
        springs.append((k_b, k_b * length**2 / 12))
        selfs.append((-0.5 * m_b * w2, -0.5 * m_b * width**2 / 12 * w2))
        if track.has_ballast_mat:
            springs.append((mat, mat * width**2 / 12))
            selfs.append((0 * w, 0 * w))
        return selfs, springs
    def beam(ei, m, eta):
        return ei * (1 + 1j * eta) * ky**4 - m * w2
    selfs = [(beam(p["slab_bending_stiffness"], p["slab_mass_per_length"], p["slab_loss_factor"]),
              -p["slab_inertia"] * w2)]
    if "resilient_stiffness" not in p:
        return selfs, []
    k_l = p["resilient_stiffness"] + 1j * w * p["resilient_damping"]
    if track.has_base_slab:
        selfs.append((beam(p["base_slab_bending_stiffness"], p["base_slab_mass_per_length"],
                           p["base_slab_loss_factor"]), -p["base_slab_inertia"] * w2))
    else:
        selfs.append((0 * w, 0 * w))
    return selfs, [(k_l, k_l * track.slab_width**2 / 12)]


def _full_system(track, ky, w, s_v, s_t):
    """Solve the system of both rails (u_1 at x = +a loaded, u_2 at x = −a) and every node's
    (u_i, φ_i); returns u_1, u_2, u_footprint, φ_footprint per unit force on rail 1."""
    p = track_parameters(track)
    a = p["half_gauge"]
    selfs, springs = _nodes(track, ky, w)
    n_node = len(selfs)
    if s_v is None:                      # rigid base: the footprint (last node) is held
        n_node -= 1
    n = 2 + 2 * n_node
    matrix = np.zeros((ky.size, n, n), dtype=complex)
    k_p = p["pad_stiffness"] + 1j * w * p["pad_damping"]
    d_r = (p["rail_bending_stiffness"] * (1 + 1j * p["rail_loss_factor"]) * ky**4
           - p["rail_mass_per_length"] * w * w)

    def spring(coefficients, k):
        """A spring k on the stretch Σ c_m q_m (the (dof, weight) pairs: the motion of one
        end minus that of the other): adds k c cᵀ to the matrix."""
        for (di, ci) in coefficients:
            for (dj, cj) in coefficients:
                matrix[:, di, dj] += k * ci * cj

    u = lambda i: 2 + 2 * i                              # noqa: E731
    phi = lambda i: 3 + 2 * i                            # noqa: E731
    matrix[:, 0, 0] += d_r
    matrix[:, 1, 1] += d_r
    # pads: rail 1 on the node-1 point at x = +a, rail 2 at x = −a
    if n_node > 0:
        spring([(0, 1.0), (u(0), -1.0), (phi(0), -a)], k_p)
        spring([(1, 1.0), (u(0), -1.0), (phi(0), a)], k_p)
    else:
        matrix[:, 0, 0] += k_p
        matrix[:, 1, 1] += k_p
    for i in range(n_node):
        matrix[:, u(i), u(i)] += selfs[i][0]
        matrix[:, phi(i), phi(i)] += selfs[i][1]
    for i, (k_v, k_t) in enumerate(springs):
        if i + 1 < n_node:
            spring([(u(i), 1.0), (u(i + 1), -1.0)], k_v)
            spring([(phi(i), 1.0), (phi(i + 1), -1.0)], k_t)
        else:                            # onto the held footprint
            matrix[:, u(i), u(i)] += k_v
            matrix[:, phi(i), phi(i)] += k_t
    if s_v is not None:
        matrix[:, u(n_node - 1), u(n_node - 1)] += s_v
        matrix[:, phi(n_node - 1), phi(n_node - 1)] += s_t
    load = np.zeros((ky.size, n, 1), dtype=complex)
    load[:, 0] = 1.0
    x = np.linalg.solve(matrix, load)[..., 0]
    if s_v is None:
        return x[:, 0], x[:, 1], 0 * x[:, 0], 0 * x[:, 0]
    return x[:, 0], x[:, 1], x[:, u(n_node - 1)], x[:, phi(n_node - 1)]


CASES = {
    "usp": ("ballasted_tram_54e1_usp", {"ballast_mass": 300.0}),
    "usp, massless ballast": ("ballasted_tram_54e1_usp", {}),
    "mat": ("ballasted_tram_54e1_mat", {"ballast_mass": 300.0}),
    "usp and mat": ("ballasted_tram_54e1_mat", {"ballast_mass": 300.0,
                                                "under_sleeper_pad_stiffness": 60e6,
                                                "under_sleeper_pad_damping": 1e4}),
    "plain": ("ballasted_tram_54e1", {"ballast_mass": 300.0}),
    "slab": ("slab_metro", {}),
    "floating, base slab": ("floating_slab_tram", {}),
    "floating on bearings, no base": ("floating_slab_tram", {
        "resilient_layer_stiffness": 0.0, "resilient_layer_damping": 0.0,
        "bearing_stiffness": 8e6, "bearing_damping": 4e3, "bearing_spacing": 1.2,
        "base_slab_bending_stiffness": 0.0, "base_slab_mass_per_length": 0.0,
        "base_slab_width": 0.0}),
}


@pytest.mark.parametrize("case", list(CASES))
@pytest.mark.parametrize("on_soil", [False, True])
def test_condensed_equations_equal_the_full_two_rail_system(case, on_soil):
    name, changes = CASES[case]
    track = _preset(name, **changes)
    soil = (SOIL_V, SOIL_T) if on_soil else (None, None)
    r = track_response(track, KY, OMEGA, *soil)
    u_1, u_2, u_f, phi_f = _full_system(track, KY, OMEGA, *soil)
    # the condensation and the direct solve differ by rounding (condition numbers up to
    # about 1e6 here): 1e-9 relative
    np.testing.assert_allclose(0.5 * (r.rail_symmetric + r.rail_antisymmetric), u_1,
                               rtol=1e-9, atol=0)
    np.testing.assert_allclose(0.5 * (r.rail_symmetric - r.rail_antisymmetric), u_2,
                               rtol=1e-9, atol=0)
    if on_soil:
        np.testing.assert_allclose(0.5 * r.base_vertical, u_f, rtol=1e-9, atol=0)
        np.testing.assert_allclose(0.5 * r.base_rocking, phi_f, rtol=1e-9, atol=0)
    else:
        assert not np.any(r.base_vertical) and not np.any(r.base_rocking)


def test_static_rigid_base_receptance_is_the_beam_on_the_springs_in_series():
    """Pad, under-sleeper pad, ballast and mat in series (the sleeper-level springs shared by
    the two rails): w(0)/F = 1/(2√2 EI^{1/4} k^{3/4}) at a vanishing frequency."""
    track = _preset("ballasted_tram_54e1_mat", under_sleeper_pad_stiffness=60e6,
                    rail_loss_factor=0.0)
    d = track.sleeper_spacing
    per_rail = 1.0 / (d / track.pad_stiffness + 2 * d / track.under_sleeper_pad_stiffness
                      + 2 * d / track.ballast_stiffness
                      + 2 / (track.ballast_mat_stiffness * track.footprint_width))
    closed = 1.0 / (2 * np.sqrt(2) * track.rail_bending_stiffness**0.25 * per_rail**0.75)
    numerical = track_receptance(track, None, [1e-4], tolerance=1e-10)[0]
    # 1e-6: the k_y integral at 1e-10; the dynamic terms at 1e-4 Hz are of order 1e-12
    assert numerical.real == pytest.approx(closed, rel=1e-6, abs=0)


@pytest.mark.parametrize("field", ["under_sleeper_pad_stiffness", "ballast_mat_stiffness"])
def test_a_very_stiff_pad_or_mat_is_no_pad_or_mat(field):
    plain = _preset("ballasted_tram_54e1")
    stiff = dataclasses.replace(plain, **{field: 1e7 * plain.ballast_stiffness})
    for on_soil in ((None, None), (SOIL_V, SOIL_T)):
        a, b = track_response(plain, KY, OMEGA, *on_soil), track_response(stiff, KY, OMEGA, *on_soil)
        # the extra spring adds a compliance 1e-7 times the ballast's
        np.testing.assert_allclose(b.rail_symmetric, a.rail_symmetric, rtol=1e-6, atol=0)
        np.testing.assert_allclose(b.rail_antisymmetric, a.rail_antisymmetric, rtol=1e-6, atol=0)


def test_floating_slab_on_a_rigid_base_puts_the_layer_force_on_it():
    """At k_y = 0 and a vanishing frequency the whole rail load reaches the base, with or
    without a base slab (the rigid base holds it)."""
    track = _preset("floating_slab_tram")
    no_base = dataclasses.replace(track, base_slab_bending_stiffness=0.0,
                                  base_slab_mass_per_length=0.0, base_slab_width=0.0)
    omega = np.array([1e-6, 2 * np.pi * 60.0])
    for t in (track, no_base):
        force = rigid_base_force(t, np.zeros(2), omega)
        assert force[0] == pytest.approx(2.0, rel=1e-9, abs=0)
    np.testing.assert_array_equal(rigid_base_force(track, 0 * omega, omega),
                                  rigid_base_force(no_base, 0 * omega, omega))
