//! When something periodic is due: a thermo row, a snapshot, a checkpoint.
//!
//! A trigger fires every `every` of simulated time. The engines' clocks differ (the soft
//! engine stops only at whole steps), so "due" is decided on the time an engine actually
//! reaches ([`Engine::time_reached_by`]): a multiple of `every` whose nearest step has
//! already passed is skipped rather than aimed at forever.

use crate::Engine;
use serde::{Deserialize, Serialize};

/// Fires every `every` of simulated time, or never.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trigger {
    every: Option<f64>,
}

impl Trigger {
    /// A trigger every `every` (`None`: never).
    pub fn every(every: Option<f64>) -> Self {
        Trigger { every }
    }

    /// The simulated time between firings (`None`: never).
    pub fn period(&self) -> Option<f64> {
        self.every
    }

    /// Whether it ever fires.
    pub fn is_on(&self) -> bool {
        self.every.is_some()
    }

    /// The first time after `t` at which it fires that advancing `engine` actually
    /// reaches (∞ when off).
    pub fn next_after(&self, engine: &dyn Engine, t: f64) -> f64 {
        self.every.map_or(f64::INFINITY, |e| {
            let mut k = (t / e + 1e-9).floor() + 1.0;
            while engine.time_reached_by(k * e) <= t {
                k += 1.0;
            }
            k * e
        })
    }

    /// Whether it fired between `from` (the time advancing started) and the engine's
    /// time now.
    pub fn fired_since(&self, engine: &dyn Engine, from: f64) -> bool {
        self.is_on() && {
            let due = self.next_after(engine, from);
            engine.time_reached_by(due) <= engine.time() * (1.0 + 1e-12)
        }
    }
}
