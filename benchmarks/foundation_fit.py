"""The foundation fit of the time-domain track: its 2.5D targets (the rail receptances at the
load and the next two supports) and the fit itself, for every ballasted preset on each soil."""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _timing import measure
from railvib.scenario import soil_preset, track_preset
from railvib.track import FIT_FREQUENCIES, fit_foundation, fit_positions, lysmer_foundation
from railvib.track_soil import track_receptance

SITES = (("ballasted_tram_54e1", "brussels"), ("ballasted_tram_54e1", "homogeneous_halfspace"),
         ("ballasted_mainline_60e1", "brussels"),
         ("ballasted_mainline_60e1", "homogeneous_halfspace"))


def run() -> list[dict]:
    rows = []
    for track_name, soil_name in SITES:
        track, soil = track_preset(track_name), soil_preset(soil_name)
        y = fit_positions(track)

        def targets(track=track, soil=soil, y=y):
            return track_receptance(track, soil, FIT_FREQUENCIES, positions=y)

        target = targets()                                  # compiles the kernels once
        wall, peak, _ = measure(targets, repeat=2)
        size = f"{y.size} positions x {FIT_FREQUENCIES.size} frequencies"
        rows.append({"stage": f"2.5D fit targets, {track_name} on {soil_name}", "size": size,
                     "wall_s": wall, "throughput": None, "unit": "", "peak_mb": peak})
        initial = lysmer_foundation(track, soil.layers[0])
        wall, peak, fit = measure(lambda track=track, target=target, initial=initial, y=y:
                                  fit_foundation(track, FIT_FREQUENCIES, target,
                                                 initial=initial, positions=y), repeat=2)
        rows.append({"stage": f"foundation fit, {track_name} on {soil_name} (largest error "
                              f"{fit.fitting_error:.1%})", "size": size, "wall_s": wall,
                     "throughput": None, "unit": "", "peak_mb": peak})
    return rows
