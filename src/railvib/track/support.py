"""The parameters of the one-rail time-domain track, and the lumped foundation.

The time-domain model carries **one rail and half the vehicle**. The track fields are given as
they are measured (:mod:`railvib.scenario.track`): pads per rail seat, sleeper mass, ballast
stiffness and damping per whole sleeper (both rails). The one-rail model therefore takes

=========================  ======================================================
rail                       one rail: ``rail_bending_stiffness``, ``rail_mass_per_length``
pad                        one rail seat: ``pad_stiffness``, ``pad_damping`` as given
sleeper                    half a sleeper: ``sleeper_mass / 2``
ballast                    half of it: ``ballast_stiffness / 2``, ``ballast_damping / 2``,
                           ``ballast_mass / 2`` (lumped with the foundation mass)
foundation                 half of each :class:`Foundation` value (given per whole sleeper)
=========================  ======================================================

:class:`Foundation` holds the coupled lumped-mass foundation of Kouroussis et al. (Soil Dyn.
Earthq. Eng. 31, 2011) **per whole sleeper**, like the ballast: a mass m_f on (k_f, d_f) to the
fixed base, neighbours coupled by (k_c, d_c).
"""

from __future__ import annotations

import dataclasses
import math

from railvib.errors import InputError, NotImplementedStepError
from railvib.quantities import check_quantities, quantity

DEFAULT_TRACK = "ballasted_tram_54e1"
"""Track preset taken when no track is given."""


@dataclasses.dataclass(frozen=True)
class Foundation:
    """Coupled lumped-mass foundation, per whole sleeper (both rails).

    Each value declares its unit, description and limits once (:mod:`railvib.quantities`); the
    scenario section ``[track.foundation]`` takes them from here.

    Parameters
    ----------
    mass
        m_f [kg].
    stiffness
        k_f to the fixed base [N/m].
    damping
        d_f to the fixed base [N s/m].
    coupling_stiffness
        k_c between neighbouring masses [N/m].
    coupling_damping
        d_c between neighbouring masses [N s/m].
    source
        Where the values come from: ``"given"``, ``"fitted"`` or ``"lysmer estimate"``.
    fitting_error
        Relative RMS error of the fitted rail receptance [-] (None unless fitted).
    """

    mass: float = quantity(unit="kg", gt=0,
                           description="foundation mass m_f per whole sleeper (both rails)")
    stiffness: float = quantity(unit="N/m", gt=0, description="direct stiffness k_f per sleeper")
    damping: float = quantity(unit="N s/m", ge=0, description="direct damping d_f per sleeper")
    coupling_stiffness: float = quantity(
        0.0, unit="N/m", ge=0, description="coupling stiffness k_c between neighbouring masses")
    coupling_damping: float = quantity(
        0.0, unit="N s/m", ge=0, description="coupling damping d_c between neighbouring masses")
    source: str = "given"
    fitting_error: float | None = quantity(
        None, unit="-", ge=0, description="relative RMS error of the fitted rail receptance")

    def __post_init__(self) -> None:
        check_quantities(self, where="foundation")

    @classmethod
    def from_any(cls, value) -> Foundation:
        """A :class:`Foundation` from itself, a mapping or an object with the same fields."""
        if isinstance(value, Foundation):
            return value
        names = ("mass", "stiffness", "damping", "coupling_stiffness", "coupling_damping")
        get = value.get if isinstance(value, dict) else lambda n, d=None: getattr(value, n, d)
        missing = [n for n in names[:3] if get(n) is None]
        if missing:
            raise InputError(f"foundation.{missing[0]}", ..., "is required")
        return cls(**{n: float(get(n, 0.0) or 0.0) for n in names})

    def as_attrs(self) -> dict:
        """The values as flat result attributes (per whole sleeper)."""
        return {"foundation_mass": self.mass, "foundation_stiffness": self.stiffness,
                "foundation_damping": self.damping,
                "foundation_coupling_stiffness": self.coupling_stiffness,
                "foundation_coupling_damping": self.coupling_damping,
                "foundation_source": self.source,
                "foundation_fitting_error": (float("nan") if self.fitting_error is None
                                             else self.fitting_error)}


@dataclasses.dataclass(frozen=True)
class OneRailTrack:
    """The track seen by one rail, every value already halved where it must be (module doc)."""

    rail_bending_stiffness: float      # N m^2
    rail_mass_per_length: float        # kg/m
    rail_loss_factor: float            # -
    pad_stiffness: float               # N/m, one rail seat
    pad_damping: float                 # N s/m, one rail seat
    sleeper_mass: float                # kg, half sleeper
    ballast_stiffness: float           # N/m, half sleeper
    ballast_damping: float             # N s/m, half sleeper
    ballast_mass: float                # kg, half sleeper
    sleeper_spacing: float             # m
    rail_crown_radius: float           # m
    hertz_constant: float | None       # N/m^1.5

    @classmethod
    def from_track(cls, track) -> OneRailTrack:
        """One rail's share of `track`: a preset name, None (the default preset), a mapping of
        the scenario track fields, or an object with those fields (a track dataclass or a
        validated scenario section)."""
        if track is None or isinstance(track, str):
            from railvib.scenario import preset_values

            track = preset_values("track", track or DEFAULT_TRACK)
        get = track.get if isinstance(track, dict) else lambda n, d=None: getattr(track, n, d)
        kind = get("type", None)
        if kind == "slab" or get("slab_bending_stiffness", None) is not None:
            raise NotImplementedStepError("slab and embedded track in the time-domain "
                                          "vehicle/track model (ballasted only)", "issue 6")

        def value(name, default=None):
            v = get(name, default)
            if v is None:
                raise InputError(f"track.{name}", ..., "is required")
            v = float(v)
            if not math.isfinite(v) or v < 0:
                raise InputError(f"track.{name}", v, ">= 0 and finite")
            return v

        spacing = value("sleeper_spacing")
        if spacing <= 0:
            raise InputError("track.sleeper_spacing", spacing, "> 0", unit="m")
        hertz = get("hertz_constant", None)
        return cls(rail_bending_stiffness=value("rail_bending_stiffness"),
                   rail_mass_per_length=value("rail_mass_per_length"),
                   rail_loss_factor=value("rail_loss_factor", 0.01),
                   pad_stiffness=value("pad_stiffness"), pad_damping=value("pad_damping"),
                   sleeper_mass=value("sleeper_mass") / 2,
                   ballast_stiffness=value("ballast_stiffness") / 2,
                   ballast_damping=value("ballast_damping") / 2,
                   ballast_mass=value("ballast_mass", 0.0) / 2,
                   sleeper_spacing=spacing,
                   rail_crown_radius=value("rail_crown_radius", 0.3),
                   hertz_constant=None if hertz is None else float(hertz))


def lysmer_foundation(track, *, shear_modulus: float, poisson_ratio: float,
                      density: float) -> Foundation:
    """First guess of the foundation per whole sleeper from Lysmer's analog (FACTS.md): a
    footing of the area ``ballast_width x sleeper_spacing`` (equivalent radius r0) on a
    halfspace: k_f = 4 G r0/(1-ν), d_f = 3.4 r0² √(Gρ)/(1-ν), m_f = 0.27 ρ r0³/(1-ν); no
    coupling. `shear_modulus` [Pa], `poisson_ratio` [-], `density` [kg/m^3]."""
    if track is None or isinstance(track, str):
        from railvib.scenario import preset_values

        track = preset_values("track", track or DEFAULT_TRACK)
    get = track.get if isinstance(track, dict) else lambda n, d=None: getattr(track, n, d)
    width = float(get("ballast_width", None) or get("sleeper_length", 2.4))
    r0 = math.sqrt(width * float(get("sleeper_spacing")) / math.pi)
    G, nu, rho = shear_modulus, poisson_ratio, density
    return Foundation(mass=0.27 * rho * r0**3 / (1 - nu), stiffness=4 * G * r0 / (1 - nu),
                      damping=3.4 * r0**2 * math.sqrt(G * rho) / (1 - nu),
                      source="lysmer estimate")
