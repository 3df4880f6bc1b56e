"""Dipped joint: the model reduced to one degree of freedom (the wheel on the Hertz spring over
a rigid rail) against an independent integration of that system, and the full model's P2
force against the Jenkins et al. (1974) formula."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.integrate

from railvib.contact import Joint, hertz_constant, irregularities
from railvib.dynamics import simulate
from railvib.dynamics.rigid import rigid_rail_passage
from railvib.validation.checks.references_dynamics import preset_passage_track

TRACK, FOUNDATION = preset_passage_track()   # the default track, Lysmer foundation estimate

SPEED = 30 / 3.6
ALPHA = 0.01                                            # dip angle of each rail end [rad]
JOINT = Joint(gap=0.005, dip_angle_before=ALPHA, dip_angle_after=ALPHA, dip_length=0.5,
              position=0.0)


@pytest.mark.slow
def test_reduced_model_reproduces_the_single_degree_of_freedom_peak(single_wheel):
    wheel = single_wheel
    m, W = float(wheel.unsprung_mass[0]), float(wheel.static_wheel_loads()[0])
    K = hertz_constant(0.34, 0.3)
    grid, r = irregularities([JOINT], y_start=-0.7, y_end=0.3, wheel_radius=[0.34])
    start, duration = -0.52, 0.58 / SPEED
    dt = 2e-6

    def irregularity(t):
        return np.interp(start + SPEED * t, grid, r[0])

    def rhs(t, state):          # m z'' = W - K <z + r>^1.5, z down from first touch
        z, v = state
        delta = z + irregularity(t)
        return [v, (W - K * max(delta, 0.0) ** 1.5) / m]

    z0 = (W / K) ** (2 / 3)
    n = int(duration / dt)
    time = dt * np.arange(n + 1)
    exact = scipy.integrate.solve_ivp(rhs, (0, time[-1]), [z0, 0.0], method="DOP853",
                                      t_eval=time, rtol=1e-10, atol=1e-14, max_step=2e-5)
    exact_force = K * np.maximum(exact.y[0] + irregularity(time), 0) ** 1.5
    _, force, _, _ = rigid_rail_passage(wheel, hertz=[K], grid=grid, irregularity=r,
                                        wheel_start=[start], speed=SPEED, time_step=dt,
                                        n_step=n)
    peak = exact_force.max()
    assert peak > 2 * W                                  # a real impact at the joint
    # Newmark at dt = 2 µs against an 11th-order-accurate solution: the contact period is
    # ~0.9 ms, (π dt/T)²/12 = 4e-6, and the peak sampling error 2e-5: 1e-4
    assert force[0].max() == pytest.approx(peak, rel=1e-4, abs=0)
    np.testing.assert_allclose(force[0], exact_force, rtol=0, atol=2e-3 * peak)


def jenkins_p2(*, static_load, unsprung_mass, track_mass, track_stiffness, track_damping,
               speed, total_angle):
    """P2 [N] of Jenkins et al. (1974), Railway Engineering Journal 3(1), as usually quoted."""
    Mu, Mt, Kt, Ct = unsprung_mass, track_mass, track_stiffness, track_damping
    return static_load + total_angle * speed * np.sqrt(Mu / (Mu + Mt)) * (
        1 - Ct * np.pi / (4 * np.sqrt(Kt * (Mu + Mt)))) * np.sqrt(Kt * Mu)


@pytest.mark.slow
def test_full_model_p2_within_the_jenkins_range(single_wheel):
    wheel = single_wheel
    ds = simulate(wheel, TRACK, [JOINT], SPEED, foundation=FOUNDATION, track_start=-0.8, track_end=0.6)
    t, f = ds.time.values, ds.contact_force[0].values
    P0 = float(ds.static_wheel_load[0])
    Kt = P0 / float(ds.rail_displacement[0, 0])          # static track stiffness under a wheel
    Mu = float(wheel.unsprung_mass[0])
    # Jenkins's British track: Mt = 245 kg, Ct = 55.4 kN s/m; our track's equivalent mass and
    # damping are not single numbers, so the range is half to twice each of them
    options = [jenkins_p2(static_load=P0, unsprung_mass=Mu, track_mass=Mt, track_stiffness=Kt,
                          track_damping=Ct, speed=SPEED, total_angle=2 * ALPHA)
               for Mt in (122.5, 245.0, 490.0) for Ct in (27.7e3, 55.4e3, 110.8e3)]
    quarter = [np.pi / 2 * np.sqrt((Mu + Mt) / Kt) for Mt in (122.5, 490.0)]
    after = t - (0.0 - float(ds.wheel_position[0, 0])) / SPEED
    # P2 is the slow peak after the ~1 kHz P1 oscillation has died out (3 of its periods)
    window = (after > 0.5 * quarter[0]) & (after < 2 * quarter[1])
    p2 = f[window].max()
    t2 = after[window][np.argmax(f[window])]
    assert min(options) <= p2 <= max(options), (p2, min(options), max(options))
    # the unsprung mass on the track spring peaks a quarter period after the slope change
    # (a little earlier with damping): within the quarter periods of the mass range, ± 20 %
    assert 0.8 * quarter[0] < t2 < 1.2 * quarter[1], (t2, quarter)
    p1 = f[(after > 0) & (after < 0.5 * quarter[0])].max()
    assert p1 > p2                                       # P1 above P2, as over real joints
