"""The validation report: the page, the figures and results.json from synthetic results, an
exception inside a check as a failed entry, and the ``railvib validation`` command."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import railvib.validation.checks  # noqa: F401  (registers the checks)
from railvib import __version__
from railvib.cli import app
from railvib.validation import CHECKS, CheckResult, Comparison, Curve, Plot
from railvib.validation.report import build_report, run_validation, worst_ratio

runner = CliRunner()


def _result(key, *, computed, title):
    x = np.linspace(1.0, 10.0, 20)
    return CheckResult(
        key, key.split(".")[0], title, "y = x², a closed form",
        (Comparison("y at x = 3", 9.0, computed, abs(computed - 9.0) / 9.0, 1e-6, "m"),),
        (Plot("x [m]", "y [m²]", (Curve("closed form", x, x**2, role="reference"),
                                  Curve("railvib", x, x**2 * computed / 9.0))),),
        "a synthetic check", wall_s=0.25)


def test_report_of_a_passing_and_a_failing_check(tmp_path):
    good = _result("soil.synthetic_good", computed=9.0, title="A passing synthetic check")
    bad = _result("consistency.synthetic_bad", computed=9.9, title="A failing synthetic check")
    path = build_report([bad, good], tmp_path)
    assert path == tmp_path / "index.html"
    page = path.read_text(encoding="utf-8")
    for result in (good, bad):
        assert result.key in page and result.title in page
        figure = tmp_path / f"{result.key.replace('.', '-')}.png"
        assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f'src="{figure.name}"' in page                  # relative to the page
    assert __version__ in page and "1 of 2 checks passed" in page
    assert page.index("soil.synthetic_good") < page.index("consistency.synthetic_bad")
    assert 'class="check failed"' in page and "FAIL" in page
    data = json.loads((tmp_path / "results.json").read_text(encoding="utf-8"))
    assert data["railvib_version"] == __version__ and data["n_passed"] == 1
    by_key = {c["key"]: c for c in data["checks"]}
    assert by_key["soil.synthetic_good"]["passed"] is True
    failing = by_key["consistency.synthetic_bad"]
    assert failing["passed"] is False
    assert failing["comparisons"][0]["computed"] == 9.9
    assert failing["worst_error_over_tolerance"] == worst_ratio(bad) > 1
    assert not list(tmp_path.glob(".*.tmp"))                    # atomic writes left nothing


def test_an_exception_in_a_check_becomes_a_failed_entry(monkeypatch, tmp_path):
    def broken():
        raise ZeroDivisionError("the kernel divided by zero")

    monkeypatch.setitem(CHECKS, "soil.zz_broken", broken)
    seen = []
    results = run_validation(["soil.zz_broken"], on_result=seen.append)
    assert [r.key for r in results] == ["soil.zz_broken"] and seen == results
    assert not results[0].passed and np.isnan(worst_ratio(results[0]))
    assert "ZeroDivisionError: the kernel divided by zero" in results[0].note
    page = build_report(results, tmp_path).read_text(encoding="utf-8")
    assert "the kernel divided by zero" in page and "FAIL" in page


def test_command_runs_the_selected_checks_and_writes_the_report(tmp_path):
    result = runner.invoke(app, ["validation", "-o", str(tmp_path), "--only",
                                 "soil.rayleigh"])
    assert result.exit_code == 0, result.stdout + result.stderr
    assert "soil.rayleigh_speed: passed" in result.stdout
    assert "1 of 1 checks passed" in result.stdout
    assert "soil.rayleigh_speed" in (tmp_path / "index.html").read_text(encoding="utf-8")
    assert (tmp_path / "soil-rayleigh_speed.png").exists()
    keys = [c["key"] for c in json.loads((tmp_path / "results.json").read_text())["checks"]]
    assert keys == ["soil.rayleigh_speed"]


def test_command_exits_1_when_a_check_fails(monkeypatch, tmp_path):
    monkeypatch.setitem(CHECKS, "soil.zz_failing",
                        lambda: _result("soil.zz_failing", computed=10.0, title="failing"))
    result = runner.invoke(app, ["validation", "-o", str(tmp_path), "--only",
                                 "soil.zz_failing", "--quiet"])
    assert result.exit_code == 1
    assert result.stdout == ""                                  # --quiet prints nothing
    assert (tmp_path / "index.html").exists()


def test_command_rejects_an_unknown_check_in_one_line(tmp_path):
    result = runner.invoke(app, ["validation", "-o", str(tmp_path), "--only", "sol"])
    assert result.exit_code == 2
    assert result.stderr.startswith("error: --only = 'sol': must be the start of a check key")
    assert result.stderr.count("\n") == 1
    assert not (tmp_path / "index.html").exists()


def test_worst_ratio_of_margins_and_zero_tolerances():
    def result(*comparisons):
        return CheckResult("soil.x", "soil", "x", "", comparisons)

    margin = Comparison("rejection margin", 13.6, 36.3, -22.7, 0.0, "dB", "dB")
    exact = Comparison("count", 3.0, 3.0, 0.0, 0.0, "", "absolute")
    off = Comparison("count", 3.0, 4.0, 1.0, 0.0, "", "absolute")
    half = Comparison("value", 1.0, 1.05, 0.05, 0.1)
    assert worst_ratio(result(margin, exact)) == 0.0
    assert worst_ratio(result(margin, half)) == pytest.approx(0.5, rel=1e-12)
    assert worst_ratio(result(half, off)) == float("inf")
    assert np.isnan(worst_ratio(result()))


def test_command_help():
    result = runner.invoke(app, ["validation", "--help"])
    assert result.exit_code == 0 and "--only" in result.stdout and "--quiet" in result.stdout


def test_the_report_loads_in_a_browser_with_every_figure(tmp_path):
    """index.html in headless Chromium: no error, no failed request (the figures are files
    beside it, linked relatively), and every figure decodes."""
    from browser import open_page

    results = [_result("soil.synthetic_good", computed=9.0, title="A passing synthetic check"),
               _result("track_soil.synthetic", computed=9.0, title="Another synthetic check")]
    page = open_page(build_report(results, tmp_path))
    assert page.errors == []
    assert len(page.images) == 2
    for image in page.images:
        assert image["complete"] and image["width"] > 100 and image["height"] > 100, image
