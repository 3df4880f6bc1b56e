"""railvib mobility: the soil point mobilities of a site, as a table and as files."""

from __future__ import annotations

import numpy as np
from typer.testing import CliRunner

from railvib.cli import app
from railvib.io import read_results, read_summary_csv
from railvib.scenario import preset_values
from railvib.soil import point_mobility

runner = CliRunner()


def test_mobility_of_a_preset_soil_writes_csv_netcdf_and_plot(tmp_path, brussels_soil):
    result = runner.invoke(app, ["mobility", "--soil", "brussels", "--distance", "2,8",
                                 "--frequency", "5,20,50", "-o", str(tmp_path)])
    assert result.exit_code == 0, result.stderr
    assert "|Y| at 2 m [m/s/N]" in result.stdout
    dataset = read_results(tmp_path / "mobility.nc")
    expected = point_mobility(brussels_soil, [5.0, 20.0, 50.0], [2.0, 8.0])
    # the command must pass the numbers through untouched (same computation, same inputs)
    np.testing.assert_array_equal(dataset["mobility"].values, expected)
    rows = read_summary_csv(tmp_path / "mobility.csv")
    assert len(rows) == 6 and rows[0]["distance [m]"] == "2"
    assert (tmp_path / "mobility.png").stat().st_size > 5000


def test_mobility_of_a_soil_file(tmp_path):
    path = tmp_path / "site.toml"
    path.write_text("[[soil.layers]]\nshear_wave_velocity = 200.0\npoisson_ratio = 0.25\n"
                    "density = 1900.0\n")
    result = runner.invoke(app, ["mobility", "--soil", str(path), "--distance", "4",
                                 "--frequency", "10:40:4"])
    assert result.exit_code == 0, result.stderr


def test_mobility_bad_inputs_are_one_line(tmp_path):
    path = tmp_path / "site.toml"
    path.write_text("[[soil.layers]]\nshear_wave_velocity = 200.0\npoisson_ratio = 0.5\n"
                    "density = 1900.0\n")
    cases = {
        ("--soil", "clay"): "error: --soil = 'clay': must be one of the soil presets: ",
        ("--soil", str(path)): "error: soil.layers[0].poisson_ratio = 0.5: must be < 0.5",
        ("--soil", "brussels", "--frequency", "a:b"): "error: --frequency = 'a:b' [Hz]: must be",
        ("--soil", "brussels", "--frequency", "-5"): "error: frequency = -5 [Hz]: must be >= 0",
    }
    for args, expected in cases.items():
        result = runner.invoke(app, ["mobility", *args])
        assert result.exit_code == 2, args
        assert result.stderr.startswith(expected), result.stderr
        assert len(result.stderr.strip().splitlines()) == 1


def test_track_soil_mobility_and_receptance(tmp_path, brussels_soil):
    result = runner.invoke(app, ["mobility", "--soil", "brussels", "--track", "ballasted_tram_54e1",
                                 "--distance", "4", "--frequency", "10,40", "-o", str(tmp_path)])
    assert result.exit_code == 0, result.stderr
    assert "|receptance| [m/N]" in result.stdout
    from railvib.track_soil import BallastedTrack, transfer_mobility_dataset

    dataset = read_results(tmp_path / "mobility.nc")
    track = BallastedTrack(**{k: v for k, v in preset_values("track", "ballasted_tram_54e1").items()
                              if k != "type"})
    expected = transfer_mobility_dataset(track, brussels_soil, [10.0, 40.0], [[4.0, 0.0, 0.0]])
    np.testing.assert_array_equal(dataset["mobility"].values, expected["mobility"].values)
    assert (tmp_path / "mobility.png").stat().st_size > 5000


def test_a_bad_track_file_names_the_field(tmp_path):
    path = tmp_path / "track.toml"
    path.write_text('[track]\npreset = "ballasted_tram_54e1"\npad_stiffness = -1.0\n')
    result = runner.invoke(app, ["mobility", "--soil", "brussels", "--track", str(path),
                                 "--distance", "4", "--frequency", "10"])
    assert result.exit_code == 2
    assert result.stderr.strip() == "error: track.pad_stiffness = -1 [N/m]: must be > 0"


def test_track_inside_the_receivers_is_refused():
    result = runner.invoke(app, ["mobility", "--soil", "brussels", "--track", "ballasted_tram_54e1",
                                 "--distance", "1", "--frequency", "10"])
    assert result.exit_code == 2
    assert "outside the footprint" in result.stderr and len(result.stderr.strip().splitlines()) == 1
    # the message names the option the user typed, and the smallest distance allowed: half the
    # 2.7 m ballast footprint of the preset plus the 0.1 m clearance
    assert result.stderr.startswith("error: --distance = 1 [m]:") and "1.45 m" in result.stderr


def test_track_mobility_without_distances_starts_beyond_the_footprint(tmp_path):
    """The README's command: with --track and no --distance the receivers are 1 to 32 m beyond
    the edge of the footprint (1.35 m from the centre line for the tram preset), not inside it."""
    result = runner.invoke(app, ["mobility", "--soil", "brussels", "--track", "ballasted_tram_54e1",
                                 "--frequency", "10", "-o", str(tmp_path)])
    assert result.exit_code == 0, result.stderr
    x = read_results(tmp_path / "mobility.nc")["receiver_x"].values
    np.testing.assert_allclose(x, 1.35 + np.array([1.0, 2.0, 4.0, 8.0, 16.0, 32.0]), rtol=1e-15)


def test_mobility_of_every_new_track_type(tmp_path, brussels_soil):
    """The issue's command, railvib mobility --track floating_slab_tram --soil brussels (here at
    two frequencies), and the other new presets: the table, and the same numbers as the API."""
    from railvib.track_soil import track_from_values, transfer_mobility_dataset

    for name in ("floating_slab_tram", "slab_metro", "ballasted_tram_54e1_usp",
                 "ballasted_tram_54e1_mat"):
        out = tmp_path / name
        result = runner.invoke(app, ["mobility", "--track", name, "--soil", "brussels",
                                     "--distance", "8", "--frequency", "10,40", "-o", str(out)])
        assert result.exit_code == 0, (name, result.stderr)
        assert "|receptance| [m/N]" in result.stdout
        track = track_from_values(preset_values("track", name))
        expected = transfer_mobility_dataset(track, brussels_soil, [10.0, 40.0], [[8.0, 0.0, 0.0]])
        np.testing.assert_array_equal(read_results(out / "mobility.nc")["mobility"].values,
                                      expected["mobility"].values)
