"""Validation checks of railvib.track, railvib.contact and railvib.dynamics: static deflection
on discrete supports, a slowly moving load on a Winkler beam, the Hertz drop test, the dipped
joint (one degree of freedom and P2) and the time-step convergence."""

from __future__ import annotations

import numpy as np

from railvib.contact import Joint, StepDown, hertz_constant, irregularities
from railvib.dynamics import maximum_time_step, simulate
from railvib.dynamics.rigid import rigid_rail_passage
from railvib.track import Foundation, OneRailTrack, assemble_track
from railvib.validation.check import CheckResult, Comparison, Curve, Plot, check
from railvib.validation.checks import references_dynamics as ref

MODULE = "dynamics"

RAIL_EI, RAIL_MASS = 4.935e6, 54.8         # UIC 54-like rail [N m², kg/m] (illustrative)


def _relative(reference, computed):
    reference, computed = float(reference), float(computed)
    return reference, computed, abs(computed / reference - 1)


def _on_scale(reference, computed, scale):
    """Worst point of a curve, the error on `scale`: (reference, computed, error)."""
    reference, computed = np.asarray(reference, float), np.asarray(computed, float)
    i = int(np.argmax(np.abs(computed - reference)))
    return float(reference[i]), float(computed[i]), float(abs(computed[i] - reference[i]) / scale)


@check("dynamics.discrete_support_deflection")
def discrete_support_deflection() -> CheckResult:
    """Static rail deflection of the FE track against the infinite beam on point supports."""
    spacing, k_pad, k_ballast_half, k_foundation = 0.75, 150e6, 60e6, 300e6
    track = OneRailTrack(rail_bending_stiffness=RAIL_EI, rail_mass_per_length=RAIL_MASS,
                         rail_loss_factor=0.01, pad_stiffness=k_pad, pad_damping=1e4,
                         sleeper_mass=110.0, ballast_stiffness=k_ballast_half,
                         ballast_damping=3e4, ballast_mass=0.0, sleeper_spacing=spacing,
                         rail_crown_radius=0.3, hertz_constant=None)
    foundation = Foundation(mass=400.0, stiffness=k_foundation, damping=1e6)
    # one rail seat: pad, half ballast and half foundation (both per whole sleeper) in series
    k_support = 1.0 / (1 / k_pad + 1 / k_ballast_half + 1 / (k_foundation / 2))
    model = assemble_track(track, foundation, y_start=-30 * spacing, n_sleeper=61,
                           elements_per_bay=4)
    force = 50e3
    comparisons, curves = [], []
    points = np.linspace(0.0, 3.0, 17)
    for name, offset in (("above a sleeper", 0.0), ("at midspan", spacing / 2)):
        u = model.static_displacement([offset], [force])
        computed = model.rail_displacement(u, offset + points)
        exact = ref.discrete_support_deflection(points, force=force, offset=offset,
                                                bending_stiffness=RAIL_EI, spacing=spacing,
                                                support_stiffness=k_support)
        comparisons.append(Comparison(f"deflection under a 50 kN load {name}",
                                      *_relative(exact[0], computed[0]), 1e-8, "m"))
        comparisons.append(Comparison(
            f"load {name}: deflection 0-3 m from the load, max |error| / deflection under it",
            *_on_scale(exact, computed, abs(exact[0])), 1e-8, "m"))
        curves += [Curve(f"railvib FE, load {name}", points, computed * 1e3),
                   Curve(f"exact periodic beam, load {name}", points, exact * 1e3, "reference")]
    return CheckResult(
        "dynamics.discrete_support_deflection", MODULE,
        "Static rail deflection on discrete supports",
        "Exact static deflection of an infinite Euler-Bernoulli beam on equally spaced elastic "
        "point supports: transfer matrices of one periodic cell and its two decaying Bloch "
        "waves on either side of the load (written from the beam equation).",
        tuple(comparisons),
        (Plot("distance from the load [m]", "rail deflection [mm]", tuple(curves),
              title="50 kN on a rail on sleepers 0.75 m apart"),),
        "Hermite beam elements are nodally exact for the static beam and the ends of the 45 m "
        "track are 30 decay lengths away: only round-off separates the two (1e-8).")


@check("dynamics.moving_load_winkler")
def moving_load_winkler() -> CheckResult:
    """A wheel moving slowly over a densely supported rail: Winkler steady state."""
    spacing, k_pad, k_ballast, speed = 0.05, 120e6, 240e6, 20.0
    foundation = Foundation(mass=2.0, stiffness=2e12, damping=0.0)  # a stiff base: pad + ballast
    # one rail's share: half the sleeper, half the ballast (given per whole sleeper)
    track = OneRailTrack(rail_bending_stiffness=RAIL_EI, rail_mass_per_length=RAIL_MASS,
                         rail_loss_factor=0.01, pad_stiffness=k_pad, pad_damping=2e3,
                         sleeper_mass=2.0 / 2, ballast_stiffness=k_ballast / 2,
                         ballast_damping=4e3 / 2, ballast_mass=0.0, sleeper_spacing=spacing,
                         rail_crown_radius=0.3, hertz_constant=None)
    ds = simulate("single_wheel", track, [], speed, foundation=foundation, time_step=2e-5,
                  track_start=-1.0, track_end=1.0, n_elements_per_bay=1, record_sleepers=[0.5])
    k_seat = 1 / (1 / k_pad + 2 / k_ballast + 2 / foundation.stiffness)
    winkler = {"foundation": k_seat / spacing, "bending_stiffness": RAIL_EI,
               "mass_per_length": RAIL_MASS, "speed": speed}
    force = float(ds.static_wheel_load[0])
    contact = ds.contact_force[0].values
    late = ds.time.values > 0.6 * float(ds.time[-1])
    under = float(ds.rail_displacement[0].values[late].mean())
    expected_under = float(ref.winkler_moving_deflection(0.0, force=force, **winkler)[0])
    xi = float(ds.sleeper_position[0]) - ds.wheel_position[0].values
    shape = ds.pad_force[0].values / k_seat
    window = np.abs(xi) < 1.0
    expected_shape = ref.winkler_moving_deflection(xi[window], force=force, **winkler)
    i_worst = int(np.argmax(np.abs(contact / force - 1)))
    comparisons = (
        Comparison("rail deflection under the wheel (mean over the last 40 %)",
                   *_relative(expected_under, under), 5e-4, "m"),
        Comparison("deflection shape read from a pad force as the wheel passes: max |error| / "
                   "deflection under the load", *_on_scale(expected_shape, shape[window],
                                                           expected_shape.max()), 1e-3, "m"),
        Comparison("contact force: max deviation from the static load", force,
                   float(contact[i_worst]), float(abs(contact[i_worst] / force - 1)), 1e-3,
                   "N"))
    plot = Plot("distance of the wheel past the sleeper at 0.5 m [m]", "rail deflection [mm]", (
        Curve("railvib (pad force / seat stiffness)", -xi[window], shape[window] * 1e3),
        Curve("Winkler steady state (Frýba)", -xi[window][::40], expected_shape[::40] * 1e3,
              "reference")), title="single wheel at 20 m/s on sleepers every 5 cm")
    return CheckResult(
        "dynamics.moving_load_winkler", MODULE, "Constant load moving on a Winkler beam",
        "Steady state of a constant load moving on a Winkler beam, EI w'''' + m v² w'' + k w = "
        "F δ(y - vt), by residues (Frýba, Vibration of Solids and Structures under Moving "
        "Loads, ch. 6), with k the seat stiffness over the 5 cm spacing.",
        comparisons, (plot,),
        "β d = 0.12: the discrete supports differ from the Winkler bed by 5e-6 and the wheel's "
        "residual dynamics over the 400 Hz sleeper-passing ripple by ~1e-4: 5e-4 under the load, "
        "1e-3 for the shape and the force.")


@check("dynamics.hertz_drop")
def hertz_drop() -> CheckResult:
    """A wheel dropped on a rigid rail: peak force, compression and contact time."""
    from railvib.vehicle import preset

    wheel = preset("single_wheel")
    m = float(wheel.unsprung_mass[0])
    W = float(wheel.static_wheel_loads()[0])
    K = hertz_constant(0.34, 0.3)
    v0 = 0.5
    peak, force_peak, contact_time = ref.hertz_impact(mass=m, load=W, hertz=K, v0=v0)
    dt = contact_time / 4000
    time, force, wheel_z, _ = rigid_rail_passage(
        wheel, hertz=[K], grid=np.array([-1.0, 0.0, 1.0]), irregularity=np.zeros((1, 3)),
        wheel_start=[0.0], speed=0.0, time_step=dt, n_step=4400, q0=[0.0], qdot0=[v0],
        qddot0=[W / m], force0=[0.0])
    f = force[0]
    touching = time[f > 0]
    duration = float(touching[-1] - touching[0])
    comparisons = (
        Comparison("peak contact force", *_relative(force_peak, f.max()), 1e-5, "N"),
        Comparison("peak compression", *_relative(peak, wheel_z[0].max()), 1e-5, "m"),
        Comparison("contact time (tolerance 1.5 time steps)", contact_time, duration,
                   abs(duration - contact_time), 1.5 * dt, "s", "absolute"))
    t_ref, f_ref = ref.hertz_impact_history(mass=m, load=W, hertz=K, v0=v0)
    plot = Plot("time from first contact [ms]", "contact force [kN]", (
        Curve("railvib", (touching - touching[0]) * 1e3, f[f > 0] / 1e3),
        Curve("closed form (energy and quadrature)", t_ref * 1e3, f_ref / 1e3, "reference")),
        title=f"wheel of {m:.0f} kg under {W / 1e3:.0f} kN meeting the rail at {v0} m/s")
    return CheckResult(
        "dynamics.hertz_drop", MODULE, "Hertz drop test",
        "Conservative Hertz impact m δ'' = W - K δ^1.5 (Johnson, Contact Mechanics, ch. 11): "
        "peak compression from ½ m v0² + W δ = (2/5) K δ^2.5, contact time by quadrature of "
        "dδ/δ' (scipy brentq and quad, relative accuracy 1e-12).",
        comparisons, (plot,),
        "Newmark's average acceleration is second order: (π dt/t_c)²/12 = 5e-8, and the peak "
        "falls between samples by at most (π dt/t_c)²/2 = 3e-7: 1e-5; the contact ends between "
        "two samples.")


SPEED_JOINT = 30 / 3.6
ALPHA = 0.01                                     # dip angle of each rail end [rad]
JOINT = Joint(gap=0.005, dip_angle_before=ALPHA, dip_angle_after=ALPHA, dip_length=0.5,
              position=0.0)


@check("dynamics.dipped_joint")
def dipped_joint() -> CheckResult:
    """The dipped joint: the one-degree-of-freedom reduction exactly, and P2 against Jenkins."""
    from railvib.vehicle import preset

    wheel = preset("single_wheel")
    m, W = float(wheel.unsprung_mass[0]), float(wheel.static_wheel_loads()[0])
    K = hertz_constant(0.34, 0.3)
    grid, r = irregularities([JOINT], y_start=-0.7, y_end=0.3, wheel_radius=[0.34])
    start, duration, dt = -0.52, 0.58 / SPEED_JOINT, 2e-6
    n = int(duration / dt)
    time = dt * np.arange(n + 1)

    def irregularity(t):
        return np.interp(start + SPEED_JOINT * t, grid, r[0])

    exact = ref.wheel_on_hertz_spring(time, mass=m, load=W, hertz=K, irregularity=irregularity)
    _, force, _, _ = rigid_rail_passage(wheel, hertz=[K], grid=grid, irregularity=r,
                                        wheel_start=[start], speed=SPEED_JOINT, time_step=dt,
                                        n_step=n)
    comparisons = [
        Comparison("one degree of freedom (rigid rail): peak force", *_relative(
            exact.max(), force[0].max()), 1e-4, "N"),
        Comparison("one degree of freedom: force history, max |error| / peak",
                   *_on_scale(exact, force[0], exact.max()), 2e-3, "N")]
    # the full model on the default track: P2 within the Jenkins formula's range
    track, foundation = ref.preset_passage_track()
    ds = simulate(wheel, track, [JOINT], SPEED_JOINT, foundation=foundation, track_start=-0.8,
                  track_end=0.6)
    t, f = ds.time.values, ds.contact_force[0].values
    P0 = float(ds.static_wheel_load[0])
    Kt = P0 / float(ds.rail_displacement[0, 0])        # static track stiffness under the wheel
    # Jenkins's British track: Mt = 245 kg, Ct = 55.4 kN s/m; this track's equivalent mass and
    # damping are not single numbers: half to twice each
    options = [ref.jenkins_p2(static_load=P0, unsprung_mass=m, track_mass=Mt,
                              track_stiffness=Kt, track_damping=Ct, speed=SPEED_JOINT,
                              total_angle=2 * ALPHA)
               for Mt in (122.5, 245.0, 490.0) for Ct in (27.7e3, 55.4e3, 110.8e3)]
    nominal = ref.jenkins_p2(static_load=P0, unsprung_mass=m, track_mass=245.0,
                             track_stiffness=Kt, track_damping=55.4e3, speed=SPEED_JOINT,
                             total_angle=2 * ALPHA)
    quarter = [np.pi / 2 * np.sqrt((m + Mt) / Kt) for Mt in (122.5, 490.0)]
    after = t - (0.0 - float(ds.wheel_position[0, 0])) / SPEED_JOINT
    window = (after > 0.5 * quarter[0]) & (after < 2 * quarter[1])
    p2 = float(f[window].max())
    low, high = min(options), max(options)
    half_range = (high - low) / 2
    comparisons.append(Comparison(
        f"full model P2 within the Jenkins range [{low / 1e3:.1f}, {high / 1e3:.1f}] kN "
        "(error: distance from the range centre, tolerance its half width)", nominal, p2,
        abs(p2 - (low + high) / 2), half_range, "N", "absolute"))
    keep = (after > -0.005) & (after < 0.03)
    impact = (time > 0.06) & (time < 0.068)                  # around the joint
    flat = np.linspace(after[keep][0], after[keep][-1], 12)
    plots = (Plot("time [s]", "contact force [kN]", (
        Curve("railvib (reduced to one DOF)", time[impact], force[0][impact] / 1e3),
        Curve("DOP853 integration of m z'' = W - K<z + r>^1.5", time[impact][::50],
              exact[impact][::50] / 1e3, "reference")),
        title="dipped joint at 30 km/h, rigid rail: the impact"),
        Plot("time after the joint [s]", "contact force [kN]", (
            Curve("railvib full model", after[keep], f[keep] / 1e3),
            Curve("Jenkins P2, lowest of the range", flat, np.full(12, low / 1e3),
                  "reference"),
            Curve("Jenkins P2, highest of the range", flat, np.full(12, high / 1e3),
                  "reference")),
            title="dipped joint at 30 km/h, default track"))
    return CheckResult(
        "dynamics.dipped_joint", MODULE, "Dipped joint: impact and P2",
        "The model reduced to a wheel on the Hertz spring over a rigid rail against an "
        "independent integration of m z'' = W - K<z + r>^1.5 (scipy DOP853, rtol 1e-9) over the "
        "same dip profile; the full model's P2 against Jenkins et al. (1974), Railway "
        "Engineering Journal 3(1), over half to twice Jenkins's track mass and damping.",
        tuple(comparisons), plots,
        "Newmark at 2 µs against the DOP853 solution: (π dt/T)²/12 = 4e-6 with T ~ 0.9 ms and "
        "the peak's sampling 2e-5: 1e-4 for the peak, 2e-3 of it over the history. P2 is a "
        "simplified formula: only its range is a check.")


@check("dynamics.time_step_convergence")
def time_step_convergence() -> CheckResult:
    """Halving the default time step: peak force change < 1 %, observed order about 2."""
    from railvib.vehicle import preset

    wheel = preset("single_wheel")
    defect = StepDown(height=0.002, position=0.0)
    speed = 30 / 3.6
    track, foundation = ref.preset_passage_track()
    dt0 = maximum_time_step(wheel, track, [defect], speed)
    steps = dt0 / 2.0 ** np.arange(4)
    peaks = np.array([float(simulate(wheel, track, [defect], speed, foundation=foundation,
                                     time_step=dt, track_start=-0.6,
                                     track_end=0.3).contact_force.max())
                      for dt in steps])
    change = np.abs(np.diff(peaks))
    orders = np.log2(change[:-1] / change[1:])
    comparisons = [Comparison("halving the default step: change of the peak force (< 1 %)",
                              float(peaks[1]), float(peaks[0]),
                              float(change[0] / peaks[1]), 0.01, "N")]
    for i, order in enumerate(orders):
        comparisons.append(Comparison(
            f"observed order from dt0/{2**i} → dt0/{2**(i + 1)} → dt0/{2**(i + 2)} "
            "(Newmark average acceleration: 2)", 2.0, float(order), float(abs(order - 2)), 0.2,
            "", "absolute"))
    extrapolated = peaks[-1] + (peaks[-1] - peaks[-2]) / 3       # Richardson, second order
    error = np.abs(peaks[:-1] - extrapolated)
    plot = Plot("time step [s]", "|peak force - extrapolated| [N]", (
        Curve("railvib", steps[:-1], error),
        Curve("second order, C dt²", steps[:-1], error[0] * (steps[:-1] / steps[0]) ** 2,
              "reference")), "log", "log", title="step down of 2 mm at 30 km/h")
    return CheckResult(
        "dynamics.time_step_convergence", MODULE, "Time-step convergence",
        "Newmark's average-acceleration rule is second order: each halving of the step divides "
        "the change of the peak force by 4 (order log2 of the ratio of successive changes); "
        "the issue's criterion: halving the default step changes the peak by < 1 %.",
        tuple(comparisons), (plot,),
        "Measured ratios 4.1-4.2 (order 2.04-2.07); a first-order scheme gives 1, so ±0.2 "
        "tells the two apart with room for the peak sampled between steps.")
