"""Moving source on a beam on a damped Winkler foundation: Frýba's closed forms (by residues,
:mod:`winkler_closed_form`) and the fixed source as the low-speed limit."""

from __future__ import annotations

import numpy as np
import pytest
from winkler_closed_form import (
    BEAM,
    beam_mobility_table,
    moving_harmonic_response,
    moving_harmonic_velocity,
    point_receptance,
    receptance_wavenumber,
)

from railvib.errors import InputError
from railvib.propagation import (
    full_wavenumber_grid,
    mobility_frequency_grid,
    receiver_velocity_fixed,
    receiver_velocity_moving,
)

EI = BEAM["bending_stiffness"]
BETA = (BEAM["foundation_stiffness"] / (4 * EI)) ** 0.25  # [1/m]


def test_the_closed_form_helper_gives_the_static_deflection_of_hetenyi():
    """w(0) = Q β / (2K) under a static point load (Hetényi); the residue sum must match."""
    static = {**BEAM, "foundation_damping": 0.0}
    value, _ = moving_harmonic_response(np.array([0.0, 1e-9]), speed=0.0, load_omega=0.0,
                                        **static)
    # rtol 1e-10: four roots of a quartic and their residues, rounding only.
    np.testing.assert_allclose(value.real, BETA / (2 * BEAM["foundation_stiffness"]), rtol=1e-10,
                               atol=0)


@pytest.mark.parametrize(("speed", "time_step", "f_max"), [(30.0, 2e-3, 200.0), (60.0, 1e-3, 400.0)])
def test_a_constant_moving_load_gives_the_steady_state_deflection_of_fryba(speed, time_step,
                                                                           f_max):
    k_max, load, n_time = 40.0, 1e5, 1000
    k, f, mobility = beam_mobility_table(k_max, 0.04, f_max, 1.0)
    y_start, y_receiver = -speed * n_time * time_step / 2, 0.0
    out = receiver_velocity_moving(np.zeros((1, n_time)), time_step, mobility, k, f, speed=speed,
                                   wheel_position=[y_start], receiver_position=[y_receiver],
                                   static_load=[load], tail_duration=0.1)
    velocity = out.quasi_static[0, 0]
    offset = y_receiver - y_start - speed * time_step * np.arange(velocity.size)
    _, slope = moving_harmonic_response(offset, speed=speed, load_omega=0.0, **BEAM)
    expected = (-speed * load * slope).real  # dw/dt = −v dw/ds
    peak = np.max(np.abs(expected))
    # Tolerance: M̃ is zero beyond |k| = k_max, which drops at most
    # v Q/π ∫_kmax^∞ k dk/(EI k⁴) = v Q/(2π EI k_max²) of velocity (~2.4e-3 of the peak), plus
    # 5e-4 of the peak for the bilinear interpolation of M̃ (Δk²/8 |H̃''/H̃| ~ 1e-4).
    truncation = speed * load / (2 * np.pi * EI * k_max**2)
    np.testing.assert_allclose(velocity, expected, rtol=0, atol=truncation + 5e-4 * peak)
    assert np.all(out.dynamic == 0.0)
    np.testing.assert_array_equal(out.total, out.quasi_static)


def test_a_moving_harmonic_load_gives_fryba_with_the_doppler_shift():
    """F_0 cos Ωt at 230 Hz (above the cut-on frequency √(K/m)/2π = 205 Hz: bending waves
    propagate) moving at 30 m/s, an exact number of periods in the record (tail 0). The
    discretization is the exact solution of the problem periodic in time (T = 2 s) and along
    the track (L = v T = 60 m), so the reference adds the closed form of the images at ±p L."""
    speed, dt, n_time, k_max, amplitude = 30.0, 1e-3, 2000, 30.0, 1e4
    load_omega = 2 * np.pi * 230.0
    k, f, mobility = beam_mobility_table(k_max, 0.02, 420.0, 1.0)
    time = dt * np.arange(n_time)
    y_start, y_receiver, period = -30.0, 5.0, speed * n_time * dt
    out = receiver_velocity_moving(amplitude * np.cos(load_omega * time)[None, :], dt, mobility,
                                   k, f, speed=speed, wheel_position=[y_start],
                                   receiver_position=[y_receiver], tail_duration=0.0,
                                   period_length=period)
    velocity = out.dynamic[0, 0]
    assert velocity.size == n_time

    def closed_form(doppler_speed):  # with the images of the periodic problem at ±p L
        return moving_harmonic_velocity(time, amplitude=amplitude, load_omega=load_omega,
                                        speed=speed, doppler_speed=doppler_speed,
                                        y_start=y_start, y_receiver=y_receiver, period=period)

    expected = closed_form(speed)
    peak = np.max(np.abs(expected))
    # Tolerance: the k truncation drops at most F_0 (Ω/(3 EI k³) + v/(2 EI k²))/π of velocity
    # (8e-5 of the peak), and the bilinear interpolation of M̃ across the propagating-wave peaks
    # errs by 5e-4 of the peak at most (second order: 1.0e-3 at Δk = 0.04, 3.2e-4 at 0.02,
    # 5e-5 at 0.01 rad/m). Frequencies Ω + k v stay below the taper (0.9 f_max = 378 Hz).
    truncation = amplitude * (load_omega / (3 * EI * k_max**3) + speed / (2 * EI * k_max**2)) / np.pi
    tolerance = truncation + 5e-4 * peak
    np.testing.assert_allclose(velocity, expected, rtol=0, atol=tolerance)
    # The Doppler shift matters here: the closed form with the opposite shift (forces heard at
    # Ω − k v, i.e. P with −v) is 20 % of the peak away.
    assert np.max(np.abs(velocity - closed_form(-speed))) > 100 * tolerance


def fixed_and_moving(speed, forces, impact_times, *, offset=1.0, tail=0.5, dt=1e-3,
                     period_length=None):
    """The dynamic velocity at y_d + offset from the moving source and from the fixed source
    with the closed-form beam mobility at the same offset."""
    n_time = forces.shape[1]
    f_fixed = mobility_frequency_grid(n_time, dt, max_frequency=120.0, tail_duration=tail)
    mobility_fixed = 2j * np.pi * f_fixed * point_receptance(np.array(offset), f_fixed, **BEAM)
    fixed = receiver_velocity_fixed(forces, dt, mobility_fixed[None, None], f_fixed,
                                    tail_duration=tail)[0, 0]
    k, f, mobility = beam_mobility_table(20.0, 0.025, f_fixed[-1], f_fixed[-1] / 120)
    moving = receiver_velocity_moving(forces, dt, mobility, k, f, speed=speed,
                                      wheel_position=-speed * np.asarray(impact_times),
                                      receiver_position=[offset], tail_duration=tail,
                                      period_length=period_length)
    return fixed, moving.dynamic[0, 0]


@pytest.mark.parametrize("speed", [5.0, 50.0])
def test_impulsive_forces_moving_at_any_speed_equal_the_fixed_source(speed):
    """An impulse acts at one instant, at one place: where the wheel is (the defect) then."""
    n_time, dt = 1000, 1e-3
    forces = np.zeros((2, n_time))
    forces[0, 200], forces[1, 550] = 1e3 / dt, 5e2 / dt
    fixed, moving = fixed_and_moving(speed, forces, [0.2, 0.55])
    # atol 1e-3 of the peak: M̃ is cut at |k| = 20 rad/m, which drops 8β³/(3π k³) = 3e-4 of the
    # beam's static receptance, and the bilinear interpolation of M̃ adds ~1e-4.
    np.testing.assert_allclose(moving, fixed, rtol=0, atol=1e-3 * np.max(np.abs(fixed)))


def test_fixed_and_moving_source_agree_for_the_dynamic_part_at_low_speed():
    """Gaussian force pulses (σ = 4 ms): during a pulse the wheel moves v σ, so the moving and
    the fixed source differ at first order in v (the Doppler shift of the pulse spectrum)."""
    n_time, dt, sigma = 1000, 1e-3, 4e-3
    time = dt * np.arange(n_time)
    impacts = [0.2, 0.55]
    forces = np.stack([1e4 * np.exp(-(((time - t) / sigma) ** 2)) for t in impacts])
    differences = []
    for speed in (1.0, 2.0, 4.0):
        fixed, moving = fixed_and_moving(speed, forces, impacts, period_length=60.0)
        differences.append(np.max(np.abs(moving - fixed)) / np.max(np.abs(fixed)))
    differences = np.array(differences)
    assert differences[0] < 0.02  # 1 m/s: 1 % of the peak
    # first order: doubling the speed doubles the difference (±5 % for the higher orders)
    np.testing.assert_allclose(differences[1:] / differences[:-1], 2.0, rtol=0.05, atol=0)


def test_wheels_add_up_and_bad_inputs_name_the_field():
    k, f, mobility = beam_mobility_table(10.0, 0.05, 100.0, 2.0)
    mobility = np.concatenate([mobility, 0.5 * mobility], axis=0)  # two receivers
    rng = np.random.default_rng(3)
    forces = 1e3 * rng.standard_normal((3, 400))
    options = {"speed": 20.0, "wheel_position": [-10.0, -12.0, -20.0],
               "receiver_position": [0.0, 3.0], "static_load": [5e4, 5e4, 6e4],
               "tail_duration": 0.2}
    total = receiver_velocity_moving(forces, 2e-3, mobility, k, f, **options)
    per_wheel = receiver_velocity_moving(forces, 2e-3, mobility, k, f, per_wheel=True, **options)
    assert per_wheel.total.shape == (2, 1, 3, 500)
    for part in ("quasi_static", "dynamic", "total"):
        summed, whole = getattr(per_wheel, part).sum(axis=2), getattr(total, part)
        # atol 1e-12 of the signal: the same sums in another order, rounding only.
        np.testing.assert_allclose(summed, whole, rtol=0, atol=1e-12 * np.max(np.abs(whole)))
    with pytest.raises(InputError, match=r"speed = 0 \[m/s\]: must be > 0"):
        receiver_velocity_moving(forces, 2e-3, mobility, k, f, **{**options, "speed": 0})
    with pytest.raises(InputError, match="wavenumber"):
        receiver_velocity_moving(forces, 2e-3, mobility, k**3, f, **options)
    with pytest.raises(InputError, match="wheel_position"):
        receiver_velocity_moving(forces, 2e-3, mobility, k, f,
                                 **{**options, "wheel_position": [0.0]})
    with pytest.raises(InputError, match="mobility_wavenumber"):
        receiver_velocity_moving(forces, 2e-3, mobility[:, :, :-1], k, f, **options)


def test_mobilities_for_positive_wavenumbers_extend_by_the_track_symmetry():
    """The beam's H̃ is even in k; an odd model component i k H̃ stands for u_y. The mirrored
    grid equals the one computed directly on negative k."""
    k_full = 0.05 * np.arange(-200, 201)  # exactly symmetric
    f = np.linspace(0.0, 100.0, 51)
    even = (2j * np.pi * f * receptance_wavenumber(k_full[:, None], f, **BEAM))[None, None]
    odd = 1j * k_full[None, None, :, None] * even
    full = np.concatenate([odd, even], axis=1)  # components (y-like, z-like)
    positive = k_full >= 0.0
    mirrored, k = full_wavenumber_grid(full[:, :, positive], k_full[positive], parity=(-1, 1))
    # rtol 1e-14: the same closed form at ±k, rounding only.
    np.testing.assert_array_equal(k, k_full)
    np.testing.assert_allclose(mirrored, full, rtol=1e-14, atol=0)
    with pytest.raises(InputError, match="parity"):
        full_wavenumber_grid(full[:, :, positive], k_full[positive], parity=(0, 1))
