//! Running the grid points into `OUT/points/NNN/`, in parallel; a point already finished
//! with the same scenario text is skipped.

use super::figure::file_safe;
use super::grid::Study;
use super::values::toml_to_json;
use crate::error::{Error, Result};
use crate::io::checkpoint::fingerprint;
use crate::io::write_atomic;
use crate::run::{execute, RunOptions};
use crate::scenario::Scenario;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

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

impl Study {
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
        let summary = execute(
            built,
            fp,
            RunOptions {
                out_dir: dir.to_path_buf(),
                resume: false,
                interrupt: None,
                on_progress: None,
            },
        )?
        .summary
        .to_json();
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
