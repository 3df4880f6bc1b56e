"""A wheel moving slowly on a densely supported rail against the closed-form steady state of
a moving constant load on a Winkler beam, EI w'''' + m v² w'' + k w = F δ(y - vt)."""

from __future__ import annotations

import numpy as np
import pytest

from railvib.dynamics import simulate
from railvib.track import Foundation, OneRailTrack

EI, MASS = 4.935e6, 54.8
SPACING = 0.05
K_PAD, K_BALLAST = 120e6, 240e6                  # per rail seat / per whole sleeper
FOUNDATION = Foundation(mass=2.0, stiffness=2e12, damping=0.0)  # a stiff base: pad + ballast
# one rail's share: half the sleeper and half the ballast (given per whole sleeper)
TRACK = OneRailTrack(rail_bending_stiffness=EI, rail_mass_per_length=MASS, rail_loss_factor=0.01,
                     pad_stiffness=K_PAD, pad_damping=2e3, sleeper_mass=2.0 / 2,
                     ballast_stiffness=K_BALLAST / 2, ballast_damping=4e3 / 2, ballast_mass=0.0,
                     sleeper_spacing=SPACING, rail_crown_radius=0.3, hertz_constant=None)
SPEED = 20.0


def support_stiffness():
    """One rail seat: pad, half the ballast and half the (stiff) base in series [N/m]."""
    return 1 / (1 / K_PAD + 2 / K_BALLAST + 2 / FOUNDATION.stiffness)


def winkler_deflection(xi, *, force, k, speed=SPEED):
    """w(ξ) [m] of the moving load (ξ = y - vt): (F/π) ∫_0^∞ cos(κξ)/P(κ) dκ with
    P = EI κ⁴ - m v² κ² + k, by residues: F Re[i Σ e^{i r |ξ|}/P'(r)] over the two roots r of
    P in the upper half-plane (below the critical speed there are no real roots)."""
    roots = np.roots([EI, 0.0, -MASS * speed**2, 0.0, k])
    upper = roots[roots.imag > 0]
    derivative = 4 * EI * upper**3 - 2 * MASS * speed**2 * upper
    x = np.abs(np.atleast_1d(np.asarray(xi, dtype=float)))[:, None]
    return force * np.real(1j * np.sum(np.exp(1j * upper * x) / derivative, axis=1))


def test_reference_is_the_classical_static_solution_at_rest():
    k = support_stiffness() / SPACING
    beta = (k / (4 * EI)) ** 0.25
    xi = np.array([0.0, 0.3, 1.0, 2.5])
    static = beta / (2 * k) * np.exp(-beta * xi) * (np.cos(beta * xi) + np.sin(beta * xi))
    # the same function by two routes: round-off only
    np.testing.assert_allclose(winkler_deflection(xi, force=1.0, k=k, speed=0.0), static,
                               rtol=1e-9)


@pytest.mark.slow
def test_moving_load_matches_winkler_steady_state(single_wheel):
    wheel = single_wheel
    ds = simulate(wheel, TRACK, [], SPEED, foundation=FOUNDATION, time_step=2e-5,
                  track_start=-1.0, track_end=1.0, n_elements_per_bay=1,
                  record_sleepers=[0.5])
    k = support_stiffness() / SPACING
    force = float(ds.static_wheel_load[0])
    # the load is steady: the contact force stays at the static load (no start transient; the
    # 400 Hz sleeper passing of 5 cm supports moves it by 1e-4, measured): 1e-3
    np.testing.assert_allclose(ds.contact_force[0].values, force, rtol=1e-3)
    late = ds.time.values > 0.6 * float(ds.time[-1])
    under = ds.rail_displacement[0].values[late].mean()
    # β d = 0.12: the exact discrete-support solution (tests/track) differs from the Winkler
    # bed by 5e-6, and the residual dynamics of the wheel over the ripple by ~1e-4: 5e-4
    assert under == pytest.approx(winkler_deflection(0.0, force=force, k=k)[0], rel=5e-4,
                                  abs=0)
    # the deflection shape, read from the force of the pad at y = 0.5 m as the load passes
    xi = float(ds.sleeper_position[0]) - ds.wheel_position[0].values
    shape = ds.pad_force[0].values / support_stiffness()
    window = np.abs(xi) < 1.0
    expected = winkler_deflection(xi[window][::50], force=force, k=k)
    # the same two effects on the scale of the deflection under the load: 1e-3 of it
    np.testing.assert_allclose(shape[window][::50], expected, rtol=0,
                               atol=1e-3 * expected.max())
