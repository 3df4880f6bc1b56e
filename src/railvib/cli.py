"""The ``railvib`` command line (typer + rich).

Every user error ends with one line on stderr, ``error: <field> = <value> [unit]: <allowed>``,
and exit code 2, without a traceback. A step that is not built yet says so and exits with code 3.
"""

from __future__ import annotations

import functools
import json
import sys
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.console import Console
from rich.table import Table

from railvib._version import __version__
from railvib.errors import NotImplementedStepError, RailvibError

app = typer.Typer(
    name="railvib", no_args_is_help=True, add_completion=False,
    pretty_exceptions_enable=False, rich_markup_mode=None,
    help="Ground vibration from rail vehicles over local defects.")
cache_app = typer.Typer(help="The on-disk cache of intermediate results (transfer mobilities).",
                        no_args_is_help=True)
app.add_typer(cache_app, name="cache")

out = Console(highlight=False, markup=False)

EXIT_INPUT = 2
EXIT_NOT_IMPLEMENTED = 3


def handle_errors(command):
    """Turn railvib's errors into one line on stderr and the exit code, with no traceback."""
    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        try:
            return command(*args, **kwargs)
        except NotImplementedStepError as error:
            typer.echo(f"railvib: {error}", err=True)
            raise typer.Exit(EXIT_NOT_IMPLEMENTED) from None
        except RailvibError as error:
            typer.echo(f"error: {error}", err=True)
            raise typer.Exit(EXIT_INPUT) from None
        except OSError as error:
            where = f"{error.filename}: " if error.filename else ""
            typer.echo(f"error: {where}{error.strerror or error}", err=True)
            raise typer.Exit(EXIT_INPUT) from None
        except KeyboardInterrupt:
            typer.echo("interrupted: nothing half-written was left behind", err=True)
            raise typer.Exit(130) from None
    return wrapper


def _version(value: bool) -> None:
    if value:
        out.print(f"railvib {__version__}")
        raise typer.Exit()


@app.callback()
def main_options(
    version: Annotated[bool, typer.Option("--version", callback=_version, is_eager=True,
                                          help="Print the version and exit.")] = False,
) -> None:
    """railvib: vehicle/track forces, 2.5D track/soil mobilities, ground vibration indicators."""


def _load(path: Path | None):
    from railvib.scenario import default_scenario, load_scenario

    return default_scenario() if path is None else load_scenario(path)


@app.command()
@handle_errors
def run(
    scenario: Annotated[Path | None, typer.Argument(
        help="Scenario file (TOML). Without one, the built-in default case.")] = None,
    output: Annotated[Path, typer.Option("-o", "--output", help="Output folder.")] = Path("results"),
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="Print only errors.")] = False,
) -> None:
    """Run the assessment: forces, mobilities, receiver velocities, indicators, report."""
    from railvib.pipeline import run_scenario

    model = _load(scenario)
    if not quiet:
        out.print(model.title, style="bold")
        out.print(f"  {model.vehicle.preset or model.vehicle.file} at "
                  f"{model.analysis.speed_kmh:.1f} km/h, {len(model.receivers)} receivers")

    progress = _StepProgress(out, quiet=quiet)
    base = scenario.parent if scenario is not None else None
    try:
        results = run_scenario(model, output, base_directory=base, on_step=progress.start)
    except BaseException:
        progress.abort()
        raise
    progress.finish()
    if not quiet:
        Console(highlight=False, markup=False, width=max(out.width, 130)).print(
            summary_table(results))
        for warning in json.loads(results.attrs.get("warnings", "[]") or "[]"):
            out.print(f"warning: {warning}", style="yellow", markup=False, highlight=False)
        out.print(f"results written to {output}: results.nc, summary.csv, report.html, figures/")


class _StepProgress:
    """Shows the running step with a spinner and prints each finished step with its time."""

    def __init__(self, console: Console, *, quiet: bool) -> None:
        self.console, self.quiet = console, quiet
        self.status = None
        self.current: tuple[str, float] | None = None

    def start(self, name: str, description: str) -> None:
        import time

        self.finish()
        if self.quiet:
            return
        self.current = (description, time.perf_counter())
        self.status = self.console.status(f"{description} ...")
        self.status.start()

    def abort(self) -> None:
        """Stop the spinner of a step that failed, without reporting it as done."""
        if self.status is not None:
            self.status.stop()
            self.status = None
        self.current = None

    def finish(self) -> None:
        import time

        if self.status is not None:
            self.status.stop()
            self.status = None
        if self.current is not None:
            description, started = self.current
            self.console.print(f"  - {description}: {time.perf_counter() - started:.1f} s")
            self.current = None


def summary_table(results) -> Table:
    """The printed summary: the indicators per receiver, vertical component, in mm/s and dB."""
    z = {"component": "z"}
    table = Table("receiver", "PPV z [mm/s]", "PPV vector [mm/s]", "MTVV z [mm/s]",
                  "MTVV Wm z [mm/s2]", "VdB z", "KB_Fmax z [mm/s]", "DIN 4150-3 PPV/limit",
                  title="ground vibration (dynamic contribution)", title_justify="left")
    for i, receiver in enumerate(results["receiver"].values):
        table.add_row(str(receiver),
                      f"{1e3 * float(results['ppv'].sel(z)[i]):.3g}",
                      f"{1e3 * float(results['ppv_vector'][i]):.3g}",
                      f"{1e3 * float(results['mtvv'].sel(z)[i]):.3g}",
                      f"{1e3 * float(results['mtvv_wm'].sel(z)[i]):.3g}",
                      f"{float(results['vdb'].sel(z)[i]):.1f}",
                      f"{1e3 * float(results['kb_fmax'].sel(z)[i]):.3g}",
                      f"{float(results['din4150_3_ratio'][i]):.2f}")
    return table


@app.command()
@handle_errors
def validate(scenario: Annotated[Path, typer.Argument(help="Scenario file (TOML).")]) -> None:
    """Check a scenario file: schema, presets and cross-field physics checks."""
    from railvib.pipeline import build_models

    model = _load(scenario)
    build_models(model, base_directory=scenario.parent)
    table = Table(title=f"{scenario}: valid", show_header=False, title_justify="left")
    table.add_row("title", model.title)
    table.add_row("vehicle", f"{model.vehicle.preset or model.vehicle.file} ({model.vehicle.loading})")
    table.add_row("track", f"{model.track.preset or model.track.type}")
    table.add_row("soil", f"{model.soil.preset or 'layers'}: {len(model.soil.layers)} layers "
                          f"(last = halfspace)")
    table.add_row("defect", ", ".join(d.type for d in model.defect))
    table.add_row("receivers", ", ".join(r.label for r in model.receivers))
    table.add_row("speed", f"{model.analysis.speed:g} m/s = {model.analysis.speed_kmh:.1f} km/h")
    out.print(table)


@app.command()
@handle_errors
def init(
    path: Annotated[Path, typer.Argument(help="File to write.")] = Path("scenario.toml"),
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing file.")] = False,
) -> None:
    """Write the documented default scenario (every field with its meaning and unit)."""
    from railvib.errors import FileError
    from railvib.io import write_text_atomic
    from railvib.scenario.template import scenario_template

    if path.exists() and not force:
        raise FileError(f"{path}: exists already; use --force to overwrite it")
    write_text_atomic(path, scenario_template())
    out.print(f"wrote {path}; check it with: railvib validate {path}")


@app.command()
@handle_errors
def library(
    name: Annotated[str | None, typer.Argument(help="Show the values of this preset.")] = None,
    kind: Annotated[str | None, typer.Option(help="vehicle, track or soil.")] = None,
) -> None:
    """List the presets of the built-in library, one line each, or show one."""
    from railvib.scenario import presets

    if name is None:
        entries = presets.library(kind)
        width = max(len(n) for _, n, _ in entries)
        for k, n, description in entries:
            typer.echo(f"{k:<8} {n:<{width}}  {description}")
        return
    kinds = [kind] if kind else [k for k in presets.KINDS if name in presets.preset_names(k)]
    if not kinds:
        presets.check_name(kind or "track", name, field="name")
    _show_preset(kinds[0], name)


def _show_preset(kind: str, name: str) -> None:
    from railvib.scenario import presets

    if kind == "vehicle":
        from railvib import vehicle

        typer.echo(vehicle.preset(name).describe())
        return
    out.print(f"{kind} {name}: {presets.preset_description(kind, name)}", style="bold")
    provenance = presets.preset_provenance(kind, name)
    values = presets.preset_values(kind, name)
    table = Table("field", "value", "provenance")
    if kind == "soil":
        for i, layer in enumerate(values["layers"]):
            table.add_row(f"layers[{i}]", ", ".join(f"{k}={v:g}" for k, v in layer.items()),
                          provenance.get("layers", ""))
    else:
        for field, value in values.items():
            table.add_row(field, f"{value:g}" if isinstance(value, float) else str(value),
                          provenance.get(field, ""))
    out.print(table)


@app.command()
@handle_errors
def schema(
    output: Annotated[Path | None, typer.Option("-o", "--output", help="Write to this file.")] = None,
) -> None:
    """Print the JSON Schema of scenario files (for editor completion and checks)."""
    from railvib.io import write_text_atomic
    from railvib.scenario import Scenario

    text = json.dumps(Scenario.model_json_schema(), indent=2)
    if output is None:
        sys.stdout.write(text + "\n")
    else:
        write_text_atomic(output, text + "\n")
        out.print(f"wrote {output}")


@app.command()
@handle_errors
def report(
    results: Annotated[Path, typer.Argument(help="A results.nc written by railvib run.")],
    output: Annotated[Path, typer.Option("-o", "--output", help="Output folder.")] = Path("report"),
) -> None:
    """Rebuild the figures and report.html from a results file, without recomputing."""
    from railvib.io import read_results
    from railvib.report import build_report

    path = build_report(read_results(results), output)
    out.print(f"wrote {path}")


@app.command()
@handle_errors
def mobility(
    soil: Annotated[str, typer.Option(
        help="A soil preset name (railvib library --kind soil) or a TOML file with a [soil] "
             "section or [[layers]] tables.")],
    distance: Annotated[str, typer.Option(
        help="Distances from the load [m]: 1,2,4 or start:stop:count[:log].")] = "1,2,4,8,16,32",
    frequency: Annotated[str, typer.Option(
        help="Frequencies [Hz]: 5,10,20 or start:stop:count[:log].")] = "1:100:100",
    component: Annotated[str, typer.Option(
        help="Response and load directions: zz, zx, xz, xx, yy, ...")] = "zz",
    source_depth: Annotated[float, typer.Option(help="Depth of the load [m].")] = 0.0,
    receiver_depth: Annotated[float, typer.Option(help="Depth of the receivers [m].")] = 0.0,
    output: Annotated[Path | None, typer.Option(
        "-o", "--output", help="Folder for mobility.csv, mobility.nc and mobility.png.")] = None,
    track: Annotated[str | None, typer.Option(
        help="A track preset name or a TOML file with a [track] section: the track/soil "
             "transfer mobilities (unit force on both rails; distances from the track centre "
             "line) and the track receptance, instead of the soil's point mobilities.")] = None,
) -> None:
    """Point mobilities of a site's soil (velocity per unit point force) at distances from the
    load, or with --track the track/soil transfer mobilities and the track receptance: a table,
    and with -o the CSV, netCDF and a plot of |mobility| against frequency."""
    from railvib.io import write_bytes_atomic, write_results, write_summary_csv
    from railvib.pipeline.soil_mobilities import parse_values, soil_point_mobility_dataset
    from railvib.report.figures import figure_of, png_bytes
    from railvib.scenario.site import load_soil, load_track

    profile = load_soil(soil, field="--soil")
    distances = parse_values(distance, field="--distance", unit="m")
    frequencies = parse_values(frequency, field="--frequency", unit="Hz")
    if track is not None:
        _track_mobility(load_track(track, field="--track"), profile, frequencies, distances, output)
        return
    dataset = soil_point_mobility_dataset(profile, frequencies, distances,
                                          source_depth=source_depth,
                                          receiver_depth=receiver_depth, component=component)
    values = dataset["mobility"].values
    table = Table("frequency [Hz]", *(f"|Y| at {d:g} m [m/s/N]" for d in distances),
                  title=f"soil point mobility {component}")
    shown = np.unique(np.linspace(0, len(frequencies) - 1, min(len(frequencies), 12)).astype(int))
    for i in shown:
        table.add_row(f"{frequencies[i]:g}", *(f"{abs(values[j, i]):.3e}"
                                               for j in range(len(distances))))
    out.print(table)
    if output is not None:
        write_results(dataset, output / "mobility.nc")
        rows = [{"distance [m]": float(d), "frequency [Hz]": float(f),
                 "real [m/s/N]": float(values[j, i].real), "imag [m/s/N]": float(values[j, i].imag),
                 "abs [m/s/N]": float(abs(values[j, i]))}
                for j, d in enumerate(distances) for i, f in enumerate(frequencies)]
        write_summary_csv(rows, output / "mobility.csv")
        write_bytes_atomic(output / "mobility.png", png_bytes(figure_of(dataset["mobility"])))
        out.print(f"wrote {output / 'mobility.nc'}, mobility.csv and mobility.png")


def _track_mobility(track, soil, frequencies, distances, output: Path | None) -> None:
    from railvib.io import write_results, write_summary_csv
    from railvib.track_soil import plot_mobility, transfer_mobility_dataset

    receivers = np.column_stack([distances, np.zeros_like(distances), np.zeros_like(distances)])
    dataset = transfer_mobility_dataset(track, soil, frequencies, receivers)
    values = dataset["mobility"].sel(component="z").values
    receptance = dataset["track_receptance"].values
    table = Table("frequency [Hz]", "|receptance| [m/N]",
                  *(f"|Y_z| at x = {d:g} m [m/s/N]" for d in distances),
                  title="track/soil transfer mobility (unit force on each rail) and receptance")
    shown = np.unique(np.linspace(0, len(frequencies) - 1, min(len(frequencies), 12)).astype(int))
    for i in shown:
        table.add_row(f"{frequencies[i]:g}", f"{abs(receptance[i]):.3e}",
                      *(f"{abs(values[j, i]):.3e}" for j in range(len(distances))))
    out.print(table)
    out.print(f"k_y integration: relative error estimate {dataset.attrs['ky_relative_error']:.1e} "
              f"(tolerance {dataset.attrs['tolerance']:g})")
    if output is not None:
        write_results(dataset, output / "mobility.nc")
        rows = [{"x [m]": float(d), "frequency [Hz]": float(f),
                 "abs mobility z [m/s/N]": float(abs(values[j, i])),
                 "abs receptance [m/N]": float(abs(receptance[i]))}
                for j, d in enumerate(distances) for i, f in enumerate(frequencies)]
        write_summary_csv(rows, output / "mobility.csv")
        plot_mobility(dataset, path=output / "mobility.png")
        out.print(f"wrote {output / 'mobility.nc'}, mobility.csv and mobility.png")


@app.command()
@handle_errors
def sweep(
    sweep_file: Annotated[Path, typer.Argument(help="Sweep file (TOML): base, mode, [axes].")],
    output: Annotated[Path, typer.Option("-o", "--output", help="Output folder.")] = Path("sweep"),
    scheduler: Annotated[str | None, typer.Option(
        help="Address of a running dask scheduler (default: a local cluster).")] = None,
    workers: Annotated[int | None, typer.Option(
        help="Worker processes of the local cluster.")] = None,
) -> None:
    """Run a parameter sweep on dask: every case validated first, each result written as it
    finishes, failures recorded per case; a rerun computes only the missing cases."""
    from railvib.sweep.command import sweep_command

    if sweep_command(sweep_file, output, scheduler=scheduler, workers=workers, echo=out.print):
        raise typer.Exit(1)


@app.command()
@handle_errors
def validation(
    output: Annotated[Path, typer.Option(
        "-o", "--output", help="Folder for index.html, the figures and results.json.")
    ] = Path("validation"),
    only: Annotated[list[str] | None, typer.Option(
        "--only", help="Run only the checks whose key starts with this (repeatable): soil, "
                       "soil.rayleigh_speed, track_soil.convergence, ...")] = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="Print only errors.")] = False,
) -> None:
    """Run the validation checks (railvib against closed forms and independent codes) and
    write the report: index.html with one figure and table per check. Exit code 1 if any
    check failed."""
    from railvib.errors import InputError
    from railvib.validation import CHECKS
    from railvib.validation import checks as _registered  # noqa: F401  (registers the checks)
    from railvib.validation.report import build_report, run_validation, worst_ratio

    prefixes = list(only) if only else None
    if prefixes is not None:
        for prefix in prefixes:
            if not any(key.startswith(prefix) for key in CHECKS):
                modules = sorted({key.split(".")[0] for key in CHECKS})
                raise InputError("--only", prefix, "must be the start of a check key, e.g. "
                                 "one of: " + ", ".join(modules))

    def finished(result) -> None:
        if not quiet:
            verdict = "passed" if result.passed else "FAILED"
            out.print(f"  - {result.key}: {verdict} ({result.wall_s:.1f} s)")

    results = run_validation(prefixes, on_result=finished)
    path = build_report(results, output)
    if not quiet:
        table = Table("check", "passed", "worst error/tolerance", title="validation",
                      title_justify="left")
        for result in results:
            ratio = worst_ratio(result)
            table.add_row(result.key, "yes" if result.passed else "NO",
                          "error" if np.isnan(ratio) else f"{ratio:.3g}")
        out.print(table)
        n_passed = sum(r.passed for r in results)
        out.print(f"{n_passed} of {len(results)} checks passed; report written to {path}")
    if not all(result.passed for result in results):
        raise typer.Exit(1)


@cache_app.command("info")
@handle_errors
def cache_info() -> None:
    """Where the cache is, how many entries it holds and their size."""
    from railvib.cache import Cache

    info = Cache().info()
    out.print(f"cache: {info.directory}\nentries: {info.n_entries}\n"
              f"size: {info.size_bytes / 1e6:.1f} MB")


@cache_app.command("clear")
@handle_errors
def cache_clear() -> None:
    """Remove every cached entry."""
    from railvib.cache import Cache

    n = Cache().clear()
    out.print(f"removed {n} cache entries")


def main() -> None:
    """Entry point of the ``railvib`` script."""
    app()
