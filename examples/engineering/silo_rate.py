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


def last_dump(out):
    """The columns of the run's last LAMMPS dump: {name: [float per sphere]}."""
    last = sorted(Path(out).glob("dump.*.lammpstrj"))[-1]
    lines = last.read_text().splitlines()
    head = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    names = lines[head].split()[2:]
    values = zip(*(map(float, l.split()) for l in lines[head + 1:]))
    return dict(zip(names, map(list, values)))


def surface(out, floor=SLOT_Z):
    """The fill height: the 98th percentile of the sphere heights in the last dump, above
    the outlet's plane z = floor."""
    z = sorted(last_dump(out)["z"])
    return z[int(0.98 * (len(z) - 1))] - floor


def discharge(out, t0, t1):
    """W (slope of `drain_mass` over T0 ≤ t ≤ T1), its block error, the slopes over each
    half and the spheres discharged in the window."""
    rows = [r for r in thermo(out) if t0 - 1e-9 <= r["time"] <= t1 + 1e-9]
    t = [r["time"] for r in rows]
    m = [r["drain_mass"] for r in rows]
    half = len(t) // 2
    cut = [round(k * (len(t) - 1) / BLOCKS) for k in range(BLOCKS + 1)]
    blocks = [slope(t[a: b + 1], m[a: b + 1]) for a, b in zip(cut, cut[1:])]
    mean = sum(blocks) / BLOCKS
    return {
        "W": slope(t, m),
        "W_error": (sum((b - mean) ** 2 for b in blocks) / (BLOCKS - 1) / BLOCKS) ** 0.5,
        "W_first_half": slope(t[: half + 1], m[: half + 1]),
        "W_second_half": slope(t[half:], m[half:]),
        "discharged": rows[-1]["drain_removed"] - rows[0]["drain_removed"],
    }


def window(args, t0, t1):
    """`--from T0` and `--to T1` taken out of args (defaults t0, t1): (t0, t1, the rest)."""
    args = list(args)
    for flag in ("--from", "--to"):
        if flag in args:
            value = float(args.pop(args.index(flag) + 1))
            args.remove(flag)
            t0, t1 = (value, t1) if flag == "--from" else (t0, value)
    return t0, t1, args


def main(args):
    t0, t1, args = window(args, 15.0, 30.0)
    if not args:
        sys.exit(__doc__)
    print("run,W,W_error,W_first_half,W_second_half,discharged,fill_height")
    for out in args:
        w = discharge(out, t0, t1)
        print(f"{Path(out).name},{w['W']:.4g},{w['W_error']:.2g},{w['W_first_half']:.4g},"
              f"{w['W_second_half']:.4g},{w['discharged']:.0f},{surface(out):.3g}")


if __name__ == "__main__":
    main(sys.argv[1:])
