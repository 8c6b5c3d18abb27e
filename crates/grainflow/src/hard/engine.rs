//! The event-driven engine: spheres jump from event to event.
//!
//! State: every sphere's position and velocity are stored at its own last event time
//! (a `Flight`, one cache line per sphere for the prediction loop), so an event touches
//! only the spheres it involves; [`HardEngine::advance_to`] brings all of them to the
//! requested time and copies them into the [`Particles`] before returning, so
//! [`Engine::particles`] is always current. Each sphere has one pending event in the [`Calendar`]; processing it:
//!
//! | event | action |
//! |---|---|
//! | pair (i, j) | stale if j's collision counter changed since prediction → predict i again; else apply the operator, bump both counters, predict both |
//! | wall | apply the operator with the wall as infinite mass, predict i |
//! | cell crossing | move i to the neighbour cell (wrapping through periodic and Lees–Edwards faces), predict i |
//!
//! Predicting a sphere scans the 27 neighbour cells ([`Cells`]) once, and filing its event
//! in the calendar queue is O(1) on average, so the work per event is O(1) and per unit
//! time O(N).
//!
//! **Lees–Edwards.** Across the sheared y faces the neighbour's image is shifted in x by the
//! moving offset and moves with ±γ̇ L_y relative to the sphere. The prediction for such a
//! pair uses the image shifted by the current offset and the nearest two x repeats beside
//! it. The cells deform with the flow ([`Cells`]): a sphere crosses them only by its motion
//! relative to the mean flow, and once per unit strain, when their tilt flips, every
//! sphere is filed and predicted afresh (a flip, counted in [`Counters::flips`]).
//!
//! **Inelastic collapse** (§25.2, docs/conventions.md §6). With `collapse = "tc"` (default, Luding &
//! McNamara's TC model) a collision in which either partner collided less than
//! `collapse_time` before is elastic and smooth; with `"low_speed"` a collision with normal
//! impact speed below `collapse_speed` is elastic. Either bounds the collision rate, so the
//! engine never stalls; `"none"` is accepted only for e = 1. The fraction of guarded
//! collisions is reported, and a sample interval whose collision rate per sphere exceeds
//! `alarm_ratio` × the mean rate so far counts as a collapse alarm (the diagnostic).

use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};

use super::calendar::{Calendar, Event, EventKind};
use super::cells::{Cells, Image};
use super::config::{CollapseKind, HardConfig};
use super::operator::{apply, Body, Contact, Operator};
use super::predict::{fly, gap_closing_time, pair_time};
use crate::contact::PairTable;
use crate::domain::Images;
use crate::engine::{ContactVirial, EngineReport, Work};
use crate::error::InvalidParameter;
use crate::measure::stress::outer;
use crate::measure::Temperature;
use crate::{Domain, Engine, Particles};

/// Progress reports over a run of the event engine (it has no steps to count).
const PROGRESS_REPORTS: f64 = 200.0;

/// Running totals of what the engine did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Counters {
    /// Pair collisions.
    pub collisions: u64,
    /// Sphere–wall collisions.
    pub wall_collisions: u64,
    /// Cell crossings.
    pub cell_crossings: u64,
    /// Stale pair events (partner changed course since the prediction).
    pub stale: u64,
    /// Flips of the sheared cells' tilt (each files and predicts every sphere afresh).
    pub flips: u64,
    /// Collisions made elastic by the collapse guard.
    pub guarded: u64,
    /// Sample intervals whose collision rate rose above `alarm_ratio` × the mean so far.
    pub collapse_alarms: u64,
}

impl Counters {
    /// All events processed: collisions, wall collisions, crossings and stale events.
    pub fn events(&self) -> u64 {
        self.collisions + self.wall_collisions + self.cell_crossings + self.stale
    }
}

/// The other side of a collision: sphere `j` or wall `w`.
#[derive(Clone, Copy)]
enum Partner {
    Sphere(usize),
    Wall(usize),
}

/// A sphere's free flight since its last event: what the prediction loop reads.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[repr(C, align(64))]
struct Flight {
    /// Position at time `t`.
    x: DVec3,
    /// Velocity at time `t`.
    v: DVec3,
    /// Time of the sphere's last event.
    t: f64,
    /// Radius.
    r: f64,
}

/// A neighbour of the sphere being predicted: its index, the image of its cell, and the
/// contact distance of the pair.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Candidate {
    j: u32,
    image: Image,
    sigma: f64,
}

/// What accumulates between two measurements ([`Engine::contact_virial`] calls).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Interval {
    start: f64,
    virial: DMat3,
    collisions: u64,
    wall_collisions: u64,
}

// Not derived: glam's `DMat3::default()` is the identity, which would put a spurious
// I/(V Δt) on the diagonal of every sample's collisional pressure.
impl Default for Interval {
    fn default() -> Self {
        Interval {
            start: 0.0,
            virial: DMat3::ZERO,
            collisions: 0,
            wall_collisions: 0,
        }
    }
}

/// The event-driven hard-sphere engine. Serialises completely (calendar included), so a
/// checkpoint resumes bit for bit. Use a binary format (postcard): pending event times and
/// "never collided" marks are ±∞, which JSON cannot hold.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HardEngine {
    particles: Particles,
    domain: Domain,
    config: HardConfig,
    /// The collision operator of every pair of materials (walls through their material).
    operators: PairTable<Operator>,
    time: f64,
    start_time: f64,
    offset0: f64,
    flight: Vec<Flight>,
    count: Vec<u32>,
    last_collision: Vec<f64>,
    cells: Cells,
    calendar: Calendar,
    /// Each sphere's earliest pair event from its last scan (NEVER when none).
    best_pair: Vec<Event>,
    /// Scratch of the prediction loop (the neighbours of the sphere being predicted);
    /// empty between predictions, not part of the state.
    #[serde(skip)]
    candidates: Vec<Candidate>,
    counters: Counters,
    interval: Interval,
    /// Set when the event loop stopped because simulated time no longer advances (see
    /// [`HardEngine::stalled`]); not part of the state, a resumed run meets it again.
    #[serde(skip)]
    stall: Option<Stall>,
}

/// Events the loop may process per sphere (plus [`STALL_EVENTS_FLOOR`]) while simulated
/// time advances by less than [`STALL_TIME_FRACTION`] of what is left of the request.
pub const STALL_EVENTS_PER_SPHERE: u64 = 10_000;
/// See [`STALL_EVENTS_PER_SPHERE`].
pub const STALL_EVENTS_FLOOR: u64 = 1_000_000;
/// See [`STALL_EVENTS_PER_SPHERE`].
pub const STALL_TIME_FRACTION: f64 = 1e-9;

/// Where the event loop stalled: at this time, the sphere of the last event, and how many
/// events it processed without time advancing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stall {
    /// Simulated time.
    pub time: f64,
    /// Index of the sphere of the last event.
    pub sphere: usize,
    /// Its id.
    pub id: u64,
    /// Events processed in the window.
    pub events: u64,
}

impl std::fmt::Display for Stall {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the event engine stalled at t = {}: {} events without simulated time advancing \
             (last at sphere {} with id {}). Spheres pressed into a chain that spans a periodic \
             or sheared box (a lattice at rest under shear), or an inelastic collapse, need \
             infinitely many collisions here: start from random velocities, a looser packing, \
             or set `hard.collapse_time` > 0",
            crate::io::number::Exact(self.time),
            self.events,
            self.sphere,
            self.id
        )
    }
}

impl HardEngine {
    /// Why the event loop stopped short of the time asked for, if it did: more than
    /// [`STALL_EVENTS_PER_SPHERE`] × N + [`STALL_EVENTS_FLOOR`] events while simulated time
    /// advanced by less than [`STALL_TIME_FRACTION`] of the span left. Collisions of spheres
    /// wedged into a chain across the Lees–Edwards faces (a closed loop of touching
    /// spheres that the shear keeps compressing) come ever faster and pump energy in
    /// without bound: no sequence of binary collisions resolves it (docs/limits.md).
    pub fn stalled(&self) -> Option<Stall> {
        self.stall
    }

    /// An engine at time 0 for `particles` (positions inside the box, no overlaps) in
    /// `domain` with the `[hard]` settings `config`: its operator table
    /// ([`HardConfig::operators`], which the engine takes out of the config it keeps), or
    /// the default operator for every pair when it has none.
    pub fn new(
        particles: Particles,
        domain: Domain,
        mut config: HardConfig,
    ) -> Result<Self, InvalidParameter> {
        config.validate()?;
        let used = particles
            .material
            .iter()
            .copied()
            .chain(domain.walls.iter().map(|w| w.material()))
            .max()
            .map_or(1, |m| m as usize + 1);
        let operators = match config.operators.take() {
            Some(table) if table.materials() >= used => table,
            Some(table) => {
                return Err(InvalidParameter::new(
                    "pairs",
                    format!("{} materials", table.materials()),
                    format!("the operator table must cover the {used} materials in use"),
                ))
            }
            None if config.pairs.is_empty() => PairTable::uniform(used, config.operator()),
            None => {
                return Err(InvalidParameter::new(
                    "pairs",
                    format!("{} entries", config.pairs.len()),
                    "name their materials, which only building a scenario resolves: build \
                     one, or set `operators`",
                ))
            }
        };
        if domain.lees_edwards.is_some() && !(domain.periodic[0] && domain.periodic[1]) {
            return Err(InvalidParameter::new(
                "domain.periodic",
                format!("{:?}", domain.periodic),
                "Lees–Edwards shear needs periodic x and y",
            ));
        }
        refuse_gravity_along_gradient(&domain, domain.gravity)?;
        let mut engine = HardEngine {
            operators,
            time: 0.0,
            start_time: 0.0,
            offset0: domain.lees_edwards.map_or(0.0, |le| le.offset),
            flight: Vec::new(),
            count: Vec::new(),
            last_collision: Vec::new(),
            cells: Cells::default(),
            calendar: Calendar::new(0),
            best_pair: Vec::new(),
            candidates: Vec::new(),
            counters: Counters::default(),
            interval: Interval::default(),
            stall: None,
            particles,
            domain,
            config,
        };
        engine.start_flights()?;
        Ok(engine)
    }

    /// Checks the spheres and starts every sphere's flight from its state in
    /// `self.particles` at the current time: cells, collision counters and the calendar
    /// built afresh, every sphere predicted. The inelastic-collapse guard forgets earlier
    /// collisions.
    fn start_flights(&mut self) -> Result<(), InvalidParameter> {
        let particles = &self.particles;
        let n = particles.len();
        if n == 0
            || particles
                .radius
                .iter()
                .any(|r| !(r.is_finite() && *r > 0.0))
        {
            return Err(InvalidParameter::new(
                "particles",
                format!("{n} spheres"),
                "needs at least one sphere, every radius finite and > 0",
            ));
        }
        let materials = self.operators.materials();
        if let Some(i) = particles
            .material
            .iter()
            .position(|&m| usize::from(m) >= materials)
        {
            return Err(InvalidParameter::new(
                format!("particles[{i}].material"),
                particles.material[i],
                format!("must index the {materials} materials of the operator table"),
            ));
        }
        let t = self.time;
        self.cells = Cells::new(&self.domain, self.cell_size(), n, t)
            .map_err(|m| InvalidParameter::new("domain.lengths", self.domain.lengths(), m))?;
        self.flight = (0..n)
            .map(|i| Flight {
                x: particles.pos[i],
                v: particles.vel[i],
                t,
                r: particles.radius[i],
            })
            .collect();
        self.last_collision = vec![f64::NEG_INFINITY; n];
        self.schedule_all();
        let overlap = self.max_overlap();
        if overlap > 1e-9 {
            return Err(InvalidParameter::new(
                "particles",
                format!("overlap {overlap:.3e} of a contact distance"),
                "spheres must not overlap",
            ));
        }
        Ok(())
    }

    /// The smallest cell width: a hair wider than the largest diameter, so round-off at a
    /// face never hides a contact.
    fn cell_size(&self) -> f64 {
        2.0 * self.particles.max_radius() * (1.0 + 1e-9)
    }

    /// Files every sphere (all brought to the current time) in the cells afresh, each
    /// flight at the x image its cell wants, and predicts every sphere from scratch: new
    /// collision counters, stored pair events and calendar.
    fn schedule_all(&mut self) {
        let (t, n) = (self.time, self.flight.len());
        self.cells.refill(self.flight.iter().map(|f| f.x), t);
        for (i, f) in self.flight.iter_mut().enumerate() {
            f.x = self.cells.nearest_image(f.x, self.cells.of[i], t);
        }
        self.count = vec![0; n];
        self.calendar = Calendar::new(n);
        self.best_pair = vec![Event::NEVER; n];
        for i in 0..n {
            self.predict(i);
        }
        self.calendar.retune(t);
    }

    /// Flips the sheared cells' tilt at the current time (where it reached its bound):
    /// every sphere brought here, filed and predicted afresh.
    fn flip_cells(&mut self) {
        self.sync_all();
        self.cells.flip(&self.domain, self.time);
        self.schedule_all();
        self.counters.flips += 1;
    }

    /// The settings.
    pub fn config(&self) -> &HardConfig {
        &self.config
    }

    /// Whether this engine runs with the settings `config` (as [`HardEngine::new`] was
    /// given them): the same settings, and the same operator table when `config` has one.
    pub(crate) fn is_built_from(&self, config: &HardConfig) -> bool {
        let kept = HardConfig {
            operators: None,
            ..config.clone()
        };
        kept == self.config
            && config
                .operators
                .as_ref()
                .is_none_or(|table| *table == self.operators)
    }

    /// Event and collision totals.
    pub fn counters(&self) -> &Counters {
        &self.counters
    }

    /// Zeroes the counters (after equilibration) and starts a fresh measurement interval;
    /// the state and the calendar are untouched. The collapse alarm then compares rates
    /// with those since now.
    pub fn reset_counters(&mut self) {
        self.interval = Interval {
            start: self.time,
            ..Default::default()
        };
        self.start_time = self.time;
        self.counters = Counters::default();
    }

    /// Translational and rotational granular temperature of the current state.
    /// (Between runs the engine holds every sphere at the current time, so the peculiar
    /// velocities are those of now.)
    pub fn temperatures(&self) -> (f64, f64) {
        let t = Temperature::measure(&self.particles, &self.domain);
        (t.translational, t.rotational)
    }

    /// Largest overlap of any pair, as a fraction of its contact distance (0 when none).
    /// Found by brute nearest-image distances between neighbour cells.
    pub fn max_overlap(&self) -> f64 {
        let p = &self.particles;
        let mut worst: f64 = 0.0;
        for i in 0..p.len() {
            let xi = self.position_now(i).0;
            self.cells
                .for_each_neighbour(self.cells.of[i], None, |j, _| {
                    if j > i {
                        let d = self.domain.separation(xi, self.position_now(j).0).delta;
                        let sigma = p.radius[i] + p.radius[j];
                        worst = worst.max((sigma - d.length()) / sigma);
                    }
                });
        }
        worst
    }

    /// Position and velocity of sphere `i` at the engine's current time.
    #[inline]
    fn position_now(&self, i: usize) -> (DVec3, DVec3) {
        let f = &self.flight[i];
        fly(f.x, f.v, self.domain.gravity, self.time - f.t)
    }

    #[inline]
    fn sync(&mut self, i: usize) {
        if self.flight[i].t != self.time {
            let (x, v) = self.position_now(i);
            let f = &mut self.flight[i];
            (f.x, f.v, f.t) = (x, v, self.time);
        }
    }

    /// Brings every sphere to the current time and copies the state into the particles
    /// (positions wrapped into the box: a sheared box's flights keep the x image their
    /// tilted cells want).
    fn sync_all(&mut self) {
        for i in 0..self.flight.len() {
            self.sync(i);
            self.particles.pos[i] = self.in_box(self.flight[i].x);
            self.particles.vel[i] = self.flight[i].v;
        }
    }

    /// A flight's position `x` as the spheres hold it: wrapped into the box along x in a
    /// sheared box (where flights may lie up to [`super::cells::TILT_MAX`] L_y outside),
    /// as it is otherwise.
    fn in_box(&self, mut x: DVec3) -> DVec3 {
        if self.domain.lees_edwards.is_some() {
            let (lo, l) = (self.domain.lo.x, self.domain.lengths().x);
            x.x -= ((x.x - lo) / l).floor() * l;
            if x.x >= self.domain.hi.x {
                x.x -= l;
            }
        }
        x
    }

    fn set_time(&mut self, t: f64) {
        self.time = t;
        let l = self.domain.lengths();
        let t0 = self.offset0;
        if let Some(le) = self.domain.lees_edwards.as_mut() {
            le.offset = (t0 + le.shear_rate * l.y * t).rem_euclid(l.x);
        }
    }

    /// Predicts the next event of sphere `i` (brought to the current time) and files it.
    fn predict(&mut self, i: usize) {
        self.predict_scan(i, None);
    }

    /// [`Self::predict`], scanning only the neighbour layer `layer` = (axis, ±1) for pairs
    /// when the sphere just crossed into its cell along that axis and its stored best pair
    /// event is still valid. That is enough: every old neighbour collides no earlier than
    /// the stored best unless its course changed, and then it predicted itself against this
    /// sphere. A stale stored pair falls back to the full scan.
    fn predict_scan(&mut self, i: usize, layer: Option<(usize, i64)>) {
        self.sync(i);
        let Flight { x, v, r, .. } = self.flight[i];
        let g = self.domain.gravity;
        let c = self.cells.of[i];
        let mut best = (f64::INFINITY, EventKind::Horizon);
        let mut offer = |t: Option<f64>, kind: EventKind| {
            if let Some(t) = t {
                if t < best.0 {
                    best = (t, kind);
                }
            }
        };
        // Along x the faces are measured in the flow coordinate (tilted cells of a sheared box).
        let flow = self.cells.flow_coordinate(x, v, g, self.time);
        for axis in 0..3 {
            let (lo, hi) = self.cells.faces(c[axis], axis);
            let (x, v, g) = if axis == 0 {
                flow
            } else {
                (x[axis], v[axis], g[axis])
            };
            let a = axis as u8;
            if self.cells.can_cross(c[axis], axis, true) {
                offer(
                    gap_closing_time(hi - x, v, g),
                    EventKind::Cell { axis: a, up: true },
                );
            }
            if self.cells.can_cross(c[axis], axis, false) {
                offer(
                    gap_closing_time(x - lo, -v, -g),
                    EventKind::Cell { axis: a, up: false },
                );
            }
        }
        for (w, wall) in self.domain.walls.iter().enumerate() {
            offer(
                wall.time_to_contact(x, v, r, g),
                EventKind::Wall { wall: w as u32 },
            );
        }
        let stored = self.best_pair[i];
        let layer = layer.filter(|_| match stored.kind {
            EventKind::Pair { partner, count } => self.count[partner as usize] == count,
            _ => true,
        });
        let mut pair = match layer {
            Some(_) => (stored.time - self.time, stored.kind),
            None => (f64::INFINITY, EventKind::Horizon),
        };
        let l = self.domain.lengths();
        let images = self.domain.images();
        // Two passes: gathering the neighbours first (reading each one's radius) sends all
        // their memory loads out together, where one loop would wait for each neighbour's
        // flight in turn before its arithmetic; the second pass finds them in L1.
        let mut candidates = std::mem::take(&mut self.candidates);
        self.cells.for_each_neighbour(c, layer, |j, image| {
            if j != i {
                candidates.push(Candidate {
                    j: j as u32,
                    image,
                    sigma: r + self.flight[j].r,
                });
            }
        });
        let now = self.time;
        for &Candidate { j, image, sigma } in &candidates {
            let j = j as usize;
            let fj = &self.flight[j];
            let (xj, vj) = fly(fj.x, fj.v, g, now - fj.t);
            // The x shift is 0 across a sheared face: the repeats choose the x image.
            let shift = DVec3::new(
                f64::from(image.shift[0]) * l.x,
                f64::from(image.shift[1]) * l.y,
                f64::from(image.shift[2]) * l.z,
            );
            let d = (xj - x) + shift;
            let dv = vj - v;
            let t = if image.sheared {
                sheared_pair_time(&images, d, dv, f64::from(image.shift[1]), sigma)
            } else {
                pair_time(d, dv, sigma)
            };
            if let Some(t) = t.filter(|&t| t < pair.0) {
                let kind = EventKind::Pair {
                    partner: j as u32,
                    count: self.count[j],
                };
                pair = (t, kind);
            }
        }
        candidates.clear();
        self.candidates = candidates;
        self.best_pair[i] = Event {
            time: self.time + pair.0,
            kind: pair.1,
        };
        if pair.0 < best.0 {
            best = pair;
        }
        let ev = Event {
            time: self.time + best.0,
            kind: best.1,
        };
        self.calendar.set(i, ev);
    }

    /// (e, β) for a collision of sphere `i` with `partner`: the operator of their pair of
    /// materials, after the guard.
    fn coefficients(&mut self, c: &Contact, i: usize, partner: Partner) -> (f64, f64) {
        let (j, other) = match partner {
            Partner::Sphere(j) => (Some(j), self.particles.material[j]),
            Partner::Wall(w) => (None, self.domain.walls[w].material()),
        };
        let guarded = match self.config.collapse {
            CollapseKind::Tc => {
                let recent =
                    |k: usize| self.time - self.last_collision[k] < self.config.collapse_time;
                recent(i) || j.is_some_and(recent)
            }
            CollapseKind::LowSpeed => c.v_n.abs() < self.config.collapse_speed,
            CollapseKind::None => false,
        };
        let (e, beta) = self
            .operators
            .get(self.particles.material[i], other)
            .coefficients(c);
        if guarded {
            self.counters.guarded += 1;
            match self.config.collapse {
                CollapseKind::Tc => (1.0, -1.0),
                _ => (1.0, beta),
            }
        } else {
            (e, beta)
        }
    }

    fn body(&self, i: usize, image_velocity: DVec3) -> Body {
        let p = &self.particles;
        Body::with_inertia(
            self.flight[i].v + image_velocity,
            p.omega[i],
            p.mass[i],
            p.inertia[i],
            p.radius[i],
        )
    }

    fn store(&mut self, i: usize, b: &Body, image_velocity: DVec3) {
        self.flight[i].v = b.vel - image_velocity;
        self.particles.omega[i] = b.omega;
        self.count[i] = self.count[i].wrapping_add(1);
        self.last_collision[i] = self.time;
    }

    fn pair_collision(&mut self, i: usize, j: usize) {
        self.sync(i);
        self.sync(j);
        let s = self.domain.separation(self.flight[i].x, self.flight[j].x);
        let n = s.delta.normalize();
        let mut a = self.body(i, DVec3::ZERO);
        let mut b = self.body(j, s.image_velocity);
        let c = Contact::new(&a, &b, n);
        if c.v_n < 0.0 {
            let (e, beta) = self.coefficients(&c, i, Partner::Sphere(j));
            let jb = c.impulse(e, beta);
            apply(&mut a, &mut b, n, jb);
            self.store(i, &a, DVec3::ZERO);
            self.store(j, &b, s.image_velocity);
            self.interval.virial += outer(s.delta, jb);
            self.interval.collisions += 1;
            self.counters.collisions += 1;
        } else {
            // Grazing pair that round-off turned away: nothing happens.
            self.counters.stale += 1;
        }
        self.predict(i);
        self.predict(j);
    }

    fn wall_collision(&mut self, i: usize, w: usize) {
        self.sync(i);
        let Flight { x, r, .. } = self.flight[i];
        let contact = self.domain.walls[w].contact(x, r);
        let n = contact.normal;
        let mut a = self.body(i, DVec3::ZERO);
        let mut wall = Body {
            vel: contact.velocity,
            ..Body::wall()
        };
        let c = Contact::new(&a, &wall, n);
        if c.v_n < 0.0 {
            let (e, beta) = self.coefficients(&c, i, Partner::Wall(w));
            apply(&mut a, &mut wall, n, c.impulse(e, beta));
            self.store(i, &a, DVec3::ZERO);
            self.counters.wall_collisions += 1;
            self.interval.wall_collisions += 1;
        } else {
            self.counters.stale += 1;
        }
        self.predict(i);
    }

    fn cross(&mut self, i: usize, axis: usize, up: bool) {
        self.sync(i);
        self.cells.remove(i);
        let mut c = self.cells.of[i];
        let n = self.cells.n[axis] as u32;
        let f = &mut self.flight[i];
        let wrapped = if up { c[axis] + 1 == n } else { c[axis] == 0 };
        c[axis] = if up {
            (c[axis] + 1) % n
        } else {
            (c[axis] + n - 1) % n
        };
        let sheared = wrapped && self.domain.wrap_through_face(&mut f.x, &mut f.v, axis, up);
        if sheared {
            // Through a sheared face the sphere re-enters m columns along, at the x image
            // that column wants.
            c[0] = self.cells.column_through_sheared_face(c[0], up);
            f.x = self.cells.nearest_image(f.x, c, self.time);
        }
        self.cells.insert(i, c);
        self.counters.cell_crossings += 1;
        // After a sheared wrap, scan all.
        let layer = (!sheared).then_some((axis, if up { 1 } else { -1 }));
        self.predict_scan(i, layer);
    }

    /// Closes the measurement interval at the current time: counts a collapse alarm if
    /// its collision rate rose above `alarm_ratio` × the mean rate before it, and returns
    /// its impulse sum.
    fn close_interval(&mut self) -> ContactVirial {
        let dt = self.time - self.interval.start;
        // The alarm compares all collisions (walls included) per unit time with the mean so far.
        let now = self.interval.collisions + self.interval.wall_collisions;
        let before = self.counters.collisions + self.counters.wall_collisions - now;
        let elapsed = self.interval.start - self.start_time;
        if before > 0 && now as f64 / dt > self.config.alarm_ratio * before as f64 / elapsed {
            self.counters.collapse_alarms += 1;
        }
        let closed = std::mem::replace(
            &mut self.interval,
            Interval {
                start: self.time,
                ..Default::default()
            },
        );
        ContactVirial::Impulses {
            sum: closed.virial,
            span: dt,
            collisions: closed.collisions,
        }
    }

    /// Runs until `collisions` more pair collisions have happened (to the event that makes
    /// the count), or simulated time `t_max`, whichever comes first; returns the time.
    ///
    /// A gas may never collide (spheres at rest, or moving in step): with a finite `t_max`
    /// it then stops there; with `t_max` = ∞ it stops as soon as no event is pending at all
    /// (nothing will ever happen), or after [`HardEngine::quiet_window`] events without a
    /// pair collision. The caller sees fewer collisions than asked for.
    pub fn run_collisions(&mut self, collisions: u64, t_max: f64) -> f64 {
        let target = self.counters.collisions.saturating_add(collisions);
        let window = if t_max.is_finite() {
            u64::MAX
        } else {
            self.quiet_window()
        };
        // (collisions, events) at the last pair collision seen.
        let last = std::cell::Cell::new((self.counters.collisions, self.counters.events()));
        self.run(t_max, |e| {
            let (collisions, events) = (e.counters.collisions, e.counters.events());
            if collisions != last.get().0 {
                last.set((collisions, events));
            }
            collisions >= target || events - last.get().1 >= window
        });
        self.time
    }

    /// Whether any sphere has an event to come (false: nothing will ever happen, e.g.
    /// spheres at rest without gravity).
    pub fn has_pending_event(&self) -> bool {
        self.calendar.has_pending()
    }

    /// Events without a pair collision after which [`HardEngine::run_collisions`] with no
    /// time bound gives up: [`STALL_EVENTS_PER_SPHERE`] × N + [`STALL_EVENTS_FLOOR`], the
    /// stall window (10⁴ cell crossings or wall bounces per sphere with not one collision).
    pub fn quiet_window(&self) -> u64 {
        STALL_EVENTS_PER_SPHERE * self.flight.len() as u64 + STALL_EVENTS_FLOOR
    }

    fn run(&mut self, t_end: f64, stop: impl Fn(&Self) -> bool) {
        if self.stall.is_some() {
            return;
        }
        let window = STALL_EVENTS_PER_SPHERE * self.flight.len() as u64 + STALL_EVENTS_FLOOR;
        let (mut window_time, mut window_events) = (self.time, self.counters.events());
        while !stop(self) {
            let events = self.counters.events();
            if events - window_events >= window {
                let left = if t_end.is_finite() {
                    t_end - window_time
                } else {
                    window_time.abs()
                };
                if self.time - window_time <= STALL_TIME_FRACTION * left {
                    let i = self.calendar.first().map_or(0, |(i, _)| i);
                    self.stall = Some(Stall {
                        time: self.time,
                        sphere: i,
                        id: self.particles.id[i],
                        events: events - window_events,
                    });
                    break;
                }
                (window_time, window_events) = (self.time, events);
            }
            let next = self.calendar.first();
            let flip = self.cells.next_flip();
            // A flip is due before the next event (when nothing is pending, only before a
            // finite end: with none, nothing will ever happen).
            let due = match next {
                Some((_, ev)) => ev.time > flip && flip <= t_end,
                None => flip <= t_end && t_end.is_finite(),
            };
            if due {
                self.set_time(flip);
                self.flip_cells();
                continue;
            }
            let Some((i, ev)) = next else {
                // Nothing will ever happen: the clock jumps to a finite end, or stays.
                if t_end.is_finite() {
                    self.set_time(t_end);
                }
                break;
            };
            if ev.time > t_end {
                self.set_time(t_end);
                break;
            }
            self.set_time(ev.time);
            match ev.kind {
                EventKind::Pair { partner, count } => {
                    let j = partner as usize;
                    if self.count[j] == count {
                        self.pair_collision(i, j);
                    } else {
                        self.counters.stale += 1;
                        self.predict(i);
                    }
                }
                EventKind::Wall { wall } => self.wall_collision(i, wall as usize),
                EventKind::Cell { axis, up } => self.cross(i, axis as usize, up),
                EventKind::Horizon => self.predict(i),
            }
        }
        self.sync_all();
    }
}

/// Refuses gravity with a component along the gradient axis y of a sheared box: the tilted
/// cells' flow coordinate would move as a cubic in time, which the face-crossing solver
/// does not take (and a box periodic along y has no floor for such gravity to act on).
fn refuse_gravity_along_gradient(domain: &Domain, gravity: DVec3) -> Result<(), InvalidParameter> {
    if domain.lees_edwards.is_some() && gravity.y != 0.0 {
        return Err(InvalidParameter::new(
            "domain.gravity",
            format!("[{}, {}, {}]", gravity.x, gravity.y, gravity.z),
            "the event engine takes no gravity along the gradient axis y of a sheared box \
             (set its y component to 0)",
        ));
    }
    Ok(())
}

/// Earliest collision time of a pair across a sheared face, `wy` image rows up: the
/// image at the current offset and the x repeats beside it (see the module doc).
fn sheared_pair_time(images: &Images, d: DVec3, dv: DVec3, wy: f64, sigma: f64) -> Option<f64> {
    let (repeats, dv) = images.sheared_repeats(d, dv, wy);
    repeats
        .into_iter()
        .filter_map(|d| pair_time(d, dv, sigma))
        .reduce(f64::min)
}

impl Engine for HardEngine {
    fn name(&self) -> &'static str {
        "hard"
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn particles(&self) -> &Particles {
        &self.particles
    }

    fn domain(&self) -> &Domain {
        &self.domain
    }

    fn advance_to(&mut self, t: f64) {
        if t > self.time {
            self.run(t, |_| false);
        }
    }

    fn advance_steps(&mut self, count: u64, t_max: f64) {
        self.run_collisions(count, t_max);
    }

    fn step_count(&self) -> u64 {
        self.counters.collisions
    }

    fn work(&self) -> Work {
        Work {
            amount: self.counters.collisions as f64,
            unit: "collisions",
        }
    }

    fn progress_interval(&self, end: f64) -> f64 {
        end / PROGRESS_REPORTS
    }

    fn contact_virial(&mut self) -> ContactVirial {
        self.close_interval()
    }

    fn thermo(&self) -> Vec<(&'static str, f64)> {
        let c = &self.counters;
        vec![
            ("collisions", c.collisions as f64),
            ("events", c.events() as f64),
            (
                "guarded_fraction",
                c.guarded as f64 / (c.collisions + c.wall_collisions).max(1) as f64,
            ),
            ("collapse_alarms", c.collapse_alarms as f64),
        ]
    }

    fn report(&self) -> EngineReport {
        let c = &self.counters;
        EngineReport::Hard {
            collisions: c.collisions,
            events: c.events(),
            guarded_collisions: c.guarded,
            collapse_alarms: c.collapse_alarms,
        }
    }

    /// The settings as [`HardEngine::new`] checks them, one flight per sphere at the
    /// current time agreeing bit for bit with the spheres (the engine keeps them in step
    /// between calls), the Lees–Edwards offset the clock gives, per-sphere
    /// counters and stored pair events in range, the cells ([`Cells::validate`]) and the
    /// calendar ([`Calendar::validate`]), the open measurement interval inside the run,
    /// and no overlap beyond what [`HardEngine::new`] accepts.
    fn validate_restored(&mut self) -> Result<(), String> {
        let (p, n) = (&self.particles, self.particles.len());
        self.config.validate().map_err(|e| e.to_string())?;
        if n == 0 || !p.is_consistent() {
            return Err(format!(
                "{n} spheres with inconsistent arrays or repeated ids"
            ));
        }
        let materials = self.operators.materials();
        let wall_materials = self.domain.walls.iter().map(|w| w.material());
        if let Some(m) = p
            .material
            .iter()
            .copied()
            .chain(wall_materials)
            .find(|&m| usize::from(m) >= materials)
        {
            return Err(format!(
                "material {m} outside the {materials} materials of the operator table"
            ));
        }
        let t = self.time;
        let clock = [t, self.start_time, self.offset0, self.interval.start];
        let ordered = 0.0 <= self.start_time
            && self.start_time <= self.interval.start
            && self.interval.start <= t;
        if !(clock.iter().all(|x| x.is_finite()) && ordered) {
            return Err(format!(
                "time {t}, counters started at {}, measurement interval at {}: must be finite \
                 with 0 ≤ counters ≤ interval ≤ time",
                self.start_time, self.interval.start
            ));
        }
        let l = self.domain.lengths();
        let offset = self.domain.lees_edwards.map(|le| {
            let now = if t == 0.0 {
                self.offset0
            } else {
                (self.offset0 + le.shear_rate * l.y * t).rem_euclid(l.x)
            };
            (le.offset.to_bits(), now.to_bits())
        });
        if offset.is_some_and(|(a, b)| a != b) {
            return Err(format!(
                "the Lees–Edwards offset ({:?}) is not the one the shear rate and the time give",
                self.domain.lees_edwards
            ));
        }
        refuse_gravity_along_gradient(&self.domain, self.domain.gravity)
            .map_err(|e| e.to_string())?;
        let lengths = [
            ("flights", self.flight.len()),
            ("collision counters", self.count.len()),
            ("last collision times", self.last_collision.len()),
            ("stored pair events", self.best_pair.len()),
        ];
        if let Some((what, len)) = lengths.iter().find(|(_, len)| *len != n) {
            return Err(format!("{len} {what} for {n} spheres"));
        }
        for (i, f) in self.flight.iter().enumerate() {
            let same = |a: DVec3, b: DVec3| {
                a.to_array().map(f64::to_bits) == b.to_array().map(f64::to_bits)
            };
            if f.t.to_bits() != t.to_bits()
                || !same(self.in_box(f.x), p.pos[i])
                || !same(f.v, p.vel[i])
                || f.r.to_bits() != p.radius[i].to_bits()
            {
                return Err(format!(
                    "the flight of sphere {i} (position {} at t = {}) disagrees with the spheres \
                     (position {} at t = {t})",
                    f.x, f.t, p.pos[i]
                ));
            }
        }
        if let Some(i) = self
            .last_collision
            .iter()
            .position(|c| c.is_nan() || *c > t)
        {
            return Err(format!(
                "sphere {i} last collided at t = {}, after the time now {t}",
                self.last_collision[i]
            ));
        }
        if let Some(i) = self.best_pair.iter().position(|e| {
            e.time.is_nan()
                || match e.kind {
                    EventKind::Pair { partner, .. } => partner as usize >= n,
                    _ => false,
                }
        }) {
            return Err(format!(
                "sphere {i}'s stored pair event {:?} is out of range",
                self.best_pair[i]
            ));
        }
        let fresh = Cells::new(&self.domain, self.cell_size(), n, t)?;
        let flights: Vec<DVec3> = self.flight.iter().map(|f| f.x).collect();
        self.cells.validate(&fresh, &self.domain, &flights, t)?;
        self.calendar.validate(n, t, self.domain.walls.len())?;
        let (c, iv) = (&self.counters, &self.interval);
        if iv.collisions > c.collisions
            || iv.wall_collisions > c.wall_collisions
            || !iv.virial.is_finite()
        {
            return Err(format!(
                "the open measurement interval counts {} collisions and {} at walls, more \
                 than the run's {} and {}, or its impulse sum is not finite",
                iv.collisions, iv.wall_collisions, c.collisions, c.wall_collisions
            ));
        }
        let overlap = self.max_overlap();
        if overlap > 1e-9 {
            return Err(format!(
                "spheres overlap by {overlap:.3e} of a contact distance"
            ));
        }
        Ok(())
    }

    fn edit_particles(
        &mut self,
        edit: &mut dyn FnMut(&mut Particles),
    ) -> Result<(), InvalidParameter> {
        self.sync_all();
        let before = self.particles.clone();
        edit(&mut self.particles);
        self.start_flights().inspect_err(|_| {
            self.particles = before;
            self.start_flights()
                .expect("the state before the edit was valid");
        })
    }

    fn set_gravity(&mut self, gravity: DVec3) -> Result<(), InvalidParameter> {
        refuse_gravity_along_gradient(&self.domain, gravity)?;
        // The flights so far are parabolas under the old gravity: ended here, new ones
        // start from this instant.
        self.sync_all();
        self.domain.gravity = gravity;
        self.start_flights()
            .expect("the state the engine is in was valid");
        Ok(())
    }
}

#[cfg(test)]
#[path = "engine_restore_tests.rs"]
mod restore_tests;
