#!/usr/bin/python3
"""Draws every figure of an antsm run from one read of its time-series CSV.

Usage: plot_timeseries.py --job JOB.json
       plot_timeseries.py --job-from-stdin

With --job-from-stdin the plotter starts before the run it draws (antsm starts it beside the
simulation, so that Python and matplotlib load while the run computes), then reads one line
from stdin: the path of JOB.json. End of input without a line means the run drew nothing and
the plotter exits 0.

JOB.json (written by sil/report/plotter.cpp):
  {"csv": PATH, "window": [FROM_S, TO_S],
   "figures": [{"out": PNG, "title": TEXT,
                "panels": [{"label": TEXT, "columns": [NAME, ...], "limits": [L, ...],
                            "kind": "lines" | "distribution" | "events"}, ...]}, ...]}

Columns are matched exactly; the first CSV column is the time axis, t in seconds. On time
panels the metrics window [FROM_S, TO_S] is shaded, the leader's and every reference
column (L_*, *_r_*, *ref*) are dashed, and each limit L is drawn as +-L (or named in the
legend when it lies far outside the data, so that it does not flatten the traces). A
distribution panel has one box per column (quartiles, median, whiskers at the 1st and 99th
percentiles, the rest as points); an events panel puts one row per
column with a mark at every sample where the column is nonzero (a loss burst is a run of
marks). Each PNG is written to a temporary file and renamed into place, so a failed run
never leaves a half-written image.

The figures are drawn by as many forked workers as the process may use cores (at most one per
figure; ANTSM_PLOT_WORKERS sets another number), after the one read of the CSV.
"""
import argparse
import csv
import json
import os
import signal
import sys
import warnings

# One thread per worker: the workers are forked processes (before numpy starts a pool).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        header = next(csv.reader(f), None)
    if not header:
        sys.exit(f"{path}: no header line; expected the column names, t first")
    try:
        with warnings.catch_warnings():  # numpy warns (not raises) on a file without rows
            warnings.simplefilter("error", UserWarning)
            table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2, dtype=float)
    except (ValueError, UserWarning):
        return header, read_csv_checked(path, header)
    if table.size == 0:
        table = table.reshape(0, len(header))
    if table.shape[1] != len(header):
        return header, read_csv_checked(path, header)
    return header, table


def read_csv_checked(path, header):
    """The slow reader, for a file numpy's would not take: it names the line at fault."""
    with open(path, newline="") as f:
        rows = csv.reader(f)
        next(rows)
        data = []
        for line_no, row in enumerate(rows, start=2):
            if len(row) != len(header):
                sys.exit(f"{path}:{line_no}: expected {len(header)} values, found {len(row)}")
            try:
                data.append([float(v) for v in row])
            except ValueError as e:
                sys.exit(f"{path}:{line_no}: {e}; expected {len(header)} numbers")
    return np.array(data, dtype=float).reshape(-1, len(header))


def windowed(t, window):
    """True when the metrics window is a strict part of the run (worth shading)."""
    return len(t) > 0 and (window[0] > t[0] or window[1] < t[-1])


def shade(ax, t, window):
    if windowed(t, window):
        ax.axvspan(window[0], window[1], color="0.92", zorder=0)


def dashed(name):
    """The leader's columns (L_x, not the link L_to_F1_...) and every reference."""
    leader = name.startswith("L_") and "_to_" not in name
    return leader or "_r_" in name or "ref" in name


def draw_lines(ax, t, panel, column, window):
    colors = {}
    for n in panel["columns"]:
        (line,) = ax.plot(t, column(n), "--" if dashed(n) else "-", linewidth=1.0, label=n)
        colors[n] = line.get_color()
    lo, hi = ax.get_ylim()
    span = max(hi - lo, 1e-12)
    limits = panel.get("limits", [])
    # One limit per column: drawn in that column's colour; otherwise in red.
    per_column = len(limits) == len(panel["columns"])
    far, drawn = [], set()
    for k, lim in enumerate(limits):
        lim = abs(lim)
        if lim > max(abs(lo), abs(hi)) + span:
            far.append(lim)
            continue
        color = colors[panel["columns"][k]] if per_column else "tab:red"
        if (lim, color) in drawn:
            continue
        drawn.add((lim, color))
        for y in (lim, -lim):
            ax.axhline(y, color=color, linestyle=":", linewidth=1.1)
        lo, hi = min(lo, -lim - 0.05 * span), max(hi, lim + 0.05 * span)
    if limits:
        text = "limits (dotted)"
        if far:
            text += " +-" + ", ".join(f"{v:g}" for v in sorted(set(far))) + " off view"
        ax.plot([], [], color="0.3", linestyle=":", linewidth=1.1, label=text)
        ax.set_ylim(lo, hi)
    shade(ax, t, window)


def draw_distribution(ax, panel, column):
    """One box per column: median, quartiles, whiskers at the 1st and 99th percentiles."""
    names = panel["columns"]
    data = []
    for n in names:
        v = column(n)
        data.append(v[np.isfinite(v)])
    ax.boxplot(data, vert=False, whis=(1, 99), widths=0.6, flierprops={"markersize": 2})
    ax.set_yticks(range(1, len(names) + 1))
    ax.set_yticklabels(names, fontsize=7)
    ax.set_xlabel(panel["label"] + "   (box: quartiles and median; whiskers: 1st-99th percentile)")


def draw_events(ax, t, panel, column, window):
    names = panel["columns"]
    for row, n in enumerate(names):
        hit = t[column(n) > 0.5]
        ax.plot(hit, np.full(hit.shape, row), "|", markersize=8, color="tab:red")
    ax.set_yticks(range(len(names)))
    ax.set_yticklabels(names, fontsize=7)
    ax.set_ylim(-0.7, len(names) - 0.3)
    if len(t):
        ax.set_xlim(t[0], t[-1])
    shade(ax, t, window)


def check_job(job, header):
    """Every figure's panels name known kinds and existing columns, before anything is drawn."""
    index = set(header)
    for fig_spec in job["figures"]:
        for p in fig_spec["panels"]:
            kind = p.get("kind", "lines")
            if kind not in ("lines", "distribution", "events"):
                sys.exit(f"plot_timeseries: {fig_spec['out']}, panel '{p['label']}': kind "
                         f"'{kind}'; expected lines, distribution or events")
            missing = [n for n in p["columns"] if n not in index]
            if missing:
                sys.exit(f"plot_timeseries: {fig_spec['out']}, panel '{p['label']}': "
                         f"no column(s) {', '.join(missing)} in {job['csv']}")


def draw_figure(fig_spec, header, table, window):
    index = {name: i for i, name in enumerate(header)}
    panels = fig_spec["panels"]

    def column(n):
        return table[:, index[n]]

    t = table[:, 0]
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 2.4 * len(panels) + 0.6),
                             squeeze=False)
    time_axes = []
    for ax, p in zip(axes[:, 0], panels):
        kind = p.get("kind", "lines")
        if kind == "distribution":
            draw_distribution(ax, p, column)
        elif kind == "events":
            draw_events(ax, t, p, column, window)
            ax.set_title(p["label"], fontsize=9, loc="left")
            time_axes.append(ax)
        elif kind == "lines":
            draw_lines(ax, t, p, column, window)
            ax.set_ylabel(p["label"])
            time_axes.append(ax)
        ax.grid(True, alpha=0.3)
        if kind == "lines" and ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper right", fontsize=7, ncol=min(max(len(p["columns"]), 1), 6))
    for ax in time_axes[1:]:
        ax.sharex(time_axes[0])
    if time_axes:
        time_axes[-1].set_xlabel("t [s]" + ("   (shaded: metrics window)" if windowed(t, window) else ""))
    if fig_spec.get("title"):
        fig.suptitle(fig_spec["title"])
    fig.tight_layout()
    out = fig_spec["out"]
    tmp = out + f".tmp.{os.getpid()}.png"
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, out)


def worker_count(figures):
    env = os.environ.get("ANTSM_PLOT_WORKERS")
    if env is not None:
        try:
            n = int(env)
        except ValueError:
            n = 0
        if n < 1:
            sys.exit(f"plot_timeseries: ANTSM_PLOT_WORKERS={env!r}; expected a whole number >= 1")
    else:
        n = len(os.sched_getaffinity(0))
    return max(1, min(n, len(figures)))


def draw_all(figures, header, table, window):
    """Deals the figures out to forked workers, the costliest first, and fails when any
    worker failed."""
    n = worker_count(figures)
    if n == 1:
        for fig_spec in figures:
            draw_figure(fig_spec, header, table, window)
        return
    def cost(f):  # measured: a panel's axes and text cost about ten of its lines
        return sum(10 + len(p["columns"]) for p in f["panels"])

    shares, load = [[] for _ in range(n)], [0] * n
    for f in sorted(figures, key=cost, reverse=True):
        k = load.index(min(load))
        shares[k].append(f)
        load[k] += cost(f)
    pids = []
    for share in shares[1:]:
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:
            signal.signal(signal.SIGTERM, signal.SIG_DFL)  # a worker just ends
            status = 1
            try:
                for fig_spec in share:
                    draw_figure(fig_spec, header, table, window)
                status = 0
            except SystemExit as e:
                print(e, file=sys.stderr)
            except Exception as e:  # noqa: BLE001: reported, the parent fails the run
                print(f"plot_timeseries: {type(e).__name__}: {e}", file=sys.stderr)
            finally:
                os._exit(status)
        pids.append(pid)
        WORKERS.append(pid)
    failed = False
    try:
        for fig_spec in shares[0]:
            draw_figure(fig_spec, header, table, window)
    finally:
        for pid in pids:
            _, status = os.waitpid(pid, 0)
            failed |= not (os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0)
    if failed:
        sys.exit("plot_timeseries: a plotting worker failed (its message is above)")


def warm_up():
    """Draws a throw-away figure into memory: the first figure of a process pays for loading
    the fonts, the text layout and the PNG writer, and this is done while the run computes."""
    import io
    fig, ax = plt.subplots(2, 1, figsize=(3, 2))
    ax[0].plot([0.0, 1.0], [0.0, 1.0], "--", label="warm-up")
    ax[0].legend(fontsize=7)
    ax[1].boxplot([[0.0, 1.0, 2.0]], vert=False)
    ax[1].set_xlabel("t [s]")
    fig.suptitle("warm-up")
    fig.tight_layout()
    fig.savefig(io.BytesIO(), format="png", dpi=110)
    plt.close(fig)


WORKERS = []  # the forked workers' pids, for on_terminate


def on_terminate(signum, _frame):
    """antsm ends the plotter's process group on a signal (the workers get it too and die at
    once): the plotter reaps every worker before it exits, so none outlives it."""
    for pid in WORKERS:
        try:
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
        except (ProcessLookupError, ChildProcessError):
            pass  # already reaped by draw_all
    os._exit(128 + signum)


def main():
    signal.signal(signal.SIGTERM, on_terminate)
    ap = argparse.ArgumentParser()
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--job", help="the plot job (JSON) of one run")
    src.add_argument("--job-from-stdin", action="store_true",
                     help="read the job's path from the first line of stdin (none: exit 0)")
    args = ap.parse_args()
    path = args.job
    if args.job_from_stdin:
        warm_up()
        path = sys.stdin.readline().strip()
        if not path:
            return
    with open(path) as f:
        job = json.load(f)
    header, table = read_csv(job["csv"])
    check_job(job, header)
    window = [float(v) for v in job["window"]]
    draw_all(job["figures"], header, table, window)


if __name__ == "__main__":
    main()
