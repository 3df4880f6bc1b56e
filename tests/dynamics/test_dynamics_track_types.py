"""The passage on every track type: the static start holds the wheel load through every
support (the recorded pad, support and base forces add up to it), and a continuous embedding
gives no parametric excitation that discrete fastenings at the same spacing do."""

from __future__ import annotations

import numpy as np
import pytest

from railvib.dynamics import simulate
from railvib.scenario import soil_preset, track_preset
from railvib.track import OneRailTrack, lysmer_foundation

TYPES = ["ballasted_tram_54e1", "ballasted_tram_54e1_usp", "ballasted_tram_54e1_mat",
         "embedded_tram_grooved", "slab_metro", "floating_slab_tram"]


def passage(wheel, name, *, continuous_pads=None):
    """A single wheel at 20 m/s over 2 m of the plain track preset `name`, every support
    recorded, on the Lysmer foundation of the Brussels soil."""
    section = track_preset(name)
    foundation = lysmer_foundation(section, soil_preset("brussels").layers[0])
    track = OneRailTrack.from_track(section, continuous_pads=continuous_pads)
    every = np.arange(-200, 201) * 0.5               # nearest supports: all of them
    return simulate(wheel, track, [], 20.0, foundation=foundation, track_start=-1.0,
                    track_end=1.0, record_sleepers=every)


@pytest.mark.parametrize("name", TYPES)
def test_static_start_carries_the_wheel_load_through_every_support(single_wheel, name):
    ds = passage(single_wheel, name)
    load = float(ds.static_wheel_load[0])
    start = ds.isel(time=0)
    # static equilibrium of the whole track: the base reactions, and the forces into the
    # foundation, add up to the load to round-off (1e-12 measured)
    assert float(start.foundation_force.sum()) == pytest.approx(load, rel=1e-9, abs=0)
    assert float(start.support_force.sum()) == pytest.approx(load, rel=1e-9, abs=0)
    if OneRailTrack.from_track(track_preset(name)).continuous_pads:
        # the embedding's force over one spacing, k_p Δw at the support: a sampled integral
        # of the deflection, which decays over about the 1 m spacing (3e-3 measured)
        assert float(start.pad_force.sum()) == pytest.approx(load, rel=1e-2, abs=0)
    else:
        assert float(start.pad_force.sum()) == pytest.approx(load, rel=1e-9, abs=0)
    assert ds.attrs["track_type"] == OneRailTrack.from_track(track_preset(name)).kind


def test_a_continuous_embedding_has_no_fastening_passing_excitation(single_wheel):
    ripple = {}
    for continuous in (True, False):
        ds = passage(single_wheel, "embedded_tram_grooved", continuous_pads=continuous)
        force = ds.contact_force[0].values
        late = force[force.size // 3:]                  # after the start from rest
        ripple[continuous] = (late.max() - late.min()) / float(ds.static_wheel_load[0])
    # springs every metre: the wheel feels each (8e-3 of the load, peak to peak, measured);
    # spread along the rail, only the foundation points under the stiff slab remain (2e-4)
    assert ripple[False] > 4e-3
    assert ripple[True] < 1e-3


@pytest.mark.slow
@pytest.mark.parametrize("name", ["embedded_tram_grooved", "floating_slab_tram"])
def test_halving_the_time_step_keeps_the_peak_force_on_slab_track(name):
    """DESIGN.md 3.4: halving the step changes the peak force by less than 1 %, on the
    continuous embedding and on the largest track (the floating slab on its base slab)."""
    from railvib.contact import StepUp
    from railvib.dynamics import maximum_time_step
    from railvib.vehicle import preset

    vehicle, defects = preset("t2000"), [StepUp(height=0.002, position=0.0)]
    track = track_preset(name)
    foundation = lysmer_foundation(track, soil_preset("brussels").layers[0])
    dt = maximum_time_step(vehicle, track, defects, 30 / 3.6)
    peaks = [float(simulate(vehicle, track, defects, 30 / 3.6, foundation=foundation,
                            time_step=step, track_start=-0.5, track_end=0.5)
                   .contact_force.max()) for step in (dt, dt / 2)]
    # 5e-5 and 4e-4 measured
    assert peaks[0] == pytest.approx(peaks[1], rel=1e-2, abs=0)
