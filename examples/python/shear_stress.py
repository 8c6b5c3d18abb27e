"""A small sheared box: shear stress against strain.

    python3 examples/python/shear_stress.py [OUT.png]

108 frictional soft spheres (3 fcc cells, solid fraction 0.5, reduced units d = m = γ̇ = 1)
in Lees–Edwards simple shear (flow along x, gradient along y; examples/simple-shear.toml on
a smaller lattice) are sheared to a strain of 3. After every 0.05 of strain the pressure
tensor of eq. 25.6 is measured; the shear stress −P_xy rises from the lattice's value and
settles once the lattice has melted.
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
    sim.advance_to(sim.time + 0.05)
    s = sim.sample()
    p = s["pressure_kinetic"] + s["pressure_contact"]
    strain.append(sim.time)  # γ̇ = 1: the strain is the time
    stress.append(-p[0, 1])
print(f"{len(sim)} spheres, mean -P_xy over the last half: {np.mean(stress[len(stress)//2:]):.4g}")
plt.plot(strain, stress)
plt.xlabel("shear strain γ̇t")
plt.ylabel("shear stress −P_xy (units of m γ̇² / d)")
plt.title("Simple shear, 108 soft spheres, ν = 0.5, μ = 0.5")
out = sys.argv[1] if len(sys.argv) > 1 else "shear_stress.png"
plt.savefig(out, dpi=120)
print("wrote", out)
