r"""Independent references of the propagation checks (closed forms and quadrature).

- a model transfer mobility (a delayed damped oscillator) and the inverse Fourier transform of
  its band-limited spectrum by adaptive quadrature (QUADPACK QAWO), independent of any FFT;
- the Boussinesq surface displacement of a point load on a halfspace,
  :math:`u_z = (1-\nu) Q / (2\pi\mu r)` (Johnson, *Contact Mechanics*, 1985, §3.2), carried along
  at the speed of the load, with its periodic images;
- Frýba's steady state of a load :math:`F_0 e^{i\Omega t}` moving at v on an Euler-Bernoulli
  beam on a damped Winkler foundation (Frýba, *Vibration of Solids and Structures under Moving
  Loads*, ch. 6), by residues: with s = y - y_0 - v t,

  .. math:: w = F_0 e^{i\Omega t} I(s), \quad
            I(s) = \frac{1}{2\pi}\int \frac{e^{-iks}}{P(k)} dk, \quad
            P(k) = EI k^4 - m(\Omega + kv)^2 + ic(\Omega + kv) + K,

  and closing the contour below (s >= 0) or above (s < 0) the real axis,
  :math:`I(s) = \mp i \sum e^{-i k_j s} / P'(k_j)` over the roots in that half-plane.

Notation
--------
=====  ======================  ==================================  ==========
symbol argument                meaning                             unit
=====  ======================  ==================================  ==========
EI     bending_stiffness       beam bending stiffness              N m^2
m      mass_per_length         beam mass per length                kg/m
K      foundation_stiffness    Winkler stiffness per length        N/m^2
c      foundation_damping      viscous damping per length          N s/m^2
v      speed                   load speed                          m/s
Ω      load_omega              angular frequency of the load       rad/s
s      offset                  y - y_0 - v t                       m
Q      load                    point load                          N
μ, ν   shear_modulus, poisson  halfspace shear modulus, ratio      Pa, 1
=====  ======================  ==================================  ==========
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import quad

BEAM = {"bending_stiffness": 6.4e6, "mass_per_length": 60.0, "foundation_stiffness": 1e8,
        "foundation_damping": 1.55e4}
"""A rail-like beam (UIC 60 bending stiffness and mass) on a stiff foundation, damping ratio
about 0.1 (illustrative values)."""


def oscillator_mobility(frequency, *, delay=0.05, natural=10.0, damping=0.05, mass=1e4):
    """Velocity per force [m/s/N] of a damped oscillator delayed by `delay` [s] (a model transfer
    mobility: one resonance and a propagation delay), at `frequency` [Hz]."""
    omega = 2 * np.pi * np.asarray(frequency, dtype=float)
    omega_n = 2 * np.pi * natural
    return (1j * omega * np.exp(-1j * omega * delay)
            / (mass * (omega_n**2 - omega**2 + 2j * damping * omega_n * omega)))


def raised_cosine_taper(frequency, max_frequency, taper_fraction):
    """Band-limit window [1]: 1 below (1 - α) f_max, cos² down to 0 at f_max, 0 above."""
    f = np.asarray(frequency, dtype=float)
    start = (1 - taper_fraction) * max_frequency
    x = np.clip((f - start) / (max_frequency - start), 0.0, 1.0)
    return np.where(f < max_frequency, np.cos(np.pi * x / 2) ** 2, 0.0)


def inverse_fourier_by_quadrature(spectrum, lag, omega_max):
    """v(lag) = (1/π) Re ∫_0^ω_max V(ω) e^{iω lag} dω by QAWO (cos and sin weights), relative
    accuracy 1e-9 (absolute tolerance 0: the velocities are small numbers)."""
    real = quad(lambda w: spectrum(w).real, 0.0, omega_max, weight="cos", wvar=lag, limit=2000,
                epsabs=0.0, epsrel=1e-9)[0]
    imag = quad(lambda w: spectrum(w).imag, 0.0, omega_max, weight="sin", wvar=lag, limit=2000,
                epsabs=0.0, epsrel=1e-9)[0]
    return (real - imag) / np.pi


def boussinesq_moving_velocity(time, *, speed, y_start, lateral, load, shear_modulus, poisson,
                               period, n_image=2000):
    """v_z [m/s] at a surface receiver at lateral distance `lateral` [m], y = 0, as the static
    Boussinesq field of `load` [N] passes at `speed` from `y_start` [m]: d/dt of
    (1 - ν) Q / (2π μ r), r² = x² + s², s = -y_start - v t; plus the images of the load every
    `period` [m] (their pairs cancel as p^-3: 2000 of them leave < 1e-10 of the peak)."""
    scale = (1 - poisson) * load / (2 * np.pi * shear_modulus)
    images = period * np.arange(-n_image, n_image + 1)
    total = np.zeros_like(np.asarray(time, dtype=float))
    for chunk in np.array_split(images, 8):
        s = -y_start - speed * np.asarray(time)[:, None] + chunk[None, :]
        total += np.sum(scale * speed * s / (lateral**2 + s**2) ** 1.5, axis=1)
    return total


def beam_receptance_wavenumber(wavenumber, frequency, *, bending_stiffness, mass_per_length,
                               foundation_stiffness, foundation_damping):
    """H̃(k, ω) = 1 / (EI k⁴ - m ω² + iωc + K) [m²/N], broadcast over `wavenumber` [rad/m] and
    `frequency` [Hz] (railvib's convention: exp(+iωt), ũ(k) = ∫ u e^{+iky} dy)."""
    omega = 2 * np.pi * np.asarray(frequency, dtype=float)
    k = np.asarray(wavenumber, dtype=float)
    return 1.0 / (bending_stiffness * k**4 - mass_per_length * omega**2
                  + 1j * omega * foundation_damping + foundation_stiffness)


def fryba_moving_response(offset, *, speed, load_omega, bending_stiffness, mass_per_length,
                          foundation_stiffness, foundation_damping):
    """I(s) [m/N] and dI/ds [1/N] at offsets s [m] (arrays of the shape of `offset`)."""
    EI, m, K, c = bending_stiffness, mass_per_length, foundation_stiffness, foundation_damping
    v, W = speed, load_omega
    coefficients = np.array([EI, 0.0, -m * v**2, -2 * m * W * v + 1j * c * v,
                             K - m * W**2 + 1j * c * W], dtype=complex)
    roots = np.roots(coefficients)
    derivative = np.polyval(np.polyder(coefficients), roots)
    s = np.asarray(offset, dtype=float)[..., None]
    below, above = roots.imag < 0, roots.imag > 0
    terms = np.exp(-1j * roots * s) / derivative
    ahead = s[..., 0] >= 0
    value = np.where(ahead, -1j * np.sum(terms * below, axis=-1),
                     1j * np.sum(terms * above, axis=-1))
    slope = np.where(ahead, -1j * np.sum(-1j * roots * terms * below, axis=-1),
                     1j * np.sum(-1j * roots * terms * above, axis=-1))
    return value, slope


def beam_mobility_table(k_max, k_step, f_max, f_step):
    """M̃ = iω H̃(k, ω) of the :data:`BEAM` on a (k, f) grid from −k_max to k_max [rad/m] and
    0 to f_max [Hz]: ``(k, f, mobility)``, mobility of shape (1, 1, n_k, n_f) [m²/(N s)]."""
    k = np.arange(-k_max, k_max + k_step / 2, k_step)
    f = np.linspace(0.0, f_max, round(f_max / f_step) + 1)
    mobility = 2j * np.pi * f[None, :] * beam_receptance_wavenumber(k[:, None], f[None, :],
                                                                    **BEAM)
    return k, f, mobility[None, None]


def moving_harmonic_velocity(time, *, amplitude, load_omega, speed, doppler_speed, y_start,
                             y_receiver, period, n_image=4):
    """Velocity [m/s] at `y_receiver` of the :data:`BEAM` under F_0 cos Ωt moving at `speed`
    from `y_start`, in the problem made periodic along the track (period L): Frýba's steady
    state, dw/dt = Re[F_0 e^{iΩt} (iΩ I(s) − v I'(s))], summed over the images at ±p L,
    p ≤ `n_image`. `doppler_speed` is the speed in the quartic P (−v gives the opposite
    Doppler shift, for contrast)."""
    total = np.zeros(np.shape(time))
    for image in range(-n_image, n_image + 1):
        offset = y_receiver - y_start - speed * time + image * period
        value, slope = fryba_moving_response(offset, speed=doppler_speed, load_omega=load_omega,
                                             **BEAM)
        total += (amplitude * np.exp(1j * load_omega * time)
                  * (1j * load_omega * value - speed * slope)).real
    return total
