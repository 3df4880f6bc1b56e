"""Rigid-base limit: the classical track, against the closed-form infinite Euler–Bernoulli beam
on a continuous two-layer support, written here from the theory.

For a beam EI* w'''' + s w = F δ(y) (s complex, EI* = EI(1 + iη)) the driving-point receptance
is w(0)/F = 1 / (2√2 EI* a³), a = (s/EI*)^{1/4} on the principal branch (residues of the two
poles of 1/(EI* k⁴ + s) in the upper half-plane). For a rail on pads k̄_p on sleepers (mass per
length m̄_s shared by the two rails) on ballast k̄_b over a rigid base, symmetric loading, the
support per rail is s = k̄_p (k̄_b/2 − m̄_s ω²/2) / (k̄_p + k̄_b/2 − m̄_s ω²/2) − m_r ω².
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import argrelmax

from railvib.scenario import preset_values
from railvib.track_soil import track_from_values, track_receptance


def _closed_form(ei, support):
    a = (support / ei) ** 0.25
    return 1.0 / (2.0 * np.sqrt(2.0) * ei * a**3)


def _ballasted_symmetric(track, frequency):
    w = 2 * np.pi * frequency
    d = track.sleeper_spacing
    ei = track.rail_bending_stiffness * (1 + 1j * track.rail_loss_factor)
    k_p = (track.pad_stiffness + 1j * w * track.pad_damping) / d
    k_b = (track.ballast_stiffness + 1j * w * track.ballast_damping) / d
    m_s = track.sleeper_mass / d
    lower = 0.5 * (k_b - m_s * w**2)                    # half the sleeper layer per rail
    support = k_p * lower / (k_p + lower) - track.rail_mass_per_length * w**2
    return _closed_form(ei, support)


def _ballasted_antisymmetric(track, frequency):
    """Antisymmetric load: the sleeper rocks; per rail the support is the pad in series with
    the rocking sleeper layer (ballast springs spread evenly under the sleeper length L),
    referred to the rail seat at a = w/2: (k̄_b L²/12 − J̄_s ω²) / (2 a²)."""
    w = 2 * np.pi * frequency
    d = track.sleeper_spacing
    a = 0.5 * track.gauge
    ei = track.rail_bending_stiffness * (1 + 1j * track.rail_loss_factor)
    k_p = (track.pad_stiffness + 1j * w * track.pad_damping) / d
    k_b = (track.ballast_stiffness + 1j * w * track.ballast_damping) / d
    rocking = (k_b * track.sleeper_length**2 / 12 - track.sleeper_rotational_inertia / d * w**2)
    lower = rocking / (2 * a * a)
    support = k_p * lower / (k_p + lower) - track.rail_mass_per_length * w**2
    return _closed_form(ei, support)


FREQUENCY = np.geomspace(1.0, 2000.0, 120)


def test_symmetric_receptance_equals_the_closed_form(tram_track):
    numerical = track_receptance(tram_track, None, FREQUENCY, tolerance=1e-9)
    # 1e-6: the bar; the adaptive k_y integral is asked for 1e-9
    np.testing.assert_allclose(numerical, _ballasted_symmetric(tram_track, FREQUENCY),
                               rtol=1e-6, atol=0)


def test_one_rail_receptance_is_half_symmetric_plus_half_rocking(tram_track):
    numerical = track_receptance(tram_track, None, FREQUENCY, load="one_rail", tolerance=1e-9)
    desired = 0.5 * (_ballasted_symmetric(tram_track, FREQUENCY)
                     + _ballasted_antisymmetric(tram_track, FREQUENCY))
    # 1e-6: as above, the same closed form for each half of the load
    np.testing.assert_allclose(numerical, desired, rtol=1e-6, atol=0)


def test_the_two_resonance_peaks_are_where_the_closed_form_puts_them(tram_track):
    frequency = np.linspace(20.0, 800.0, 3121)          # 0.25 Hz steps
    numerical = np.abs(track_receptance(tram_track, None, frequency, tolerance=1e-7))
    desired = np.abs(_ballasted_symmetric(tram_track, frequency))
    peaks_numerical = frequency[argrelmax(numerical)[0]]
    peaks_desired = frequency[argrelmax(desired)[0]]
    assert peaks_desired.size == 2                     # track on ballast, rail on pads
    np.testing.assert_array_equal(peaks_numerical, peaks_desired)
    # and they are the two-mass resonances of rail and sleeper, near the undamped estimates
    m_r, d = tram_track.rail_mass_per_length, tram_track.sleeper_spacing
    k_p, k_b = tram_track.pad_stiffness / d, tram_track.ballast_stiffness / d
    m_s = 0.5 * tram_track.sleeper_mass / d
    # undamped, no bending: det [[k_p - m_r w², -k_p], [-k_p, k_p + k_b/2 - m_s w²]] = 0
    a, b, c = m_r * m_s, -(m_r * (k_p + k_b / 2) + m_s * k_p), k_p * k_b / 2
    lumped = np.sqrt(np.sort(np.roots([a, b, c]).real)) / (2 * np.pi)
    # w(0) ∝ s^{-3/4} peaks where |s| is least: the lumped resonances of the rail mass per
    # length on the support, shifted only by the damping (pads, ballast: a few per cent)
    np.testing.assert_allclose(peaks_desired, lumped, rtol=0.05, atol=0)


def test_static_limit_is_the_springs_in_series():
    values = preset_values("track", "ballasted_mainline_60e1")
    values.update(rail_loss_factor=0.0, pad_damping=0.0, ballast_damping=0.0)
    track = track_from_values(values)
    static = track_receptance(track, None, [1e-3], tolerance=1e-9)[0]
    d = track.sleeper_spacing
    k = 1.0 / (d / track.pad_stiffness + 2 * d / track.ballast_stiffness)
    # 1e-6: the quasi-static value differs from the static closed form by O((ω/ω_0)²) ~ 1e-10
    assert static.real == pytest.approx(1 / (2 * np.sqrt(2) * track.rail_bending_stiffness**0.25
                                             * k**0.75), rel=1e-6, abs=0)


def test_slab_on_a_rigid_base_is_the_rail_on_its_pads():
    track = track_from_values(preset_values("track", "embedded_tram_grooved"))
    frequency = np.geomspace(1.0, 1000.0, 40)
    w = 2 * np.pi * frequency
    k_p = (track.pad_stiffness + 1j * w * track.pad_damping) / track.fastening_spacing
    ei = track.rail_bending_stiffness * (1 + 1j * track.rail_loss_factor)
    desired = _closed_form(ei, k_p - track.rail_mass_per_length * w**2)
    for load in ("both_rails", "one_rail"):
        numerical = track_receptance(track, None, frequency, load=load, tolerance=1e-9)
        # 1e-6: the bar for the rigid-base limit
        np.testing.assert_allclose(numerical, desired, rtol=1e-6, atol=0)
