r"""Independent references for the soil checks, written from the theory (not from railvib).

Homogeneous elastic halfspace, shear modulus μ, wavenumbers :math:`k_s = \omega/C_s`,
:math:`k_p = \omega/C_p`, vertical wavenumbers :math:`\nu_{p,s} = \sqrt{k^2 - k_{p,s}^2}`
(Re ≥ 0), Rayleigh function :math:`R(k) = (2k^2 - k_s^2)^2 - 4k^2\nu_p\nu_s` (Lamb 1904;
Kausel (2006) *Fundamental Solutions in Elastodynamics*, ch. 10). Time dependence
exp(+iωt), z down.

Notation
--------
=====  =============  =========================================  ======
k      wavenumber     horizontal wavenumber                      rad/m
ω      omega          angular frequency                          rad/s
ν      poisson        Poisson's ratio                            -
τ      tau            dimensionless time C_s t / r               -
Ω      big_omega      dimensionless frequency ω r / C_s          -
=====  =============  =========================================  ======
"""

from __future__ import annotations

import itertools

import numpy as np
import scipy.special as sp
from scipy.integrate import quad
from scipy.optimize import brentq

SQRT3 = np.sqrt(3.0)


def rayleigh_ratio(poisson: float) -> float:
    """C_R/C_s: the root in (0, 1) of Viktorov's cubic
    η⁶ − 8η⁴ + (24 − 16q)η² − 16(1 − q) = 0, q = (1 − 2ν)/(2(1 − ν)) (Viktorov 1967, *Rayleigh
    and Lamb waves*, ch. 1), found by brentq on the unsquared Rayleigh equation
    (2 − x)² = 4√(1 − qx)√(1 − x), x = η², whose only root in (0, 1) is that of the cubic."""
    q = (1 - 2 * poisson) / (2 * (1 - poisson))

    def rayleigh(x):
        return (2 - x) ** 2 - 4 * np.sqrt(1 - q * x) * np.sqrt(1 - x)

    return float(np.sqrt(brentq(rayleigh, 1e-9, 1 - 1e-15, xtol=1e-16, rtol=1e-15)))


def compression_velocity(shear_velocity: float, poisson: float) -> float:
    """C_p [m/s] of a material with shear velocity C_s [m/s] and Poisson's ratio ν."""
    return shear_velocity * np.sqrt(2 * (1 - poisson) / (1 - 2 * poisson))


def halfspace_surface_flexibility(k, omega, *, shear_modulus, kp2, ks2):
    """Closed-form surface flexibilities (G_zz, G_rr) [m³/N] of a halfspace:
    G_zz = −k_s² ν_p / (μ R), G_rr = −k_s² ν_s / (μ R) (Kausel 2006, eq. 10.x; complex moduli
    allowed: μ, k_p², k_s² complex)."""
    nu_p = np.sqrt(k**2 - kp2 + 0j)
    nu_s = np.sqrt(k**2 - ks2 + 0j)
    rayleigh = (2 * k**2 - ks2) ** 2 - 4 * k**2 * nu_p * nu_s
    return -ks2 * nu_p / (shear_modulus * rayleigh), -ks2 * nu_s / (shear_modulus * rayleigh)


def lamb_harmonic_displacement(omega, r, *, shear_velocity, poisson, shear_modulus):
    """Surface vertical displacement per unit harmonic vertical point force [m/N] at distance
    r [m] (undamped): w = (1/2π) ∫ G_zz(k) J0(kr) k dk, on a half-ellipse in the upper
    half-plane over the poles and branch points up to 3 k_s, then on the real axis with the
    static term (1 − ν)/(μ k) subtracted and added back exactly (∫ J0(kr) dk = 1/r); scipy
    quad at relative tolerance 1e-11 (the tail to 300 k_s leaves < 1e-6 of the response)."""
    ks = omega / shear_velocity
    ks2 = ks**2
    kp2 = ks2 * (1 - 2 * poisson) / (2 * (1 - poisson))
    static = (1 - poisson) / shear_modulus

    def green(k):
        return halfspace_surface_flexibility(k, omega, shear_modulus=shear_modulus, kp2=kp2,
                                             ks2=ks2)[0]

    end, height = 3.0 * ks, min(0.5 * ks, 2.0 / r)

    def path(theta):
        k = 0.5 * end * (1 - np.cos(theta)) + 1j * height * np.sin(theta)
        dk = 0.5 * end * np.sin(theta) + 1j * height * np.cos(theta)
        return green(k) * sp.jv(0, k * r) * k * dk

    tight = dict(epsabs=0.0, epsrel=1e-11, limit=400)
    contour = (quad(lambda t: path(t).real, 0.0, np.pi, **tight)[0]
               + 1j * quad(lambda t: path(t).imag, 0.0, np.pi, **tight)[0])
    edges = np.append(np.arange(end, 300 * ks, 16 * np.pi / r), 300 * ks)
    # absolute tolerance from the scale of the answer, the static value static / r
    tail_options = dict(epsabs=1e-11 * static / r, epsrel=1e-9, limit=200)
    tail = sum(quad(lambda k: (k * green(k).real - static) * sp.j0(k * r), a, b,
                    **tail_options)[0] for a, b in itertools.pairwise(edges))
    head = quad(lambda k: sp.j0(k * r), 0.0, end, **tight)[0]
    return (contour + tail + static * (1.0 / r - head)) / (2 * np.pi)


# --- Pekeris (1955): step point load on the surface of a Poisson solid (ν = 1/4) ------------

PEKERIS_RAYLEIGH2 = (3 + SQRT3) / 4          # (C_s/C_R)² for ν = 1/4
_A, _B = 3 * SQRT3 + 5, 3 * SQRT3 - 5


def pekeris_step(tau):
    """π μ r w / P under a downward step point load at the surface, ν = 1/4, τ = C_s t / r
    (Pekeris 1955, Proc. Natl. Acad. Sci. 41, eq. for the vertical displacement; z down, the
    final value is the Boussinesq 3/8)."""
    tau = np.asarray(tau, dtype=float)
    out = np.zeros_like(tau)
    early = (tau > 1 / SQRT3) & (tau < 1)
    t2 = tau[early] ** 2
    out[early] = (6 - np.sqrt(3 / (t2 - 0.25)) - np.sqrt(_A / (PEKERIS_RAYLEIGH2 - t2))
                  + np.sqrt(_B / (t2 - (3 - SQRT3) / 4))) / 32
    gamma = np.sqrt(PEKERIS_RAYLEIGH2)
    middle = (tau >= 1) & (tau < gamma)
    out[middle] = (6 - np.sqrt(_A / (PEKERIS_RAYLEIGH2 - tau[middle] ** 2))) / 16
    out[tau >= gamma] = 6 / 16
    return out


def pekeris_step_smoothed(tau, width_frequency):
    """The Pekeris step response convolved with the Gaussian g(τ) = Ω₀/(2√π) e^{−(Ω₀τ/2)²}
    (the time kernel of the frequency window e^{−(Ω/Ω₀)²}), minus the same at −τ (so that it
    is what a sine synthesis of the real part gives), for each τ; scipy quad with the
    algebraic weight for the 1/√ singularity at the Rayleigh arrival."""
    omega0 = width_frequency
    gamma = np.sqrt(PEKERIS_RAYLEIGH2)
    options = dict(epsabs=1e-12, epsrel=1e-11, limit=400)

    def kernel(x):
        return omega0 / (2 * np.sqrt(np.pi)) * np.exp(-(0.5 * omega0 * x) ** 2)

    def gaussian_integral(a, b, t):
        """∫_a^b g(t − u) du."""
        return 0.5 * (sp.erf(0.5 * omega0 * (t - a)) - sp.erf(0.5 * omega0 * (t - b)))

    def convolved(t):
        early = quad(lambda u: pekeris_step(np.array([u]))[0] * kernel(t - u), 1 / SQRT3, 1.0,
                     **options)[0]
        singular = quad(lambda u: -np.sqrt(_A / (gamma + u)) / 16 * kernel(t - u), 1.0, gamma,
                        weight="alg", wvar=(0.0, -0.5), **options)[0]
        return (early + singular + 6 / 16 * gaussian_integral(1.0, gamma, t)
                + 6 / 16 * gaussian_integral(gamma, np.inf, t))

    return np.array([convolved(t) - convolved(-t) for t in np.atleast_1d(tau)])


def rayleigh_far_field(omega, r, *, shear_velocity, poisson, shear_modulus, damping=0.0):
    """Rayleigh-wave term of the surface vertical displacement per unit vertical point force
    [m/N]: the residue of the Hankel integral at the Rayleigh pole,
    w_R = −(i/2) k_R H0⁽²⁾(k_R r) Res G_zz(k_R), with the derivative R'(k) written out
    (Kausel 2006, ch. 10; Graff 1975, sec. 8.2). With equal hysteretic damping β on both
    moduli every wavenumber is divided by √(1 + 2iβ)."""
    scale = np.sqrt(1 + 2j * damping)
    mu = shear_modulus * (1 + 2j * damping)
    ks = omega / (shear_velocity * scale)
    kp = ks * np.sqrt((1 - 2 * poisson) / (2 * (1 - poisson)))
    k_r = ks / rayleigh_ratio(poisson)
    nu_p, nu_s = np.sqrt(k_r**2 - kp**2), np.sqrt(k_r**2 - ks**2)
    slope = (8 * k_r * (2 * k_r**2 - ks**2) - 8 * k_r * nu_p * nu_s
             - 4 * k_r**3 * (nu_s / nu_p + nu_p / nu_s))
    residue = -ks**2 * nu_p / (mu * slope)
    return -0.5j * k_r * sp.hankel2(0, k_r * r) * residue


def layer_on_halfspace_flexibility(omega, thickness, *, modulus_layer, density_layer,
                                   modulus_base, density_base):
    """Surface flexibility [m³/N] of a layer on a halfspace under a uniform traction (k = 0),
    1-D waves: u = a cos qz + b sin qz in the layer, an outgoing wave below; complex moduli
    M* (shear: μ*, compression: λ* + 2μ*)."""
    q = omega * np.sqrt(density_layer / modulus_layer)
    q_base = omega * np.sqrt(density_base / modulus_base)
    impedance, base = modulus_layer * q, 1j * modulus_base * q_base
    c, s = np.cos(q * thickness), np.sin(q * thickness)
    return (impedance * c + base * s) / (impedance * (base * c - impedance * s))


# --- Rayleigh dispersion of a layered halfspace: disba (Dunkin), an independent code ----------

def disba_phase_velocities(layers, frequency, n_modes, *, dc=1e-4):
    """Phase velocities [m/s], shape (n_modes, n_frequency), from disba (Dunkin), NaN where
    disba finds no mode. disba works in km, km/s, g/cm³ and increasing periods; its root
    search step `dc` [km/s] (1e-4 by default) separates the close modes of these profiles."""
    from disba import PhaseDispersion

    thickness = np.array([l.thickness if np.isfinite(l.thickness) else 0.0 for l in layers])
    model = PhaseDispersion(thickness / 1e3,
                            np.array([l.compression_wave_velocity for l in layers]) / 1e3,
                            np.array([l.shear_wave_velocity for l in layers]) / 1e3,
                            np.array([l.density for l in layers]) / 1e3,
                            algorithm="dunkin", dc=dc)
    out = np.full((n_modes, frequency.size), np.nan)
    for mode in range(n_modes):
        result = model(np.sort(1.0 / frequency), mode=mode, wave="rayleigh")
        for period, velocity in zip(result.period, result.velocity, strict=True):
            out[mode, np.argmin(np.abs(1.0 / frequency - period))] = 1e3 * velocity
    return out
