"""Step ``combination``: receiver velocities from the forces and the mobilities
(:mod:`railvib.propagation`), and the indicators (:mod:`railvib.pipeline.indicators`), as one
labelled dataset.

Fixed source (the paper's method, ``analysis.source_model = "fixed"``): every wheel's dynamic
force acts at the position of the first located defect, ``y_d``. Moving source (``"moving"``):
every wheel force, and with ``contributions = ["dynamic", "quasi_static"]`` every static axle
load, travels with the vehicle (:mod:`railvib.pipeline.moving`).

Components that vanish by symmetry (:func:`railvib.propagation.zero_by_symmetry`: along the
track on the plane y = y_d of the fixed source; transverse on the track axis under both rails)
are set to exact zeros in the fixed source's velocity (also ``velocity_fixed_source`` of a moving
source) and flagged in ``zero_by_symmetry``; their levels in dB are NaN, never -inf
(:mod:`railvib.pipeline.indicators`).
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from railvib.pipeline.forces import output_sampling
from railvib.pipeline.models import Models
from railvib.pipeline.warnings import run_warnings
from railvib.scenario import Scenario
from railvib.vehicle.layout import wheel_labels

COORDINATE_LABELS = {
    "receiver": ("", "receiver"),
    "component": ("", "velocity component (x transverse, y along the track, z down)"),
    "frequency": ("Hz", "frequency"),
    "time": ("s", "time"),
    "force_time": ("s", "time of the vehicle/track simulation"),
    "wheel": ("", "wheel (1 = leading)"),
}
"""Units and long names of the coordinates of a results dataset."""



def combine(scenario: Scenario, models: Models, forces: xr.Dataset,
            mobilities: xr.Dataset, wavenumber_mobilities: xr.Dataset | None = None
            ) -> xr.Dataset:
    """Receiver velocities (step 3) and indicators, as one labelled dataset.

    Fixed source: ``velocity`` is the dynamic contribution with every force at the defect.
    Moving source: ``velocity`` is the sum of the contributions the scenario asks for, also
    kept apart (``velocity_dynamic``, ``velocity_quasi_static``), beside the fixed source's
    (``velocity_fixed_source``) for comparison; the indicators are those of ``velocity``."""
    from scipy.signal import resample_poly

    from railvib.pipeline.indicators import indicator_dataset
    from railvib.propagation import receiver_velocity_fixed, zero_by_symmetry

    time_step = float(forces.attrs["time_step"])
    up, down = output_sampling(scenario, time_step)
    dynamic = forces["dynamic_force"].values
    resampled = resample_poly(dynamic, up, down, axis=-1) if (up, down) != (1, 1) else dynamic
    output_step = time_step * down / up
    velocity = receiver_velocity_fixed(resampled, output_step, mobilities["mobility"].values,
                                       mobilities["frequency"].values, per_wheel=False)
    zero = zero_by_symmetry(np.stack([mobilities[f"receiver_{axis}"].values for axis in "xyz"],
                                     axis=-1), load=str(mobilities.attrs.get("load", "both_rails")))
    velocity[zero] = 0.0                      # exact, where the model gives round-off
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
        from railvib.pipeline.moving import moving_source_velocity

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
    # the moving source's velocity: the motion breaks the symmetry in y, and its wavenumber
    # mobilities do not record their load case, so nothing is flagged
    moving = wavenumber_mobilities is not None
    indicators = indicator_dataset(velocity_da, frequency_min=scenario.analysis.frequency_min,
                                   frequency_max=scenario.analysis.frequency_max,
                                   zero_by_symmetry=np.zeros_like(zero) if moving else zero)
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
    dataset = dataset.assign_coords(wheel_label=("wheel", wheel_labels(models.vehicle.layout),
                                                 {"units": "", "long_name": "wheel, by axle and "
                                                  "the body that carries it"}))
    for name, (units, long_name) in COORDINATE_LABELS.items():
        if name in dataset.coords:
            dataset[name].attrs.update(units=units, long_name=long_name)
    for name in ("x", "y", "z"):
        values = [getattr(r, name) for r in scenario.receivers]
        dataset = dataset.assign_coords(
            {f"receiver_{name}": ("receiver", values,
                                  {"units": "m", "long_name": f"receiver {name}"})})
    # the foundation's values and, when fitted, its fit (Foundation.as_attrs, via the forces)
    dataset.attrs.update({name: value for name, value in forces.attrs.items()
                          if name.startswith("foundation_")})
    dataset.attrs.update(
        simulation_time_step=float(forces.attrs["time_step"]),
        foundation_source=str(forces.attrs.get("foundation_source", "")),
        foundation_fitting_error=float(forces.attrs.get("foundation_fitting_error", np.nan)),
        mobility_ky_relative_error=float(mobilities.attrs.get("ky_relative_error", np.nan)),
        source_position=models.source_position,
        notes="; ".join(models.notes),
        warnings=json.dumps(run_warnings(scenario, models, forces, mobilities)))
    return dataset
