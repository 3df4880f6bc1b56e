r"""Local rail defects as rail-head profiles: steps, joints, dipped welds, crossings.

Each defect is a small frozen object with its parameters in SI units (the field names of the
scenario, :mod:`railvib.scenario.defects`). A rail defect gives the **height of the rail head**
:math:`h(y)` [m, positive up, as measured] at positions y along the track; the wheel rolls on
its upper envelope (:mod:`.trajectory`), so that it meets a step up at the edge. A crossing gives
the wheel-centre dip directly (the transfer from the wing rail to the nose) and a factor on the
rail support stiffness.

Notation
--------
=====  ================  =============================================  =====
h      height            rail-head height, up positive                  m
y_d    position          position of the defect along the track         m
g      gap               gap between the rail ends of a joint           m
Δh     height_mismatch   rail end after the gap minus the one before    m
α      dip_angle_*       slope of a dipped rail end at the gap          rad
L      length            length of a dip or of a crossing's transfer    m
=====  ================  =============================================  =====
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from railvib.errors import InputError

GAP_DEPTH = 0.05
"""Depth [m] given to the rail head in a joint gap: deeper than a wheel can reach into a gap of
up to 0.1 m (g²/(8R) < 4 mm for R > 0.3 m), so the wheel bridges it on the rail ends."""


def check(name: str, value: float, allowed: str, *, unit: str, low=None, high=None,
          strict_low=False) -> float:
    """`value` as float, or an :class:`InputError` naming `name` when out of bounds."""
    v = float(value)
    bad = not math.isfinite(v)
    bad |= low is not None and (v <= low if strict_low else v < low)
    bad |= high is not None and v > high
    if bad:
        raise InputError(name, v, allowed, unit=unit)
    return v


class RailDefect:
    """Base class: no height change, no wheel-centre dip, unchanged support."""

    def rail_height(self, y):
        """Rail-head height [m, up positive] at positions `y` [m] (same shape)."""
        return np.zeros_like(np.asarray(y, dtype=float))

    def centre_offset(self, y):
        """Direct wheel-centre offset [m, up positive] at `y` [m] (after the envelope)."""
        return np.zeros_like(np.asarray(y, dtype=float))

    def support_factor(self, y):
        """Factor [-] on the pad and ballast stiffness of a sleeper at `y` [m]."""
        return np.ones_like(np.asarray(y, dtype=float))

    def extent(self) -> tuple[float, float]:
        """The stretch of track [m] where the defect acts."""
        p = getattr(self, "position", 0.0)
        return p, p


@dataclasses.dataclass(frozen=True)
class StepUp(RailDefect):
    """A step up of `height` [m] on the rail head at `position` [m]: the rail is higher after."""

    height: float
    position: float = 0.0
    type = "step_up"

    def __post_init__(self):
        check("defect.height", self.height, "in (0, 0.05]", unit="m", low=0, high=0.05,
              strict_low=True)

    def rail_height(self, y):
        return np.where(np.asarray(y, dtype=float) >= self.position, self.height, 0.0)


@dataclasses.dataclass(frozen=True)
class StepDown(RailDefect):
    """A step down of `height` [m] at `position` [m]: the rail is lower after it."""

    height: float
    position: float = 0.0
    type = "step_down"

    def __post_init__(self):
        check("defect.height", self.height, "in (0, 0.05]", unit="m", low=0, high=0.05,
              strict_low=True)

    def rail_height(self, y):
        return np.where(np.asarray(y, dtype=float) >= self.position, -self.height, 0.0)


def Step(*, height: float, position: float = 0.0) -> StepUp | StepDown:
    """A step of signed `height` [m]: positive is a :class:`StepUp`, negative a
    :class:`StepDown`."""
    if height > 0:
        return StepUp(height=height, position=position)
    if height < 0:
        return StepDown(height=-height, position=position)
    raise InputError("defect.height", height, "!= 0", unit="m")


@dataclasses.dataclass(frozen=True)
class Joint(RailDefect):
    """A rail joint at `position` [m]: a `gap` [m], the rail after it higher by
    `height_mismatch` [m], and rail ends dipped with the slopes `dip_angle_before` and
    `dip_angle_after` [rad] at the gap, each bent over `dip_length` [m] as a parabola
    (h = -α s²/(2 L) at the distance L - s from the end, slope α at the end, depth α L / 2)."""

    gap: float = 0.005
    height_mismatch: float = 0.0
    dip_angle_before: float = 0.0
    dip_angle_after: float = 0.0
    dip_length: float = 0.5
    position: float = 0.0
    type = "joint"

    def __post_init__(self):
        check("defect.gap", self.gap, "in [0, 0.1]", unit="m", low=0, high=0.1)
        check("defect.height_mismatch", abs(self.height_mismatch), "in [-0.05, 0.05]",
              unit="m", high=0.05)
        for name in ("dip_angle_before", "dip_angle_after"):
            check(f"defect.{name}", getattr(self, name), "in [0, 0.1]", unit="rad", low=0,
                  high=0.1)
        check("defect.dip_length", self.dip_length, "in (0, 5]", unit="m", low=0, high=5,
              strict_low=True)

    def rail_height(self, y):
        y = np.asarray(y, dtype=float)
        L, half = self.dip_length, self.gap / 2
        end_before, end_after = self.position - half, self.position + half
        s_before = np.clip(y - (end_before - L), 0.0, L)
        before = -self.dip_angle_before * s_before**2 / (2 * L)
        s_after = np.clip((end_after + L) - y, 0.0, L)
        after = self.height_mismatch - self.dip_angle_after * s_after**2 / (2 * L)
        h = np.where(y < self.position, before, after)
        return np.where((y > end_before) & (y < end_after), -GAP_DEPTH, h)

    def extent(self):
        return (self.position - self.gap / 2 - self.dip_length,
                self.position + self.gap / 2 + self.dip_length)


@dataclasses.dataclass(frozen=True)
class DippedWeld(RailDefect):
    """A cosine dip of `depth` [m] and `length` [m] centred at `position` [m]:
    h = -(depth/2)(1 + cos(2π (y - y_d)/length)) for |y - y_d| < length/2."""

    depth: float
    length: float
    position: float = 0.0
    type = "dipped_weld"

    def __post_init__(self):
        check("defect.depth", self.depth, "in (0, 0.05]", unit="m", low=0, high=0.05,
              strict_low=True)
        check("defect.length", self.length, "in (0, 10]", unit="m", low=0, high=10,
              strict_low=True)

    def rail_height(self, y):
        s = np.asarray(y, dtype=float) - self.position
        dip = -0.5 * self.depth * (1 + np.cos(2 * np.pi * s / self.length))
        return np.where(np.abs(s) < self.length / 2, dip, 0.0)

    def extent(self):
        return self.position - self.length / 2, self.position + self.length / 2


@dataclasses.dataclass(frozen=True)
class Crossing(RailDefect):
    """A turnout crossing at `position` [m] (the nose tip).

    The wheel centre dips by `depth` [m] while it transfers from the wing rail to the nose: a
    V over `length` [m], descending linearly along the wing rail to the transfer at `position`
    and rising linearly along the nose (the simplest trajectory with the kink where the nose
    takes the wheel). The pads and ballast of the sleepers within `support_length` [m] centred
    on `position` are `support_stiffness_factor` times stiffer.
    """

    depth: float
    length: float = 0.4
    support_stiffness_factor: float = 1.0
    support_length: float = 3.0
    position: float = 0.0
    type = "crossing"

    def __post_init__(self):
        check("defect.depth", self.depth, "in (0, 0.05]", unit="m", low=0, high=0.05,
              strict_low=True)
        check("defect.length", self.length, "in (0, 5]", unit="m", low=0, high=5,
              strict_low=True)
        check("defect.support_stiffness_factor", self.support_stiffness_factor, "in (0, 100]",
              unit="-", low=0, high=100, strict_low=True)
        check("defect.support_length", self.support_length, "in [0, 50]", unit="m", low=0,
              high=50)

    def centre_offset(self, y):
        s = np.abs(np.asarray(y, dtype=float) - self.position) / (self.length / 2)
        return np.where(s < 1, -self.depth * (1 - s), 0.0)

    def support_factor(self, y):
        inside = np.abs(np.asarray(y, dtype=float) - self.position) <= self.support_length / 2
        return np.where(inside, self.support_stiffness_factor, 1.0)

    def extent(self):
        half = max(self.length, self.support_length) / 2
        return self.position - half, self.position + half
