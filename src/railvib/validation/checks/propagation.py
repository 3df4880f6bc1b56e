"""Validation checks of railvib.propagation: the fixed source against the quadrature of the
inverse transform of a mobility, the moving source against Frýba's moving loads on a Winkler
beam (constant and harmonic, with the Doppler shift) and against the Boussinesq field of a load
moving on a halfspace."""

from __future__ import annotations

import numpy as np
import scipy.special as sp

from railvib.propagation import (
    mobility_frequency_grid,
    receiver_velocity_fixed,
    receiver_velocity_moving,
)
from railvib.validation.check import CheckResult, Comparison, Curve, Plot, check
from railvib.validation.checks import references_propagation as ref

MODULE = "propagation"


def _on_peak(reference, computed):
    """Max |computed - reference| over the curve, relative to the reference's peak, and the
    point where it is reached: (reference, computed, error)."""
    reference, computed = np.asarray(reference, float), np.asarray(computed, float)
    difference = np.abs(computed - reference)
    i = int(np.argmax(difference))
    return float(reference[i]), float(computed[i]), float(difference[i] / np.abs(reference).max())


@check("propagation.fixed_source_impulse")
def fixed_source_impulse() -> CheckResult:
    """An impulse through a mobility gives the inverse Fourier transform of that mobility."""
    dt, f_max, n_time, tail, area, t0 = 1e-3, 200.0, 500, 2.5, 1e3, 0.1
    frequency = mobility_frequency_grid(n_time, dt, max_frequency=f_max, tail_duration=tail)
    force = np.zeros((1, n_time))
    force[0, round(t0 / dt)] = area / dt
    velocity = receiver_velocity_fixed(force, dt, ref.oscillator_mobility(frequency)[None, None],
                                       frequency, tail_duration=tail, taper_fraction=0.1)[0, 0]
    time = dt * np.arange(velocity.size)

    def spectrum(omega):
        f = omega / (2 * np.pi)
        return area * ref.raised_cosine_taper(f, f_max, 0.1) * ref.oscillator_mobility(f)

    times = np.array([0.0, 0.1, 0.14, 0.15, 0.152, 0.16, 0.2, 0.25, 0.3, 0.45, 0.7, 1.2, 2.4])
    i_peak = int(np.argmax(np.abs(velocity)))
    times = np.sort(np.append(times, time[i_peak]))
    reference = np.array([ref.inverse_fourier_by_quadrature(spectrum, t - t0, 2 * np.pi * f_max)
                          for t in times])
    computed = velocity[np.round(times / dt).astype(int)]
    j = int(np.searchsorted(times, time[i_peak]))
    comparisons = (
        Comparison("velocity at 14 times 0-2.4 s: max |error| / peak", *_on_peak(reference,
                                                                                computed),
                   1e-6, "m/s"),
        Comparison(f"peak velocity (at t = {time[i_peak]:.3f} s)", float(reference[j]),
                   float(computed[j]), abs(float(computed[j] / reference[j]) - 1), 1e-6, "m/s"),
    )
    plot = Plot("time [s]", "receiver velocity [m/s]", (
        Curve("railvib (FFT)", time[:1500], velocity[:1500]),
        Curve("QAWO quadrature of the inverse transform", times[times < 1.5],
              reference[times < 1.5], "reference")),
        title="impulse of 1 kN s through a delayed 10 Hz oscillator mobility")
    return CheckResult(
        "propagation.fixed_source_impulse", MODULE, "Fixed source: impulse response of a mobility",
        "v(t) = (I/π) Re ∫_0^ω_max W(ω) M(ω) e^{iω(t - t0)} dω by adaptive quadrature "
        "(QUADPACK QAWO, scipy.integrate.quad, relative accuracy 1e-9), with M a delayed damped "
        "oscillator and W the raised-cosine band limit: no FFT in the reference.",
        comparisons, (plot,),
        "The FFT sum is the periodized Fourier integral (Poisson): the images one period "
        "(5.5 s) away have decayed to 4e-8 of the peak, so 1e-6 of the peak. The times include "
        "the start of the record and the band-limited onset before the 50 ms delay.")


@check("propagation.moving_load_winkler_beam")
def moving_load_winkler_beam() -> CheckResult:
    """Constant and harmonic loads moving on a Winkler beam against Frýba's closed forms."""
    EI = ref.BEAM["bending_stiffness"]
    # constant load 100 kN at 30 m/s: the quasi-static part
    speed, dt, n_time, k_max, load = 30.0, 2e-3, 1000, 40.0, 1e5
    k, f, mobility = ref.beam_mobility_table(k_max, 0.04, 200.0, 1.0)
    y_start = -speed * n_time * dt / 2
    out = receiver_velocity_moving(np.zeros((1, n_time)), dt, mobility, k, f, speed=speed,
                                   wheel_position=[y_start], receiver_position=[0.0],
                                   static_load=[load], tail_duration=0.1)
    velocity = out.quasi_static[0, 0]
    time = dt * np.arange(velocity.size)
    _, slope = ref.fryba_moving_response(-y_start - speed * time, speed=speed, load_omega=0.0,
                                         **ref.BEAM)
    expected = (-speed * load * slope).real                  # dw/dt = -v dw/ds
    peak = np.abs(expected).max()
    tolerance = (speed * load / (2 * np.pi * EI * k_max**2) + 5e-4 * peak) / peak
    comparisons = [Comparison("constant load at 30 m/s: rail velocity at y = 0, max |error| / "
                              "peak over the passage", *_on_peak(expected, velocity), tolerance,
                              "m/s"),
                   Comparison("constant load at 30 m/s: peak rail velocity", float(peak),
                              float(np.abs(velocity).max()),
                              abs(float(np.abs(velocity).max()) / peak - 1), tolerance, "m/s")]
    plots = [Plot("time [s]", "rail velocity at y = 0 [m/s]", (
        Curve("railvib moving source", time, velocity),
        Curve("Frýba steady state", time[::10], expected[::10], "reference")),
        title="100 kN moving at 30 m/s on a Winkler beam")]
    # harmonic load 10 kN at 230 Hz (above the cut-on, waves propagate) moving at 30 m/s
    speed, dt, n_time, k_max, amplitude = 30.0, 1e-3, 2000, 30.0, 1e4
    load_omega = 2 * np.pi * 230.0
    k, f, mobility = ref.beam_mobility_table(k_max, 0.02, 420.0, 1.0)
    time = dt * np.arange(n_time)
    y_start, y_receiver, period = -30.0, 5.0, speed * n_time * dt
    out = receiver_velocity_moving(amplitude * np.cos(load_omega * time)[None, :], dt, mobility,
                                   k, f, speed=speed, wheel_position=[y_start],
                                   receiver_position=[y_receiver], tail_duration=0.0,
                                   period_length=period)
    velocity = out.dynamic[0, 0]

    def closed_form(doppler_speed):
        return ref.moving_harmonic_velocity(time, amplitude=amplitude, load_omega=load_omega,
                                            speed=speed, doppler_speed=doppler_speed,
                                            y_start=y_start, y_receiver=y_receiver,
                                            period=period)

    expected = closed_form(speed)
    peak = np.abs(expected).max()
    tolerance = (amplitude * (load_omega / (3 * EI * k_max**3) + speed / (2 * EI * k_max**2))
                 / np.pi + 5e-4 * peak) / peak
    opposite = np.abs(closed_form(-speed) - expected).max() / peak
    comparisons += [
        Comparison("harmonic 230 Hz load at 30 m/s (Doppler shifted): max |error| / peak",
                   *_on_peak(expected, velocity), tolerance, "m/s"),
        Comparison("harmonic load: peak rail velocity at y = 5 m", float(peak),
                   float(np.abs(velocity).max()), abs(float(np.abs(velocity).max()) / peak - 1),
                   tolerance, "m/s")]
    window = (time > 0.8) & (time < 1.2)
    plots.append(Plot("time [s]", "rail velocity at y = 5 m [m/s]", (
        Curve("railvib moving source", time[window], velocity[window]),
        Curve("Frýba with the Doppler shift", time[window][::2], expected[window][::2],
              "reference")), title="10 kN at 230 Hz moving at 30 m/s (passage near t = 1.17 s)"))
    return CheckResult(
        "propagation.moving_load_winkler_beam", MODULE, "Moving source: loads on a Winkler beam",
        "Frýba (Vibration of Solids and Structures under Moving Loads, ch. 6): steady state of a "
        "constant and of a harmonic load moving on a damped Winkler beam, by residues of the "
        "quartic EI k^4 - m(Ω + kv)^2 + ic(Ω + kv) + K; the harmonic case adds the images of "
        "the periodic discretization (L = vT = 60 m).",
        tuple(comparisons), tuple(plots),
        "The mobility table stops at k_max, which drops at most v Q/(2π EI k_max^2) (constant) "
        "and F0(Ω/(3EIk^3) + v/(2EIk^2))/π (harmonic) of velocity, plus 5e-4 of the peak for "
        f"the bilinear interpolation of M̃. With the opposite Doppler shift the closed form is "
        f"{100 * opposite:.0f} % of the peak away: the check sees the shift.")


SOIL_SPEEDS = (150.0, 300.0, 1800.0)   # Cs [m/s], Cp [m/s], ρ [kg/m^3]: ν = 1/3
LOAD, X_RECEIVER, PERIOD, K_MAX, N_FFT = 5e4, 5.0, 400.0, 4.0, 4000


def _line_grid(speed, time_step):
    """k_j = j Δk and f_n = n/(N Δt): node j = n lies on the quasi-static line k = ω/v."""
    k_step = 2 * np.pi / (speed * N_FFT * time_step)
    n_half = int(np.ceil(K_MAX / k_step))
    wavenumber = k_step * np.arange(-n_half, n_half + 1)
    frequency = np.arange(round((n_half + 2) / 0.85)) / (N_FFT * time_step)
    return wavenumber, frequency, n_half


def _quasi_static(mobility, wavenumber, frequency, *, speed, time_step, mu, nu):
    y_start = -speed * 3000 * time_step / 2
    out = receiver_velocity_moving(np.zeros((1, 3000)), time_step, mobility[None, None],
                                   wavenumber, frequency, speed=speed, wheel_position=[y_start],
                                   receiver_position=[0.0], static_load=[LOAD], tail_duration=0.0)
    time = time_step * np.arange(out.quasi_static.shape[-1])
    expected = ref.boussinesq_moving_velocity(time, speed=speed, y_start=y_start,
                                              lateral=X_RECEIVER, load=LOAD, shear_modulus=mu,
                                              poisson=nu, period=PERIOD)
    return time, out.quasi_static[0, 0], expected


def _soil():
    from railvib.soil import SoilProfile

    return SoilProfile.homogeneous(*SOIL_SPEEDS)


@check("propagation.moving_halfspace_static_kernel")
def moving_halfspace_static_kernel() -> CheckResult:
    """A static halfspace kernel carries the Boussinesq field along with the load."""
    layer = _soil().layers[0]
    mu, nu = layer.shear_modulus, layer.poisson_ratio
    speed, time_step = 20.0, 5e-3
    wavenumber, frequency, _ = _line_grid(speed, time_step)
    static = np.zeros_like(wavenumber)
    nonzero = wavenumber != 0      # K_0 is singular at k = 0, read only at ω = 0
    # transform of (1 - ν)/(2π μ r) along y: (1 - ν)/(π μ) K_0(|k| x)
    static[nonzero] = (1 - nu) / (np.pi * mu) * sp.k0(np.abs(wavenumber[nonzero]) * X_RECEIVER)
    mobility = 2j * np.pi * frequency[None, :] * static[:, None]
    time, computed, expected = _quasi_static(mobility, wavenumber, frequency, speed=speed,
                                             time_step=time_step, mu=mu, nu=nu)
    i = int(np.argmax(expected))
    comparisons = (
        Comparison("vertical velocity 5 m beside the line, 20 m/s: max |error| / peak",
                   *_on_peak(expected, computed), 1e-7, "m/s"),
        Comparison("peak vertical velocity", float(expected[i]), float(computed[i]),
                   abs(float(computed[i] / expected[i]) - 1), 1e-7, "m/s"))
    plot = Plot("time [s]", "vertical velocity [m/s]", (
        Curve("railvib moving source", time, computed),
        Curve("Boussinesq field carried along", time[::25], expected[::25], "reference")),
        title="50 kN moving at 20 m/s, receiver 5 m from the line")
    return CheckResult(
        "propagation.moving_halfspace_static_kernel", MODULE,
        "Moving source: Boussinesq load carried along a halfspace",
        "Boussinesq: u_z = (1 - ν) Q/(2π μ r) at the surface (Johnson, Contact Mechanics, "
        "1985, §3.2), whose transform along the track is (1 - ν)/(π μ) K_0(|k| x); the "
        "quasi-static part must be this field moving with the load, v_z = d/dt u_z, with the "
        "images of the periodic discretization (L = 400 m).",
        comparisons, (plot,),
        "Exact but for the cut at k_max = 4 rad/m, which drops k_max x K_1(k_max x) = 1.2e-8 of "
        "the velocity spectrum's weight: 1e-7 of the peak.")


@check("propagation.moving_halfspace_low_speed")
def moving_halfspace_low_speed() -> CheckResult:
    """With the dynamic halfspace Green's function the quasi-static part tends to Boussinesq
    as (v/C)²."""
    from railvib.soil import green_wavenumber

    soil = _soil()
    layer = soil.layers[0]
    mu, nu = layer.shear_modulus, layer.poisson_ratio
    errors, curves = [], []
    nodes, weights = np.polynomial.legendre.leggauss(6)
    edges = np.arange(0.0, 50.0 + 1e-9, 0.1)
    half = np.diff(edges)[:, None] / 2
    tau = ((edges[:-1, None] + edges[1:, None]) / 2 + half * nodes).ravel()
    tau_weights = (half * weights).ravel()
    for speed, time_step in ((20.0, 5e-3), (10.0, 1e-2)):   # v/C_R = 0.14 and 0.07
        wavenumber, frequency, n_half = _line_grid(speed, time_step)
        k_line, f_line = wavenumber[n_half + 1:], frequency[1:n_half + 1]
        # H̃(x, k, ω) = (1/π) ∫_0^∞ G̃_zz(sqrt(k_x² + k²), ω) cos(k_x x) dk_x: the static part in
        # closed form, the remainder (decaying as (v/C)² τ^-3) by Gauss-Legendre on τ = k_x/k
        k_radial = k_line[:, None] * np.sqrt(1 + tau[None, :] ** 2)
        remainder = green_wavenumber(soil, k_radial, f_line[:, None]).zz \
            - (1 - nu) / (mu * k_radial)
        receptance = (1 - nu) / (np.pi * mu) * sp.k0(k_line * X_RECEIVER) + k_line / np.pi * \
            np.sum(remainder * np.cos(k_line[:, None] * X_RECEIVER * tau) * tau_weights, axis=1)
        mobility = np.zeros((wavenumber.size, frequency.size), dtype=complex)
        mobility[n_half + 1 + np.arange(k_line.size), 1 + np.arange(k_line.size)] = (
            2j * np.pi * f_line * receptance)
        time, computed, expected = _quasi_static(mobility, wavenumber, frequency, speed=speed,
                                                 time_step=time_step, mu=mu, nu=nu)
        errors.append(np.abs(computed - expected).max() / np.abs(expected).max())
        s = -speed * 3000 * time_step / 2 + speed * time           # load past the receiver
        keep = np.abs(s) < 40
        curves += [Curve(f"railvib, {speed:g} m/s", s[keep], computed[keep] / speed),
                   Curve(f"Boussinesq, {speed:g} m/s", s[keep][::10], expected[keep][::10] / speed,
                         "reference")]
    ratio = errors[0] / errors[1]
    comparisons = (
        Comparison("10 m/s (v/C_R = 0.07): max |quasi-static - Boussinesq| / peak (must be "
                   "< 1 %)", 0.0, float(errors[1]), float(errors[1]), 0.01, "", "absolute"),
        Comparison("halving the speed divides the dynamic correction by (v/C)² = 4: ratio of "
                   "the differences at 20 and 10 m/s", 4.0, float(ratio), abs(ratio / 4 - 1),
                   0.125))
    return CheckResult(
        "propagation.moving_halfspace_low_speed", MODULE,
        "Moving source: the quasi-static part tends to Boussinesq as v → 0",
        "Boussinesq's static field carried along (Johnson, Contact Mechanics, 1985, §3.2) as "
        "the limit v → 0 of a load moving on a homogeneous halfspace, the difference falling "
        "as (v/C)² (the first dynamic correction of a subsonic moving load is even in v).",
        comparisons,
        (Plot("distance of the load past the receiver, v t - y_0 [m]",
              "vertical velocity / speed [m/s per m/s]", tuple(curves),
              title="50 kN, receiver 5 m from the line, Cs = 150 m/s"),),
        "The next order adds (v/C)^4 and the quadrature 1e-5 of H̃ to the ratio: ±12.5 % around "
        "4 tells second order from first (2) or none (1).")
