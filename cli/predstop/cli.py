"""The ``predstop`` command line. It only parses and prints; the work is in the Python API
(predstop.scenario, predstop.experiments, predstop.sweep, predstop.plots)."""

from __future__ import annotations

import contextlib
import json
import signal
import sys
from pathlib import Path
from typing import Any

import click

from predstop import __version__
from predstop.errors import PredstopError, SimulationError
from predstop.scenario import CONTROLLERS, DEFAULT_SCENARIO, MODES
from predstop.sweep import MAX_JOBS, MAX_RUNS

EXIT_USAGE = 2
EXIT_NOT_STOPPED = 3  # run/compare: a run's status is not `stopped` (still moving, or faulted)


class OneLineErrors(click.Group):
    """Every usage or input error → one line on stderr and exit code 2, never a traceback."""

    def main(self, *args: Any, **kwargs: Any) -> Any:  # noqa: D102
        kwargs["standalone_mode"] = False
        # SIGTERM ends a command like Ctrl-C: output files are not left half-written, workers stop.
        try:
            previous = signal.signal(signal.SIGTERM, _interrupt)
        except ValueError:  # not the main thread: leave the signals alone
            previous = None
        try:
            rv = super().main(*args, **kwargs)
        except click.exceptions.Abort:
            click.echo("predstop: aborted", err=True)
            sys.exit(1)
        except click.ClickException as exc:
            click.echo(f"predstop: error: {exc.format_message()}", err=True)
            sys.exit(EXIT_USAGE)
        except (PredstopError, ValueError, OSError) as exc:
            click.echo(f"predstop: error: {exc}", err=True)
            sys.exit(EXIT_USAGE)
        except SimulationError as exc:  # e.g. tolerances or a step limit the integrator cannot meet
            click.echo(f"predstop: simulation failed: {exc}", err=True)
            sys.exit(EXIT_USAGE)
        finally:
            if previous is not None:
                signal.signal(signal.SIGTERM, previous)
        sys.exit(rv if isinstance(rv, int) else 0)


def _interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt


def scenario_options(func: Any) -> Any:
    """--scenario, --set (repeatable) and --seed, shared by every experiment command."""
    func = click.option("--seed", type=int, default=None, help="Noise seed (overrides simulation.seed).")(func)
    func = click.option(
        "--set", "overrides", multiple=True, metavar="SECTION.KEY=VALUE",
        help="Override one scenario key, e.g. --set plant.inertia_kgm2=1e-3 (repeatable).",
    )(func)
    func = click.option(
        "--scenario", "scenario_name", default=DEFAULT_SCENARIO, show_default=True, metavar="NAME|FILE",
        help="Built-in scenario name or a TOML file.",
    )(func)
    return func


def _load(scenario_name: str, overrides: tuple[str, ...], seed: int | None):
    from predstop.scenario import load_scenario

    return load_scenario(scenario_name, overrides, seed)


def _controllers(text: str) -> list[str]:
    names = [c.strip() for c in text.split(",") if c.strip()]
    for name in names:
        if name not in CONTROLLERS:
            raise click.BadParameter(f"unknown controller {name!r} (choose from {', '.join(CONTROLLERS)})",
                                     param_hint="'--controllers'")
    if not names:
        raise click.BadParameter("no controller given", param_hint="'--controllers'")
    return names


@click.group(cls=OneLineErrors, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, "--version", prog_name="predstop", help="Show the version and exit.")
def main() -> None:
    """Predictive angular stopping of small drives: experiments, comparisons and sweeps.

    \b
    Exit codes: 0 success; 1 a claim of `reproduce` failed (or aborted);
    2 usage or input error (one line naming the key, value or file);
    3 `run`/`compare`: a run did not end in a clean stop (its status is
      following_error, not_stopped, fault:<reason> or brake_fault; the
      results are printed); `replay`: the replayed controller faulted.
    """


def _warn(results: Any) -> None:
    """Each distinct warning line of the runs (e.g. a tolerance below the drive's floor), once,
    on stderr."""
    for line in dict.fromkeys(w for r in results for w in r.warnings):
        click.echo(line, err=True)


def _exit_unless_stopped(results: Any) -> None:
    """Exit with EXIT_NOT_STOPPED when any run's status is not `stopped`."""
    if any(r.status != "stopped" for r in results):
        sys.exit(EXIT_NOT_STOPPED)


@main.command()
@scenario_options
@click.option("--controller", type=click.Choice(CONTROLLERS), default=None,
              help="Controller to run [default: the scenario's controller.kind].")
@click.option("--mode", type=click.Choice(MODES), default=None,
              help="Predictive stop mode [default: the scenario's controller.mode].")
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Write the trajectory as CSV (time first, units in column names).")
@click.option("--json", "as_json", is_flag=True, help="Print the metrics as JSON.")
@click.option("--moves", type=click.IntRange(min=1, max=10000), default=None,
              help="Run a sequence of N moves (sets motion.moves); per-move rows in the output.")
@click.option("--moves-csv", "moves_csv", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Write one row per move of the sequence as CSV.")
def run(scenario_name: str, overrides: tuple[str, ...], seed: int | None, controller: str | None,
        mode: str | None, csv_path: Path | None, as_json: bool, moves: int | None,
        moves_csv: Path | None) -> None:
    """Run one closed-loop simulation and print its stop metrics and status (stopped,
    following_error, not_stopped, fault:<reason>, brake_fault). With --moves N (or motion.moves) the run is N
    consecutive moves; the metrics are the last move's, "moves" lists every move. Exit code 3
    when the status is not stopped."""
    from predstop import experiments
    from predstop.output import write_columns_csv

    if moves is not None:
        overrides = (*overrides, f"motion.moves={moves}")
    scenario = _load(scenario_name, overrides, seed)
    result = experiments.run(scenario, controller=controller, mode=mode)
    if csv_path is not None:
        write_columns_csv(csv_path, result.columns())
    if moves_csv is not None:
        experiments.write_moves_csv(moves_csv, result)
    if as_json:
        click.echo(json.dumps(result.to_json(), indent=2, sort_keys=True))
    else:
        click.echo(experiments.format_table([result]))
        if result.moves:
            click.echo(experiments.format_moves_table(result))
    _warn([result])
    _exit_unless_stopped([result])


@main.command()
@scenario_options
@click.option("--controllers", default="reactive,predictive,pid", show_default=True,
              help="Comma-separated controllers to compare on the same plant and seed.")
@click.option("--mode", type=click.Choice(MODES), default=None,
              help="Predictive stop mode [default: the scenario's controller.mode].")
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="Folder for one trajectory CSV per controller and summary.csv (created if missing).")
@click.option("--json", "as_json", is_flag=True, help="Print the comparison as JSON.")
def compare(scenario_name: str, overrides: tuple[str, ...], seed: int | None, controllers: str,
            mode: str | None, out_dir: Path | None, as_json: bool) -> None:
    """Run each controller on the same scenario and seed; print a table of metrics and each run's
    status. Exit code 3 when a run's status is not stopped."""
    from predstop import experiments

    names = _controllers(controllers)
    scenario = _load(scenario_name, overrides, seed)
    results = experiments.compare(scenario, names, mode=mode)
    if out_dir is not None:
        experiments.write_comparison(out_dir, results)
    if as_json:
        click.echo(json.dumps(experiments.comparison_json(scenario, results), indent=2, sort_keys=True))
    else:
        click.echo(experiments.format_table(results))
    _warn(results)
    _exit_unless_stopped(results)


@main.command()
@scenario_options
@click.option("--runs", type=click.IntRange(min=1, max=MAX_RUNS), required=True, help="Number of Monte Carlo runs.")
@click.option("--jobs", type=click.IntRange(min=1, max=MAX_JOBS), default=1, show_default=True,
              help="Parallel worker processes.")
@click.option("--vary", multiple=True, metavar="SECTION.KEY=LO:HI",
              help="Draw this key uniformly in [LO, HI] per run (repeatable).")
@click.option("--controllers", default="reactive,predictive,pid", show_default=True,
              help="Comma-separated controllers, each run on every drawn case.")
@click.option("--mode", type=click.Choice(MODES), default=None, help="Predictive stop mode.")
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Write one row per run and controller.")
@click.option("--json", "as_json", is_flag=True, help="Print the per-controller summary as JSON.")
@click.option("--scheduler", default=None, metavar="ADDRESS",
              help="Run on the Dask cluster of this scheduler (e.g. tcp://HOST:8786) instead of local "
              "processes; same rows and bytes (needs pip install predstop[distributed]).")
def sweep(scenario_name: str, overrides: tuple[str, ...], seed: int | None, runs: int, jobs: int,
          vary: tuple[str, ...], controllers: str, mode: str | None, csv_path: Path | None,
          as_json: bool, scheduler: str | None) -> None:
    """Monte Carlo over seeds and varied keys; p50/p95/p99 of |final error| and overshoot over the
    runs that stopped, and a count of each status. Rows stream to --csv as they finish."""
    from predstop.sweep import collect, format_summary, iter_sweep, parse_vary
    from predstop.output import rows_csv_writer

    names = _controllers(controllers)
    scenario = _load(scenario_name, overrides, seed)
    ranges = parse_vary(vary)
    batches = iter_sweep(scenario, runs, jobs, ranges, names, mode, scheduler)  # checks the cases
    writer = rows_csv_writer(csv_path) if csv_path is not None else contextlib.nullcontext(None)
    with writer as write, click.progressbar(length=runs * len(names), label="sweep", file=sys.stderr,
                                            show_pos=True) as bar:
        result = collect(batches, names, progress=bar.update, on_rows=write, keep_rows=False)
    if as_json:
        click.echo(json.dumps({"scenario": scenario.name, "runs": runs, "summary": result.summary},
                              indent=2, sort_keys=True))
    else:
        click.echo(format_summary(result.summary))


@main.command()
@scenario_options
@click.option("--speeds", default="30:400:6", show_default=True, metavar="LO:HI:N",
              help="Cruise speeds [deg/s]: N values from LO to HI (negative: reverse, with negative --targets).")
@click.option("--targets", default="5:720:6", show_default=True, metavar="LO:HI:N",
              help="Move distances (targets) [deg]: N values from LO to HI (negative with negative --speeds).")
@click.option("--seeds", type=click.IntRange(min=1, max=1000), default=5, show_default=True,
              help="Seeded runs per cell (seeds simulation.seed, +1, …).")
@click.option("--controllers", default="predictive", show_default=True, help="Comma-separated controllers.")
@click.option("--mode", type=click.Choice(MODES), default=None, help="Predictive stop mode.")
@click.option("--jobs", type=click.IntRange(min=1), default=1, show_default=True, help="Parallel worker processes.")
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Write one row per cell and controller.")
@click.option("--png", "png_path", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Write heat maps of p99 |final error| and p99 overshoot.")
@click.option("--json", "as_json", is_flag=True, help="Print the cells and the worst cells as JSON.")
def envelope(scenario_name: str, overrides: tuple[str, ...], seed: int | None, speeds: str, targets: str,
             seeds: int, controllers: str, mode: str | None, jobs: int, csv_path: Path | None,
             png_path: Path | None, as_json: bool) -> None:
    """Speed × distance map of p99 |final error| and overshoot per controller: where the stop is exact."""
    from predstop import envelope as env
    from predstop.output import write_rows_csv

    names = _controllers(controllers)
    scenario = _load(scenario_name, overrides, seed)
    speed_axis = env.parse_axis(speeds, "--speeds")
    target_axis = env.parse_axis(targets, "--targets")
    with click.progressbar(length=len(speed_axis) * len(target_axis), label="envelope", file=sys.stderr,
                           show_pos=True) as bar:
        rows = env.run_envelope(scenario, speed_axis, target_axis, seeds=seeds, controllers=names, mode=mode,
                                jobs=jobs, progress=bar.update)
    if csv_path is not None:
        write_rows_csv(csv_path, rows)
    if png_path is not None:
        from predstop import plots

        plots.plot_envelope(rows, png_path)
    if as_json:
        click.echo(json.dumps({"scenario": scenario.name, "seeds": seeds, "cells": rows,
                               "worst": [env.worst(rows, c) for c in names]}, indent=2, sort_keys=True))
    else:
        click.echo(env.format_envelope(rows, names), nl=False)


@main.command()
@click.argument("inputs", nargs=-1, required=True, type=click.Path(exists=True, dir_okay=False, path_type=Path))
@click.option("--out", "out_path", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="PNG file to write [default: INPUT with .png].")
def plot(inputs: tuple[Path, ...], out_path: Path | None) -> None:
    """Plot trajectory CSVs (speed and angle vs time, like the paper's Figs. 1–3) or a sweep CSV
    (histograms)."""
    from predstop import plots

    for written in plots.plot_files(list(inputs), out_path):
        click.echo(str(written))


@main.command()
@scenario_options
@click.option("--runs", type=click.IntRange(min=1, max=MAX_RUNS), default=20, show_default=True,
              help="Seeded runs per claim.")
@click.option("--jobs", type=click.IntRange(min=1, max=MAX_JOBS), default=1, show_default=True,
              help="Parallel worker processes.")
@click.option("--json", "as_json", is_flag=True, help="Print the claims as JSON.")
def reproduce(scenario_name: str, overrides: tuple[str, ...], seed: int | None, runs: int, jobs: int,
              as_json: bool) -> None:
    """Check the paper's claims C1–C4 against measured values; exit 0 only if all hold."""
    from predstop import reproduce as repro

    scenario = _load(scenario_name, overrides, seed)
    claims = repro.reproduce(scenario, runs=runs, jobs=jobs)
    if as_json:
        click.echo(json.dumps({"scenario": scenario.name, "runs": runs,
                               "claims": [c.as_dict() for c in claims]}, indent=2, sort_keys=True))
    else:
        click.echo(repro.format_claims(claims, scenario.name, runs))
    if not all(c.passed for c in claims):
        sys.exit(1)


@main.command("scenarios")
def scenarios_list() -> None:
    """List the built-in scenarios."""
    from predstop.scenario import builtin_names, load_scenario

    for name in builtin_names():
        s = load_scenario(name)
        click.echo(f"{name:<12} target {s['motion.target_deg']:g}°, speed {s['motion.speed_dps']:.4g}°/s, "
                   f"J {s['plant.inertia_kgm2']:g} kg·m²")


@main.group("scenario", cls=click.Group)
def scenario_group() -> None:
    """Inspect scenarios."""


@scenario_group.command("show")
@click.argument("name", default=DEFAULT_SCENARIO)
@click.option("--set", "overrides", multiple=True, metavar="SECTION.KEY=VALUE", help="Override one key.")
def scenario_show(name: str, overrides: tuple[str, ...]) -> None:
    """Print a scenario (built-in NAME or FILE) as TOML with a comment per key."""
    click.echo(_load(name, overrides, None).to_toml(), nl=False)


@main.command()
@click.option("--input", "input_path", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="CSV of one slow turn with columns bx, by (any unit) and optionally angle_ref_deg, time_s.")
@click.option("--output", "output_path", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="Calibration JSON to write.")
def calibrate(input_path: Path, output_path: Path) -> None:
    """Fit the magnet calibration (ellipse + harmonic table) from a slow turn."""
    from predstop.calibration_files import calibrate_csv

    calibrate_csv(input_path, output_path)
    click.echo(f"wrote {output_path}")


@main.command()
@click.option("--calibration", "calibration_path", type=click.Path(dir_okay=False, path_type=Path),
              required=True, help="Calibration JSON from `predstop calibrate`.")
@click.option("--input", "input_path", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="CSV with columns bx, by.")
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="Output CSV with bx, by and the decoded, unwrapped angle_deg.")
def decode(calibration_path: Path, input_path: Path, csv_path: Path) -> None:
    """Decode raw field samples into the unwrapped shaft angle with a calibration."""
    from predstop.calibration_files import decode_csv

    samples = decode_csv(calibration_path, input_path, csv_path)
    click.echo(f"wrote {csv_path} ({samples} samples)")


@main.command()
@click.option("--input", "input_paths", type=click.Path(dir_okay=False, path_type=Path), required=True,
              multiple=True, help="Log CSV of one or more stops: time_s, angle_meas_deg (or angle_deg), command, "
              "optionally command_time_s and current_a (repeatable).")
@click.option("--output", "output_path", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="Scenario TOML to write: extends BASE with the identified controller.model_* keys.")
@click.option("--scenario", "base", default=DEFAULT_SCENARIO, show_default=True, metavar="NAME|FILE",
              help="Base scenario: the prior belief, K_t and what the fragment extends.")
@click.option("--json", "as_json", is_flag=True, help="Print the identification as JSON.")
def identify(input_paths: tuple[Path, ...], output_path: Path, base: str, as_json: bool) -> None:
    """Fit the braking model (deceleration, dead time, brake lag; with current: J, T_c + T_L, B) from logs."""
    from predstop.identify import identify_to_file

    result = identify_to_file(list(input_paths), output_path, base)
    if as_json:
        click.echo(json.dumps(result.summary(), indent=2, sort_keys=True))
    else:
        click.echo(result.format_table())
        click.echo(f"wrote {output_path}")


@main.command()
@click.option("--input", "input_path", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="Log CSV: time_s (evenly spaced), angle_meas_deg or bx, by; current_meas_a; optionally "
              "speed_ref_dps, command, command_time_s (the columns of `predstop run --csv`).")
@click.option("--calibration", "calibration_path", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Calibration JSON from `predstop calibrate` (needed with bx, by).")
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="Output CSV: per sample θ̂, ω̂, ε̂, event time, command instant, predicted rest angle.")
@scenario_options
@click.option("--json", "as_json", is_flag=True, help="Print the replayed (and recorded) stop as JSON.")
def replay(input_path: Path, calibration_path: Path | None, csv_path: Path, scenario_name: str,
           overrides: tuple[str, ...], seed: int | None, as_json: bool) -> None:
    """Replay a recorded sensor log through the core's decoder, observer and predictive stop."""
    from predstop.replay import replay_csv

    scenario = _load(scenario_name, overrides, seed)
    result = replay_csv(scenario, input_path, csv_path, calibration_path)
    if as_json:
        click.echo(json.dumps(result.summary(), indent=2, sort_keys=True))
    else:
        click.echo(result.format())
        click.echo(f"wrote {csv_path}")
    if result.status != "ok":  # the replayed controller faulted: as `run` does
        sys.exit(EXIT_NOT_STOPPED)
