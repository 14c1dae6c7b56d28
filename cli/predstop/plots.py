"""Figures in the style of the paper: speed and angle versus time with the reference, the target
line and the command instant (Figs. 1–3), and histograms of a sweep. matplotlib, Agg backend."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from predstop.errors import PredstopError, require
from predstop.output import atomic_path
from predstop.tables import numeric_column, read_text_columns

TRAJECTORY_COLUMNS = ("time_s", "angle_deg", "speed_dps", "target_deg")
SWEEP_COLUMNS = ("controller", "final_error_deg", "overshoot_deg")
MOVES_COLUMNS = ("move", "final_error_deg", "estimate_deceleration_rad_s2", "estimate_dead_time_s")
REPLAY_COLUMNS = ("time_s", "angle_est_deg", "speed_est_dps", "fire_time_s", "rest_angle_deg", "target_deg")


def _pyplot():
    """matplotlib.pyplot on the Agg backend (MissingExtraError naming the `plot` extra)."""
    matplotlib = require("matplotlib", "plot", "predstop plot")
    matplotlib.use("Agg")
    return require("matplotlib.pyplot", "plot", "predstop plot")


def _save(fig, out: Path) -> None:
    with atomic_path(out, suffix=".png") as tmp:
        fig.savefig(tmp, dpi=120, format="png")


def plot_trajectories(paths: Sequence[Path], out: Path) -> Path:
    """Speed (with reference), angle (with target and command instant) and the final approach."""
    plt = _pyplot()

    fig, (ax_w, ax_th, ax_zoom) = plt.subplots(3, 1, figsize=(8, 9), constrained_layout=True)
    target = None
    for path in paths:
        cols = read_text_columns(path)
        missing = [c for c in TRAJECTORY_COLUMNS if c not in cols]
        if missing:
            raise PredstopError(f"{path}: not a trajectory CSV (missing {', '.join(missing)})")
        label = path.stem
        t = numeric_column(cols, "time_s", path)
        theta = numeric_column(cols, "angle_deg", path)
        target = float(numeric_column(cols, "target_deg", path)[0])
        line = ax_w.plot(t, numeric_column(cols, "speed_dps", path), label=f"{label}: ω")[0]
        if "speed_ref_dps" in cols:
            ax_w.plot(t, numeric_column(cols, "speed_ref_dps", path), "--", color=line.get_color(), lw=0.9,
                      label=f"{label}: ω_ref")
        ax_th.plot(t, theta, color=line.get_color(), label=f"{label}: θ")
        if "angle_meas_deg" in cols:
            ax_th.plot(t, numeric_column(cols, "angle_meas_deg", path), ".", ms=1.2, color=line.get_color(), alpha=0.4)
        ax_zoom.plot(t, theta - target, color=line.get_color(), label=label)
        if "command_time_s" in cols:
            t_cmd = numeric_column(cols, "command_time_s", path)[0]
            if np.isfinite(t_cmd):
                for ax in (ax_w, ax_th, ax_zoom):
                    ax.axvline(t_cmd, color=line.get_color(), ls=":", lw=1)
    ax_th.axhline(target, color="k", lw=0.8, ls="--", label="θ_ref")
    ax_zoom.axhline(0.0, color="k", lw=0.8, ls="--")
    ax_zoom.axhspan(-0.5, 0.5, color="green", alpha=0.1, label="±0.5°")
    ax_zoom.set_ylim(-3, 10)
    ax_w.set_ylabel("speed [deg/s]")
    ax_th.set_ylabel("angle [deg]")
    ax_zoom.set_ylabel("θ − θ_ref [deg]")
    ax_zoom.set_xlabel("time [s]")
    ax_w.set_title("Speed and reference (dotted: stop command instant)")
    ax_th.set_title("Angle, measured samples and target")
    ax_zoom.set_title("Final approach: excursion past the target")
    for ax in (ax_w, ax_th, ax_zoom):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    _save(fig, out)
    plt.close(fig)
    return out


def plot_sweep(path: Path, out: Path) -> Path:
    """Histograms of final error and overshoot per controller."""
    plt = _pyplot()

    cols = read_text_columns(path)
    controllers = list(dict.fromkeys(cols["controller"]))
    fig, (ax_e, ax_o) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    err, over = numeric_column(cols, "final_error_deg", path), numeric_column(cols, "overshoot_deg", path)
    names = np.array(cols["controller"])
    for name in controllers:
        mask = names == name
        # A run that did not stop has no final error (an empty cell): left out of its histogram.
        stopped = mask & np.isfinite(err)
        ax_e.hist(err[stopped], bins=40, alpha=0.6, label=f"{name} ({int(stopped.sum())} of {int(mask.sum())} at rest)")
        ax_o.hist(over[mask & np.isfinite(over)], bins=40, alpha=0.6, label=name)
    ax_e.set_xlabel("final error [deg]")
    ax_o.set_xlabel("overshoot [deg]")
    for ax in (ax_e, ax_o):
        ax.set_ylabel("runs")
        ax.legend()
        ax.grid(True, alpha=0.3)
    fig.suptitle(f"Monte Carlo sweep: {path.name}")
    _save(fig, out)
    plt.close(fig)
    return out


def plot_moves(path: Path, out: Path) -> Path:
    """A sequence's per-move CSV (`predstop run --moves-csv`): final error, and the learned
    deceleration and dead time with ±1σ, against the move index."""
    plt = _pyplot()
    cols = read_text_columns(path)
    move = numeric_column(cols, "move", path)
    fig, (ax_e, ax_a, ax_d) = plt.subplots(3, 1, figsize=(8, 8), sharex=True, constrained_layout=True)
    ax_e.plot(move, numeric_column(cols, "final_error_deg", path), "o-", ms=3)
    ax_e.axhline(0.0, color="k", lw=0.8, ls="--")
    ax_e.set_ylabel("final error [deg]")
    for ax, name, std, scale, label in (
            (ax_a, "estimate_deceleration_rad_s2", "estimate_deceleration_std_rad_s2", 1.0, "deceleration [rad/s²]"),
            (ax_d, "estimate_dead_time_s", "estimate_dead_time_std_s", 1e3, "dead time [ms]")):
        value = numeric_column(cols, name, path) * scale
        ax.plot(move, value, "o-", ms=3, label="estimate after the move")
        if std in cols:
            sigma = numeric_column(cols, std, path) * scale
            ax.fill_between(move, value - sigma, value + sigma, alpha=0.25, label="±1σ")
        ax.set_ylabel(label)
        ax.legend(fontsize=8)
    ax_d.set_xlabel("move")
    ax_e.set_title(path.stem)
    _save(fig, out)
    plt.close(fig)
    return out


def plot_replay(path: Path, out: Path) -> Path:
    """A replayed log (predstop replay): measured and estimated angle with the target and the
    predicted rest angle, the speed estimate, and the predicted command instant per sample."""
    plt = _pyplot()

    cols = read_text_columns(path)
    t = numeric_column(cols, "time_s", path)
    target = float(numeric_column(cols, "target_deg", path)[0])
    fire = numeric_column(cols, "fire_time_s", path)
    fig, (ax_th, ax_w, ax_f) = plt.subplots(3, 1, figsize=(8, 9), constrained_layout=True)
    if "angle_meas_deg" in cols:
        ax_th.plot(t, numeric_column(cols, "angle_meas_deg", path), ".", ms=1.2, alpha=0.4, label="θ measured")
    ax_th.plot(t, numeric_column(cols, "angle_est_deg", path), label="θ̂")
    ax_th.plot(t, numeric_column(cols, "rest_angle_deg", path), "--", lw=0.9, label="predicted rest angle")
    ax_th.axhline(target, color="k", lw=0.8, ls="--", label="θ_ref")
    ax_w.plot(t, numeric_column(cols, "speed_est_dps", path), label="ω̂")
    ax_f.plot(t, fire, label="predicted command instant")
    t_cmd = numeric_column(cols, "command_time_s", path)[0] if "command_time_s" in cols else np.nan
    if np.isfinite(t_cmd):
        for ax in (ax_th, ax_w, ax_f):
            ax.axvline(t_cmd, color="k", ls=":", lw=1, label="command" if ax is ax_f else None)
    finite = fire[np.isfinite(fire)]
    if finite.size:
        ax_f.set_ylim(float(np.min(finite)) - 0.05, float(np.max(finite)) + 0.05)
    ax_th.set_ylabel("angle [deg]")
    ax_w.set_ylabel("speed [deg/s]")
    ax_f.set_ylabel("command instant [s]")
    ax_f.set_xlabel("time [s]")
    ax_th.set_title(f"Replay of {path.name}: angle, estimate, predicted rest angle")
    for ax in (ax_th, ax_w, ax_f):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    _save(fig, out)
    plt.close(fig)
    return out


def plot_files(inputs: Sequence[Path], out: Path | None = None) -> list[Path]:
    """Plot trajectory CSVs together (one figure), each sweep CSV, each per-move CSV of a
    sequence and each replay CSV (one figure each)."""
    sweeps, trajectories = [], []
    for path in inputs:
        cols = read_text_columns(path)
        if all(c in cols for c in MOVES_COLUMNS) and "time_s" not in cols:
            sweeps.append(path)
        elif (all(c in cols for c in SWEEP_COLUMNS) and "time_s" not in cols) or (
                all(c in cols for c in REPLAY_COLUMNS) and "angle_deg" not in cols):
            sweeps.append(path)
        else:
            trajectories.append(path)
    if out is not None and len(sweeps) + (1 if trajectories else 0) > 1:
        raise PredstopError("--out: one output file but several figures (mixed sweep and trajectory inputs)")
    written = []
    if trajectories:
        written.append(plot_trajectories(trajectories, out or trajectories[0].with_suffix(".png")))
    for path in sweeps:
        cols = read_text_columns(path)
        if all(c in cols for c in MOVES_COLUMNS):
            figure = plot_moves
        elif "fire_time_s" in cols:
            figure = plot_replay
        else:
            figure = plot_sweep
        written.append(figure(path, out or path.with_suffix(".png")))
    return written


def plot_envelope(rows: Sequence[dict], out: Path) -> Path:
    """Heat maps of an envelope (predstop.envelope): per controller, p99 |final error| and p99
    overshoot over speed × target, on a logarithmic colour scale; cells not at rest are grey."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    if not controllers:
        raise PredstopError("envelope: no rows to plot")
    fig, axes = plt.subplots(len(controllers), 2, figsize=(11, 4 * len(controllers)), squeeze=False,
                             constrained_layout=True)
    for row_axes, controller in zip(axes, controllers):
        own = [r for r in rows if r["controller"] == controller]
        speeds = sorted({r["speed_dps"] for r in own}, key=abs)
        targets = sorted({r["target_deg"] for r in own})
        table = {(r["speed_dps"], r["target_deg"]): r for r in own}
        for ax, key, title in zip(row_axes, ("abs_final_error_deg_p99", "overshoot_deg_p99"),
                                  ("p99 |final error| [deg]", "p99 overshoot [deg]")):
            grid = np.full((len(speeds), len(targets)), np.nan)
            for i, v in enumerate(speeds):
                for j, t in enumerate(targets):
                    r = table[(v, t)]
                    if r[key] is not None and not r["not_stopped"]:
                        grid[i, j] = max(r[key], 1e-3)
            cmap = matplotlib.colormaps["viridis"].with_extremes(bad="0.8")
            image = ax.imshow(grid, origin="lower", aspect="auto", cmap=cmap, norm=LogNorm(vmin=1e-3, vmax=10.0))
            for i in range(len(speeds)):
                for j in range(len(targets)):
                    text = "-" if np.isnan(grid[i, j]) else f"{grid[i, j]:.2g}"
                    ax.text(j, i, text, ha="center", va="center", fontsize=7, color="white")
            ax.set_xticks(range(len(targets)), [f"{t:g}" for t in targets], rotation=45)
            ax.set_yticks(range(len(speeds)), [f"{v:g}" for v in speeds])
            ax.set_xlabel("target [deg]")
            ax.set_ylabel("cruise speed [deg/s]")
            ax.set_title(f"{controller}: {title}")
            fig.colorbar(image, ax=ax)
    _save(fig, out)
    plt.close(fig)
    return out
