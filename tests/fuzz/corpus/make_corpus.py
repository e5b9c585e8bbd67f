#!/usr/bin/env python3
"""Writes the binary seed inputs of the CAN and agent-packet fuzz targets (the scenario seeds
are plain TOML files next to this script). Run from anywhere; rewrites the files in place:
    python3 tests/fuzz/corpus/make_corpus.py
Input formats: see the header comment of each target and tests/fuzz/fuzz_support.hpp."""

import pathlib
import hashlib
import struct
import zlib

HERE = pathlib.Path(__file__).resolve().parent
BOARD, ARM = 0x11, 0x01


def frame(cob, data=b"", dlc=None, ext=False, rtr=False):
    """A frame record: ctrl byte (DLC, extended, remote), id, min(DLC, 8) data bytes."""
    dlc = len(data) if dlc is None else dlc
    ctrl = dlc | (0x10 if ext else 0) | (0x20 if rtr else 0)
    ident = struct.pack("<I", cob) if ext else struct.pack("<H", cob)
    return bytes([ctrl]) + ident + data[: min(dlc, 8)]


def nmt(cs, node):
    return frame(0x000, bytes([cs, node]))


def sdo(node, cmd, index, sub, value=0):
    return frame(0x600 + node, struct.pack("<BHBI", cmd, index, sub, value))


def command(torques, cw):
    return frame(0x200 + ARM, struct.pack("<hhhH", *torques, cw))


def write(target, name, data):
    d = HERE / target
    d.mkdir(exist_ok=True)
    (d / name).write_bytes(data)


def can_frames():
    head = bytes([BOARD]) + struct.pack("<H", 1000) + b"\x01"  # node, 0x6072, booted
    rec = lambda f: b"\x00" + f  # noqa: E731
    cfg = lambda k, node, ms: b"\xe0" + bytes([k]) + struct.pack("<I", node << 16 | ms)  # noqa
    dt = lambda ns: b"\xf0" + struct.pack("<I", ns)  # noqa: E731
    write("fuzz_can_frames", "nmt_heartbeat", head + cfg(0, 0x12, 100)
          + rec(frame(0x712, b"\x00")) + dt(50_000_000) + rec(frame(0x712, b"\x05"))
          + dt(200_000_000) + rec(nmt(0x01, BOARD)) + rec(nmt(0x02, 0)) + rec(nmt(0x81, BOARD))
          + rec(frame(0x712, b"\x00")))
    write("fuzz_can_frames", "process_data", head
          + rec(frame(0x080)) + rec(frame(0x180 + BOARD, struct.pack("<ihH", 1500, -20, 0x0627)))
          + rec(frame(0x211, struct.pack("<hhhH", 300, -1000, 0, 0x000F)))
          + rec(frame(0x080 + BOARD, struct.pack("<HB5s", 0x8250, 0x11, b"\x00" * 5))))
    write("fuzz_can_frames", "malformed", head
          + rec(frame(0x712, b"\x05\x00", dlc=2)) + rec(frame(0x191, b"\x00" * 8, ext=True))
          + rec(frame(0x191, dlc=8, rtr=True)) + rec(frame(0x000, b"\x03\x00"))
          + rec(frame(0x000, b"\x01" * 8, dlc=15)) + rec(frame(0x7FF + 1, b"\x00"))
          + rec(frame(0x211, struct.pack("<hhhH", 1001, 0, 0, 0))))


def sdo_server():
    req = lambda w, cmd, index, sub, value=0: (b"\x81" if w else b"\x80") + struct.pack(  # noqa
        "<BHBI", cmd, index, sub, value)
    write("fuzz_sdo_server", "upload_download", bytes([BOARD - 1])
          + req(1, 0x40, 0x1000, 0) + req(1, 0x40, 0x6072, 0) + req(1, 0x2B, 0x1017, 0, 250)
          + req(1, 0x40, 0x1017, 0) + req(1, 0x2F, 0x2124, 0, 2) + req(1, 0x23, 0x607D, 1, 0xFFFF0000)
          + req(1, 0x22, 0x6071, 0, 0xFC18))
    write("fuzz_sdo_server", "aborts", bytes([BOARD - 1])
          + req(1, 0x2B, 0x6041, 0, 1) + req(1, 0x23, 0x1017, 0, 1) + req(0, 0x2B, 0x1017, 0, 9)
          + req(1, 0x2B, 0x6072, 0, 5000) + req(1, 0x40, 0x1018, 9) + req(1, 0x40, 0x5000, 0)
          + req(1, 0x40, 0x2200, 0) + req(1, 0x20, 0x1017, 0) + req(1, 0x60, 0x1017, 0)
          + req(1, 0xA0, 0x1017, 0) + req(1, 0xC0, 0x1017, 0) + req(1, 0x80, 0x1017, 0, 0x05040000)
          + b"\x01" + frame(0x600 + BOARD, b"\x40\x00\x10\x00") + b"\x01" + sdo(BOARD + 1, 0x40, 0x1000, 0))
    # Segmented transfers: the device name up in three segments (toggle 0, 1, 0), a wrong
    # toggle, a stray segment; a 2-byte download in one segment, and one with a byte too many.
    write("fuzz_sdo_server", "segmented", bytes([BOARD - 1])
          + req(1, 0x40, 0x1008, 0) + req(1, 0x60, 0, 0) + req(1, 0x70, 0, 0) + req(1, 0x60, 0, 0)
          + req(1, 0x40, 0x1008, 0) + req(1, 0x70, 0, 0) + req(1, 0x60, 0, 0)
          + req(1, 0x21, 0x1017, 0, 2) + req(1, 0x0B, 0x00FA, 0)
          + req(1, 0x21, 0x1017, 0, 2) + req(1, 0x09, 0x00FA, 0x01))


def agent_packets():
    # Version 3: one header, a body per message type (firmware/protocol/agent_messages.hpp),
    # a BLAKE2b-128 tag under the fuzz target's test key (32 bytes of 0xA5).
    layouts = {1: "d" * 25, 2: "d" * 28, 3: "d" * 15 + "qb" + "d" * 6, 4: "d" * 19,
               5: "d" * 30 + "qb", 6: "d" * 44 + "b"}
    key = b"\xa5" * 32

    def packet(kind, seq=7, sender=2, receiver=1, epoch=1):
        fmt = "<" + layouts[kind]
        length = 24 + struct.calcsize(fmt) + 16
        values = [0.01 * k if c == "d" else (123 if c == "q" else 1)
                  for k, c in enumerate(layouts[kind])]
        body = struct.pack("<2sBBBBHIIq", b"AN", 3, kind, sender, receiver, length, epoch, seq,
                           123_456_789)
        body += struct.pack(fmt, *values)
        return body + hashlib.blake2b(body, key=key, digest_size=16).digest()
    names = {1: "state", 2: "teleop_master", 3: "teleop_slave", 4: "smms_motion",
             5: "smms_wrench", 6: "smms_forward"}
    for kind, name in names.items():
        write("fuzz_agent_packet", name, b"\x00" + packet(kind, seq=0xFFFFFFF0 + kind))
    write("fuzz_agent_packet", "repair_nan", b"\x03" + packet(1)[:24] + b"\xff" * 8 * 25)
    # (epoch, sequence) byte pairs for the replay window: in order, a duplicate, reordered,
    # across the wrap into the next epoch, an old epoch.
    write("fuzz_agent_packet", "sequence", b"\x00" + bytes(
        [0, 10, 0, 11, 0, 11, 0, 9, 0, 63, 1, 0, 0, 62, 1, 1, 0, 1, 2, 200]))


def joint_board():
    period = lambda k, step, tau: bytes([0x09 | (k << 4), step & 0xFF, tau & 0xFF])  # noqa
    start = b"".join(period(k % 3, 0, 10) for k in range(30))  # boot, start, enable
    everyone = lambda f: b"\x00" + f  # noqa: E731
    write("fuzz_joint_board", "enable", start + b"".join(period(k % 3, 5, -20) for k in range(9)))
    write("fuzz_joint_board", "sync_stops", start + b"\x12" + struct.pack("<H", 10) + start)
    sync_only = b"".join(bytes([0x03]) + struct.pack("<i", 40 * k) + everyone(frame(0x080))
                         for k in range(6))
    gentle = b"".join(period(k % 3, 0, 4) for k in range(30))  # 0.02 N m: within 0x6072 = 100
    write("fuzz_joint_board", "brake", everyone(sdo(BOARD, 0x2B, 0x6072, 0, 100)) + gentle
          + b"\xc5" + sync_only)
    write("fuzz_joint_board", "event_driven", everyone(sdo(BOARD, 0x2F, 0x1400, 2, 255)) + start
          + everyone(command((100, 0, 0), 0x0007)) + everyone(command((0, 0, 0), 0x0002)))
    write("fuzz_joint_board", "fault_reset", start + b"\x04" + struct.pack("<3d", float("nan"),
          0.0, 1e300) + start + b"\x07" + b"\x06" + start + b"\x08" + start)


if __name__ == "__main__":
    can_frames()
    sdo_server()
    agent_packets()
    joint_board()
