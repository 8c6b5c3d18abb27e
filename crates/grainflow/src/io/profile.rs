//! `profile.csv` with `profile.png` (along an axis) or `profile.vtu` (on a grid): the
//! time-averaged coarse-grained profiles of [`crate::measure::profile`] (see
//! docs/outputs.md).
//!
//! One row per cell: `position` (the slab centre along the axis) for a profile along an
//! axis, `x,y,z` (the cell centre) for a grid, then for each quantity its
//! mean and `*_error` (block-averaged standard error, empty when it cannot be estimated):
//! `solid_fraction`, `u_x u_y u_z` (mean velocity), `temperature` (about the local mean),
//! `p_xx … p_zz` (all nine entries of the pressure tensor of eq. 25.6, kinetic + contact,
//! row then column) and `pc_xx … pc_zz` (its contact part).

use std::path::Path;

use crate::error::Result;
use crate::io::atomic::write_atomic_with;
use crate::io::plot::{Figure, Series, SeriesStyle};
use crate::measure::profile::{CellAverage, Grid};
use crate::measure::Estimate;

const AXES: [&str; 3] = ["x", "y", "z"];

/// The header of `profile.csv` for a profile along an axis (`line`) or on a grid.
pub fn header(line: bool) -> Vec<String> {
    let mut cols: Vec<String> = if line {
        vec!["position".into()]
    } else {
        AXES.map(String::from).to_vec()
    };
    let mut pair = |name: String| {
        cols.push(name.clone());
        cols.push(format!("{name}_error"));
    };
    pair("solid_fraction".into());
    for a in AXES {
        pair(format!("u_{a}"));
    }
    pair("temperature".into());
    for prefix in ["p", "pc"] {
        for i in AXES {
            for j in AXES {
                pair(format!("{prefix}_{i}{j}"));
            }
        }
    }
    cols
}

fn number(x: f64) -> String {
    if x.is_finite() {
        format!("{x:e}")
    } else {
        String::new()
    }
}

/// Writes `rows`, the time averages of a series over `grid`
/// ([`crate::measure::profile::ProfileSeries::averages`]), as `profile.csv` at `path`,
/// atomically.
pub fn write_profile_csv(path: &Path, grid: &Grid, rows: &[CellAverage]) -> Result<()> {
    let line = grid.line;
    write_atomic_with(path, |w| {
        writeln!(w, "{}", header(line.is_some()).join(","))?;
        for r in rows {
            let mut cells = match line {
                Some(axis) => vec![number(r.centre[axis])],
                None => r.centre.to_array().map(number).to_vec(),
            };
            let mut add = |e: &Estimate| {
                cells.push(number(e.mean));
                cells.push(number(e.stderr));
            };
            add(&r.solid_fraction);
            r.velocity.iter().for_each(&mut add);
            add(&r.temperature);
            for t in [&r.stress, &r.contact_stress] {
                t.iter().flatten().for_each(&mut add);
            }
            writeln!(w, "{}", cells.join(","))?;
        }
        Ok(())
    })
}

/// Plots `rows` (as for [`write_profile_csv`]) of a profile along an axis: the solid
/// fraction, the temperature and the diagonal stresses against position, each normalised by its largest magnitude so that one
/// figure holds them (the values are in `profile.csv`), as a PNG at `path` and an SVG
/// beside it. A grid has no such figure (nothing is written): its `profile.vtu` is for
/// ParaView.
pub fn write_profile_png(path: &Path, grid: &Grid, rows: &[CellAverage]) -> Result<()> {
    let Some(line) = grid.line else {
        return Ok(());
    };
    let axis = AXES[line];
    let mut figure = Figure::new(
        "time-averaged profiles (each over its largest magnitude)",
        format!("{axis} of the slab centre [L]"),
        "value ÷ max |value| [1]",
    );
    let mut add = |label: String, f: &dyn Fn(usize) -> Estimate| {
        let values: Vec<Estimate> = (0..rows.len()).map(f).collect();
        let scale = values
            .iter()
            .map(|e| e.mean.abs())
            .filter(|x| x.is_finite())
            .fold(0.0, f64::max);
        if scale <= 0.0 {
            return;
        }
        let points = rows
            .iter()
            .zip(&values)
            .map(|(r, e)| (r.centre[line], e.mean / scale))
            .collect();
        let errors = values
            .iter()
            .map(|e| {
                if e.stderr.is_finite() {
                    e.stderr / scale
                } else {
                    0.0
                }
            })
            .collect();
        figure.series.push(
            Series::new(
                format!("{label} (max {scale:.3e})"),
                points,
                SeriesStyle::LineAndMarkers,
            )
            .with_y_err(errors),
        );
    };
    add("solid fraction".into(), &|b| rows[b].solid_fraction);
    add("granular temperature T".into(), &|b| rows[b].temperature);
    for (k, a) in AXES.iter().enumerate() {
        add(format!("P_{a}{a}"), &|b| rows[b].stress[k][k]);
    }
    if figure.series.is_empty() || rows.is_empty() {
        return Ok(());
    }
    figure.save(path, 800, 600)
}
