"""The combined result of a sweep, from results files written by hand (no dask, no physics):
every case's warnings kept, components zero by symmetry read so, cases of an earlier railvib
without the newer variables still combine."""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from railvib.io import read_summary_csv, write_results
from railvib.io.atomic import write_text_atomic
from railvib.sweep import expand, make_spec
from railvib.sweep.combine import combine_cases, summary_rows, write_combined
from railvib.sweep.execution import INDEX_NAME, INDEX_VERSION, case_directory

WARNINGS = [["wheel 1 lost contact with the rail 1 time (1.9 ms in all)",
             "wheel 2 lost contact with the rail 2 times (3.1 ms in all)"], []]


def _case_results(ppv: float, *, flagged: bool) -> xr.Dataset:
    values = np.full((2, 3), ppv)
    values[:, 1] = 0.0                                       # y: zero by symmetry
    dataset = xr.Dataset(
        {"ppv": (("receiver", "component"), values, {"units": "m/s", "long_name": "PPV"})},
        coords={"receiver": ("receiver", ["2 m", "8 m"], {"units": "", "long_name": "receiver"}),
                "component": ("component", ["x", "y", "z"],
                              {"units": "", "long_name": "component"})})
    if flagged:
        dataset["zero_by_symmetry"] = (("receiver", "component"),
                                       np.array([[0, 1, 0]] * 2, dtype=np.int8),
                                       {"units": "1", "long_name": "zero by symmetry (1 = yes)"})
    return dataset


def _sweep(tmp_path, *, flags):
    cases = expand(make_spec(None, {"analysis.speed": [5.0, 10.0]}))
    for case, warnings, flagged in zip(cases, WARNINGS, flags, strict=True):
        dataset = _case_results(1e-3 * case.scenario.analysis.speed, flagged=flagged)
        dataset.attrs["warnings"] = json.dumps(warnings)
        write_results(dataset, case_directory(tmp_path, case.case_id) / "results.nc")
    index = {"version": INDEX_VERSION, "sites": {},
             "cases": {c.case_id: {"status": "done"} for c in cases}}
    write_text_atomic(tmp_path / INDEX_NAME, json.dumps(index))
    return cases


def test_every_cases_warnings_are_kept_in_combined_nc_and_warnings_csv(tmp_path):
    cases = _sweep(tmp_path, flags=(True, True))
    combined = combine_cases(cases, tmp_path)
    assert [json.loads(str(text)) for text in combined["warnings"].values] == WARNINGS
    assert combined["warning_count"].values.tolist() == [2, 0]
    write_combined(combined, tmp_path, figures=False)
    rows = read_summary_csv(tmp_path / "warnings.csv")
    assert [(r["case"], r["analysis.speed [m/s]"], r["warning"]) for r in rows] == [
        ("case-0000", "5", WARNINGS[0][0]), ("case-0000", "5", WARNINGS[0][1])]
    # the summary reads "zero by symmetry" for the flagged component, numbers elsewhere
    summary = read_summary_csv(tmp_path / "summary.csv")
    assert {r["ppv [m/s]"] for r in summary if r["component"] == "y"} == {"zero by symmetry"}
    assert {r["ppv [m/s]"] for r in summary if r["component"] == "z"} == {"0.005", "0.01"}
    assert not any(key.startswith("zero_by_symmetry") for key in summary[0])


def test_a_case_of_an_earlier_railvib_without_the_flag_still_combines(tmp_path):
    cases = _sweep(tmp_path, flags=(True, False))
    combined = combine_cases(cases, tmp_path)
    assert "zero_by_symmetry" not in combined and combined.sizes["case"] == 2
    assert all(isinstance(row["ppv [m/s]"], float) for row in summary_rows(combined))
