//! What every engine offers to measurement and output, so they never know which ran.

use crate::{Domain, Particles};

/// A simulation engine advancing a set of spheres in a domain.
pub trait Engine {
    /// Short name written into outputs ("soft" or "hard").
    fn name(&self) -> &'static str;
    /// Current simulated time.
    fn time(&self) -> f64;
    /// Read-only view of the spheres.
    fn particles(&self) -> &Particles;
    /// Read-only view of the domain (box, walls, shear offset).
    fn domain(&self) -> &Domain;
    /// Advances the state to simulated time `t` (the soft engine to the nearest whole step).
    fn advance_to(&mut self, t: f64);
    /// The time [`Engine::advance_to`]`(t)` would stop at: `t`, or the soft engine's nearest
    /// whole step.
    fn time_reached_by(&self, t: f64) -> f64 {
        t
    }
    /// One row of time-series observables, as (column name, value) pairs. The set and order
    /// of columns never changes during a run.
    fn thermo(&self) -> Vec<(&'static str, f64)>;
}
