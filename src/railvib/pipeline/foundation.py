"""Step ``foundation``: the lumped foundation of the time-domain track (DESIGN.md section 3.4).

Given in the scenario (``[track.foundation]``), it is taken as it is. Otherwise it is fitted to
the 2.5D rail receptance of the same track on the same soil, both rails loaded
(:func:`railvib.track.fit_foundation`, first guess from Lysmer's analog on the top layer), and
the fit, deterministic in the track, the soil and the fitting frequencies and costing seconds,
is cached on disk (:func:`railvib.cache.cached`), so a sweep over one site fits once.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from railvib.cache import cached
from railvib.pipeline.models import Models
from railvib.track import (
    FIT_FREQUENCIES,
    Foundation,
    OneRailTrack,
    fit_foundation,
    lysmer_foundation,
)

FIT_FIELDS = {"mass": "kg", "stiffness": "N/m", "damping": "N s/m",
              "coupling_stiffness": "N/m", "coupling_damping": "N s/m", "fitting_error": "1"}
"""The values of a fitted foundation as the cache stores them, with their units."""


def track_foundation(models: Models) -> Foundation:
    """The foundation of the time-domain track: the scenario's, or the one fitted to the site
    (module docstring)."""
    OneRailTrack.from_track(models.track)     # refuses, before a fit, a track not built yet
    if models.foundation is not None:
        return models.foundation
    return site_foundation(models.track, models.soil)


def site_foundation(track, soil, *, frequency=FIT_FREQUENCIES, cache=None) -> Foundation:
    """The foundation fitted to the 2.5D receptance (both rails loaded) of `track` (a
    :class:`railvib.track_soil.BallastedTrack`) on `soil` (a :class:`railvib.soil.SoilProfile`)
    at `frequency` [Hz], through the cache (`cache`: a :class:`railvib.cache.Cache`, default
    the user cache)."""
    frequency = np.asarray(frequency, dtype=float)

    def fit() -> xr.Dataset:
        from railvib.track_soil import track_receptance

        target = track_receptance(track, soil, frequency, load="both_rails")
        fitted = fit_foundation(track, frequency, target,
                                initial=lysmer_foundation(track, soil.layers[0]))
        return xr.Dataset({
            name: ((), float(getattr(fitted, name)),
                   {"units": unit, "long_name": f"fitted foundation {name.replace('_', ' ')}"})
            for name, unit in FIT_FIELDS.items()})

    stored = cached("foundation_fit", {"track": track, "soil": soil, "frequency": frequency}, fit,
                    cache=cache)
    return Foundation(**{name: float(stored[name].values) for name in FIT_FIELDS},
                      source="fitted")
