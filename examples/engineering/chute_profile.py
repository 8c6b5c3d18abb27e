"""The inclined chute (examples/engineering/chute.toml): settled pile, runs, analysis.

    python3 examples/engineering/chute_profile.py pile OUT                # the two CSV files
    python3 examples/engineering/chute_profile.py run THETA T1 T2 OUT     # one angle
    python3 examples/engineering/chute_profile.py analyse OUT...          # table, CSV, figures

`pile` fills a 10 d × 10 d periodic box with 2,900 spheres under vertical gravity (run in
OUT), then cuts the settled packing: the spheres centred in the slab 5 ≤ z < 6.2 become
the rough base (chute-base.csv, frozen in the scenario), the 2,000 lowest above it the
grains (chute-pile.csv), both moved down by 4.5 d so the base's lowest centres sit at
z ≈ 0.5 on the box's floor; the grains are given a Bagnold velocity profile of surface
speed 2 √(g d) along x, so that every angle starts flowing (a pile at rest need not start
below θ_start). `run` writes the scenario tilted to THETA degrees, runs it to
time T1 (the start of the flow) and continues it with `--resume` to T2: the profile of the
continued part (T1 < t ≤ T2, the averaging window) is OUT/profile.csv. GRAINFLOW names the
binary (default target/release/grainflow). `analyse` reads the runs (numpy; matplotlib
for the figures) and writes docs/img/chute.csv and docs/img/chute.{png,svg}
(docs/chute.md explains every number).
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
# everything moved down by SHIFT, GRAINS spheres kept above the slab.
BASE_LO, BASE_THICKNESS, SHIFT, GRAINS = 5.0, 1.2, 4.5, 2000
KICK = 2.0    # the grains' starting surface speed (√(g d)), a Bagnold profile below it


def binary():
    return os.environ.get("GRAINFLOW", str(ROOT / "target/release/grainflow"))


def fill_scenario():
    """The fill: the scenario's box made 60 d tall, its contact law, 2,900 spheres dropped
    at 3 √(gd) from random places under vertical gravity; 25 time units settle them."""
    text = SCENARIO.read_text()
    head = text[: text.index("[[particles]]")]
    for pattern, value in ((r"(?m)^time = .*", "time = 25.0"),
                           (r"(?m)^profile = .*\n", ""),
                           (r"(?m)^hi = .*", "hi = [10.0, 10.0, 60.0]"),
                           (r"(?m)^gravity = .*", "gravity = [0.0, 0.0, -1.0]")):
        head, count = re.subn(pattern, value, head)
        assert count == 1, f"{SCENARIO.name}: no single match for {pattern}"
    return head + """[[particles]]
kind = "random"
count = 2900
region = { lo = [0.0, 0.0, 0.5], hi = [10.0, 10.0, 59.5] }
diameter = 1.0
material = "grain"
velocity = { distribution = "constant", value = [0.0, 0.0, -3.0] }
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


def pile(out):
    scenario = HERE / ".chute-fill.toml"
    scenario.write_text(fill_scenario())
    try:
        subprocess.run([binary(), "run", str(scenario), "-o", out, "--threads", "1",
                        "--quiet"], check=True)
    finally:
        scenario.unlink()
    atoms = read_data_atoms(Path(out) / "final.data")
    top = BASE_LO + BASE_THICKNESS
    base = [a for a in atoms if BASE_LO <= a[2] < top]
    above = sorted((a for a in atoms if a[2] >= top), key=lambda a: a[2])
    assert len(above) >= GRAINS, f"only {len(above)} spheres above the base slab"
    write_spheres(HERE / "chute-base.csv", base)
    grains = above[:GRAINS]
    write_spheres(HERE / "chute-pile.csv", grains,
                  kick=(top - SHIFT, grains[-1][2] - SHIFT, KICK))
    print(f"base {len(base)} spheres, grains {GRAINS} (top centre "
          f"{above[GRAINS - 1][2] - SHIFT:.2f})")


def tilted(theta, time):
    """The scenario with gravity at THETA degrees about y and the end time TIME."""
    t = math.radians(float(theta))
    text = SCENARIO.read_text()
    for pattern, value in ((r"(?m)^gravity = .*",
                            f"gravity = [{math.sin(t):.15g}, 0.0, {-math.cos(t):.15g}]"),
                           (r"(?m)^time = .*", f"time = {time}")):
        text, count = re.subn(pattern, value, text)
        assert count == 1, f"{SCENARIO.name}: no single match for {pattern}"
    return text


def run(theta, t1, t2, out):
    scenario = HERE / f".chute-{theta}.toml"
    try:
        for time, extra in ((t1, []), (t2, ["--resume"])):
            scenario.write_text(tilted(theta, time))
            subprocess.run([binary(), "run", str(scenario), "-o", out, "--threads", "1",
                            "--quiet"] + extra, check=True)
    finally:
        scenario.unlink()


if __name__ == "__main__":
    command, args = (sys.argv[1], sys.argv[2:]) if len(sys.argv) > 1 else ("", [])
    if command == "pile" and len(args) == 1:
        pile(args[0])
    elif command == "run" and len(args) == 4:
        run(*args)
    else:
        sys.exit(__doc__)
