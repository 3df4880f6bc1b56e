"""Floating slab on a rigid base against the mass on a spring: the force transmissibility of the
2.5D section at k_y = 0 (the total base force of a point load on each rail, the integral of the
base force along y), its resonance, its unit crossing at √2 f0 and the 40 dB/decade insertion
loss, written from the single-degree-of-freedom isolator."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

from railvib.scenario import preset_values
from railvib.track_soil import track_from_values
from railvib.validation.checks.track_soil_sections import insertion_loss, transmissibility

FLOATING = track_from_values(preset_values("track", "floating_slab_tram"))
ON_BEARINGS = dataclasses.replace(
    FLOATING, resilient_layer_stiffness=0.0, resilient_layer_damping=0.0,
    bearing_stiffness=12e6, bearing_damping=6e3, bearing_spacing=1.2, bearings_per_row=2,
    base_slab_bending_stiffness=0.0, base_slab_mass_per_length=0.0, base_slab_width=0.0)


def _f0(track):
    mass = track.slab_mass_per_length + 2 * track.rail_mass_per_length
    return np.sqrt(track.resilient_stiffness_per_length / mass) / (2 * np.pi)


@pytest.mark.parametrize("track", [FLOATING, ON_BEARINGS], ids=["mat", "bearings"])
def test_transmissibility_peaks_at_the_mass_spring_frequency(track):
    f0 = _f0(track)
    result = minimize_scalar(lambda f: -abs(transmissibility(track, np.array([f]))[0]),
                             bounds=(0.7 * f0, 1.3 * f0), method="bounded",
                             options={"xatol": 1e-6 * f0})
    # 1 %: the bar; the rails on their pads and the damping move it by a few 0.1 %
    assert result.x == pytest.approx(f0, rel=1e-2, abs=0)


@pytest.mark.parametrize("track", [FLOATING, ON_BEARINGS], ids=["mat", "bearings"])
def test_transmissibility_is_one_at_root_two_f0(track):
    f0 = _f0(track)
    crossing = brentq(lambda f: abs(transmissibility(track, np.array([f]))[0]) - 1.0,
                      1.1 * f0, 2.0 * f0, xtol=1e-9)
    # the isolator's |T| = 1 at √2 f0 for any damping; 1 % as above
    assert crossing == pytest.approx(np.sqrt(2) * f0, rel=1e-2, abs=0)


def test_insertion_loss_tends_to_40_db_per_decade():
    """An undamped layer under a slab whose rails sit on very stiff pads is a mass on a spring:
    against a 10⁴ times stiffer layer (resonance 100 f0) the insertion loss is
    20 log10 |(1 − r²)/(1 − r²/10⁴)|, r = f/f0: from 10 f0 to 20 f0 it rises by
    20 log10((400 − 1)/(100 − 1)) = 12.11 dB of the soft layer (40.2 dB per decade, → 40)
    and 0.27 dB of the stiff one."""
    track = dataclasses.replace(FLOATING, resilient_layer_damping=0.0,
                                pad_stiffness=1e4 * FLOATING.pad_stiffness, pad_damping=0.0)
    f0 = _f0(track)
    loss = insertion_loss(track, np.array([10 * f0, 20 * f0]))
    slope = (loss[1] - loss[0]) / np.log10(2.0)
    soft = 20 * np.log10(399 / 99) / np.log10(2.0)
    stiff = -20 * np.log10((1 - 0.2**2) / (1 - 0.1**2)) / np.log10(2.0)
    # 0.05 dB/decade: the pads, 1e4 times stiffer than the preset's, change it by about 0.01
    assert slope == pytest.approx(soft + stiff, abs=0.05)
    assert abs(soft - 40.0) < 0.3


def test_the_transmitted_force_comes_through_the_layer():
    """A layer 1 % stiffer moves the resonance by 0.5 %: the comparison is not blind to it."""
    f0 = _f0(FLOATING)
    stiffer = dataclasses.replace(FLOATING, resilient_layer_stiffness=1.01
                                  * FLOATING.resilient_layer_stiffness)
    grid = np.linspace(0.9 * f0, 1.1 * f0, 2001)
    peaks = [grid[np.argmax(np.abs(transmissibility(t, grid)))] for t in (FLOATING, stiffer)]
    assert peaks[1] / peaks[0] == pytest.approx(np.sqrt(1.01), rel=1e-3)
