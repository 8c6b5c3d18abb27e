"""Discharge rate and fill height of silo-discharge runs (docs/boundaries.md, "Hopper discharge").

    python3 examples/engineering/silo_rate.py [--from T0] [--to T1] [--bulk X,Y,R,Z0,Z1] OUT...

For each run directory OUT: W, the least-squares slope of `drain_mass` over the thermo rows
of T0 ≤ t ≤ T1 (default 15 and 30), its standard error from the slopes over 5 equal blocks
of the window (their standard deviation over √5), the slope over each half, the spheres
discharged in it, and the fill height: the 98th percentile of the sphere heights in the
run's last LAMMPS dump, above the slot at z = 5; with --bulk, the bulk density ρ_b: the
mass of the spheres (density 6/π) whose centres lie within R of the vertical axis through
(X, Y) and between Z0 and Z1 in that dump, over that volume. Pure Python.
"""

import math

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


def last_frame(out):
    """The atoms of the run's last dump as {column: list of floats}."""
    last = sorted(Path(out).glob("dump.*.lammpstrj"))[-1]
    lines = last.read_text().splitlines()
    head = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    names = lines[head].split()[2:]
    rows = [list(map(float, l.split())) for l in lines[head + 1:]]
    return {n: [r[k] for r in rows] for k, n in enumerate(names)}


def surface(frame):
    z = sorted(frame["z"])
    return z[int(0.98 * (len(z) - 1))] - SLOT_Z


def bulk_density(frame, x0, y0, radius, z0, z1):
    mass = sum(8.0 * r**3 for x, y, z, r in zip(frame["x"], frame["y"], frame["z"], frame["radius"])
               if math.hypot(x - x0, y - y0) < radius and z0 <= z <= z1)
    return mass / (math.pi * radius**2 * (z1 - z0))


def main(args):
    t0, t1 = 15.0, 30.0
    if "--from" in args:
        t0 = float(args.pop(args.index("--from") + 1))
        args.remove("--from")
    if "--to" in args:
        t1 = float(args.pop(args.index("--to") + 1))
        args.remove("--to")
    bulk = None
    if "--bulk" in args:
        bulk = [float(v) for v in args.pop(args.index("--bulk") + 1).split(",")]
        args.remove("--bulk")
    if not args:
        sys.exit(__doc__)
    print("run,W,W_error,W_first_half,W_second_half,discharged,fill_height"
          + (",rho_b" if bulk else ""))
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
        frame = last_frame(out)
        extra = f",{bulk_density(frame, *bulk):.4g}" if bulk else ""
        print(f"{Path(out).name},{w:.4g},{error:.2g},{w1:.4g},{w2:.4g},{n:.0f},"
              f"{surface(frame):.3g}{extra}")


if __name__ == "__main__":
    main(sys.argv[1:])
