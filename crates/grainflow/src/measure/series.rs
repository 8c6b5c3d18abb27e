//! Measurements sampled at thermo times, and their steady-state averages for summary.json.
//!
//! The run driver takes one [`Sample`] with every thermo row and keeps the series in its
//! checkpoint. The summary averages the second half of the run (samples at t ≥ t_last/2,
//! a fixed rule rather than a detected steady state) with block averages for the standard
//! errors, and, when sheared, scales the total pressure tensor by ρ_s σ² γ̇² (DESIGN.md §2).

use super::stress::entry;
use super::{block_average, PressureTensor, Temperature};
use crate::soft::SoftEngine;
use crate::{Engine, Particles};
use glam::DMat3;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

/// What is measured at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Simulated time.
    pub time: f64,
    /// Pressure tensor, eq. 25.6.
    pub pressure: PressureTensor,
    /// Granular temperatures.
    pub temperature: Temperature,
}

impl Sample {
    /// Measures a soft-sphere state.
    pub fn soft(engine: &SoftEngine) -> Self {
        Sample {
            time: engine.time(),
            pressure: PressureTensor::soft(engine),
            temperature: Temperature::measure(engine.particles(), engine.domain()),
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

/// The samples of a run, in time order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MeasurementSeries {
    /// One sample per thermo row.
    pub samples: Vec<Sample>,
}

/// Rows of a 3×3 matrix, for JSON.
fn rows(m: impl Fn(usize, usize) -> Option<f64>) -> Value {
    json!((0..3)
        .map(|i| (0..3).map(|j| m(i, j)).collect::<Vec<_>>())
        .collect::<Vec<_>>())
}

impl MeasurementSeries {
    /// Appends a sample.
    pub fn push(&mut self, sample: Sample) {
        self.samples.push(sample);
    }

    /// The samples averaged: those at t ≥ t_last / 2.
    pub fn averaged(&self) -> &[Sample] {
        let t_last = self.samples.last().map_or(0.0, |s| s.time);
        let start = self.samples.partition_point(|s| s.time < 0.5 * t_last);
        &self.samples[start..]
    }

    /// Summary entries `pressure_tensor`, `temperature` and, for γ̇ ≠ 0, `stress_star` and
    /// `stress_star_std_error`. Standard errors are `null` where fewer than two samples
    /// are averaged. ρ_s is the spheres' mass over their volume and σ their mean diameter.
    pub fn summary(
        &self,
        particles: &Particles,
        shear_rate: f64,
    ) -> serde_json::Map<String, Value> {
        let window = self.averaged();
        let mut out = serde_json::Map::new();
        if window.is_empty() {
            return out;
        }
        let n = window.len() as f64;
        let mean_of = |f: &dyn Fn(&Sample) -> DMat3| {
            window.iter().fold(DMat3::ZERO, |acc, s| acc + f(s)) * (1.0 / n)
        };
        let kinetic = mean_of(&|s| s.pressure.kinetic);
        let contact = mean_of(&|s| s.pressure.contact);
        let total = kinetic + contact;
        let error = |f: &dyn Fn(&Sample) -> f64| {
            let series: Vec<f64> = window.iter().map(f).collect();
            block_average(&series).map(|b| b.std_error)
        };
        let total_error = |i, j| error(&|s| entry(&s.pressure.total(), i, j));
        out.insert(
            "pressure_tensor".into(),
            json!({
                "kinetic": rows(|i, j| Some(entry(&kinetic, i, j))),
                "contact": rows(|i, j| Some(entry(&contact, i, j))),
                "total": rows(|i, j| Some(entry(&total, i, j))),
                "total_std_error": rows(total_error),
                "samples": window.len(),
                "from_time": window[0].time,
            }),
        );
        let mean_t = |f: &dyn Fn(&Sample) -> f64| window.iter().map(f).sum::<f64>() / n;
        out.insert(
            "temperature".into(),
            json!({
                "translational": mean_t(&|s| s.temperature.translational),
                "translational_std_error": error(&|s| s.temperature.translational),
                "rotational": mean_t(&|s| s.temperature.rotational),
                "rotational_std_error": error(&|s| s.temperature.rotational),
            }),
        );
        if shear_rate != 0.0 && !particles.is_empty() {
            let scale = super::stress::shear_stress_scale(particles, shear_rate);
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
                    (k.to_string(), json!(sign * entry(&total, i, j) / scale))
                })
                .collect();
            let star_error: serde_json::Map<String, Value> = parts
                .iter()
                .map(|&(k, (i, j), _)| (k.to_string(), json!(total_error(i, j).map(|e| e / scale))))
                .collect();
            out.insert("stress_star".into(), star.into());
            out.insert("stress_star_std_error".into(), star_error.into());
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn sample(time: f64, pxy: f64) -> Sample {
        let mut contact = DMat3::from_diagonal(DVec3::new(2.0, 3.0, 4.0));
        contact.col_mut(1)[0] = pxy;
        Sample {
            time,
            pressure: PressureTensor {
                kinetic: DMat3::from_diagonal(DVec3::splat(0.5)),
                contact,
            },
            temperature: Temperature {
                translational: 0.25,
                rotational: 0.125,
            },
        }
    }

    #[test]
    fn second_half_is_averaged_and_scaled_by_density_diameter_and_rate() {
        // Samples before t = 5 carry a P_xy that must not enter the average.
        let series = MeasurementSeries {
            samples: (0..=10)
                .map(|k| sample(k as f64, if k < 5 { -100.0 } else { -1.0 }))
                .collect(),
        };
        assert_eq!(series.averaged().len(), 6);
        // Two spheres of diameters 1 and 3, density 2: σ = 2, ρ_s = 2.
        let mut p = Particles::default();
        p.push(DVec3::ZERO, DVec3::ZERO, 0.5, 2.0, 0);
        p.push(DVec3::ONE, DVec3::ZERO, 1.5, 2.0, 0);
        let s = series.summary(&p, 0.5);
        let scale = 2.0 * 4.0 * 0.25;
        let star = &s["stress_star"];
        assert!((star["xx"].as_f64().unwrap() - 2.5 / scale).abs() < 1e-12);
        assert!((star["zz"].as_f64().unwrap() - 4.5 / scale).abs() < 1e-12);
        assert!((star["xy"].as_f64().unwrap() - 1.0 / scale).abs() < 1e-12);
        assert_eq!(s["stress_star_std_error"]["xy"].as_f64(), Some(0.0));
        assert_eq!(s["pressure_tensor"]["total"][1][1].as_f64(), Some(3.5));
        assert_eq!(s["temperature"]["rotational"].as_f64(), Some(0.125));
        // Unsheared: no stress_star.
        assert!(!series.summary(&p, 0.0).contains_key("stress_star"));
    }
}
