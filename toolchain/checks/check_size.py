#!/usr/bin/env python3
"""Flash and RAM of a Cortex-M image from arm-none-eabi-size, against its budget.

flash = every allocated section stored in flash: .vectors, .text (code and constants),
        .ARM.extab/.ARM.exidx, .preinit_array/.init_array, and the load image of .data;
ram   = .stack (reserved) + .data + .bss.
Budgets: toolchain/checks/budgets.toml, [size.<image>] flash_bytes and ram_bytes.

Usage: check_size.py --elf IMG --image NAME [--size TOOL] [--budgets FILE] [--json OUT]
"""
import argparse
import json
import pathlib
import subprocess
import sys
import tomllib

FLASH = (".vectors", ".text", ".ARM.extab", ".ARM.exidx", ".preinit_array", ".init_array",
         ".data")
RAM = (".stack", ".data", ".bss")


def sections(size_tool, elf):
    out = subprocess.run([size_tool, "-A", "-d", elf], capture_output=True, text=True, check=True)
    result = {}
    for line in out.stdout.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0].startswith(".") and parts[1].isdigit():
            result[parts[0]] = int(parts[1])
    return result


def main():
    here = pathlib.Path(__file__).resolve().parent
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elf", required=True)
    ap.add_argument("--image", required=True, help="budget table name, e.g. arm-controller")
    ap.add_argument("--size", default="arm-none-eabi-size")
    ap.add_argument("--budgets", default=str(here / "budgets.toml"))
    ap.add_argument("--json")
    a = ap.parse_args()
    with open(a.budgets, "rb") as f:
        budgets = tomllib.load(f)
    budget = budgets.get("size", {}).get(a.image)
    if budget is None:
        print(f"check_size: no [size.{a.image}] table in {a.budgets}", file=sys.stderr)
        return 2
    s = sections(a.size, a.elf)
    flash = sum(s.get(k, 0) for k in FLASH)
    ram = sum(s.get(k, 0) for k in RAM)
    berkeley = subprocess.run([a.size, a.elf], capture_output=True, text=True, check=True).stdout
    print(berkeley.rstrip())
    # Berkeley columns: text (code, constants, vectors, init arrays), data, bss (with .stack).
    text, data, bss = (int(x) for x in berkeley.splitlines()[1].split()[:3])
    ok = True
    for what, value, limit in (("flash", flash, budget["flash_bytes"]),
                               ("ram", ram, budget["ram_bytes"])):
        status = "ok" if value <= limit else "OVER BUDGET"
        print(f"  {a.image} {what}: {value} B of a {limit} B budget ({100 * value / limit:.0f} %) {status}")
        if value > limit:
            print(f"check_size: {a.image} {what} is {value} B, budget {limit} B "
                  f"({a.budgets}); shrink the image or raise the budget with a reason",
                  file=sys.stderr)
            ok = False
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps({
            "image": a.image, "flash": flash, "ram": ram, "stack_reserved": s.get(".stack", 0),
            "text": text, "data": data, "bss": bss,
            "flash_budget": budget["flash_bytes"], "ram_budget": budget["ram_bytes"],
            "ok": ok}, indent=1))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
