"""Static rail deflection of the FE track against the exact infinite beam on discrete elastic
supports (transfer matrices of one periodic cell and its decaying Bloch waves, in the dynamics
references of the validation checks)."""

from __future__ import annotations

import numpy as np
import pytest

from railvib.track import Foundation, OneRailTrack, assemble_track
from railvib.validation.checks.references_dynamics import discrete_support_deflection

EI, MASS, SPACING = 4.935e6, 54.8, 0.75
K_PAD, K_BALLAST_HALF, K_FOUNDATION = 150e6, 60e6, 300e6     # foundation per whole sleeper


def track():
    return OneRailTrack(rail_bending_stiffness=EI, rail_mass_per_length=MASS,
                        rail_loss_factor=0.01, pad_stiffness=K_PAD, pad_damping=1e4,
                        sleeper_mass=110.0, ballast_stiffness=K_BALLAST_HALF,
                        ballast_damping=3e4, ballast_mass=0.0, sleeper_spacing=SPACING,
                        rail_crown_radius=0.3, hertz_constant=None)


def support_stiffness():
    """Static stiffness of one rail seat: pad, half ballast and half foundation in series."""
    return 1.0 / (1 / K_PAD + 1 / K_BALLAST_HALF + 1 / (K_FOUNDATION / 2))


def exact_deflection(points, *, force, offset, k):
    """w(x) [m] at `points` >= 0 [m] from a load at distance `offset` after a support, on
    supports of stiffness `k` [N/m] (the reference of the validation checks)."""
    return discrete_support_deflection(points, force=force, offset=offset,
                                       bending_stiffness=EI, spacing=SPACING,
                                       support_stiffness=k)


@pytest.mark.parametrize("offset", [0.0, SPACING / 2], ids=["above_sleeper", "midspan"])
def test_static_deflection_matches_infinite_beam_on_discrete_supports(offset):
    foundation = Foundation(mass=400.0, stiffness=K_FOUNDATION, damping=1e6)
    model = assemble_track(track(), foundation, y_start=-30 * SPACING, n_sleeper=61,
                           elements_per_bay=4)
    force = 50e3
    u = model.static_displacement([offset], [force])
    points = np.array([0.0, 0.1875, 0.375, 0.75, 1.5, 3.0])
    fe = model.rail_displacement(u, offset + points)
    exact = exact_deflection(points, force=force, offset=offset, k=support_stiffness())
    # Hermite elements are nodally exact for the static beam and the track ends are 22 m (30
    # decay lengths) away, so only round-off separates the two: 1e-8 relative.
    np.testing.assert_allclose(fe[:4], exact[:4], rtol=1e-8)
    # far points are small; compare them on the scale of the deflection under the load
    np.testing.assert_allclose(fe, exact, rtol=0, atol=1e-8 * abs(exact[0]))
    assert 1e-4 < exact[0] < 1e-3                       # a realistic deflection, 0.1-1 mm


def test_midspan_is_softer_than_above_a_sleeper():
    """The exact solutions themselves: a load between sleepers deflects the rail more."""
    k = support_stiffness()
    above = exact_deflection([0.0], force=1.0, offset=0.0, k=k)[0]
    midspan = exact_deflection([0.0], force=1.0, offset=SPACING / 2, k=k)[0]
    assert midspan > above * 1.01
