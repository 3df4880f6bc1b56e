"""The time-domain track: one rail on discrete sleepers, pads, ballast and the coupled
lumped-mass foundation (DESIGN.md section 3.4).

Modules, in the order of the method:

``support``    one rail's share of the track fields (the halving), :class:`Foundation`
``beam``       Euler-Bernoulli rail elements and Hermite shape functions
``assembly``   :func:`assemble_track`: the banded (skyline) M, C, K of the one-rail track
``fitting``    the foundation fitted to a rail receptance (the 2.5D one of the same site)

The sparse linear algebra the time loop runs on these matrices (skyline factor, twisted solve,
products) is in :mod:`railvib._linalg`.
"""

from railvib.track.assembly import TrackModel, assemble_track, elements_per_bay
from railvib.track.fitting import (
    fit_foundation,
    foundation_for_site,
    lumped_receptance,
)
from railvib.track.support import DEFAULT_TRACK, Foundation, OneRailTrack, lysmer_foundation

__all__ = [
    "DEFAULT_TRACK",
    "Foundation",
    "OneRailTrack",
    "TrackModel",
    "assemble_track",
    "elements_per_bay",
    "fit_foundation",
    "foundation_for_site",
    "lumped_receptance",
    "lysmer_foundation",
]
