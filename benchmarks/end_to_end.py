"""The default case end to end, stage by stage, and how the cost grows.

1. The default case from an empty mobility cache and with the mobilities cached (numba's cache
   warm in both: a first warm-up run compiles).
2. Growth with the number of receivers (1, 3, 5, 10 at 2 to 32 m from the rail): the
   mobilities from an empty cache, the other stages with them cached.
3. Growth with the passage length (the run-in before and after the defect: 3, 10, 30 m): the
   forces and the combination, the mobilities cached.
4. The moving source (``source_model = "moving"``, dynamic + quasi-static contributions): the
   wavenumber-domain mobilities from an empty cache and the combination.

The peak memory is the process's peak resident set size so far (all stages, numba and
libraries included), so it only grows down the table.
"""

from __future__ import annotations

import os
import resource
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _timing import private_cache
from railvib import pipeline
from railvib.scenario import default_scenario, scenario_from_dict

RAIL_OFFSET = 0.725
"""Outer rail from the track centre line [m] (half the gauge plus half the rail head)."""


def _stages(scenario, output) -> dict[str, float]:
    """Wall time of each step; untraced (tracemalloc would slow the Python-heavy steps)."""
    times = {}
    start = time.perf_counter()
    models = pipeline.build_models(scenario)
    times["models"] = time.perf_counter() - start
    start = time.perf_counter()
    forces = pipeline.compute_forces(scenario, models)
    times["forces"] = time.perf_counter() - start
    start = time.perf_counter()
    mobilities = pipeline.compute_mobilities(scenario, models)
    wavenumber = pipeline.compute_wavenumber_mobilities(scenario, models)
    times["mobilities"] = time.perf_counter() - start
    start = time.perf_counter()
    dataset = pipeline.combine(scenario, models, forces, mobilities, wavenumber)
    times["combination"] = time.perf_counter() - start
    start = time.perf_counter()
    pipeline.write_outputs(scenario, dataset, output)
    times["outputs"] = time.perf_counter() - start
    return times


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e3  # Linux: kB -> MB


def _drop_site_entries(cache) -> None:
    """Remove the mobilities and the foundation fit from the cache, keep the vehicle."""
    for entry in os.listdir(cache):
        if entry.endswith(".nc"):
            os.remove(os.path.join(cache, entry))


def _variant(**changes) -> object:
    data = default_scenario().model_dump(mode="json")
    for section, values in changes.items():
        if isinstance(values, dict):
            data[section].update(values)
        else:
            data[section] = values
    return scenario_from_dict(data)


def _receivers(n: int) -> list[dict]:
    distances = np.geomspace(2.0, 32.0, n) if n > 1 else np.array([2.0])
    return [{"name": f"{d:.3g} m", "x": RAIL_OFFSET + float(d), "y": 0.0, "z": 0.0}
            for d in distances]


def _row(stage, size, wall, peak=None):
    return {"stage": stage, "size": size, "wall_s": wall, "throughput": None, "unit": "",
            "peak_mb": peak}


def run() -> list[dict]:
    scenario = default_scenario()
    rows = []
    with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as output:
        with private_cache(cache):
            pipeline.run_scenario(scenario, output)  # warm-up: numba, vehicle cache
            _drop_site_entries(cache)
            for label in ("empty site cache", "site cached"):
                times = _stages(scenario, output)
                for stage, wall in times.items():
                    rows.append(_row(f"{label}: {stage}", "default case", wall))
                rows.append(_row(f"{label}: total", "5 receivers, 6 wheels",
                                 sum(times.values()), _peak_mb()))
            for n in (1, 3, 5, 10):
                _drop_site_entries(cache)
                times = _stages(_variant(receivers=_receivers(n)), output)
                rows.append(_row("receivers: mobilities, empty cache", f"{n} receivers",
                                 times["mobilities"], _peak_mb()))
                rows.append(_row("receivers: combination", f"{n} receivers",
                                 times["combination"]))
            for run_in in (3.0, 10.0, 30.0):
                variant = _variant(analysis={"track_start": -run_in, "track_end": run_in})
                times = _stages(variant, output)
                size = f"track {-run_in:g} to {run_in:g} m"
                rows.append(_row("passage: forces", size, times["forces"]))
                rows.append(_row("passage: combination", size, times["combination"], _peak_mb()))
            moving = _variant(analysis={"source_model": "moving",
                                        "contributions": ["dynamic", "quasi_static"]})
            for label in ("empty cache", "cached"):
                if label == "empty cache":
                    _drop_site_entries(cache)
                times = _stages(moving, output)
                rows.append(_row(f"moving source, {label}: mobilities (fixed + k_y grid)", "5 receivers",
                                 times["mobilities"]))
                rows.append(_row(f"moving source, {label}: combination", "5 receivers",
                                 times["combination"], _peak_mb()))
    return rows
