"""A small sheared box: shear stress against strain.

    python3 examples/python/shear_stress.py [OUT.png]

108 frictional soft spheres (3 fcc cells, solid fraction 0.5, reduced units d = m = γ̇ = 1)
in Lees–Edwards simple shear (flow along x, gradient along y; examples/simple-shear.toml on
a smaller lattice) are sheared to a strain of 3. After every 0.05 of strain the pressure
tensor of eq. 25.6 is measured every 0.01 of strain (the contact part is instantaneous, so
noisy) and averaged over blocks of 0.25; the shear stress −P_xy jumps while the lattice
jams, then settles once it has melted.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import grainflow  # noqa: E402

scenario = Path(__file__).resolve().parents[1] / "simple-shear.toml"
text = (scenario.read_text()
        .replace("hi = [8.06, 8.06, 8.06]", "hi = [4.836, 4.836, 4.836]")
        .replace("time = 5.0 ", "time = 3.0 "))
sim = grainflow.Simulation.from_toml(text, name=str(scenario))
strain, stress = [], []
while sim.time < 3.0 - 1e-9:
    sim.advance_to(sim.time + 0.01)
    s = sim.sample()
    p = s["pressure_kinetic"] + s["pressure_contact"]
    strain.append(sim.time)  # γ̇ = 1: the strain is the time
    stress.append(-p[0, 1])
strain, stress = np.array(strain), np.array(stress)
block = 25  # samples per 0.25 of strain
means = stress[: len(stress) // block * block].reshape(-1, block).mean(axis=1)
print(f"{len(sim)} spheres, mean -P_xy over the last half: {np.mean(stress[len(stress)//2:]):.4g}")
plt.plot(strain, stress, lw=0.5, color="0.6", label="instantaneous")
plt.plot(strain[block - 1 :: block][: len(means)], means, "o-", label="mean over 0.25 of strain")
plt.yscale("symlog", linthresh=1.0)
plt.legend()
plt.xlabel("shear strain γ̇t")
plt.ylabel("shear stress −P_xy (units of m γ̇² / d)")
plt.title("Simple shear, 108 soft spheres, ν = 0.5, μ = 0.5")
out = sys.argv[1] if len(sys.argv) > 1 else "shear_stress.png"
plt.savefig(out, dpi=120)
print("wrote", out)
