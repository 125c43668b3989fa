"""The map of scripts/ten_passes.sh and each of its passes against the true road.

usage: ten_passes_eval.py MAP.sqlite RUNDIR N   (RUNDIR/run1.csv holds road.zr at 1 ms,
RUNDIR/gnss.txt each pass's GNSS error in m). The truth is high-passed at 20 m as the passes
are before upload; LP=<m> also low-passes both (LP=1.0: the 0.5-20 Hz band at 20 m/s). Errors
are RMS over 100-900 m: absolute (each cell at its position), at the pass's true position,
and the map's at its best shift.
"""
import csv
import os
import sqlite3
import sys

import numpy as np
from scipy.signal import butter, filtfilt

SPEED = 20.0  # m/s
CELL = 0.05  # m
LP = float(os.environ.get("LP", "0"))


def low_pass(x, h):
    if LP <= 0:
        return x
    b, a = butter(2, (1.0 / LP) / (0.5 / h), btype="low")
    return filtfilt(b, a, x)


def high_pass(x, h, wavelength=20.0):
    b, a = butter(2, (1.0 / wavelength) / (0.5 / h), btype="high")
    return low_pass(filtfilt(b, a, x), h)


def on_grid(pos, heights):
    g = np.arange(pos[0], pos[-1], CELL)
    return g, low_pass(np.interp(g, pos, heights), CELL)


def truth(rundir):
    t, z = [], []
    with open(f"{rundir}/run1.csv") as f:
        rows = csv.reader(f)
        i = next(rows).index("road.zr")
        for row in rows:
            t.append(float(row[0]))
            z.append(float(row[i]))
    x = SPEED * np.array(t)
    return x, high_pass(np.array(z), x[1] - x[0])


def main():
    db, rundir, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
    xt, zt = truth(rundir)

    def error(pos, h, shift=0.0):
        m = (pos > 100) & (pos < 900)
        return np.sqrt(np.mean((h[m] - np.interp(pos[m] - shift, xt, zt)) ** 2))

    c = sqlite3.connect(db)
    passes = c.execute("select pass_id, positions, heights, offset_m from passes order by pass_id").fetchall()
    gnss = [float(line) for line in open(f"{rundir}/gnss.txt")]
    single, at_true = [], []
    for k, (pid, p, h, offset) in enumerate(passes[:n]):
        pos, heights = on_grid(np.frombuffer(p), np.frombuffer(h))
        single.append(error(pos, heights))
        at_true.append(error(pos - gnss[k], heights))
        print(f"pass {pid}: GNSS error {gnss[k]:.2f} m, absolute {single[-1] * 1e3:.3f} mm, "
              f"at its true position {at_true[-1] * 1e3:.3f} mm, offset found {offset} m")
    cells = c.execute("select cell, height from cells order by cell").fetchall()
    datum = c.execute("select offset_sum / fused_passes from roads").fetchone()[0]
    pos, heights = on_grid(np.array([r[0] for r in cells]) * CELL - datum, np.array([r[1] for r in cells]))
    absolute = error(pos, heights)
    best = min((error(pos, heights, s), s) for s in np.arange(-2, 2, 0.01))
    print(f"map: absolute {absolute * 1e3:.3f} mm, at its best shift {best[1]:.2f} m {best[0] * 1e3:.3f} mm")
    print(f"map / mean single pass {absolute / np.mean(single):.3f}, map / first pass {absolute / single[0]:.3f}; "
          f"shape: map {best[0] * 1e3:.3f} mm against {np.mean(at_true) * 1e3:.3f} mm per pass at its true position")


main()
