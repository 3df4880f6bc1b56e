"""The combined result of a sweep: one Dataset with a ``case`` dimension, a CSV, figures.

- ``combined.nc``: the per-receiver indicators of every completed case (the variables over
  ``receiver``, ``component`` and ``band`` only; time histories, forces and mobilities stay in the
  cases' own results.nc), stacked along ``case``. Each axis of the sweep is a coordinate over
  ``case`` named by its dotted path (``analysis.speed``) with the field's ``units``; a value that
  is not a number (a preset name, a table) is stored as its JSON text.
  Each case's warnings (its results.nc ``warnings``: contact losses, a poor foundation fit,
  ...) are kept as ``warnings`` (case), the JSON list of that case, and ``warning_count`` (case).
- ``summary.csv``: one row per case, receiver and component with the parameters and indicators
  (a component zero by symmetry reads "zero by symmetry").
- ``warnings.csv``: one row per warning of every case, with the case's parameters.
- ``figures/``: PPV and MTVV (vertical component) against each axis, one line per receiver (and
  per combination of the other axes); the one-third-octave spectra of all cases overlaid, one
  panel per receiver.

Failed and missing cases are left out; their status is in index.json.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from railvib.sweep.execution import case_directory, read_index
from railvib.sweep.spec import Case, unit_of_path

INDICATOR_DIMENSIONS = {"receiver", "component", "band"}
COMBINED_NAME = "combined.nc"
SUMMARY_NAME = "summary.csv"
WARNINGS_NAME = "warnings.csv"
LINE_STYLES = ("-", "--", ":", "-.")
"""Line styles of the combinations of the other axes in the indicator figures (then repeated)."""


def combine_cases(cases: list[Case], output: str | Path) -> xr.Dataset | None:
    """The indicators of the completed `cases` in `output` along a ``case`` dimension (None
    when no case is complete)."""
    from railvib.io import read_results

    index = read_index(output) or {"cases": {}}
    done = [c for c in cases if index["cases"].get(c.case_id, {}).get("status") == "done"]
    if not done:
        return None
    parts, warnings = [], []
    for case in done:
        dataset = read_results(case_directory(output, case.case_id) / "results.nc")
        keep = [n for n, v in dataset.data_vars.items()
                if v.dims and set(v.dims) <= INDICATOR_DIMENSIONS]
        parts.append(dataset[keep].drop_attrs(deep=False))
        warnings.append(json.loads(dataset.attrs.get("warnings", "[]") or "[]"))
    # a case done by an earlier railvib may lack a newer variable (zero_by_symmetry): keep
    # what every case has
    common = set.intersection(*(set(part.data_vars) for part in parts))
    parts = [part[[n for n in part.data_vars if n in common]] for part in parts]
    combined = xr.concat(parts, dim="case", data_vars="all", coords="minimal",
                         compat="override", join="outer", combine_attrs="drop_conflicts")
    combined = combined.assign_coords(
        case=("case", [c.case_id for c in done], {"units": "", "long_name": "sweep case"}))
    combined["warnings"] = ("case", np.array([json.dumps(w) for w in warnings], dtype=str),
                            {"units": "", "long_name": "warnings of the case's run (JSON list)"})
    combined["warning_count"] = ("case", np.array([len(w) for w in warnings], dtype=np.int64),
                                 {"units": "1", "long_name": "number of warnings of the case"})
    for name in cases[0].parameters:
        values = [_coordinate_value(c.parameters[name]) for c in done]
        unit = unit_of_path(done[0].scenario, name) if _numeric(values) else ""
        combined = combined.assign_coords(
            {name: ("case", np.asarray(values),
                    {"units": unit, "long_name": f"sweep parameter {name}"})})
    combined.attrs = {"sweep_parameters": json.dumps(list(cases[0].parameters))}
    return combined


def write_combined(combined: xr.Dataset, output: str | Path, *, figures: bool = True) -> list[Path]:
    """Write combined.nc, summary.csv and (if `figures`) the figures into `output`; returns the
    paths written."""
    from railvib.io import write_results, write_summary_csv

    output = Path(output)
    paths = [write_results(combined, output / COMBINED_NAME)]
    paths.append(write_summary_csv(summary_rows(combined), output / SUMMARY_NAME))
    rows = warning_rows(combined)
    if rows:
        paths.append(write_summary_csv(rows, output / WARNINGS_NAME))
    else:
        (output / WARNINGS_NAME).unlink(missing_ok=True)    # none left from an earlier run
    if figures:
        paths += write_figures(combined, output / "figures")
    return paths


def parameter_names(combined: xr.Dataset) -> list[str]:
    """The sweep axes stored in `combined`."""
    return json.loads(combined.attrs.get("sweep_parameters", "[]"))


def case_warnings(combined: xr.Dataset) -> dict[str, list[str]]:
    """The warnings of each case of `combined` (cases without any included, as [])."""
    if "warnings" not in combined:
        return {str(case): [] for case in combined["case"].values}
    return {str(case): json.loads(str(text))
            for case, text in zip(combined["case"].values, combined["warnings"].values,
                                  strict=True)}


def warning_rows(combined: xr.Dataset) -> list[dict[str, Any]]:
    """One row per warning of every case: case, parameters, warning."""
    rows = []
    for i, (case, warnings) in enumerate(case_warnings(combined).items()):
        for warning in warnings:
            row: dict[str, Any] = {"case": case}
            row.update(_parameter_cells(combined, i))
            row["warning"] = warning
            rows.append(row)
    return rows


def _parameter_cells(combined: xr.Dataset, i: int) -> dict[str, Any]:
    cells: dict[str, Any] = {}
    for p in parameter_names(combined):
        unit = combined[p].attrs.get("units", "")
        value = combined[p].values[i]
        cells[f"{p} [{unit}]" if unit else p] = value.item() if hasattr(value, "item") else value
    return cells


def summary_rows(combined: xr.Dataset) -> list[dict[str, Any]]:
    """One row per case, receiver and component: parameters, then every scalar indicator (a
    component zero by symmetry reads "zero by symmetry")."""
    from railvib.io.summary import FLAG, ZERO_BY_SYMMETRY

    names = [n for n, v in combined.data_vars.items()
             if v.dims in (("case", "receiver"), ("case", "receiver", "component"))
             and n != FLAG]
    zero = combined[FLAG].values.astype(bool) if FLAG in combined else None
    rows = []
    for i, case in enumerate(combined["case"].values):
        for j, receiver in enumerate(combined["receiver"].values):
            for k, component in enumerate(combined["component"].values):
                row: dict[str, Any] = {"case": str(case)}
                row.update(_parameter_cells(combined, i))
                row.update(receiver=str(receiver), component=str(component))
                for name in names:
                    variable = combined[name]
                    key = f"{name} [{variable.attrs.get('units', '')}]"
                    if variable.ndim == 2:
                        row[key] = float(variable.values[i, j])
                    elif zero is not None and zero[i, j, k]:
                        row[key] = ZERO_BY_SYMMETRY
                    else:
                        row[key] = float(variable.values[i, j, k])
                rows.append(row)
    return rows


def write_figures(combined: xr.Dataset, folder: str | Path) -> list[Path]:
    """PPV and MTVV against each parameter, and the overlaid band spectra, as PNG files."""
    from railvib.io import write_bytes_atomic
    from railvib.report.figures import png_bytes

    folder = Path(folder)
    paths = []
    for parameter in parameter_names(combined):
        for indicator in ("ppv", "mtvv"):
            if indicator in combined:
                figure = indicator_figure(combined, indicator, parameter)
                name = f"{indicator}_vs_{parameter.replace('.', '_').replace('[', '').replace(']', '')}.png"
                paths.append(write_bytes_atomic(folder / name, png_bytes(figure)))
    if "band_level" in combined:
        paths.append(write_bytes_atomic(folder / "band_level.png",
                                        png_bytes(spectra_figure(combined))))
    return paths


def indicator_figure(combined: xr.Dataset, indicator: str, parameter: str, *,
                     component: str = "z"):
    """`indicator` (vertical component) against `parameter`: one colour per receiver, one line
    per combination of the other parameters."""
    plt = _pyplot()
    variable = combined[indicator]
    if "component" in variable.dims:
        variable = variable.sel(component=component)
    others = [p for p in parameter_names(combined) if p != parameter]
    groups: dict[tuple, list[int]] = {}
    for i in range(combined.sizes["case"]):
        groups.setdefault(tuple(str(combined[p].values[i]) for p in others), []).append(i)
    x_all = combined[parameter].values
    fig, ax = plt.subplots(figsize=(7.0, 4.5), layout="constrained")
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for j, receiver in enumerate(combined["receiver"].values):
        for g, members in enumerate(groups.values()):
            order = sorted(members, key=lambda i: x_all[i]) if _numeric(x_all) else members
            x = x_all[order] if _numeric(x_all) else [str(x_all[i]) for i in order]
            ax.plot(x, variable.values[order, j], marker="o", color=colours[j % len(colours)],
                    linestyle=LINE_STYLES[g % len(LINE_STYLES)],
                    label=str(receiver) if g == 0 else None)
    unit = combined[parameter].attrs.get("units", "")
    ax.set_xlabel(f"{parameter} [{unit}]" if unit else parameter)
    ax.set_ylabel(f"{variable.attrs.get('long_name', indicator)}, {component} "
                  f"[{variable.attrs.get('units', '')}]")
    ax.set_yscale("log")
    if others:
        keys = list(groups)[:len(LINE_STYLES)]
        ax.set_title("\n".join(f"{LINE_STYLES[g]!r}: " + ", ".join(
            f"{p} = {v}" for p, v in zip(others, key, strict=True)) for g, key in enumerate(keys))
            + ("\n..." if len(groups) > len(keys) else ""), fontsize="x-small", loc="left")
    ax.legend(title="receiver", fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    return fig


def spectra_figure(combined: xr.Dataset, *, component: str = "z"):
    """The one-third-octave band levels of every case overlaid, one panel per receiver."""
    plt = _pyplot()
    level = combined["band_level"].sel(component=component)
    receivers = combined["receiver"].values
    fig, axes = plt.subplots(len(receivers), 1, figsize=(7.0, 1.5 + 2.0 * len(receivers)),
                             layout="constrained", sharex=True, squeeze=False)
    band = combined["band"].values
    for ax, (j, receiver) in zip(axes[:, 0], enumerate(receivers), strict=True):
        for i, case in enumerate(combined["case"].values):
            values = ", ".join(f"{p} = {combined[p].values[i]}" for p in parameter_names(combined))
            ax.semilogx(band, level.values[i, j], marker=".", label=f"{case}: {values}")
        ax.set_title(f"receiver {receiver}", fontsize="small")
        ax.set_ylabel(f"level, {component} [{level.attrs.get('units', '')}]")
        ax.grid(True, which="both", alpha=0.3)
    axes[-1, 0].set_xlabel(f"one-third-octave band [{combined['band'].attrs.get('units', 'Hz')}]")
    if combined.sizes["case"] <= 12:
        axes[0, 0].legend(fontsize="x-small")
    return fig


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _coordinate_value(value: Any) -> Any:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return value if isinstance(value, str) else json.dumps(value, sort_keys=True)
    return float(value)


def _numeric(values) -> bool:
    return all(isinstance(v, int | float | np.number) and not isinstance(v, bool) for v in values)
