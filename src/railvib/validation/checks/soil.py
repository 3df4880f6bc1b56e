"""Validation checks of railvib.soil: the Rayleigh velocity, the halfspace Green's functions
(closed form, Boussinesq), Lamb's problem (harmonic and step), the far-field Rayleigh wave,
dispersion curves against disba and the layer resonance.

The references are in :mod:`.references_soil`, written from the theory; disba (Dunkin's
method) is the independent code for the dispersion curves.
"""

from __future__ import annotations

import numpy as np

from railvib.soil import (
    Layer,
    SoilProfile,
    green_wavenumber,
    halfspace_rayleigh_velocity,
    point_mobility,
    rayleigh_dispersion,
)
from railvib.validation.check import CheckResult, Comparison, Curve, Plot, check
from railvib.validation.checks import references_soil as ref

MODULE = "soil"
CS, RHO = 100.0, 2000.0
MU = RHO * CS**2
POISSON_QUARTER = SoilProfile.homogeneous(CS, CS * ref.SQRT3, RHO)   # ν = 1/4


def compare(quantity, reference, computed, tolerance, unit="") -> Comparison:
    """One scalar compared by its relative error."""
    reference, computed = float(reference), float(computed)
    return Comparison(quantity, reference, computed, abs(computed - reference) / abs(reference),
                      tolerance, unit)


def compare_curve(quantity, reference, computed, tolerance, unit="") -> Comparison:
    """A curve compared at its worst point: the reference and computed values shown are those
    of that point (moduli when complex)."""
    reference, computed = np.asarray(reference), np.asarray(computed)
    errors = np.abs(computed - reference) / np.abs(reference)
    worst = int(np.argmax(errors))
    return Comparison(quantity, float(np.abs(reference.flat[worst])),
                      float(np.abs(computed.flat[worst])), float(errors.flat[worst]), tolerance,
                      unit)


def curves(x, reference, computed, *, reference_label="reference", label="railvib"):
    """The reference and railvib curves of one panel, in that order."""
    return (Curve(reference_label, np.asarray(x, float), np.asarray(reference, float),
                  role="reference"),
            Curve(label, np.asarray(x, float), np.asarray(computed, float)))


@check("soil.rayleigh_speed")
def rayleigh_speed() -> CheckResult:
    poisson = np.linspace(-0.9, 0.49, 40)
    cp = np.array([ref.compression_velocity(CS, nu) for nu in poisson])
    computed = halfspace_rayleigh_velocity(CS, cp) / CS
    reference = np.array([ref.rayleigh_ratio(nu) for nu in poisson])
    exact_quarter = np.sqrt(2 - 2 / ref.SQRT3)          # ν = 1/4: the cubic factorises
    quarter = float(halfspace_rayleigh_velocity(CS, CS * ref.SQRT3)[()]) / CS
    return CheckResult(
        "soil.rayleigh_speed", MODULE, "Rayleigh wave velocity against Poisson's ratio",
        "Root in (0, 1) of Viktorov's cubic η⁶ − 8η⁴ + (24 − 16q)η² − 16(1 − q) = 0, "
        "q = (C_s/C_p)² (Viktorov 1967, Rayleigh and Lamb waves), by brentq on the unsquared "
        "Rayleigh equation; at ν = 1/4 the exact C_R/C_s = √(2 − 2/√3).",
        (compare_curve("max relative error of C_R/C_s over ν ∈ [−0.9, 0.49]", reference,
                       computed, 1e-12),
         compare("C_R/C_s at ν = 1/4 (closed form)", exact_quarter, quarter, 1e-12),
         compare("C_R/C_s at ν = 0.49", reference[-1], computed[-1], 1e-12)),
        (Plot("Poisson's ratio ν [-]", "C_R / C_s [-]",
              curves(poisson, reference, computed, reference_label="Viktorov's cubic")),),
        "Both are roots of the same equation to machine precision; 1e-12 covers the "
        "conditioning of the cubic.")


@check("soil.halfspace_flexibility")
def halfspace_flexibility() -> CheckResult:
    layer = Layer(np.inf, 120.0, 260.0, 1900.0, shear_damping_ratio=0.03,
                  compression_damping_ratio=0.015)
    frequency = 40.0
    omega = 2 * np.pi * frequency
    mu = layer.complex_shear_modulus
    kp2 = layer.density * omega**2 / layer.complex_p_wave_modulus
    ks2 = layer.density * omega**2 / mu
    ks = omega / layer.shear_wave_velocity
    ratio = np.geomspace(0.01, 20.0, 200)
    g = green_wavenumber(SoilProfile((layer,)), ratio * ks, frequency)
    zz, rr = ref.halfspace_surface_flexibility(ratio * ks, omega, shear_modulus=mu, kp2=kp2,
                                               ks2=ks2)
    peak = int(np.argmax(np.abs(zz)))
    return CheckResult(
        "soil.halfspace_flexibility", MODULE,
        "Surface flexibility of a damped homogeneous halfspace in the wavenumber domain",
        "Closed form G_zz = −k_s² ν_p/(μ R), G_rr = −k_s² ν_s/(μ R), R = (2k² − k_s²)² − "
        "4k²ν_pν_s (Lamb 1904; Kausel 2006, Fundamental Solutions in Elastodynamics, ch. 10), "
        "complex moduli (β_s = 0.03, β_p = 0.015), 40 Hz.",
        (compare_curve("max relative error of G_zz over k/k_s ∈ [0.01, 20]", zz, g.zz, 1e-10,
                       "m³/N"),
         compare_curve("max relative error of G_rr over k/k_s ∈ [0.01, 20]", rr, g.rr, 1e-10,
                       "m³/N"),
         compare("|G_zz| at its peak (the damped Rayleigh pole)", abs(zz[peak]),
                 abs(g.zz[peak]), 1e-10, "m³/N")),
        (Plot("k / k_s [-]", "|G_zz| [m³/N]", curves(ratio, np.abs(zz), np.abs(g.zz)),
              yscale="log"),),
        "Two exact routes (stiffness matrices and the closed form); the closed form cancels "
        "(k/k_s)² digits at large k, so 1e-10 is round-off.")


@check("soil.boussinesq")
def boussinesq() -> CheckResult:
    poisson = 0.4
    soil = SoilProfile.homogeneous(CS, ref.compression_velocity(CS, poisson), RHO)
    r = np.geomspace(0.5, 20.0, 12)
    frequency = 1e-4   # ω r / C_s ≤ 1.3e-4: dynamic correction ~ (ω r/C)² < 1e-7
    w = (point_mobility(soil, [frequency], r)[:, 0] / (2j * np.pi * frequency)).real
    u_r = (point_mobility(soil, [frequency], r, component="xz")[:, 0]
           / (2j * np.pi * frequency)).real
    w_ref = (1 - poisson) / (2 * np.pi * MU * r)
    u_ref = -(1 - 2 * poisson) / (4 * np.pi * MU * r)
    k = np.geomspace(1e-2, 1e3, 30)
    g = green_wavenumber(soil, k, 0.0)
    g_ref = (1 - poisson) / (MU * k)
    return CheckResult(
        "soil.boussinesq", MODULE, "Static limit: Boussinesq's point load (ν = 0.4)",
        "Boussinesq (1885): w = (1 − ν)/(2πμr), u_r = −(1 − 2ν)/(4πμr) at the surface; its "
        "Hankel transform G_zz = (1 − ν)/(μk) (Kausel 2006, ch. 10).",
        (compare_curve("max relative error of w over r ∈ [0.5, 20] m (at 1e-4 Hz)", w_ref, w,
                       1e-6, "m/N"),
         compare_curve("max relative error of u_r over r ∈ [0.5, 20] m (at 1e-4 Hz)", u_ref,
                       u_r, 1e-6, "m/N"),
         compare_curve("max relative error of static G_zz over k ∈ [0.01, 1000] rad/m", g_ref,
                       g.zz, 1e-12, "m³/N")),
        (Plot("distance r [m]", "displacement per force [m/N]",
              (*curves(r, w_ref, w, reference_label="Boussinesq w", label="railvib w"),
               *curves(r, -u_ref, -u_r, reference_label="Boussinesq −u_r",
                       label="railvib −u_r")), xscale="log", yscale="log"),),
        "The static kernel is exact; what is left is the dynamic correction at 1e-4 Hz "
        "(< 1e-7) and the integration of a nearly static integrand (measured 1.4e-7 for "
        "u_r): 1e-6 bounds both. The wavenumber form is exact to round-off (1e-12).")


@check("soil.lamb_harmonic")
def lamb_harmonic() -> CheckResult:
    poisson, r = 0.25, 5.0
    frequency = np.array([1.0, 1.6, 3.0, 5.0, 9.5, 14.0, 20.0, 28.0])   # ω r / C_s = 0.3 … 8.8
    dense = np.linspace(0.5, 30.0, 120)
    both = np.concatenate([frequency, dense])
    displacement = point_mobility(POISSON_QUARTER, both, [r])[0] / (2j * np.pi * both)
    computed, computed_dense = displacement[:frequency.size], displacement[frequency.size:]
    reference = np.array([ref.lamb_harmonic_displacement(2 * np.pi * f, r, shear_velocity=CS,
                                                         poisson=poisson, shear_modulus=MU)
                          for f in frequency])
    scale = np.pi * MU * r
    markers = ("contour integral", "railvib")
    return CheckResult(
        "soil.lamb_harmonic", MODULE, "Lamb's problem: harmonic vertical point load (ν = 1/4)",
        "w(r) = (1/2π)∫ G_zz(k) J0(kr) k dk with Lamb's closed-form G_zz, integrated "
        "independently by scipy quad on a contour over the poles and branch points, with the "
        "static (Boussinesq) term subtracted and added back exactly.",
        (compare_curve("max relative error of w at r = 5 m, 1–28 Hz", reference, computed,
                       3e-4, "m/N"),
         compare("|w| at 9.5 Hz", abs(reference[4]), abs(computed[4]), 3e-4, "m/N")),
        (Plot("frequency [Hz]", "π μ r |w| / P [-]",
              (Curve(markers[0], frequency, scale * np.abs(reference), role="reference"),
               Curve(markers[1], dense, scale * np.abs(computed_dense)))),
         Plot("frequency [Hz]", "π μ r w / P [-]",
              (Curve("contour integral, real part", frequency, scale * reference.real,
                     role="reference"),
               Curve("railvib, real part", dense, scale * computed_dense.real),
               Curve("contour integral, imaginary part", frequency, scale * reference.imag,
                     role="reference"),
               Curve("railvib, imaginary part", dense, scale * computed_dense.imag)))),
        "railvib's documented default accuracy is ~1e-4 of the response (measured 1.2e-4 "
        "against Pekeris); the reference is converged to ~1e-8.")


@check("soil.lamb_step")
def lamb_step() -> CheckResult:
    r, width = 5.0, 15.0                       # Ω₀ = 15: the window e^{−(Ω/Ω₀)²}
    panels = np.linspace(0.0, 4.5 * width, 35)  # window e^{−20} at the end
    nodes, weights = np.polynomial.legendre.leggauss(12)
    half = 0.5 * np.diff(panels)
    big_omega = ((panels[:-1] + panels[1:]) / 2 + half * nodes[:, None]).T.ravel()
    d_omega = (half * weights[:, None]).T.ravel()
    frequency = big_omega * CS / (2 * np.pi * r)
    u = point_mobility(POISSON_QUARTER, frequency, [r])[0] / (2j * np.pi * frequency)
    real = np.pi * MU * r * u.real                          # π μ r Re w / P
    tau = np.linspace(0.3, 2.5, 45)
    window = np.exp(-(big_omega / width) ** 2)
    synthesized = (2 / np.pi) * np.sum(window * real * d_omega
                                       * np.sin(np.outer(tau, big_omega)) / big_omega, axis=1)
    reference = ref.pekeris_step_smoothed(tau, width)
    error = np.abs(synthesized - reference) / (3 / 8)
    worst = int(np.argmax(error))
    late = tau > 2.0
    fine = np.linspace(0.3, 2.5, 800)
    unsmoothed = ref.pekeris_step(fine)
    return CheckResult(
        "soil.lamb_step", MODULE, "Lamb's problem: step vertical point load (Pekeris, ν = 1/4)",
        "Pekeris (1955) closed-form surface displacement under a step point load, ν = 1/4, "
        "smoothed by a Gaussian of width 2/Ω₀ (scipy quad); railvib's harmonic response "
        "synthesized to the time domain, s(τ) = (2/π)∫ e^{−(Ω/Ω₀)²} Re w(Ω) sin Ωτ / Ω dΩ, "
        "Ω = ωr/C_s, τ = C_s t/r.",
        (Comparison("max error of π μ r w/P over τ ∈ [0.3, 2.5], relative to the static 3/8",
                    float(reference[worst]), float(synthesized[worst]), float(error[worst]),
                    1e-3),
         compare("late value (τ > 2): Boussinesq 3/8", 3 / 8, np.mean(synthesized[late]),
                 1e-3)),
        (Plot("τ = C_s t / r [-]", "π μ r w / P [-]",
              (Curve("Pekeris (unsmoothed, singular at the Rayleigh arrival)", fine,
                     np.where(unsmoothed > -1.0, unsmoothed, np.nan), role="reference"),
               Curve("Pekeris ⊗ Gaussian", tau, reference, role="reference"),
               Curve("railvib, synthesized", tau, synthesized))),),
        "The harmonic response is accurate to ~1e-4 of itself; the synthesis (Gauss–Legendre "
        "on 0 ≤ Ω ≤ 4.5 Ω₀) adds less; 1e-3 of the static displacement leaves room for the "
        "sum of both over the frequency band.")


@check("soil.far_field")
def far_field() -> CheckResult:
    frequency = 50.0
    omega = 2 * np.pi * frequency
    r = np.geomspace(240.0, 960.0, 25)                  # k_s r = 750 … 3000
    common = dict(shear_velocity=CS, poisson=0.25, shear_modulus=MU)
    computed = point_mobility(POISSON_QUARTER, [frequency], r)[:, 0] / (2j * np.pi * frequency)
    reference = ref.rayleigh_far_field(omega, r, **common)
    beta = 0.001
    damped_soil = SoilProfile.homogeneous(CS, CS * ref.SQRT3, RHO, shear_damping_ratio=beta)
    r_damped = np.geomspace(240.0, 960.0, 25)           # the damping divides by 12
    damped = (point_mobility(damped_soil, [frequency], r_damped)[:, 0]
              / (2j * np.pi * frequency))
    c_r = CS * ref.rayleigh_ratio(0.25)
    decay = np.sqrt(r_damped[0] / r_damped) * np.exp(-beta * omega * (r_damped - r_damped[0])
                                                     / c_r)
    spreading = np.abs(computed[12:] / computed[:13])   # r[12] = 2 r[0]: from r to 2r
    return CheckResult(
        "soil.far_field", MODULE, "Far field: the Rayleigh wave (√r spreading, damping)",
        "Residue of the Hankel integral at the Rayleigh pole, w_R = −(i/2) k_R H0⁽²⁾(k_R r) "
        "Res G_zz(k_R) (Graff 1975, Wave Motion in Elastic Solids, 8.2; Kausel 2006); with "
        "hysteretic damping β the amplitude falls as r^{−1/2} exp(−βωr/C_R).",
        (compare_curve("max relative error of w against the Rayleigh term, r = 240–960 m, "
                       "50 Hz", reference, computed, 1e-3, "m/N"),
         compare_curve("|w(2r)/w(r)| against 1/√2 (√r spreading)", np.sqrt(r[:13] / r[12:]),
                       spreading, 1.5e-3),
         compare_curve("|w(r)/w(240 m)| against √(240/r) exp(−βω(r − 240)/C_R), β = 0.001",
                       decay, np.abs(damped / damped[0]), 1.5e-3)),
        (Plot("distance r [m]", "|w| / P [m/N]",
              (*curves(r, np.abs(reference), np.abs(computed),
                       reference_label="Rayleigh term, undamped", label="railvib, undamped"),
               *curves(r_damped, np.abs(damped[0]) * decay, np.abs(damped),
                       reference_label="√r and exp(−βωr/C_R), β = 0.001",
                       label="railvib, β = 0.001")), xscale="log", yscale="log"),),
        "What the Rayleigh term leaves out is the body waves, which decay as r⁻² at the "
        "surface, (k_s r)^{−3/2} relative to the Rayleigh wave: an envelope measured at 1.9e-3 "
        "at 127 m and 6.5e-4 at 270 m; 1e-3 bounds it from 240 m, 1.5e-3 a ratio of two "
        "distances or a damped response (plus the O(β³ k r) ~ 1e-5 of the decay rate).")


def _dispersion(key, title, layers, n_modes, description) -> CheckResult:
    frequency = np.array([2.0, 4.0, 6.0, 9.0, 12.0, 18.0, 25.0, 32.0, 40.0, 55.0, 70.0, 85.0,
                          100.0])
    computed = rayleigh_dispersion(SoilProfile(layers), frequency, n_modes=n_modes)
    reference = ref.disba_phase_velocities(layers, frequency, n_modes)
    both = ~np.isnan(computed) & ~np.isnan(reference)
    mismatched = int(np.sum(np.isnan(computed) != np.isnan(reference)))
    comparisons = [
        Comparison("mode points found by one code only (cut-off frequencies)",
                   float(np.sum(~np.isnan(reference))), float(np.sum(~np.isnan(computed))),
                   float(mismatched), 0.0, "points", "absolute"),
        compare_curve(f"max relative error of the phase velocity, {n_modes} modes, 2–100 Hz",
                      reference[both], computed[both], 2e-6, "m/s")]
    plot_curves = []
    for mode in range(n_modes):
        plot_curves += curves(frequency, reference[mode], computed[mode],
                              reference_label=f"disba, mode {mode}",
                              label=f"railvib, mode {mode}")
    return CheckResult(
        key, MODULE, title,
        "disba 0.7 (Dunkin's method, Herrmann's surf96 root search), an independent code. "
        + description,
        tuple(comparisons),
        (Plot("frequency [Hz]", "phase velocity [m/s]", tuple(plot_curves)),),
        "disba refines its roots to ~1e-7 km/s = 1e-4 m/s (railvib's bisection is far "
        "finer): 2e-6 of ~150 m/s is disba's precision. The cut-offs must agree exactly.")


@check("soil.dispersion_soft_layer")
def dispersion_soft_layer() -> CheckResult:
    layers = (Layer(4.0, 150.0, 320.0, 1800.0), Layer(np.inf, 400.0, 800.0, 2000.0))
    return _dispersion("soil.dispersion_soft_layer",
                       "Dispersion curves: soft layer over a stiffer halfspace", layers, 3,
                       "4 m of C_s = 150 m/s over C_s = 400 m/s, three Rayleigh modes.")


@check("soil.dispersion_low_velocity_layer")
def dispersion_low_velocity_layer() -> CheckResult:
    layers = (Layer(2.5, 260.0, 520.0, 1900.0), Layer(3.0, 120.0, 300.0, 1750.0),
              Layer(np.inf, 450.0, 900.0, 2050.0))
    return _dispersion("soil.dispersion_low_velocity_layer",
                       "Dispersion curves: a low-velocity layer between stiffer ones", layers,
                       2, "2.5 m of 260 m/s over 3 m of 120 m/s over a 450 m/s halfspace, two "
                       "Rayleigh modes.")


@check("soil.layer_resonance")
def layer_resonance() -> CheckResult:
    from scipy.optimize import minimize_scalar

    h, cs = 5.0, 150.0
    layer = Layer(h, cs, 320.0, 1800.0, shear_damping_ratio=0.005)
    base = Layer(np.inf, 100 * cs, 200 * cs, 1800.0)        # 100 times stiffer: rigid
    soil = SoilProfile((layer, base))

    def closed_form(frequency):
        return ref.layer_on_halfspace_flexibility(
            2 * np.pi * np.asarray(frequency, float), h,
            modulus_layer=layer.complex_shear_modulus, density_layer=layer.density,
            modulus_base=base.complex_shear_modulus, density_base=base.density)

    def peak(flexibility):
        """Frequency [Hz] of the peak of |f G| (velocity per traction) near C_s/4H."""
        f0 = cs / (4 * h)
        return minimize_scalar(lambda f: -abs(f * flexibility(f)), bounds=(0.9 * f0, 1.1 * f0),
                               method="bounded", options={"xatol": 1e-9 * f0}).x

    peak_railvib = peak(lambda f: green_wavenumber(soil, 0.0, f).tt)
    peak_closed = peak(closed_form)
    frequency = np.linspace(1.0, 60.0, 300)
    g = green_wavenumber(soil, 0.0, frequency).tt
    closed = closed_form(frequency)
    return CheckResult(
        "soil.layer_resonance", MODULE, "Layer resonance over a rigid base: f = C_s / 4H",
        "A layer of thickness H on a rigid base resonates in shear at f = C_s/(4H) under a "
        "uniform traction (k → 0); the 1-D closed form of a damped layer on a halfspace "
        "(u = a cos qz + b sin qz, an outgoing wave below) for the whole curve and its peak.",
        (compare("peak frequency of |f G_tt(k = 0)| against C_s/4H", cs / (4 * h),
                 peak_railvib, 1e-4, "Hz"),
         compare("peak frequency against the damped 1-D closed form", peak_closed,
                 peak_railvib, 1e-7, "Hz"),
         compare_curve("max relative error of G_tt(k = 0) against the 1-D closed form, "
                       "1–60 Hz", closed, g, 1e-10, "m³/N")),
        (Plot("frequency [Hz]", "|G_tt(k = 0)| [m³/N]",
              curves(frequency, np.abs(closed), np.abs(g), reference_label="1-D closed form"),
              yscale="log"),),
        "The curve is exact to round-off. The peak of |f G| is at q H = π/2 for any base "
        "stiffer than the layer; the damping β = 0.005 moves it by about 2β² = 5e-5 "
        "(1e-4 bounds it); against the damped closed form only the peak search is left.")
