//! The figure of an impact experiment: the simulated points of every series, its closed
//! form where there is one, and an optional v^power reference line.

use super::run::Row;
use super::schema::Experiment;
use crate::io::plot::{Figure, Series, SeriesStyle};

/// Groups rows by label, keeping the file order.
fn by_label(rows: &[Row]) -> Vec<(&str, Vec<&Row>)> {
    let mut groups: Vec<(&str, Vec<&Row>)> = Vec::new();
    for r in rows {
        match groups.iter_mut().find(|(l, _)| *l == r.label) {
            Some((_, g)) => g.push(r),
            None => groups.push((&r.label, vec![r])),
        }
    }
    groups
}

pub(super) fn figure_of(
    experiment: Experiment,
    rows: &[Row],
    reference_power: Option<f64>,
    operator_beta0: Option<f64>,
) -> Figure {
    let groups = by_label(rows);
    let (x_label, y_label) = match experiment {
        Experiment::ContactTime => ("impact speed v [L T⁻¹]", "contact time τ [T]"),
        Experiment::Restitution => ("impact speed v [L T⁻¹]", "coefficient of restitution e [1]"),
        Experiment::Recoil | Experiment::Loop => {
            ("tan incidence vₛ/vₙ [1]", "tan recoil −vₛ′/vₙ′ [1]")
        }
    };
    let mut f = Figure::new("", x_label, y_label);
    // Speeds span decades; the contact time is a power of the speed (Hertz: τ ∝ v^−1/5,
    // eq. 25.10), a straight line on log–log axes.
    f.x_log = experiment != Experiment::Recoil;
    f.y_log = experiment == Experiment::ContactTime;
    for (label, g) in &groups {
        let xy = |x: fn(&Row) -> f64, y: fn(&Row) -> f64| {
            g.iter().map(|r| (x(r), y(r))).collect::<Vec<_>>()
        };
        let theory = |x: fn(&Row) -> f64, y: fn(&Row) -> Option<f64>| {
            g.iter()
                .filter_map(|r| y(r).map(|t| (x(r), t)))
                .collect::<Vec<_>>()
        };
        let speed = |r: &Row| r.outcome.normal_speed;
        let (sim, th, th_label) = match experiment {
            Experiment::ContactTime => (
                xy(speed, |r| r.outcome.contact_time),
                theory(speed, |r| r.contact_time_theory),
                "Hertz v^−1/5 (25.10)",
            ),
            Experiment::Restitution => (
                xy(speed, |r| r.outcome.restitution()),
                theory(speed, |r| r.restitution_theory),
                "closed form",
            ),
            _ => (
                xy(|r| r.outcome.tan_incidence(), |r| r.outcome.tan_recoil()),
                theory(|r| r.outcome.tan_incidence(), |r| r.operator_theory),
                if operator_beta0.is_some() {
                    "hard-sphere operator (25.28, 25.29)"
                } else {
                    "sliding 25.29"
                },
            ),
        };
        f.series
            .push(Series::new(*label, sim, SeriesStyle::Markers));
        // Series sharing a closed form (the sliding line of friction models with the same μ
        // and e) draw it once.
        let drawn = f.series.iter().any(|s| {
            s.style == SeriesStyle::Line
                && s.points.len() == th.len()
                && s.points
                    .iter()
                    .zip(&th)
                    .all(|(a, b)| (a.1 - b.1).abs() <= 1e-2 * (1.0 + b.1.abs()))
        });
        if !th.is_empty() && !drawn {
            f.series.push(Series::new(
                format!("{label}: {th_label}"),
                th,
                SeriesStyle::Line,
            ));
        }
    }
    if let Some(power) = reference_power {
        // A v^power reference (−1/4: fully plastic theory, Johnson 1985) through the fastest
        // impact of the first series, over two decades of speed.
        if let Some(last) = groups.first().and_then(|(_, g)| g.last()) {
            let (v1, y1) = match experiment {
                Experiment::ContactTime => (last.outcome.normal_speed, last.outcome.contact_time),
                _ => (last.outcome.normal_speed, last.outcome.restitution()),
            };
            let v0 = groups[0].1[0].outcome.normal_speed.max(v1 * 1e-2);
            let line = [v0, v1]
                .iter()
                .map(|&v| (v, y1 * (v / v1).powf(power)))
                .collect();
            f.series.push(Series::new(
                format!("v^{power} reference"),
                line,
                SeriesStyle::Line,
            ));
        }
    }
    f
}
