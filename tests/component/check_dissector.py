#!/usr/bin/env python3
"""scripts/antsm_pdo.lua, the Wireshark dissector of the project's PDOs, against the run
that made the capture: a short omni-network-pd run writes arm F1's bus as pcap (and, run
again, as a candump .log), tshark decodes the pcap with the dissector, and the values must
be the run's own (timeseries.csv):
  - every feedback TPDO (0x191-0x193) and command RPDO (0x201) is decoded, none malformed;
  - position 0x6064 of node 0x11 + k is joint k's angle of the CSV in encoder increments of
    the ideal encoder (2^24 per revolution, sil/sim/node_bus.hpp; the scenario has no
    [sensor] table), within half an increment, at one SYNC-to-row offset for all rows;
  - each commanded per-mille torque times one constant per joint (the rated torque 0x6076)
    is the CSV's torque, at one command-to-row offset, to rounding;
  - after the enable sequence every statusword decodes to Operation enabled and every
    controlword to Enable operation;
  - the alive counters (firmware/node/command_freshness.hpp) step by one from frame to
    frame: the controlword's bits 12-15 modulo 16, each board's statusword bits 14-15
    modulo 4;
  - the candump log has one line per pcap record with the same identifiers and data.
Usage: check_dissector.py ANTSM LUA_SCRIPT"""
import csv
import math
import os
import re
import subprocess
import sys
import tempfile

COUNTS_PER_RAD = 2**24 / (2 * math.pi)


def fail(msg):
    sys.exit(f"check_dissector: {msg}")


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        fail(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stdout}{r.stderr}")
    return r.stdout


def pcap_records(path):
    """(seconds, nanoseconds, COB-ID, data hex or 'R') of each LINKTYPE_CAN_SOCKETCAN record."""
    b = open(path, "rb").read()
    out = []
    at = 24
    while at + 16 <= len(b):
        sec, ns, incl = (int.from_bytes(b[at + k:at + k + 4], "little") for k in (0, 4, 8))
        rec = b[at + 16:at + 16 + incl]
        word = int.from_bytes(rec[0:4], "big")
        dlc = rec[4]
        cob = word & (0x1FFFFFFF if word & 0x80000000 else 0x7FF)
        data = "R" if word & 0x40000000 else rec[8:8 + dlc].hex().upper()
        out.append((sec, ns, cob, data))
        at += 16 + incl
    return out


def best_offset(score):
    """The offset in ms (0..20) of the smallest error, and that error."""
    return min(((score(o), o) for o in range(21)), key=lambda x: x[0])[::-1]


def main():
    if len(sys.argv) != 3:
        fail("usage: check_dissector.py ANTSM LUA_SCRIPT")
    antsm, lua = sys.argv[1], os.path.abspath(sys.argv[2])
    with tempfile.TemporaryDirectory() as tmp:
        base = [antsm, "run", "omni-network-pd", "--set", "scenario.duration_s=0.5", "--set",
                "output.metrics_from_s=0", "--no-plots"]
        run(base + ["--capture", f"{tmp}/bus.pcap", "--out", f"{tmp}/out"])
        run(base + ["--capture", f"{tmp}/bus.log", "--out", f"{tmp}/out-log"])
        fields = ["frame.time_epoch", "can.id", "antsm.kind", "antsm.node", "antsm.position",
                  "antsm.velocity", "antsm.statusword", "antsm.state", "antsm.torque0",
                  "antsm.torque1", "antsm.torque2", "antsm.controlword", "antsm.command",
                  "antsm.controlword.alive", "antsm.statusword.alive",
                  "_ws.malformed", "_ws.expert.message"]
        cmd = ["tshark", "-X", f"lua_script:{lua}", "-r", f"{tmp}/bus-F1.pcap", "-T", "fields",
               "-E", "separator=\t", "-E", "occurrence=f"]
        for f in fields:
            cmd += ["-e", f]
        out = run(cmd)
        decoded = [dict(zip(fields, line.split("\t"))) for line in out.splitlines()]
        series = list(csv.DictReader(open(f"{tmp}/out/timeseries.csv")))
        raw = pcap_records(f"{tmp}/bus-F1.pcap")
        log = open(f"{tmp}/bus-F1.log").read().splitlines()

    feedback = {}
    commands = {}
    for d in decoded:
        cob = int(d["can.id"])
        pdo = 0x181 <= cob <= 0x1FF or 0x201 <= cob <= 0x27F
        if not pdo:
            continue
        if d["antsm.kind"] == "" or d["_ws.expert.message"] or d["_ws.malformed"]:
            fail(f"COB-ID {cob:#x} at {d['frame.time_epoch']} s not decoded: {d}")
        ms = round(float(d["frame.time_epoch"]) * 1000 - 0.5)  # the period it belongs to
        if cob <= 0x1FF:
            feedback.setdefault(cob - 0x180, {})[ms] = d
        else:
            commands[ms] = d
    if sorted(feedback) != [0x11, 0x12, 0x13] or not commands:
        fail(f"expected feedback of nodes 0x11-0x13 and commands, got {sorted(feedback)}")

    def position_error(offset):
        worst = 0.0
        for k, node in enumerate((0x11, 0x12, 0x13)):
            for row in series:
                d = feedback[node].get(round(float(row["t_s"]) * 1000) + offset)
                if d is None:
                    return math.inf
                q = float(row[f"F1_q{k + 1}"])
                worst = max(worst, abs(int(d["antsm.position"]) - q * COUNTS_PER_RAD))
        return worst

    sync_offset, pos_err = best_offset(position_error)
    if pos_err > 0.5 + 1e-6:
        fail(f"positions: best offset {sync_offset} ms leaves {pos_err:.3f} increments (expected <= 0.5)")

    rated = []

    def torque_error(offset):
        worst = 0.0
        scale = []
        for k in range(3):
            pairs = []
            for row in series:
                d = commands.get(round(float(row["t_s"]) * 1000) + offset)
                if d is None:
                    return math.inf
                pairs.append((int(d[f"antsm.torque{k}"]), float(row[f"F1_tau{k + 1}"])))
            nonzero = [tau / pm * 1000 for pm, tau in pairs if pm != 0]
            if not nonzero:
                return math.inf
            c = sorted(nonzero)[len(nonzero) // 2] / 1000
            scale.append(c)
            worst = max(worst, max(abs(tau - pm * c) for pm, tau in pairs))
        rated[:] = scale
        return worst

    cmd_offset, tau_err = best_offset(torque_error)
    torque_error(cmd_offset)
    if tau_err > 1e-6:
        fail(f"torques: best offset {cmd_offset} ms leaves {tau_err:.3g} N m")

    for node, by_ms in feedback.items():
        for ms, d in by_ms.items():
            if ms >= sync_offset and d["antsm.state"] != "Operation enabled":
                fail(f"node {node:#x} at {ms} ms: statusword {d['antsm.statusword']} is {d['antsm.state']}")
    for ms, d in commands.items():
        if ms >= sync_offset and d["antsm.command"] != "Enable operation":
            fail(f"command at {ms} ms: controlword {d['antsm.controlword']} is {d['antsm.command']}")

    def alive_steps(by_ms, field, modulo):
        values = [int(by_ms[ms][field]) for ms in sorted(by_ms)]
        return {(b - a) % modulo for a, b in zip(values, values[1:])}

    if alive_steps(commands, "antsm.controlword.alive", 16) != {1}:
        fail(f"command alive counter steps {alive_steps(commands, 'antsm.controlword.alive', 16)}, "
             "expected 1 from each command to the next")
    for node, by_ms in feedback.items():
        if alive_steps(by_ms, "antsm.statusword.alive", 4) != {1}:
            fail(f"node {node:#x}: feedback alive counter steps "
                 f"{alive_steps(by_ms, 'antsm.statusword.alive', 4)}, expected 1")

    line = re.compile(r"^\((\d+)\.(\d{6})\) F1 ([0-9A-F]{3}|[0-9A-F]{8})#([0-9A-F]*|R)$")
    if len(log) != len(raw):
        fail(f"the candump log has {len(log)} lines, the pcap {len(raw)} records")
    for text, (sec, ns, cob, data) in zip(log, raw):
        m = line.match(text)
        same = m and int(m.group(1)) == sec and int(m.group(2)) == ns // 1000 and \
            int(m.group(3), 16) == cob and m.group(4) == data
        if not same:
            fail(f"candump line '{text}' is not the pcap record {sec}.{ns:09d} {cob:#x} {data}")

    n_fb = sum(len(v) for v in feedback.values())
    print(f"check_dissector: ok: {n_fb} feedback and {len(commands)} command PDOs decoded; "
          f"positions equal the CSV's angles within {pos_err:.2f} increments (SYNC {sync_offset} ms "
          f"after the row), torques per mille x {', '.join(f'{c * 1000:.3f}' for c in rated)} N m equal the "
          f"CSV's (command {cmd_offset} ms after the row); states after enabling: Operation enabled; "
          f"candump log: {len(log)} lines, the pcap's frames")


if __name__ == "__main__":
    main()
