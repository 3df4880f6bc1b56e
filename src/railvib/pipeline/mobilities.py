"""Step ``mobilities``: the 2.5D track/soil transfer mobilities from the source to the
receivers (:func:`railvib.track_soil.transfer_mobility_dataset`, cached on disk), and for the
moving source also on a (k_y, f) grid (:mod:`railvib.pipeline.moving`)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from railvib.pipeline.models import Models
from railvib.scenario import Scenario

MOBILITY_FREQUENCY_STEP = 0.5
"""Spacing [Hz] of the frequencies where the transfer mobilities are computed; the combination
interpolates them (polar interpolation, exact for a pure delay up to 1 / (2 x 0.5 Hz) = 1 s)."""


def receiver_points(scenario: Scenario, models: Models) -> np.ndarray:
    """Receivers relative to the source, ``(n_receiver, 3)`` [m]: (x, y - y_d, z)."""
    return np.array([[r.x, r.y - models.source_position, r.z] for r in scenario.receivers])


def mobility_frequencies(scenario: Scenario) -> np.ndarray:
    """Frequencies [Hz] of the transfer mobilities: every MOBILITY_FREQUENCY_STEP up to
    frequency_max."""
    step = MOBILITY_FREQUENCY_STEP
    return np.arange(step, scenario.analysis.frequency_max + step / 2, step)


def compute_mobilities(scenario: Scenario, models: Models) -> xr.Dataset:
    """Transfer mobilities from the source to the receivers (step 2), cached on disk."""
    from railvib.track_soil import transfer_mobility_dataset

    return transfer_mobility_dataset(models.track, models.soil, mobility_frequencies(scenario),
                                     receiver_points(scenario, models))


def compute_wavenumber_mobilities(scenario: Scenario, models: Models) -> xr.Dataset | None:
    """The moving source's mobilities on a (k_y, f) grid (:mod:`railvib.pipeline.moving`), cached on
    disk; None for the fixed source."""
    if scenario.analysis.source_model != "moving":
        return None
    from railvib.pipeline.moving import wavenumber_mobilities

    return wavenumber_mobilities(scenario, models, mobility_frequencies(scenario))
