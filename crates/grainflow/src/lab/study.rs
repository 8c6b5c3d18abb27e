//! A laboratory study: a small TOML file naming an experiment, the spheres, a sweep and one
//! or more contact laws, run into CSV tables and a PNG figure.
//!
//! ```toml
//! experiment = "restitution"   # contact_time | restitution | recoil | loop
//! title = "Fig. 25-3"          # optional figure title
//! partner = "sphere"           # or "wall" (default sphere)
//! radius = 0.005               # sphere radius
//! steps_per_contact = 1000     # time steps per estimated contact time (default 1000)
//! speeds = { from = 0.01, to = 10.0, count = 25 }   # impact speeds, log-spaced
//! # recoil: speed = 1.0 and tan_incidence = { from = 0, to = 6, count = 25 } (linear)
//! # loop:   overlaps = [0, 2e-5, 1e-5, 3e-5, 0] (turning points) and loop_steps = 200
//! traces = false               # also write traces.csv: every step of every impact
//! reference_power = -0.25      # optional reference line ∝ v^power (Fig. 25-3)
//! operator_beta0 = 0.35        # recoil: draw the hard-sphere operator with this β0
//!
//! [material]                   # as in a scenario; moduli for Hertz and Mindlin
//! name = "steel"
//! density = 7800
//! youngs_modulus = 2.0e11
//! poisson_ratio = 0.3
//!
//! [[series]]                   # one curve per contact law, drawn on the same axes
//! label = "K2 = K0 + S Fmax"
//! normal = { model = "walton_braun", loading = 1e7, unloading_base = 1.2e7, unloading_slope = 0.5 }
//! tangential = { model = "none" }
//! ```
//!
//! Outputs in the output folder: `collisions.csv` (one row per collision: the incident and
//! rebound velocities of the contact point, e, β, the tangents of incidence and recoil,
//! contact time, peak overlap, and the closed form where one exists), or `loop.csv` (one
//! row per prescribed overlap), and `<experiment>.png`.

use super::collide::{Collider, Outcome, Partner};
use super::drive::{drive_normal, piecewise_linear};
use crate::contact::normal::power_law::clamped_linear_restitution;
use crate::contact::normal::NormalModel;
use crate::contact::spec::{NormalSpec, TangentialSpec};
use crate::contact::{ContactLaw, NormalLaw};
use crate::error::{check_range, Error, InvalidParameter, Range, Result};
use crate::io::plot::{Figure, Series, SeriesStyle};
use crate::io::write_atomic;
use crate::material::Material;
use crate::particles::SPHERE_INERTIA_FACTOR;
use serde::Deserialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Which figure a study reproduces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Experiment {
    /// Fig. 25-2: contact time vs impact speed, with the Hertz v^{−1/5} line.
    ContactTime,
    /// Fig. 25-3: restitution vs impact speed (with `reference_power = -0.25`, the v^{−1/4}
    /// reference line).
    Restitution,
    /// Fig. 25-8: tangent of recoil vs tangent of incidence, with the sliding line 25.29.
    Recoil,
    /// Fig. 25-5/25-6: quasi-static force–displacement loop through prescribed overlaps.
    Loop,
}

/// A range of values: `count` values from `from` to `to` inclusive.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (≥ 1).
    pub count: usize,
}

impl Sweep {
    fn fraction(&self, i: usize) -> f64 {
        if self.count > 1 {
            i as f64 / (self.count - 1) as f64
        } else {
            0.0
        }
    }

    /// Evenly spaced values.
    pub fn linear(&self) -> Vec<f64> {
        (0..self.count)
            .map(|i| self.from + (self.to - self.from) * self.fraction(i))
            .collect()
    }

    /// Logarithmically spaced values (from, to > 0).
    pub fn logarithmic(&self) -> Vec<f64> {
        (0..self.count)
            .map(|i| self.from * (self.to / self.from).powf(self.fraction(i)))
            .collect()
    }
}

/// One contact law of a study.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeriesSpec {
    /// Legend text.
    pub label: String,
    /// Normal model.
    pub normal: NormalSpec,
    /// Tangential model (default none).
    #[serde(default)]
    pub tangential: TangentialSpec,
}

/// A study file.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Study {
    /// The experiment.
    pub experiment: Experiment,
    /// Figure title (default: the experiment's).
    #[serde(default)]
    pub title: Option<String>,
    /// Sphere–sphere or sphere–wall.
    #[serde(default = "default_partner")]
    pub partner: Partner,
    /// Sphere radius.
    pub radius: f64,
    /// Material of spheres and wall.
    pub material: Material,
    /// Time steps per estimated contact time.
    #[serde(default = "default_steps")]
    pub steps_per_contact: f64,
    /// Impact speeds (contact_time, restitution), log-spaced.
    #[serde(default)]
    pub speeds: Option<Sweep>,
    /// Normal impact speed (recoil).
    #[serde(default)]
    pub speed: Option<f64>,
    /// Tangents of incidence v_s/v_n (recoil), evenly spaced.
    #[serde(default)]
    pub tan_incidence: Option<Sweep>,
    /// Turning points of the prescribed overlap (loop).
    #[serde(default)]
    pub overlaps: Option<Vec<f64>>,
    /// Steps per leg of the loop.
    #[serde(default = "default_loop_steps")]
    pub loop_steps: usize,
    /// Write `traces.csv`, the force–displacement history of every impact.
    #[serde(default)]
    pub traces: bool,
    /// Draw a reference line ∝ v^power through the fastest impact of the first series
    /// (contact_time, restitution), e.g. −0.25 for Fig. 25-3.
    #[serde(default)]
    pub reference_power: Option<f64>,
    /// β0 of the hard-sphere operator drawn next to a recoil study (25.28/25.29); without
    /// it, only the sliding line.
    #[serde(default)]
    pub operator_beta0: Option<f64>,
    /// The contact laws, one curve each.
    pub series: Vec<SeriesSpec>,
}

fn default_partner() -> Partner {
    Partner::Sphere
}
fn default_steps() -> f64 {
    1000.0
}
fn default_loop_steps() -> usize {
    200
}

/// A study checked and turned into models, ready to run.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// The study as written.
    pub study: Study,
    /// One collider per series, in order.
    pub colliders: Vec<Collider>,
}

fn missing(key: &str, experiment: Experiment) -> InvalidParameter {
    InvalidParameter::new(
        key,
        "missing",
        format!("required by experiment {experiment:?}"),
    )
}

fn check_sweep(
    key: &str,
    s: Option<Sweep>,
    e: Experiment,
    log: bool,
) -> std::result::Result<Vec<f64>, InvalidParameter> {
    let s = s.ok_or_else(|| missing(key, e))?;
    if s.count == 0 {
        return Err(InvalidParameter::new(
            format!("{key}.count"),
            0,
            "must be ≥ 1",
        ));
    }
    if log {
        check_range(&format!("{key}.from"), s.from, Range::Positive)?;
        check_range(&format!("{key}.to"), s.to, Range::Positive)?;
        Ok(s.logarithmic())
    } else {
        check_range(&format!("{key}.from"), s.from, Range::NonNegative)?;
        check_range(&format!("{key}.to"), s.to, Range::NonNegative)?;
        Ok(s.linear())
    }
}

impl Study {
    /// Parses a study from TOML text; `path` names the file in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Study> {
        toml::from_str(text).map_err(|e| Error::Parse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    }

    /// Reads and parses a study file.
    pub fn read(path: &Path) -> Result<Study> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Study::parse(&text, path)
    }

    /// Validates every parameter (key, value and allowed range on failure) and builds the
    /// contact laws.
    pub fn prepare(self) -> std::result::Result<Prepared, InvalidParameter> {
        check_range("radius", self.radius, Range::Positive)?;
        check_range("material.density", self.material.density, Range::Positive)?;
        check_range(
            "steps_per_contact",
            self.steps_per_contact,
            Range::Closed(10.0, 1e7),
        )?;
        if self.series.is_empty() {
            return Err(InvalidParameter::new(
                "series",
                "[]",
                "give at least one [[series]]",
            ));
        }
        match self.experiment {
            Experiment::ContactTime | Experiment::Restitution => {
                check_sweep("speeds", self.speeds, self.experiment, true)?;
            }
            Experiment::Recoil => {
                if let Some(b0) = self.operator_beta0 {
                    check_range("operator_beta0", b0, Range::Closed(0.0, 1.0))?;
                }
                check_range(
                    "speed",
                    self.speed
                        .ok_or_else(|| missing("speed", self.experiment))?,
                    Range::Positive,
                )?;
                check_sweep("tan_incidence", self.tan_incidence, self.experiment, false)?;
            }
            Experiment::Loop => {
                let o = self
                    .overlaps
                    .as_ref()
                    .ok_or_else(|| missing("overlaps", self.experiment))?;
                for (i, &a) in o.iter().enumerate() {
                    check_range(&format!("overlaps[{i}]"), a, Range::NonNegative)?;
                }
                if o.len() < 2 {
                    return Err(InvalidParameter::new(
                        "overlaps",
                        o.len(),
                        "give at least two turning points",
                    ));
                }
                if self.loop_steps == 0 {
                    return Err(InvalidParameter::new("loop_steps", 0, "must be ≥ 1"));
                }
            }
        }
        let colliders = self
            .series
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let at = |e: InvalidParameter, part: &str| {
                    e.within(part).within(&format!("series[{i}]"))
                };
                let law = ContactLaw {
                    normal: s
                        .normal
                        .build(&self.material, &self.material)
                        .map_err(|e| at(e, "normal"))?,
                    tangential: s
                        .tangential
                        .build(&self.material, &self.material)
                        .map_err(|e| at(e, "tangential"))?,
                };
                Ok(Collider {
                    law,
                    radius: self.radius,
                    density: self.material.density,
                    partner: self.partner,
                    steps_per_contact: self.steps_per_contact,
                })
            })
            .collect::<std::result::Result<_, InvalidParameter>>()?;
        Ok(Prepared {
            study: self,
            colliders,
        })
    }
}

/// Closed-form restitution of a head-on impact, where the model has one.
fn restitution_theory(model: &NormalModel, mass: f64, speed: f64) -> Option<f64> {
    match model {
        NormalModel::WaltonBraun(m) => Some(m.restitution(mass, speed)),
        NormalModel::Hertz(h) if h.damping_factor == 0.0 => Some(1.0),
        NormalModel::Linear(l) => {
            let zeta = l.dashpot(mass) / (2.0 * (l.stiffness * mass).sqrt());
            (zeta < 1.0).then(|| (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp())
        }
        NormalModel::PowerLaw(p) if p.exponent == 1.0 && p.damping_exponent == 0.0 => {
            let zeta = p.damping / (2.0 * (p.stiffness * mass).sqrt());
            (zeta < std::f64::consts::FRAC_1_SQRT_2).then(|| clamped_linear_restitution(zeta))
        }
        _ => None,
    }
}

/// Closed-form contact time, where the model has one (Hertz elastic, 25.10; Walton–Braun).
fn contact_time_theory(model: &NormalModel, mass: f64, radius: f64, speed: f64) -> Option<f64> {
    match model {
        NormalModel::WaltonBraun(_) => Some(model.contact_time(mass, radius, speed)),
        NormalModel::Hertz(h) if h.damping_factor == 0.0 => {
            Some(model.contact_time(mass, radius, speed))
        }
        _ => None,
    }
}

/// Recoil tangent of the chapter's hard-sphere operator (§25.5.1), tan ψ₂ = −β tan ψ₁ / e,
/// with β = min(β0, β*) and the sliding value β* = −1 + μ (1 + e)(1 + 1/K) / tan ψ₁ (25.23):
/// the rolling line tan ψ₂ = −(β0/e) tan ψ₁ (25.28) and the sliding line
/// tan ψ₂ = tan ψ₁/e − μ (1 + 1/e)(1 + 1/K) (25.29). Without β0, the sliding line alone.
pub fn operator_recoil(tan_incidence: f64, e: f64, friction: f64, beta0: Option<f64>) -> f64 {
    let k = SPHERE_INERTIA_FACTOR;
    let sliding = tan_incidence / e - friction * (1.0 + 1.0 / e) * (1.0 + 1.0 / k);
    match beta0 {
        Some(b0) => sliding.max(-b0 * tan_incidence / e),
        None => sliding,
    }
}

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

fn friction_of(c: &Collider) -> Option<f64> {
    use crate::contact::TangentialModel as T;
    match c.law.tangential {
        T::None => None,
        T::CoulombSpring(m) => Some(m.friction),
        T::Mindlin(m) => Some(m.friction),
        T::Walton(m) => Some(m.friction),
        #[cfg(test)]
        T::TestCouple(_) => None,
    }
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
        figure.save_png(&png, 900, 650)?;
        written.splice(0..0, [table, png]);
        Ok(written)
    }
}

fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| format!("{v:.8e}"))
}

fn collisions_csv(rows: &[Row]) -> String {
    let mut s = String::from(
        "label,normal_speed,slip_speed,rebound_normal,rebound_slip,restitution,beta,tan_incidence,\
         tan_recoil,contact_time,max_overlap,dt,separated,restitution_theory,contact_time_theory,\
         operator_recoil_theory\n",
    );
    for r in rows {
        let o = &r.outcome;
        let _ = writeln!(
            s,
            "\"{}\",{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{},{},{},{}",
            r.label,
            o.normal_speed,
            o.slip_speed,
            o.rebound_normal,
            o.rebound_slip,
            o.restitution(),
            o.beta(),
            o.tan_incidence(),
            o.tan_recoil(),
            o.contact_time,
            o.max_overlap,
            o.dt,
            o.separated,
            opt(r.restitution_theory),
            opt(r.contact_time_theory),
            opt(r.operator_theory),
        );
    }
    s
}

fn traces_csv(rows: &[Row]) -> String {
    let mut s =
        String::from("label,normal_speed,slip_speed,time,overlap,normal_force,tangential_force\n");
    for r in rows {
        let o = &r.outcome;
        for p in &o.trace {
            let _ = writeln!(
                s,
                "\"{}\",{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e}",
                r.label,
                o.normal_speed,
                o.slip_speed,
                p.time,
                p.overlap,
                p.normal_force,
                p.tangential_force
            );
        }
    }
    s
}

fn loop_csv(loops: &[(String, Vec<(f64, f64)>)]) -> String {
    let mut s = String::from("label,overlap,normal_force\n");
    for (label, points) in loops {
        for (a, n) in points {
            let _ = writeln!(s, "\"{label}\",{a:.8e},{n:.8e}");
        }
    }
    s
}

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

fn figure_of(
    experiment: Experiment,
    rows: &[Row],
    reference_power: Option<f64>,
    operator_beta0: Option<f64>,
) -> Figure {
    let groups = by_label(rows);
    let (x_label, y_label) = match experiment {
        Experiment::ContactTime => ("impact speed v", "contact time τ"),
        Experiment::Restitution => ("impact speed v", "coefficient of restitution e"),
        _ => ("tan incidence v_s/v_n", "tan recoil −v_s'/v_n'"),
    };
    let mut f = Figure::new("", x_label, y_label);
    // Contact times span less than a decade, where a log axis would carry no labels.
    f.x_log = experiment != Experiment::Recoil;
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
