#!/usr/bin/env python3
"""Writes a recorded-style Phantom Omni leader trajectory (t_s,x,y,z) for the SIL.

The thesis's §4.3.5 leader was recorded from a real Omni and is not published. This script
makes a stand-in with the shape of a human operator's motion: a sequence of point-to-point
reaches in joint space, each a minimum-jerk profile (Flash and Hogan, 1985: the velocity
profile of human reaching), of 1.2-2.4 s with 0.2-0.6 s pauses, between targets drawn
uniformly in a box around the Omni's mid-workspace posture, mapped through the Omni forward
kinematics (Table 3.3: l2 = 0.135 m, l3 = 0.130 m), and sampled at 200 Hz like a device
log. Deterministic: the same seed gives the same file, byte for byte.

usage: make_recorded_leader.py OUT.csv [--seed N] [--duration S]
"""
import argparse
import math
import os
import random

L2, L3 = 0.135, 0.130
CENTRE = (0.0, 0.9, -1.4)
HALF_RANGE = (0.35, 0.22, 0.28)
RATE_HZ = 200


def fk(q):
    c1, s1 = math.cos(q[0]), math.sin(q[0])
    r = L2 * math.cos(q[1]) + L3 * math.cos(q[1] + q[2])
    h = L2 * math.sin(q[1]) + L3 * math.sin(q[1] + q[2])
    return (r * c1, r * s1, h)


def min_jerk(s):
    return 10 * s**3 - 15 * s**4 + 6 * s**5


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--seed", type=int, default=4)
    ap.add_argument("--duration", type=float, default=20.0)
    args = ap.parse_args()
    rnd = random.Random(args.seed)
    segments = []  # (t_start, t_end, q_from, q_to)
    t = 0.0
    q = list(CENTRE)
    while t < args.duration:
        dwell = rnd.uniform(0.2, 0.6)
        move = rnd.uniform(1.2, 2.4)
        target = [c + rnd.uniform(-h, h) for c, h in zip(CENTRE, HALF_RANGE)]
        segments.append((t + dwell, t + dwell + move, q, target))
        t += dwell + move
        q = target
    rows = ["t_s,x,y,z"]
    n = int(round(args.duration * RATE_HZ))
    k = 0
    for i in range(n + 1):
        ti = i / RATE_HZ
        while k + 1 < len(segments) and ti >= segments[k + 1][0]:
            k += 1
        t0, t1, qa, qb = segments[k]
        s = min(max((ti - t0) / (t1 - t0), 0.0), 1.0)
        qi = [a + (b - a) * min_jerk(s) for a, b in zip(qa, qb)]
        x, y, z = fk(qi)
        rows.append(f"{ti:.3f},{x:.7f},{y:.7f},{z:.7f}")
    tmp = f"{args.out}.tmp.{os.getpid()}"
    with open(tmp, "w", encoding="ascii") as f:
        f.write("\n".join(rows) + "\n")
    os.replace(tmp, args.out)


if __name__ == "__main__":
    main()
