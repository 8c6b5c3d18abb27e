"""Type stubs of grainflow (the native module ``grainflow._grainflow``, re-exported).

Equation numbers are those of O. R. Walton's chapter; conventions (units SI, pressure
compressive positive, the contact frame) are in docs/conventions.md of the repository.
"""

from os import PathLike
from typing import Any, Dict, List, Optional, Union

import numpy as np
import numpy.typing as npt

__version__: str

DEFAULT_SCENARIO: str
"""The TOML text of the embedded default scenario (examples/settling-bed.toml)."""

class ScenarioError(ValueError):
    """A scenario, study or argument the simulator refuses.

    The message names the file (``<string>``, ``<dict>`` for in-memory input), the key path,
    the value and what is allowed, exactly as ``grainflow run`` prints it, e.g.
    ``bad.toml: `interactions[0].normal.restitution` = 1.2: must satisfy 0 < value ≤ 1``.
    """

class Simulation:
    """A granular-flow simulation: spheres, box, contact laws and one engine.

    ``engine`` is ``"soft"`` (time-driven DEM with overlapping spheres and contact
    forces with history) or ``"hard"`` (event-driven, instantaneous collisions). The
    object is the one ``grainflow run`` drives without its files: stepping it gives the
    same state, bit for bit, as running the scenario file with the binary.

    Advancing (``step``, ``advance_to``, ``run``) releases the GIL and checks for
    KeyboardInterrupt between chunks of the engine's progress interval, so Ctrl-C in a
    notebook stops after the current chunk and leaves a consistent state.

    State arrays are copies (the Rust vectors are not guaranteed to be contiguous f64
    triples); writing to them changes nothing — use ``set_positions`` /
    ``set_velocities``.
    """

    @classmethod
    def from_file(cls, path: Union[str, PathLike[str]]) -> "Simulation":
        """Load the scenario file at ``path`` (TOML, docs/scenario-format.md).

        Raises ScenarioError for a scenario the simulator refuses, OSError when the file
        cannot be read.
        """
    @classmethod
    def from_toml(cls, text: str, name: str = "<string>") -> "Simulation":
        """Parse a scenario from TOML text; ``name`` stands for the file in messages."""
    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> "Simulation":
        """Build a scenario from a nested dict with a scenario file's keys.

        ``{"run": {...}, "domain": {...}, "materials": [{...}], "particles": [{...}]}``;
        values may be bool, int, float, str, lists, dicts or numpy arrays; ``None`` leaves
        a key out. The dict is written as TOML and goes through the same loader as a file
        (errors name the file ``<dict>``).
        """
    @classmethod
    def load(cls, path: Union[str, PathLike[str]]) -> "Simulation":
        """The simulation written by ``save(path)``; it continues bit for bit."""
    def save(self, path: Union[str, PathLike[str]]) -> None:
        """Write the complete state (contact histories, neighbour list, thermo rows,
        samples) to ``path`` atomically (a temporary file, then a rename)."""
    def step(self, n: int = 1) -> int:
        """Advance ``n`` native steps: time steps (soft) or pair collisions (hard).

        Returns the steps taken: the hard engine stops at the scenario's end time when
        its collisions run out before it (a gas at rest, spheres moving in step).
        """
    def advance_to(self, t: float) -> None:
        """Advance to simulated time ``t`` (the soft engine to its nearest whole step)."""
    def run(self) -> bool:
        """Run to the scenario's end (``run.time`` / ``run.steps``) or, with
        ``run.until_steady``, until the steady part (MSER-5) is long enough.

        Returns whether it stopped on a steady state.
        """
    @property
    def time(self) -> float:
        """Simulated time now, s."""
    @property
    def engine(self) -> str:
        """``"soft"`` (time-driven) or ``"hard"`` (event-driven)."""
    @property
    def step_count(self) -> int:
        """Native steps so far: time steps (soft) or collisions (hard)."""
    @property
    def end_time(self) -> float:
        """The scenario's end time, s."""
    def __len__(self) -> int:
        """Number of spheres."""
    @property
    def positions(self) -> npt.NDArray[np.float64]:
        """Sphere centres, N×3 float64, m (a copy)."""
    @property
    def velocities(self) -> npt.NDArray[np.float64]:
        """Sphere velocities, N×3 float64, m/s (a copy)."""
    @property
    def angular_velocities(self) -> npt.NDArray[np.float64]:
        """Angular velocities, N×3 float64, rad/s (a copy)."""
    @property
    def forces(self) -> npt.NDArray[np.float64]:
        """Forces of the last force evaluation (contacts, walls, gravity), N×3 float64, N."""
    @property
    def pressure_volumes(self) -> Optional[npt.NDArray[np.float64]]:
        """Each sphere's share W_i of the box's pressure tensor times its volume, N×3×3
        float64 ([i, row, column], N m): they sum to the volume times the total of
        ``sample()``'s tensors (docs/outputs.md, "Per-sphere stress"). None for the hard
        engine."""
    @property
    def radii(self) -> npt.NDArray[np.float64]:
        """Radii, N float64, m."""
    @property
    def masses(self) -> npt.NDArray[np.float64]:
        """Masses, N float64, kg."""
    @property
    def ids(self) -> npt.NDArray[np.uint64]:
        """Sphere ids, N uint64 (stable across insertions and removals)."""
    @property
    def contacts(self) -> Dict[str, npt.NDArray[Any]]:
        """Sphere–sphere contacts now touching (soft engine; empty for the hard engine).

        Keys: ``a``, ``b`` (sphere indices, M uint64), ``branch`` (x_b − x_a, nearest
        image, M×3), ``overlap`` (M), ``force`` (force on b, M×3).
        """
    def set_positions(self, positions: npt.ArrayLike) -> None:
        """Set every sphere's centre from an N×3 array.

        Raises ScenarioError when the shape or count is wrong, a value is not finite, or
        the result is refused by the engine (e.g. a sphere outside the box).
        """
    def set_velocities(self, velocities: npt.ArrayLike) -> None:
        """Set every sphere's velocity from an N×3 array (ScenarioError as above)."""
    def sample(self) -> Dict[str, Any]:
        """Measure the state now, without recording it.

        Keys: ``pressure_kinetic``, ``pressure_contact`` (3×3 float64, eq. 25.6,
        compressive positive, walls included), ``temperature`` and
        ``rotational_temperature`` (granular temperatures), ``coordination`` (soft) or
        ``collision_frequency`` (hard; the other is None), ``time``, ``span`` (the time
        the contact part is averaged over: 0 for the soft engine; for the hard engine the
        collision impulses since the previous sample, which this call closes).
        """
    def thermo(self) -> Dict[str, npt.NDArray[np.float64]]:
        """The thermo rows so far, column name → float64 array (thermo.csv's columns;
        ``pandas.DataFrame(sim.thermo())``)."""
    def summary(self) -> Dict[str, Any]:
        """The run's summary, the contents of summary.json (README, docs/simple-shear.md)."""
    def write_vtk(self, path: Union[str, PathLike[str]]) -> None:
        """Write the spheres now as a VTK unstructured grid (.vtu; ParaView, Glyph)."""
    def write_dump(self, path: Union[str, PathLike[str]]) -> None:
        """Write the spheres now as one LAMMPS dump frame (OVITO); floats are written so
        that reading them back gives the same values."""

def collide(
    study: Union[str, PathLike[str], Dict[str, Any]],
    *,
    steps_per_contact: Optional[float] = None,
    traces: bool = True,
) -> List[Dict[str, Any]]:
    """Run a binary-collision study (chapter Figs. 25-2 to 25-8) in memory.

    ``study`` is a file of examples/collide/ (a path, or a str without a newline or
    ``=``), its TOML text (a str with either), or a dict of its keys. Each
    impact is integrated by the soft engine itself. Returns one dict per collision:
    ``label``, ``normal_speed``, ``slip_speed``, ``restitution`` (e = v_n'/v_n, 25.16),
    ``beta`` (β = −v_s'/v_s, 25.17; NaN head-on), ``tan_incidence``, ``tan_recoil``,
    ``contact_time``, ``max_overlap``, ``dt``, ``separated``, the closed forms
    ``restitution_theory``, ``contact_time_theory``, ``operator_theory`` (None where the
    model has none) and ``trace``: a dict of arrays ``time``, ``overlap``,
    ``normal_force``, ``tangential_force`` (one point per step of contact; empty with
    ``traces=False``). A ``loop`` study returns one dict per series with arrays
    ``displacement`` and ``force``.
    """

def collision(
    normal: Dict[str, Any],
    tangential: Optional[Dict[str, Any]] = None,
    *,
    normal_speed: float,
    slip_speed: float = 0.0,
    radius: float,
    material: Dict[str, Any],
    partner: str = "sphere",
    steps_per_contact: float = 1000.0,
) -> Dict[str, Any]:
    """One collision of a contact law given as dicts.

    ``normal`` and ``tangential`` are a study's ``[[series]]`` tables, e.g.
    ``{"model": "walton_braun", "loading": 1e7, "restitution": 0.9}`` and
    ``{"model": "coulomb", "stiffness": ..., "friction": 0.3}``; ``material`` is
    ``{"name", "density", "youngs_modulus", "poisson_ratio"}``; ``partner`` is
    ``"sphere"`` (two identical spheres) or ``"wall"``. The contact point meets at normal
    speed ``normal_speed`` with slip ``slip_speed``. Returns the dict ``collide`` gives for
    one collision (e, β, contact time, force history). Parameters out of range raise
    ScenarioError naming their key.
    """
