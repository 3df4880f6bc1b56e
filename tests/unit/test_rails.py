"""Which rails the defects are on: the scenario's ``rails`` fields, the load cases a run needs
and the split of the wheel forces (railvib.pipeline.rails). The pipeline's use of them, end to
end, is in tests/regression/test_one_rail.py."""

from __future__ import annotations

import copy
import re
import tomllib
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import xarray as xr

from _shared import DEFAULT_DATA
from railvib.errors import InputError
from railvib.pipeline.rails import (
    force_loads,
    force_parts,
    loads_of,
    rails_case,
    receiver_sides,
    wavenumber_loads,
)
from railvib.scenario import scenario_from_dict
from railvib.scenario.defects import defect_rails
from railvib.scenario.template import scenario_template

README = Path(__file__).parents[2] / "README.md"


def scenario(defects, **analysis):
    data = copy.deepcopy(DEFAULT_DATA)
    data["defect"] = defects
    data["analysis"].update(analysis)
    return scenario_from_dict(data)


STEP = {"type": "step_up", "position": 0.0, "height": 0.002}
WELD = {"type": "dipped_weld", "position": 3.0, "depth": 0.001, "length": 0.3}


def test_a_defect_is_on_both_rails_unless_it_or_the_scenario_says_one():
    default = scenario([STEP])
    assert default.defect[0].rails is None and default.analysis.rails is None
    assert defect_rails(default.defect[0], default.analysis.rails) == "both"
    one = scenario([STEP, {**WELD, "rails": "both"}], rails="one")
    assert [defect_rails(d, one.analysis.rails) for d in one.defect] == ["one", "both"]
    flat = scenario([{"type": "wheel_flat", "wheel": 1, "length": 0.05, "rails": "one"}])
    assert flat.defect[0].rails == "one"
    # the geometry is the kernel's, without the rails
    assert flat.defect[0].to_model().type == "wheel_flat"


@pytest.mark.parametrize(("where", "field"), [("defect", "defect[0].rails"),
                                              ("analysis", "analysis.rails")])
def test_an_unknown_rail_is_refused_naming_field_value_and_choices(where, field):
    data = copy.deepcopy(DEFAULT_DATA)
    data["defect"] = [dict(STEP)]
    (data["defect"][0] if where == "defect" else data["analysis"])["rails"] = "left"
    with pytest.raises(InputError) as error:
        scenario_from_dict(data)
    assert str(error.value) == f"{field} = 'left': must be one of: 'both' or 'one'"


def models(*rails):
    return SimpleNamespace(defects=[object()] * len(rails), rails=list(rails))


def test_a_run_needs_the_load_cases_of_its_defects_only():
    assert rails_case(models("both", "both")) == "both"
    assert rails_case(models("one")) == "one"
    assert rails_case(models("both", "one")) == "mixed"
    assert rails_case(SimpleNamespace(defects=[object()], rails=[])) == "both"  # built by hand
    assert force_loads(models("both")) == ("both_rails",)
    assert force_loads(models("one", "one")) == ("one_rail",)
    assert force_loads(models("one", "both")) == ("both_rails", "one_rail")
    assert loads_of([]) == ("both_rails",)
    moving = SimpleNamespace(analysis=SimpleNamespace(contributions=["dynamic", "quasi_static"]))
    # the axle loads stay on both rails
    assert wavenumber_loads(moving, models("one")) == ("both_rails", "one_rail")
    moving.analysis.contributions = ["dynamic"]
    assert wavenumber_loads(moving, models("one")) == ("one_rail",)
    moving.analysis.contributions = ["quasi_static"]
    assert wavenumber_loads(moving, models("one")) == ("both_rails",)


def forces(rails, rail_a, rail_b=None):
    data = {"dynamic_force": (("wheel", "time"), rail_a)}
    if rail_b is not None:
        data["dynamic_force_other_rail"] = (("wheel", "time"), rail_b)
    return xr.Dataset(data, attrs={} if rails == "both" else {"rails": rails})


def test_each_wheel_force_splits_into_the_shared_part_and_what_the_one_rail_defects_add():
    """v = F_B M_s + (F_A - F_B) M_1 (railvib.pipeline.rails): the parts add up to rail A's
    force, the symmetric part is rail B's, and a case with one kind of defect keeps its force
    whole, on its own load case."""
    rng = np.random.default_rng(1)
    rail_a, rail_b = rng.normal(size=(2, 3, 50))
    parts = force_parts(forces("mixed", rail_a, rail_b))
    assert set(parts) == {"both_rails", "one_rail"}
    np.testing.assert_array_equal(parts["both_rails"], rail_b)
    np.testing.assert_allclose(parts["both_rails"] + parts["one_rail"], rail_a, rtol=0,
                               atol=1e-15)
    assert force_parts(forces("both", rail_a)).keys() == {"both_rails"}
    assert force_parts(forces("one", rail_a))["one_rail"] is rail_a
    # resampled arrays replace the dataset's
    assert force_parts(forces("one", rail_a), dynamic=rail_b)["one_rail"] is rail_b


def test_receiver_sides_follow_the_sign_of_x():
    assert receiver_sides([4.7, -4.7, 0.0]) == ["defect rail", "other rail", "centre line"]


def test_template_documents_the_rails_and_which_side_a_one_rail_defect_is_on():
    text = scenario_template()
    assert re.search(r'# which rails the defect is on: "both" \(the same profile on each rail\) '
                     r'or "one" \(on the rail at x = \+gauge/2 only\); receivers with x > 0 are '
                     r'on the side of a one-rail defect; absent: analysis\.rails\n# rails = ', text)
    assert "(x > 0: the side of the rail of a one-rail defect) [m]" in text


def test_the_readme_one_rail_example_is_a_valid_scenario():
    """The README's scenario with a defect on one rail (the TOML block that says rails =
    "one") validates and says what it shows."""
    blocks = re.findall(r"```toml\n(.*?)```", README.read_text(), flags=re.S)
    one_rail = [b for b in blocks if 'rails = "one"' in b]
    assert len(one_rail) == 1
    parsed = scenario_from_dict(tomllib.loads(one_rail[0]))
    assert [defect_rails(d, parsed.analysis.rails) for d in parsed.defect] == ["one"]
    assert sorted(r.x for r in parsed.receivers) == [-4.725, 4.725]


def test_railvib_validate_names_the_rail_of_a_one_rail_defect(tmp_path):
    import tomli_w
    from typer.testing import CliRunner

    from railvib.cli import app

    data = copy.deepcopy(DEFAULT_DATA)
    data["defect"] = [STEP, {**WELD, "rails": "one"}]
    path = tmp_path / "mixed.toml"
    path.write_text(tomli_w.dumps(data))
    result = CliRunner().invoke(app, ["validate", str(path)])
    assert result.exit_code == 0, result.stderr
    assert "step_up, dipped_weld (one rail, x = +gauge/2)" in result.stdout
