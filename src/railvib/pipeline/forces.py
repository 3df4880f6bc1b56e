"""Step ``forces``: the vehicle/track interaction over the defect, wheel/rail forces F_i(t)
(:func:`railvib.dynamics.simulate`), at a time step that the output rate divides exactly."""

from __future__ import annotations

import math
from fractions import Fraction

import xarray as xr

from railvib.pipeline.foundation import track_foundation
from railvib.pipeline.models import Models
from railvib.scenario import Scenario
from railvib.track import Foundation

OUTPUT_OVERSAMPLING = 20
"""Output sampling rate / frequency_max: 20 keeps the peak of a sampled frequency_max sine within
1.2 % of the true peak (1 - cos(pi / 20))."""


def output_sampling(scenario: Scenario, simulation_time_step: float) -> tuple[int, int]:
    """``(up, down)`` resampling factors from the simulation's rate to the output rate, which is
    about OUTPUT_OVERSAMPLING x frequency_max (exact when the ratio is rational)."""
    target = OUTPUT_OVERSAMPLING * scenario.analysis.frequency_max
    ratio = Fraction(target * simulation_time_step).limit_denominator(1000)
    if ratio >= 1:
        return 1, 1
    return ratio.numerator, ratio.denominator


def simulation_time_step(scenario: Scenario, models: Models) -> float:
    """The time step [s]: the scenario's, or the largest step below the dynamics module's limit
    that is a whole fraction of the output sampling interval (so the output rate is exact)."""
    from railvib.dynamics import maximum_time_step

    if scenario.analysis.time_step is not None:
        return scenario.analysis.time_step
    limit = maximum_time_step(models.vehicle, models.track, models.defects, scenario.analysis.speed)
    output_interval = 1.0 / (OUTPUT_OVERSAMPLING * scenario.analysis.frequency_max)
    return output_interval / math.ceil(output_interval / limit)


def compute_forces(scenario: Scenario, models: Models,
                   foundation: Foundation | None = None) -> xr.Dataset:
    """Wheel/rail forces over the defect (step 1) on the track with `foundation` (default: the
    ``foundation`` step's, :func:`railvib.pipeline.foundation.track_foundation`)."""
    from railvib.dynamics import simulate

    if foundation is None:
        foundation = track_foundation(models)
    analysis = scenario.analysis
    return simulate(models.vehicle, models.track, models.defects, analysis.speed,
                    foundation=foundation, time_step=simulation_time_step(scenario, models),
                    track_start=analysis.track_start, track_end=analysis.track_end)
