"""Validation checks of railvib: consistency of the two steps of the method.

Step 1 (the vehicle/track simulation) runs on a lumped-foundation FE track whose foundation is
fitted to the rail receptance that step 2 (the 2.5D track/soil model) computes for the same
site (:mod:`railvib.track.fitting`). The check here recomputes both receptances for the default
case, as the pipeline builds it, and shows the misfit over 1–100 Hz and the fitting error ε the
pipeline reports (``foundation_fitting_error`` of the results).

The second check runs the default case (at two receivers) with the moving source and compares
it with the fixed source, wheel by wheel, and shows the two side by side.
"""

from __future__ import annotations

import numpy as np

from railvib.validation.check import CheckResult, Comparison, Curve, Plot, check
from railvib.validation.checks.soil import compare, curves

MODULE = "consistency"


def _default_site():
    """The track section and soil of the default scenario, built as
    :func:`railvib.pipeline.build_models` builds them (without the vehicle)."""
    from railvib.scenario import default_scenario

    scenario = default_scenario()
    return scenario.track.to_model(), scenario.soil.to_model()


@check("consistency.foundation_fit")
def foundation_fit() -> CheckResult:
    from railvib.pipeline import site_foundation
    from railvib.track import FIT_FREQUENCIES, lumped_receptance
    from railvib.track_soil import track_receptance

    track, soil = _default_site()
    foundation = site_foundation(track, soil)           # as the pipeline fits it
    target = track_receptance(track, soil, FIT_FREQUENCIES, load="both_rails")
    lumped = lumped_receptance(track, foundation, FIT_FREQUENCIES)
    epsilon = float(np.sqrt(np.sum(np.abs(lumped - target) ** 2)
                            / np.sum(np.abs(target) ** 2)))
    frequency = np.geomspace(1.0, 100.0, 25)
    continuous = track_receptance(track, soil, frequency, load="both_rails")
    lumped_curve = lumped_receptance(track, foundation, frequency)
    misfit = np.abs(lumped_curve / continuous - 1)
    worst = int(np.argmax(misfit))
    return CheckResult(
        "consistency.foundation_fit", MODULE,
        "Lumped-foundation FE track against the 2.5D receptance it was fitted to",
        "The rail receptance of the one-rail FE track on the fitted lumped foundation "
        "(Kouroussis et al. 2011, Soil Dyn. Earthq. Eng. 31) against the 2.5D track/soil "
        "receptance (both rails loaded) of the default case (ballasted_tram_54e1 on the "
        "brussels soil); ε = √(Σ|H_l − H_t|²/Σ|H_t|²) over the 16 fitting frequencies "
        "2–100 Hz, recomputed here from the two receptances.",
        (compare("fitting error ε recomputed, against the value the fit reports",
                 foundation.fitting_error, epsilon, 1e-6),
         Comparison("fitting error ε of the default case (2–100 Hz)", 0.0, epsilon, epsilon,
                    0.10)),
        (Plot("frequency [Hz]", "|rail receptance| [m/N]",
              curves(frequency, np.abs(continuous), np.abs(lumped_curve),
                     reference_label="2.5D track/soil", label="lumped-foundation FE track"),
              xscale="log"),
         Plot("frequency [Hz]", "phase of the rail receptance [rad]",
              curves(frequency, np.angle(continuous), np.angle(lumped_curve),
                     reference_label="2.5D track/soil", label="lumped-foundation FE track"),
              xscale="log")),
        "ε must be the number the fit reports (1e-6: the same receptances, recomputed). One "
        "mass–spring–damper per sleeper cannot follow the layer resonances of a layered site "
        f"(the largest misfit, {misfit[worst]:.0%} at {frequency[worst]:.0f} Hz, is near "
        "them); 10 % bounds ε for the default case, where "
        "Kouroussis et al. report a few per cent on a halfspace (asserted at 5 % in "
        "tests/track).")


MOVING_RECEIVERS = ({"name": "2 m", "x": 2.725}, {"name": "8 m", "x": 8.725})
"""Two of the default case's receivers (from the track centre line [m]); the moving-source test
in tests/regression runs the same case, so the two share the cached mobilities."""


def moving_source_case():
    """The default scenario at two receivers, moving source, dynamic and quasi-static parts."""
    from railvib.scenario import default_scenario, scenario_from_dict

    data = default_scenario().model_dump(mode="json")
    data["receivers"] = [dict(r) for r in MOVING_RECEIVERS]
    data["analysis"].update(source_model="moving", contributions=["dynamic", "quasi_static"])
    return scenario_from_dict(data)


@check("consistency.fixed_vs_moving_source")
def fixed_vs_moving_source() -> CheckResult:
    from scipy.signal import resample_poly

    from railvib import pipeline
    from railvib.propagation import full_wavenumber_grid, receiver_velocity_fixed, receiver_velocity_moving

    scenario = moving_source_case()
    models = pipeline.build_models(scenario)
    forces = pipeline.compute_forces(scenario, models)
    mobilities = pipeline.compute_mobilities(scenario, models)
    table = pipeline.compute_wavenumber_mobilities(scenario, models)
    results = pipeline.combine(scenario, models, forces, mobilities, table)
    full, wavenumber = full_wavenumber_grid(table["mobility_wavenumber"].values,
                                            table["wavenumber"].values)
    up, down = pipeline.output_sampling(scenario, float(forces.attrs["time_step"]))
    dynamic = resample_poly(forces["dynamic_force"].values, up, down, axis=-1)
    step = float(forces.attrs["time_step"]) * down / up
    start = forces["wheel_position"].values[:, 0]
    ppv_fixed, ppv_moving = [], []
    for wheel in range(dynamic.shape[0]):  # each wheel's force alone, fixed and moving
        force = dynamic[wheel:wheel + 1]
        fixed = receiver_velocity_fixed(force, step, mobilities["mobility"].values,
                                        mobilities["frequency"].values)[:, 2]
        moving = receiver_velocity_moving(
            force, step, full, wavenumber, table["frequency"].values,
            speed=scenario.analysis.speed, wheel_position=start[wheel:wheel + 1],
            receiver_position=[r.y for r in scenario.receivers],
            period_length=scenario.analysis.moving_period_length).dynamic[:, 2]
        ppv_fixed.append(np.abs(fixed).max(axis=-1))
        ppv_moving.append(np.abs(moving).max(axis=-1))
    ppv_fixed, ppv_moving = np.array(ppv_fixed), np.array(ppv_moving)  # (wheel, receiver)
    comparisons = []
    for r, receiver in enumerate(MOVING_RECEIVERS):
        errors = np.abs(ppv_moving[:, r] / ppv_fixed[:, r] - 1)
        worst = int(np.argmax(errors))
        comparisons.append(Comparison(
            f"PPV z of one wheel's dynamic force, moving against fixed, at {receiver['name']} "
            f"(worst of the 6 wheels: wheel {worst + 1})", 1e3 * float(ppv_fixed[worst, r]),
            1e3 * float(ppv_moving[worst, r]), float(errors[worst]), 0.01, "mm/s"))
    z = {name: 1e3 * results[name].sel(component="z").values
         for name in ("velocity_fixed_source", "velocity_dynamic", "velocity")}
    time = results["time"].values
    all_fixed = np.abs(z["velocity_fixed_source"]).max(axis=-1)
    all_moving = np.abs(z["velocity_dynamic"]).max(axis=-1)
    peak_time = time[np.argmax(np.abs(z["velocity_fixed_source"][0]))]
    window = np.abs(time - peak_time) < 0.15
    side_by_side = ", ".join(
        f"{r['name']}: {f:.2f} (fixed) and {m:.2f} mm/s (moving)"
        for r, f, m in zip(MOVING_RECEIVERS, all_fixed, all_moving, strict=True))
    return CheckResult(
        "consistency.fixed_vs_moving_source", MODULE,
        "Fixed and moving source for the default case",
        "railvib's moving source (every wheel force travels with the vehicle, summed in the "
        "(k_y, ω) domain) against its fixed source (every force at the defect, the method "
        "paper's eq. 9) for the default case at 2 and 8 m. For one wheel's force at a "
        "receiver abreast of the defect the two agree to second order in v/C_R.",
        tuple(comparisons),
        (Plot("time [s]", "vertical velocity at 2 m [mm/s]",
              (Curve("fixed source (dynamic)", time[window],
                     z["velocity_fixed_source"][0][window], role="reference"),
               Curve("moving source (dynamic)", time[window], z["velocity_dynamic"][0][window]),
               Curve("moving source (dynamic + quasi-static)", time[window],
                     z["velocity"][0][window]))),
         Plot("receiver distance from the rail [m]", "PPV z [mm/s]",
              (Curve("fixed source, all wheels", np.array([2.0, 8.0]), all_fixed,
                     role="reference"),
               Curve("moving source, all wheels", np.array([2.0, 8.0]), all_moving)),
              xscale="log", yscale="log")),
        "One wheel: the impact lasts a few ms, the wheel moves a few cm meanwhile, and "
        "broadside to the motion the first-order Doppler shifts of the waves leaving forwards "
        "and backwards cancel, leaving (v/C_R)² ≈ 0.4 % at 30 km/h: tolerance 1 %. All "
        f"wheels together (not a validation, a result): {side_by_side}. When one wheel hits "
        "the defect the others' forces respond at the same instant through the rail and the "
        "bogie; the fixed source puts those forces at the defect, where they partly cancel the "
        "impact's field, while the moving source keeps them where the wheels are.")
