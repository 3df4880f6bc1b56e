"""Sweep files and case expansion: dotted paths, product and zip, validation before running."""

from __future__ import annotations

import pytest

from railvib.errors import InputError
from railvib.sweep import expand, make_spec, read_sweep_file
from railvib.sweep.spec import set_path, unit_of_path


def test_sweep_product_is_full_factorial_last_axis_fastest():
    spec = make_spec(None, {"analysis.speed": [5.0, 10.0], "defect.height": [0.001, 0.002, 0.003]})
    cases = expand(spec)
    assert [c.case_id for c in cases] == [f"case-{i:04d}" for i in range(6)]
    assert [(c.parameters["analysis.speed"], c.parameters["defect.height"]) for c in cases] == [
        (5.0, 0.001), (5.0, 0.002), (5.0, 0.003), (10.0, 0.001), (10.0, 0.002), (10.0, 0.003)]
    # the values reach the validated scenario, not just the labels
    assert [c.scenario.analysis.speed for c in cases] == [5.0] * 3 + [10.0] * 3
    assert [c.scenario.defect[0].height for c in cases] == [0.001, 0.002, 0.003] * 2


def test_sweep_zip_pairs_values_and_needs_equal_lengths():
    cases = expand(make_spec(None, {"analysis.speed": [5.0, 10.0], "vehicle": ["t2000", "metro"]},
                             mode="zip"))
    assert [(c.scenario.analysis.speed, c.scenario.vehicle.preset) for c in cases] == [
        (5.0, "t2000"), (10.0, "metro")]
    with pytest.raises(InputError, match="equal length"):
        make_spec(None, {"analysis.speed": [5.0, 10.0], "vehicle": ["t2000"]}, mode="zip")


def test_sweep_invalid_case_fails_before_running_naming_field_and_case():
    spec = make_spec(None, {"analysis.speed": [5.0, -1.0]})
    with pytest.raises(InputError) as caught:
        expand(spec)
    assert caught.value.field == "analysis.speed"
    assert "case-0001" in str(caught.value) and "\n" not in str(caught.value)
    with pytest.raises(InputError, match="analysis"):
        expand(make_spec(None, {"analysis.sped": [5.0]}))   # a typo is an unknown field


def test_sweep_set_path_overrides_a_preset_section_and_indexes_lists():
    data = {"track": "ballasted_tram_54e1", "defect": [{"type": "step_up", "height": 0.002}],
            "receivers": [{"x": 3.0}, {"x": 5.0}]}
    set_path(data, "track.pad_stiffness", 2e8)
    set_path(data, "defect.height", 0.004)
    set_path(data, "receivers[1].x", 7.0)
    assert data["track"] == {"preset": "ballasted_tram_54e1", "pad_stiffness": 2e8}
    assert data["defect"][0]["height"] == 0.004
    assert data["receivers"] == [{"x": 3.0}, {"x": 7.0}]
    with pytest.raises(InputError, match=r"receivers\[5\]"):
        set_path(data, "receivers[5].x", 1.0)
    with pytest.raises(InputError, match="dotted path"):
        set_path(data, "analysis..speed", 1.0)


def test_sweep_units_of_axes_come_from_the_schema():
    case = expand(make_spec(None, {"analysis.speed": [5.0]}))[0]
    assert unit_of_path(case.scenario, "analysis.speed") == "m/s"
    assert unit_of_path(case.scenario, "defect.height") == "m"
    assert unit_of_path(case.scenario, "vehicle") == ""


def test_sweep_file_reads_base_relative_to_itself(tmp_path):
    (tmp_path / "site").mkdir()
    (tmp_path / "site" / "base.toml").write_text(
        'vehicle = "metro"\ntrack = "ballasted_tram_54e1"\nsoil = "brussels"\n'
        '[defect]\ntype = "step_up"\nheight = 0.002\n[[receivers]]\nx = 5.0\n'
        '[analysis]\nspeed = 10.0\n')
    (tmp_path / "sweep.toml").write_text(
        'base = "site/base.toml"\nmode = "zip"\n[axes]\n"analysis.speed" = [4.0, 6.0]\n')
    spec = read_sweep_file(tmp_path / "sweep.toml")
    cases = expand(spec)
    assert spec.base_directory == tmp_path / "site"
    assert [(c.scenario.vehicle.preset, c.scenario.analysis.speed) for c in cases] == [
        ("metro", 4.0), ("metro", 6.0)]
    (tmp_path / "bad.toml").write_text('[axis]\n"analysis.speed" = [4.0]\n')
    with pytest.raises(InputError, match="not a sweep file key"):
        read_sweep_file(tmp_path / "bad.toml")
    (tmp_path / "empty.toml").write_text('[axes]\n"analysis.speed" = []\n')
    with pytest.raises(InputError, match="non-empty list"):
        read_sweep_file(tmp_path / "empty.toml")


def test_sweep_command_rejects_an_invalid_case_before_writing_anything(tmp_path):
    from railvib.sweep.command import sweep_command

    (tmp_path / "sweep.toml").write_text('[axes]\n"defect.height" = [0.001, -0.002]\n')
    lines = []
    with pytest.raises(InputError) as caught:
        sweep_command(tmp_path / "sweep.toml", tmp_path / "out", echo=lines.append)
    assert caught.value.field.startswith("defect") and "case-0001" in str(caught.value)
    assert lines == [] and not (tmp_path / "out").exists()
    with pytest.raises(InputError, match="workers"):
        from railvib.sweep.execution import run_cases

        run_cases([], tmp_path / "out2", scheduler="tcp://127.0.0.1:1", workers=2)


def test_sweep_over_the_rails_of_the_defect_gives_a_site_per_load_case():
    """The mobilities depend on the load case: a case with the defect on one rail is another
    site than the same case on both rails, whose key is that of a case that does not say (the
    key of every site of an existing sweep is unchanged)."""
    from railvib.sweep.execution import site_key

    plain, both, one = expand(make_spec(None, {"defect.rails": [None, "both", "one"]}))
    (scenario_wide,) = expand(make_spec(None, {"analysis.rails": ["one"]}))
    assert [c.scenario.defect[0].rails for c in (plain, both, one)] == [None, "both", "one"]
    assert site_key(plain) == site_key(both) != site_key(one)
    assert site_key(scenario_wide) == site_key(one)
