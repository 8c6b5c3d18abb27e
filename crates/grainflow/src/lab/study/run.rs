//! Running a prepared study: the impacts of each series, or its quasi-static loop, written
//! out as CSV and PNG.

use super::closed_form::{contact_time_theory, friction_of, operator_recoil, restitution_theory};
use super::figure::figure_of;
use super::prepare::Prepared;
use super::schema::Experiment;
use super::table::{collisions_csv, loop_csv, traces_csv};
use crate::error::{Error, Result};
use crate::io::plot::{Figure, Series, SeriesStyle};
use crate::io::write_atomic;
use crate::lab::collide::Outcome;
use crate::lab::drive::{drive_normal, piecewise_linear};
use std::path::{Path, PathBuf};

/// One row of `collisions.csv`.
#[derive(Clone, Debug)]
pub struct Row {
    /// Series label.
    pub label: String,
    /// The collision.
    pub outcome: Outcome,
    /// Closed-form restitution, if any.
    pub restitution_theory: Option<f64>,
    /// Closed-form contact time, if any.
    pub contact_time_theory: Option<f64>,
    /// The hard-sphere operator's recoil tangent with the measured e, if the model has
    /// friction ([`operator_recoil`]).
    pub operator_theory: Option<f64>,
}

impl Prepared {
    /// Runs every collision of an impact experiment (all but `loop`).
    pub fn collisions(&self) -> Vec<Row> {
        let s = &self.study;
        let impacts: Vec<(f64, f64)> = match s.experiment {
            Experiment::Recoil => {
                let v = s.speed.unwrap_or(1.0);
                s.tan_incidence
                    .map_or(vec![], |t| t.linear())
                    .into_iter()
                    .map(|t| (v, t * v))
                    .collect()
            }
            _ => s
                .speeds
                .map_or(vec![], |v| v.logarithmic())
                .into_iter()
                .map(|v| (v, 0.0))
                .collect(),
        };
        let mut rows = Vec::new();
        for (spec, c) in s.series.iter().zip(&self.colliders) {
            let (m, r) = c.effective();
            for &(vn, vs) in &impacts {
                let mut outcome = c.collide(vn, vs);
                if !s.traces {
                    outcome.trace.clear();
                }
                let e = outcome.restitution();
                rows.push(Row {
                    label: spec.label.clone(),
                    restitution_theory: restitution_theory(&c.law.normal, m, vn),
                    contact_time_theory: contact_time_theory(&c.law.normal, m, r, vn),
                    operator_theory: friction_of(c).map(|mu| {
                        operator_recoil(outcome.tan_incidence(), e, mu, s.operator_beta0)
                    }),
                    outcome,
                });
            }
        }
        rows
    }

    /// The prescribed-overlap loops of a `loop` experiment, one per series.
    pub fn loops(&self) -> Vec<(String, Vec<(f64, f64)>)> {
        let s = &self.study;
        let path = piecewise_linear(s.overlaps.as_deref().unwrap_or(&[]), s.loop_steps);
        s.series
            .iter()
            .zip(&self.colliders)
            .map(|(spec, c)| {
                let (m, r) = c.effective();
                // A long step: the overlap rate is negligible (quasi-static).
                let curve = drive_normal(&c.law.normal, &path, 1e6, r, m);
                (
                    spec.label.clone(),
                    curve.iter().map(|p| (p.displacement, p.force)).collect(),
                )
            })
            .collect()
    }

    /// Runs the study and writes its CSV table and PNG figure into `out`; returns the
    /// paths written.
    pub fn run(&self, out: &Path) -> Result<Vec<PathBuf>> {
        std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
        let s = &self.study;
        let name = match s.experiment {
            Experiment::ContactTime => "contact_time",
            Experiment::Restitution => "restitution",
            Experiment::Recoil => "recoil",
            Experiment::Loop => "loop",
        };
        let mut written = Vec::new();
        let (table, figure) = if s.experiment == Experiment::Loop {
            let loops = self.loops();
            let table = out.join("loop.csv");
            write_atomic(&table, loop_csv(&loops).as_bytes())?;
            let mut f = Figure::new("", "overlap α", "normal force N");
            for (label, points) in loops {
                f.series.push(Series::new(label, points, SeriesStyle::Line));
            }
            (table, f)
        } else {
            let rows = self.collisions();
            let table = out.join("collisions.csv");
            write_atomic(&table, collisions_csv(&rows).as_bytes())?;
            if s.traces {
                let path = out.join("traces.csv");
                write_atomic(&path, traces_csv(&rows).as_bytes())?;
                written.push(path);
            }
            (
                table,
                figure_of(s.experiment, &rows, s.reference_power, s.operator_beta0),
            )
        };
        let mut figure = figure;
        figure.title = s.title.clone().unwrap_or_else(|| name.replace('_', " "));
        let png = out.join(format!("{name}.png"));
        figure.save(&png, 900, 650)?;
        let svg = crate::io::plot::svg_beside(&png);
        written.splice(0..0, [table, png, svg]);
        Ok(written)
    }
}
