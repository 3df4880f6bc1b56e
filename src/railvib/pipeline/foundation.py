"""Step ``foundation``: the lumped foundation of the time-domain track (DESIGN.md section 3.4).

Given in the scenario (``[track.foundation]``), it is taken as it is. Otherwise it is fitted to
the 2.5D rail receptances of the same track on the same soil, at the load and at the
neighbouring supports (:func:`railvib.track.fit_foundation`, first guess from Lysmer's analog on
the top layer), and the fit, deterministic in the track, the soil, the load case, the fitting
frequencies and the target positions and costing seconds, is cached on disk
(:func:`railvib.cache.cached`), so a sweep over one site fits once. The cache entry stores the
five values, the error of each target (dimension ``target``, coordinate ``target_position``)
and the frequency range.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from railvib.cache import cached
from railvib.errors import InputError
from railvib.pipeline.models import Models
from railvib.track import (
    FIT_FREQUENCIES,
    FittedFoundation,
    Foundation,
    OneRailTrack,
    fit_foundation,
    fit_positions,
    lysmer_foundation,
)

FIT_FIELDS = {"mass": "kg", "stiffness": "N/m", "damping": "N s/m",
              "coupling_stiffness": "N/m", "coupling_damping": "N s/m", "fitting_error": "1"}
"""The values of a fitted foundation as the cache stores them, with their units."""

FIT_KIND = "foundation_fit_targets"
"""Cache kind of the fit to the driving-point and transfer receptances (the driving-point-only
fit was ``foundation_fit``: its entries, without target errors, are never read)."""

LOADS = ("both_rails", "one_rail")


def track_foundation(models: Models) -> Foundation:
    """The foundation of the time-domain track: the scenario's, or the one fitted to the site
    (module docstring)."""
    OneRailTrack.from_track(models.track)     # a track the time domain cannot build: before a fit
    if models.foundation is not None:
        return models.foundation
    return site_foundation(models.track, models.soil)


def site_foundation(track, soil, *, frequency=FIT_FREQUENCIES, load: str = "both_rails",
                    cache=None) -> FittedFoundation:
    """The foundation fitted to the 2.5D receptances of `track` (a
    :class:`railvib.track_soil.BallastedTrack`, :class:`~railvib.track_soil.SlabTrack` or
    :class:`~railvib.track_soil.FloatingSlabTrack`) on `soil` (a :class:`railvib.soil.SoilProfile`)
    at `frequency` [Hz], at the load and at the neighbouring supports
    (:func:`railvib.track.fit_positions`), through the cache (`cache`: a
    :class:`railvib.cache.Cache`, default the user cache).

    `load`: ``"both_rails"`` (a unit force on each rail, the symmetric load the one-rail track
    represents) or ``"one_rail"`` (the targets are the receptances of the loaded rail when only
    it is loaded, for a defect on one rail)."""
    if load not in LOADS:
        raise InputError("load", load, "one of: " + ", ".join(LOADS))
    frequency = np.asarray(frequency, dtype=float)
    positions = fit_positions(track)       # refuses a track the time domain cannot build

    def fit() -> xr.Dataset:
        from railvib.track_soil import track_receptance

        target = track_receptance(track, soil, frequency, load=load, positions=positions)
        fitted = fit_foundation(track, frequency, target, positions=positions, load=load,
                                initial=lysmer_foundation(track, soil.layers[0]))
        data = {name: ((), float(getattr(fitted, name)),
                       {"units": unit, "long_name": f"fitted foundation {name.replace('_', ' ')}"})
                for name, unit in FIT_FIELDS.items()}
        data["target_error"] = (("target",), np.array(fitted.target_errors),
                                {"units": "1", "long_name": "relative RMS misfit of the lumped "
                                 "rail receptance at each target position"})
        return xr.Dataset(
            data, coords={"target_position": (("target",), positions,
                                              {"units": "m", "long_name": "rail point of the "
                                               "target, from the load"})},
            attrs={"frequency_min": float(frequency.min()),
                   "frequency_max": float(frequency.max()), "load": load})

    stored = cached(FIT_KIND, {"track": track, "soil": soil, "frequency": frequency,
                               "positions": positions, "load": load}, fit, cache=cache)
    return FittedFoundation(
        **{name: float(stored[name].values) for name in FIT_FIELDS}, source="fitted",
        positions=tuple(float(y) for y in stored["target_position"].values),
        target_errors=tuple(float(e) for e in stored["target_error"].values),
        frequency_min=float(stored.attrs["frequency_min"]),
        frequency_max=float(stored.attrs["frequency_max"]), load=str(stored.attrs["load"]))
