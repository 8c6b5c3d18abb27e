//! Measurements sampled over a run, and their steady-state averages for summary.json.
//!
//! Both engines produce the same [`Sample`]: the soft engine one per thermo row (an
//! instantaneous state), the event engine one per `sample_interval` (kinetic part at the
//! instant, collisional part accumulated over the interval). The summary
//!
//! 1. finds the steady part of the series ([`super::steady::detect`], MSER-5 on the total
//!    stress components and the temperature) — the start-up transient is cut where it is
//!    detected to end, not at a fixed fraction of the run;
//! 2. averages what is kept, with Flyvbjerg–Petersen block-average standard errors
//!    ([`super::block_average`]);
//! 3. when sheared, scales the total tensor by ρ_s σ² γ̇² (§25.6, docs/conventions.md §3).
//!
//! Layout (one for both engines): `steady_state`, `pressure_tensor` {kinetic, contact,
//! total, and their `*_std_error`, 3×3 rows}, `temperature` {translational, rotational},
//! `coordination_number` (soft) or `collision_frequency` (hard), `stress_star` {xx, yy, zz,
//! xy = −P_xy*}; every scalar as `{ "value": …, "error": … }` (error `null` when it cannot
//! be estimated).

use super::steady::{detect, SteadyState};
use super::stress::{entry, shear_stress_scale};
use super::{Estimate, PressureTensor, Temperature};
use crate::soft::SoftEngine;
use crate::{Engine, Particles};
use glam::DMat3;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

/// What is measured at one instant, or over one sampling interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Simulated time at the end of the sample.
    pub time: f64,
    /// Length of time the sample's contact part is averaged over (0: instantaneous).
    pub span: f64,
    /// Pressure tensor, eq. 25.6.
    pub pressure: PressureTensor,
    /// Granular temperatures.
    pub temperature: Temperature,
    /// Mean number of sphere–sphere contacts per sphere (soft engine).
    pub coordination: Option<f64>,
    /// Collisions per sphere per unit time over the span (event engine).
    pub collision_frequency: Option<f64>,
}

impl Sample {
    /// Measures a soft-sphere state.
    pub fn soft(engine: &SoftEngine) -> Self {
        let n = engine.particles().len().max(1) as f64;
        Sample {
            time: engine.time(),
            span: 0.0,
            pressure: PressureTensor::soft(engine),
            temperature: Temperature::measure(engine.particles(), engine.domain()),
            coordination: Some(2.0 * engine.touching_pair_count() as f64 / n),
            collision_frequency: None,
        }
    }

    /// Columns appended to the thermo row: entries of the total tensor and T.
    pub fn thermo_columns(&self) -> [(&'static str, f64); 5] {
        let p = self.pressure.total();
        [
            ("p_xx", entry(&p, 0, 0)),
            ("p_yy", entry(&p, 1, 1)),
            ("p_zz", entry(&p, 2, 2)),
            ("p_xy", entry(&p, 0, 1)),
            ("temperature", self.temperature.translational),
        ]
    }
}

/// Samples summed over an interval, for a thermo row that is the mean of the soft-engine
/// states between rows rather than one instant (`[output] sample_every`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SampleSum {
    /// Samples added since the last [`SampleSum::take`].
    pub count: u64,
    /// Time of the last take (the interval's start).
    pub start: f64,
    kinetic: [f64; 9],
    contact: [f64; 9],
    translational: f64,
    rotational: f64,
    coordination: f64,
}

impl SampleSum {
    /// Adds one instantaneous sample.
    pub fn add(&mut self, s: &Sample) {
        let add = |sum: &mut [f64; 9], m: &DMat3| {
            for (x, v) in sum.iter_mut().zip(m.to_cols_array()) {
                *x += v;
            }
        };
        add(&mut self.kinetic, &s.pressure.kinetic);
        add(&mut self.contact, &s.pressure.contact);
        self.translational += s.temperature.translational;
        self.rotational += s.temperature.rotational;
        self.coordination += s.coordination.unwrap_or(f64::NAN);
        self.count += 1;
    }

    /// The mean of the samples added since the last take, spanning from then to `time`
    /// (`None` when none were added), and a fresh interval from `time`.
    pub fn take(&mut self, time: f64) -> Option<Sample> {
        let taken = std::mem::replace(
            self,
            SampleSum {
                start: time,
                ..SampleSum::default()
            },
        );
        (taken.count > 0).then(|| {
            let k = 1.0 / taken.count as f64;
            let mean = |sum: &[f64; 9]| DMat3::from_cols_array(sum) * k;
            Sample {
                time,
                span: time - taken.start,
                pressure: PressureTensor {
                    kinetic: mean(&taken.kinetic),
                    contact: mean(&taken.contact),
                },
                temperature: Temperature {
                    translational: taken.translational * k,
                    rotational: taken.rotational * k,
                },
                coordination: Some(taken.coordination * k),
                collision_frequency: None,
            }
        })
    }
}

/// The samples of a run, in time order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MeasurementSeries {
    /// One sample per thermo row (soft) or sampling interval (hard).
    pub samples: Vec<Sample>,
}

/// Mean and standard error of `f` over `window`, as `{ "value", "error" }`.
fn estimate(window: &[Sample], f: impl Fn(&Sample) -> f64) -> Value {
    let e = Estimate::of(&window.iter().map(f).collect::<Vec<_>>());
    // A NaN error (too few samples) is written as null.
    json!({ "value": e.mean, "error": e.stderr })
}

/// Rows of a 3×3 matrix, for JSON.
fn rows(m: impl Fn(usize, usize) -> Value) -> Value {
    json!((0..3)
        .map(|i| (0..3).map(|j| m(i, j)).collect::<Vec<_>>())
        .collect::<Vec<_>>())
}

/// Mean tensor of `part` over `window` with the standard error of every entry (each
/// entry's block average computed once).
fn tensor(window: &[Sample], part: impl Fn(&Sample) -> DMat3) -> (Value, Value) {
    let cells: Vec<Vec<Value>> = (0..3)
        .map(|i| {
            (0..3)
                .map(|j| estimate(window, |s| entry(&part(s), i, j)))
                .collect()
        })
        .collect();
    (
        rows(|i, j| cells[i][j]["value"].clone()),
        rows(|i, j| cells[i][j]["error"].clone()),
    )
}

impl MeasurementSeries {
    /// Appends a sample.
    pub fn push(&mut self, sample: Sample) {
        self.samples.push(sample);
    }
}

/// The steady part of `samples` (in time order): the stress components and the
/// temperature searched together ([`detect`]); for a sheared flow P_xy is among them.
pub fn steady_state(samples: &[Sample]) -> SteadyState {
    let total = |i, j| -> Vec<f64> {
        samples
            .iter()
            .map(|s| entry(&s.pressure.total(), i, j))
            .collect()
    };
    let temperature = samples.iter().map(|s| s.temperature.translational);
    detect(&[
        ("P_xx", total(0, 0)),
        ("P_yy", total(1, 1)),
        ("P_zz", total(2, 2)),
        ("P_xy", total(0, 1)),
        ("T", temperature.collect()),
    ])
}

/// Summary entries (see the module documentation) over the steady part of `samples`, ρ_s
/// being the spheres' mass over their volume and σ their mean diameter. Empty without
/// samples.
pub fn summary(
    samples: &[Sample],
    particles: &Particles,
    shear_rate: f64,
) -> serde_json::Map<String, Value> {
    let mut out = serde_json::Map::new();
    if samples.is_empty() {
        return out;
    }
    let steady = steady_state(samples);
    let window = &samples[steady.start..];
    let first = window[0];
    out.insert(
        "steady_state".into(),
        json!({
            "detected": steady.detected,
            "reason": steady.reason,
            "method": "MSER-5 on P_xx, P_yy, P_zz, P_xy, T; halves agree within 3 standard errors",
            "from_time": first.time - first.span,
            "samples": window.len(),
        }),
    );
    let (kinetic, kinetic_error) = tensor(window, |s| s.pressure.kinetic);
    let (contact, contact_error) = tensor(window, |s| s.pressure.contact);
    let (total, total_error) = tensor(window, |s| s.pressure.total());
    out.insert(
        "pressure_tensor".into(),
        json!({
            "kinetic": kinetic, "kinetic_std_error": kinetic_error,
            "contact": contact, "contact_std_error": contact_error,
            "total": total, "total_std_error": total_error,
        }),
    );
    out.insert(
        "temperature".into(),
        json!({
            "translational": estimate(window, |s| s.temperature.translational),
            "rotational": estimate(window, |s| s.temperature.rotational),
        }),
    );
    if window.iter().all(|s| s.coordination.is_some()) {
        let z = estimate(window, |s| s.coordination.unwrap_or(f64::NAN));
        out.insert("coordination_number".into(), z);
    }
    if window.iter().all(|s| s.collision_frequency.is_some()) {
        let f = estimate(window, |s| s.collision_frequency.unwrap_or(f64::NAN));
        out.insert("collision_frequency".into(), f);
    }
    if shear_rate != 0.0 && !particles.is_empty() {
        let scale = shear_stress_scale(particles, shear_rate);
        // (name, entry, sign): the shear stress is reported as −P_xy.
        let parts = [
            ("xx", (0, 0), 1.0),
            ("yy", (1, 1), 1.0),
            ("zz", (2, 2), 1.0),
            ("xy", (0, 1), -1.0),
        ];
        let star: serde_json::Map<String, Value> = parts
            .iter()
            .map(|&(k, (i, j), sign)| {
                let e = estimate(window, |s| sign * entry(&s.pressure.total(), i, j) / scale);
                (k.to_string(), e)
            })
            .collect();
        out.insert("stress_star".into(), star.into());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// A sample whose contact P_xy is `pxy` (and whose other entries are fixed).
    fn sample(time: f64, pxy: f64) -> Sample {
        let mut contact = DMat3::from_diagonal(DVec3::new(2.0, 3.0, 4.0));
        contact.col_mut(1)[0] = pxy;
        Sample {
            time,
            span: 0.0,
            pressure: PressureTensor {
                kinetic: DMat3::from_diagonal(DVec3::splat(0.5)),
                contact,
            },
            temperature: Temperature {
                translational: 0.25,
                rotational: 0.125,
            },
            coordination: Some(4.0),
            collision_frequency: None,
        }
    }

    #[test]
    fn a_sample_sum_takes_the_mean_over_its_interval_and_starts_afresh() {
        let mut sum = SampleSum::default();
        assert!(sum.take(1.0).is_none());
        sum.add(&sample(1.5, -1.0));
        sum.add(&sample(2.0, -3.0));
        let mean = sum.take(2.0).unwrap();
        assert_eq!((mean.time, mean.span), (2.0, 1.0));
        assert_eq!(entry(&mean.pressure.contact, 0, 1), -2.0);
        assert_eq!(entry(&mean.pressure.contact, 1, 1), 3.0);
        assert_eq!(entry(&mean.pressure.kinetic, 2, 2), 0.5);
        assert_eq!(mean.temperature.rotational, 0.125);
        assert_eq!(mean.coordination, Some(4.0));
        assert_eq!((sum.count, sum.start), (0, 2.0));
    }

    #[test]
    fn the_transient_is_cut_and_the_rest_scaled_by_density_diameter_and_rate() {
        // 40 samples of a start-up transient carrying P_xy = −100, then 160 steady ones
        // alternating about −1: MSER-5 cuts exactly the transient.
        let series = MeasurementSeries {
            samples: (0..200)
                .map(|k| {
                    let pxy = if k < 40 {
                        -100.0
                    } else {
                        -1.0 + 0.1 * (k % 2) as f64
                    };
                    sample(k as f64, pxy)
                })
                .collect(),
        };
        let steady = steady_state(&series.samples);
        assert_eq!(steady.start, 40);
        assert!(steady.detected, "{:?}", steady.reason);
        // Two spheres of diameters 1 and 3, density 2: σ = 2, ρ_s = 2.
        let mut p = Particles::default();
        p.push(DVec3::ZERO, DVec3::ZERO, 0.5, 2.0, 0);
        p.push(DVec3::ONE, DVec3::ZERO, 1.5, 2.0, 0);
        let s = summary(&series.samples, &p, 0.5);
        let scale = 2.0 * 4.0 * 0.25;
        let star = &s["stress_star"];
        let value = |k: &str| star[k]["value"].as_f64().unwrap();
        assert!((value("xx") - 2.5 / scale).abs() < 1e-12);
        assert!((value("zz") - 4.5 / scale).abs() < 1e-12);
        assert!((value("xy") - 0.95 / scale).abs() < 1e-12);
        assert_eq!(star["xx"]["error"].as_f64(), Some(0.0));
        assert!(star["xy"]["error"].as_f64().unwrap() > 0.0);
        assert_eq!(s["pressure_tensor"]["total"][1][1].as_f64(), Some(3.5));
        assert_eq!(s["steady_state"]["from_time"].as_f64(), Some(40.0));
        assert_eq!(
            s["temperature"]["rotational"]["value"].as_f64(),
            Some(0.125)
        );
        assert_eq!(s["coordination_number"]["value"].as_f64(), Some(4.0));
        assert!(!s.contains_key("collision_frequency"));
        // Unsheared: no stress_star.
        assert!(!summary(&series.samples, &p, 0.0).contains_key("stress_star"));
    }
}
