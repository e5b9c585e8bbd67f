#!/usr/bin/env python3
"""The antsm tool's surface for people and scripts (README, "The antsm tool"): --version,
the exit codes, --json and --quiet, and `list` wrapping its titles instead of cutting them.

Usage: check_cli.py ANTSM"""
import json
import os
import re
import subprocess
import sys
import tempfile

ANTSM = sys.argv[1]
SHORT = ["--set", "scenario.duration_s=0.3", "--set", "output.metrics_from_s=0.1", "--no-plots"]
failures = []


def antsm(*args, env=None):
    run_env = dict(os.environ, **(env or {}))
    return subprocess.run([ANTSM, *args], capture_output=True, text=True, env=run_env,
                          timeout=120, check=False)


def expect(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


# --version: the version of CMake's project() and the git revision.
v = antsm("--version")
expect(v.returncode == 0 and re.fullmatch(r"antsm \d+\.\d+\.\d+ \(git [^)]+\)\n", v.stdout),
       f"--version printed {v.stdout!r} (exit {v.returncode})")

# Exit code 2: a bad option, a missing argument, an unknown scenario, a misspelled key.
for args, needle in [(["run", "--no-such-option", "x"], "--no-such-option"),
                     (["run"], "scenario"),
                     (["check", "no-such-scenario"], "no-such-scenario"),
                     (["check", "omni-network-pd", "--set", "controller.kpp=1"], "controller.kpp")]:
    r = antsm(*args)
    expect(r.returncode == 2, f"antsm {' '.join(args)}: exit {r.returncode}, expected 2")
    expect(needle in r.stderr, f"antsm {' '.join(args)}: stderr does not name {needle!r}: {r.stderr!r}")

# --json on an error: one object with the message and the code, on standard output.
r = antsm("--json", "check", "no-such-scenario")
try:
    obj = json.loads(r.stdout)
    expect(obj.get("exit_code") == 2 and "no-such-scenario" in obj.get("error", ""),
           f"--json error object {obj}")
except json.JSONDecodeError:
    expect(False, f"--json error output is not JSON: {r.stdout!r}")

with tempfile.TemporaryDirectory() as tmp:
    # --json run: the run's figures; the files it names exist.
    out = os.path.join(tmp, "run")
    r = antsm("run", "omni-network-pd", *SHORT, "--out", out, "--json")
    expect(r.returncode == 0, f"--json run: exit {r.returncode}: {r.stderr}")
    obj = json.loads(r.stdout)
    expect(obj["command"] == "run" and obj["exit_code"] == 0 and obj["out"] == out,
           f"--json run object {obj}")
    expect(abs(obj["simulated_s"] - 0.3) < 1e-9, f"simulated_s {obj['simulated_s']}")
    names = [a["name"] for a in obj["agents"]]
    expect(names == ["F1", "F2", "F3", "F4"], f"agents {names}")
    with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    f1 = next(a for a in summary["agents"] if a["name"] == "F1") if isinstance(
        summary["agents"], list) else summary["agents"]["F1"]
    expect(obj["agents"][0]["error_m"]["mean"] == f1["error_m"]["mean"],
           "--json run: F1's error mean differs from summary.json")
    expect(os.path.isfile(obj["report"]), f"--json run: no report at {obj['report']}")

    # --quiet: nothing on standard output, the same files.
    out_q = os.path.join(tmp, "quiet")
    r = antsm("-q", "run", "omni-network-pd", *SHORT, "--out", out_q)
    expect(r.returncode == 0 and r.stdout == "" and r.stderr == "",
           f"--quiet run printed {r.stdout!r} {r.stderr!r} (exit {r.returncode})")
    expect(sorted(os.listdir(out_q)) == sorted(os.listdir(out)),
           "--quiet run wrote other files than the same run without it")

    # --json check and sweep.
    r = antsm("check", "ch6-bilateral", "--json")
    obj = json.loads(r.stdout)
    expect(r.returncode == 0 and obj["scenario"] == "ch6-bilateral" and obj["arms"] == 2,
           f"--json check object {obj}")
    r = antsm("--json", "sweep", "omni-network-pd", *SHORT[:4], "--vary",
              "network.delay.mean_s=0.01,0.02", "--jobs", "2", "--out", os.path.join(tmp, "sw"))
    obj = json.loads(r.stdout)
    expect(r.returncode == 0 and obj["failed"] == 0 and os.path.isfile(obj["table_csv"]),
           f"--json sweep object {obj} (exit {r.returncode}, {r.stderr})")

# list: every line within $COLUMNS, every title complete (its words, in order, across lines).
for width in (60, 100):
    r = antsm("list", env={"COLUMNS": str(width)})
    lines = r.stdout.splitlines()
    expect(r.returncode == 0 and all(len(line) <= width for line in lines),
           f"list at COLUMNS={width}: a line is wider: {max(map(len, lines))}")
    listed = json.loads(antsm("list", "--json").stdout)["scenarios"]
    text = " ".join(" ".join(line.split()) for line in lines)
    for s in listed:
        expect(f"{s['name']} {s['title']}" in text,
               f"list at COLUMNS={width}: the title of {s['name']} is cut or missing")
        expect(not s["title"].endswith((" on", " the", " of", " a", " by", ",")),
               f"{s['name']}: the title stops mid-phrase: {s['title']!r}")

if failures:
    sys.exit(f"check_cli: {len(failures)} failure(s)")
print("check_cli: ok")
