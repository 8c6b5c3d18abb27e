//! Measurement: pressure tensor (eq. 25.6), granular temperature, block averages,
//! steady-state detection.
//!
//! Everything here is measured against the streaming profile of docs/conventions.md §2,
//! u_x = γ̇ (y − y_c) about the box centre (see [`crate::Domain::streaming_velocity`]):
//! a profile with another origin would add a constant to c_x and inflate P_xx and T.

pub mod average;
pub mod series;
pub mod steady;
pub mod stress;
pub mod structure;
pub mod temperature;

pub use average::{block_average, BlockAverage, Estimate};
pub use series::{Averages, MeasurementSeries, Sample, SampleSum};
pub use steady::SteadyState;
pub use stress::PressureTensor;
pub use temperature::Temperature;

use crate::Domain;
use glam::DVec3;

/// Peculiar velocity c = v − u(x) of a sphere at `x` moving with `v` (docs/conventions.md §2).
#[inline]
pub fn peculiar_velocity(domain: &Domain, x: DVec3, v: DVec3) -> DVec3 {
    v - domain.streaming_velocity(x)
}
