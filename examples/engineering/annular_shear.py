"""The annular shear cell (examples/engineering/annular-shear.toml): geometry, runs, analysis.

    python3 examples/engineering/annular_shear.py rings              # the three CSV files
    python3 examples/engineering/annular_shear.py run OMEGA TIME OUT # one rate (needs grainflow)
    python3 examples/engineering/annular_shear.py analyse OUT...     # table, CSV and figure
    python3 examples/engineering/annular_shear.py compare OUT --layers N --reference CSV

`rings` writes the spheres of the scenario (pure Python): the rough floor and the rough lid,
each one layer of touching spheres on concentric rings, and the grains, five layers of rings
between them, with random velocities of 0.5 per component. `run` writes the scenario with the lid's angular velocity OMEGA and the run
time TIME and runs `grainflow run` on it (GRAINFLOW names the binary, default
target/release/grainflow). `analyse` reads the LAMMPS dumps of the runs (numpy,
matplotlib) and writes docs/img/annular-shear.csv and docs/img/annular-shear.{png,svg}
(docs/annular-shear.md explains every number).

`--layers N` (rings, run, compare; default 5) makes the gap taller: N layers of grains
1.2 d apart, the lid 1.15 d above the last (annular-grains-LN.csv, annular-lid-LN.csv, the
box's top 0.5 d above the lid). `compare` measures one such run and sets its mid-height
slab against simple shear at the slab's solid fraction (the reference sweep's
results.csv, docs/img/annular-reference.csv), writing docs/img/annular-shear-LN.csv.
"""

import math
import os
import random
import re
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
SUFFIX = ""              # of the grains' and the lid's files: "" for the five-layer cell


def configure(layers):
    """The cell with `layers` layers of grains (5: the example as committed): the layers,
    the lid, the mid-height slab and the profile's layers, and the files' suffix."""
    global GRAIN_LAYERS, Z_LID, MID_Z, PROFILE_BINS, SUFFIX, STEADY_STRAIN
    layers = int(layers)
    if layers == 5:
        return
    GRAIN_LAYERS = [1.55 + 1.2 * k for k in range(layers)]
    Z_LID = GRAIN_LAYERS[-1] + 1.15
    centre = 0.5 * (Z_FLOOR + Z_LID)
    MID_Z = (centre - 1.0, centre + 1.0)
    PROFILE_BINS = [(1.0 + k, 2.0 + k) for k in range(int(Z_LID - Z_FLOOR) - 1)]
    SUFFIX = f"-L{layers}"
    # Momentum crosses the gap G in a time ∝ G²: the nominal strain ω r t / G to a steady
    # state grows as G.
    STEADY_STRAIN *= (Z_LID - Z_FLOOR) / 7.0


def ring_points(radii, z, spacing, twist=0.0):
    """Points on circles of the given radii at height z, at least `spacing` apart round."""
    for r in radii:
        n = int(2 * math.pi * r / spacing)
        for k in range(n):
            phi = twist + 2 * math.pi * k / n
            yield r * math.cos(phi), r * math.sin(phi), z


def write_csv(path, points, speed=0.0):
    """One sphere of diameter 1 a line; with `speed`, velocities drawn N(0, speed²) per
    component (seeded: the files are reproducible), so the grains meet the rough layers."""
    rng = random.Random(1)
    with open(path, "w") as f:
        f.write("x,y,z,diameter,vx,vy,vz\n")
        for x, y, z in points:
            v = [rng.gauss(0.0, speed) if speed else 0.0 for _ in range(3)]
            f.write(f"{x:.12g},{y:.12g},{z:.12g},1,{v[0]:.6g},{v[1]:.6g},{v[2]:.6g}\n")


def rings():
    write_csv(HERE / "annular-floor.csv", ring_points(ROUGH_RINGS, Z_FLOOR, 1.0))
    write_csv(HERE / f"annular-lid{SUFFIX}.csv",
              ring_points(ROUGH_RINGS, Z_LID, 1.0, twist=0.05))
    grains = [p for i, z in enumerate(GRAIN_LAYERS)
              for p in ring_points(GRAIN_RINGS, z, 1.05, twist=0.3 * i)]
    write_csv(HERE / f"annular-grains{SUFFIX}.csv", grains, speed=0.5)


def run(omega, time, out):
    text = SCENARIO.read_text()
    # Snapshots every 0.5/ω: about half a unit of strain apart at mid radius.
    for pattern, value in ((r"angular_velocity = \[0\.0, 0\.0, [0-9.]+\]",
                            f"angular_velocity = [0.0, 0.0, {omega}]"),
                           (r"(?m)^time = [0-9.]+", f"time = {time}"),
                           (r"(?m)^snapshot_interval = [0-9.]+",
                            f"snapshot_interval = {0.5 / float(omega):.6g}"),
                           (r"(?m)^hi = \[8\.5, 8\.5, 8\.0\]",
                            f"hi = [8.5, 8.5, {Z_LID + 0.5:.6g}]"),
                           (r'file = "annular-grains.csv"', f'file = "annular-grains{SUFFIX}.csv"'),
                           (r'file = "annular-lid.csv"', f'file = "annular-lid{SUFFIX}.csv"')):
        text, count = re.subn(pattern, value, text)
        assert count == 1, f"{SCENARIO.name}: no single match for {pattern}"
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


# The mid-height slab where the solid fraction and the shear rate are measured: 2.5 d from
# the rough layers' centres and about 1 d from the side walls.
MID_Z, MID_R = (3.0, 5.0), (5.0, 7.1)
STEADY_STRAIN = 35.0     # the nominal strain ω r_m t / G at mid radius from which a run is steady
PROFILE_BINS = [(1.0 + k, 2.0 + k) for k in range(6)]   # layers of 1 d (radially in MID_R)


def measure(out):
    """The steady means of one run (directory `annular-omega-W`): the grains' loads on the
    lid and the floor, the side walls' torque (thermo), and at mid-height the solid fraction
    and the shear rate dΩ/dz (Ω = u_θ / r the grains' angular velocity); the profiles of Ω
    and of the solid fraction over the layers."""
    import numpy as np
    omega = float(Path(out).name.rsplit("-", 1)[1])
    text = SCENARIO.read_text()
    dt = float(text.split("timestep = ")[1].split()[0])
    gap, r_mid = Z_LID - Z_FLOOR, 0.5 * (R_IN + R_OUT)
    t0 = STEADY_STRAIN * gap / (omega * r_mid)
    names = ("lid_torque", "floor_torque", "lid_load", "floor_load", "shear_rate", "phi",
             "temperature")
    series = {k: [] for k in names}
    spin_profile, phi_profile = [], []
    area = math.pi * (MID_R[1]**2 - MID_R[0]**2)      # the layers are taken in MID_R too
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
        series["floor_load"].append(-np.sum(f["fz"][floor]))
        r = np.hypot(x, y)
        spin = (x * f["vy"] - y * f["vx"]) / r**2
        mid = grain & (z > MID_Z[0]) & (z < MID_Z[1]) & (r > MID_R[0]) & (r < MID_R[1])
        slope, intercept = np.polyfit(z[mid], spin[mid], 1)
        series["shear_rate"].append(slope)
        # The translational temperature about the slab's mean flow u = Ω(z) ẑ × x.
        flow = slope * z[mid] + intercept
        c = [f["vx"][mid] + flow * y[mid], f["vy"][mid] - flow * x[mid], f["vz"][mid]]
        c = [ci - ci.mean() if k == 2 else ci for k, ci in enumerate(c)]
        series["temperature"].append(np.mean(c[0]**2 + c[1]**2 + c[2]**2) / 3)
        volume = math.pi * (MID_R[1]**2 - MID_R[0]**2) * (MID_Z[1] - MID_Z[0])
        series["phi"].append(np.sum(mid) * math.pi / 6 / volume)
        ring = grain & (r > MID_R[0]) & (r < MID_R[1])
        layers = [ring & (z >= lo) & (z < hi) for lo, hi in PROFILE_BINS]
        spin_profile.append([spin[m].mean() / omega if m.any() else 0.0 for m in layers])
        phi_profile.append([np.sum(m) * math.pi / 6 / area for m in layers])
    thermo = read_thermo(out)
    steady = thermo["time"] >= t0
    row = {"omega": omega, "samples": len(series["phi"]), "from_time": t0,
           "to_time": float(thermo["time"][-1])}
    for k, v in series.items():
        row[k], row[k + "_error"] = mean_error(v)
    row["walls_torque"], row["walls_torque_error"] = mean_error(
        thermo["outer_tz"][steady] + thermo["inner_tz"][steady])
    # The torque through the mid-height plane: between the lid's and the floor's (the side
    # walls take the difference); half that difference is added to its error.
    t_mid = 0.5 * (row["lid_torque"] + row["floor_torque"])
    t_mid_error = math.hypot(0.5 * abs(row["lid_torque"] - row["floor_torque"]),
                             row["lid_torque_error"])
    # A local Bagnold law τ = c_τ ρ_s d² γ̇², σ = c_σ ρ_s d² γ̇² with γ̇(r) = r dΩ/dz gives
    # T = 2π c_τ ρ_s Ω'² (R₂⁵ − R₁⁵)/5 and N = 2π c_σ ρ_s Ω'² (R₂⁴ − R₁⁴)/4.
    rho_s, rate = 6 / math.pi, row["shear_rate"]
    rel_rate = 2 * row["shear_rate_error"] / rate          # the rate enters squared
    t_unit = 2 * math.pi * rho_s * rate**2 * (R_OUT**5 - R_IN**5) / 5
    n_unit = 2 * math.pi * rho_s * rate**2 * (R_OUT**4 - R_IN**4) / 4
    row["shear_star"] = t_mid / t_unit
    row["shear_star_error"] = row["shear_star"] * math.hypot(t_mid_error / t_mid, rel_rate)
    row["normal_star"] = row["lid_load"] / n_unit
    row["normal_star_error"] = row["normal_star"] * math.hypot(
        row["lid_load_error"] / row["lid_load"], rel_rate)
    row["temperature_star"] = row["temperature"] / rate**2 / (0.5 * (MID_R[0] + MID_R[1]))**2
    row["temperature_star_error"] = row["temperature_star"] * math.hypot(
        row["temperature_error"] / row["temperature"], rel_rate)
    # The mean normal stress on the lid over ρ_s T (T from the mid-height slab).
    row["pressure_over_temperature"] = row["lid_load"] / (
        math.pi * (R_OUT**2 - R_IN**2) * rho_s * row["temperature"])
    row["pressure_over_temperature_error"] = row["pressure_over_temperature"] * math.hypot(
        row["lid_load_error"] / row["lid_load"], row["temperature_error"] / row["temperature"])
    row["ratio"] = row["shear_star"] / row["normal_star"]
    row["ratio_error"] = row["ratio"] * math.hypot(t_mid_error / t_mid,
                                                   row["lid_load_error"] / row["lid_load"])
    spin_profile = np.array(spin_profile)
    data = {"spin": spin_profile, "phi": np.array(phi_profile),
            # dΩ/dz / ω between neighbouring layers, frame by frame (their fluctuations
            # are correlated: the error of the difference is taken from its own blocks)
            "rate": np.diff(spin_profile, axis=1)}
    profiles = {}
    for name, values in data.items():
        pairs = [mean_error(values[:, j]) for j in range(values.shape[1])]
        profiles[name] = np.array([p[0] for p in pairs])
        profiles[name + "_error"] = np.array([p[1] for p in pairs])
    return row, profiles


def local(row, profiles):
    """The local rheology between neighbouring layers j, j + 1 of the profile: the plane
    between them, its solid fraction (the two layers' mean), the local rate
    dΩ/dz = ω (Ω_{j+1} − Ω_j)/ω / 1 d, and the lid's stresses made non-dimensional with it.
    With frictionless side walls and no gravity the torque T and the load N are the same
    through every horizontal plane (the floor's load and torque check it)."""
    rho_s, omega = 6 / math.pi, row["omega"]
    out = []
    for j in range(len(PROFILE_BINS) - 1):
        rate = omega * profiles["rate"][j]
        rate_error = omega * profiles["rate_error"][j]
        t_unit = 2 * math.pi * rho_s * rate**2 * (R_OUT**5 - R_IN**5) / 5
        n_unit = 2 * math.pi * rho_s * rate**2 * (R_OUT**4 - R_IN**4) / 4
        rel = 2 * rate_error / rate
        shear, normal = row["lid_torque"] / t_unit, row["lid_load"] / n_unit
        out.append({
            "omega": omega, "z": PROFILE_BINS[j][1],
            "phi": 0.5 * (profiles["phi"][j] + profiles["phi"][j + 1]),
            "phi_error": 0.5 * math.hypot(profiles["phi_error"][j], profiles["phi_error"][j + 1]),
            "shear_rate": rate, "shear_rate_error": rate_error,
            "shear_star": shear,
            "shear_star_error": shear * math.hypot(rel, row["lid_torque_error"] / row["lid_torque"]),
            "normal_star": normal,
            "normal_star_error": normal * math.hypot(rel, row["lid_load_error"] / row["lid_load"]),
        })
    return out


def write_table(path, rows):
    keys = list(rows[0])
    with open(path, "w") as f:
        f.write(",".join(keys) + "\n")
        for r in rows:
            f.write(",".join(f"{r[k]:.6g}" for k in keys) + "\n")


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

    measured = sorted((measure(o) for o in outs), key=lambda m: m[0]["omega"])
    rows = [m[0] for m in measured]
    planes = [p for m in measured for p in local(*m)]
    img = ROOT / "docs/img"
    write_table(img / "annular-shear.csv", rows)
    write_table(img / "annular-shear-local.csv", planes)
    for r in rows + planes:
        print(" ".join(f"{k}={v:.4g}" for k, v in r.items()))
    w = np.array([r["omega"] for r in rows])
    fits = {}
    rate = np.array([r["shear_rate"] for r in rows])
    for q in ("lid_torque", "lid_load", "shear_rate", "temperature"):
        y, e = [r[q] for r in rows], [r[q + "_error"] for r in rows]
        fits[q] = power_law(w, y, e)
        print(f"{q} ∝ ω^n: n = {fits[q][0]:.3f} ± {fits[q][1]:.3f}")
        if q != "shear_rate":
            n, dn, _ = power_law(rate, y, e)
            print(f"{q} ∝ (dΩ/dz)^n: n = {n:.3f} ± {dn:.3f} (the rate's own error left out)")
    fig, ((left, middle), (right, state)) = plt.subplots(2, 2, figsize=(12, 9))
    for q, label, colour in (("lid_torque", "torque T on the lid", "C0"),
                             ("lid_load", "normal load N on the lid", "C1")):
        y, e = [r[q] for r in rows], [r[q + "_error"] for r in rows]
        left.errorbar(w, y, yerr=e, fmt="o", color=colour, label=label)
        n, dn, a = fits[q]
        ws = np.geomspace(w.min() / 1.2, w.max() * 1.2, 50)
        left.plot(ws, a * ws**n, "-", color=colour, lw=0.8,
                  label=f"fit ∝ ω^({n:.3f} ± {dn:.3f})")
    left.set_xscale("log")
    left.set_yscale("log")
    left.set_xlabel("lid angular velocity ω")
    left.set_ylabel("T (m d² t⁻²), N (m d t⁻²)")
    left.set_title("lid loads against rate")
    left.legend(fontsize=8)
    z = [0.5 * (lo + hi) for lo, hi in PROFILE_BINS]
    for k, (r, prof) in enumerate(measured):
        middle.plot(prof["spin"], z, "o-", color=f"C{k}", label=f"Ω/ω, ω = {r['omega']:g}")
        middle.plot(prof["phi"], z, "s--", mfc="none", color=f"C{k}", label=f"ν, ω = {r['omega']:g}")
    middle.axhspan(*MID_Z, color="0.9")
    middle.set_xlabel("grains' Ω/ω (solid), solid fraction ν (dashed), per 1 d layer")
    middle.set_ylabel("height z (floor centres 0.5, lid 7.5)")
    middle.set_title("profiles (grey: the mid-height slab)")
    middle.legend(fontsize=7)
    for q, label, colour, marker in (("shear_star", "cell: τ*", "C0", "o"),
                                     ("normal_star", "cell: σ*", "C1", "s")):
        for k, r in enumerate(rows):
            pts = [p for p in planes if p["omega"] == r["omega"] and p["shear_rate"] > 0]
            right.errorbar([p["phi"] for p in pts], [p[q] for p in pts],
                           yerr=[p[q + "_error"] for p in pts],
                           xerr=[p["phi_error"] for p in pts], fmt=marker, ms=4 + k,
                           mfc="none" if k else colour, color=colour,
                           label=f"{label} (ω = {r['omega']:g}, planes between layers)")
    ref = read_reference(reference) if reference else None
    if ref:
        right.errorbar(ref["nu"], ref["shear"], yerr=ref["shear_error"], fmt="o--", mfc="none",
                       color="C0", label="simple shear: −P_xy*")
        right.errorbar(ref["nu"], ref["normal"], yerr=ref["normal_error"], fmt="s--", mfc="none",
                       color="C1", label="simple shear: P_yy*")
    label_axes(right, "solid fraction ν (cell: the two layers beside each plane)",
               "stress / (ρ_s d² γ̇²)", "against Lees–Edwards simple shear")
    # Rate-free comparisons: the mean normal stress over ρ_s T (an equation of state) and
    # the stress ratio τ/σ, at the mid-height slab's solid fraction.
    phi = [r["phi"] for r in rows]
    state.errorbar(phi, [r["pressure_over_temperature"] for r in rows],
                   yerr=[r["pressure_over_temperature_error"] for r in rows],
                   xerr=[r["phi_error"] for r in rows], fmt="s", color="C2",
                   label="cell: σ̄ / (ρ_s T), mid-height slab")
    state.errorbar(phi, [r["ratio"] for r in rows], yerr=[r["ratio_error"] for r in rows],
                   xerr=[r["phi_error"] for r in rows], fmt="o", color="C3",
                   label="cell: τ/σ (c_τ / c_σ)")
    if ref:
        nu = np.array(ref["nu"])
        state.plot(nu, np.array(ref["normal"]) / np.array(ref["temperature"]), "s--",
                   mfc="none", color="C2", label="simple shear: P_yy / (ρ_s T)")
        state.plot(nu, np.array(ref["shear"]) / np.array(ref["normal"]), "o--", mfc="none",
                   color="C3", label="simple shear: −P_xy / P_yy")
    label_axes(state, "solid fraction ν", "σ / (ρ_s T) and τ/σ", "without the shear rate")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(img / f"annular-shear.{ext}", dpi=100)
    return rows, fits


def label_axes(ax, x, y, title):
    """A log-scaled panel's labels, title and legend."""
    ax.set_yscale("log")
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title(title)
    ax.legend(fontsize=7)


def compare(out, reference):
    """One run's mid-height slab against simple shear at the slab's solid fraction: the
    reference interpolated log-linearly in ν between its two nearest points; printed and
    written, with the ratios, to docs/img/annular-shear{SUFFIX}.csv."""
    import numpy as np
    row, _ = measure(out)
    ref = read_reference(reference)
    nu = np.array(ref["nu"])
    k = int(np.clip(np.searchsorted(nu, row["phi"]), 1, len(nu) - 1))
    w = (row["phi"] - nu[k - 1]) / (nu[k] - nu[k - 1])
    for name, key in (("shear", "shear_star"), ("normal", "normal_star"),
                      ("temperature", "temperature_star")):
        y = np.array(ref[name])
        simple = float(np.exp((1 - w) * np.log(y[k - 1]) + w * np.log(y[k])))
        row[f"simple_shear_{name}"] = simple
        row[f"{key}_over_simple_shear"] = row[key] / simple
    write_table(ROOT / "docs/img" / f"annular-shear{SUFFIX}.csv", [row])
    print(" ".join(f"{k}={v:.4g}" for k, v in row.items()))


def read_reference(path):
    """The simple-shear study's results.csv: ν and the two stresses with errors."""
    import csv
    out = {"nu": [], "shear": [], "shear_error": [], "normal": [], "normal_error": [],
           "temperature": []}
    for r in csv.DictReader(open(path)):
        out["nu"].append(float(r["nu"]))
        out["shear"].append(float(r["shear_stress*"]))
        out["shear_error"].append(float(r["shear_stress*_error"]))
        out["normal"].append(float(r["P_yy*"]))
        out["normal_error"].append(float(r["P_yy*_error"]))
        out["temperature"].append(float(r["T*"]))
    return out


if __name__ == "__main__":
    args = sys.argv[1:]
    if "--layers" in args:
        k = args.index("--layers")
        configure(args[k + 1])
        del args[k:k + 2]
    reference = args.pop(args.index("--reference") + 1) if "--reference" in args else None
    args = [a for a in args if a != "--reference"]
    command, args = (args[0], args[1:]) if args else ("", [])
    if command == "rings":
        rings()
    elif command == "run" and len(args) == 3:
        run(*args)
    elif command == "analyse" and args:
        analyse(args, reference)
    elif command == "compare" and len(args) == 1 and reference:
        compare(args[0], reference)
    else:
        sys.exit(__doc__)
