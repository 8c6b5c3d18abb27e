//! Particle sources and sinks: spheres inserted into a region at a rate (a hopper's
//! fill, a chute's inflow) and removed when their centres enter another (an outlet).
//!
//! Both act at events every `interval` of simulated time, counted from the time they were
//! built: the event k happens at the engine's first whole step at or after
//! t₀ + k·interval, between two advances of the engine (the simulation stops the engine
//! there, as it does for a thermo row), sinks first, then sources.
//!
//! **The floor rule.** A source with a rate ṅ (spheres per unit time) has, after the event
//! at time t, tried exactly ⌊ṅ (t − t₀)⌋ spheres; one with a mass rate ṁ draws the next
//! sphere's diameter and tries it while the mass of the spheres tried so far plus its own
//! stays ≤ ṁ (t − t₀) (the drawn diameter waits for the next event otherwise). Between two
//! events the count stands still, so at any time it lies within ṅ·interval + 1 of ṅ t.
//! With `total`, a source stops once it has inserted that many.
//!
//! **A try.** A sphere of diameter d takes the first of [`TRIES_PER_INSERTION`] centres,
//! drawn uniformly among those that hold the whole sphere inside the region, that
//! overlaps no sphere (frozen ones included, across periodic faces) and no wall or mesh
//! facet where the walls are at that time; when all fail it is skipped and counted as a
//! failure. Sinks remove the free spheres whose centres lie in their region (frozen spheres
//! stay), and count them and their mass.
//!
//! **Determinism.** Every random draw of source K comes from ChaCha8 seeded with
//! `run.seed` on its own stream ([`SOURCE_STREAM`] + K), whose position, with the counts
//! and the waiting diameter, is part of the simulation's state: a checkpointed and resumed
//! run inserts the same spheres at the same places as an uninterrupted one, and the thread
//! count changes nothing (the insertion runs on one thread, in a fixed order).

use crate::boundary::cylinder::axial_frame;
use crate::error::InvalidParameter;
use crate::io::thermo::ThermoTable;
use crate::scenario::{DiameterDistribution, DiameterSpec, OverlapGrid};
use crate::{Domain, Engine, Particles};
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// Random centres tried for one inserted sphere before it is skipped.
pub const TRIES_PER_INSERTION: usize = 100;

/// The ChaCha8 stream of the first source (the particle sets use streams 2i and 2i + 1).
pub const SOURCE_STREAM: u64 = 1 << 32;

/// A region of space: an axis-aligned box or a cylinder.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    /// The points with lo ≤ x ≤ hi.
    Box {
        /// Lower corner.
        lo: DVec3,
        /// Upper corner.
        hi: DVec3,
    },
    /// The points within `radius` of the axis through `point` along the unit vector
    /// `axis`, with axial coordinate (from `point`) between `extent.0` and `extent.1`.
    Cylinder {
        /// A point of the axis.
        point: DVec3,
        /// Unit axis direction.
        axis: DVec3,
        /// Radius.
        radius: f64,
        /// Axial coordinates of the ends.
        extent: (f64, f64),
    },
}

impl Shape {
    /// Whether the point `x` lies in the region (its boundary included).
    pub fn contains(&self, x: DVec3) -> bool {
        self.holds(x, 0.0)
    }

    /// Whether a sphere of radius `r` centred at `x` lies in the region, whole.
    pub fn holds(&self, x: DVec3, r: f64) -> bool {
        match self {
            Shape::Box { lo, hi } => (0..3).all(|a| x[a] - r >= lo[a] && x[a] + r <= hi[a]),
            Shape::Cylinder {
                point,
                axis,
                radius,
                extent,
            } => {
                let (s, _, radial) = axial_frame(*point, *axis, x);
                s - r >= extent.0 && s + r <= extent.1 && radial + r <= *radius
            }
        }
    }

    /// Whether a sphere of radius `r` fits in the region at all.
    pub(crate) fn fits(&self, r: f64) -> bool {
        match self {
            Shape::Box { lo, hi } => (0..3).all(|a| hi[a] - lo[a] >= 2.0 * r),
            Shape::Cylinder { radius, extent, .. } => {
                *radius >= r && extent.1 - extent.0 >= 2.0 * r
            }
        }
    }

    /// Lower and upper corners of the region's bounding box.
    pub(crate) fn bounds(&self) -> (DVec3, DVec3) {
        match self {
            Shape::Box { lo, hi } => (*lo, *hi),
            Shape::Cylinder {
                point,
                axis,
                radius,
                extent,
            } => {
                let ends = [*point + extent.0 * *axis, *point + extent.1 * *axis];
                // A disc of radius R normal to the unit axis u reaches R √(1 − u_a²) along a.
                let reach = DVec3::from_array(
                    axis.to_array()
                        .map(|u| radius * (1.0 - u * u).max(0.0).sqrt()),
                );
                (ends[0].min(ends[1]) - reach, ends[0].max(ends[1]) + reach)
            }
        }
    }

    /// A centre drawn uniformly among those of spheres of radius `r` lying whole in the
    /// region; `None` when none fits.
    fn draw(&self, r: f64, rng: &mut impl Rng) -> Option<DVec3> {
        if !self.fits(r) {
            return None;
        }
        Some(match self {
            Shape::Box { lo, hi } => {
                let (lo, hi) = (*lo + r, *hi - r);
                lo + (hi - lo) * DVec3::new(rng.gen(), rng.gen(), rng.gen())
            }
            Shape::Cylinder {
                point,
                axis,
                radius,
                extent,
            } => {
                let (e, f) = axis.any_orthonormal_pair();
                let s = extent.0 + r + (extent.1 - extent.0 - 2.0 * r) * rng.gen::<f64>();
                // ρ = R' √U is uniform over the disc of radius R' = R − r.
                let rho = (radius - r) * rng.gen::<f64>().sqrt();
                let phi = 2.0 * PI * rng.gen::<f64>();
                *point + s * *axis + rho * (phi.cos() * e + phi.sin() * f)
            }
        })
    }
}

/// How fast a source inserts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Rate {
    /// Spheres per unit time.
    Count(f64),
    /// Mass per unit time.
    Mass(f64),
}

/// A source's diameter law in a form the checkpoint's binary encoding holds (the
/// scenario's [`DiameterSpec`] is read by its shape, untagged, which that encoding cannot
/// do); converted back to a [`DiameterSpec`] to be sampled.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Sizes {
    /// One diameter.
    Fixed(f64),
    /// [`DiameterDistribution::Uniform`].
    Uniform(f64, f64),
    /// [`DiameterDistribution::Lognormal`]: median, sigma, min, max.
    Lognormal(f64, f64, Option<f64>, Option<f64>),
    /// [`DiameterDistribution::Discrete`]: values, weights.
    Discrete(Vec<f64>, Option<Vec<f64>>),
}

impl From<&DiameterSpec> for Sizes {
    fn from(spec: &DiameterSpec) -> Self {
        use DiameterDistribution as D;
        match spec.clone() {
            DiameterSpec::Fixed(d) => Sizes::Fixed(d),
            DiameterSpec::Distributed(D::Uniform { min, max }) => Sizes::Uniform(min, max),
            DiameterSpec::Distributed(D::Lognormal {
                median,
                sigma,
                min,
                max,
            }) => Sizes::Lognormal(median, sigma, min, max),
            DiameterSpec::Distributed(D::Discrete { values, weights }) => {
                Sizes::Discrete(values, weights)
            }
        }
    }
}

impl Sizes {
    /// The diameter as the scenario wrote it.
    pub fn spec(&self) -> DiameterSpec {
        use DiameterDistribution as D;
        match self.clone() {
            Sizes::Fixed(d) => DiameterSpec::Fixed(d),
            Sizes::Uniform(min, max) => DiameterSpec::Distributed(D::Uniform { min, max }),
            Sizes::Lognormal(median, sigma, min, max) => DiameterSpec::Distributed(D::Lognormal {
                median,
                sigma,
                min,
                max,
            }),
            Sizes::Discrete(values, weights) => {
                DiameterSpec::Distributed(D::Discrete { values, weights })
            }
        }
    }
}

/// Events every `interval` of simulated time from `start`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cadence {
    /// Time the count starts from (t₀).
    pub start: f64,
    /// Time between events.
    pub interval: f64,
    /// Events so far.
    pub events: u64,
}

impl Cadence {
    /// Events every `interval` from `start`, none yet.
    pub(crate) fn new(start: f64, interval: f64) -> Self {
        Cadence {
            start,
            interval,
            events: 0,
        }
    }

    /// Time of the next event.
    pub fn next(&self) -> f64 {
        self.start + (self.events + 1) as f64 * self.interval
    }

    /// Whether an event is due for `engine` now (its whole steps may reach it early);
    /// counts every event due as happened.
    fn take_due(&mut self, engine: &dyn Engine) -> bool {
        let now = engine.time();
        let mut due = false;
        while engine.time_reached_by(self.next()) <= now {
            self.events += 1;
            due = true;
        }
        due
    }
}

/// A ChaCha8 generator as seed, stream and word position (what a checkpoint keeps).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct RngState {
    seed: u64,
    stream: u64,
    word_pos: u128,
}

impl RngState {
    fn restore(&self) -> ChaCha8Rng {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(self.stream);
        rng.set_word_pos(self.word_pos);
        rng
    }
}

/// One sphere a source is about to add.
struct NewSphere {
    pos: DVec3,
    radius: f64,
    source: usize,
}

/// A source of spheres (`[[sources]]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Source {
    /// Prefix of its thermo columns.
    pub name: String,
    /// Where the inserted spheres lie, whole.
    pub shape: Shape,
    /// How fast it inserts.
    pub rate: Rate,
    /// Diameters of the inserted spheres.
    pub sizes: Sizes,
    /// Their material index.
    pub material: u16,
    /// Their density.
    pub density: f64,
    /// Their velocity.
    pub velocity: DVec3,
    /// Stop after inserting this many.
    pub total: Option<u64>,
    /// When it inserts.
    pub cadence: Cadence,
    rng: RngState,
    /// A diameter drawn and not yet tried (mass rate: it did not fit the mass due yet).
    waiting: Option<f64>,
    /// Spheres tried so far, inserted or not, and their mass.
    tried: u64,
    tried_mass: f64,
    /// Spheres inserted so far.
    pub inserted: u64,
    /// Spheres skipped because no place was free.
    pub failed: u64,
    /// Mass inserted so far.
    pub mass: f64,
}

/// Mass of a sphere of radius `r` and density `density` (as [`Particles::push`] has it).
fn sphere_mass(density: f64, r: f64) -> f64 {
    density * 4.0 / 3.0 * PI * r.powi(3)
}

/// Whether a sphere at `x` of radius `r` overlaps a wall or mesh facet of `domain` at
/// time `t`.
fn touches_walls(domain: &Domain, x: DVec3, r: f64, t: f64) -> bool {
    domain
        .walls
        .iter()
        .any(|w| w.contact_at(x, r, t).overlap > 0.0)
        || domain
            .meshes
            .iter()
            .any(|m| (0..m.facets.len()).any(|f| m.contact_at(f, x, r, t).overlap > 0.0))
}

impl Source {
    /// A source drawing from stream [`SOURCE_STREAM`] + `index` of `seed`, counting from
    /// `cadence.start`, nothing inserted yet.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        name: String,
        shape: Shape,
        rate: Rate,
        sizes: Sizes,
        (material, density): (u16, f64),
        velocity: DVec3,
        total: Option<u64>,
        cadence: Cadence,
        (seed, index): (u64, usize),
    ) -> Self {
        Source {
            name,
            shape,
            rate,
            sizes,
            material,
            density,
            velocity,
            total,
            cadence,
            rng: RngState {
                seed,
                stream: SOURCE_STREAM + index as u64,
                word_pos: 0,
            },
            waiting: None,
            tried: 0,
            tried_mass: 0.0,
            inserted: 0,
            failed: 0,
            mass: 0.0,
        }
    }

    /// Tries the spheres due at time `now` (the floor rule of the module's doc), placing
    /// those that find room into `grid` and `out`.
    fn insert_due(
        &mut self,
        index: usize,
        now: f64,
        domain: &Domain,
        grid: &mut OverlapGrid,
        out: &mut Vec<NewSphere>,
    ) {
        let sampler = self
            .sizes
            .spec()
            .sampler()
            .expect("a source's diameters are checked when it is built");
        let mut rng = self.rng.restore();
        let elapsed = now - self.cadence.start;
        while self.total.is_none_or(|n| self.inserted < n) {
            let Some(d) = self.waiting.or_else(|| sampler.sample(&mut rng)) else {
                // A cut lognormal whose draws keep missing its bounds: a failure.
                self.tried += 1;
                self.failed += 1;
                break;
            };
            let r = 0.5 * d;
            let m = sphere_mass(self.density, r);
            let due = match self.rate {
                Rate::Count(rate) => (self.tried + 1) as f64 <= rate * elapsed,
                Rate::Mass(rate) => self.tried_mass + m <= rate * elapsed,
            };
            if !due {
                self.waiting = Some(d);
                break;
            }
            self.waiting = None;
            self.tried += 1;
            self.tried_mass += m;
            let spot = (0..TRIES_PER_INSERTION).find_map(|_| {
                let x = self.shape.draw(r, &mut rng)?;
                let free = !grid.overlaps(domain, x, r) && !touches_walls(domain, x, r, now);
                free.then_some(x)
            });
            match spot {
                Some(pos) => {
                    grid.insert(pos, r);
                    out.push(NewSphere {
                        pos,
                        radius: r,
                        source: index,
                    });
                    self.inserted += 1;
                    self.mass += m;
                }
                None => self.failed += 1,
            }
        }
        self.rng.word_pos = rng.get_word_pos();
    }
}

/// A sink (`[[sinks]]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sink {
    /// Prefix of its thermo columns.
    pub name: String,
    /// Spheres whose centres lie here are removed.
    pub shape: Shape,
    /// When it removes.
    pub cadence: Cadence,
    /// Spheres removed so far.
    pub removed: u64,
    /// Their mass.
    pub mass: f64,
}

impl Sink {
    /// A sink acting at `cadence`, nothing removed yet.
    pub(crate) fn new(name: String, shape: Shape, cadence: Cadence) -> Self {
        Sink {
            name,
            shape,
            cadence,
            removed: 0,
            mass: 0.0,
        }
    }
}

/// The sources and sinks of a simulation.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Flows {
    /// `[[sources]]`, in file order.
    pub sources: Vec<Source>,
    /// `[[sinks]]`, in file order.
    pub sinks: Vec<Sink>,
}

impl Flows {
    /// Whether there is no source and no sink.
    pub fn is_empty(&self) -> bool {
        self.sources.is_empty() && self.sinks.is_empty()
    }

    /// Time of the next event of any source or sink (infinite when none).
    pub(crate) fn next_time(&self) -> f64 {
        let sources = self.sources.iter().map(|s| s.cadence.next());
        let sinks = self.sinks.iter().map(|s| s.cadence.next());
        sources.chain(sinks).fold(f64::INFINITY, f64::min)
    }

    /// Applies the events due at the engine's time: the sinks' removals, then the sources'
    /// insertions, each as one edit of the spheres.
    pub(crate) fn apply(&mut self, engine: &mut dyn Engine) -> Result<(), InvalidParameter> {
        let p = engine.particles();
        let mut gone = vec![false; p.len()];
        let mut removing = false;
        for sink in &mut self.sinks {
            if !sink.cadence.take_due(engine) {
                continue;
            }
            for (i, x) in p.pos.iter().enumerate() {
                if !gone[i] && !p.fixed[i] && sink.shape.contains(*x) {
                    gone[i] = true;
                    removing = true;
                    sink.removed += 1;
                    sink.mass += p.mass[i];
                }
            }
        }
        if removing {
            engine.edit_particles(&mut |p: &mut Particles| p.retain(|i| !gone[i]))?;
        }
        let due: Vec<usize> = (0..self.sources.len())
            .filter(|&k| self.sources[k].cadence.take_due(engine))
            .collect();
        if due.is_empty() {
            return Ok(());
        }
        let (domain, p, now) = (engine.domain(), engine.particles(), engine.time());
        let largest = due
            .iter()
            .map(|&k| {
                self.sources[k]
                    .sizes
                    .spec()
                    .sampler()
                    .map_or(0.0, |s| s.nominal_max())
            })
            .fold(2.0 * p.max_radius(), f64::max);
        let mut grid = OverlapGrid::new(domain, largest.max(f64::MIN_POSITIVE));
        for (x, r) in p.pos.iter().zip(&p.radius) {
            grid.insert(*x, *r);
        }
        let mut new = Vec::new();
        for k in due {
            self.sources[k].insert_due(k, now, domain, &mut grid, &mut new);
        }
        if new.is_empty() {
            return Ok(());
        }
        let sources = &self.sources;
        engine.edit_particles(&mut |p: &mut Particles| {
            for s in &new {
                let source = &sources[s.source];
                p.push(
                    s.pos,
                    source.velocity,
                    s.radius,
                    source.density,
                    source.material,
                );
            }
        })
    }

    /// The mass flow rate of each source and sink, by name: the least-squares slope of its
    /// `NAME_mass` column over the thermo rows at or after time `from` (those with at least
    /// two rows spanning some time).
    pub fn mass_rates(&self, table: &ThermoTable, from: f64) -> BTreeMap<String, f64> {
        let column = |name: &str| table.columns.iter().position(|c| c == name);
        let mut rates = BTreeMap::new();
        let (Some(time), false) = (column("time"), self.is_empty()) else {
            return rates;
        };
        let names = self.sources.iter().map(|s| &s.name);
        for name in names.chain(self.sinks.iter().map(|s| &s.name)) {
            let Some(mass) = column(&format!("{name}_mass")) else {
                continue;
            };
            let points: Vec<(f64, f64)> = table
                .rows
                .iter()
                .filter(|row| row[time] >= from)
                .map(|row| (row[time], row[mass]))
                .collect();
            let n = points.len() as f64;
            let (t_mean, m_mean) = points
                .iter()
                .fold((0.0, 0.0), |(a, b), (t, m)| (a + t / n, b + m / n));
            let (stt, stm) = points.iter().fold((0.0, 0.0), |(a, b), (t, m)| {
                (a + (t - t_mean).powi(2), b + (t - t_mean) * (m - m_mean))
            });
            if points.len() >= 2 && stt > 0.0 {
                rates.insert(name.clone(), stm / stt);
            }
        }
        rates
    }

    /// Thermo columns: `NAME_inserted`, `NAME_failed`, `NAME_mass` of each source, then
    /// `NAME_removed`, `NAME_mass` of each sink.
    pub fn columns(&self) -> Vec<(String, f64)> {
        let mut columns = Vec::new();
        for s in &self.sources {
            columns.push((format!("{}_inserted", s.name), s.inserted as f64));
            columns.push((format!("{}_failed", s.name), s.failed as f64));
            columns.push((format!("{}_mass", s.name), s.mass));
        }
        for s in &self.sinks {
            columns.push((format!("{}_removed", s.name), s.removed as f64));
            columns.push((format!("{}_mass", s.name), s.mass));
        }
        columns
    }
}
