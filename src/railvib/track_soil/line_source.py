r"""Line-source transfer mobility (FTA detailed vibration assessment), a derived output.

A line of incoherent point sources along the track, spacing h over a length L centred on the
receiver, gives in each one-third-octave band

.. math:: |H_{line}|^2 = \sum_i h\, \overline{|H(x_r, y_r - y_i, z_r)|^2}, \qquad
          TM_{line} = 10\log_{10}\sum_i h\, 10^{TM_{point,i}/10},

where the overline is the mean of :math:`|H|^2` over the frequencies computed inside the band
(the energy average of the narrow-band point mobility) and :math:`TM_{point}` its level; the
level sum is :func:`railvib.indicators.force_density.line_transfer_mobility_level`. The point
mobilities are those of :func:`railvib.track_soil.transfer_mobility` (vertical component by
default, unit force on each rail).

Notation
--------
=======  ==============  ===========================================  =================
h        spacing         distance between the point sources            m
L        source_length   length of the line of sources                 m
H_line   (result)        line-source transfer mobility                 (m/s)/(N/m^0.5)
=======  ==============  ===========================================  =================
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from railvib.conventions import COMPONENTS
from railvib.errors import InputError
from railvib.indicators.bands import third_octave_bands
from railvib.indicators.force_density import line_transfer_mobility_level
from railvib.track_soil.mobility import transfer_mobility_dataset

__all__ = ["line_source_mobility"]

MOBILITY_REFERENCE = 1e-9
"""Reference of the levels: 1e-9 (m/s)/(N/m^0.5) (the velocity reference per unit force
density)."""


def line_source_mobility(track, soil, distances, *, source_length: float = 30.0,
                         spacing: float = 1.0, f_min: float = 1.0, f_max: float = 100.0,
                         frequencies_per_band: int = 5, depth: float = 0.0,
                         component: str = "z", load: str = "both_rails",
                         tolerance: float = 1e-3) -> xr.Dataset:
    """Line-source transfer mobility in one-third-octave bands at distances from the track.

    Parameters
    ----------
    track, soil
        The track and the soil (see :func:`railvib.track_soil.transfer_mobility`).
    distances
        Receiver distances x from the track centre line [m], shape (n_receiver,).
    source_length
        Length L of the line of sources [m], centred on the receivers, > 0.
    spacing
        Distance h between the point sources [m], > 0.
    f_min, f_max
        Range of the nominal band mid frequencies [Hz].
    frequencies_per_band
        Frequencies per band (log-spaced inside the band) for the energy average, >= 1.
    depth
        Receiver depth [m].
    component
        "x", "y" or "z".

    Returns
    -------
    xarray.Dataset
        ``line_mobility`` (receiver, band) [(m/s)/(N/m^0.5)], ``line_mobility_level``
        (receiver, band) [dB re 1e-9 (m/s)/(N/m^0.5)], coordinates ``band_mid`` [Hz],
        ``band_label``, ``receiver_x`` [m].
    """
    x = np.atleast_1d(np.asarray(distances, float))
    for name, value, unit in (("source_length", source_length, "m"), ("spacing", spacing, "m")):
        if not (np.isfinite(value) and value > 0):
            raise InputError(name, value, "> 0", unit=unit)
    if not (isinstance(frequencies_per_band, int) and frequencies_per_band >= 1):
        raise InputError("frequencies_per_band", frequencies_per_band, "an integer >= 1")
    if component not in COMPONENTS:
        raise InputError("component", component, "one of: x, y, z")
    bands = third_octave_bands(f_min, f_max)
    n_per = frequencies_per_band
    position = (np.arange(n_per) + 0.5) / n_per
    frequency = (bands.lower[:, None] * (bands.upper / bands.lower)[:, None] ** position).ravel()
    n_half = int(np.floor(0.5 * source_length / spacing + 1e-9))
    y = spacing * np.arange(0, n_half + 1)
    # the point mobility is even in y: sources at ±y give the same |H|
    multiplicity = np.where(y == 0, 1.0, 2.0)
    receivers = np.array([(xi, yi, depth) for xi in x for yi in y])
    data = transfer_mobility_dataset(track, soil, frequency, receivers, load=load,
                                     tolerance=tolerance)
    c = COMPONENTS.index(component)
    power = np.abs(data["mobility"].values[:, c, :]) ** 2          # (n_x * n_y, n_f)
    band_power = power.reshape(x.size, y.size, bands.index.size, n_per).mean(axis=-1)
    point_level = 10.0 * np.log10(np.maximum(band_power, 1e-300) / MOBILITY_REFERENCE**2)
    repeated = np.repeat(point_level, multiplicity.astype(int), axis=1)
    level = line_transfer_mobility_level(np.moveaxis(repeated, 1, 0), spacing=spacing, axis=0)
    line = MOBILITY_REFERENCE * 10.0 ** (level / 20.0)
    attrs = {"units": "(m/s)/(N/m^0.5)", "long_name": "line-source transfer mobility"}
    return xr.Dataset(
        {"line_mobility": (("receiver", "band"), line, attrs),
         "line_mobility_level": (("receiver", "band"), level,
                                 {"units": "dB re 1e-9 (m/s)/(N/m^0.5)",
                                  "long_name": "line-source transfer mobility level"})},
        coords={"receiver": ("receiver", np.arange(x.size), {"units": "1",
                                                             "long_name": "receiver index"}),
                "band": ("band", bands.index, {"units": "1", "long_name": "band number"}),
                "band_mid": ("band", bands.mid, {"units": "Hz", "long_name": "mid frequency"}),
                "band_label": ("band", list(bands.labels), {"units": "Hz",
                                                            "long_name": "nominal frequency"}),
                "receiver_x": ("receiver", x, {"units": "m",
                                               "long_name": "distance from the track axis"})},
        attrs={"source_length": float(source_length), "spacing": float(spacing),
               "component": component, "load": load,
               "ky_relative_error": data.attrs["ky_relative_error"]})
