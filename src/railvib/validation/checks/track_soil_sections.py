"""Validation checks of the track cross-sections of railvib.track_soil beyond the plain ballasted
track: the floating slab on a rigid base against a mass on a spring, the slab track on a Winkler
support against the closed-form two-beam track (residues), and a single loaded rail as the sum
of the symmetric and antisymmetric load cases through the whole track/soil solve.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.optimize import brentq

from railvib.scenario import preset_values
from railvib.track_soil import track_from_values, track_receptance, transfer_mobility_dataset
from railvib.track_soil.coupled import initial_edges
from railvib.track_soil.quadrature import integrate_adaptive
from railvib.track_soil.track_model import rigid_base_force, track_parameters, track_response
from railvib.validation.check import CheckResult, Comparison, Curve, Plot, check
from railvib.validation.checks import references_track_soil as ref
from railvib.validation.checks.soil import compare, compare_curve, curves
from railvib.validation.checks.track_soil import HALFSPACE, _peaks

MODULE = "track_soil"


def _preset(name):
    return track_from_values(preset_values("track", name))


def transmissibility(track, frequency) -> np.ndarray:
    """Force transmissibility of `track` on a rigid base [-], complex, shape of `frequency`
    [Hz]: the total force on the base per unit total force on the rails (a unit point force on
    each rail). The total force of a point load is the integral of the force per metre along
    y, which is its transform at k_y = 0, so this is the k_y = 0 section equation, exactly."""
    omega = 2.0 * np.pi * np.asarray(frequency, float)
    return 0.5 * rigid_base_force(track, np.zeros_like(omega), omega)


def stiff_layer(track, factor=1e4):
    """`track` with its resilient layer `factor` times stiffer (the same loss factor): the
    reference of an insertion loss."""
    return dataclasses.replace(
        track, resilient_layer_stiffness=factor * track.resilient_layer_stiffness,
        resilient_layer_damping=factor * track.resilient_layer_damping,
        bearing_stiffness=factor * track.bearing_stiffness,
        bearing_damping=factor * track.bearing_damping)


def insertion_loss(track, frequency) -> np.ndarray:
    """Insertion loss [dB] of the resilient layer of `track` against a stiff one, from the
    2.5D transmissibilities on a rigid base."""
    return 20.0 * np.log10(np.abs(transmissibility(stiff_layer(track), frequency))
                           / np.abs(transmissibility(track, frequency)))


def _mass_spring(track, factor=1.0):
    """Closed-form layer, mass (slab and both rails) of `track` [N/m^2, N s/m^2, kg/m]."""
    return {"stiffness": factor * track.resilient_stiffness_per_length,
            "damping": factor * track.resilient_damping_per_length,
            "mass": track.slab_mass_per_length + 2.0 * track.rail_mass_per_length}


def _two_mass(track):
    """The two-mass isolator of `track` (both rails on their pads, the slab, the layer)."""
    p = track_parameters(track)
    return {"pad": 2.0 * (p["pad_stiffness"] + 2j * np.pi * FREQUENCY_TRANSMISSIBILITY
                          * p["pad_damping"]),
            "rail_mass": 2.0 * track.rail_mass_per_length,
            "stiffness": track.resilient_stiffness_per_length,
            "damping": track.resilient_damping_per_length, "mass": track.slab_mass_per_length}


def _slope(values, frequency, lo, hi):
    """Mean slope [dB/decade] of `values` [dB] on `frequency` between lo and hi [Hz]."""
    at = np.interp(np.log10([lo, hi]), np.log10(frequency), values)
    return float((at[1] - at[0]) / np.log10(hi / lo))


FREQUENCY_TRANSMISSIBILITY = np.geomspace(2.0, 400.0, 600)


@check("track_soil.floating_slab_transmissibility")
def floating_slab_transmissibility() -> CheckResult:
    track = _preset("floating_slab_tram")
    layer = _mass_spring(track)
    f0 = ref.mass_spring_frequency(stiffness=layer["stiffness"], mass=layer["mass"])
    frequency = FREQUENCY_TRANSMISSIBILITY
    computed = transmissibility(track, frequency)
    reference = ref.mass_spring_transmissibility(frequency, **layer)
    grid = np.linspace(0.5 * f0, 1.5 * f0, 101)
    peak = _peaks(lambda f: transmissibility(track, f), grid)
    crossing = brentq(lambda f: abs(transmissibility(track, np.array([f]))[0]) - 1.0,
                      1.1 * f0, 2.0 * f0, xtol=1e-9)
    loss = insertion_loss(track, frequency)
    loss_ref = 20.0 * np.log10(
        np.abs(ref.mass_spring_transmissibility(frequency, **_mass_spring(track, 1e4)))
        / np.abs(reference))
    band = (frequency >= np.sqrt(2.0) * f0) & (frequency <= 5.0 * f0)
    deviation = np.abs(loss - loss_ref)[band]
    two_mass = [ref.two_mass_transmissibility(frequency, **_two_mass(t))
                for t in (stiff_layer(track), track)]
    loss_two_mass = 20.0 * np.log10(np.abs(two_mass[0]) / np.abs(two_mass[1]))
    slope, slope_ref, slope_mass_spring = (_slope(v, frequency, 4 * f0, 8 * f0)
                                           for v in (loss, loss_two_mass, loss_ref))
    rows = [compare_curve("max relative error of the transmissibility against the two-mass "
                          "isolator (rails on their pads on the slab), 2–400 Hz", two_mass[1],
                          computed, 1e-9),
            compare("resonance: peak of |T| (2.5D, k_y = 0) against f0 = √(k̄/m)/2π",
                    f0, peak[0] if peak.size == 1 else np.nan, 1e-2, "Hz"),
            compare("|T| = 1 (insertion loss 0 dB) against √2 f0", np.sqrt(2.0) * f0,
                    crossing, 1e-2, "Hz"),
            Comparison("insertion loss against a 10⁴ times stiffer layer, largest deviation "
                       "from the mass-spring one, √2 f0 to 5 f0", 0.0,
                       float(deviation.max()), float(deviation.max()), 0.5, "dB", "dB"),
            Comparison("slope of the insertion loss from 4 f0 to 8 f0, against the two-mass "
                       "isolator (rails on their pads on the slab; the mass on a spring gives "
                       f"{slope_mass_spring:.1f}, undamped 40 r²/(r² − 1) → 40 dB/decade)",
                       slope_ref, slope, abs(slope - slope_ref), 1e-6, "dB/decade",
                       "absolute")]
    asymptote = 40.0 * np.log10(frequency / (np.sqrt(2.0) * f0))
    high = frequency >= np.sqrt(2.0) * f0
    return CheckResult(
        "track_soil.floating_slab_transmissibility", MODULE,
        "Floating slab on a rigid base: force transmissibility against a mass on a spring",
        f"Preset floating_slab_tram on a rigid base (the resilient layer rests on it): total "
        f"force on the base per total rail force, the k_y = 0 section equation (= the integral "
        f"along the track of the base force of a point load), against the single-degree-of-"
        f"freedom isolator (k̄ + iωc̄)/(k̄ + iωc̄ − mω²) with m the slab and both rails "
        f"(f0 = {f0:.2f} Hz); insertion loss against the same track on a 10⁴ times stiffer "
        f"layer.",
        tuple(rows),
        (Plot("frequency [Hz]", "|transmissibility| [-]",
              curves(frequency, np.abs(reference), np.abs(computed),
                     reference_label="mass on a spring"), xscale="log", yscale="log"),
         Plot("frequency [Hz]", "insertion loss [dB]",
              (Curve("40 dB/decade from √2 f0", frequency[high], asymptote[high],
                     role="reference"),
               *curves(frequency, loss_ref, loss, reference_label="mass on a spring")),
              xscale="log")),
        "1e-9 against the two-mass isolator: the k_y = 0 section equation and the hand-"
        "derived two-mass formula differ by rounding only. "
        "1 % on the two frequencies (the issue's bar): the closed form lets the rails move with "
        "the slab, the 2.5D section has them on their pads (a 2-degree-of-freedom system whose "
        "lower mode is 0.03 % below f0, with damping a few 0.1 %). 0.5 dB on the insertion "
        "loss up to 5 f0: the rail-pad resonance near 170 Hz, which the mass on a spring lacks, "
        "bends the curve by a few 0.1 dB there. Above 4 f0 it bends the slope by about 2 "
        "dB/decade (and the mat damping by as much the other way), so the slope is compared "
        "with the two-mass isolator, which has the pads and is then the k_y = 0 section "
        "equation written by hand: they agree to rounding (1e-6 dB/decade).")


def winkler_receptance(track, frequency, support_vertical, support_rocking, *, load,
                       tolerance=1e-9) -> np.ndarray:
    """The 2.5D rail receptance [m/N] of `track` on a Winkler support (the given footprint
    stiffnesses in place of the soil's, one per frequency): the section equations integrated
    over k_y by railvib's adaptive quadrature."""
    omega = 2.0 * np.pi * np.asarray(frequency, float)

    def integrand(i_freq, ky):
        response = track_response(track, ky, omega[i_freq], support_vertical[i_freq],
                                  support_rocking[i_freq])
        rail = response.rail_symmetric
        if load == "one_rail":
            rail = 0.5 * (rail + response.rail_antisymmetric)
        return (rail / np.pi)[:, None]

    edges, tail = initial_edges(track, frequency)
    result = integrate_adaptive(integrand, edges, tail, blocks=[np.array([0])],
                                tolerance=tolerance)
    return result.value[:, 0]


def two_beam_reference(track, frequency, support_vertical, support_rocking, *, load):
    """The closed-form two-beam receptance of `track` (rail, pads, slab) on the support."""
    p = track_parameters(track)
    omega = 2.0 * np.pi * np.asarray(frequency, float)
    return ref.two_beam_receptance(
        frequency, rail_bending_stiffness=p["rail_bending_stiffness"],
        rail_mass_per_length=p["rail_mass_per_length"], rail_loss_factor=p["rail_loss_factor"],
        pad=p["pad_stiffness"] + 1j * omega * p["pad_damping"],
        slab_bending_stiffness=p["slab_bending_stiffness"],
        slab_mass_per_length=p["slab_mass_per_length"], slab_loss_factor=p["slab_loss_factor"],
        slab_inertia=p["slab_inertia"], support_vertical=support_vertical,
        support_rocking=support_rocking, half_gauge=p["half_gauge"], load=load)


WINKLER_MODULUS = 1.5e8 * (1 + 0.05j)
"""A Winkler support under the slab [N/m^2]: the order of the vertical stiffness of a 2.8 m
footprint on a soil of C_s = 200 m/s (about the shear modulus), hysteretic damping 2.5 %."""


def winkler_cases(frequency):
    """(label, track, S_v, S_θ, kernel track) of the check: slab_metro on the Winkler support
    (uniform across the slab, S_θ = S_v w²/12), and floating_slab_tram on a rigid base, which
    is the same two-beam system with the resilient layer as the support."""
    omega = 2.0 * np.pi * np.asarray(frequency, float)
    slab = _preset("slab_metro")
    s_v = np.full(omega.size, WINKLER_MODULUS)
    floating = _preset("floating_slab_tram")
    layer = (floating.resilient_stiffness_per_length
             + 1j * omega * floating.resilient_damping_per_length)
    return [("slab_metro on a Winkler support", slab, s_v, s_v * slab.slab_width**2 / 12.0),
            ("floating_slab_tram on a rigid base", floating, layer,
             layer * floating.slab_width**2 / 12.0)]


@check("track_soil.slab_on_winkler")
def slab_on_winkler() -> CheckResult:
    frequency = np.geomspace(1.0, 1000.0, 120)
    rows, plot = [], []
    for label, track, s_v, s_theta in winkler_cases(frequency):
        for load in ("both_rails", "one_rail"):
            reference = two_beam_reference(track, frequency, s_v, s_theta, load=load)
            if label.endswith("rigid base"):
                computed = track_receptance(track, None, frequency, load=load, tolerance=1e-9)
            else:
                computed = winkler_receptance(track, frequency, s_v, s_theta, load=load)
            rows.append(compare_curve(f"max relative error of the receptance, {label}, "
                                      f"{load.replace('_', ' ')}, 1–1000 Hz", reference,
                                      computed, 1e-6, "m/N"))
            if load == "one_rail":
                plot += list(curves(frequency, np.abs(reference), np.abs(computed),
                                    reference_label=f"residues, {label}",
                                    label=f"railvib, {label}"))
    return CheckResult(
        "track_soil.slab_on_winkler", MODULE,
        "Slab track on a Winkler support: the rail receptance against the two-beam closed form",
        "Rail on pads on a slab beam (bending, rocking without torsion) on a Winkler support: "
        "the inverse transform of the rational two-beam receptance by the residues at the "
        "roots of its characteristic polynomial (numpy.roots), against railvib's section "
        "equations and adaptive k_y quadrature; slab_metro on S_v = 1.5e8(1 + 0.05i) N/m², "
        "and floating_slab_tram on a rigid base (its resilient layer is the support), both "
        "rails and one rail loaded.",
        tuple(rows),
        (Plot("frequency [Hz]", "|receptance, one rail loaded| [m/N]", tuple(plot),
              xscale="log", yscale="log"),),
        "1e-6: the k_y integral is asked for 1e-9 and both sides are exact otherwise (the "
        "residue sum is exact to rounding).")


SUPERPOSITION_TRACKS = ("ballasted_tram_54e1_usp", "slab_metro", "floating_slab_tram")
SUPERPOSITION_FREQUENCY = np.geomspace(2.0, 120.0, 14)
SUPERPOSITION_DISTANCE = (4.0, 12.0)


def load_cases(track, frequency=SUPERPOSITION_FREQUENCY, distance=SUPERPOSITION_DISTANCE,
               tolerance=1e-5):
    """Vertical mobilities [m/s/N] of the three load cases at (±x, 0, 0) for x in `distance`,
    a dict by load of arrays shape (2 n_distance, n_frequency): +x then −x, per distance."""
    receivers = np.array([[s * x, 0.0, 0.0] for x in distance for s in (1.0, -1.0)])
    return {load: transfer_mobility_dataset(track, HALFSPACE, frequency, receivers, load=load,
                                            tolerance=tolerance)["mobility"].values[:, 2]
            for load in ("both_rails", "antisymmetric", "one_rail")}


def loaded_side_excess(mobility):
    """Level of the receiver on the loaded side over its mirror [dB], (n_distance, n_f)."""
    return 20.0 * np.log10(np.abs(mobility[0::2]) / np.abs(mobility[1::2]))


def rocking_frequency(excess, frequency, level=1.0):
    """Lowest frequency [Hz] of the grid from which the loaded side is at least `level` dB
    above its mirror at every higher frequency (NaN if never)."""
    below = np.nonzero(excess < level)[0]
    if below.size == 0:
        return float(frequency[0])
    return float(frequency[below[-1] + 1]) if below[-1] + 1 < frequency.size else np.nan


@check("track_soil.one_rail_superposition")
def one_rail_superposition() -> CheckResult:
    frequency = SUPERPOSITION_FREQUENCY
    rows, plot, found = [], [], []
    for name in SUPERPOSITION_TRACKS:
        cases = load_cases(_preset(name))
        half = 0.5 * (cases["both_rails"] + cases["antisymmetric"])
        scale = 0.5 * (np.abs(cases["both_rails"]) + np.abs(cases["antisymmetric"]))
        error = np.abs(cases["one_rail"] - half) / scale
        worst = np.unravel_index(np.argmax(error), error.shape)
        rows.append(Comparison(
            f"{name}: one rail against half the symmetric plus half the antisymmetric case, "
            "largest difference over receivers and frequencies, relative to ½(|S| + |A|)",
            float(np.abs(half[worst])), float(np.abs(cases["one_rail"][worst])),
            float(error.max()), 1e-4, "m/s/N"))
        excess = loaded_side_excess(cases["one_rail"])
        for i, x in enumerate(SUPERPOSITION_DISTANCE):
            for where, j in (("lowest", 0), ("highest", -1)):
                rows.append(Comparison(
                    f"{name}, x = ±{x:g} m: loaded side above its mirror at the {where} "
                    f"frequency ({frequency[j]:.0f} Hz), > 0 dB", 0.0, float(excess[i, j]),
                    float(max(0.0, -excess[i, j])), 0.0, "dB", "dB"))
            found.append(f"{name} at ±{x:g} m: "
                         f"{rocking_frequency(excess[i], frequency):.3g} Hz")
            plot.append(Curve(f"{name}, x = ±{x:g} m", frequency, excess[i]))
    return CheckResult(
        "track_soil.one_rail_superposition", MODULE,
        "One loaded rail = half the symmetric + half the antisymmetric load, through the soil",
        "Vertical transfer mobilities at x = ±4 and ±12 m on a halfspace (C_s = 200 m/s), three "
        "separate track/soil solves per track (unit force on each rail; +1/−1 on the rails; one "
        "rail), k_y tolerance 1e-5; the level on the loaded side above its mirror receiver. "
        "The frequency from which the loaded side stays at least 1 dB above its mirror: "
        + "; ".join(found) + ".",
        tuple(rows),
        (Plot("frequency [Hz]", "loaded side above mirror receiver [dB]", tuple(plot),
              xscale="log"),),
        "1e-4: ten times the k_y tolerance of each solve, on the scale of the two parts (the "
        "one-rail value itself can cancel at the mirror receiver). The sign rows: at the "
        "quasi-static end the footprint tilts towards the loaded rail; at the top of the range "
        "the rocking field is as strong as the symmetric one. Between, the mirror side can be "
        "louder: the floating slab's vertical and rocking resonances nearly coincide (about "
        "20 Hz) and between them the two parts are out of phase.")
