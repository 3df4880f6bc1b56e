r"""Track cross-sections of the 2.5D model: frozen dataclasses in SI units.

Field names are those of the scenario section ``[track]`` (:mod:`railvib.scenario.track`): pads
are given per rail seat, sleepers and ballast per whole sleeper (both rails), as they are
measured. The 2.5D model smears them per metre of track (properties ``*_per_length``):
:math:`\bar k_p = k_p / d`, :math:`\bar c_p = c_p / d`, :math:`\bar k_b = k_b / d`, ... with d
the sleeper (or fastening) spacing (paper section 2.2).

Each field declares its unit, description and limits once, here (:mod:`railvib.quantities`);
the scenario section takes them from these declarations, and the rules between fields (a
sleeper longer than the gauge) are the ``__post_init__`` checks, which the scenario runs too.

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

from collections.abc import Mapping
from dataclasses import MISSING, dataclass, fields
from typing import Any

import numpy as np

from railvib.errors import InputError
from railvib.quantities import check_quantities, quantity

__all__ = ["MIN_CLEARANCE", "BallastedTrack", "SlabTrack", "receiver_clearance", "track_from_values"]

MIN_CLEARANCE = 0.1
"""Smallest distance [m] of a receiver from the footprint (horizontally or in depth): the
evanescent field near the footprint edge decays over that distance, which the wavenumber
integrations resolve."""

_NOT_PHYSICS = ("preset", "description", "type", "foundation")


@dataclass(frozen=True, kw_only=True)
class _Rails:
    """The two rails on their pads: the fields every track type shares."""

    rail_bending_stiffness: float = quantity(
        unit="N m^2", gt=0, description="bending stiffness E I of one rail")
    rail_mass_per_length: float = quantity(unit="kg/m", gt=0, description="mass of one rail per metre")
    rail_loss_factor: float = quantity(0.01, unit="-", ge=0, lt=1, description="loss factor of the rail")
    # from 0.6 m narrow gauge to the 1.676 m broad gauge, with room on both sides
    gauge: float = quantity(1.435, unit="m", gt=0.5, lt=2.0,
                            description="distance between the rails (track gauge)")
    rail_crown_radius: float = quantity(
        0.3, unit="m", gt=0, description="transverse radius of the rail head crown (Hertz contact)")
    hertz_constant: float | None = quantity(
        None, unit="N/m^1.5", gt=0,
        description="Hertz contact constant K_Hz; computed from the wheel and rail radii when absent")
    pad_stiffness: float = quantity(unit="N/m", gt=0, description="stiffness of one rail pad (per rail seat)")
    pad_damping: float = quantity(unit="N s/m", ge=0, description="viscous damping of one rail pad")


@dataclass(frozen=True, kw_only=True)
class BallastedTrack(_Rails):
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

    sleeper_mass: float = quantity(unit="kg", gt=0, description="mass of one whole sleeper")
    # 0.6-0.75 m in service; the limits keep a sleeper bay a bay, not a point or a span
    sleeper_spacing: float = quantity(unit="m", gt=0.2, lt=2.0, description="distance between sleepers")
    sleeper_length: float = quantity(unit="m", gt=0, description="length of a sleeper across the track")
    sleeper_width: float = quantity(unit="m", gt=0, description="width of a sleeper along the track")
    sleeper_rotational_inertia: float = quantity(
        unit="kg m^2", ge=0, description="rocking inertia of one sleeper about the track axis")
    ballast_stiffness: float = quantity(unit="N/m", gt=0, description="ballast stiffness under one sleeper")
    ballast_damping: float = quantity(unit="N s/m", ge=0, description="ballast damping under one sleeper")
    ballast_mass: float = quantity(0.0, unit="kg", ge=0, description="participating ballast mass per sleeper")
    ballast_width: float = quantity(
        unit="m", gt=0, description="width 2b of the ballast footprint on the soil")

    def __post_init__(self) -> None:
        check_quantities(self)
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
class SlabTrack(_Rails):
    """Two rails on pads (or a continuous elastomer) on a slab resting on the soil.

    The slab is an Euler–Bernoulli beam along the track (bending stiffness, mass, loss factor),
    rigid across it (vertical motion and rocking, rocking inertia of a uniform strip
    m_sl w_sl^2 / 12, no torsional stiffness); its width is the footprint on the soil. This also
    covers embedded street tram track: give the elastomer stiffness and damping per
    `fastening_spacing` metres of rail. Keyword-only parameters in SI units.
    """

    fastening_spacing: float = quantity(
        unit="m", gt=0, lt=2.0,
        description="distance between rail fastenings (for a continuous embedding: the length "
                    "that pad_stiffness and pad_damping refer to)")
    slab_bending_stiffness: float = quantity(unit="N m^2", gt=0, description="bending stiffness of the slab")
    slab_mass_per_length: float = quantity(unit="kg/m", gt=0, description="mass of the slab per metre")
    slab_loss_factor: float = quantity(0.02, unit="-", ge=0, lt=1, description="loss factor of the slab")
    slab_width: float = quantity(unit="m", gt=0, description="width of the slab on the soil")

    def __post_init__(self) -> None:
        check_quantities(self)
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


def receiver_clearance(r, half_width) -> np.ndarray:
    """Distance [m] of each receiver (rows of x, y, z) outside the footprint |x| <= half_width
    [m] at the surface, or its depth below it: the length over which the evanescent field
    decays, shape (n_receiver,). A receiver needs at least :data:`MIN_CLEARANCE`."""
    r = np.asarray(r, dtype=float)
    return np.maximum(np.abs(r[:, 0]) - half_width, r[:, 2])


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
