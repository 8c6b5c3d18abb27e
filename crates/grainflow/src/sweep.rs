//! Parameter studies: one base scenario, a grid of values for some of its keys, a table and
//! plots of chosen `summary.json` fields over the grid.
//!
//! ```toml
//! base = "../simple-shear.toml"          # scenario file, relative to the study file
//! [[vary]]                                # the grid is the product of all [[vary]] tables
//! key = "hard.friction"                   # dotted path into the scenario (array index as a number)
//! values = [0.0, 0.1, 0.3]               # or range = { from = 0.0, to = 1.0, steps = 6 }
//! [[vary]]                                # linked keys: they change together, one row per setting
//! name = "model"                          # required with keys: for `series` and the label column
//! keys = ["hard.beta0", "domain.hi"]
//! values = [[0.0, [5.2094, 5.2094, 5.2094]], [0.3, [4.836, 4.836, 4.836]]]
//! labels = ["β0 = 0, ν = 0.4", "β0 = 0.3, ν = 0.5"]   # optional, one per row
//! [[results]]                             # the table's columns: dotted paths into summary.json
//! name = "P_yy*"
//! path = "stress_star.yy.value"
//! error = "stress_star.yy.error"          # optional
//! [[plots]]                               # one PNG per y: OUT/<y>_vs_<x>.png
//! x = "hard.friction"                     # any varied key, also one of a linked table's keys
//! y = ["P_yy*"]
//! series = "model"                        # optional: one curve per row; or a list of tables
//! ```
//!
//! Every `[[vary]]` table is one factor of the grid: a single `key` with its `values` (or
//! `range`), or linked `keys` with a `name` and one row of `values` per setting (no
//! `range`); `labels` belong to linked tables only. Keys and names are used once across the
//! tables, and every key must already exist in the base scenario. Grid point `i` (the first
//! `[[vary]]` varies slowest) is the base with its keys replaced, parsed as `STUDY[point i]`
//! and run into `OUT/points/NNN/`; the points run in parallel. `OUT/results.csv` (one row
//! per finished point: index, for every table its label under its `name` where it has
//! labels and the value of every key, then every result and its `<name>_error`) is
//! rewritten atomically after each point, the plots at the end. A plot has one curve per
//! combination of the tables other than x's; `series` (a table's key or a linked table's
//! name, or a list of them) puts those first in the legend, which shows a row's label or
//! `key = value` for each of its keys, the parts joined with ", ". A point whose
//! `point.json` holds the fingerprint of its scenario text and whose `summary.json` says
//! `"interrupted": false` is finished and is not run again.

use crate::error::{Error, InvalidParameter, Result};
use crate::io::checkpoint::fingerprint;
use crate::io::plot::{Figure, Series, SeriesStyle};
use crate::io::write_atomic;
use crate::run::{execute, RunOptions};
use crate::scenario::Scenario;
use rayon::prelude::*;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// A study file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    /// Base scenario, relative to the study file.
    pub base: PathBuf,
    /// The varied keys; the grid is their product.
    pub vary: Vec<Vary>,
    /// The table's result columns.
    #[serde(default)]
    pub results: Vec<ResultColumn>,
    /// Plots of results against a varied key.
    #[serde(default)]
    pub plots: Vec<Plot>,
}

/// One factor of the grid: a scenario key with its values, or several keys that change
/// together (a linked table), one row of values per setting.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vary {
    /// Dotted path into the scenario TOML (`interactions.0.normal.restitution`).
    #[serde(default)]
    pub key: Option<String>,
    /// Or several such paths, set together from one row of `values`.
    #[serde(default)]
    pub keys: Option<Vec<String>>,
    /// The linked table's name, for plots' `series` and the label column (required with
    /// `keys`, not allowed with `key`).
    #[serde(default)]
    pub name: Option<String>,
    /// The values, as written; with `keys`, one list per setting, one value per key.
    #[serde(default)]
    pub values: Option<Vec<toml::Value>>,
    /// Or evenly spaced values (with `key` only).
    #[serde(default)]
    pub range: Option<Steps>,
    /// One label per row of a linked table, for legends and the label column.
    #[serde(default)]
    pub labels: Option<Vec<String>>,
}

/// `steps` evenly spaced values from `from` to `to` inclusive.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Steps {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (≥ 1).
    pub steps: usize,
}

impl Steps {
    /// The values: `from`, then evenly spaced up to `to`.
    fn values(&self) -> Vec<toml::Value> {
        (0..self.steps)
            .map(|k| {
                let f = if self.steps > 1 {
                    k as f64 / (self.steps - 1) as f64
                } else {
                    0.0
                };
                toml::Value::Float(self.from + f * (self.to - self.from))
            })
            .collect()
    }
}

/// A column of the results table.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResultColumn {
    /// Column name.
    pub name: String,
    /// Dotted path into `summary.json`.
    pub path: String,
    /// Dotted path of its standard error, if any.
    #[serde(default)]
    pub error: Option<String>,
}

/// A figure: results against one varied key.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plot {
    /// The varied key on the x axis (a single key or one of a linked table's keys).
    pub x: String,
    /// Result names, one figure each.
    pub y: Vec<String>,
    /// The `[[vary]]` tables (a single key, or a linked table's name) that label the curves,
    /// first in the legend; written as one name or a list. Points that differ in any
    /// `[[vary]]` table other than x's are always on separate curves.
    #[serde(default, deserialize_with = "one_or_many")]
    pub series: Vec<String>,
}

/// A name or a list of names.
fn one_or_many<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Vec<String>, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged, expecting = "a name or a list of names")]
    enum OneOrMany {
        One(String),
        Many(Vec<String>),
    }
    Ok(match OneOrMany::deserialize(d)? {
        OneOrMany::One(s) => vec![s],
        OneOrMany::Many(v) => v,
    })
}

/// A checked `[[vary]]` table: one factor of the grid.
#[derive(Clone, Debug)]
struct Factor {
    /// A linked table's name; `None` for a single key.
    name: Option<String>,
    /// The scenario keys it sets.
    keys: Vec<String>,
    /// Its settings, one value per key.
    rows: Vec<Vec<toml::Value>>,
    /// A linked table's label of each row.
    labels: Option<Vec<String>>,
}

/// A checked study, ready to run.
#[derive(Clone, Debug)]
pub struct Study {
    /// The study file.
    pub path: PathBuf,
    /// Its contents.
    pub spec: StudySpec,
    /// The `[[vary]]` tables, in order.
    factors: Vec<Factor>,
    /// One scenario text per grid point.
    texts: Vec<String>,
}

/// What [`Study::run`] did.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepReport {
    /// Grid points.
    pub points: usize,
    /// Points run now.
    pub ran: usize,
    /// Points found finished and skipped.
    pub skipped: usize,
    /// Files written: `results.csv` and the plots.
    pub written: Vec<PathBuf>,
}

fn invalid(path: &Path, key: impl Into<String>, value: impl ToString, allowed: &str) -> Error {
    Error::Invalid {
        path: path.to_path_buf(),
        invalid: InvalidParameter::new(key, value, allowed),
    }
}

impl Study {
    /// Reads the study at `path` and its base scenario, expands the grid and checks every key.
    pub fn load(path: &Path) -> Result<Study> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Study::parse(&text, path)
    }

    /// Like [`Study::load`] with the study's text given.
    pub fn parse(text: &str, path: &Path) -> Result<Study> {
        let spec: StudySpec = toml::from_str(text).map_err(|e| Error::Parse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let base_path = path.parent().unwrap_or(Path::new("")).join(&spec.base);
        let base_text =
            std::fs::read_to_string(&base_path).map_err(|e| Error::io(&base_path, e))?;
        let base: toml::Table = toml::from_str(&base_text).map_err(|e| Error::Parse {
            path: base_path.clone(),
            message: e.to_string(),
        })?;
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
    fn find_key(&self, key: &str) -> Option<(usize, usize)> {
        self.factors
            .iter()
            .enumerate()
            .find_map(|(i, f)| f.keys.iter().position(|k| k == key).map(|j| (i, j)))
    }

    /// The `[[vary]]` table called `name` (its key, or a linked table's name).
    fn find_factor(&self, name: &str) -> Option<usize> {
        self.factors.iter().position(|f| f.name() == name)
    }

    /// Number of grid points.
    pub fn points(&self) -> usize {
        self.factors.iter().map(|f| f.rows.len()).product()
    }

    /// Index into the rows of `[[vary]]` `i` at grid point `point`.
    fn coordinate(&self, point: usize, i: usize) -> usize {
        let inner: usize = self.factors[i + 1..].iter().map(|f| f.rows.len()).product();
        (point / inner) % self.factors[i].rows.len()
    }

    /// The values of `[[vary]]` `i` at `point`, one per key.
    fn setting(&self, point: usize, i: usize) -> &[toml::Value] {
        &self.factors[i].rows[self.coordinate(point, i)]
    }

    /// The parameter columns of `point`, named: for every `[[vary]]` in order, a labelled
    /// linked table's label (under its name), then the value of each of its keys.
    fn parameters(&self, point: usize) -> Vec<(&str, toml::Value)> {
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
    fn point_label(&self, point: usize) -> PathBuf {
        PathBuf::from(format!("{}[point {point}]", self.path.display()))
    }

    /// Runs every unfinished point into `out/points/NNN/`, in parallel, and writes
    /// `out/results.csv` and the plots.
    pub fn run(&self, out: &Path) -> Result<SweepReport> {
        let n = self.points();
        let rows: Mutex<Vec<Option<Vec<f64>>>> = Mutex::new(vec![None; n]);
        let csv_path = out.join("results.csv");
        std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
        let ran = (0..n)
            .into_par_iter()
            .map(|point| -> Result<usize> {
                let dir = out.join("points").join(format!("{point:03}"));
                let fp = fingerprint(&self.texts[point]);
                let (summary, ran) = match finished(&dir, fp) {
                    Some(summary) => (summary, 0),
                    None => (self.run_point(point, &dir, fp)?, 1),
                };
                let row = self.row(&dir, &summary)?;
                let mut rows = rows.lock().expect("no point panicked");
                rows[point] = Some(row);
                write_atomic(&csv_path, self.csv(&rows).as_bytes())?;
                Ok(ran)
            })
            .collect::<Result<Vec<usize>>>()?
            .into_iter()
            .sum();
        let rows: Vec<Vec<f64>> = rows
            .into_inner()
            .expect("no point panicked")
            .into_iter()
            .map(|r| r.expect("every point has a row"))
            .collect();
        let mut written = vec![csv_path];
        for plot in &self.spec.plots {
            for y in &plot.y {
                let path = out.join(format!("{}_vs_{}.png", file_safe(y), file_safe(&plot.x)));
                self.figure(plot, y, &rows).save_png(&path, 800, 600)?;
                written.push(path);
            }
        }
        Ok(SweepReport {
            points: n,
            ran,
            skipped: n - ran,
            written,
        })
    }

    /// Builds and runs grid point `point` into `dir`, then records its fingerprint. The
    /// summary is read back from `summary.json`, so a later run that skips the point puts
    /// the same numbers in the table.
    fn run_point(&self, point: usize, dir: &Path, fp: u64) -> Result<serde_json::Value> {
        let marker = dir.join("point.json");
        if marker.exists() {
            std::fs::remove_file(&marker).map_err(|e| Error::io(&marker, e))?;
        }
        let built = Scenario::parse(&self.texts[point], &self.point_label(point))?.build()?;
        execute(
            built,
            fp,
            RunOptions {
                out_dir: dir.to_path_buf(),
                resume: false,
                interrupt: None,
                on_progress: None,
            },
        )?;
        let summary_path = dir.join("summary.json");
        let summary = std::fs::read_to_string(&summary_path)
            .map_err(|e| Error::io(&summary_path, e))
            .and_then(|text| {
                serde_json::from_str(&text).map_err(|e| Error::Parse {
                    path: summary_path.clone(),
                    message: e.to_string(),
                })
            })?;
        let parameters: serde_json::Map<String, serde_json::Value> = self
            .parameters(point)
            .into_iter()
            .map(|(name, v)| (name.to_string(), toml_to_json(&v)))
            .collect();
        let record = serde_json::json!({
            "point": point,
            "fingerprint": fp,
            "parameters": parameters,
        });
        let text = serde_json::to_string_pretty(&record).expect("JSON of plain values");
        write_atomic(&marker, text.as_bytes())?;
        Ok(summary)
    }

    /// The results of a point's row: every result and its error.
    fn row(&self, dir: &Path, summary: &serde_json::Value) -> Result<Vec<f64>> {
        let mut row = Vec::new();
        for (i, r) in self.spec.results.iter().enumerate() {
            let field = |p: &str, key: String| {
                lookup(summary, p).ok_or_else(|| {
                    let allowed =
                        format!("a numeric field of {}", dir.join("summary.json").display());
                    invalid(&self.path, key, p, &allowed)
                })
            };
            row.push(field(&r.path, format!("results[{i}].path"))?);
            if let Some(e) = &r.error {
                row.push(field(e, format!("results[{i}].error"))?);
            }
        }
        Ok(row)
    }

    /// `results.csv` with the rows finished so far: index, parameters, results.
    fn csv(&self, rows: &[Option<Vec<f64>>]) -> String {
        let mut header: Vec<String> = vec!["point".into()];
        // Every point has the same parameter columns.
        header.extend(self.parameters(0).iter().map(|(name, _)| csv_field(name)));
        for r in &self.spec.results {
            header.push(csv_field(&r.name));
            if r.error.is_some() {
                header.push(csv_field(&format!("{}_error", r.name)));
            }
        }
        let mut text = header.join(",") + "\n";
        for (point, row) in rows.iter().enumerate() {
            let Some(row) = row else { continue };
            let mut fields = vec![point.to_string()];
            fields.extend(self.parameters(point).iter().map(|(_, v)| csv_value(v)));
            fields.extend(row.iter().map(f64::to_string));
            text += &(fields.join(",") + "\n");
        }
        text
    }

    /// Column of the row where result `name` (or its error) is.
    fn result_column(&self, name: &str) -> (usize, Option<usize>) {
        let mut column = 0;
        for r in &self.spec.results {
            let error = r.error.as_ref().map(|_| column + 1);
            if r.name == name {
                return (column, error);
            }
            column += 1 + usize::from(error.is_some());
        }
        unreachable!("plot names were checked against the results")
    }

    /// Result `y` against `plot.x`, one curve per combination of the other `[[vary]]`
    /// tables, `plot.series` first in the legend.
    fn figure(&self, plot: &Plot, y: &str, rows: &[Vec<f64>]) -> Figure {
        let (xf, xk) = self.find_key(&plot.x).expect("checked");
        let mut others: Vec<usize> = plot
            .series
            .iter()
            .map(|s| self.find_factor(s).expect("checked"))
            .collect();
        let rest: Vec<usize> = (0..self.factors.len())
            .filter(|i| *i != xf && !others.contains(i))
            .collect();
        others.extend(rest);
        let (yc, ec) = self.result_column(y);
        let mut curves: Vec<(String, Vec<Point>)> = Vec::new();
        for (point, row) in rows.iter().enumerate() {
            let label = others
                .iter()
                .map(|&i| self.factors[i].legend(self.coordinate(point, i)))
                .collect::<Vec<_>>()
                .join(", ");
            let x = number(&self.setting(point, xf)[xk]);
            let p = (x, row[yc], ec.map_or(0.0, |c| row[c]));
            if !(p.0.is_finite() && p.1.is_finite()) {
                continue;
            }
            match curves.iter_mut().find(|(l, _)| *l == label) {
                Some((_, points)) => points.push(p),
                None => curves.push((label, vec![p])),
            }
        }
        let mut figure = Figure::new(format!("{y} vs {}", plot.x), plot.x.clone(), y);
        for (label, mut points) in curves {
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            let xy = points.iter().map(|p| (p.0, p.1)).collect();
            let mut series = Series::new(label, xy, SeriesStyle::LineAndMarkers);
            if ec.is_some() {
                series = series.with_y_err(points.iter().map(|p| p.2).collect());
            }
            figure.series.push(series);
        }
        figure
    }
}

impl Factor {
    /// Checks `[[vary]]` table `i` of the study at `path` and expands its values.
    fn new(v: &Vary, i: usize, path: &Path) -> Result<Factor> {
        let at = |field: &str| format!("vary[{i}]{field}");
        let values = match (&v.values, v.range) {
            (Some(list), None) if !list.is_empty() => list.clone(),
            (None, Some(r)) if r.steps >= 1 => r.values(),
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
    fn name(&self) -> &str {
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

    /// Row `row` in a legend: its label, or `key = value` for each key.
    fn legend(&self, row: usize) -> String {
        match &self.labels {
            Some(labels) => labels[row].clone(),
            None => self
                .keys
                .iter()
                .zip(&self.rows[row])
                .map(|(k, v)| format!("{} = {v}", short(k)))
                .collect::<Vec<_>>()
                .join(", "),
        }
    }
}

/// A plotted point: x, y and the error of y.
type Point = (f64, f64, f64);

/// Replaces the value at dotted `key` in `table`; on a missing step, the path up to it.
fn set(table: &mut toml::Table, key: &str, value: toml::Value) -> std::result::Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    let missing = |k: usize| parts[..=k].join(".");
    let mut here = table.get_mut(parts[0]).ok_or_else(|| missing(0))?;
    for (k, part) in parts.iter().enumerate().skip(1) {
        let next = match here {
            toml::Value::Table(t) => t.get_mut(*part),
            toml::Value::Array(a) => part.parse::<usize>().ok().and_then(|i| a.get_mut(i)),
            _ => None,
        };
        here = next.ok_or_else(|| missing(k))?;
    }
    *here = coerce(here, value);
    Ok(())
}

/// `value` in the base's type where that is a number of the other kind (1 → 1.0, 2.0 → 2).
fn coerce(old: &toml::Value, value: toml::Value) -> toml::Value {
    match (old, &value) {
        (toml::Value::Float(_), toml::Value::Integer(i)) => toml::Value::Float(*i as f64),
        (toml::Value::Integer(_), toml::Value::Float(f)) if f.fract() == 0.0 => {
            toml::Value::Integer(*f as i64)
        }
        _ => value,
    }
}

/// The summary of a finished point in `dir`, if its fingerprint is `fp`.
fn finished(dir: &Path, fp: u64) -> Option<serde_json::Value> {
    let read = |name: &str| -> Option<serde_json::Value> {
        serde_json::from_str(&std::fs::read_to_string(dir.join(name)).ok()?).ok()
    };
    let marker = read("point.json")?;
    let summary = read("summary.json")?;
    (marker["fingerprint"].as_u64() == Some(fp) && summary["interrupted"] == false)
        .then_some(summary)
}

/// The number at dotted `path` in `v` (array indices as numbers).
fn lookup(v: &serde_json::Value, path: &str) -> Option<f64> {
    path.split('.')
        .try_fold(v, |v, part| match v {
            serde_json::Value::Array(a) => a.get(part.parse::<usize>().ok()?),
            _ => v.get(part),
        })?
        .as_f64()
}

/// A varied value as a number (NaN for text, arrays and tables, which the table writes as
/// they are and plots cannot use as x).
fn number(v: &toml::Value) -> f64 {
    match v {
        toml::Value::Float(f) => *f,
        toml::Value::Integer(i) => *i as f64,
        toml::Value::Boolean(b) => f64::from(u8::from(*b)),
        _ => f64::NAN,
    }
}

fn toml_to_json(v: &toml::Value) -> serde_json::Value {
    serde_json::to_value(v).unwrap_or(serde_json::Value::Null)
}

/// A varied value in `results.csv`: numbers (and booleans, as 0 and 1) as numbers, text as
/// it is, arrays and tables in TOML.
fn csv_value(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => csv_field(s),
        toml::Value::Array(_) | toml::Value::Table(_) => csv_field(&v.to_string()),
        _ => number(v).to_string(),
    }
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// `name` with every character other than letters, digits, `.`, `_` and `-` replaced by `_`.
fn file_safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The last part of a dotted key, for legends.
fn short(key: &str) -> &str {
    key.rsplit('.').next().unwrap_or(key)
}

#[cfg(test)]
mod tests {
    use super::*;

    const STUDY: &str = r#"
base = "head-on-linear.toml"
[[vary]]
name = "spring"
keys = ["interactions.0.normal.stiffness", "run.timestep"]
values = [[2e5, 1e-5], [8e5, 5e-6]]
labels = ["soft spring", "stiff spring"]
[[vary]]
key = "interactions.0.normal.restitution"
values = [0.5, 0.9]
[[vary]]
name = "start"
keys = ["run.seed", "run.time"]
values = [[1, 0.2], [2, 0.3]]
[[results]]
name = "KE"
path = "kinetic_energy"
[[plots]]
x = "interactions.0.normal.restitution"
y = ["KE"]
series = ["start", "spring"]
[[plots]]
x = "run.time"
y = ["KE"]
series = "spring"
"#;

    /// Checks the curves of plot `plot` of [`STUDY`], with result KE = the point's index,
    /// against `expected`: legend and (x, KE) points.
    fn assert_curves(plot: usize, expected: [(&str, [(f64, f64); 2]); 4]) {
        let dir = tempfile::tempdir().unwrap();
        let base = include_str!("../../../examples/studies/head-on-linear.toml");
        std::fs::write(dir.path().join("head-on-linear.toml"), base).unwrap();
        let study = Study::parse(STUDY, &dir.path().join("study.toml")).unwrap();
        let rows: Vec<Vec<f64>> = (0..study.points()).map(|p| vec![p as f64]).collect();
        let figure = study.figure(&study.spec.plots[plot], "KE", &rows);
        let curves: Vec<(&str, &[(f64, f64)])> = figure
            .series
            .iter()
            .map(|s| (s.label.as_str(), s.points.as_slice()))
            .collect();
        let expected: Vec<(&str, &[(f64, f64)])> =
            expected.iter().map(|(l, p)| (*l, p.as_slice())).collect();
        assert_eq!(curves, expected);
    }

    #[test]
    fn a_list_series_gives_one_curve_per_combination_in_its_order() {
        // Points: spring slowest, then restitution, start fastest.
        assert_curves(
            0,
            [
                (
                    "seed = 1, time = 0.2, soft spring",
                    [(0.5, 0.0), (0.9, 2.0)],
                ),
                (
                    "seed = 2, time = 0.3, soft spring",
                    [(0.5, 1.0), (0.9, 3.0)],
                ),
                (
                    "seed = 1, time = 0.2, stiff spring",
                    [(0.5, 4.0), (0.9, 6.0)],
                ),
                (
                    "seed = 2, time = 0.3, stiff spring",
                    [(0.5, 5.0), (0.9, 7.0)],
                ),
            ],
        );
    }

    #[test]
    fn x_may_be_a_key_of_a_linked_table() {
        assert_curves(
            1,
            [
                ("soft spring, restitution = 0.5", [(0.2, 0.0), (0.3, 1.0)]),
                ("soft spring, restitution = 0.9", [(0.2, 2.0), (0.3, 3.0)]),
                ("stiff spring, restitution = 0.5", [(0.2, 4.0), (0.3, 5.0)]),
                ("stiff spring, restitution = 0.9", [(0.2, 6.0), (0.3, 7.0)]),
            ],
        );
    }
}
