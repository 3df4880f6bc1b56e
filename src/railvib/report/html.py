"""The self-contained HTML report of a results dataset (figures embedded as PNG data)."""

from __future__ import annotations

import base64
import html
import json
from pathlib import Path

import xarray as xr

from railvib.io import scenario_of, write_bytes_atomic, write_text_atomic
from railvib.report import paper_figures
from railvib.report.defect_figure import defect_figure
from railvib.report.figures import figure_of, plottable, png_bytes

CAPTIONS = {
    "time_histories": "vertical ground velocity at each receiver, with PPV and MTVV "
                      "(as Fig. 6 of the method paper)",
    "defects": "the defects: rail-head profile and the wheel-centre trajectory over it",
    "band_spectra": "one-third-octave band spectra of the vertical velocity "
                    "(as Fig. 7 of the method paper)",
}

STYLE = """
body { font-family: system-ui, sans-serif; max-width: 60rem; margin: 2rem auto; color: #222; }
table { border-collapse: collapse; margin: 1rem 0; } td, th { border: 1px solid #ccc;
padding: 0.2rem 0.6rem; text-align: left; } pre { background: #f6f6f6; padding: 1rem;
overflow-x: auto; } figure { margin: 1.5rem 0; } img { max-width: 100%; }
ul.warnings { background: #fff6e0; border-left: 4px solid #e0a000; padding: 0.6rem 2rem; }
"""


def build_report(dataset: xr.Dataset, directory: str | Path, *, figures: bool = True) -> Path:
    """Write the figures (PNG) and ``report.html`` of `dataset` into `directory`.

    Returns the path of the report. Every file is written atomically.
    """
    directory = Path(directory)
    scenario = scenario_of(dataset)
    title = scenario.get("title", "railvib results")
    parts = [f"<h1>{html.escape(title)}</h1>",
             f"<p>railvib {html.escape(dataset.attrs.get('railvib_version', '?'))}; "
             f"conventions: {html.escape(dataset.attrs.get('railvib_conventions', ''))}</p>"]
    if scenario.get("description"):
        parts.append(f"<p>{html.escape(scenario['description'])}</p>")
    parts.append(_rails(dataset))
    parts.append(_warnings(dataset))
    parts.append(_indicator_table(dataset))
    parts.append("<h2>Variables</h2>" + _variable_table(dataset))
    if figures:
        parts.append("<h2>Figures</h2>")
        names = plottable(dataset)
        if "contact_force" in names and "dynamic_force" in names:
            names.remove("dynamic_force")       # the same curves less the static wheel load
        named = []
        if paper_figures.has_indicators(dataset):
            names = [name for name in names if name not in paper_figures.SHOWN]
            named = [("time_histories", lambda: paper_figures.time_histories(dataset)),
                     ("band_spectra", lambda: paper_figures.band_spectra(dataset))]
        named += [(name, lambda n=name: figure_of(dataset[n])) for name in names]
        named.append(("defects", lambda: defect_figure(dataset)))
        for name, draw in named:
            figure = draw()
            if figure is None:
                continue
            data = png_bytes(figure)
            write_bytes_atomic(directory / "figures" / f"{name}.png", data)
            encoded = base64.b64encode(data).decode()
            caption = html.escape(dataset[name].attrs.get("long_name", name)
                                  if name in dataset else CAPTIONS.get(name, name))
            parts.append(f'<figure><img alt="{html.escape(name)}" src="data:image/png;base64,'
                         f'{encoded}"><figcaption>{caption}</figcaption></figure>')
    parts.append("<h2>Scenario</h2><pre>"
                 + html.escape(json.dumps(scenario, indent=2, sort_keys=True)) + "</pre>")
    page = ("<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            f"<title>{html.escape(title)}</title><style>{STYLE}</style></head><body>"
            + "\n".join(parts) + "</body></html>\n")
    return write_text_atomic(directory / "report.html", page)


STANDARDS = {
    "ppv": "peak of each component; the quantity of DIN 4150-3 and of most building-damage "
           "guidelines",
    "ppv_vector": "peak of the vector sum of the three components",
    "mtvv": "ISO 2631-1:1997 §6.3.2: largest 1 s running RMS (linear integration), here of the "
            "unweighted velocity, as the method paper reports it",
    "mtvv_wm": "ISO 2631-1 running RMS (1 s, linear) of the acceleration weighted by Wm "
               "(ISO 2631-2:2003), buildings",
    "vdb": "FTA Transit Noise and Vibration Impact Assessment Manual (2018): largest 1 s "
           "running RMS velocity level, dB re 1 µin/s",
    "kb_fmax": "DIN 4150-2:1999: largest KB_F (KB weighting, 0.125 s exponential running RMS)",
    "din4150_3_dominant_frequency": "DIN 4150-3:2016: frequency of the largest spectral "
                                    "amplitude, which selects the guideline value",
    "din4150_3_limit": "DIN 4150-3:2016 Table 1, short-term vibration at the foundation, "
                       "category 2 (dwellings)",
    "din4150_3_ratio": "PPV over the DIN 4150-3 guideline value (above 1: exceeded)",
    "din4150_3_passed": "1 when the PPV is within the DIN 4150-3 guideline value",
}
"""The standard behind each indicator of the summary, as the report's legend states it."""


RAILS_TEXT = {
    "one": "Every defect is on one rail, the one at x = +gauge/2: receivers at x > 0 are on the "
           "defect rail's side (column side), and the wheel forces drive the mobility of a unit "
           "force on that rail (mobility_one_rail).",
    "mixed": "Some defects are on one rail (x = +gauge/2), the others on both: receivers at "
             "x > 0 are on the defect rail's side (column side); the forces both rails share "
             "drive the mobility of a unit force on each rail (mobility), what the one-rail "
             "defects add drives that of a unit force on the rail at x = +gauge/2 "
             "(mobility_one_rail).",
}
"""The report's sentence on the rails the defects are on (none when every one is on both)."""


def _rails(dataset: xr.Dataset) -> str:
    text = RAILS_TEXT.get(str(dataset.attrs.get("rails", "both")))
    return f"<p class='rails'>{html.escape(text)}</p>" if text else ""


def _warnings(dataset: xr.Dataset) -> str:
    warnings = json.loads(dataset.attrs.get("warnings", "[]") or "[]")
    if not warnings:
        return ""
    items = "".join(f"<li>{html.escape(w)}</li>" for w in warnings)
    return f"<h2>Warnings</h2><ul class='warnings'>{items}</ul>"


def _standards_table(dataset: xr.Dataset) -> str:
    rows = [f"<tr><td>{html.escape(name)}</td>"
            f"<td>{html.escape(str(dataset[name].attrs.get('long_name', '')))}</td>"
            f"<td>{html.escape(str(dataset[name].attrs.get('units', '')))}</td>"
            f"<td>{html.escape(text)}</td></tr>"
            for name, text in STANDARDS.items() if name in dataset]
    if not rows:
        return ""
    return ("<table><tr><th>indicator</th><th>meaning</th><th>units</th><th>standard</th></tr>"
            + "".join(rows) + "</table>")


def _indicator_table(dataset: xr.Dataset) -> str:
    from railvib.io import summary_rows

    rows = summary_rows(dataset)
    if not rows:
        return ""
    header = "".join(f"<th>{html.escape(k)}</th>" for k in rows[0])
    body = "".join("<tr>" + "".join(
        f"<td>{v:.4g}</td>" if isinstance(v, float) else f"<td>{html.escape(str(v))}</td>"
        for v in row.values()) + "</tr>" for row in rows)
    return (f"<h2>Indicators</h2><table><tr>{header}</tr>{body}</table>"
            + _symmetry_note(dataset) + _standards_table(dataset))


def _symmetry_note(dataset: xr.Dataset) -> str:
    from railvib.io.summary import FLAG, ZERO_BY_SYMMETRY

    if FLAG not in dataset or not dataset[FLAG].values.any():
        return ""
    return (f"<p>{ZERO_BY_SYMMETRY}: the component vanishes exactly on a plane of symmetry of "
            "the track and the load (along the track on the plane of the fixed source, "
            "transverse on the track axis under both rails); it is written as 0 in results.nc, "
            "its levels in dB as NaN (variable zero_by_symmetry).</p>")


def _variable_table(dataset: xr.Dataset) -> str:
    rows = ["<tr><th>variable</th><th>meaning</th><th>units</th><th>dimensions</th></tr>"]
    for name, variable in dataset.data_vars.items():
        dims = ", ".join(f"{d} ({variable.sizes[d]})" for d in variable.dims)
        rows.append(f"<tr><td>{html.escape(str(name))}</td>"
                    f"<td>{html.escape(str(variable.attrs.get('long_name', '')))}</td>"
                    f"<td>{html.escape(str(variable.attrs.get('units', '')))}</td>"
                    f"<td>{html.escape(dims)}</td></tr>")
    return "<table>" + "".join(rows) + "</table>"
