//! The results table: a point's results read from its `summary.json`, and `results.csv`.

use super::grid::Study;
use super::invalid;
use super::values::number;
use crate::error::Result;
use std::path::Path;

impl Study {
    /// The results of a point's row: every result and its error.
    pub(super) fn row(&self, dir: &Path, summary: &serde_json::Value) -> Result<Vec<f64>> {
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
    pub(super) fn csv(&self, rows: &[Option<Vec<f64>>]) -> String {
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
