"""Side view of a vehicle layout (:mod:`railvib.vehicle`, matplotlib): bodies as boxes, wheels,
suspension elements."""

from __future__ import annotations

import numpy as np

from railvib.vehicle.expressions import evaluate
from railvib.vehicle.layout import GROUND
from railvib.vehicle.positions import numeric_frames


def draw_side_view(vehicle, *, ax=None, q=None):
    """Draw `vehicle` at coordinates `q` (default: static equilibrium) on `ax` and return it.

    The horizontal axis is y [m] (direction of travel to the right), the vertical axis the
    height above the rail [m] (-z, since z points down).
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(10, 3))
    q = vehicle.static_equilibrium()[0] if q is None else np.asarray(q, dtype=float)
    layout, values = vehicle.layout, vehicle.parameter_values
    frames = numeric_frames(layout, values, q)

    def world(body, local):
        frame = np.eye(4) if body == GROUND else frames[body]
        y, z = (evaluate(c, values, field=body) for c in local)
        r = frame @ np.array([0.0, y, z, 1.0])
        return r[1], -r[2]

    for body in layout.bodies:
        length, height = (evaluate(c, values, field=body.name) for c in body.outline)
        if length > 0 and height > 0:
            corners = [(-length / 2, -height / 2), (length / 2, -height / 2),
                       (length / 2, height / 2), (-length / 2, height / 2), (-length / 2, -height / 2)]
            ys, zs = zip(*(world(body.name, c) for c in corners), strict=True)
            ax.plot(ys, zs, color="0.3", lw=1.2)
            ax.annotate(body.name, world(body.name, (0.0, 0.0)), fontsize=7, ha="center")
    for element in layout.force_elements:
        (ya, za), (yb, zb) = world(element.body_a, element.point_a), \
            world(element.body_b, element.point_b)
        ax.plot([ya, yb], [za, zb], color="tab:blue", lw=1.0, marker=".")
    for wheel, radius in zip(layout.wheels, vehicle.wheel_radius, strict=True):
        centre = world(wheel.body, wheel.point)
        ax.add_patch(plt.Circle(centre, radius, fill=False, color="k", lw=1.0))
    rail = -float(np.mean(vehicle.contact_reference)) if layout.wheels else 0.0
    ax.axhline(rail, color="k", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("y along the track [m]")
    ax.set_ylabel("height [m]")
    ax.set_title(f"{layout.name}: {layout.description}", fontsize=8)
    return ax
