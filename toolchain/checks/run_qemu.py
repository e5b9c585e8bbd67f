#!/usr/bin/env python3
"""Runs a target image under QEMU (the flash-equivalent of the mps2 boards) and checks it.

  qemu-system-arm -M <machine> -nographic -monitor none -serial none
                  -semihosting-config enable=on,target=native -icount shift=0 -kernel <elf>

The image prints over semihosting and ends with SYS_EXIT_EXTENDED; its exit status is the
result (0 pass; 3 a fault reported by the fault handler). With --stack-json (the output of
check_stack.py for the same image) the stack high-water mark the image measured (painted
stack) must not exceed the static bound: a bound below a measurement would be wrong. With
--period-budget NAME (an arm-controller image) the worst control period the image reports
("control period (...): worst N instructions") must fit its share of the 1 kHz period,
[timing.image_budget_percent] NAME of budgets.toml, at [timing]'s clock and cycles per
instruction; --json writes that figure.

Usage: run_qemu.py --machine M --elf IMG [--stack-json FILE] [--period-budget NAME]
                   [--json FILE] [--timeout S] [--log FILE]
"""
import argparse
import json
import pathlib
import re
import subprocess
import sys
import tomllib


def check_period(out, name, budgets_file, json_file):
    """The worst control period the image printed against its budget; True if within it."""
    m = re.search(r"control period \([^)]*\): worst (\d+) instructions, mean (\d+)", out)
    if not m:
        print("run_qemu: the image printed no control-period instruction count", file=sys.stderr)
        return False
    with open(budgets_file, "rb") as f:
        budgets = tomllib.load(f)
    timing = budgets["timing"]
    budget = timing.get("image_budget_percent", {}).get(name)
    if budget is None:
        print(f"run_qemu: no [timing.image_budget_percent] {name} in {budgets_file}", file=sys.stderr)
        return False
    worst, mean = int(m.group(1)), int(m.group(2))
    cycles_per_period = timing["clock_hz"] / timing["period_hz"]
    share = 100.0 * worst * timing["cycles_per_instruction"] / cycles_per_period
    ok = share <= budget
    print(f"control period: worst {worst} instructions = {share:.2f} % of a 1 kHz period at "
          f"{timing['clock_hz'] / 1e6:.0f} MHz ({timing['cycles_per_instruction']} cycles per "
          f"instruction); budget {budget} % {'ok' if ok else 'OVER BUDGET'}")
    if json_file:
        pathlib.Path(json_file).write_text(json.dumps(
            {"image": name, "worst": worst, "mean": mean, "share_percent": share,
             "budget_percent": budget}, indent=1) + "\n")
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--machine", required=True, choices=["mps2-an500", "mps2-an386"])
    ap.add_argument("--elf", required=True)
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--stack-json")
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--log")
    ap.add_argument("--period-budget")
    ap.add_argument("--budgets", default=str(pathlib.Path(__file__).resolve().parent / "budgets.toml"))
    ap.add_argument("--json")
    a = ap.parse_args()
    cmd = [a.qemu, "-M", a.machine, "-nographic", "-monitor", "none", "-serial", "none",
           "-semihosting-config", "enable=on,target=native", "-icount", "shift=0",
           "-kernel", a.elf]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=a.timeout)
    except subprocess.TimeoutExpired:
        print(f"run_qemu: {a.elf} did not exit within {a.timeout} s (a hang or a lost "
              "semihosting exit)", file=sys.stderr)
        return 1
    out = p.stdout + p.stderr
    sys.stdout.write(out)
    if a.log:
        pathlib.Path(a.log).write_text(f"$ {' '.join(cmd)}\n{out}exit {p.returncode}\n")
    ok = p.returncode == 0
    if not ok:
        meaning = {3: "a fault (see the FAULT report above)", 4: "abort()"}.get(
            p.returncode, "a failed check")
        print(f"run_qemu: {pathlib.Path(a.elf).name} exited {p.returncode}, expected 0: "
              f"{meaning}", file=sys.stderr)
    hw = re.search(r"stack high-water (\d+)", out)
    if a.stack_json and hw:
        bound = json.loads(pathlib.Path(a.stack_json).read_text())["total"]
        if int(hw.group(1)) > bound:
            print(f"run_qemu: measured stack high-water {hw.group(1)} B exceeds the static "
                  f"bound {bound} B of {a.stack_json}: the stack analysis missed a path",
                  file=sys.stderr)
            ok = False
        else:
            print(f"stack: measured high-water {hw.group(1)} B <= static bound {bound} B")
    if a.period_budget:
        ok = check_period(out, a.period_budget, a.budgets, a.json) and ok
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
