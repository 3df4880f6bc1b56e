"""Step ``mobilities``: the 2.5D track/soil transfer mobilities from the source to the
receivers (:func:`railvib.track_soil.transfer_mobility_dataset`), and for the moving source
also on a (k_y, f) grid (:mod:`railvib.pipeline.moving`).

Both depend only on the site, the track, the receivers and the load case (a unit force on each
rail, ``"both_rails"``, or on the rail at x = +gauge/2, ``"one_rail"``), and cost most of a run:
they are cached on disk by content hash (:func:`railvib.cache.cached`, the load case in the key),
so a new speed, defect or vehicle reuses them. A run computes the load cases its defects need
(:mod:`railvib.pipeline.rails`: :func:`run_mobilities`, :func:`run_wavenumber_mobilities`).
The kernels of :mod:`railvib.track_soil` compute; caching happens here.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from railvib.cache import cached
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


def transfer_mobilities(track, soil, frequency, receivers, *, load: str = "both_rails",
                        tolerance: float = 1e-3, n_element: int | None = None,
                        cache=None) -> xr.Dataset:
    """:func:`railvib.track_soil.transfer_mobility_dataset` through the cache (`cache`: a
    :class:`railvib.cache.Cache`, default the user cache); the key is the ``cache_key``
    attribute."""
    from railvib.track_soil import transfer_mobility_dataset

    frequency = np.atleast_1d(np.asarray(frequency, dtype=float))
    receivers = np.atleast_2d(np.asarray(receivers, dtype=float))
    inputs = {"track": track, "soil": soil, "frequency": frequency, "receivers": receivers,
              "load": load, "tolerance": float(tolerance), "n_element": n_element}
    return cached("track_soil_mobility", inputs, lambda: transfer_mobility_dataset(
        track, soil, frequency, receivers, load=load, tolerance=tolerance,
        n_element=n_element), cache=cache)


def compute_mobilities(scenario: Scenario, models: Models, *, load: str = "both_rails"
                       ) -> xr.Dataset:
    """Transfer mobilities from the source to the receivers (step 2) for the load case `load`,
    cached on disk."""
    return transfer_mobilities(models.track, models.soil, mobility_frequencies(scenario),
                               receiver_points(scenario, models), load=load)


def run_mobilities(scenario: Scenario, models: Models) -> dict[str, xr.Dataset]:
    """The transfer mobilities of every load case the run's defects need, by load case
    (:func:`railvib.pipeline.rails.force_loads`)."""
    from railvib.pipeline.rails import force_loads

    return {load: compute_mobilities(scenario, models, load=load) for load in force_loads(models)}


def compute_wavenumber_mobilities(scenario: Scenario, models: Models, *,
                                  load: str = "both_rails") -> xr.Dataset | None:
    """The moving source's mobilities on a (k_y, f) grid (:mod:`railvib.pipeline.moving`) for
    the load case `load`, cached on disk; None for the fixed source."""
    if scenario.analysis.source_model != "moving":
        return None
    from railvib.pipeline.moving import wavenumber_mobilities

    frequency = mobility_frequencies(scenario)
    points = np.array([[r.x, r.z] for r in scenario.receivers], dtype=float)
    period = scenario.analysis.moving_period_length
    inputs = {"track": models.track, "soil": models.soil, "frequency": frequency,
              "receivers": points, "moving_period_length": float(period), "load": load}
    return cached("track_soil_mobility_wavenumber", inputs, lambda: wavenumber_mobilities(
        models.track, models.soil, frequency, points, period_length=period, load=load))


def run_wavenumber_mobilities(scenario: Scenario, models: Models) -> dict[str, xr.Dataset] | None:
    """The moving source's (k_y, f) mobilities of every load case the run needs
    (:func:`railvib.pipeline.rails.wavenumber_loads`); None for the fixed source."""
    if scenario.analysis.source_model != "moving":
        return None
    from railvib.pipeline.rails import wavenumber_loads

    return {load: compute_wavenumber_mobilities(scenario, models, load=load)
            for load in wavenumber_loads(scenario, models)}
