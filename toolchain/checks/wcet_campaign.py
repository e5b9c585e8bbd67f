#!/usr/bin/env python3
"""Instructions per control step on the Cortex-M7 model under QEMU, against the budgets.

Runs the timing image (tests/target/step_timing_main.cpp, campaign in
tests/target/step_campaign.hpp) with
  qemu-system-arm -M mps2-an500 -icount shift=0 -semihosting-config enable=on,target=native
and reads, per step, the worst and mean instruction count over the randomised campaign.
QEMU counts instructions, not cycles: the share of the period is
  worst instructions x cycles_per_instruction / (clock_hz / period_hz)
with the assumed cycles per instruction of budgets.toml [timing]. A cycle-accurate WCET
needs the hardware (DWT CYCCNT, see toolchain/mps2/cycle_counter.hpp) or a static analyser.

Usage: wcet_campaign.py --elf IMG [--qemu TOOL] [--budgets FILE] [--json OUT]
"""
import argparse
import json
import pathlib
import re
import subprocess
import sys
import tomllib

LINE = re.compile(r"^step (\S+) worst (\d+) mean (\d+) periods (\d+)$")
CALIBRATION = re.compile(r"^calibration (\d+) measured (\d+)$", re.M)
# SysTick resolution (40 instructions at 25 MHz) on each of the two readings.
CALIBRATION_TOLERANCE = 80


def run_qemu(qemu, machine, elf, timeout_s):
    cmd = [qemu, "-M", machine, "-nographic", "-monitor", "none", "-serial", "none",
           "-semihosting-config", "enable=on,target=native", "-icount", "shift=0",
           "-kernel", elf]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s)
    return p.returncode, p.stdout + p.stderr, " ".join(cmd)


def main():
    here = pathlib.Path(__file__).resolve().parent
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elf", required=True)
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--budgets", default=str(here / "budgets.toml"))
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--stack-json", help="check_stack.py output for the same image: the "
                    "measured stack high-water must not exceed its static bound")
    ap.add_argument("--json")
    a = ap.parse_args()
    with open(a.budgets, "rb") as f:
        t = tomllib.load(f)["timing"]
    rc, out, cmd = run_qemu(a.qemu, "mps2-an500", a.elf, a.timeout)
    steps = {m.group(1): {"worst": int(m.group(2)), "mean": int(m.group(3)),
                          "periods": int(m.group(4))}
             for m in map(LINE.match, out.splitlines()) if m}
    if rc != 0 or not steps:
        print(out, file=sys.stderr)
        print(f"wcet_campaign: {cmd} exited {rc} with {len(steps)} step lines "
              "(expected exit 0 and one line per step)", file=sys.stderr)
        return 1
    cal = CALIBRATION.search(out)
    if not cal or abs(int(cal.group(2)) - int(cal.group(1))) > CALIBRATION_TOLERANCE:
        found = cal.group(0) if cal else "no calibration line"
        print(f"wcet_campaign: the instruction-count calibration failed ({found}); expected a "
              f"{cal.group(1) if cal else '?'}-instruction loop to measure within "
              f"+-{CALIBRATION_TOLERANCE}: is -icount shift=0 in effect?", file=sys.stderr)
        return 1
    print(f"calibration: a {cal.group(1)}-instruction loop measured {cal.group(2)}")
    cycles_per_period = t["clock_hz"] / t["period_hz"]
    cpi = t["cycles_per_instruction"]
    ok = True
    print(f"M7 instructions per step (QEMU -icount shift=0, worst over the campaign); share of "
          f"a {t['period_hz']} Hz period at {t['clock_hz'] / 1e6:.0f} MHz with {cpi} cycles "
          f"per instruction")
    print(f"  {'step':<14} {'worst':>8} {'mean':>8} {'share':>7} {'budget':>7}")
    for name, s in steps.items():
        s["share_percent"] = 100.0 * s["worst"] * cpi / cycles_per_period
        budget = t.get("budget_percent", {}).get(name)
        s["budget_percent"] = budget
        status = ""
        if budget is not None:
            s["ok"] = s["share_percent"] <= budget
            status = "ok" if s["ok"] else "OVER BUDGET"
            if not s["ok"]:
                ok = False
                print(f"wcet_campaign: {name} takes {s['worst']} instructions, "
                      f"{s['share_percent']:.2f} % of the period at {cpi} cycles per "
                      f"instruction; the budget is {budget} %", file=sys.stderr)
        b = f"{budget:.0f} %" if budget is not None else "-"
        print(f"  {name:<14} {s['worst']:>8} {s['mean']:>8} {s['share_percent']:>6.2f}% {b:>7} {status}")
    print("  QEMU counts instructions, not cycles: the shares assume the cycles per instruction "
          "above; a cycle-accurate WCET needs DWT CYCCNT on hardware or a static analyser")
    hw = re.search(r"stack high-water (\d+)", out)
    if a.stack_json and hw:
        bound = json.loads(pathlib.Path(a.stack_json).read_text())["total"]
        print(f"  stack: measured high-water {hw.group(1)} B, static bound {bound} B")
        if int(hw.group(1)) > bound:
            print(f"wcet_campaign: measured stack high-water {hw.group(1)} B exceeds the "
                  f"static bound {bound} B of {a.stack_json}", file=sys.stderr)
            ok = False
    for name in t.get("budget_percent", {}):
        if name not in steps:
            print(f"wcet_campaign: no measurement of budgeted step {name}", file=sys.stderr)
            ok = False
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps({"command": cmd, "steps": steps,
                                                    "cycles_per_instruction": cpi}, indent=1))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
