"""The parameters of the one-rail time-domain track, and the lumped foundation.

The time-domain model carries **one rail and half the vehicle**. The track
(:class:`railvib.track_soil.BallastedTrack`, the same object the 2.5D model takes) is given as
it is measured: pads per rail seat, sleeper mass, ballast stiffness and damping per whole
sleeper (both rails). The one-rail model therefore takes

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
        """One rail's share of `track`, a :class:`railvib.track_soil.BallastedTrack` (already
        validated); a :class:`OneRailTrack` is returned as it is."""
        from railvib.track_soil.sections import BallastedTrack, SlabTrack

        if isinstance(track, OneRailTrack):
            return track
        if isinstance(track, SlabTrack):
            raise NotImplementedStepError("vehicle/track interaction on slab or embedded track "
                                          "(only ballasted track is built in the time domain)",
                                          "issue 15")
        if not isinstance(track, BallastedTrack):
            raise InputError("track", type(track).__name__, "a BallastedTrack (the time-domain "
                             "model builds one rail's share of it)")
        return cls(rail_bending_stiffness=track.rail_bending_stiffness,
                   rail_mass_per_length=track.rail_mass_per_length,
                   rail_loss_factor=track.rail_loss_factor,
                   pad_stiffness=track.pad_stiffness, pad_damping=track.pad_damping,
                   sleeper_mass=track.sleeper_mass / 2,
                   ballast_stiffness=track.ballast_stiffness / 2,
                   ballast_damping=track.ballast_damping / 2,
                   ballast_mass=track.ballast_mass / 2,
                   sleeper_spacing=track.sleeper_spacing,
                   rail_crown_radius=track.rail_crown_radius,
                   hertz_constant=track.hertz_constant)


def lysmer_foundation(track, layer) -> Foundation:
    """First guess of the foundation per whole sleeper from Lysmer's analog (FACTS.md): a
    footing of the area ``ballast_width x sleeper_spacing`` (equivalent radius r0) of `track` (a
    :class:`railvib.track_soil.BallastedTrack`) on a halfspace of the soil `layer` (a
    :class:`railvib.soil.Layer`, shear modulus G, Poisson's ratio ν, density ρ):
    k_f = 4 G r0/(1-ν), d_f = 3.4 r0² √(Gρ)/(1-ν), m_f = 0.27 ρ r0³/(1-ν); no coupling."""
    r0 = math.sqrt(track.ballast_width * track.sleeper_spacing / math.pi)
    G, nu, rho = layer.shear_modulus, layer.poisson_ratio, layer.density
    return Foundation(mass=0.27 * rho * r0**3 / (1 - nu), stiffness=4 * G * r0 / (1 - nu),
                      damping=3.4 * r0**2 * math.sqrt(G * rho) / (1 - nu),
                      source="lysmer estimate")
