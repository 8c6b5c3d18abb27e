//! The plots: a result against one varied key, one curve per combination of the other
//! `[[vary]]` tables.

use super::grid::{Factor, Study};
use super::schema::Plot;
use super::values::number;
use crate::io::plot::{Figure, Series, SeriesStyle};

impl Study {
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

    /// The axis title of result `name`: its `label`, or its name.
    fn result_label(&self, name: &str) -> String {
        let r = self.spec.results.iter().find(|r| r.name == name);
        r.and_then(|r| r.label.clone())
            .unwrap_or_else(|| name.to_string())
    }

    /// Result `y` against `plot.x`, one curve per combination of the other `[[vary]]`
    /// tables, `plot.series` first in the legend.
    pub(super) fn figure(&self, plot: &Plot, y: &str, rows: &[Vec<f64>]) -> Figure {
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
            let on_log_axes = (!plot.x_log || p.0 > 0.0) && (!plot.y_log || p.1 > 0.0);
            if !(p.0.is_finite() && p.1.is_finite() && on_log_axes) {
                continue;
            }
            match curves.iter_mut().find(|(l, _)| *l == label) {
                Some((_, points)) => points.push(p),
                None => curves.push((label, vec![p])),
            }
        }
        let x_label = plot.x_label.clone().unwrap_or_else(|| plot.x.clone());
        let y_label = self.result_label(y);
        let mut figure = Figure::new(format!("{y} vs {}", plot.x), x_label, y_label);
        (figure.x_log, figure.y_log) = (plot.x_log, plot.y_log);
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
    /// Row `row` in a legend: its label, or `key = value` for each key.
    pub(super) fn legend(&self, row: usize) -> String {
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

/// `name` with every character other than letters, digits, `.`, `_` and `-` replaced by `_`.
pub(super) fn file_safe(name: &str) -> String {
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
        let base = include_str!("../../../../examples/studies/head-on-linear.toml");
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

    #[test]
    fn a_plot_takes_its_axis_titles_from_the_study_and_may_be_log_log() {
        let labelled = STUDY
            .replace(
                "path = \"kinetic_energy\"",
                "path = \"kinetic_energy\"\nlabel = \"kinetic energy E_k [J]\"",
            )
            .replace(
                "series = \"spring\"",
                "series = \"spring\"\nx_label = \"run time t [s]\"\nx_log = true\ny_log = true",
            );
        let dir = tempfile::tempdir().unwrap();
        let base = include_str!("../../../../examples/studies/head-on-linear.toml");
        std::fs::write(dir.path().join("head-on-linear.toml"), base).unwrap();
        let study = Study::parse(&labelled, &dir.path().join("study.toml")).unwrap();
        // KE = the point's index: point 0 (KE = 0) cannot be drawn on a log axis.
        let rows: Vec<Vec<f64>> = (0..study.points()).map(|p| vec![p as f64]).collect();
        let figure = study.figure(&study.spec.plots[1], "KE", &rows);
        assert_eq!(figure.x_label, "run time t [s]");
        assert_eq!(figure.y_label, "kinetic energy E_k [J]");
        assert!(figure.x_log && figure.y_log);
        let drawn: usize = figure.series.iter().map(|s| s.points.len()).sum();
        assert_eq!(drawn, study.points() - 1);
        assert!(figure
            .series
            .iter()
            .all(|s| s.points.iter().all(|p| p.1 > 0.0)));
        // Without labels the axes are named by the key and the result's name.
        let plain = study.figure(&study.spec.plots[0], "KE", &rows);
        assert_eq!(plain.x_label, "interactions.0.normal.restitution");
        assert_eq!(plain.y_label, "kinetic energy E_k [J]");
        assert!(!plain.x_log && !plain.y_log);
    }
}
