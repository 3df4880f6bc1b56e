r"""Wheel flats: a local loss of wheel radius that meets the rail once per revolution.

The flat reduces the distance from the wheel centre to the rail by :math:`\Delta r(s)` at the
rolling distance :math:`s` from the flat's centre (periodic with the circumference
:math:`2\pi R`), so the compression of the contact drops by :math:`\Delta r`.

New flat (sharp edges, chord L, half angle :math:`\sin\varphi_0 = L/(2R)`, depth
:math:`d = R(1-\cos\varphi_0)`): the wheel tips over the edges of the chord; with the rotation
:math:`\varphi = s/R` the lowest point of the wheel is the leading or trailing edge, so

.. math:: \Delta r = R - R\cos(\varphi_0 - |\varphi|), \quad |\varphi| < \varphi_0 .

Rounded flat (worn, same length and depth): :math:`\Delta r = \tfrac d2 (1 + \cos(2\pi s/L))`
for :math:`|s| < L/2`. Length and depth are linked by the chord: :math:`d = R - \sqrt{R^2 -
L^2/4}` (FACTS.md).

Notation
--------
=====  ============  ======================================  =====
L      length        chord length of the flat                m
d      depth         depth of the flat                       m
R      wheel_radius  wheel radius                            m
s      rolling       rolling distance from the flat centre   m
Δr     reduction     loss of radius under the wheel centre   m
=====  ============  ======================================  =====
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from railvib.errors import InputError
from railvib.quantities import check_quantities, quantity


@dataclasses.dataclass(frozen=True)
class WheelFlat:
    """A flat on wheel number `wheel` (1 = leading), of chord `length` or `depth` [m] (exactly
    one), ``shape`` ``"new"`` or ``"rounded"``, whose centre meets the rail first when that
    wheel is at `first_impact` [m], then once per revolution after it."""

    wheel: int = quantity(1, unit="-", ge=1, integer=True,
                          description="number of the wheel with the flat, 1 = leading")
    length: float | None = quantity(None, unit="m", gt=0, le=0.2, description="chord length of the flat")
    depth: float | None = quantity(None, unit="m", gt=0, le=0.01, description="depth of the flat")
    shape: str = "rounded"
    first_impact: float = quantity(
        0.0, unit="m", description="position along the track of the first impact, y")
    type = "wheel_flat"

    SHAPES = ("new", "rounded")
    """The shapes of a flat: new (sharp edges) or rounded (worn)."""

    def __post_init__(self):
        check_quantities(self, where="defect")
        if (self.length is None) == (self.depth is None):
            raise InputError("defect.length", self.length, "give exactly one of length and depth",
                             unit="m")
        if self.shape not in self.SHAPES:
            raise InputError("defect.shape", self.shape, "one of: " + ", ".join(self.SHAPES))

    def chord_and_depth(self, wheel_radius: float) -> tuple[float, float]:
        """Chord length and depth [m] on a wheel of `wheel_radius` [m]."""
        R = wheel_radius
        if self.length is not None:
            if self.length >= 2 * R:
                raise InputError("defect.length", self.length, f"< 2 R = {2 * R:g}", unit="m")
            return self.length, R - math.sqrt(R * R - self.length**2 / 4)
        if self.depth >= R:
            raise InputError("defect.depth", self.depth, f"< R = {R:g}", unit="m")
        return 2 * math.sqrt(2 * R * self.depth - self.depth**2), self.depth

    def radius_reduction(self, position, *, wheel_radius: float):
        """Δr [m] when the flat wheel is at track `position` [m] (any shape)."""
        R = wheel_radius
        L, d = self.chord_and_depth(R)
        circumference = 2 * math.pi * R
        rolled = np.asarray(position, dtype=float) - self.first_impact
        s = rolled - circumference * np.round(rolled / circumference)
        if self.shape == "new":
            phi0 = math.asin(L / (2 * R))
            phi = np.abs(s) / R
            out = np.where(phi < phi0, R - R * np.cos(phi0 - np.minimum(phi, phi0)), 0.0)
        else:
            out = np.where(np.abs(s) < L / 2, 0.5 * d * (1 + np.cos(2 * np.pi * s / L)), 0.0)
        return np.where(rolled >= -L / 2, out, 0.0)

    def extent(self) -> tuple[float, float]:
        return self.first_impact, self.first_impact
