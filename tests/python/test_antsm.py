"""The Python module `antsm` (sil/python) against the antsm CLI.

Run by ctest (tests/python/CMakeLists.txt) with the module's folder on PYTHONPATH, the CLI in
ANTSM_CLI and the CMake project version in ANTSM_PROJECT_VERSION. The CLI and the module run
in the same working directory, so both resolve a bundled name to the same path, which the
messages and summary.json name.
"""

import csv
import json
import math
import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import antsm

CLI = os.environ["ANTSM_CLI"]

# A short run of the harness demo: 0.5 s of four Omnis on CAN nodes (about 0.05 s of wall time).
SCENARIO = "omni-network-pd"
SHORT = ["scenario.duration_s=0.5", "output.metrics_from_s=0.25"]
# The summary figures that depend on the wall clock, not on the run.
WALL_CLOCK = {("run", "wall_s"), ("run", "realtime_factor")}


def cli(*args, check=True):
    """Runs the antsm CLI; returns the finished process (text output)."""
    done = subprocess.run([CLI, *args], capture_output=True, text=True, check=False)
    if check:
        assert done.returncode == 0, done.stderr
    return done


def cli_error(*args):
    """The message the CLI prints for a failed command: its stderr after 'antsm: '."""
    done = cli(*args, check=False)
    assert done.returncode != 0, (done.returncode, done.stdout, done.stderr)
    line = done.stderr.strip()
    assert line.startswith("antsm: "), line
    return line[len("antsm: "):]


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(v) for v in row] for row in rows[1:]]


def without_wall_clock(summary):
    s = json.loads(json.dumps(summary))
    for section, key in WALL_CLOCK:
        s[section].pop(key)
    return s


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The short run by the CLI (--no-plots) and by the module (out=), each with its folder."""
    base = tmp_path_factory.mktemp("runs")
    cli("run", SCENARIO, *[a for s in SHORT for a in ("--set", s)], "--out",
        str(base / "cli"), "--no-plots")
    run = antsm.run(SCENARIO, overrides=SHORT, out=base / "py")
    return run, base / "cli", base / "py"


def test_version_and_docstrings():
    assert antsm.__version__ == os.environ["ANTSM_PROJECT_VERSION"]
    for obj in (antsm, antsm.run, antsm.load, antsm.loads, antsm.Run, antsm.Scenario):
        assert obj.__doc__ and obj.__doc__.strip(), obj
    assert issubclass(antsm.ScenarioError, ValueError)


def test_timeseries_equals_the_cli_csv(runs):
    run, cli_dir, _ = runs
    header, rows = read_csv(cli_dir / "timeseries.csv")
    assert run.columns == header
    assert list(run.timeseries) == header  # column order preserved
    assert len(rows) == 251  # 0.5 s at record_period_s = 0.002, both ends
    for c, name in enumerate(header):
        a = run.timeseries[name]
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.ndim == 1
        assert len(a) == len(rows)
        expected = np.array([row[c] for row in rows])
        # Bit for bit: the CSV holds the shortest text that reads back to the same double.
        assert np.array_equal(a, expected, equal_nan=True), name
        assert np.array_equal(run[name], a, equal_nan=True)
    assert run.data.shape == (len(rows), len(header))
    assert np.array_equal(run.data[:, 0], run.timeseries["t_s"])
    assert not run.timeseries["t_s"].flags.writeable
    with pytest.raises(KeyError):
        run["no_such_column"]


def test_run_folder_equals_the_cli_folder(runs):
    _, cli_dir, py_dir = runs
    files = sorted(p.name for p in cli_dir.iterdir())
    assert {"report.md", "summary.json", "timeseries.csv"} <= set(files)
    assert sorted(p.name for p in py_dir.iterdir()) == files  # and no plots: default off
    assert not any(f.endswith(".png") for f in files)
    assert (py_dir / "timeseries.csv").read_bytes() == (cli_dir / "timeseries.csv").read_bytes()
    py_summary = json.loads((py_dir / "summary.json").read_text(encoding="utf-8"))
    cli_summary = json.loads((cli_dir / "summary.json").read_text(encoding="utf-8"))
    assert without_wall_clock(py_summary) == without_wall_clock(cli_summary)


def test_write_replaces_an_earlier_run_whole_and_refuses_other_folders(runs, tmp_path):
    run, _, _ = runs
    earlier = tmp_path / "earlier"
    earlier.mkdir()
    (earlier / "summary.json").write_text("old\n")
    (earlier / "stale.png").write_text("old\n")
    run.write(earlier)
    assert not (earlier / "stale.png").exists()
    assert (earlier / "summary.json").read_text() != "old\n"
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("mine\n")
    with pytest.raises(RuntimeError, match="not an earlier run's"):
        run.write(mine)
    assert [p.name for p in mine.iterdir()] == ["notes.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["earlier", "mine"]  # no temporaries


def test_summary_equals_summary_json(runs):
    run, cli_dir, py_dir = runs
    # The module's own folder holds the same run: every figure equal, wall clock included.
    assert run.summary == json.loads((py_dir / "summary.json").read_text(encoding="utf-8"))
    cli_summary = json.loads((cli_dir / "summary.json").read_text(encoding="utf-8"))
    assert without_wall_clock(run.summary) == without_wall_clock(cli_summary)
    assert run.summary["run"]["wall_s"] == run.wall_s
    assert run.summary["run"]["simulated_s"] == run.simulated_s
    assert run.summary["run"]["control_steps"] == run.control_steps == 501
    assert run.wall_s > 0 and math.isclose(run.simulated_s, 0.5, rel_tol=1e-9)
    assert not run.diverged


def test_flat_values_equal_summary_json(runs):
    run, cli_dir, _ = runs
    cli_summary = json.loads((cli_dir / "summary.json").read_text(encoding="utf-8"))
    v = run.values
    assert set(run.scenario.arms) == {"F1", "F2", "F3", "F4"}
    for arm in run.scenario.arms:
        agent = cli_summary["agents"][arm]
        for stat in ("mean", "median", "q1", "q3", "iqr", "min", "max", "stddev"):
            assert v[f"agents.{arm}.error.{stat}"] == agent["error_m"][stat], (arm, stat)
        assert v[f"agents.{arm}.error.outliers"] == agent["error_m"]["outliers"]
        assert v[f"agents.{arm}.error.final"] == agent["final_error_m"]
        assert v[f"agents.{arm}.lag_s"] == agent["lag_s"]
        assert v[f"agents.{arm}.bus.load"] == agent["can_bus"]["load"]
    for link, figures in cli_summary["links"].items():
        assert v[f"links.{link}.loss_rate"] == figures["loss_rate"]
        assert v[f"links.{link}.mean_delay_s"] == figures["delay_mean_s"]


def test_bad_key_raises_the_cli_message(tmp_path):
    bad = "controller.kpp=1"
    message = cli_error("run", SCENARIO, "--set", bad, "--out", str(tmp_path / "cli"))
    assert "unknown key controller.kpp" in message
    with pytest.raises(antsm.ScenarioError) as e:
        antsm.run(SCENARIO, overrides=[bad], out=tmp_path / "py")
    assert str(e.value) == message
    assert isinstance(e.value, ValueError)
    with pytest.raises(antsm.ScenarioError) as e:
        antsm.load(SCENARIO, overrides=bad)
    assert str(e.value) == message
    assert not (tmp_path / "py").exists()


def test_other_scenario_errors_carry_the_cli_message(tmp_path):
    message = cli_error("check", "no-such-scenario")
    with pytest.raises(antsm.ScenarioError, match="no bundled scenario") as e:
        antsm.load("no-such-scenario")
    assert str(e.value) == message
    message = cli_error("run", "ch4-effects", "--case", "no such case")
    with pytest.raises(antsm.ScenarioError) as e:
        antsm.run("ch4-effects", case="no such case")
    assert str(e.value) == message
    # A TOML syntax error: the file's by the CLI and load(); the same text by loads(name=).
    path = tmp_path / "broken.toml"
    text = '[scenario]\nname = "broken\n'
    path.write_text(text, encoding="utf-8")
    message = cli_error("check", str(path))
    with pytest.raises(antsm.ScenarioError) as e:
        antsm.load(path)
    assert str(e.value) == message
    with pytest.raises(antsm.ScenarioError) as e:
        antsm.loads(text, name=str(path))
    assert str(e.value) == message
    with pytest.raises(antsm.ScenarioError, match=r"^<string>:2:"):
        antsm.loads(text)


def test_overrides_apply():
    sc = antsm.load(SCENARIO, overrides=SHORT + ["network.delay.mean_s=0.01", "scenario.seed=3"])
    assert sc.duration_s == 0.5 and sc.seed == 3
    assert sc.overrides == SHORT + ["network.delay.mean_s=0.01", "scenario.seed=3"]
    base = antsm.run(SCENARIO, overrides=SHORT)
    run = sc.run()
    assert run.summary["scenario"]["overrides"] == sc.overrides
    assert run.summary["scenario"]["seed"] == 3
    delays = [link["delay_mean_s"] for link in run.summary["links"].values()]
    assert all(0.005 <= d <= 0.015 for d in delays), delays  # 10 ms +- 5 ms, was 30 ms
    assert not np.array_equal(run.timeseries["F3_x"], base.timeseries["F3_x"])
    # Overrides on top of a loaded scenario come after its own, as repeated --set do.
    again = antsm.run(sc, overrides="network.delay.mean_s=0.03")
    assert again.scenario.overrides == sc.overrides + ["network.delay.mean_s=0.03"]


def test_toml_string_loader_equals_the_file():
    sc = antsm.load(SCENARIO, overrides=SHORT)
    with open(sc.file, encoding="utf-8") as f:
        text = f.read()
    from_text = antsm.loads(text, overrides=SHORT)
    assert from_text.name == sc.name and from_text.file == "<string>"
    a, b = sc.run(), from_text.run()
    assert a.columns == b.columns
    assert np.array_equal(a.data, b.data, equal_nan=True)
    named = antsm.loads(text, overrides=SHORT, name=sc.file)
    assert without_wall_clock(named.run().summary) == without_wall_clock(a.summary)


def test_progress_and_the_gil_is_released():
    fractions = []
    holder = {}

    def work():
        holder["run"] = antsm.run(SCENARIO, overrides=["scenario.duration_s=10",
                                                       "output.metrics_from_s=1"],
                                  progress=fractions.append)

    worker = threading.Thread(target=work)
    ticks = 0
    start = time.monotonic()
    worker.start()
    while worker.is_alive():
        time.sleep(0.005)  # this thread gets the GIL back only while the run has released it
        ticks += 1
    elapsed = time.monotonic() - start
    run = holder["run"]
    assert run.wall_s > 0.1, "the run is too short to tell"
    # Held for the whole run, the GIL would give this thread a tick or two; released, about one
    # tick per 5 ms (fewer on a loaded machine).
    assert ticks >= max(5, 0.2 * run.wall_s / 0.005), (ticks, run.wall_s, elapsed)
    assert fractions and fractions[-1] == 1.0
    assert fractions == sorted(fractions)


def test_an_exception_in_progress_or_ctrl_c_stops_the_run():
    def stop(fraction):
        raise RuntimeError(f"stop at {fraction}")

    long_run = ["scenario.duration_s=100", "output.metrics_from_s=1"]  # about 7 s of wall time
    start = time.monotonic()
    with pytest.raises(RuntimeError, match="^stop at "):
        antsm.run(SCENARIO, overrides=long_run, progress=stop)
    assert time.monotonic() - start < 3
    # SIGINT in a child Python (here it would stop pytest itself if it came between runs).
    script = (
        "import os, signal, sys, threading, time, antsm\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT)).start()\n"
        "start = time.monotonic()\n"
        "try:\n"
        f"    antsm.run({SCENARIO!r}, overrides={long_run!r})\n"
        "except KeyboardInterrupt:\n"
        "    print(f'interrupted {time.monotonic() - start:.2f}')\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          check=False, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("interrupted "), (done.stdout, done.stderr)
    assert float(done.stdout.split()[1]) < 3


def test_list_scenarios_matches_the_cli():
    listed = antsm.list_scenarios()
    assert SCENARIO in listed and "ch4-effects" in listed
    # `antsm list`: a name, then its title wrapped onto indented lines.
    entries = []
    for line in cli("list").stdout.splitlines():
        if line.startswith(" "):
            entries[-1][1].append(line.strip())
        else:
            name, _, first = line.partition(" ")
            entries.append((name, [first.strip()] if first.strip() else []))
    assert [name for name, _ in entries] == list(listed)
    for (_, words), title in zip(entries, listed.values()):
        assert " ".join(words) == " ".join(title.split())


def test_thesis_table_4_2_cell():
    """Table 4.2, T = 0.05 s: mean error of the three followers (pooled), thesis 5.902e-5 m.

    The full 40 s run of the case (about 2 s of wall time in a release build), as the README
    example does it; the scenario spec (tests/scenarios/spec_ch4.cpp) allows a factor of two.
    """
    sc = antsm.load("ch4-effects")
    cell = next(c for c in sc.cases if c["name"] == "T = 0.05 s")
    assert cell["group"] == "Table 4.2: network delay"
    thesis = next(r["value"] for r in cell["references"] if r["metric"] == "error.mean")
    assert thesis == 5.902e-5
    run = sc.case("T = 0.05 s").run()
    assert run.scenario.overrides == ["network.delay.mean_s=0.05"]
    ours = run.values["agents.all.error.mean"]
    assert 0.5 * thesis <= ours <= 2.0 * thesis, ours
    assert not run.diverged
