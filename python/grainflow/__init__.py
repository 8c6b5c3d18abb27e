"""grainflow: discrete-element simulation of inelastic, frictional granular flows.

The physics follows O. R. Walton, "Numerical simulation of inelastic, frictional
particle-particle interactions" (ch. 25 of *Particulate Two-Phase Flow*, 1993); equation
numbers in the docstrings are the chapter's, conventions in docs/conventions.md.

    import grainflow
    sim = grainflow.Simulation.from_file("examples/settling-bed.toml")
    sim.step(1000)                      # or sim.advance_to(0.05), or sim.run()
    x = sim.positions                   # N x 3 numpy array (a copy)
    p = sim.sample()["pressure_contact"]  # 3 x 3, eq. 25.6

The native part is the Rust extension ``grainflow._grainflow``; this module re-exports it.
"""

from ._grainflow import (  # noqa: F401  (re-exports)
    DEFAULT_SCENARIO,
    ScenarioError,
    Simulation,
    collide,
    collision,
)

__all__ = ["DEFAULT_SCENARIO", "ScenarioError", "Simulation", "collide", "collision"]
__version__ = "0.1.0"
