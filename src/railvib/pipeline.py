"""The railvib pipeline: a validated scenario in, results and report out.

Steps (DESIGN.md section 1):

1. ``models``       the kernel objects of the scenario (SI, frozen);
2. ``forces``       vehicle/track interaction over the defect: wheel/rail forces F_i(t)
                    (:func:`railvib.dynamics.simulate`);
3. ``mobilities``   2.5D track/soil transfer mobilities from the defect to the receivers
                    (:func:`railvib.track_soil.transfer_mobility_dataset`, cached on disk;
                    for the moving source also on a (k_y, f) grid);
4. ``combination``  receiver velocities (:mod:`railvib.propagation`) and the indicators
                    (:mod:`railvib.assessment`);
5. ``outputs``      results.nc, summary.csv, figures and report.html.

Nothing is written to the output folder before every computing step has succeeded, and each file
is written atomically, so a failed or interrupted run leaves no half-written results.

Fixed source (the paper's method, ``analysis.source_model = "fixed"``): every wheel's dynamic
force acts at the position of the first located defect, ``y_d``; receivers' ``y`` are measured in
the same frame, so the mobilities are computed at ``(x, y - y_d, z)``.

Moving source (``"moving"``, beyond the paper): every wheel force, and with
``contributions = ["dynamic", "quasi_static"]`` every static axle load, travels with the vehicle;
step 3 then also computes the mobilities on a (k_y, f) grid and step 4 combines them in the
wavenumber domain (:mod:`railvib.moving`, :mod:`railvib.propagation.moving_source`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from railvib.errors import InputError, NotImplementedStepError
from railvib.run_warnings import run_warnings
from railvib.scenario import Scenario
from railvib.scenario.defects import defect_location

STEPS = {
    "models": "build the soil, track, vehicle and defect models",
    "forces": "vehicle/track interaction over the defect (wheel/rail forces)",
    "mobilities": "2.5D track/soil transfer mobilities",
    "combination": "receiver velocities and indicators",
    "outputs": "results.nc, summary.csv, figures, report.html",
}

MOBILITY_FREQUENCY_STEP = 0.5
"""Spacing [Hz] of the frequencies where the transfer mobilities are computed; the combination
interpolates them (polar interpolation, exact for a pure delay up to 1 / (2 x 0.5 Hz) = 1 s)."""

OUTPUT_OVERSAMPLING = 20
"""Output sampling rate / frequency_max: 20 keeps the peak of a sampled frequency_max sine within
1.2 % of the true peak (1 - cos(pi / 20))."""


COORDINATE_LABELS = {
    "receiver": ("", "receiver"),
    "component": ("", "velocity component (x transverse, y along the track, z down)"),
    "frequency": ("Hz", "frequency"),
    "time": ("s", "time"),
    "force_time": ("s", "time of the vehicle/track simulation"),
    "wheel": ("", "wheel (1 = leading)"),
}
"""Units and long names of the coordinates of a results dataset."""


@dataclass
class Models:
    """The kernel objects of a scenario."""

    soil: Any
    track: Any
    vehicle: Any
    defects: list
    foundation: Any = None
    source_position: float = 0.0
    notes: list[str] = field(default_factory=list)


def build_models(scenario: Scenario, *, base_directory: str | Path | None = None) -> Models:
    """The kernel objects of `scenario`; physics errors found here are :class:`InputError`."""
    from railvib import contact, dynamics
    from railvib.track import Foundation

    soil = scenario.soil.to_model()
    track = scenario.track.to_model()
    vehicle = scenario.vehicle.to_model(base_directory=base_directory)
    defects = []
    for section in scenario.defect:
        values = section.model_dump()
        if values.get("file") is not None and base_directory is not None:
            values["file"] = str(Path(base_directory) / values["file"])
        defects.append(contact.from_scenario(values))
    foundation = None
    if scenario.track.foundation is not None:
        foundation = Foundation(**scenario.track.foundation.model_dump(), source="given")
    analysis = scenario.analysis
    if analysis.time_step is not None:
        limit = dynamics.maximum_time_step(vehicle, track, defects, analysis.speed)
        if analysis.time_step > limit:
            raise InputError("analysis.time_step", analysis.time_step,
                             f"must be <= {limit:.3g} s for this contact stiffness, wheel load "
                             "and defect (40 steps per contact period and per defect crossing)",
                             unit="s")
    located = [y for y in map(defect_location, scenario.defect) if y is not None]
    notes = []
    if len(set(located)) > 1:
        notes.append(f"fixed source: all wheel forces act at the first defect, y = {located[0]:g} m")
    return Models(soil=soil, track=track, vehicle=vehicle, defects=defects,
                  foundation=foundation, source_position=located[0] if located else 0.0,
                  notes=notes)


def output_sampling(scenario: Scenario, simulation_time_step: float) -> tuple[int, int]:
    """``(up, down)`` resampling factors from the simulation's rate to the output rate, which is
    about OUTPUT_OVERSAMPLING x frequency_max (exact when the ratio is rational)."""
    target = OUTPUT_OVERSAMPLING * scenario.analysis.frequency_max
    ratio = Fraction(target * simulation_time_step).limit_denominator(1000)
    if ratio >= 1:
        return 1, 1
    return ratio.numerator, ratio.denominator


def simulation_time_step(scenario: Scenario, models: Models) -> float:
    """The time step [s]: the scenario's, or the largest step below the dynamics module's limit
    that is a whole fraction of the output sampling interval (so the output rate is exact)."""
    from railvib.dynamics import maximum_time_step

    if scenario.analysis.time_step is not None:
        return scenario.analysis.time_step
    limit = maximum_time_step(models.vehicle, models.track, models.defects, scenario.analysis.speed)
    output_interval = 1.0 / (OUTPUT_OVERSAMPLING * scenario.analysis.frequency_max)
    return output_interval / math.ceil(output_interval / limit)


def compute_forces(scenario: Scenario, models: Models) -> xr.Dataset:
    """Wheel/rail forces over the defect (step 1)."""
    from railvib.dynamics import simulate

    if scenario.track.type != "ballasted":
        raise NotImplementedStepError("vehicle/track interaction on slab or embedded track "
                                      "(only ballasted track is built in the time domain)",
                                      "issue 6")
    analysis = scenario.analysis
    return simulate(models.vehicle, models.track, models.defects, analysis.speed,
                    soil=models.soil, foundation=models.foundation,
                    time_step=simulation_time_step(scenario, models),
                    track_start=analysis.track_start, track_end=analysis.track_end)


def receiver_points(scenario: Scenario, models: Models) -> np.ndarray:
    """Receivers relative to the source, ``(n_receiver, 3)`` [m]: (x, y - y_d, z)."""
    return np.array([[r.x, r.y - models.source_position, r.z] for r in scenario.receivers])


def mobility_frequencies(scenario: Scenario) -> np.ndarray:
    """Frequencies [Hz] of the transfer mobilities: every MOBILITY_FREQUENCY_STEP up to
    frequency_max."""
    step = MOBILITY_FREQUENCY_STEP
    return np.arange(step, scenario.analysis.frequency_max + step / 2, step)


def compute_mobilities(scenario: Scenario, models: Models) -> xr.Dataset:
    """Transfer mobilities from the source to the receivers (step 2), cached on disk."""
    from railvib.track_soil import transfer_mobility_dataset

    return transfer_mobility_dataset(models.track, models.soil, mobility_frequencies(scenario),
                                     receiver_points(scenario, models))


def compute_wavenumber_mobilities(scenario: Scenario, models: Models) -> xr.Dataset | None:
    """The moving source's mobilities on a (k_y, f) grid (:mod:`railvib.moving`), cached on
    disk; None for the fixed source."""
    if scenario.analysis.source_model != "moving":
        return None
    from railvib.moving import wavenumber_mobilities

    return wavenumber_mobilities(scenario, models, mobility_frequencies(scenario))


def combine(scenario: Scenario, models: Models, forces: xr.Dataset,
            mobilities: xr.Dataset, wavenumber_mobilities: xr.Dataset | None = None
            ) -> xr.Dataset:
    """Receiver velocities (step 3) and indicators, as one labelled dataset.

    Fixed source: ``velocity`` is the dynamic contribution with every force at the defect.
    Moving source: ``velocity`` is the sum of the contributions the scenario asks for, also
    kept apart (``velocity_dynamic``, ``velocity_quasi_static``), beside the fixed source's
    (``velocity_fixed_source``) for comparison; the indicators are those of ``velocity``."""
    from scipy.signal import resample_poly

    from railvib.assessment import indicator_dataset
    from railvib.propagation import receiver_velocity_fixed

    time_step = float(forces.attrs["time_step"])
    up, down = output_sampling(scenario, time_step)
    dynamic = forces["dynamic_force"].values
    resampled = resample_poly(dynamic, up, down, axis=-1) if (up, down) != (1, 1) else dynamic
    output_step = time_step * down / up
    velocity = receiver_velocity_fixed(resampled, output_step, mobilities["mobility"].values,
                                       mobilities["frequency"].values, per_wheel=False)
    time = forces["time"].values[0] + output_step * np.arange(velocity.shape[-1])
    labels = [r.label for r in scenario.receivers]
    coords = {"receiver": ("receiver", labels, {"units": "", "long_name": "receiver"}),
              "component": ("component", ["x", "y", "z"], {"units": "", "long_name": "component"}),
              "time": ("time", time, {"units": "s", "long_name": "time"})}

    def labelled(values, long_name, name):
        return xr.DataArray(values, dims=("receiver", "component", "time"), coords=coords,
                            attrs={"units": "m/s", "long_name": long_name}, name=name)

    extra = []
    if wavenumber_mobilities is None:
        velocity_da = labelled(velocity, "ground velocity (dynamic contribution, fixed source)",
                               "velocity")
    else:
        from railvib.moving import moving_source_velocity

        quasi_static, dynamic = moving_source_velocity(scenario, forces, resampled, output_step,
                                                       wavenumber_mobilities)
        parts = [p for p in (quasi_static, dynamic) if p is not None]
        names = " + ".join(c.replace("_", "-") for c in scenario.analysis.contributions)
        velocity_da = labelled(sum(parts), f"ground velocity (moving source: {names})",
                               "velocity")
        extra.append(labelled(velocity, "ground velocity (dynamic contribution, fixed source)",
                              "velocity_fixed_source"))
        if dynamic is not None:
            extra.append(labelled(dynamic, "ground velocity (dynamic contribution, moving "
                                  "source)", "velocity_dynamic"))
        if quasi_static is not None:
            extra.append(labelled(quasi_static, "ground velocity (quasi-static contribution, "
                                  "moving source)", "velocity_quasi_static"))
    indicators = indicator_dataset(velocity_da, frequency_min=scenario.analysis.frequency_min,
                                   frequency_max=scenario.analysis.frequency_max)
    dataset = _merge_results(forces, mobilities, velocity_da, indicators, scenario, models, extra)
    dataset.attrs["source_model"] = scenario.analysis.source_model
    if wavenumber_mobilities is not None:
        dataset.attrs.update(
            moving_period_length=float(wavenumber_mobilities.attrs["moving_period_length"]),
            moving_wavenumber_step=float(wavenumber_mobilities.attrs["wavenumber_step"]),
            moving_wavenumber_max=float(wavenumber_mobilities["wavenumber"].values[-1]))
    return dataset


def _merge_results(forces, mobilities, velocity, indicators, scenario, models,
                   extra=()) -> xr.Dataset:
    keep = ["contact_force", "dynamic_force", "static_wheel_load", "loss_wheel", "loss_start",
            "loss_end"]
    force_part = forces[[n for n in keep if n in forces]].rename({"time": "force_time"})
    mobility_part = mobilities[["mobility", "track_receptance"]].assign_coords(
        receiver=velocity["receiver"].values)
    dataset = xr.merge([force_part, mobility_part, velocity.to_dataset(),
                        *(e.to_dataset() for e in extra), indicators],
                       combine_attrs="drop_conflicts")
    dataset.attrs = {}
    dataset["wheel_radius"] = ("wheel", np.asarray(models.vehicle.wheel_radius, dtype=float),
                               {"units": "m", "long_name": "wheel radius"})
    dataset["wheel_start"] = ("wheel", forces["wheel_position"].values[:, 0],
                              {"units": "m", "long_name": "position of each wheel along the "
                               "track at the first time"})
    for name, (units, long_name) in COORDINATE_LABELS.items():
        if name in dataset.coords:
            dataset[name].attrs.update(units=units, long_name=long_name)
    for name in ("x", "y", "z"):
        values = [getattr(r, name) for r in scenario.receivers]
        dataset = dataset.assign_coords(
            {f"receiver_{name}": ("receiver", values,
                                  {"units": "m", "long_name": f"receiver {name}"})})
    dataset.attrs.update(
        simulation_time_step=float(forces.attrs["time_step"]),
        foundation_source=str(forces.attrs.get("foundation_source", "")),
        foundation_fitting_error=float(forces.attrs.get("foundation_fitting_error", np.nan)),
        mobility_ky_relative_error=float(mobilities.attrs.get("ky_relative_error", np.nan)),
        source_position=models.source_position,
        notes="; ".join(models.notes),
        warnings=json.dumps(run_warnings(scenario, models, forces, mobilities)))
    return dataset


def run_scenario(scenario: Scenario, output_directory: str | Path, *,
                 base_directory: str | Path | None = None,
                 on_step: Callable[[str, str], None] | None = None) -> xr.Dataset:
    """Run every step for `scenario`, write the outputs into `output_directory` and return the
    results dataset. `on_step(name, description)` is called as each step starts."""
    def step(name: str) -> None:
        if on_step is not None:
            on_step(name, STEPS[name])

    step("models")
    models = build_models(scenario, base_directory=base_directory)
    step("forces")
    forces = compute_forces(scenario, models)
    step("mobilities")
    mobilities = compute_mobilities(scenario, models)
    wavenumber = compute_wavenumber_mobilities(scenario, models)
    step("combination")
    dataset = combine(scenario, models, forces, mobilities, wavenumber)
    step("outputs")
    write_outputs(scenario, dataset, output_directory,
                  cache_keys={"mobility": str(mobilities.attrs.get("cache_key", ""))})
    return dataset


def write_outputs(scenario: Scenario, dataset, output_directory: str | Path, *,
                  cache_keys: dict[str, str] | None = None) -> Path:
    """Write ``results.nc``, ``summary.csv`` and (as the scenario asks) the figures and
    ``report.html`` of `dataset` into `output_directory`; returns the path of results.nc."""
    from railvib.io import write_results, write_summary_csv
    from railvib.report import build_report

    directory = Path(output_directory)
    if not scenario.output.time_histories:
        dataset = dataset.drop_vars([n for n, v in dataset.data_vars.items() if "time" in v.dims])
    path = write_results(dataset, directory / "results.nc", scenario_json=scenario.to_json(),
                         cache_keys=cache_keys)
    rows = summary_rows(dataset)
    if rows:
        write_summary_csv(rows, directory / "summary.csv")
    if scenario.output.report or scenario.output.figures:
        build_report(dataset.assign_attrs(scenario=scenario.to_json()), directory,
                     figures=scenario.output.figures)
    return path


def summary_rows(dataset) -> list[dict[str, object]]:
    """One row per receiver (and component) with every scalar indicator of the dataset: the
    variables whose dimensions are ``(receiver,)`` or ``(receiver, component)``."""
    names = [n for n, v in dataset.data_vars.items()
             if v.dims in (("receiver",), ("receiver", "component"))]
    if not names or "receiver" not in dataset.dims:
        return []
    components = dataset["component"].values if "component" in dataset.coords else [None]
    rows = []
    for i, receiver in enumerate(dataset["receiver"].values):
        for j, component in enumerate(components):
            row: dict[str, object] = {"receiver": str(receiver)}
            if component is not None:
                row["component"] = str(component)
            for name in names:
                variable = dataset[name]
                value = variable.values[i] if variable.dims == ("receiver",) else variable.values[i, j]
                row[f"{name} [{variable.attrs['units']}]"] = float(value)
            rows.append(row)
    return rows
