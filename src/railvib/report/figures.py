"""Figures of a results dataset, labelled from the variables' ``long_name`` and ``units``.

Each data variable that runs over ``time`` or ``frequency`` gets one figure: one line per
receiver (or per entry of its other dimensions, at most :data:`MAX_LINES`); complex variables are
drawn as magnitudes; a component that is zero everywhere (the along-track motion of receivers
on the x axis, by symmetry) is named in the title instead of drawn. The figures have fixed
margins (:mod:`railvib.report.layout`) and log axes of two decades or more no minor ticks, which
halves the cost of the report. The physics issues add the figures of the method paper (time
histories as its Fig. 6, one-third-octave spectra as its Fig. 7) beside these.
"""

from __future__ import annotations

import io
import itertools

import numpy as np
import xarray as xr

from railvib.report.layout import column_figure

MAX_LINES = 12
AXES = ("time", "force_time", "frequency", "band")
"""Dimensions a figure is drawn against, in this order of preference."""


def plottable(dataset: xr.Dataset) -> list[str]:
    """Names of the variables that get a figure."""
    return [str(n) for n, v in dataset.data_vars.items() if any(a in v.dims for a in AXES)]


def figure_of(variable: xr.DataArray):
    """A matplotlib figure of `variable` against its time or frequency axis."""
    axis = next(a for a in AXES if a in variable.dims)
    panels = [variable.isel(component=i) for i in range(variable.sizes["component"])] \
        if "component" in variable.dims else [variable]
    empty = [_blank(panel) for panel in panels]
    empty[0] = empty[0] and not all(empty)                # an empty variable: one empty panel
    blank = [str(p["component"].values) for p, e in zip(panels, empty, strict=True) if e]
    panels = [p for p, e in zip(panels, empty, strict=True) if not e]
    fig, axes = column_figure(len(panels), width=7.0, panel_height=1.6 if len(panels) > 1
                              else 2.6, gap=0.2)
    for ax, panel in zip(axes[:, 0], panels, strict=True):
        _draw(ax, panel, axis)
    title = variable.attrs.get("long_name", str(variable.name))
    if blank:
        title += f" ({', '.join(blank)}: zero everywhere, not drawn)"
    axes[0, 0].set_title(title, fontsize="medium")
    x = variable[axis]
    axes[-1, 0].set_xlabel(f"{x.attrs.get('long_name', axis)} [{x.attrs.get('units', '')}]")
    return fig


def _blank(panel: xr.DataArray) -> bool:
    """True when a panel would be empty: every value zero or not finite (a level of -inf dB)."""
    values = np.abs(panel.values)
    return not np.any(np.isfinite(values) & (values > 0))


def _draw(ax, variable: xr.DataArray, axis: str) -> None:
    others = [d for d in variable.dims if d != axis]
    magnitude = np.iscomplexobj(variable.values)
    x = variable[axis]
    combinations = itertools.product(*(range(variable.sizes[d]) for d in others))
    for n, index in enumerate(combinations):
        if n == MAX_LINES:
            break
        line = variable.isel(dict(zip(others, index, strict=True)))
        values = np.abs(line.values) if magnitude else line.values
        label = ", ".join(f"{_label(variable, d, i)}" for d, i in zip(others, index, strict=True))
        style = {"marker": "o", "markersize": 3} if axis == "band" else {}
        ax.plot(x.values, values, label=label or None, linewidth=1.0, **style)
    name = str(variable.name)
    if "component" in variable.coords and variable["component"].ndim == 0:
        name = f"{name} {variable['component'].values}"
    unit = variable.attrs.get("units", "")
    ax.set_ylabel(f"{'|' + name + '|' if magnitude else name} [{unit}]", fontsize="small")
    if axis == "band":
        ax.set_xscale("log")
    if axis == "frequency" and magnitude and np.any(np.abs(variable.values) > 0):
        ax.set_yscale("log")
    if others:
        ax.legend(fontsize="x-small", ncols=3, loc="upper right")
    _thin_log_ticks(ax)
    ax.grid(True, alpha=0.3)


def _thin_log_ticks(ax) -> None:
    """Drop the minor ticks of a log axis spanning two decades or more: they cost more to draw
    than the curves, and the decades carry the labels (a narrower axis keeps its labelled
    minor ticks)."""
    from matplotlib.ticker import NullLocator

    for axis, scale, limits in ((ax.xaxis, ax.get_xscale(), ax.get_xlim()),
                                (ax.yaxis, ax.get_yscale(), ax.get_ylim())):
        if scale == "log" and min(limits) > 0 and np.log10(max(limits) / min(limits)) >= 2:
            axis.set_minor_locator(NullLocator())


def png_bytes(fig, *, dpi: int = 110) -> bytes:
    """`fig` as PNG bytes at `dpi` (for an atomic write); the figure is closed."""
    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    plt.close(fig)
    return buffer.getvalue()


def _label(variable: xr.DataArray, dim: str, i: int) -> str:
    if dim not in variable.coords:
        return f"{dim} {i}"
    value = variable[dim].values[i]
    units = variable[dim].attrs.get("units", "")
    if isinstance(value, float | np.floating):
        return f"{dim} {value:g} {units}".strip()
    return str(value)
