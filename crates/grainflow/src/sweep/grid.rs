//! The checked `[[vary]]` tables (factors of the grid) and the grid points: point `i`'s
//! setting of every table and its scenario text.

use super::invalid;
use super::schema::{StudySpec, Vary};
use super::values::set;
use crate::error::{Error, Result};
use crate::scenario::Scenario;
use crate::toml_file;
use std::path::{Path, PathBuf};

/// A checked `[[vary]]` table: one factor of the grid.
#[derive(Clone, Debug)]
pub(super) struct Factor {
    /// A linked table's name; `None` for a single key.
    pub(super) name: Option<String>,
    /// The scenario keys it sets.
    pub(super) keys: Vec<String>,
    /// Its settings, one value per key.
    pub(super) rows: Vec<Vec<toml::Value>>,
    /// A linked table's label of each row.
    pub(super) labels: Option<Vec<String>>,
}

/// A checked study, ready to run.
#[derive(Clone, Debug)]
pub struct Study {
    /// The study file.
    pub path: PathBuf,
    /// Its contents.
    pub spec: StudySpec,
    /// The `[[vary]]` tables, in order.
    pub(super) factors: Vec<Factor>,
    /// One scenario text per grid point.
    pub(super) texts: Vec<String>,
}

impl Study {
    /// Reads the study at `path` and its base scenario, expands the grid and checks every key.
    pub fn load(path: &Path) -> Result<Study> {
        Study::parse(&toml_file::read_text(path)?, path)
    }

    /// Like [`Study::load`] with the study's text given.
    pub fn parse(text: &str, path: &Path) -> Result<Study> {
        let spec: StudySpec = toml_file::parse(text, path)?;
        let base_path = path.parent().unwrap_or(Path::new("")).join(&spec.base);
        let base: toml::Table = toml_file::read(&base_path)?;
        if spec.vary.is_empty() {
            return Err(invalid(path, "vary", "[]", "at least one [[vary]] table"));
        }
        let factors = spec
            .vary
            .iter()
            .enumerate()
            .map(|(i, v)| Factor::new(v, i, path))
            .collect::<Result<Vec<_>>>()?;
        let mut study = Study {
            path: path.to_path_buf(),
            spec,
            factors,
            texts: Vec::new(),
        };
        study.check_names()?;
        study.check_plots()?;
        study.check_point_count()?;
        for point in 0..study.points() {
            let mut table = base.clone();
            for (i, f) in study.factors.iter().enumerate() {
                for (j, (key, value)) in f.keys.iter().zip(study.setting(point, i)).enumerate() {
                    set(&mut table, key, value.clone()).map_err(|missing| {
                        let allowed =
                            format!("`{missing}` does not exist in {}", base_path.display());
                        invalid(path, f.key_field(i, j), key, &allowed)
                    })?;
                }
            }
            let text = toml::to_string(&table).map_err(|e| Error::Parse {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?;
            Scenario::parse(&text, &study.point_label(point))?;
            study.texts.push(text);
        }
        Ok(study)
    }

    /// Refuses a grid of more points than [`crate::error::MAX_ENTRIES`], counted before
    /// any point's scenario is written (the product of a few long `range`s does not even
    /// fit an integer).
    fn check_point_count(&self) -> Result<()> {
        let points: f64 = self.factors.iter().map(|f| f.rows.len() as f64).product();
        crate::error::check_size("vary", points, crate::error::MAX_ENTRIES, "grid points")
            .map(|_| ())
            .map_err(|invalid| Error::Invalid {
                path: self.path.clone(),
                invalid,
            })
    }

    /// Refuses a key or linked-table name that appears in more than one place.
    fn check_names(&self) -> Result<()> {
        let mut seen: Vec<&str> = Vec::new();
        for (i, f) in self.factors.iter().enumerate() {
            let name = f.name.as_deref().map(|n| (format!("vary[{i}].name"), n));
            let keys = f
                .keys
                .iter()
                .enumerate()
                .map(|(j, k)| (f.key_field(i, j), k.as_str()));
            for (field, name) in name.into_iter().chain(keys) {
                if seen.contains(&name) {
                    let allowed = "used once among the [[vary]] keys and names";
                    return Err(invalid(&self.path, field, name, allowed));
                }
                seen.push(name);
            }
        }
        Ok(())
    }

    /// Refuses a plot whose x is not a varied key, whose series are not other `[[vary]]`
    /// tables, or whose y is not a result.
    fn check_plots(&self) -> Result<()> {
        let names: Vec<&str> = self.spec.results.iter().map(|r| r.name.as_str()).collect();
        for (i, p) in self.spec.plots.iter().enumerate() {
            let Some((xf, _)) = self.find_key(&p.x) else {
                return Err(invalid(
                    &self.path,
                    format!("plots[{i}].x"),
                    &p.x,
                    "a varied key",
                ));
            };
            for (k, s) in p.series.iter().enumerate() {
                let other_table = self.find_factor(s).is_some_and(|f| f != xf);
                if !other_table || p.series[..k].contains(s) {
                    let allowed = "a [[vary]] table (its `key`, or the `name` of linked `keys`) \
                                   other than x's, named once";
                    return Err(invalid(
                        &self.path,
                        format!("plots[{i}].series"),
                        s,
                        allowed,
                    ));
                }
            }
            if let Some(y) = p.y.iter().find(|y| !names.contains(&y.as_str())) {
                let allowed = "the name of a [[results]] table";
                return Err(invalid(&self.path, format!("plots[{i}].y"), y, allowed));
            }
        }
        Ok(())
    }

    /// The `[[vary]]` table that sets scenario key `key`, and the key's place in it.
    pub(super) fn find_key(&self, key: &str) -> Option<(usize, usize)> {
        self.factors
            .iter()
            .enumerate()
            .find_map(|(i, f)| f.keys.iter().position(|k| k == key).map(|j| (i, j)))
    }

    /// The `[[vary]]` table called `name` (its key, or a linked table's name).
    pub(super) fn find_factor(&self, name: &str) -> Option<usize> {
        self.factors.iter().position(|f| f.name() == name)
    }

    /// Number of grid points.
    pub fn points(&self) -> usize {
        self.factors.iter().map(|f| f.rows.len()).product()
    }

    /// Index into the rows of `[[vary]]` `i` at grid point `point`.
    pub(super) fn coordinate(&self, point: usize, i: usize) -> usize {
        let inner: usize = self.factors[i + 1..].iter().map(|f| f.rows.len()).product();
        (point / inner) % self.factors[i].rows.len()
    }

    /// The values of `[[vary]]` `i` at `point`, one per key.
    pub(super) fn setting(&self, point: usize, i: usize) -> &[toml::Value] {
        &self.factors[i].rows[self.coordinate(point, i)]
    }

    /// The parameter columns of `point`, named: for every `[[vary]]` in order, a labelled
    /// linked table's label (under its name), then the value of each of its keys.
    pub(super) fn parameters(&self, point: usize) -> Vec<(&str, toml::Value)> {
        let mut columns = Vec::new();
        for (i, f) in self.factors.iter().enumerate() {
            let row = self.coordinate(point, i);
            if let Some(labels) = &f.labels {
                columns.push((f.name(), toml::Value::String(labels[row].clone())));
            }
            columns.extend(
                f.keys
                    .iter()
                    .map(String::as_str)
                    .zip(f.rows[row].iter().cloned()),
            );
        }
        columns
    }

    /// The scenario text of grid point `point`.
    pub fn scenario_text(&self, point: usize) -> &str {
        &self.texts[point]
    }

    /// `study.toml[point 3]`: the name errors of the point's scenario are reported against.
    pub(super) fn point_label(&self, point: usize) -> PathBuf {
        PathBuf::from(format!("{}[point {point}]", self.path.display()))
    }
}

impl Factor {
    /// Checks `[[vary]]` table `i` of the study at `path` and expands its values.
    pub(super) fn new(v: &Vary, i: usize, path: &Path) -> Result<Factor> {
        let at = |field: &str| format!("vary[{i}]{field}");
        let values = match (&v.values, v.range) {
            (Some(list), None) if !list.is_empty() => list.clone(),
            (None, Some(r)) if r.steps >= 1 => {
                crate::error::check_size(
                    &at(".range.steps"),
                    r.steps as f64,
                    crate::error::MAX_ENTRIES,
                    "values",
                )
                .map_err(|invalid| crate::Error::Invalid {
                    path: path.to_path_buf(),
                    invalid,
                })?;
                r.linear().into_iter().map(toml::Value::Float).collect()
            }
            _ => {
                let value = v.key.as_ref().or(v.name.as_ref()).cloned();
                let value = value.or_else(|| v.keys.as_ref().map(|k| k.join(", ")));
                let allowed = "exactly one of a non-empty `values` list or `range` with steps ≥ 1";
                return Err(invalid(path, at(""), value.unwrap_or_default(), allowed));
            }
        };
        match (&v.key, &v.keys) {
            (Some(key), None) => {
                if v.name.is_some() || v.labels.is_some() {
                    let allowed =
                        "a single `key` without `name` or `labels` (those are for linked `keys`)";
                    return Err(invalid(path, at(".key"), key, allowed));
                }
                Ok(Factor {
                    name: None,
                    keys: vec![key.clone()],
                    rows: values.into_iter().map(|value| vec![value]).collect(),
                    labels: None,
                })
            }
            (None, Some(keys)) if !keys.is_empty() => {
                let Some(name) = &v.name else {
                    let allowed = "a `name` for the linked `keys` (the series and column name)";
                    return Err(invalid(path, at(".name"), keys.join(", "), allowed));
                };
                if let Some(r) = v.range {
                    let value = format!(
                        "{{ from = {}, to = {}, steps = {} }}",
                        r.from, r.to, r.steps
                    );
                    let allowed = "no `range` with linked `keys`: a `values` list of rows";
                    return Err(invalid(path, at(".range"), value, allowed));
                }
                let rows = values
                    .iter()
                    .enumerate()
                    .map(|(r, row)| match row {
                        toml::Value::Array(row) if row.len() == keys.len() => Ok(row.clone()),
                        _ => {
                            let allowed = format!(
                                "a list of {} values, one for each of `keys` ({})",
                                keys.len(),
                                keys.join(", ")
                            );
                            Err(invalid(path, at(&format!(".values[{r}]")), row, &allowed))
                        }
                    })
                    .collect::<Result<Vec<_>>>()?;
                if let Some(labels) = v.labels.as_ref().filter(|l| l.len() != rows.len()) {
                    let allowed = format!("one label per row of `values` ({})", rows.len());
                    return Err(invalid(path, at(".labels"), labels.len(), &allowed));
                }
                Ok(Factor {
                    name: Some(name.clone()),
                    keys: keys.clone(),
                    rows,
                    labels: v.labels.clone(),
                })
            }
            (Some(key), Some(keys)) => {
                let value = format!("key = {key:?}, keys = {keys:?}");
                let allowed = "either one scenario `key` or linked `keys`, not both";
                Err(invalid(path, at(""), value, allowed))
            }
            (None, Some(_)) => {
                let allowed = "a non-empty list of scenario keys";
                Err(invalid(path, at(".keys"), "[]", allowed))
            }
            (None, None) => {
                let allowed = "one scenario `key`, or linked `keys` with a `name`";
                Err(invalid(path, at(""), "no `key` or `keys`", allowed))
            }
        }
    }

    /// What plots' `series` call it: a linked table's name, or the single key.
    pub(super) fn name(&self) -> &str {
        self.name.as_deref().unwrap_or(&self.keys[0])
    }

    /// Where key `j` of this table, `[[vary]]` `i`, is written in the study.
    fn key_field(&self, i: usize, j: usize) -> String {
        if self.name.is_some() {
            format!("vary[{i}].keys[{j}]")
        } else {
            format!("vary[{i}].key")
        }
    }
}
