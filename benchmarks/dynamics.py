"""Vehicle/track benchmark: the t2000 preset over a 2 mm step up at 30 km/h, the whole passage
(every wheel over the step), on the default track; time steps per second of the compiled loop
and of the whole call, degrees of freedom and Newton iterations per step. A last row runs the
same passage from 20 m before the step, whose longer track has about 1,200 degrees of freedom
(the size of the issue's target, 50,000 steps/s). Then one row per track type (a preset of each
other section: under-sleeper pads, ballast mat, embedded, slab, floating slab), the same
passage on the Lysmer foundation of the same soil: time steps per second of the loop. A row
with the foundation the default case runs on (fitted to the default site, with its coupling:
the skyline solve, where the uncoupled Lysmer estimate runs on the band solve)."""

from __future__ import annotations

from _timing import measure

LONG_RUN_IN = 20.0
"""Distance [m] before the step where the long-track row starts (about 1,200 track dofs)."""

SECTION_PRESETS = ("ballasted_tram_54e1_usp", "ballasted_tram_54e1_mat", "embedded_tram_grooved",
                   "slab_metro", "floating_slab_tram")
"""The track presets of the per-type rows (the default ballasted track is the first row)."""


def run() -> list[dict]:
    from railvib.contact import StepUp
    from railvib.dynamics import simulate
    from railvib.scenario import soil_preset, track_preset
    from railvib.track import lysmer_foundation
    from railvib.validation.checks.references_dynamics import ESTIMATE_SOIL, preset_passage_track
    from railvib.vehicle import preset

    vehicle = preset("t2000")
    defects = [StepUp(height=0.002, position=0.0)]
    track, foundation = preset_passage_track()   # default track, Lysmer foundation estimate

    def passage(**options):
        return simulate(vehicle, track, defects, 30 / 3.6, foundation=foundation, **options)

    def describe(ds):
        n_step = ds.sizes["time"] - 1
        return n_step, (f"{ds.attrs['n_dof']} track dofs + {len(vehicle.coordinate_names)} "
                        f"vehicle coordinates, {n_step} steps of "
                        f"{ds.attrs['time_step'] * 1e6:.1f} us, "
                        f"{ds.attrs['mean_newton_iterations']:.2f} Newton iterations/step")

    passage()                                        # compile or load numba's cache
    wall, peak, ds = measure(passage, repeat=3)
    n_step, size = describe(ds)
    loop = min(passage().attrs["time_loop_seconds"] for _ in range(3))
    long = [passage(track_start=-LONG_RUN_IN) for _ in range(2)]
    n_long, size_long = describe(long[0])
    loop_long = min(d.attrs["time_loop_seconds"] for d in long)
    from railvib.pipeline import site_foundation

    fitted = site_foundation(track_preset("ballasted_tram_54e1"), soil_preset("brussels"))
    default_runs = [simulate(vehicle, track, defects, 30 / 3.6, foundation=fitted)
                    for _ in range(3)]
    n_default, size_default = describe(default_runs[0])
    loop_default = min(d.attrs["time_loop_seconds"] for d in default_runs)
    rows = [{"stage": "time loop, default case's fitted foundation (coupled: skyline solve)",
             "size": size_default, "wall_s": loop_default,
             "throughput": n_default / loop_default, "unit": "time steps/s", "peak_mb": None}]
    for name in SECTION_PRESETS:
        section = track_preset(name)
        found = lysmer_foundation(section, soil_preset(ESTIMATE_SOIL).layers[0])
        runs = [simulate(vehicle, section, defects, 30 / 3.6, foundation=found) for _ in range(3)]
        n_section, size_section = describe(runs[0])
        loop_section = min(d.attrs["time_loop_seconds"] for d in runs)
        rows.append({"stage": f"time loop, {name} ({runs[0].attrs['track_type']})",
                     "size": size_section, "wall_s": loop_section,
                     "throughput": n_section / loop_section, "unit": "time steps/s",
                     "peak_mb": None})
    return [
        {"stage": "vehicle/track time loop (compiled)", "size": size, "wall_s": loop,
         "throughput": n_step / loop, "unit": "time steps/s", "peak_mb": None},
        {"stage": "simulate, whole passage (setup + loop + Dataset)", "size": size,
         "wall_s": wall, "throughput": n_step / wall, "unit": "time steps/s", "peak_mb": peak},
        {"stage": f"time loop, passage from {LONG_RUN_IN:g} m before the step",
         "size": size_long, "wall_s": loop_long, "throughput": n_long / loop_long,
         "unit": "time steps/s", "peak_mb": None},
        *rows,
    ]
