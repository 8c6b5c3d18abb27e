"""Beverloo's law through a circular orifice (examples/engineering/orifice-discharge.toml).

    python3 examples/engineering/orifice_rate.py plate D FILE     # the floor with the orifice (STL)
    python3 examples/engineering/orifice_rate.py pack DATA CSV    # a settled fill → orifice-fill.csv
    python3 examples/engineering/orifice_rate.py scenario D DIR   # DIR/orifice-D.toml and its plate
    python3 examples/engineering/orifice_rate.py analyse [--from T0] [--to T1] OUT...

`plate` writes an ASCII STL of the silo's floor, the plane z = 4 over the box's 20 d × 20 d
square with a hole of diameter D about the silo's axis x = y = 10: a regular 72-gon whose
area is π D²/4 (its vertices a factor √(2π / (72 sin(2π/72))) = 1.0006 beyond D/2), joined
to the square's edge by 144 triangles. `pack` turns the final.data of an orifice-fill.toml
run into the CSV (x, y, z, diameter; 5 decimals, velocities dropped: the packing is at rest)
that orifice-discharge.toml reads, the spheres pressed into the silo's wall moved in to
touch it. `scenario` writes that example for another D into DIR
(absolute paths to its plate and to orifice-fill.csv). `analyse` reads the run directories
and, for each, the orifice diameter D from its plate, W as silo_rate.py measures it (slope of
`drain_mass` over T0 ≤ t ≤ T1, default 3 and the run's end; error from 5 blocks), the bulk
density ρ_b (mass of the spheres centred within 6 d of the axis and 8 ≤ z − 4 ≤ 16 in the
last dump, over that volume) and the fill height; then fits Beverloo's
W = C ρ_b √g (D − k d)^{5/2} as a straight line through (W / ρ_b)^{2/5} against D, weighted
by the errors, and again through each half-window's rates (the spread). Writes
docs/img/orifice-beverloo.csv and docs/img/orifice-beverloo.{png,svg} (numpy, matplotlib).
docs/boundaries.md ("Circular orifice") explains the numbers.
"""

import math
import sys
import tomllib
from pathlib import Path

from annular_shear import write_table
from silo_rate import discharge, last_dump, surface, thermo, window

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
EXAMPLE = HERE / "orifice-discharge.toml"
FLOOR_Z = 4.0                       # the floor's plane
AXIS = (10.0, 10.0)                 # the silo's axis
SILO_RADIUS = 10.0
PACK_CLEARANCE = 2e-5               # from the wall, beyond the CSV's rounding (5 decimals)
SIDE = 20.0                         # the box's square, [0, SIDE]²
SIDES = 72                          # the orifice polygon
BULK_RADIUS, BULK_Z = 6.0, (8.0, 16.0)   # ρ_b's region, z above the floor
WINDOW_FROM = 3.0


def polygon_radius(diameter):
    """The circumradius of the regular SIDES-gon whose area is π D²/4."""
    return 0.5 * diameter * math.sqrt(2 * math.pi / (SIDES * math.sin(2 * math.pi / SIDES)))


def plate(diameter, path):
    """The floor at z = FLOOR_Z with the orifice, as an ASCII STL file."""
    r = polygon_radius(diameter)
    inner, outer = [], []
    for i in range(SIDES):
        a = 2 * math.pi * i / SIDES
        c, s = math.cos(a), math.sin(a)
        reach = 0.5 * SIDE / max(abs(c), abs(s))    # where the ray meets the square
        inner.append((AXIS[0] + r * c, AXIS[1] + r * s, FLOOR_Z))
        outer.append((AXIS[0] + reach * c, AXIS[1] + reach * s, FLOOR_Z))
    facets = []
    for i in range(SIDES):
        j = (i + 1) % SIDES
        facets += [(inner[i], outer[i], outer[j]), (inner[i], outer[j], inner[j])]
    lines = [f"solid orifice_plate_D{diameter:g}"]
    for facet in facets:
        lines += ["  facet normal 0 0 1", "    outer loop"]
        lines += [f"      vertex {x:.12g} {y:.12g} {z:.12g}" for x, y, z in facet]
        lines += ["    endloop", "  endfacet"]
    lines.append(f"endsolid orifice_plate_D{diameter:g}")
    Path(path).write_text("\n".join(lines) + "\n")


def orifice_diameter(stl):
    """D of a plate written by `plate`: the area-equivalent diameter of its hole."""
    vertices = {tuple(map(float, l.split()[1:4]))
                for l in Path(stl).read_text().splitlines() if l.strip().startswith("vertex")}
    r = min(math.hypot(x - AXIS[0], y - AXIS[1]) for x, y, _ in vertices)
    return r / polygon_radius(1.0)


def pack(data, csv):
    """The spheres of a final.data (`Atoms # sphere`: id type diameter density x y z ...),
    those the fill pressed into the silo's wall moved in along the radius to touch it, so
    that the discharge starts free of wall overlaps (its `allow_overlaps` is for the
    spheres' contacts with each other). Prints how many moved and the largest move."""
    lines = Path(data).read_text().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("Atoms")) + 2
    rows, moved, largest = ["x,y,z,diameter"], 0, 0.0
    for line in lines[start:]:
        if not line.strip():
            break
        d, _, x, y, z = map(float, line.split()[2:7])
        dx, dy = x - AXIS[0], y - AXIS[1]
        rho, reach = math.hypot(dx, dy), SILO_RADIUS - 0.5 * d - PACK_CLEARANCE
        if rho > reach:
            moved, largest = moved + 1, max(largest, rho - reach)
            x, y = AXIS[0] + dx * reach / rho, AXIS[1] + dy * reach / rho
        rows.append(f"{x:.5f},{y:.5f},{z:.5f},{d:.5f}")
    Path(csv).write_text("\n".join(rows) + "\n")
    print(f"{len(rows) - 1} spheres; {moved} moved in to the wall, by at most {largest:.2g} d")


def scenario(diameter, directory):
    """orifice-discharge.toml for another D: DIR/orifice-D.toml and DIR/orifice-D.stl."""
    directory = Path(directory).resolve()
    directory.mkdir(parents=True, exist_ok=True)
    stl = directory / f"orifice-D{diameter:g}.stl"
    plate(diameter, stl)
    text = EXAMPLE.read_text()
    for old, new in (('file = "orifice-D6.stl"', f'file = "{stl}"'),
                     ('file = "orifice-fill.csv"', f'file = "{HERE / "orifice-fill.csv"}"')):
        assert text.count(old) == 1, f"{EXAMPLE.name}: no single {old}"
        text = text.replace(old, new)
    toml = directory / f"orifice-D{diameter:g}.toml"
    toml.write_text(text)
    print(toml)


def run_plate(out):
    """The plate STL named by the run's scenario copy (relative: to the examples)."""
    spec = tomllib.loads((Path(out) / "scenario.toml").read_text())
    mesh = next(w for w in spec["walls"] if w["type"] == "mesh")
    return HERE / mesh["file"]                  # an absolute file stays as it is


def bulk_density(out):
    """Mass per volume of the spheres centred in ρ_b's region, in the last dump."""
    spec = tomllib.loads((Path(out) / "scenario.toml").read_text())
    density = spec["materials"][0]["density"]
    dump = last_dump(out)
    lo, hi = (FLOOR_Z + z for z in BULK_Z)
    mass = sum(density * math.pi / 6 * (2 * r) ** 3
               for x, y, z, r in zip(dump["x"], dump["y"], dump["z"], dump["radius"])
               if math.hypot(x - AXIS[0], y - AXIS[1]) <= BULK_RADIUS and lo <= z <= hi)
    return mass / (math.pi * BULK_RADIUS**2 * (hi - lo))


def measure(out, t0, t1):
    end = thermo(out)[-1]["time"] if t1 is None else t1
    row = {"D": orifice_diameter(run_plate(out)), "window_from": t0, "window_to": end}
    row.update(discharge(out, t0, end))
    row["rho_b"] = bulk_density(out)
    row["fill_height_end"] = surface(out, FLOOR_Z)
    return row


def beverloo(d, w, rho, w_error):
    """Weighted straight line (W/ρ_b)^{2/5} = C^{2/5} (D − k): C, k, their errors, χ²."""
    import numpy as np
    d, w, rho, w_error = map(np.asarray, (d, w, rho, w_error))
    y = (w / rho) ** 0.4
    weight = (y * 0.4 * w_error / w) ** -2
    a = np.vstack([d, np.ones_like(d)]).T
    cov = np.linalg.inv(a.T @ (a * weight[:, None]))
    slope, intercept = cov @ (a.T @ (weight * y))
    k = -intercept / slope
    grad = np.array([intercept / slope**2, -1 / slope])
    return {"C": slope**2.5, "C_error": 2.5 * slope**1.5 * math.sqrt(cov[0, 0]),
            "k": k, "k_error": math.sqrt(grad @ cov @ grad),
            "chi2": float(np.sum(weight * (y - slope * d - intercept) ** 2))}


def analyse(outs, t0, t1):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    rows = sorted((measure(o, t0, t1) for o in outs), key=lambda r: r["D"])
    img = ROOT / "docs/img"
    write_table(img / "orifice-beverloo.csv", rows)
    col = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    fit = beverloo(col["D"], col["W"], col["rho_b"], col["W_error"])
    halves = [beverloo(col["D"], col[h], col["rho_b"], col["W_error"])
              for h in ("W_first_half", "W_second_half")]
    for r in rows:
        print(" ".join(f"{k}={v:.4g}" for k, v in r.items()))
    print(f"fit: C = {fit['C']:.3f} ± {fit['C_error']:.3f}, k = {fit['k']:.2f} ± "
          f"{fit['k_error']:.2f}, chi2 = {fit['chi2']:.2f} for {len(rows) - 2} dof")
    print("halves: " + "; ".join(f"C = {h['C']:.3f}, k = {h['k']:.2f}" for h in halves))

    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    y = (col["W"] / col["rho_b"]) ** 0.4
    ax.errorbar(col["D"], y, yerr=0.4 * y * col["W_error"] / col["W"], fmt="o", color="k",
                label=r"measured $(W / \rho_b)^{2/5}$")
    top = col["D"].max() + 0.5
    for c, k, style, label in (
            (fit["C"], fit["k"], "-", f"Beverloo fit: C = {fit['C']:.2f}, k = {fit['k']:.2f}"),
            (0.65, 1.2, "--", "C = 0.65, k = 1.2: the published range's upper bound"),
            (0.55, 2.9, ":", "C = 0.55, k = 2.9: its lower bound")):
        line = np.linspace(k, top, 50)
        ax.plot(line, c**0.4 * (line - k), style, color="C0" if style == "-" else "0.5",
                lw=1.5 if style == "-" else 0.8, label=label)
    ax.set_xlabel("orifice diameter D (d)")
    ax.set_ylabel(r"$(W / \rho_b)^{2/5}$  (units of $d\,g^{1/5}$)")
    ax.set_xlim(0, top)
    ax.set_ylim(0, None)
    ax.set_title("Flat-bottomed cylindrical silo (20 d wide), circular orifice")
    ax.legend(fontsize=8)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(img / f"orifice-beverloo.{ext}", dpi=120)


def main(args):
    if args[:1] == ["plate"] and len(args) == 3:
        plate(float(args[1]), args[2])
    elif args[:1] == ["pack"] and len(args) == 3:
        pack(args[1], args[2])
    elif args[:1] == ["scenario"] and len(args) == 3:
        scenario(float(args[1]), args[2])
    elif args[:1] == ["analyse"] and len(args) > 1:
        t0, t1, outs = window(args[1:], WINDOW_FROM, None)
        analyse(outs, t0, t1)
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
