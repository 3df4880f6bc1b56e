"""A results file read for a report holds numbers railvib could have written, or is refused.

A file with flipped bytes or edited values still opens; its figures would then show 5e303 m/s
as if computed. :func:`check_plausible` refuses, with one line naming the variable, its first
bad value and its unit:

- a finite value of magnitude above :data:`MAX_MAGNITUDE` (in the variable's stored SI unit or
  dB; complex values by their real and imaginary parts). Every quantity railvib writes is far
  below it: forces ~1e5 N, velocities ~1e-3 m/s, frequencies ~1e3 Hz, stiffnesses ~1e10 N/m;
- a value that is not finite (NaN, +inf or -inf), except in a level in decibels (units whose
  first word is ``dB`` or ``VdB``), where NaN and -inf are the level of a zero velocity (a
  component zero by symmetry).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from railvib.errors import FileError

MAX_MAGNITUDE = 1e12
"""The largest magnitude of a number in a results file (stored SI unit or dB)."""
LEVEL_UNITS = ("dB", "VdB")
"""First words of the units of levels in decibels (``dB re 1e-9 m/s``, ``VdB re 2.54e-8 m/s``)."""


def check_plausible(dataset: xr.Dataset, source: str | Path) -> None:
    """Raise :class:`~railvib.errors.FileError` naming `source` and the variable if a number of
    `dataset` is absurd or not finite (see the module docstring)."""
    for name, variable in {**dataset.coords, **dataset.data_vars}.items():
        values = np.asarray(variable.values)
        if values.dtype.kind not in "iufc" or values.size == 0:
            continue
        parts = (values.real, values.imag) if values.dtype.kind == "c" else (values,)
        unit = str(variable.attrs.get("units", ""))
        level = unit.split(" ")[0] in LEVEL_UNITS
        for part in parts:
            part = part.astype(np.float64, copy=False)
            finite = np.isfinite(part)
            bad = finite & (np.abs(part) > MAX_MAGNITUDE)
            bad |= np.isposinf(part) if level else ~finite
            if bad.any():
                value = float(part.ravel()[np.flatnonzero(bad.ravel())[0]])
                shown = f"{value:g}" + (f" [{unit}]" if unit else "")
                raise FileError(f"{source}: variable {str(name)!r} = {shown}: not a number railvib "
                                f"writes (every value must be finite and at most "
                                f"{MAX_MAGNITUDE:g} in magnitude; a damaged or edited file?)")
