"""The coupled track–soil model: symmetry, decay, the far-field Rayleigh wave, the soil-only
limit against the soil module's point mobility, and the convergence of every discretisation."""

from __future__ import annotations

import numpy as np
import pytest

from _shared import HALFSPACE, TRAM
from railvib.soil.point_load import point_mobility
from railvib.soil.rayleigh import halfspace_rayleigh_velocity
from railvib.track_soil import (
    BallastedTrack,
    track_receptance,
    transfer_mobility,
    transfer_mobility_dataset,
)


@pytest.fixture(scope="module")
def symmetric_run():
    receivers = np.array([[4.0, 0, 0], [-4.0, 0, 0], [3.0, 2.5, 0], [-3.0, 2.5, 0],
                          [2.0, 0, 0], [8.0, 0, 0], [16.0, 0, 0], [32.0, 0, 0]])
    frequency = np.array([10.0, 40.0, 100.0])
    return frequency, transfer_mobility_dataset(TRAM, HALFSPACE, frequency, receivers)


def test_mirror_receivers_see_the_same_vertical_and_opposite_transverse_motion(symmetric_run):
    _, data = symmetric_run
    h = data["mobility"].values
    for plus, minus in ((0, 1), (2, 3)):
        # 1e-9: a symmetric load on a symmetric section; only round-off differs
        np.testing.assert_allclose(h[minus, 2], h[plus, 2], rtol=1e-9, atol=0)
        np.testing.assert_allclose(h[minus, 1], h[plus, 1], rtol=1e-9, atol=0)
        np.testing.assert_allclose(h[minus, 0], -h[plus, 0], rtol=1e-9, atol=0)
    # on the line y = 0 the longitudinal motion vanishes (odd in y)
    assert np.all(h[[0, 1, 4, 5, 6, 7], 1] == 0)


def test_one_rail_load_breaks_the_symmetry_and_is_the_mean_of_the_two_cases():
    receivers = np.array([[4.0, 0, 0], [-4.0, 0, 0]])
    frequency = np.array([30.0])
    one = transfer_mobility(TRAM, HALFSPACE, frequency, receivers, load="one_rail")
    both = transfer_mobility(TRAM, HALFSPACE, frequency, receivers)
    # loaded rail at +w/2: the +x receiver moves more than the -x one
    assert abs(one[0, 2, 0]) > abs(one[1, 2, 0])
    # superposition: a unit force on each rail = one rail + its mirror image
    # 2e-3: two adaptive k_y integrals, each to 1e-3
    np.testing.assert_allclose(one[0, 2] + one[1, 2], both[0, 2], rtol=2e-3, atol=0)


def test_vertical_mobility_decays_with_distance(symmetric_run):
    _, data = symmetric_run
    h = np.abs(data["mobility"].values[[4, 0, 5, 6, 7], 2])       # 2, 4, 8, 16, 32 m
    assert np.all(np.diff(h, axis=0) < 0)
    # from 16 to 32 m at 100 Hz: Rayleigh-wave spreading √(16/32) and material damping
    # e^{-β k_R Δr}; 15 %: the load spreads along the track over a few metres, so the
    # effective source distance is not exactly 16 and 32 m
    k_r = 2 * np.pi * 100.0 / float(halfspace_rayleigh_velocity(200.0, 400.0))
    predicted = np.sqrt(16 / 32) * np.exp(-0.025 * k_r * 16)
    assert h[4, 2] / h[3, 2] == pytest.approx(predicted, rel=0.15)


def test_far_field_follows_the_rayleigh_wave():
    """Beyond a few wavelengths the vertical mobility is a Rayleigh wave
    e^{-i k* r}/√r with k* = ω / (C_R √(1 + 2iβ)) (hysteretic damping on both moduli scales
    C_R by √(1 + 2iβ)); C_R from the soil module's Rayleigh equation."""
    frequency = np.array([40.0])
    x = np.linspace(30.0, 40.0, 11)
    receivers = np.stack([x, 0 * x, 0 * x], axis=1)
    h = transfer_mobility(TRAM, HALFSPACE, frequency, receivers)[:, 2, 0]
    c_r = float(halfspace_rayleigh_velocity(200.0, 400.0))
    k_star = 2 * np.pi * frequency[0] / (c_r * np.sqrt(1 + 0.05j))
    phase_slope, _ = np.polyfit(x, np.unwrap(np.angle(h)), 1)
    decay_slope, _ = np.polyfit(x, np.log(np.abs(h) * np.sqrt(x)), 1)
    # 1 %: the near-field terms decay as 1/(k r)² ≈ 1e-3 here; the body waves are weaker
    assert -phase_slope == pytest.approx(k_star.real, rel=1e-2)
    # 10 %: the attenuation is 30 times smaller than the phase slope, so more sensitive
    assert -decay_slope == pytest.approx(-k_star.imag, rel=0.1)


def test_a_vanishing_track_tends_to_the_soil_point_mobility():
    """Light, flexible rails on stiff springs: the soil receives the rail forces (2 N) at
    y = 0, spread across the footprint |x| < b = 1.35 m. Far from it and at low frequency the
    field tends to the point mobility of the soil module; the footprint changes it by its
    second moment: (k_R b)²/4 (far field of the rigid-strip tractions, J0(k_R b)) plus b²/(2r²)
    (static), the bound used here with 2e-3 for the two integrations."""
    track = BallastedTrack(rail_bending_stiffness=1e-2, rail_mass_per_length=1e-3,
                           rail_loss_factor=0.0, gauge=1.0, pad_stiffness=1e13,
                           pad_damping=0.0, sleeper_mass=1e-3, sleeper_spacing=0.6,
                           sleeper_length=2.0, sleeper_width=0.05,
                           sleeper_rotational_inertia=0.0, ballast_stiffness=1e13,
                           ballast_damping=0.0, ballast_width=2.7)
    frequency = np.array([2.0, 5.0])
    distance = np.array([15.0, 30.0])
    receivers = np.stack([distance, 0 * distance, 0 * distance], axis=1)
    h = transfer_mobility(track, HALFSPACE, frequency, receivers)[:, 2]
    reference = 2.0 * point_mobility(HALFSPACE, frequency, distance, component="zz")
    k_r = 2 * np.pi * frequency / float(halfspace_rayleigh_velocity(200.0, 400.0))
    bound = (k_r * 1.35) ** 2 / 4 + 1.35**2 / (2 * distance[:, None] ** 2) + 2e-3
    np.testing.assert_array_less(np.abs(h / reference - 1), bound)
    assert abs(h[1, 0] / reference[1, 0] - 1) < 5e-3         # 2 Hz at 30 m: the limit


@pytest.mark.slow
def test_refining_every_discretisation_changes_the_mobility_by_less_than_claimed(monkeypatch):
    """k_y: adaptive, so 1e-6 against the default 1e-3; k_x grids and tables: all refined
    together (half-width panels, 4 times the truncation and the receiver range 20/D, half the
    table step); mesh: twice the elements. Claimed: 1e-3, 1e-3 and 2e-2 (first order in
    1/n_e, from the edge singularities of the rigid footprint; 24 elements by default)."""
    from railvib.track_soil import green_table, interface, radiation

    frequency = np.array([8.0, 60.0])
    receivers = np.array([[2.5, 0, 0], [12.0, 0, 0], [6.0, 3.0, 1.0]])
    base = transfer_mobility_dataset(TRAM, HALFSPACE, frequency, receivers)
    h = base["mobility"].values
    scale = np.abs(h).max(axis=1)

    def change(other):
        return np.max(np.abs(other - h).max(axis=1) / scale)

    fine_ky = transfer_mobility(TRAM, HALFSPACE, frequency, receivers, tolerance=1e-6)
    assert change(fine_ky) < 1e-3
    assert change(fine_ky) <= 1.1 * base.attrs["ky_relative_error"]   # the estimate bounds it
    mesh = transfer_mobility(TRAM, HALFSPACE, frequency, receivers,
                             n_element=2 * base.attrs["n_element"])
    assert change(mesh) < 2e-2
    monkeypatch.setattr(interface, "BAND_PANEL_WIDTH", 1.0)
    monkeypatch.setattr(interface, "TRUNCATION", 4000.0)
    monkeypatch.setattr(radiation, "CLEARANCE_FACTOR", 80.0)
    monkeypatch.setattr(green_table, "STEPS_PER_DAMPING", 32)
    fine_kx = transfer_mobility(TRAM, HALFSPACE, frequency, receivers)
    assert change(fine_kx) < 1e-3


def test_soil_softens_the_track():
    frequency = np.array([5.0, 50.0])
    rigid = track_receptance(TRAM, None, frequency)
    on_soil = track_receptance(TRAM, HALFSPACE, frequency)
    assert np.all(np.abs(on_soil) > np.abs(rigid))
    # at low frequency the soil is a spring in series with pads and ballast: more than
    # 10 % softer for a 200 m/s soil under this ballast
    assert abs(on_soil[0]) > 1.1 * abs(rigid[0])
