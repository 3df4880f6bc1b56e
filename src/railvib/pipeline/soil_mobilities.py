"""Mobility results as labelled datasets: the soil's point mobilities of a site (and, as the
track/soil model lands, the track's transfer mobilities), ready to write, plot and cache."""

from __future__ import annotations

import numpy as np
import xarray as xr


def soil_point_mobility_dataset(soil, frequency, distance, *, source_depth: float = 0.0,
                                receiver_depth: float = 0.0, component: str = "zz") -> xr.Dataset:
    """Point mobilities of `soil` [m/s/N] at `distance` [m] and `frequency` [Hz], labelled.

    Wraps :func:`railvib.soil.point_mobility`; dims ``(distance, frequency)``.
    """
    from railvib.soil import point_mobility

    frequency = np.atleast_1d(np.asarray(frequency, dtype=float))
    distance = np.atleast_1d(np.asarray(distance, dtype=float))
    values = point_mobility(soil, frequency, distance, source_depth=source_depth,
                            receiver_depth=receiver_depth, component=component)
    return xr.Dataset(
        {"mobility": (("distance", "frequency"), values,
                      {"units": "m/s/N",
                       "long_name": f"soil point mobility {component} (velocity {component[0]} "
                                    f"per unit force {component[1]})"})},
        coords={"distance": ("distance", distance, {"units": "m", "long_name": "distance from the load"}),
                "frequency": ("frequency", frequency, {"units": "Hz", "long_name": "frequency"})},
        attrs={"component": component, "source_depth": source_depth,
               "receiver_depth": receiver_depth})
