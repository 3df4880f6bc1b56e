"""The railvib pipeline: a validated scenario in, results and report out.

Steps (DESIGN.md section 1):

1. ``models``       the kernel objects of the scenario (SI, frozen);
2. ``foundation``   the lumped foundation of the time-domain track: given, or fitted to the 2.5D
                    rail receptances of the site at the load and the next two supports (cached
                    on disk; the fit's values and errors go into the results' attributes);
3. ``forces``       vehicle/track interaction over the defect: wheel/rail forces F_i(t)
                    (:func:`railvib.dynamics.simulate`);
4. ``mobilities``   2.5D track/soil transfer mobilities from the defect to the receivers
                    (:func:`railvib.track_soil.transfer_mobility_dataset`, cached on disk;
                    for the moving source also on a (k_y, f) grid);
5. ``combination``  receiver velocities (:mod:`railvib.propagation`) and the indicators
                    (:mod:`railvib.pipeline.indicators`);
6. ``outputs``      results.nc, summary.csv, figures and report.html.

Nothing is written to the output folder before every computing step has succeeded, and each file
is written atomically, so a failed or interrupted run leaves no half-written results.

Fixed source (the paper's method, ``analysis.source_model = "fixed"``): every wheel's dynamic
force acts at the position of the first located defect, ``y_d``; receivers' ``y`` are measured in
the same frame, so the mobilities are computed at ``(x, y - y_d, z)``.

Moving source (``"moving"``, beyond the paper): every wheel force, and with
``contributions = ["dynamic", "quasi_static"]`` every static axle load, travels with the vehicle;
step 4 then also computes the mobilities on a (k_y, f) grid and step 5 combines them in the
wavenumber domain (:mod:`railvib.pipeline.moving`, :mod:`railvib.propagation.moving_source`).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import xarray as xr

from railvib.io import summary_rows
from railvib.pipeline.combination import combine
from railvib.pipeline.forces import compute_forces, output_sampling, simulation_time_step
from railvib.pipeline.foundation import site_foundation, track_foundation
from railvib.pipeline.mobilities import (
    compute_mobilities,
    compute_wavenumber_mobilities,
    mobility_frequencies,
    receiver_points,
)
from railvib.pipeline.models import Models, build_models
from railvib.pipeline.outputs import write_outputs
from railvib.scenario import Scenario

__all__ = ["STEPS", "Models", "build_models", "combine", "compute_forces", "compute_mobilities",
           "compute_wavenumber_mobilities", "mobility_frequencies", "output_sampling",
           "receiver_points", "run_scenario", "simulation_time_step", "site_foundation",
           "summary_rows", "track_foundation", "write_outputs"]

STEPS = {
    "models": "build the soil, track, vehicle and defect models",
    "foundation": "lumped foundation of the time-domain track (given, or fitted to the site)",
    "forces": "vehicle/track interaction over the defect (wheel/rail forces)",
    "mobilities": "2.5D track/soil transfer mobilities",
    "combination": "receiver velocities and indicators",
    "outputs": "results.nc, summary.csv, figures, report.html",
}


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
    step("foundation")
    foundation = track_foundation(models)
    step("forces")
    forces = compute_forces(scenario, models, foundation)
    step("mobilities")
    mobilities = compute_mobilities(scenario, models)
    wavenumber = compute_wavenumber_mobilities(scenario, models)
    step("combination")
    dataset = combine(scenario, models, forces, mobilities, wavenumber)
    step("outputs")
    write_outputs(scenario, dataset, output_directory,
                  cache_keys={"mobility": str(mobilities.attrs.get("cache_key", ""))})
    return dataset
