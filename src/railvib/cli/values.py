"""Numbers from a command-line value: a list ``1,2,4`` or a range ``start:stop:count[:log]``."""

from __future__ import annotations

import numpy as np

from railvib.errors import InputError


def parse_values(text: str, *, field: str, unit: str) -> np.ndarray:
    """Numbers from a command-line value: ``"1,2,4"`` (a list) or ``"1:100:50"`` (50 values
    from 1 to 100, evenly spaced) or ``"1:100:50:log"`` (logarithmically spaced).

    A value that is neither is an :class:`~railvib.errors.InputError` naming `field` and `unit`.

    Examples
    --------
    >>> parse_values("1:100:3:log", field="--frequency", unit="Hz")
    array([  1.,  10., 100.])
    """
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
