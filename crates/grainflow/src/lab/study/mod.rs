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
//!
//! The module, one concern per file:
//!
//! * `schema`: the study file as written ([`Study`], [`Experiment`], [`SeriesSpec`]);
//! * `prepare`: validation of every parameter and the contact laws built from it
//!   ([`Study::prepare`], [`Prepared`]);
//! * `closed_form`: the chapter's predictions drawn next to the simulated collisions
//!   (restitution, contact time 25.10, the hard-sphere operator's recoil 25.28–25.29);
//! * `run`: the collisions and loops of a prepared study ([`Prepared::run`], [`Row`]);
//! * `table`: `collisions.csv`, `traces.csv` and `loop.csv`;
//! * `figure`: the PNG figure of an impact experiment.

mod closed_form;
mod figure;
mod prepare;
mod run;
mod schema;
mod table;

pub use closed_form::operator_recoil;
pub use prepare::Prepared;
pub use run::Row;
pub use schema::{Experiment, SeriesSpec, Study};
