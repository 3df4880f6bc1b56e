"""Mobility results as labelled datasets: the soil's point mobilities of a site (and, as the
track/soil model lands, the track's transfer mobilities), ready to write, plot and cache."""

from __future__ import annotations

import numpy as np
import xarray as xr

from railvib.errors import InputError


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


def parse_values(text: str, *, field: str, unit: str) -> np.ndarray:
    """Numbers from a command-line value: ``"1,2,4"`` (a list) or ``"1:100:50"`` (50 values
    from 1 to 100, evenly spaced) or ``"1:100:50:log"`` (logarithmically spaced)."""
    try:
        if ":" in text:
            parts = text.split(":")
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
            spacing = parts[3] if len(parts) > 3 else "lin"
            if count < 1 or spacing not in ("lin", "log") or len(parts) > 4:
                raise ValueError
            if spacing == "log":
                if start <= 0:
                    raise ValueError
                return np.geomspace(start, stop, count)
            return np.linspace(start, stop, count)
        values = np.array([float(v) for v in text.split(",") if v.strip()])
    except ValueError:
        raise InputError(field, text, "a list 1,2,4 or a range start:stop:count[:log]",
                         unit=unit) from None
    if values.size == 0:
        raise InputError(field, text, "at least one value", unit=unit)
    return values
