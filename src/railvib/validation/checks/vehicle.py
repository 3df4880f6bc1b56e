"""Validation checks of railvib.vehicle: the equations of motion against sympy's KanesMethod,
and the natural frequencies of a preset against a hand-built linear model."""

from __future__ import annotations

import numpy as np
import scipy.linalg

from railvib.conventions import GRAVITY
from railvib.validation.check import CheckResult, Comparison, Curve, Plot, check
from railvib.validation.checks import references_vehicle as ref

MODULE = "vehicle"

STATES = (  # (q, qdot, wheel forces): large angles, fast motion, unequal wheel loads
    ((0.012, 0.35, -0.6, -0.02), (0.4, -0.8, 1.1, -0.5), (2.5e4, 4.1e4)),
    ((-0.03, -0.2, 0.45, 0.015), (-1.0, 0.3, -0.7, 0.9), (5.0e4, 1.5e4)),
    ((0.0, 0.05, 0.1, 0.004), (0.1, 0.2, 0.3, -0.2), (3.3e4, 3.3e4)),
)


@check("vehicle.kanes_method")
def kanes_method() -> CheckResult:
    """Mass matrix and generalized forces of an articulated system equal KanesMethod's."""
    from railvib.vehicle import Vehicle
    from railvib.vehicle.reading import layout_from_dict

    vehicle = Vehicle(layout_from_dict(ref.articulated_layout_dict()))
    kane_mass, kane_forcing = ref.kanes_method_functions(GRAVITY)
    comparisons, force_curves, mass_curves = [], [], []
    for n, (q, qdot, wheel_force) in enumerate(STATES, start=1):
        M, f = vehicle.mass_matrix_and_force(np.array(q), np.array(qdot), np.array(wheel_force))
        arguments = (*q, *qdot, *wheel_force)
        M_ref = np.asarray(kane_mass(*arguments), dtype=float)
        f_ref = np.asarray(kane_forcing(*arguments), dtype=float).ravel()
        for name, a, b in (("mass matrix", M, M_ref), ("generalized force", f, f_ref)):
            i = np.unravel_index(np.argmax(np.abs(a - b)), a.shape)
            comparisons.append(Comparison(
                f"state {n}: {name}, max |railvib - Kane| / max |Kane| over the entries",
                float(b[i]), float(a[i]), float(np.abs(a - b).max() / np.abs(b).max()), 1e-10,
                "kg, kg m" if name == "mass matrix" else "N, N m"))
        index = np.arange(f.size, dtype=float) + 0.1 * (n - 2)
        force_curves += [Curve(f"railvib, state {n}", index, f),
                         Curve(f"KanesMethod, state {n}", index, f_ref, "reference")]
        if n == 1:
            mass_curves = [Curve("railvib, state 1", np.arange(M.size, dtype=float), M.ravel()),
                           Curve("KanesMethod, state 1", np.arange(M.size, dtype=float),
                                 M_ref.ravel(), "reference")]
    plots = (Plot("generalized coordinate index (0 z_c, 1 θ_c, 2 φ, 3 z_w)", "generalized force [N, N m]",
                  tuple(force_curves), title="generalized forces at three states"),
             Plot("mass matrix entry (row-major)", "mass matrix [kg, kg m, kg m²]",
                  tuple(mass_curves), title="mass matrix at state 1"))
    return CheckResult(
        "vehicle.kanes_method", MODULE, "Equations of motion against KanesMethod",
        "sympy.physics.mechanics.KanesMethod (sympy 1.14) for the same articulated system "
        "written independently with reference frames, points and rigid bodies: a carrier "
        "(bounce, pitch), a body hinged to it, a wheel mass; line, vertical and longitudinal "
        "spring-dampers, a load and two wheel forces; compared at three states with large "
        "angles (up to 0.6 rad).",
        tuple(comparisons), plots,
        "Both are double-precision evaluations of the same equations: they agree to ~1e-14 of "
        "the largest entry; 1e-10 leaves room for the operation order and still sees any wrong "
        "term.")


@check("vehicle.natural_frequencies")
def natural_frequencies() -> CheckResult:
    """Natural frequencies of the coach preset against a hand-built bounce/pitch model."""
    from railvib.vehicle import preset

    coach = preset("coach")
    p = coach.parameter_values
    computed = coach.natural_frequencies()
    M, K = ref.coach_linear_model(p)
    eigen = np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)) / (2 * np.pi)
    m_c, I_c = p["car_body_mass"] / 2, p["car_body_pitch_inertia"] / 2
    m_b, I_b = p["bogie_mass"] / 2, p["bogie_pitch_inertia"] / 2
    k_s, k_p = p["secondary_stiffness"], p["primary_stiffness"]
    l_c, l_t = p["bogie_semi_distance"], p["wheelset_semi_distance"]
    # closed forms: bounce with the bogies in phase, pitch with the bogies in antiphase, and
    # the pitch of each bogie on its two primary springs
    bounce = ref.two_dof_frequencies(m_c, 2 * m_b, 2 * k_s, -2 * k_s, 2 * k_s + 4 * k_p)
    pitch = ref.two_dof_frequencies(I_c, 2 * m_b, 2 * k_s * l_c**2, -2 * k_s * l_c,
                                    2 * k_s + 4 * k_p)
    bogie = np.sqrt(2 * k_p * l_t**2 / I_b) / (2 * np.pi)
    closed = {"car body bounce": bounce[0], "car body pitch": pitch[0],
              "bogie bounce (in phase)": bounce[1], "bogie bounce (antiphase)": pitch[1],
              "bogie pitch": bogie}
    comparisons = []
    if computed.size != eigen.size:
        comparisons.append(Comparison("number of natural frequencies (wheelsets held)",
                                      float(eigen.size), float(computed.size), np.inf, 0.0, "",
                                      "absolute"))
    else:
        comparisons.append(Comparison(
            "6 frequencies against the eigenvalues of the hand-built model: max relative error",
            *_worst(eigen, computed), 1e-7, "Hz"))
    for name, value in closed.items():
        nearest = float(computed[np.argmin(np.abs(computed - value))]) if computed.size else np.nan
        comparisons.append(Comparison(f"{name}, closed form", float(value), nearest,
                                      abs(nearest / value - 1), 1e-7, "Hz"))
    mode = np.arange(1, eigen.size + 1, dtype=float)
    plot = Plot("mode number", "natural frequency [Hz]", (
        Curve("railvib (linearized preset)", np.arange(1, computed.size + 1, dtype=float),
              computed),
        Curve("hand-built model (eigh)", mode, eigen, "reference"),
        Curve("closed forms", np.arange(1, 7, dtype=float),
              np.sort([*closed.values(), bogie]), "reference")), yscale="log",
        title="coach preset, wheelsets on a rigid rail")
    return CheckResult(
        "vehicle.natural_frequencies", MODULE, "Natural frequencies of the coach preset",
        "A linear model of the half coach built by hand (car body and two bogies in bounce and "
        "pitch, secondary and primary springs, wheelsets held by a rigid rail) solved by "
        "scipy.linalg.eigh, and its closed-form 2-DOF bounce and pitch pairs (Huo & Dai 2019 "
        "parameters of the preset).",
        tuple(comparisons), (plot,),
        "The preset's stiffness comes from central differences of the compiled force (error "
        "~1e-10 relative) and an eigen-solve (~1e-13): 1e-7 leaves room and still sees a "
        "missing or doubled spring, which moves a frequency by > 10 %.")


def _worst(reference, computed):
    error = np.abs(computed / reference - 1)
    i = int(np.argmax(error))
    return float(reference[i]), float(computed[i]), float(error[i])
