"""The inclined chute (examples/engineering/chute.toml): settled pile, runs, analysis.

    python3 examples/engineering/chute_profile.py pile OUT [--height H]                # the two CSV files
    python3 examples/engineering/chute_profile.py run THETA OUT [T1 T2] [--height H] [--kick U] [--continue]
    python3 examples/engineering/chute_profile.py analyse OUT... [--name NAME]   # table, CSV, figures
    python3 examples/engineering/chute_profile.py lammps THETA OUT [T1 T2] [--height H]

`pile` fills a 10 d × 10 d periodic box with 2,900 spheres under vertical gravity (run in
OUT), then cuts the settled packing: the spheres centred in the slab 5 ≤ z < 6.2 become
the rough base (chute-base.csv, frozen in the scenario), the 2,000 lowest above it the
grains (chute-pile.csv), both moved down by 4.5 d so the base's lowest centres sit at
z ≈ 0.5 on the box's floor; the grains are given a Bagnold velocity profile of surface
speed 2 √(g d) along x, so that every angle starts flowing (a pile at rest need not start
below θ_start). `run` writes the scenario tilted to THETA degrees, runs it to
t = T1 (default 150: the start of the flow) and continues it with `--resume` to t = T2
(default 350): the profile of the continued part (the averaging window T1 < t ≤ T2) is
OUT/profile.csv, and OUT/window.txt keeps T1 and T2. GRAINFLOW names the
binary (default target/release/grainflow). `analyse` reads the runs (numpy; matplotlib
for the figures) and writes docs/img/NAME.csv and docs/img/NAME.{png,svg} (NAME: chute)
(docs/chute.md explains every number).

`lammps` runs the same pile and law in LAMMPS (`lmp`, its granular chute benchmark's
`gran/hooke/history` with the tangential dashpot off, the base frozen with `fix freeze`),
to T1 and on to T2 with a profile every 0.5 time units, and prints its Bagnold fit beside
the grainflow run's: the engines side by side on one model (docs/chute.md).

`--height H` (default 20) makes the layer H d deep, N = 100 H grains on the same base:
`pile` then fills a 3H d tall box with 900 + 100 H spheres and writes
chute-base-HH.csv and chute-pile-HH.csv (surface speed 2 (H/20)^{3/2}), and `run` uses
them in a box H + 30 d tall. `--kick U` starts a run's grains on the Bagnold profile of
surface speed U instead (a copy of the pile, OUT.pile.csv), to start near the angle's own
flow. `--continue` continues the run in OUT, checkpointed at T1, to T2: a later window.
"""

import math
import os
import re
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
SCENARIO = HERE / "chute.toml"

# The cut of the settled packing (pile): base slab [BASE_LO, BASE_LO + BASE_THICKNESS),
# everything moved down by SHIFT, the layer's grains kept above the slab.
BASE_LO, BASE_THICKNESS, SHIFT = 5.0, 1.2, 4.5
KICK = 2.0    # the H = 20 grains' starting surface speed (√(g d)), a Bagnold profile below it
BASE_TOP = BASE_THICKNESS + 0.5   # the base's highest centres once moved: z = 1.7
# The default times of a run: each angle flows from the pile to FLOW_START, then the
# profile and the steadiness check are taken over FLOW_START < t ≤ FLOW_END.
FLOW_START, FLOW_END = 150.0, 350.0


class Layer:
    """A layer of nominal depth H (N d²/(L_x L_y), the paper's H) on the 10 d × 10 d base:
    its grain count, pile files and box. H = 20 is the shipped example (chute.toml's own
    files and box)."""

    def __init__(self, height=20):
        self.height = int(height)
        self.grains = 100 * self.height
        suffix = "" if self.height == 20 else f"-H{self.height}"
        self.base_file = HERE / f"chute-base{suffix}.csv"
        self.pile_file = HERE / f"chute-pile{suffix}.csv"
        self.box_top = self.height + 20.0 if self.height == 20 else self.height + 30.0
        self.kick = KICK * (self.height / 20) ** 1.5


def binary():
    return os.environ.get("GRAINFLOW", str(ROOT / "target/release/grainflow"))


def fill_scenario(layer):
    """The fill: the scenario's box made 3H d tall, its contact law, 900 + 100 H spheres
    (2,900 at H = 20) dropped at 3 √(gd) from random places under vertical gravity; 25 time
    units × H/20 settle them."""
    text = SCENARIO.read_text()
    head = text[: text.index("[[particles]]")]
    tall = 3 * layer.height
    settle = 25.0 * layer.height / 20
    for pattern, value in ((r"(?m)^time = .*", f"time = {settle}"),
                           (r"(?m)^profile = .*\n", ""),
                           (r"(?m)^hi = .*", f"hi = [10.0, 10.0, {tall:.1f}]"),
                           (r"(?m)^gravity = .*", "gravity = [0.0, 0.0, -1.0]")):
        head, count = re.subn(pattern, value, head)
        assert count == 1, f"{SCENARIO.name}: no single match for {pattern}"
    return head + f"""[[particles]]
kind = "random"
count = {900 + layer.grains}
region = {{ lo = [0.0, 0.0, 0.5], hi = [10.0, 10.0, {tall - 0.5:.1f}] }}
diameter = 1.0
material = "grain"
velocity = {{ distribution = "constant", value = [0.0, 0.0, -3.0] }}
"""


def read_data_atoms(path):
    """The (x, y, z) of every atom of a grainflow final.data (LAMMPS atom_style sphere)."""
    lines = Path(path).read_text().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("Atoms")) + 2
    atoms = []
    for line in lines[start:]:
        if not line.strip():
            break
        f = line.split()
        atoms.append((float(f[4]), float(f[5]), float(f[6])))
    return atoms


def write_spheres(path, points, kick=None):
    """The spheres moved down by SHIFT; with `kick = (z0, z1, u)` each gets the velocity
    u_x = u (1 − (1 − s)^{3/2}), s = (z − z0)/(z1 − z0), a Bagnold profile of surface speed
    u over the pile z0 … z1, so that every angle starts from a flowing state."""
    with open(path, "w") as f:
        f.write("x,y,z,diameter,vx\n")
        for x, y, z in points:
            z -= SHIFT
            s = min(max((z - kick[0]) / (kick[1] - kick[0]), 0.0), 1.0) if kick else 0.0
            u = kick[2] * (1 - (1 - s) ** 1.5) if kick else 0.0
            f.write(f"{x:.12g},{y:.12g},{z:.12g},1,{u:.6g}\n")


def pile(out, layer):
    scenario = HERE / ".chute-fill.toml"
    scenario.write_text(fill_scenario(layer))
    try:
        subprocess.run([binary(), "run", str(scenario), "-o", out, "--threads", "1",
                        "--quiet"], check=True)
    finally:
        scenario.unlink()
    atoms = read_data_atoms(Path(out) / "final.data")
    top = BASE_LO + BASE_THICKNESS
    base = [a for a in atoms if BASE_LO <= a[2] < top]
    above = sorted((a for a in atoms if a[2] >= top), key=lambda a: a[2])
    assert len(above) >= layer.grains, f"only {len(above)} spheres above the base slab"
    write_spheres(layer.base_file, base)
    grains = above[:layer.grains]
    write_spheres(layer.pile_file, grains,
                  kick=(top - SHIFT, grains[-1][2] - SHIFT, layer.kick))
    print(f"base {len(base)} spheres, grains {layer.grains} (top centre "
          f"{above[layer.grains - 1][2] - SHIFT:.2f})")


def tilted(theta, time, layer, pile_file):
    """The scenario with gravity at THETA degrees about y, the end time TIME, the layer's
    box (profile bins of d/2) and base, and the grains from `pile_file`."""
    t = math.radians(float(theta))
    text = SCENARIO.read_text()
    bins = int(round(2 * layer.box_top))
    for pattern, value in ((r"(?m)^gravity = .*",
                            f"gravity = [{math.sin(t):.15g}, 0.0, {-math.cos(t):.15g}]"),
                           (r"(?m)^time = .*", f"time = {time}"),
                           (r"(?m)^hi = .*", f"hi = [10.0, 10.0, {layer.box_top:.1f}]"),
                           (r"bins = 80,", f"bins = {bins},"),
                           (r'(?m)^file = "chute-base.csv"', f'file = "{layer.base_file}"'),
                           (r'(?m)^file = "chute-pile.csv"', f'file = "{pile_file}"')):
        text, count = re.subn(pattern, value, text)
        assert count == 1, f"{SCENARIO.name}: no single match for {pattern}"
    return text


def kicked_pile(layer, kick, out):
    """The layer's pile with its velocities scaled to the surface speed `kick`, beside OUT
    (OUT.pile.csv: a run's folder holds only its own outputs)."""
    path = Path(out).resolve().with_name(Path(out).name + ".pile.csv")
    lines = layer.pile_file.read_text().splitlines()
    with open(path, "w") as f:
        f.write(lines[0] + "\n")
        for line in lines[1:]:
            *head, vx = line.split(",")
            f.write(",".join(head + [f"{float(vx) * kick / layer.kick:.6g}"]) + "\n")
    return path


def run(theta, out, start=FLOW_START, end=FLOW_END, layer=None, kick=None, again=False):
    """One angle: the flow to `start`, then its continuation to `end`, whose profile is the
    averaging window; OUT/window.txt keeps the window for `analyse`. With `again` the run
    in OUT (checkpointed at `start`) is only continued to `end`: a later window."""
    layer = layer or Layer()
    scenario = HERE / f".chute-{theta}-H{layer.height}.toml"
    Path(out).mkdir(parents=True, exist_ok=True)
    Path(out, "window.txt").unlink(missing_ok=True)
    pile_file = layer.pile_file if kick is None else kicked_pile(layer, float(kick), out)
    segments = [(end, ["--resume"])] if again else [(start, []), (end, ["--resume"])]
    try:
        for time, extra in segments:
            scenario.write_text(tilted(theta, time, layer, pile_file))
            subprocess.run([binary(), "run", str(scenario), "-o", out, "--threads", "1",
                            "--quiet"] + extra, check=True)
    finally:
        scenario.unlink()
    Path(out, "window.txt").write_text(f"{start} {end}\n")


LAMMPS_DECK = """# Silbert's chute (model L3) on grainflow's pile: written by chute_profile.py lammps
units           lj
atom_style      sphere
boundary        p p f
newton          off
comm_modify     vel yes
read_data       chute.data
group           grains type 1
group           base type 2
pair_style      gran/hooke/history 200000.0 NULL 50.0 NULL 0.5 0
pair_coeff      * *
neighbor        0.2 bin
neigh_modify    delay 0 every 1 check yes exclude type 2 2
timestep        2.5e-4
fix             move grains nve/sphere
fix             freeze base freeze
fix             walls grains wall/gran hooke/history 200000.0 NULL 50.0 NULL 0.5 0 zplane 0.0 {top}
fix             gravity grains gravity 1.0 vector {gx} 0.0 {gz}
compute         ke grains ke
thermo_style    custom step time c_ke
thermo_modify   norm no
thermo          2000
run             {steps1}
compute         slabs all chunk/atom bin/1d z 0.0 0.5 units box
fix             profile all ave/chunk 100 20 2000 slabs vx density/number file profile.txt
run             {steps2}
"""


def lammps(theta, out, start=FLOW_START, end=FLOW_END, layer=None):
    """The same pile, law and angle in LAMMPS: to `start`, then on to `end` with a slab
    profile (d/2) every 0.5 time units; prints the Bagnold fit of the window's mean
    velocity profile and the bulk solid fraction, and writes them to OUT/lammps.txt."""
    import numpy as np
    layer = layer or Layer()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    base = np.loadtxt(layer.base_file, delimiter=",", skiprows=1, ndmin=2)
    pile = np.loadtxt(layer.pile_file, delimiter=",", skiprows=1, ndmin=2)
    atoms = [(1, row) for row in pile] + [(2, row) for row in base]
    with open(out / "chute.data", "w") as f:
        f.write(f"grainflow chute pile, H = {layer.height}\n\n{len(atoms)} atoms\n2 atom types\n\n"
                f"0 10 xlo xhi\n0 10 ylo yhi\n0 {layer.box_top} zlo zhi\n\nAtoms # sphere\n\n")
        for k, (kind, r) in enumerate(atoms, 1):
            f.write(f"{k} {kind} {r[3]} {6 / math.pi:.15g} {r[0]:.12g} {r[1]:.12g} {r[2]:.12g}\n")
        f.write("\nVelocities\n\n")
        for k, (kind, r) in enumerate(atoms, 1):
            vx = r[4] if kind == 1 else 0.0
            f.write(f"{k} {vx:.8g} 0 0 0 0 0\n")
    t = math.radians(float(theta))
    dt = 2.5e-4
    steps1 = int(round(float(start) / dt))
    steps2 = int(round((float(end) - float(start)) / dt))
    (out / "in.chute").write_text(LAMMPS_DECK.format(
        top=layer.box_top, gx=f"{math.sin(t):.15g}", gz=f"{-math.cos(t):.15g}",
        steps1=steps1, steps2=steps2))
    with open(out / "log.txt", "w") as log:
        subprocess.run(["lmp", "-in", "in.chute", "-log", "none"], cwd=out, check=True,
                       stdout=log)
    z, n, vx = read_ave_chunk(out / "profile.txt")
    phi_b, z_s, _ = free_surface(z, n * math.pi / 6)
    fit = (z > BASE_TOP) & (z < z_s - 2.0)
    a, z0, rms = bagnold(z[fit], vx[fit], z_s)
    h = z_s - z0
    a_bag = 3 * a / (2 * math.sqrt(6 / math.pi * phi_b * math.sin(t)))
    text = (f"theta={float(theta):g} window={start}-{end} phi_bulk={phi_b:.4f} surface={z_s:.2f} "
            f"base_level={z0:.2f} height={h:.2f} bagnold_a={a:.5f} u_surface={a * h**1.5:.3f} "
            f"fit_rms_over_u_surface={rms / (a * h**1.5):.4f} a_bag={a_bag:.4f}\n")
    (out / "lammps.txt").write_text(text)
    print(text, end="")


def read_ave_chunk(path):
    """The time mean of a LAMMPS `fix ave/chunk` file of bin/1d chunks with the values
    density/number and vx, over every frame in it, weighting vx by the count: (z, n, vx)."""
    import numpy as np
    frames, rows = [], []
    for line in Path(path).read_text().splitlines():
        if line.startswith("#"):
            continue
        f = line.split()
        if len(f) == 3:          # a frame's header: timestep, chunks, total count
            if rows:
                frames.append(np.array(rows))
            rows = []
        else:                    # chunk, coordinate, count, vx, density/number
            rows.append([float(v) for v in f[1:5]])
    frames.append(np.array(rows))
    stack = np.array(frames)
    z = stack[0, :, 0]
    count = stack[:, :, 1].sum(axis=0)
    vx = np.where(count > 0, (stack[:, :, 1] * stack[:, :, 2]).sum(axis=0) / np.maximum(count, 1e-300), 0.0)
    n = stack[:, :, 3].mean(axis=0)
    return z, n, vx


def read_csv(path):
    """A CSV file of numbers as {column: array}."""
    import numpy as np
    names = Path(path).read_text().splitlines()[0].split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return dict(zip(names, data.T))


def angle(out):
    """The chute angle (degrees) of a run, from the gravity of its kept scenario copy."""
    text = (Path(out) / "scenario.toml").read_text()
    g = [float(v) for v in re.search(r"(?m)^gravity = \[(.*)\]", text).group(1).split(",")]
    return math.degrees(math.atan2(g[0], -g[2]))


def grain_count(out):
    """The number of moving grains of a run: its summary's spheres less the base's (the
    first `file` of its kept scenario copy, relative to this folder unless absolute)."""
    import json
    summary = json.loads((Path(out) / "summary.json").read_text())
    text = (Path(out) / "scenario.toml").read_text()
    base = HERE / re.search(r'(?m)^file = "(.*)"', text).group(1)
    return summary["particles"] - (len(base.read_text().splitlines()) - 1)


def free_surface(z, phi):
    """The bulk solid fraction φ_b, the free surface z_s and the bulk slabs of a solid
    fraction profile over slab centres z: z_s = z_b + ∫φ dz / φ_b (z_b = BASE_TOP, the
    base's highest centres) is the top of a step profile of the same content, iterated
    with φ_b the mean over the middle half of the layer (the `mid` mask)."""
    import numpy as np
    width = z[1] - z[0]
    grains = z > BASE_TOP
    content = float(np.sum(phi[grains]) * width)
    phi_b = float(np.median(phi[grains & (phi > 0.3)]))
    for _ in range(5):
        z_s = BASE_TOP + content / phi_b
        mid = (z > BASE_TOP + 0.25 * (z_s - BASE_TOP)) & (z < BASE_TOP + 0.75 * (z_s - BASE_TOP))
        phi_b = float(np.mean(phi[mid]))
    return phi_b, z_s, mid


def bagnold(z, u, z_surface):
    """The least-squares Bagnold profile u = A (h^{3/2} − (h − (z − z0))^{3/2}) above z0
    and u = 0 below, h = z_surface − z0, over the given points: A and the level z0 where
    the flow starts (searched on a 0.01 d grid within 2 d of the lowest point, A linear
    for each): (A, z0, rms residual)."""
    import numpy as np
    best = None
    for z0 in np.arange(z.min() - 2.0, z.min() + 2.0, 0.01):
        h = z_surface - z0
        shape = np.where(z > z0, h**1.5 - np.clip(h - (z - z0), 0.0, None)**1.5, 0.0)
        a = float(shape @ u / (shape @ shape))
        rms = float(np.sqrt(np.mean((u - a * shape)**2)))
        if best is None or rms < best[2]:
            best = (a, float(z0), rms)
    return best


def measure(out):
    """One angle's steady means from its profile (the averaging window) and thermo."""
    import numpy as np
    theta = angle(out)
    c, s = math.cos(math.radians(theta)), math.sin(math.radians(theta))
    prof = read_csv(Path(out) / "profile.csv")
    thermo = read_csv(Path(out) / "thermo.csv")
    z, phi, u = prof["position"], prof["solid_fraction"], prof["u_x"]
    width = z[1] - z[0]
    phi_b, z_s, mid = free_surface(z, phi)
    row = {"theta": theta, "nominal_height": grain_count(out) / 100, "phi_bulk": phi_b,
           "phi_bulk_error": float(np.mean(prof["solid_fraction_error"][mid])),
           "phi_bulk_spread": float(np.std(phi[mid], ddof=1)), "surface": z_s}
    # The Bagnold fit over the flowing layer less its top 2 d (the dilute surface).
    fit = (z > BASE_TOP) & (z < z_s - 2.0)
    a, z0, rms = bagnold(z[fit], u[fit], z_s)
    h = z_s - z0
    row.update({"base_level": z0, "height": h, "bagnold_a": a,
                "u_surface": a * h**1.5, "fit_rms_over_u_surface": rms / (a * h**1.5)})
    # Depth-averaged speed over the layer and the flow rule's Froude number.
    layer = (z > z0) & (z < z_s)
    u_mean = float(np.sum(phi[layer] * u[layer]) / np.sum(phi[layer]))
    row.update({"u_mean": u_mean, "froude": u_mean / math.sqrt(c * h)})
    # The inertial number of the Bagnold profile, uniform in depth: γ̇ d / √(p/ρ_s) with
    # γ̇ = (3/2) A √(h − ζ) and p = φ_b g cos θ (h − ζ) (ρ_s = 1 in these units' ratio).
    row["inertial_number"] = 1.5 * a / math.sqrt(phi_b * c)
    # Normal and shear stress against the weight above: g cos θ ∫_z^∞ ρ_s φ dz' (the
    # measured φ, frozen base included, which lies below every bulk bin) and its sin θ.
    rho_s = 6 / math.pi
    above = rho_s * (np.cumsum(phi[::-1])[::-1] - 0.5 * phi) * width
    for key, load, comp in (("normal", c, "p_zz"), ("shear", s, "p_xz")):
        ratio = -prof[comp][mid] / (load * above[mid]) if comp == "p_xz" else \
            prof[comp][mid] / (load * above[mid])
        err = prof[comp + "_error"][mid] / (load * above[mid])
        row[key + "_ratio"], row[key + "_ratio_error"] = float(np.mean(ratio)), float(
            math.hypot(np.std(ratio, ddof=1), np.mean(err)))
    # The same normal stress against ρ_b g cos θ × depth with the bulk's constant ρ_b.
    depth = z_s - z[mid]
    ratio = prof["p_zz"][mid] / (rho_s * phi_b * c * depth)
    row["normal_bulk_ratio"], row["normal_bulk_ratio_error"] = float(np.mean(ratio)), float(
        np.std(ratio, ddof=1))
    # Steadiness: the kinetic energy over the window, its mean and linear trend.
    start = float((Path(out) / "window.txt").read_text().split()[0])
    t, ke = thermo["time"], thermo["kinetic_energy"]
    window = t > start
    slope, _ = np.polyfit(t[window], ke[window], 1)
    span = float(t[window][-1] - t[window][0])
    row.update({"window_from": start, "window_to": float(t[-1]),
                "ke_mean": float(np.mean(ke[window])),
                "ke_relative_std": float(np.std(ke[window]) / np.mean(ke[window])),
                "ke_trend_over_window": float(slope * span / np.mean(ke[window]))})
    return row, prof


def analyse(outs, name="chute"):
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from annular_shear import write_table

    # A run without window.txt (stopped before its window) shows only its kinetic energy.
    partial = [o for o in outs if not (Path(o) / "window.txt").exists()]
    outs = sorted((o for o in outs if o not in partial), key=angle)
    measured = [measure(o) for o in outs]
    rows = [m[0] for m in measured]
    img = ROOT / "docs/img"
    write_table(img / f"{name}.csv", rows)
    for r in rows:
        print(" ".join(f"{k}={v:.4g}" for k, v in r.items()))
    fig, axes = plt.subplots(2, 3, figsize=(15, 9))
    (phi_ax, u_ax, p_ax), (ke_ax, bulk_ax, rule_ax) = axes
    for k, ((r, prof), out) in enumerate(zip(measured, outs)):
        colour, label = f"C{k}", f"θ = {r['theta']:.0f}°"
        z = prof["position"]
        phi_ax.plot(prof["solid_fraction"], z, "-", color=colour, label=label)
        filled = prof["solid_fraction"] > 0.05
        u_ax.plot(prof["u_x"][filled], z[filled], "o", ms=3, color=colour, label=label)
        zeta = np.linspace(r["base_level"], r["surface"], 100)
        h = r["height"]
        u_ax.plot(r["bagnold_a"] * (h**1.5 - (h - (zeta - r["base_level"]))**1.5), zeta,
                  "-", lw=0.8, color=colour)
        c = math.cos(math.radians(r["theta"]))
        p_ax.plot(prof["p_zz"], z, "o", ms=3, color=colour, label=f"{label}: p_zz")
        width = z[1] - z[0]
        weight = 6 / math.pi * c * (np.cumsum(prof["solid_fraction"][::-1])[::-1]
                                     - 0.5 * prof["solid_fraction"]) * width
        p_ax.plot(weight, z, "-", lw=0.8, color=colour)
        thermo = read_csv(Path(out) / "thermo.csv")
        ke_ax.plot(thermo["time"], thermo["kinetic_energy"] / grain_count(out), "-", lw=0.8,
                   color=colour, label=label)
        ke_ax.axvline(r["window_from"], ls=":", color=colour)
    for k, out in enumerate(partial):
        thermo = read_csv(Path(out) / "thermo.csv")
        ke_ax.plot(thermo["time"], thermo["kinetic_energy"] / grain_count(out), "--", lw=0.8,
                   color=f"C{len(outs) + k}", label=f"θ = {angle(out):.0f}° (no window)")
    phi_ax.set_xlabel("solid fraction φ (bins of d/2)")
    phi_ax.set_ylabel("height z (d); base centres 0.5 … 1.7")
    phi_ax.set_title("solid fraction")
    u_ax.set_xlabel("u_x (√(g d))")
    u_ax.set_title("velocity: points, Bagnold fit (lines)")
    p_ax.set_xlabel("p_zz (m g / d²)")
    p_ax.set_title("p_zz (points) and g cos θ ∫ρ dz above (lines)")
    ke_ax.set_xlabel("time (√(d/g))")
    ke_ax.set_ylabel("kinetic energy per grain (m g d)")
    ke_ax.set_yscale("log")
    ke_ax.set_title("kinetic energy (dotted: each window's start)")
    theta = [r["theta"] for r in rows]
    bulk_ax.errorbar(theta, [r["phi_bulk"] for r in rows],
                     yerr=[math.hypot(r["phi_bulk_error"], r["phi_bulk_spread"]) for r in rows],
                     fmt="o", color="k")
    bulk_ax.set_xlabel("θ (degrees)")
    bulk_ax.set_ylabel("bulk solid fraction φ_b")
    bulk_ax.set_title("φ_b: mean over the middle half of the layer")
    rule_ax.plot(theta, [r["froude"] for r in rows], "o", color="k",
                 label="u_mean / √(g h cos θ)")
    rule_ax.plot(theta, [10 * r["inertial_number"] for r in rows], "s", mfc="none",
                 color="k", label="10 × inertial number I of the fit")
    rule_ax.set_xlabel("θ (degrees)")
    rule_ax.set_title("flow rule")
    for ax in (phi_ax, u_ax, p_ax):
        ax.set_ylim(0.0, max(r["surface"] for r in rows) + 3.0)
    for ax in (phi_ax, u_ax, p_ax, ke_ax, rule_ax):
        ax.legend(fontsize=8)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(img / f"{name}.{ext}", dpi=100)


if __name__ == "__main__":
    command, args = (sys.argv[1], sys.argv[2:]) if len(sys.argv) > 1 else ("", [])
    options = {}
    for name in ("--height", "--kick", "--name"):
        if name in args:
            k = args.index(name)
            options[name] = args[k + 1]
            del args[k:k + 2]
    again = "--continue" in args
    if again:
        args.remove("--continue")
    layer = Layer(options.get("--height", 20))
    if command == "pile" and len(args) == 1:
        pile(args[0], layer)
    elif command == "run" and len(args) in (2, 4):
        run(*args, layer=layer, kick=options.get("--kick"), again=again)
    elif command == "lammps" and len(args) in (2, 4):
        lammps(*args, layer=layer)
    elif command == "analyse" and args:
        analyse(args, options.get("--name", "chute"))
    else:
        sys.exit(__doc__)
