"""The annular shear cell (examples/engineering/annular-shear.toml): geometry, runs, analysis.

    python3 examples/engineering/annular_shear.py rings              # the three CSV files
    python3 examples/engineering/annular_shear.py run OMEGA TIME OUT # one rate (needs grainflow)
    python3 examples/engineering/annular_shear.py analyse OUT...     # table, CSV and figure

`rings` writes the spheres of the scenario (pure Python): the rough floor and the rough lid,
each one layer of touching spheres on concentric rings, and the grains, five layers of rings
between them. `run` writes the scenario with the lid's angular velocity OMEGA and the run
time TIME and runs `grainflow run` on it (GRAINFLOW names the binary, default
target/release/grainflow). `analyse` reads the LAMMPS dumps of the runs (numpy,
matplotlib) and writes docs/img/annular-shear.csv and docs/img/annular-shear.{png,svg}
(docs/annular-shear.md explains every number).
"""

import math
import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
SCENARIO = HERE / "annular-shear.toml"

# Geometry (diameter d = 1): the annulus between the inner and outer cylinder walls, the
# floor's and the lid's sphere centres at Z_FLOOR and Z_LID.
R_IN, R_OUT = 4.0, 8.1
Z_FLOOR, Z_LID = 0.5, 7.5
ROUGH_RINGS = [4.55, 5.551, 6.552, 7.553]    # (nearly) touching rings of the floor and the lid
GRAIN_RINGS = ROUGH_RINGS                      # the grains, 1.05 d apart round each ring
GRAIN_LAYERS = [1.55, 2.75, 3.95, 5.15, 6.35]


def ring_points(radii, z, spacing, twist=0.0):
    """Points on circles of the given radii at height z, at least `spacing` apart round."""
    for r in radii:
        n = int(2 * math.pi * r / spacing)
        for k in range(n):
            phi = twist + 2 * math.pi * k / n
            yield r * math.cos(phi), r * math.sin(phi), z


def write_csv(path, points):
    with open(path, "w") as f:
        f.write("x,y,z,diameter\n")
        for x, y, z in points:
            f.write(f"{x:.12g},{y:.12g},{z:.12g},1\n")


def rings():
    write_csv(HERE / "annular-floor.csv", ring_points(ROUGH_RINGS, Z_FLOOR, 1.0))
    write_csv(HERE / "annular-lid.csv", ring_points(ROUGH_RINGS, Z_LID, 1.0, twist=0.05))
    grains = [p for i, z in enumerate(GRAIN_LAYERS)
              for p in ring_points(GRAIN_RINGS, z, 1.05, twist=0.3 * i)]
    write_csv(HERE / "annular-grains.csv", grains)


def run(omega, time, out):
    text = SCENARIO.read_text()
    text = text.replace("angular_velocity = [0.0, 0.0, 1.0]",
                        f"angular_velocity = [0.0, 0.0, {omega}]")
    text = text.replace("time = 40.0 ", f"time = {time} ")
    # Snapshots every 0.5/ω: about half a unit of strain apart at mid radius.
    text = text.replace("snapshot_interval = 0.5", f"snapshot_interval = {0.5 / float(omega):.6g}")
    scenario = HERE / f".annular-shear-{omega}.toml"
    scenario.write_text(text)
    binary = os.environ.get("GRAINFLOW", str(ROOT / "target/release/grainflow"))
    try:
        subprocess.run([binary, "run", str(scenario), "-o", out, "--threads", "1"], check=True)
    finally:
        scenario.unlink()


def read_dumps(out):
    """Every dump frame of a run, as (step, {column: array})."""
    import numpy as np
    frames = []
    for path in Path(out).glob("dump.*.lammpstrj"):
        lines = path.read_text().splitlines()
        step = int(lines[lines.index("ITEM: TIMESTEP") + 1])
        n = int(lines[lines.index("ITEM: NUMBER OF ATOMS") + 1])
        head = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
        names = lines[head].split()[2:]
        data = np.array([l.split() for l in lines[head + 1: head + 1 + n]], dtype=float)
        frames.append((step, dict(zip(names, data.T))))
    return sorted(frames, key=lambda f: f[0])


def read_thermo(out):
    """thermo.csv of a run as {column: array}."""
    import numpy as np
    lines = (Path(out) / "thermo.csv").read_text().splitlines()
    names = lines[0].split(",")
    data = np.array([l.split(",") for l in lines[1:]], dtype=float)
    return dict(zip(names, data.T))


def mean_error(series, count=8):
    """Mean of `series` and its standard error from `count` consecutive block means."""
    import numpy as np
    b = np.array([c.mean() for c in np.array_split(np.asarray(series), count)])
    return float(np.mean(series)), float(b.std(ddof=1) / math.sqrt(count))


# The bulk where the solid fraction and the shear rate are measured: 1.5 d from the faces
# of the rough layers and about 1 d from the side walls.
BULK_Z, BULK_R = (2.0, 6.0), (5.0, 7.1)
STEADY_STRAIN = 35.0     # the nominal strain at mid radius from which a run is steady


def measure(out):
    """The steady means of one run (directory `annular-omega-W`): lid torque and load, the
    floor's torque, the side walls' torque, the bulk shear rate dΩ/dz and solid fraction."""
    import numpy as np
    omega = float(Path(out).name.rsplit("-", 1)[1])
    text = SCENARIO.read_text()
    dt = float(text.split("timestep = ")[1].split()[0])
    gap, r_mid = Z_LID - Z_FLOOR, 0.5 * (R_IN + R_OUT)
    t0 = STEADY_STRAIN * gap / (omega * r_mid)
    series = {k: [] for k in ("lid_torque", "lid_load", "floor_torque", "shear_rate", "phi")}
    for step, f in read_dumps(out):
        if step * dt < t0:
            continue
        x, y, z = f["x"], f["y"], f["z"]
        lid, floor = np.abs(z - Z_LID) < 1e-6, np.abs(z - Z_FLOOR) < 1e-6
        grain = ~(lid | floor)
        # The grains' torque about the axis on each rough layer, Σ (x − a) × F + τ (z part).
        tz = x * f["fy"] - y * f["fx"] + f["tqz"]
        series["lid_torque"].append(-np.sum(tz[lid]))      # resisting the turn: > 0
        series["floor_torque"].append(np.sum(tz[floor]))   # dragged along: > 0
        series["lid_load"].append(np.sum(f["fz"][lid]))    # pushed up: > 0
        r = np.hypot(x, y)
        bulk = grain & (z > BULK_Z[0]) & (z < BULK_Z[1]) & (r > BULK_R[0]) & (r < BULK_R[1])
        spin = (x * f["vy"] - y * f["vx"]) / r**2          # angular velocity Ω = u_θ / r
        series["shear_rate"].append(np.polyfit(z[bulk], spin[bulk], 1)[0])
        volume = math.pi * (BULK_R[1]**2 - BULK_R[0]**2) * (BULK_Z[1] - BULK_Z[0])
        series["phi"].append(np.sum(bulk) * math.pi / 6 / volume)
    thermo = read_thermo(out)
    steady = thermo["time"] >= t0
    walls = thermo["outer_tz"][steady] + thermo["inner_tz"][steady]
    row = {"omega": omega, "samples": len(series["phi"]), "from_time": t0,
           "to_time": float(thermo["time"][-1])}
    for k, v in series.items():
        row[k], row[k + "_error"] = mean_error(v)
    row["walls_torque"], row["walls_torque_error"] = mean_error(walls)
    # Stresses made non-dimensional with the local rate γ̇(r) = r dΩ/dz and a local
    # Bagnold law τ = c ρ_s d² γ̇²: T = 2π c ρ_s Ω'² (R₂⁵ − R₁⁵)/5, N = 2π c_n ρ_s Ω'² (R₂⁴ − R₁⁴)/4.
    rho_s = 6 / math.pi
    for name, rate in (("measured", row["shear_rate"]), ("nominal", omega / gap)):
        t_unit = 2 * math.pi * rho_s * rate**2 * (R_OUT**5 - R_IN**5) / 5
        n_unit = 2 * math.pi * rho_s * rate**2 * (R_OUT**4 - R_IN**4) / 4
        row[f"shear_star_{name}"] = row["lid_torque"] / t_unit
        row[f"normal_star_{name}"] = row["lid_load"] / n_unit
        # The measured rate enters squared: twice its relative error.
        rel = 2 * row["shear_rate_error"] / row["shear_rate"] if name == "measured" else 0.0
        row[f"shear_star_{name}_error"] = row[f"shear_star_{name}"] * math.hypot(
            row["lid_torque_error"] / row["lid_torque"], rel)
        row[f"normal_star_{name}_error"] = row[f"normal_star_{name}"] * math.hypot(
            row["lid_load_error"] / row["lid_load"], rel)
    return row


def power_law(x, y, e):
    """Weighted least-squares fit of log y = log A + n log x: (n, its error, A)."""
    import numpy as np
    lx, ly, w = np.log(x), np.log(y), (np.asarray(y) / np.asarray(e))**2
    a = np.vstack([np.ones_like(lx), lx]).T
    cov = np.linalg.inv(a.T @ (a * w[:, None]))
    coef = cov @ (a.T @ (w * ly))
    return float(coef[1]), float(math.sqrt(cov[1, 1])), float(math.exp(coef[0]))


def analyse(outs, reference=None):
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = sorted((measure(o) for o in outs), key=lambda r: r["omega"])
    img = ROOT / "docs/img"
    keys = list(rows[0])
    with open(img / "annular-shear.csv", "w") as f:
        f.write(",".join(keys) + "\n")
        for r in rows:
            f.write(",".join(f"{r[k]:.6g}" for k in keys) + "\n")
    for r in rows:
        print(" ".join(f"{k}={r[k]:.4g}" for k in keys))
    w = np.array([r["omega"] for r in rows])
    fits = {}
    for q in ("lid_torque", "lid_load"):
        n, dn, a = power_law(w, [r[q] for r in rows], [r[q + "_error"] for r in rows])
        fits[q] = (n, dn, a)
        print(f"{q} ∝ ω^n: n = {n:.3f} ± {dn:.3f}")
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4.2))
    for q, label, colour in (("lid_torque", "torque T on the lid", "C0"),
                             ("lid_load", "normal load N on the lid", "C1")):
        y, e = [r[q] for r in rows], [r[q + "_error"] for r in rows]
        left.errorbar(w, y, yerr=e, fmt="o", color=colour, label=label)
        n, dn, a = fits[q]
        ws = np.geomspace(w.min() / 1.2, w.max() * 1.2, 50)
        left.plot(ws, a * ws**n, "-", color=colour, lw=0.8, label=f"fit ∝ ω^{n:.3f}±{dn:.3f}")
    left.set_xscale("log")
    left.set_yscale("log")
    left.set_xlabel("lid angular velocity ω (t⁻¹)")
    left.set_ylabel("T (m d² t⁻²), N (m d t⁻²)")
    left.set_title("wall loads against rate")
    left.legend(fontsize=8)
    phi = np.array([r["phi"] for r in rows])
    for q, label, colour, marker in (("shear_star_measured", "cell: shear τ*", "C0", "o"),
                                     ("normal_star_measured", "cell: normal σ*", "C1", "s")):
        right.errorbar(phi, [r[q] for r in rows], yerr=[r[q + "_error"] for r in rows],
                       xerr=[r["phi_error"] for r in rows], fmt=marker, color=colour, label=label)
    if reference:
        ref = read_reference(reference)
        right.errorbar(ref["nu"], ref["shear"], yerr=ref["shear_error"], fmt="o--", mfc="none",
                       color="C0", label="simple shear: −P_xy*")
        right.errorbar(ref["nu"], ref["normal"], yerr=ref["normal_error"], fmt="s--", mfc="none",
                       color="C1", label="simple shear: P_yy*")
    right.set_xlabel("solid fraction ν (cell: its bulk)")
    right.set_ylabel("stress / (ρ_s d² γ̇²)")
    right.set_title("against Lees–Edwards simple shear")
    right.legend(fontsize=8)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(img / f"annular-shear.{ext}", dpi=110)
    return rows, fits


def read_reference(path):
    """The simple-shear study's results.csv: ν and the two stresses with errors."""
    import csv
    out = {"nu": [], "shear": [], "shear_error": [], "normal": [], "normal_error": []}
    for r in csv.DictReader(open(path)):
        out["nu"].append(float(r["nu"]))
        out["shear"].append(float(r["shear_stress*"]))
        out["shear_error"].append(float(r["shear_stress*_error"]))
        out["normal"].append(float(r["P_yy*"]))
        out["normal_error"].append(float(r["P_yy*_error"]))
    return out


if __name__ == "__main__":
    command = sys.argv[1] if len(sys.argv) > 1 else ""
    if command == "rings":
        rings()
    elif command == "run" and len(sys.argv) == 5:
        run(*sys.argv[2:])
    elif command == "analyse" and len(sys.argv) > 2:
        args = sys.argv[2:]
        reference = args.pop(args.index("--reference") + 1) if "--reference" in args else None
        args = [a for a in args if a != "--reference"]
        analyse(args, reference)
    else:
        sys.exit(__doc__)
