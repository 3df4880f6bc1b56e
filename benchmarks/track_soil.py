"""Track/soil costs: transfer mobilities at 6 receivers (2 to 32 m) x 200 frequencies
(1-250 Hz) on a 3-layer soil, from an empty cache and from the cache, with the split by stage
(Green's-function tables, k_x grids, interface flexibility, solve, track equations, radiated
field and the rest of the k_y integration), the peak memory of the whole computation
(tracemalloc, numpy buffers included), and the wavenumber-domain mobilities of the moving
source on a 500 k_y x 20 frequency grid; and the transfer mobilities of every track type (the
same soil, receivers and frequencies, no cache), with their time relative to the ballasted
track's and the k_y integrand evaluations per frequency."""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _timing import measure
from railvib.cache import Cache
from railvib.pipeline.mobilities import transfer_mobilities
from railvib.scenario import preset_values
from railvib.soil.layers import SoilProfile
from railvib.track_soil import (
    coupled,
    interface,
    mobility,
    track_from_values,
    transfer_mobility_dataset,
    transfer_mobility_wavenumber,
)

FREQUENCY = np.linspace(1.0, 250.0, 200)
TRACK_TYPES = ("ballasted_tram_54e1", "ballasted_tram_54e1_usp", "ballasted_tram_54e1_mat",
               "slab_metro", "embedded_tram_grooved", "floating_slab_tram")
"""The track presets of the by-type rows; the first is the reference of the time ratio."""
RECEIVERS = np.array([[x, 0.0, 0.0] for x in (2.0, 4.0, 8.0, 12.0, 16.0, 32.0)])


def _case():
    track = track_from_values(preset_values("track", "ballasted_tram_54e1"))
    soil = SoilProfile.from_values(preset_values("soil", "brussels")["layers"])
    return track, soil


class _Stages:
    """Wall time spent in each stage, by wrapping the stage functions."""

    def __init__(self):
        self.seconds = {}
        self._patched = []

    def wrap(self, module, name, stage):
        original = getattr(module, name)

        def timed(*args, **kwargs):
            start = time.perf_counter()
            try:
                return original(*args, **kwargs)
            finally:
                self.seconds[stage] = self.seconds.get(stage, 0.0) + time.perf_counter() - start

        setattr(module, name, timed)
        self._patched.append((module, name, original))

    def restore(self):
        for module, name, original in self._patched:
            setattr(module, name, original)


def _evaluations_per_frequency(track, soil) -> float:
    """Mean k_y integrand evaluations per frequency of one transfer-mobility run."""
    counts = []
    original = mobility.integrate_adaptive

    def counted(*args, **kwargs):
        result = original(*args, **kwargs)
        counts.append(result.n_evaluation)
        return result

    mobility.integrate_adaptive = counted
    try:
        transfer_mobility_dataset(track, soil, FREQUENCY, RECEIVERS)
    finally:
        mobility.integrate_adaptive = original
    return float(np.concatenate(counts).mean())


def by_track_type(soil, repeat=3) -> list[dict]:
    """Rows of the transfer mobilities of each preset of :data:`TRACK_TYPES`: best wall time
    of `repeat` rounds (each round runs every preset once, so a change of the machine's load
    falls on all of them alike) and its ratio to the first preset's; the same for the CPU time
    of the process (all threads: the work, less sensitive to other processes on the machine);
    and the k_y integrand evaluations per frequency (the work of the adaptive integral, which
    does not depend on the load at all)."""
    size = f"{RECEIVERS.shape[0]} receivers x {FREQUENCY.size} frequencies, 3 layers"
    tracks = {name: track_from_values(preset_values("track", name)) for name in TRACK_TYPES}
    for track in tracks.values():
        transfer_mobility_dataset(track, soil, FREQUENCY[:3], RECEIVERS[:2])  # compile, grids
    best = dict.fromkeys(tracks, float("inf"))
    cpu = dict.fromkeys(tracks, float("inf"))
    for _ in range(repeat):
        for name, track in tracks.items():
            start, start_cpu = time.perf_counter(), time.process_time()
            transfer_mobility_dataset(track, soil, FREQUENCY, RECEIVERS)
            best[name] = min(best[name], time.perf_counter() - start)
            cpu[name] = min(cpu[name], time.process_time() - start_cpu)
    rows = []
    for name, track in tracks.items():
        rows.append({"stage": f"transfer mobilities, {name}", "size": size, "wall_s": best[name],
                     "throughput": best[name] / best[TRACK_TYPES[0]], "unit": "x ballasted time",
                     "peak_mb": None})
        rows.append({"stage": f"  CPU time, {name}", "size": size, "wall_s": cpu[name],
                     "throughput": cpu[name] / cpu[TRACK_TYPES[0]], "unit": "x ballasted CPU",
                     "peak_mb": None})
        rows.append({"stage": f"  k_y evaluations per frequency, {name}", "size": size,
                     "wall_s": 0.0, "throughput": _evaluations_per_frequency(track, soil),
                     "unit": "evaluations", "peak_mb": None})
    return rows


def run() -> list[dict]:
    track, soil = _case()
    size = f"{RECEIVERS.shape[0]} receivers x {FREQUENCY.size} frequencies, 3 layers"
    n_values = RECEIVERS.shape[0] * FREQUENCY.size
    # warm up (numba compilation) on a small case
    transfer_mobility_dataset(track, soil, FREQUENCY[:3], RECEIVERS[:2])
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        cache = Cache(folder)
        # one run from an empty cache, timed as a whole and by stage (the wrappers cost
        # microseconds per call); it fills the cache
        stages = _Stages()
        stages.wrap(mobility, "green_table", "Green's-function tables")
        stages.wrap(mobility.itf, "interface_grid", "k_x grids and Filon weights (interface)")
        stages.wrap(mobility, "receiver_grid", "k_x grids and Filon weights (receivers)")
        stages.wrap(interface, "flexibility_rows", "interface flexibility (k_x integrals)")
        stages.wrap(interface, "solve_interface", "interface solve (footprint stiffness)")
        stages.wrap(coupled, "track_response", "track equations")
        stages.wrap(coupled, "radiated_field", "radiated field (k_x integrals at receivers)")
        start = time.perf_counter()
        try:
            data = transfer_mobilities(track, soil, FREQUENCY, RECEIVERS, cache=cache)
        finally:
            stages.restore()
        total = time.perf_counter() - start
        rows.append({"stage": "transfer mobilities, empty cache", "size": size,
                     "wall_s": total, "throughput": n_values / total, "unit": "mobilities/s",
                     "peak_mb": None})
        accounted = sum(stages.seconds.values())
        for stage, seconds in stages.seconds.items():
            rows.append({"stage": f"  {stage}", "size": size, "wall_s": seconds,
                         "throughput": None, "unit": "", "peak_mb": None})
        rows.append({"stage": "  k_y integration (adaptive panels, bookkeeping, cache write)",
                     "size": size, "wall_s": total - accounted, "throughput": None, "unit": "",
                     "peak_mb": None})
        wall, peak, _ = measure(lambda: transfer_mobilities(track, soil, FREQUENCY, RECEIVERS,
                                                            cache=cache),
                                repeat=3)
        rows.append({"stage": "transfer mobilities, from the cache", "size": size,
                     "wall_s": wall, "throughput": n_values / wall, "unit": "mobilities/s",
                     "peak_mb": peak})
    rows.append({"stage": "achieved k_y accuracy (estimate)", "size": size,
                 "wall_s": 0.0, "throughput": float(data.attrs["ky_relative_error"]),
                 "unit": "relative error", "peak_mb": None})
    # peak memory of the whole computation (a traced run: tracemalloc slows it a little)
    _, peak, _ = measure(lambda: transfer_mobility_dataset(track, soil, FREQUENCY, RECEIVERS), repeat=0)
    rows.append({"stage": "peak memory, empty cache (traced run)", "size": size,
                 "wall_s": 0.0, "throughput": None, "unit": "", "peak_mb": peak})
    # the moving source's wavenumber-domain mobilities
    wavenumber = np.linspace(0.0, 10.0, 500)
    few = FREQUENCY[::10]
    receivers_xz = RECEIVERS[:, [0, 2]]
    wall, peak, _ = measure(lambda: transfer_mobility_wavenumber(
        track, soil, few, receivers_xz, wavenumber), repeat=1)
    n_pairs = wavenumber.size * few.size
    rows.append({"stage": "wavenumber-domain mobilities (moving source)",
                 "size": f"{RECEIVERS.shape[0]} receivers x {wavenumber.size} k_y x "
                         f"{few.size} frequencies",
                 "wall_s": wall, "throughput": n_pairs / wall, "unit": "(k_y, f) pairs/s",
                 "peak_mb": peak})
    rows += by_track_type(soil)
    return rows
