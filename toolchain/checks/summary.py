#!/usr/bin/env python3
"""The summary table of the target checks, from the JSON files the checks wrote.

Usage: summary.py DIR   (DIR holds size.*.json, stack.*.json, period.*.json, wcet.json,
                        host.json)
"""
import json
import pathlib
import re
import sys

# The function of each step in the timing image (templates stripped), for its stack bound.
STEP_FUNCTIONS = {
    "ntsm": "antsm::control::Ntsm<>::step(",
    "adaptive_ntsm": "antsm::control::AdaptiveNtsm<>::step(",
    "teleop_master": "antsm::control::teleop::MasterAdaptiveNtsm<>::step(",
    "teleop_slave": "antsm::control::teleop::SlaveAdaptiveNtsm<>::step(",
    "ukf": "antsm::estimation::JointStateEstimator<>::step(",
}


def strip_templates(name):
    while re.search(r"<[^<>]*>", name):
        name = re.sub(r"<[^<>]*>", "\0", name)
    return name.replace("\0", "<>")


def step_stacks(stack_json):
    out = {}
    for full, bound in (stack_json or {}).get("functions", {}).items():
        for step, prefix in STEP_FUNCTIONS.items():
            if strip_templates(full).startswith(prefix):
                out[step] = max(out.get(step, 0), bound)
    return out


def load(d, name):
    p = d / name
    return json.loads(p.read_text()) if p.exists() else None


def main():
    d = pathlib.Path(sys.argv[1])
    wcet, host = load(d, "wcet.json"), load(d, "host.json")
    stacks = step_stacks(load(d, "stack.m7-step-timing.json"))
    print("Control steps (M7: worst over the campaign, QEMU -icount shift=0; host: callgrind "
          "mean; stack: the step's worst case on the M7)")
    print(f"  {'step':<14} {'host ns':>8} {'host instr':>10} {'M7 instr':>9} {'1 kHz @480MHz':>14} {'budget':>7} {'stack B':>8}")
    names = list((wcet or {}).get("steps", {})) or list((host or {}).get("steps", {}))
    for n in names:
        w = (wcet or {}).get("steps", {}).get(n, {})
        h = (host or {}).get("steps", {}).get(n, {})
        share = f"{w['share_percent']:.2f} %" if "share_percent" in w else "-"
        budget = f"{w['budget_percent']:.1f} %" if w.get("budget_percent") is not None else "-"
        print(f"  {n:<14} {h.get('host_ns', '-'):>8} {h.get('instructions', '-'):>10} "
              f"{w.get('worst', '-'):>9} {share:>14} {budget:>7} {stacks.get(n, '-'):>8}")
    periods = [json.loads(p.read_text()) for p in sorted(d.glob("period.*.json"))]
    if periods:
        print("Arm-controller images: the control period (packets in, node + role, packets out), "
              "worst over the self-test, QEMU -icount shift=0")
        print(f"  {'image':<30} {'worst instr':>11} {'mean instr':>10} {'1 kHz @480MHz':>14} {'budget':>7}")
        for p in periods:
            print(f"  {p['image']:<30} {p['worst']:>11} {p['mean']:>10} {p['share_percent']:>12.2f} % "
                  f"{p['budget_percent']:>5.1f} %")
    print("Images (flash, RAM incl. reserved stack, worst-case stack)")
    print(f"  {'image':<30} {'flash B':>8} {'budget':>8} {'RAM B':>8} {'budget':>8} {'stack B':>8} {'reserved':>8}")
    for s in sorted(d.glob("size.*.json")):
        z = json.loads(s.read_text())
        st = load(d, f"stack.{z['image']}.json") or {}
        print(f"  {z['image']:<30} {z['flash']:>8} {z['flash_budget']:>8} {z['ram']:>8} "
              f"{z['ram_budget']:>8} {st.get('total', '-'):>8} {st.get('budget', '-'):>8}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
