#!/usr/bin/python3
"""Plots columns of an antsm time-series CSV into one PNG with stacked panels.

Usage: plot_timeseries.py CSV OUT.png --title TITLE --panel "Label [unit]:col1,col2" ...

Columns are matched exactly; the first CSV column is the time axis. The PNG is written to a
temporary file and renamed into place, so a failed run never leaves a half-written image.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        cols = [[] for _ in header]
        for line_no, row in enumerate(rows, start=2):
            if len(row) != len(header):
                sys.exit(f"{path}:{line_no}: expected {len(header)} values, found {len(row)}")
            for i, v in enumerate(row):
                cols[i].append(float(v))
    return header, cols


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("csv")
    ap.add_argument("out")
    ap.add_argument("--title", default="")
    ap.add_argument("--panel", action="append", required=True,
                    help='"Label:col1,col2" (repeatable)')
    args = ap.parse_args()

    header, cols = read_csv(args.csv)
    index = {name: i for i, name in enumerate(header)}
    panels = []
    for spec in args.panel:
        label, _, names = spec.rpartition(":")
        wanted = [n for n in names.split(",") if n]
        missing = [n for n in wanted if n not in index]
        if missing:
            sys.exit(f"plot_timeseries: panel '{label}': no column(s) {', '.join(missing)} in {args.csv}")
        panels.append((label, wanted))

    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(9, 2.4 * len(panels) + 0.6),
                             squeeze=False)
    t = cols[0]
    for ax, (label, names) in zip(axes[:, 0], panels):
        for n in names:
            style = "--" if "ref" in n else "-"
            ax.plot(t, cols[index[n]], style, linewidth=1.0, label=n)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=7, ncol=min(len(names), 6))
    axes[-1, 0].set_xlabel(header[0])
    if args.title:
        fig.suptitle(args.title)
    fig.tight_layout()
    tmp = args.out + f".tmp.{os.getpid()}.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, args.out)


if __name__ == "__main__":
    main()
