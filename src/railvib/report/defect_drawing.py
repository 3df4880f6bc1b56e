"""Drawing of a defect (:mod:`railvib.contact`): the rail profile and the wheel-centre
trajectory near it."""

from __future__ import annotations

import numpy as np


def draw_defect(defect, ax=None, *, wheel_radius: float = 0.34):
    """Plot the rail-head height and the wheel-centre trajectory [mm] against y [m]."""
    import matplotlib.pyplot as plt

    from railvib.contact.trajectory import irregularities

    if ax is None:
        _, ax = plt.subplots(figsize=(6, 2.5))
    extent = defect.extent() or (0.0, 0.0)
    lo, hi = extent
    margin = max(0.2, 0.25 * (hi - lo))
    y, r = irregularities([defect], y_start=lo - margin, y_end=hi + margin,
                          wheel_radius=[wheel_radius])
    if hasattr(defect, "rail_height"):
        ax.plot(y, 1e3 * np.maximum(defect.rail_height(y), -0.01), label="rail head")
    ax.plot(y, 1e3 * r[0], "--", label=f"wheel centre (R = {wheel_radius:g} m)")
    ax.set_xlabel("position along the track y [m]")
    ax.set_ylabel("height [mm]")
    ax.set_title(getattr(defect, "type", type(defect).__name__))
    ax.legend(fontsize="small")
    return ax
