"""Discharge rate and fill height of silo-discharge runs (docs/boundaries.md, "Hopper discharge").

    python3 examples/engineering/silo_rate.py [--from T0] [--to T1] OUT...

For each run directory OUT: W, the least-squares slope of `drain_mass` over the thermo rows
of T0 ≤ t ≤ T1 (default 15 and 30), its standard error from the slopes over 5 equal blocks
of the window (their standard deviation over √5), the slope over each half, the spheres
discharged in it, and the fill height: the 98th percentile of the sphere heights in the
run's last LAMMPS dump, above the slot at z = 5. Pure Python.
"""

import sys
from pathlib import Path

SLOT_Z = 5.0
BLOCKS = 5


def slope(t, y):
    n = len(t)
    mt, my = sum(t) / n, sum(y) / n
    return sum((a - mt) * (b - my) for a, b in zip(t, y)) / sum((a - mt) ** 2 for a in t)


def thermo(out):
    lines = (Path(out) / "thermo.csv").read_text().splitlines()
    names = lines[0].split(",")
    rows = [dict(zip(names, map(float, l.split(",")))) for l in lines[1:]]
    return rows


def surface(out):
    last = sorted(Path(out).glob("dump.*.lammpstrj"))[-1]
    lines = last.read_text().splitlines()
    head = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    z_col = lines[head].split()[2:].index("z")
    z = sorted(float(l.split()[z_col]) for l in lines[head + 1:])
    return z[int(0.98 * (len(z) - 1))] - SLOT_Z


def main(args):
    t0, t1 = 15.0, 30.0
    if "--from" in args:
        t0 = float(args.pop(args.index("--from") + 1))
        args.remove("--from")
    if "--to" in args:
        t1 = float(args.pop(args.index("--to") + 1))
        args.remove("--to")
    if not args:
        sys.exit(__doc__)
    print("run,W,W_error,W_first_half,W_second_half,discharged,fill_height")
    for out in args:
        rows = [r for r in thermo(out) if t0 - 1e-9 <= r["time"] <= t1 + 1e-9]
        t = [r["time"] for r in rows]
        m = [r["drain_mass"] for r in rows]
        half = len(t) // 2
        w, w1, w2 = slope(t, m), slope(t[: half + 1], m[: half + 1]), slope(t[half:], m[half:])
        cut = [round(k * (len(t) - 1) / BLOCKS) for k in range(BLOCKS + 1)]
        blocks = [slope(t[a: b + 1], m[a: b + 1]) for a, b in zip(cut, cut[1:])]
        mean = sum(blocks) / BLOCKS
        error = (sum((b - mean) ** 2 for b in blocks) / (BLOCKS - 1) / BLOCKS) ** 0.5
        n = rows[-1]["drain_removed"] - rows[0]["drain_removed"]
        print(f"{Path(out).name},{w:.4g},{error:.2g},{w1:.4g},{w2:.4g},{n:.0f},{surface(out):.3g}")


if __name__ == "__main__":
    main(sys.argv[1:])
