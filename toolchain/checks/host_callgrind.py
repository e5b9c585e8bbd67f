#!/usr/bin/env python3
"""Host instruction counts (callgrind) and wall time of the control steps.

Runs the host program of the timing campaign (tests/target/host_step_counts.cpp, the same
inputs as the Cortex-M7 image): once natively for the mean ns per step (the lowest of five
campaigns: a shared machine only adds time), then once per step
under `valgrind --tool=callgrind --toggle-collect=antsm_counted_step*`, which counts only the
measured periods; instructions per step = collected Ir / periods (a mean: callgrind has no
per-call maximum). Counts are deterministic for a given binary, so the budgets of
budgets.toml [host_instructions] (first measurement + 20 %) catch regressions without QEMU.

Usage: host_callgrind.py --program PATH --out-dir DIR [--budgets FILE] [--json OUT]
"""
import argparse
import json
import pathlib
import re
import subprocess
import sys
import tomllib


def main():
    here = pathlib.Path(__file__).resolve().parent
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--program", required=True)
    ap.add_argument("--out-dir", required=True)
    ap.add_argument("--budgets", default=str(here / "budgets.toml"))
    ap.add_argument("--json")
    a = ap.parse_args()
    with open(a.budgets, "rb") as f:
        budgets = tomllib.load(f).get("host_instructions", {})
    out_dir = pathlib.Path(a.out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    timing = subprocess.run([a.program, "time"], capture_output=True, text=True, check=True).stdout
    steps = {}
    for m in re.finditer(r"^step (\S+) host_ns (\d+) periods (\d+)$", timing, re.M):
        steps[m.group(1)] = {"host_ns": int(m.group(2)), "periods": int(m.group(3))}
    ok = True
    print("host instructions per step (callgrind, mean over the campaign) and wall time")
    print(f"  {'step':<14} {'instructions':>12} {'ns':>7} {'budget':>8}")
    for name, s in steps.items():
        cg = out_dir / f"callgrind.{name}.out"
        cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={cg}",
               "--toggle-collect=antsm_counted_step*", a.program, "count", name]
        p = subprocess.run(cmd, capture_output=True, text=True)
        total = re.search(r"^(?:summary|totals): (\d+)", cg.read_text() if cg.exists() else "",
                          re.M)
        if p.returncode != 0 or not total:
            print(p.stderr, file=sys.stderr)
            print(f"host_callgrind: {' '.join(cmd)} exited {p.returncode} without a total",
                  file=sys.stderr)
            return 1
        s["instructions"] = int(total.group(1)) // s["periods"]
        s["command"] = " ".join(cmd)
        budget = budgets.get(name)
        status = "-"
        if budget is not None:
            status = "ok" if s["instructions"] <= budget else "OVER BUDGET"
            if s["instructions"] > budget:
                ok = False
                print(f"host_callgrind: {name} takes {s['instructions']} host instructions "
                      f"per step, budget {budget} ({a.budgets})", file=sys.stderr)
        print(f"  {name:<14} {s['instructions']:>12} {s['host_ns']:>7} {budget or '-':>8} {status}")
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps({"steps": steps}, indent=1))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
