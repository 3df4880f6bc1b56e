r"""Track cross-sections of the 2.5D model: frozen dataclasses in SI units.

Field names are those of the scenario section ``[track]`` (:mod:`railvib.scenario.track`): pads
are given per rail seat, sleepers and ballast per whole sleeper (both rails), as they are
measured. The 2.5D model smears them per metre of track (properties ``*_per_length``):
:math:`\bar k_p = k_p / d`, :math:`\bar c_p = c_p / d`, :math:`\bar k_b = k_b / d`, ... with d
the sleeper (or fastening) spacing (paper section 2.2).

The scenario keys ``preset``, ``description``, ``type`` and ``foundation`` are not physics of
the 2.5D model: :func:`track_from_values` ignores them (``type`` only picks the class).

Notation
--------
======  ==========================  ==========================================  ========
EI_r    rail_bending_stiffness      bending stiffness of one rail               N m^2
m_r     rail_mass_per_length        mass of one rail per metre                  kg/m
η_r     rail_loss_factor            hysteretic loss factor of the rail          -
w       gauge                       distance between the rails                  m
k_p     pad_stiffness               stiffness of one rail pad                   N/m
c_p     pad_damping                 viscous damping of one rail pad             N s/m
m_s     sleeper_mass                mass of one sleeper                         kg
d       sleeper_spacing             sleeper spacing                             m
L_s     sleeper_length              sleeper length across the track             m
J_s     sleeper_rotational_inertia  rocking inertia of one sleeper              kg m^2
k_b     ballast_stiffness           ballast stiffness under one sleeper         N/m
c_b     ballast_damping             ballast damping under one sleeper           N s/m
m_b     ballast_mass                participating ballast mass per sleeper      kg
2b      ballast_width               width of the footprint on the soil          m
EI_s    slab_bending_stiffness      bending stiffness of the slab               N m^2
m_sl    slab_mass_per_length        slab mass per metre                         kg/m
η_s     slab_loss_factor            hysteretic loss factor of the slab          -
======  ==========================  ==========================================  ========
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import MISSING, dataclass, fields
from typing import Any

from railvib.errors import InputError

__all__ = ["BallastedTrack", "SlabTrack", "track_from_values"]

_NOT_PHYSICS = ("preset", "description", "type", "foundation")


def _number(name: str, value: Any, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(name, value, "a real number", unit=unit)
    if not math.isfinite(value):
        raise InputError(name, value, "finite", unit=unit)
    return float(value)


def _check(obj, rules: dict[str, tuple[str, str]]) -> None:
    """Validate and convert to float every field named in `rules`: name -> (rule, unit)."""
    for name, (rule, unit) in rules.items():
        value = getattr(obj, name)
        if value is None and rule == "> 0 or None":
            continue
        number = _number(name, value, unit)
        ok = {"> 0": number > 0, ">= 0": number >= 0, "> 0 or None": number > 0,
              "in [0, 1)": 0 <= number < 1}[rule]
        if not ok:
            raise InputError(name, value, rule, unit=unit)
        object.__setattr__(obj, name, number)


_RAIL_RULES = {
    "rail_bending_stiffness": ("> 0", "N m^2"), "rail_mass_per_length": ("> 0", "kg/m"),
    "rail_loss_factor": ("in [0, 1)", ""), "gauge": ("> 0", "m"),
    "rail_crown_radius": ("> 0", "m"), "hertz_constant": ("> 0 or None", "N/m^1.5"),
    "pad_stiffness": ("> 0", "N/m"), "pad_damping": (">= 0", "N s/m"),
}


@dataclass(frozen=True, kw_only=True)
class BallastedTrack:
    """Two rails on pads on rigid sleepers (vertical and rocking motion) on a ballast bed.

    The ballast is a bed of distributed springs and dampers under the sleeper, with an optional
    participating mass (half lumped on the sleeper, half on the ballast bottom); the ballast
    bottom is the footprint of width 2b on the soil, rigid across the track (vertical motion
    and rocking) and free along it. All parameters are keyword-only, in SI units (see the
    module notation table).

    Examples
    --------
    >>> from railvib.scenario import preset_values
    >>> track = track_from_values(preset_values("track", "ballasted_tram_54e1"))
    >>> round(track.pad_stiffness_per_length / 1e6, 1)   # 150 MN/m per pad every 0.75 m
    200.0
    """

    rail_bending_stiffness: float
    rail_mass_per_length: float
    pad_stiffness: float
    pad_damping: float
    sleeper_mass: float
    sleeper_spacing: float
    sleeper_length: float
    sleeper_width: float
    sleeper_rotational_inertia: float
    ballast_stiffness: float
    ballast_damping: float
    ballast_width: float
    ballast_mass: float = 0.0
    rail_loss_factor: float = 0.01
    gauge: float = 1.435
    rail_crown_radius: float = 0.3
    hertz_constant: float | None = None

    def __post_init__(self) -> None:
        _check(self, {**_RAIL_RULES,
                      "sleeper_mass": ("> 0", "kg"), "sleeper_spacing": ("> 0", "m"),
                      "sleeper_length": ("> 0", "m"), "sleeper_width": ("> 0", "m"),
                      "sleeper_rotational_inertia": (">= 0", "kg m^2"),
                      "ballast_stiffness": ("> 0", "N/m"), "ballast_damping": (">= 0", "N s/m"),
                      "ballast_mass": (">= 0", "kg"), "ballast_width": ("> 0", "m")})
        if self.sleeper_length <= self.gauge:
            raise InputError("sleeper_length", self.sleeper_length,
                             f"must be > gauge = {self.gauge:g} m (the rails sit on the sleeper)",
                             unit="m")
        if self.sleeper_width >= self.sleeper_spacing:
            raise InputError("sleeper_width", self.sleeper_width,
                             f"must be < sleeper_spacing = {self.sleeper_spacing:g} m", unit="m")

    @property
    def pad_stiffness_per_length(self) -> float:
        """Smeared pad stiffness under one rail, k_p / d [N/m^2]."""
        return self.pad_stiffness / self.sleeper_spacing

    @property
    def pad_damping_per_length(self) -> float:
        """Smeared pad damping under one rail, c_p / d [N s/m^2]."""
        return self.pad_damping / self.sleeper_spacing

    @property
    def sleeper_mass_per_length(self) -> float:
        """Sleeper mass per metre of track, m_s / d [kg/m]."""
        return self.sleeper_mass / self.sleeper_spacing

    @property
    def sleeper_inertia_per_length(self) -> float:
        """Sleeper rocking inertia per metre of track, J_s / d [kg m^2/m]."""
        return self.sleeper_rotational_inertia / self.sleeper_spacing

    @property
    def ballast_stiffness_per_length(self) -> float:
        """Smeared ballast stiffness, k_b / d [N/m^2]."""
        return self.ballast_stiffness / self.sleeper_spacing

    @property
    def ballast_damping_per_length(self) -> float:
        """Smeared ballast damping, c_b / d [N s/m^2]."""
        return self.ballast_damping / self.sleeper_spacing

    @property
    def ballast_mass_per_length(self) -> float:
        """Participating ballast mass per metre of track, m_b / d [kg/m]."""
        return self.ballast_mass / self.sleeper_spacing

    @property
    def footprint_width(self) -> float:
        """Width 2b of the track on the soil [m] (the ballast footprint, at least the sleeper)."""
        return max(self.ballast_width, self.sleeper_length)


@dataclass(frozen=True, kw_only=True)
class SlabTrack:
    """Two rails on pads (or a continuous elastomer) on a slab resting on the soil.

    The slab is an Euler–Bernoulli beam along the track (bending stiffness, mass, loss factor),
    rigid across it (vertical motion and rocking, rocking inertia of a uniform strip
    m_sl w_sl^2 / 12, no torsional stiffness); its width is the footprint on the soil. This also
    covers embedded street tram track: give the elastomer stiffness and damping per
    `fastening_spacing` metres of rail. Keyword-only parameters in SI units.
    """

    rail_bending_stiffness: float
    rail_mass_per_length: float
    pad_stiffness: float
    pad_damping: float
    fastening_spacing: float
    slab_bending_stiffness: float
    slab_mass_per_length: float
    slab_width: float
    slab_loss_factor: float = 0.02
    rail_loss_factor: float = 0.01
    gauge: float = 1.435
    rail_crown_radius: float = 0.3
    hertz_constant: float | None = None

    def __post_init__(self) -> None:
        _check(self, {**_RAIL_RULES,
                      "fastening_spacing": ("> 0", "m"),
                      "slab_bending_stiffness": ("> 0", "N m^2"),
                      "slab_mass_per_length": ("> 0", "kg/m"),
                      "slab_loss_factor": ("in [0, 1)", ""), "slab_width": ("> 0", "m")})
        if self.slab_width <= self.gauge:
            raise InputError("slab_width", self.slab_width,
                             f"must be > gauge = {self.gauge:g} m (the rails sit on the slab)",
                             unit="m")

    @property
    def pad_stiffness_per_length(self) -> float:
        """Smeared pad stiffness under one rail, k_p / d [N/m^2]."""
        return self.pad_stiffness / self.fastening_spacing

    @property
    def pad_damping_per_length(self) -> float:
        """Smeared pad damping under one rail, c_p / d [N s/m^2]."""
        return self.pad_damping / self.fastening_spacing

    @property
    def slab_inertia_per_length(self) -> float:
        """Rocking inertia of the slab per metre, m_sl w_sl^2 / 12 [kg m^2/m]."""
        return self.slab_mass_per_length * self.slab_width**2 / 12.0

    @property
    def footprint_width(self) -> float:
        """Width 2b of the track on the soil [m] (the slab)."""
        return self.slab_width


def track_from_values(values: Mapping[str, Any]) -> BallastedTrack | SlabTrack:
    """A track from scenario values (``[track]`` table or a preset's ``[values]``).

    ``type`` ("ballasted" or "slab") picks the class; ``preset``, ``description`` and
    ``foundation`` are ignored (they are not physics of the 2.5D model); any other unknown key
    is an :class:`~railvib.errors.InputError`.
    """
    kind = values.get("type", "ballasted")
    classes = {"ballasted": BallastedTrack, "slab": SlabTrack}
    if kind not in classes:
        raise InputError("track.type", kind, "one of: ballasted, slab")
    cls = classes[kind]
    names = {f.name for f in fields(cls)}
    args = {k: v for k, v in values.items() if k not in _NOT_PHYSICS}
    unknown = sorted(set(args) - names)
    if unknown:
        raise InputError(f"track.{unknown[0]}", args[unknown[0]],
                         f"is not a field of a {kind} track; allowed: " + ", ".join(sorted(names)))
    missing = sorted(f.name for f in fields(cls) if f.name not in args and f.default is MISSING)
    if missing:
        raise InputError(f"track.{missing[0]}", ..., "is required")
    try:
        return cls(**args)
    except InputError as error:
        raise InputError(f"track.{error.field}", error.value, error.allowed,
                         unit=error.unit) from None
