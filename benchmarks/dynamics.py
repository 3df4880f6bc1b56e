"""Vehicle/track benchmark: the t2000 preset over a 2 mm step up at 30 km/h, the whole passage
(every wheel over the step), on the default track; time steps per second of the compiled loop
and of the whole call, degrees of freedom and Newton iterations per step. A last row runs the
same passage from 20 m before the step, whose longer track has about 1,200 degrees of freedom
(the size of the issue's target, 50,000 steps/s)."""

from __future__ import annotations

from _timing import measure

LONG_RUN_IN = 20.0
"""Distance [m] before the step where the long-track row starts (about 1,200 track dofs)."""


def run() -> list[dict]:
    from railvib.contact import StepUp
    from railvib.dynamics import simulate
    from railvib.validation.checks.references_dynamics import preset_passage_track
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
    return [
        {"stage": "vehicle/track time loop (compiled)", "size": size, "wall_s": loop,
         "throughput": n_step / loop, "unit": "time steps/s", "peak_mb": None},
        {"stage": "simulate, whole passage (setup + loop + Dataset)", "size": size,
         "wall_s": wall, "throughput": n_step / wall, "unit": "time steps/s", "peak_mb": peak},
        {"stage": f"time loop, passage from {LONG_RUN_IN:g} m before the step",
         "size": size_long, "wall_s": loop_long, "throughput": n_long / loop_long,
         "unit": "time steps/s", "peak_mb": None},
    ]
