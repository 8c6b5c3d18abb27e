//! The binary-collision laboratory behind `grainflow collide` (chapter Figs. 25-2 to 25-8).
//!
//! * [`drive`]: contact models driven through prescribed overlap and tangential-displacement
//!   histories (quasi-static loops, Mindlin's loading curve);
//! * [`collide`]: one sphere–sphere or sphere–wall collision run by the soft engine itself,
//!   reporting the contact point's incident and rebound velocities, e, β, contact time and
//!   the force history;
//! * [`study`]: a TOML file sweeping impact speed or incidence over several contact laws,
//!   written out as CSV and PNG.
//!
//! Every model is evaluated through the same [`crate::contact::ContactLaw`] and, for
//! impacts, integrated by the same [`crate::soft::SoftEngine`] as a full simulation.

pub mod collide;
pub mod drive;
pub mod study;

pub use collide::{Collider, Outcome, Partner, TracePoint};
pub use drive::{dissipated_energy, drive_normal, drive_tangential, piecewise_linear, CurvePoint};
pub use study::{Experiment, Prepared, Study};
