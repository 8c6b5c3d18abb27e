"""Fig. 25-3 of the chapter: restitution against impact speed for the Walton–Braun model
(eq. 25.11), on a reduced grid of 7 speeds and 200 steps per contact.

    python3 examples/python/fig25_3_restitution.py [OUT.png]

Each point is one sphere–sphere collision integrated by the soft engine
(examples/collide/fig25-3_restitution.toml, the study `grainflow collide` runs).
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import grainflow  # noqa: E402

study = Path(__file__).resolve().parents[1] / "collide" / "fig25-3_restitution.toml"
rows = grainflow.collide(study.read_text().replace("count = 19", "count = 7"),
                         steps_per_contact=200, traces=False)
for label in dict.fromkeys(r["label"] for r in rows):
    series = [r for r in rows if r["label"] == label]
    plt.semilogx([r["normal_speed"] for r in series], [r["restitution"] for r in series],
                 "o-", label=label)
plt.xlabel("impact speed v (m/s)")
plt.ylabel("coefficient of restitution e")
plt.title("Fig. 25-3: Walton–Braun, steel, R = 5 mm")
plt.legend()
out = sys.argv[1] if len(sys.argv) > 1 else "fig25_3_restitution.png"
plt.savefig(out, dpi=120)
print("wrote", out)
