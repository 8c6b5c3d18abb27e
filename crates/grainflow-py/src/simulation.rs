//! `grainflow.Simulation`: a `grainflow::Simulation` driven from Python.
//!
//! The object is the one `grainflow run` drives, without the files around it
//! (ARCHITECTURE.md): stepping it here and running the scenario file with the binary give
//! the same state bit for bit. Advancing releases the GIL and goes in chunks of the
//! engine's progress interval (the CLI's chunks), checking for KeyboardInterrupt between
//! them, so Ctrl-C stops after the current chunk with a consistent state.

use crate::convert::{dict_to_toml_text, from_vectors, matrices, matrix, vectors};
use crate::{invalid, py_err};
use grainflow::io::{dump::write_lammps_dump, vtk::write_vtu, write_atomic};
use grainflow::measure::per_sphere::{pressure_volumes, SphereFields};
use grainflow::scenario::Scenario;
use grainflow::Simulation;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3};
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyType};
use std::path::{Path, PathBuf};

/// Native steps advanced between two checks for KeyboardInterrupt in `step(n)` by the
/// event engine (one step = one collision).
const HARD_STEP_CHUNK: u64 = 20_000;

/// A granular-flow simulation: spheres, box, contact laws and one engine ("soft":
/// time-driven DEM; "hard": event-driven), at some simulated time.
#[pyclass(name = "Simulation", module = "grainflow")]
pub struct PySimulation {
    sim: Simulation,
}

fn build(scenario: Scenario) -> PyResult<PySimulation> {
    let built = scenario.build().map_err(py_err)?;
    Ok(PySimulation {
        sim: Simulation::new(built).map_err(py_err)?,
    })
}

impl PySimulation {
    /// Native steps per chunk of `step(n)`.
    fn step_chunk(&self) -> u64 {
        match self.sim.soft() {
            Some(soft) => {
                let dt = soft.settings().dt;
                let interval = self
                    .sim
                    .engine()
                    .progress_interval(self.sim.schedule().end_time);
                ((interval / dt).round() as u64).max(1)
            }
            None => HARD_STEP_CHUNK,
        }
    }

    /// Advances in chunks, the GIL released during each, `next` giving the target of the
    /// next chunk from the simulation (None: done).
    fn advance_chunks(
        &mut self,
        py: Python<'_>,
        mut next: impl FnMut(&Simulation) -> Option<f64>,
        mut advance: impl FnMut(&mut Simulation, f64) + Send,
    ) -> PyResult<()> {
        while let Some(target) = next(&self.sim) {
            let sim = &mut self.sim;
            py.allow_threads(|| advance(sim, target));
            py.check_signals()?;
        }
        Ok(())
    }
}

#[pymethods]
impl PySimulation {
    /// Loads the scenario file at `path` (TOML, docs/scenario-format.md).
    #[classmethod]
    fn from_file(_cls: &Bound<'_, PyType>, path: PathBuf) -> PyResult<Self> {
        build(Scenario::load(&path).map_err(py_err)?)
    }

    /// Parses a scenario from TOML text; `name` stands for the file in error messages.
    #[classmethod]
    #[pyo3(signature = (text, name = "<string>"))]
    fn from_toml(_cls: &Bound<'_, PyType>, text: &str, name: &str) -> PyResult<Self> {
        build(Scenario::parse(text, Path::new(name)).map_err(py_err)?)
    }

    /// Builds a scenario from a nested dict with the keys of a scenario file
    /// (`{"run": {...}, "domain": {...}, "materials": [...], ...}`); `None` values are
    /// left out. Errors name the file as `<dict>`.
    #[classmethod]
    fn from_dict(_cls: &Bound<'_, PyType>, d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let text = dict_to_toml_text(d)?;
        build(Scenario::parse(&text, Path::new("<dict>")).map_err(py_err)?)
    }

    /// The simulation saved by `save(path)`, continuing bit for bit.
    #[classmethod]
    fn load(_cls: &Bound<'_, PyType>, path: PathBuf) -> PyResult<Self> {
        let bytes = std::fs::read(&path)
            .map_err(|e| PyOSError::new_err(format!("{}: {e}", path.display())))?;
        let sim = Simulation::from_bytes(&bytes)
            .map_err(|e| crate::ScenarioError::new_err(format!("{}: {e}", path.display())))?;
        Ok(PySimulation { sim })
    }

    /// Writes the complete state (contact histories, thermo rows, samples) to `path`
    /// atomically; `Simulation.load(path)` continues from it bit for bit.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        let bytes = self.sim.to_bytes().map_err(py_err)?;
        write_atomic(&path, &bytes).map_err(py_err)
    }

    /// Advances `n` native steps: time steps (soft engine) or pair collisions (hard);
    /// returns how many were taken. The event engine stops at the scenario's end time
    /// when collisions run out before it (`Simulation::advance_steps`).
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<u64> {
        let chunk = self.step_chunk();
        let start = self.sim.engine().step_count();
        let target = start.saturating_add(n);
        // Set when a chunk took fewer steps than asked: no more will come before the end.
        let short = std::sync::atomic::AtomicBool::new(false);
        let relaxed = std::sync::atomic::Ordering::Relaxed;
        self.advance_chunks(
            py,
            |sim| {
                let now = sim.engine().step_count();
                (now < target && !short.load(relaxed)).then(|| (target - now).min(chunk) as f64)
            },
            |sim, count| {
                let count = count as u64;
                short.store(sim.advance_steps(count) < count, relaxed);
            },
        )?;
        Ok(self.sim.engine().step_count() - start)
    }

    /// Advances to simulated time `t` (the soft engine to its nearest whole step).
    fn advance_to(&mut self, py: Python<'_>, t: f64) -> PyResult<()> {
        let chunk = self.sim.engine().progress_interval(t);
        self.advance_chunks(
            py,
            |sim| {
                let now = sim.time();
                (sim.engine().time_reached_by(t) > now).then(|| (now + chunk).min(t))
            },
            |sim, target| sim.advance_to(target),
        )
    }

    /// Runs to the scenario's end (`run.time` or `run.steps`) or, with
    /// `run.until_steady`, until the steady part is long enough; returns whether it
    /// stopped on a steady state. Chunks end where `grainflow run`'s do (thermo rows and
    /// the progress interval; a scenario's snapshot and checkpoint times are not chunk
    /// ends here, which only the event engine's round-off could notice).
    fn run(&mut self, py: Python<'_>) -> PyResult<bool> {
        let end = self.sim.schedule().end_time;
        let chunk = self.sim.engine().progress_interval(end);
        self.advance_chunks(
            py,
            |sim| {
                if sim.finished() {
                    return None;
                }
                let t = sim.time();
                let row = sim.schedule().thermo.next_after(sim.engine(), t);
                Some(row.min(t + chunk).min(end))
            },
            |sim, target| sim.run_to(target),
        )?;
        Ok(self.sim.steady_long_enough())
    }

    /// Simulated time now.
    #[getter]
    fn time(&self) -> f64 {
        self.sim.time()
    }

    /// The engine: "soft" (time-driven) or "hard" (event-driven).
    #[getter]
    fn engine(&self) -> &'static str {
        if self.sim.soft().is_some() {
            "soft"
        } else {
            "hard"
        }
    }

    /// Native steps so far: time steps (soft) or collisions (hard).
    #[getter]
    fn step_count(&self) -> u64 {
        self.sim.engine().step_count()
    }

    /// The scenario's end time.
    #[getter]
    fn end_time(&self) -> f64 {
        self.sim.schedule().end_time
    }

    /// Number of spheres.
    fn __len__(&self) -> usize {
        self.sim.particles().len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<grainflow.Simulation engine={} spheres={} time={:e} steps={}>",
            self.engine(),
            self.sim.particles().len(),
            self.sim.time(),
            self.sim.engine().step_count()
        )
    }

    /// Sphere centres, N×3 float64 (a copy).
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        vectors(py, &self.sim.particles().pos)
    }

    /// Sphere velocities, N×3 float64 (a copy).
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        vectors(py, &self.sim.particles().vel)
    }

    /// Angular velocities, N×3 float64 (a copy).
    #[getter]
    fn angular_velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        vectors(py, &self.sim.particles().omega)
    }

    /// Contact and body forces of the last force evaluation, N×3 float64 (a copy).
    #[getter]
    fn forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        vectors(py, &self.sim.particles().force)
    }

    /// Each sphere's share W_i of the box's pressure tensor times its volume (eq. 25.6;
    /// docs/outputs.md "Per-sphere stress"), N×3×3 float64, [i, row, column]; their sum is
    /// the volume times the total of `sample()`'s tensors. None for the hard engine.
    #[getter]
    fn pressure_volumes<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<Option<Bound<'py, PyArray3<f64>>>> {
        pressure_volumes(&self.sim)
            .map(|w| matrices(py, &w))
            .transpose()
    }

    /// Radii, N float64.
    #[getter]
    fn radii<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.sim.particles().radius.clone().into_pyarray(py)
    }

    /// Masses, N float64.
    #[getter]
    fn masses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.sim.particles().mass.clone().into_pyarray(py)
    }

    /// Sphere ids, N uint64 (stable across insertions and removals).
    #[getter]
    fn ids<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        self.sim.particles().id.clone().into_pyarray(py)
    }

    /// Sphere–sphere contacts now touching (soft engine; empty for the hard engine): a
    /// dict of arrays `a`, `b` (sphere indices, uint64), `branch` (x_b − x_a, nearest
    /// image, M×3), `overlap` (M), `force` (force on b, M×3).
    #[getter]
    fn contacts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = self.sim.contacts();
        let d = PyDict::new(py);
        let a: Vec<u64> = c.iter().map(|c| c.a as u64).collect();
        let b: Vec<u64> = c.iter().map(|c| c.b as u64).collect();
        let branch: Vec<_> = c.iter().map(|c| c.delta).collect();
        let overlap: Vec<f64> = c.iter().map(|c| c.overlap).collect();
        let force: Vec<_> = c.iter().map(|c| c.force).collect();
        d.set_item("a", a.into_pyarray(py))?;
        d.set_item("b", b.into_pyarray(py))?;
        d.set_item("branch", vectors(py, &branch)?)?;
        d.set_item("overlap", overlap.into_pyarray(py))?;
        d.set_item("force", vectors(py, &force)?)?;
        Ok(d)
    }

    /// Sets every sphere's position from an N×3 array (ScenarioError if the count is
    /// wrong, a value is not finite, or a sphere ends up outside the box).
    fn set_positions(&mut self, positions: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = from_vectors(positions, "positions")?;
        self.sim.set_positions(&v).map_err(invalid)
    }

    /// Sets every sphere's velocity from an N×3 array.
    fn set_velocities(&mut self, velocities: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = from_vectors(velocities, "velocities")?;
        self.sim.set_velocities(&v).map_err(invalid)
    }

    /// Measures the state now (not recorded): `pressure_kinetic` and `pressure_contact`
    /// (3×3, eq. 25.6, compressive positive), `temperature` and `rotational_temperature`,
    /// `coordination` (soft) or `collision_frequency` (hard), `time` and `span`. For the
    /// hard engine this closes the current sampling interval of collision impulses.
    fn sample<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.sim.sample();
        let d = PyDict::new(py);
        d.set_item("time", s.time)?;
        d.set_item("span", s.span)?;
        d.set_item("pressure_kinetic", matrix(py, &s.pressure.kinetic)?)?;
        d.set_item("pressure_contact", matrix(py, &s.pressure.contact)?)?;
        d.set_item("temperature", s.temperature.translational)?;
        d.set_item("rotational_temperature", s.temperature.rotational)?;
        d.set_item("coordination", s.coordination)?;
        d.set_item("collision_frequency", s.collision_frequency)?;
        Ok(d)
    }

    /// The thermo rows so far as a dict column name → float64 array (the columns of
    /// thermo.csv; `pandas.DataFrame(sim.thermo())`).
    fn thermo<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let table = self.sim.thermo();
        let d = PyDict::new(py);
        for (j, name) in table.columns.iter().enumerate() {
            let column: Vec<f64> = table
                .rows
                .iter()
                .map(|r| r.get(j).copied().unwrap_or(f64::NAN))
                .collect();
            d.set_item(name, column.into_pyarray(py))?;
        }
        Ok(d)
    }

    /// The run's summary (the contents of summary.json) as a dict.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::to_string(&self.sim.summary().to_json())
            .map_err(|e| crate::ScenarioError::new_err(e.to_string()))?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// Writes the spheres now as a VTK unstructured grid (.vtu, for ParaView).
    fn write_vtk(&self, path: PathBuf) -> PyResult<()> {
        write_vtu(
            &path,
            self.sim.particles(),
            self.sim.domain(),
            self.sim.time(),
            &SphereFields::of(&self.sim),
        )
        .map_err(py_err)
    }

    /// Writes the spheres now as one LAMMPS dump frame (for OVITO); values are written
    /// in full precision, so reading them back gives the same floats.
    fn write_dump(&self, path: PathBuf) -> PyResult<()> {
        write_lammps_dump(
            &path,
            self.sim.particles(),
            self.sim.domain(),
            self.sim.engine().step_count(),
            &SphereFields::of(&self.sim),
        )
        .map_err(py_err)
    }
}
