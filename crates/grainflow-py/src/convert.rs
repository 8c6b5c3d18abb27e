//! Python values to TOML and state vectors to numpy arrays.
//!
//! A scenario given as a nested dict is walked here into a `toml::Value` and written out as
//! the TOML text a scenario file holds, so it goes through the one loader (key paths in
//! errors, unknown keys refused) exactly as a file does; no Python TOML package is needed.

use crate::ScenarioError;
use glam::DVec3;
use numpy::{
    PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// The TOML value of a Python value: bool, int, float, str, list/tuple, dict with string
/// keys; numpy arrays and scalars through their `tolist()`. `key` is the key path so far,
/// for the error message.
pub fn to_toml(obj: &Bound<'_, PyAny>, key: &str) -> PyResult<toml::Value> {
    use toml::Value;
    if obj.is_instance_of::<PyBool>() {
        return Ok(Value::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        let i: i64 = obj.extract().map_err(|_| {
            ScenarioError::new_err(format!("`{key}` = {obj}: integers must fit in 64 bits"))
        })?;
        return Ok(Value::Integer(i));
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(Value::Float(obj.extract()?));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(Value::String(obj.extract()?));
    }
    if let Ok(d) = obj.downcast::<PyDict>() {
        let mut table = toml::map::Map::new();
        for (k, v) in d.iter() {
            let name: String = k.extract().map_err(|_| {
                ScenarioError::new_err(format!(
                    "`{key}`: key {k:?} must be a string",
                    k = k.to_string()
                ))
            })?;
            let path = if key.is_empty() {
                name.clone()
            } else {
                format!("{key}.{name}")
            };
            if v.is_none() {
                // An absent key: the scenario's default applies.
                continue;
            }
            table.insert(name, to_toml(&v, &path)?);
        }
        return Ok(Value::Table(table));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let items = obj
            .try_iter()?
            .enumerate()
            .map(|(i, item)| to_toml(&item?, &format!("{key}[{i}]")))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(Value::Array(items));
    }
    if obj.hasattr("tolist")? {
        let plain = obj.call_method0("tolist")?;
        if !plain.is(obj) {
            return to_toml(&plain, key);
        }
    }
    Err(ScenarioError::new_err(format!(
        "`{key}` = {}: must be a bool, int, float, str, list or dict",
        obj.repr()?
    )))
}

/// The TOML text of a scenario given as a dict.
pub fn dict_to_toml_text(d: &Bound<'_, PyDict>) -> PyResult<String> {
    let value = to_toml(d.as_any(), "")?;
    toml::to_string(&value)
        .map_err(|e| ScenarioError::new_err(format!("the dict is not a TOML document: {e}")))
}

/// N×3 float64 array of vectors (copied: a `DVec3` slice is not guaranteed to be laid out
/// as contiguous f64 triples).
pub fn vectors<'py>(py: Python<'py>, v: &[DVec3]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = v.iter().flat_map(|x| [x.x, x.y, x.z]).collect();
    PyArray1::from_vec(py, flat).reshape([v.len(), 3])
}

/// 3×3 float64 array of a matrix, row i column j = entry (i, j).
pub fn matrix<'py>(py: Python<'py>, m: &glam::DMat3) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = (0..3)
        .flat_map(|i| (0..3).map(move |j| m.col(j)[i]))
        .collect();
    PyArray1::from_vec(py, flat).reshape([3, 3])
}

/// N×3×3 float64 array of matrices, [k, i, j] = entry (i, j) of matrix k.
pub fn matrices<'py>(py: Python<'py>, m: &[glam::DMat3]) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let flat: Vec<f64> = m
        .iter()
        .flat_map(|m| (0..3).flat_map(move |i| (0..3).map(move |j| m.col(j)[i])))
        .collect();
    PyArray1::from_vec(py, flat).reshape([m.len(), 3, 3])
}

/// Vectors from anything numpy reads as an N×3 float64 array.
pub fn from_vectors(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<DVec3>> {
    let py = obj.py();
    let numpy = py.import("numpy")?;
    let arr = numpy.call_method1("asarray", (obj, "float64"))?;
    let arr: PyReadonlyArray2<f64> = arr.extract().map_err(|_| {
        ScenarioError::new_err(format!(
            "`{what}`: must be an N×3 array (one row per sphere), got {} dimension(s)",
            arr.getattr("ndim")
                .map_or("?".to_string(), |d| d.to_string())
        ))
    })?;
    let shape = arr.shape();
    if shape[1] != 3 {
        return Err(ScenarioError::new_err(format!(
            "`{what}` = an array of shape ({}, {}): must be N×3 (x, y, z per sphere)",
            shape[0], shape[1]
        )));
    }
    let view = arr.as_array();
    Ok(view
        .rows()
        .into_iter()
        .map(|r| DVec3::new(r[0], r[1], r[2]))
        .collect())
}
