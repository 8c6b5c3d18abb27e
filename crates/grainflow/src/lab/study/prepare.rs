//! Validation of a laboratory study and the contact laws built from it.

use super::schema::{Experiment, Study};
use crate::contact::ContactLaw;
use crate::error::{check_range, check_size, InvalidParameter, Range, MAX_ENTRIES};
use crate::lab::collide::Collider;
use crate::sweep::Steps;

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
    s: Option<Steps>,
    e: Experiment,
    log: bool,
) -> std::result::Result<Vec<f64>, InvalidParameter> {
    let s = s.ok_or_else(|| missing(key, e))?;
    if s.steps == 0 {
        return Err(InvalidParameter::new(
            format!("{key}.count"),
            0,
            "must be ≥ 1",
        ));
    }
    check_size(
        &format!("{key}.count"),
        s.steps as f64,
        MAX_ENTRIES,
        "impacts",
    )?;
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
                check_size("loop_steps", self.loop_steps as f64, MAX_ENTRIES, "steps")?;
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
            .collect::<std::result::Result<Vec<Collider>, InvalidParameter>>()?;
        // The time step of the slowest and fastest impact (it is monotone in the speed):
        // an extreme speed can give a step of 0 or ∞, which no engine can take.
        if let (Some(s), Experiment::ContactTime | Experiment::Restitution) =
            (self.speeds, self.experiment)
        {
            for (i, c) in colliders.iter().enumerate() {
                for (end, speed) in [("from", s.from), ("to", s.to)] {
                    let dt = c.time_step(speed);
                    if !(dt.is_finite() && dt > 0.0) {
                        return Err(InvalidParameter::new(
                            format!("speeds.{end}"),
                            crate::io::number::Exact(speed),
                            format!(
                                "gives series[{i}] a time step of {} (the contact time over \
                                 `steps_per_contact`): it must be finite and > 0",
                                crate::io::number::Exact(dt)
                            ),
                        ));
                    }
                }
            }
        }
        Ok(Prepared {
            study: self,
            colliders,
        })
    }
}
