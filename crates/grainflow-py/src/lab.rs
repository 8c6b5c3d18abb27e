//! The binary-collision laboratory from Python (`grainflow collide`, chapter Figs. 25-2 to
//! 25-8): a study file run in memory, or one collision of a contact law given as dicts.
//! Each impact is integrated by the soft engine itself (`grainflow::lab::Collider`).

use crate::convert::{dict_to_toml_text, to_toml};
use crate::{invalid, py_err, ScenarioError};
use grainflow::lab::study::Row;
use grainflow::lab::{Experiment, Outcome, Study};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::{Path, PathBuf};

/// e, β, angles, contact time and the force history of one collision as a dict.
fn outcome_dict<'py>(py: Python<'py>, label: &str, o: &Outcome) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("label", label)?;
    d.set_item("normal_speed", o.normal_speed)?;
    d.set_item("slip_speed", o.slip_speed)?;
    d.set_item("restitution", o.restitution())?;
    d.set_item("beta", o.beta())?;
    d.set_item("tan_incidence", o.tan_incidence())?;
    d.set_item("tan_recoil", o.tan_recoil())?;
    d.set_item("rebound_normal", o.rebound_normal)?;
    d.set_item("rebound_slip", o.rebound_slip)?;
    d.set_item("contact_time", o.contact_time)?;
    d.set_item("max_overlap", o.max_overlap)?;
    d.set_item("dt", o.dt)?;
    d.set_item("separated", o.separated)?;
    let trace = PyDict::new(py);
    let column =
        |f: fn(&grainflow::lab::TracePoint) -> f64| -> Vec<f64> { o.trace.iter().map(f).collect() };
    trace.set_item("time", column(|p| p.time).into_pyarray(py))?;
    trace.set_item("overlap", column(|p| p.overlap).into_pyarray(py))?;
    trace.set_item("normal_force", column(|p| p.normal_force).into_pyarray(py))?;
    trace.set_item(
        "tangential_force",
        column(|p| p.tangential_force).into_pyarray(py),
    )?;
    d.set_item("trace", trace)?;
    Ok(d)
}

fn row_dict<'py>(py: Python<'py>, row: &Row) -> PyResult<Bound<'py, PyDict>> {
    let d = outcome_dict(py, &row.label, &row.outcome)?;
    d.set_item("restitution_theory", row.restitution_theory)?;
    d.set_item("contact_time_theory", row.contact_time_theory)?;
    d.set_item("operator_theory", row.operator_theory)?;
    Ok(d)
}

fn prepare(study: Study, path: &Path) -> PyResult<grainflow::lab::Prepared> {
    study.prepare().map_err(|invalid| {
        py_err(grainflow::Error::Invalid {
            path: path.to_path_buf(),
            invalid,
        })
    })
}

/// Runs a laboratory study (a file of `examples/collide/`, its TOML text, or a dict of
/// its keys) in memory and returns one dict per collision: `label`, `normal_speed`,
/// `slip_speed`, `restitution` (e), `beta` (β), `tan_incidence`, `tan_recoil`,
/// `contact_time`, `max_overlap`, `dt`, `separated`, the closed forms
/// `restitution_theory`, `contact_time_theory`, `operator_theory` (None where the model
/// has none) and `trace` (dict of arrays `time`, `overlap`, `normal_force`,
/// `tangential_force`). A `loop` study returns one dict per series with arrays
/// `displacement` and `force`.
#[pyfunction]
#[pyo3(signature = (study, *, steps_per_contact = None, traces = true))]
pub fn collide<'py>(
    py: Python<'py>,
    study: &Bound<'py, PyAny>,
    steps_per_contact: Option<f64>,
    traces: bool,
) -> PyResult<Bound<'py, PyList>> {
    let (mut parsed, path) = if let Ok(d) = study.downcast::<PyDict>() {
        let text = dict_to_toml_text(d)?;
        let path = PathBuf::from("<dict>");
        (Study::parse(&text, &path).map_err(py_err)?, path)
    } else if let Ok(text) = study.extract::<String>() {
        if text.contains('\n') || text.contains('=') {
            let path = PathBuf::from("<string>");
            (Study::parse(&text, &path).map_err(py_err)?, path)
        } else {
            let path = PathBuf::from(text);
            (Study::read(&path).map_err(py_err)?, path)
        }
    } else {
        let path: PathBuf = study.extract()?;
        (Study::read(&path).map_err(py_err)?, path)
    };
    if let Some(s) = steps_per_contact {
        parsed.steps_per_contact = s;
    }
    parsed.traces = traces;
    let prepared = prepare(parsed, &path)?;
    let out = PyList::empty(py);
    if prepared.study.experiment == Experiment::Loop {
        let loops = py.allow_threads(|| prepared.loops());
        for (label, curve) in loops {
            let d = PyDict::new(py);
            d.set_item("label", label)?;
            let x: Vec<f64> = curve.iter().map(|p| p.0).collect();
            let f: Vec<f64> = curve.iter().map(|p| p.1).collect();
            d.set_item("displacement", x.into_pyarray(py))?;
            d.set_item("force", f.into_pyarray(py))?;
            out.append(d)?;
        }
    } else {
        let rows = py.allow_threads(|| prepared.collisions());
        for row in &rows {
            out.append(row_dict(py, row)?)?;
        }
    }
    Ok(out)
}

/// One collision of a contact law given as dicts (the `normal` and `tangential` tables
/// of a study's `[[series]]`, e.g. `{"model": "hertz", "restitution": 0.9}`), between two
/// identical spheres (`partner="sphere"`) or a sphere and a wall (`"wall"`) of `material`
/// (`{"name", "density", "youngs_modulus", "poisson_ratio"}`), at incident normal speed
/// `normal_speed` and slip `slip_speed` of the contact point. Returns the dict of one
/// collision as `collide` does (e, β, contact time, force history). Parameters out of
/// range raise ScenarioError naming their key.
#[pyfunction]
#[pyo3(signature = (normal, tangential = None, *, normal_speed, slip_speed = 0.0, radius,
                    material, partner = "sphere", steps_per_contact = 1000.0))]
#[allow(clippy::too_many_arguments)]
pub fn collision<'py>(
    py: Python<'py>,
    normal: &Bound<'py, PyDict>,
    tangential: Option<&Bound<'py, PyDict>>,
    normal_speed: f64,
    slip_speed: f64,
    radius: f64,
    material: &Bound<'py, PyDict>,
    partner: &str,
    steps_per_contact: f64,
) -> PyResult<Bound<'py, PyDict>> {
    use toml::Value;
    let mut series = toml::map::Map::new();
    series.insert("label".into(), Value::String("collision".into()));
    series.insert("normal".into(), to_toml(normal.as_any(), "normal")?);
    if let Some(t) = tangential {
        series.insert("tangential".into(), to_toml(t.as_any(), "tangential")?);
    }
    let tan = if normal_speed > 0.0 {
        slip_speed / normal_speed
    } else {
        0.0
    };
    let mut sweep = toml::map::Map::new();
    sweep.insert("from".into(), Value::Float(tan));
    sweep.insert("to".into(), Value::Float(tan));
    sweep.insert("count".into(), Value::Integer(1));
    let mut doc = toml::map::Map::new();
    doc.insert("experiment".into(), Value::String("recoil".into()));
    doc.insert("partner".into(), Value::String(partner.into()));
    doc.insert("radius".into(), Value::Float(radius));
    doc.insert("steps_per_contact".into(), Value::Float(steps_per_contact));
    doc.insert("speed".into(), Value::Float(normal_speed));
    doc.insert("tan_incidence".into(), Value::Table(sweep));
    doc.insert("material".into(), to_toml(material.as_any(), "material")?);
    doc.insert("series".into(), Value::Array(vec![Value::Table(series)]));
    let text = toml::to_string(&Value::Table(doc))
        .map_err(|e| ScenarioError::new_err(format!("not a TOML document: {e}")))?;
    let path = PathBuf::from("<collision>");
    let study = Study::parse(&text, &path).map_err(py_err)?;
    if slip_speed < 0.0 || !slip_speed.is_finite() {
        return Err(invalid(grainflow::error::InvalidParameter::new(
            "slip_speed",
            slip_speed,
            "must be finite and ≥ 0",
        )));
    }
    let prepared = prepare(study, &path)?;
    let collider = prepared.colliders[0];
    let outcome = py.allow_threads(|| collider.collide(normal_speed, slip_speed));
    outcome_dict(py, "collision", &outcome)
}
