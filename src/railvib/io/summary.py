"""The CSV summary of a run, for spreadsheets: one row per receiver and indicator."""

from __future__ import annotations

import csv
import io
from collections.abc import Iterable, Mapping
from pathlib import Path

from railvib.io.atomic import write_text_atomic


def write_summary_csv(rows: Iterable[Mapping[str, object]], path: str | Path) -> Path:
    """Write `rows` (dicts with the same keys; units belong in the key names, e.g.
    ``"ppv [mm/s]"``) to a CSV file atomically. Floats are written with 6 significant digits."""
    rows = list(rows)
    if not rows:
        raise ValueError("write_summary_csv: no rows to write")
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})
    return write_text_atomic(path, buffer.getvalue())


def summary_rows(dataset) -> list[dict[str, object]]:
    """One row per receiver (and component) with every scalar indicator of the dataset: the
    variables whose dimensions are ``(receiver,)`` or ``(receiver, component)``. A run with a
    defect on one rail labels each receiver's side of the track (coordinate
    ``receiver_side``, column ``side``)."""
    names = [n for n, v in dataset.data_vars.items()
             if v.dims in (("receiver",), ("receiver", "component"))]
    if not names or "receiver" not in dataset.dims:
        return []
    components = dataset["component"].values if "component" in dataset.coords else [None]
    rows = []
    for i, receiver in enumerate(dataset["receiver"].values):
        for j, component in enumerate(components):
            row: dict[str, object] = {"receiver": str(receiver)}
            if "receiver_side" in dataset.coords:
                row["side"] = str(dataset["receiver_side"].values[i])
            if component is not None:
                row["component"] = str(component)
            for name in names:
                variable = dataset[name]
                value = variable.values[i] if variable.dims == ("receiver",) else variable.values[i, j]
                row[f"{name} [{variable.attrs['units']}]"] = float(value)
            rows.append(row)
    return rows


def read_summary_csv(path: str | Path) -> list[dict[str, str]]:
    """The rows of a summary CSV as dicts of strings."""
    with open(path, newline="", encoding="utf-8") as stream:
        return list(csv.DictReader(stream))
