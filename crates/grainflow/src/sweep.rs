//! Parameter studies: one base scenario, a grid of values for some of its keys, a table and
//! plots of chosen `summary.json` fields over the grid.
//!
//! ```toml
//! base = "../simple-shear.toml"          # scenario file, relative to the study file
//! [[vary]]                                # the grid is the product of all [[vary]] tables
//! key = "interactions.0.tangential.friction"   # dotted path into the scenario (array index as a number)
//! values = [0.0, 0.1, 0.3]               # or range = { from = 0.0, to = 1.0, steps = 6 }
//! [[vary]]
//! key = "particles.0.solid_fraction"
//! values = [0.4, 0.5]
//! [[results]]                             # the table's columns: dotted paths into summary.json
//! name = "P_yy*"
//! path = "stress_star.yy.value"
//! error = "stress_star.yy.error"          # optional
//! [[plots]]                               # one PNG per y: OUT/<y>_vs_<x>.png
//! x = "interactions.0.tangential.friction"
//! y = ["P_yy*"]
//! series = "particles.0.solid_fraction"   # optional: one curve per value
//! ```
//!
//! Every key must already exist in the base scenario. Grid point `i` (the first `[[vary]]`
//! varies slowest) is the base with its keys replaced, parsed as `STUDY[point i]` and run
//! into `OUT/points/NNN/`; the points run in parallel. `OUT/results.csv` (one row per
//! finished point: index, every varied key, every result and its `<name>_error`) is
//! rewritten atomically after each point, the plots at the end. A point whose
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

/// One varied scenario key with its values.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vary {
    /// Dotted path into the scenario TOML (`interactions.0.normal.restitution`).
    pub key: String,
    /// The values, as written.
    #[serde(default)]
    pub values: Option<Vec<toml::Value>>,
    /// Or evenly spaced values.
    #[serde(default)]
    pub range: Option<Steps>,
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
    /// The varied key on the x axis.
    pub x: String,
    /// Result names, one figure each.
    pub y: Vec<String>,
    /// The varied key whose values label the curves. Points that differ in any varied key
    /// other than `x` are always on separate curves.
    #[serde(default)]
    pub series: Option<String>,
}

/// A checked study, ready to run.
#[derive(Clone, Debug)]
pub struct Study {
    /// The study file.
    pub path: PathBuf,
    /// Its contents.
    pub spec: StudySpec,
    /// The values of each `[[vary]]`, in order.
    values: Vec<Vec<toml::Value>>,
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
        let mut values = Vec::new();
        for (i, v) in spec.vary.iter().enumerate() {
            let list = match (&v.values, v.range) {
                (Some(list), None) if !list.is_empty() => list.clone(),
                (None, Some(r)) if r.steps >= 1 => (0..r.steps)
                    .map(|k| {
                        let f = if r.steps > 1 {
                            k as f64 / (r.steps - 1) as f64
                        } else {
                            0.0
                        };
                        toml::Value::Float(r.from + f * (r.to - r.from))
                    })
                    .collect(),
                _ => {
                    return Err(invalid(
                        path,
                        format!("vary[{i}]"),
                        &v.key,
                        "exactly one of a non-empty `values` list or `range` with steps ≥ 1",
                    ))
                }
            };
            if spec.vary[..i].iter().any(|w| w.key == v.key) {
                return Err(invalid(
                    path,
                    format!("vary[{i}].key"),
                    &v.key,
                    "varied once",
                ));
            }
            values.push(list);
        }
        let names: Vec<&str> = spec.results.iter().map(|r| r.name.as_str()).collect();
        for (i, p) in spec.plots.iter().enumerate() {
            let varied = |k: &str| spec.vary.iter().any(|v| v.key == k);
            if !varied(&p.x) {
                return Err(invalid(path, format!("plots[{i}].x"), &p.x, "a varied key"));
            }
            if let Some(s) = p.series.as_deref().filter(|s| !varied(s) || *s == p.x) {
                let allowed = "a varied key other than x";
                return Err(invalid(path, format!("plots[{i}].series"), s, allowed));
            }
            if let Some(y) = p.y.iter().find(|y| !names.contains(&y.as_str())) {
                let allowed = "the name of a [[results]] table";
                return Err(invalid(path, format!("plots[{i}].y"), y, allowed));
            }
        }
        let mut study = Study {
            path: path.to_path_buf(),
            spec,
            values,
            texts: Vec::new(),
        };
        for point in 0..study.points() {
            let mut table = base.clone();
            for (i, v) in study.spec.vary.iter().enumerate() {
                let value = study.values[i][study.coordinate(point, i)].clone();
                set(&mut table, &v.key, value).map_err(|missing| {
                    let allowed = format!("`{missing}` does not exist in {}", base_path.display());
                    invalid(path, format!("vary[{i}].key"), &v.key, &allowed)
                })?;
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

    /// Number of grid points.
    pub fn points(&self) -> usize {
        self.values.iter().map(Vec::len).product()
    }

    /// Index into the values of `[[vary]]` `i` at grid point `point`.
    fn coordinate(&self, point: usize, i: usize) -> usize {
        let inner: usize = self.values[i + 1..].iter().map(Vec::len).product();
        (point / inner) % self.values[i].len()
    }

    /// The value of `[[vary]]` `i` at `point`.
    fn value(&self, point: usize, i: usize) -> &toml::Value {
        &self.values[i][self.coordinate(point, i)]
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
                let row = self.row(point, &dir, &summary)?;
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
            &built,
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
            .spec
            .vary
            .iter()
            .enumerate()
            .map(|(i, v)| (v.key.clone(), toml_to_json(self.value(point, i))))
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

    /// The numbers of a point's row: every varied value, then every result and its error.
    fn row(&self, point: usize, dir: &Path, summary: &serde_json::Value) -> Result<Vec<f64>> {
        let mut row: Vec<f64> = (0..self.spec.vary.len())
            .map(|i| number(self.value(point, i)))
            .collect();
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

    /// `results.csv` with the rows finished so far.
    fn csv(&self, rows: &[Option<Vec<f64>>]) -> String {
        let mut header: Vec<String> = vec!["point".into()];
        header.extend(self.spec.vary.iter().map(|v| csv_field(&v.key)));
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
            for (i, x) in row.iter().enumerate() {
                fields.push(
                    match (i < self.spec.vary.len()).then(|| self.value(point, i)) {
                        Some(toml::Value::String(s)) => csv_field(s),
                        Some(v @ (toml::Value::Array(_) | toml::Value::Table(_))) => {
                            csv_field(&v.to_string())
                        }
                        _ => x.to_string(),
                    },
                );
            }
            text += &(fields.join(",") + "\n");
        }
        text
    }

    /// Column of the row where result `name` (or its error) is.
    fn result_column(&self, name: &str) -> (usize, Option<usize>) {
        let mut column = self.spec.vary.len();
        for r in &self.spec.results {
            let error = r.error.as_ref().map(|_| column + 1);
            if r.name == name {
                return (column, error);
            }
            column += 1 + usize::from(error.is_some());
        }
        unreachable!("plot names were checked against the results")
    }

    /// Result `y` against `plot.x`, one curve per combination of the other varied keys.
    fn figure(&self, plot: &Plot, y: &str, rows: &[Vec<f64>]) -> Figure {
        let vary = &self.spec.vary;
        let xi = vary.iter().position(|v| v.key == plot.x).expect("checked");
        let mut others: Vec<usize> = (0..vary.len()).filter(|&i| i != xi).collect();
        if let Some(s) = &plot.series {
            let si = vary.iter().position(|v| &v.key == s).expect("checked");
            others.retain(|&i| i != si);
            others.insert(0, si);
        }
        let (yc, ec) = self.result_column(y);
        let mut curves: Vec<(String, Vec<Point>)> = Vec::new();
        for (point, row) in rows.iter().enumerate() {
            let label = others
                .iter()
                .map(|&i| format!("{} = {}", short(&vary[i].key), self.value(point, i)))
                .collect::<Vec<_>>()
                .join(", ");
            let p = (row[xi], row[yc], ec.map_or(0.0, |c| row[c]));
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
