//! Running the grid points into `OUT/points/NNN/`, in parallel; a point already finished
//! with the same scenario (its tables and the files it reads) is skipped.

use super::figure::file_safe;
use super::grid::Study;
use super::values::toml_to_json;
use crate::error::{Error, Result};
use crate::io::checkpoint::fingerprint;
use crate::io::write_atomic;
use crate::run::{execute, RunOptions};
use crate::scenario::changes::inputs;
use crate::scenario::Scenario;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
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
    /// True when an interrupt stopped the study: the points in flight were checkpointed
    /// (a later run resumes them), points not yet started were not run, and no plot was
    /// written.
    pub interrupted: bool,
}

impl Study {
    /// Runs every unfinished point into `out/points/NNN/`, in parallel, and writes
    /// `out/results.csv` and the plots.
    pub fn run(&self, out: &Path) -> Result<SweepReport> {
        self.run_until(out, None)
    }

    /// [`Study::run`], stopping cleanly once `interrupt` is set (Ctrl-C, SIGTERM): each
    /// point in flight writes its checkpoint and is resumed by the next run; finished
    /// points are kept.
    pub fn run_until(&self, out: &Path, interrupt: Option<&AtomicBool>) -> Result<SweepReport> {
        let stopped = || interrupt.is_some_and(|f| f.load(Ordering::Relaxed));
        let n = self.points();
        let rows: Mutex<Vec<Option<Vec<f64>>>> = Mutex::new(vec![None; n]);
        let csv_path = out.join("results.csv");
        std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
        let ran = (0..n)
            .into_par_iter()
            .map(|point| -> Result<usize> {
                let dir = out.join("points").join(format!("{point:03}"));
                let scenario = Scenario::parse(&self.texts[point], &self.point_label(point))?;
                // Of the scenario's inputs (its tables and the contents of the files it
                // reads), so a point reruns when either changed.
                let fp = fingerprint(inputs(&scenario).to_string());
                let (summary, ran) = match finished(&dir, fp) {
                    Some(summary) => (summary, 0),
                    None if stopped() => return Ok(0),
                    None => match self.run_point(point, &scenario, &dir, fp, interrupt)? {
                        Some(summary) => (summary, 1),
                        None => return Ok(0),
                    },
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
        let rows = rows.into_inner().expect("no point panicked");
        if rows.iter().any(Option::is_none) {
            return Ok(SweepReport {
                points: n,
                ran,
                skipped: rows.iter().flatten().count() - ran,
                written: vec![csv_path],
                interrupted: true,
            });
        }
        let rows: Vec<Vec<f64>> = rows
            .into_iter()
            .map(|r| r.expect("every point has a row"))
            .collect();
        let mut written = vec![csv_path];
        for plot in &self.spec.plots {
            for y in &plot.y {
                let path = out.join(format!("{}_vs_{}.png", file_safe(y), file_safe(&plot.x)));
                self.figure(plot, y, &rows).save(&path, 800, 600)?;
                written.push(path);
            }
        }
        Ok(SweepReport {
            points: n,
            ran,
            skipped: n - ran,
            written,
            interrupted: false,
        })
    }

    /// Builds and runs grid point `point` (its parsed `scenario`) into `dir`, then records
    /// its fingerprint `fp`. The summary is read back from `summary.json`, so a later run
    /// that skips the point puts the same numbers in the table.
    /// Returns `None` when the interrupt stopped it (its checkpoint and marker are kept, so
    /// the next run resumes it).
    fn run_point(
        &self,
        point: usize,
        scenario: &Scenario,
        dir: &Path,
        fp: u64,
        interrupt: Option<&AtomicBool>,
    ) -> Result<Option<serde_json::Value>> {
        let marker = dir.join("point.json");
        let resume = interrupted(dir, fp);
        if marker.exists() {
            std::fs::remove_file(&marker).map_err(|e| Error::io(&marker, e))?;
        }
        let built = scenario.build()?;
        let report = execute(
            built,
            fp,
            RunOptions {
                out_dir: dir.to_path_buf(),
                resume,
                allow_changes: false,
                interrupt,
                on_progress: None,
                comm: None,
                scenario_text: Some(&self.texts[point]),
            },
        )?;
        let summary = report.summary.to_json();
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
        Ok((!report.interrupted).then_some(summary))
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

/// Whether `dir` holds a point of fingerprint `fp` stopped by an interrupt, with its
/// checkpoint: the point is then resumed rather than run again.
fn interrupted(dir: &Path, fp: u64) -> bool {
    let read = |name: &str| -> Option<serde_json::Value> {
        serde_json::from_str(&std::fs::read_to_string(dir.join(name)).ok()?).ok()
    };
    let (Some(marker), Some(summary)) = (read("point.json"), read("summary.json")) else {
        return false;
    };
    marker["fingerprint"].as_u64() == Some(fp)
        && summary["interrupted"] == true
        && dir.join(crate::run::CHECKPOINT_FILE).exists()
}
