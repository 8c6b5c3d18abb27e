//! Scenario → initial state: materials, laws, box, particle sets, settings, checks.
//!
//! Each engine checks and uses its own section: the soft engine `[[interactions]]`
//! (required), the hard engine `[hard]` with `[[hard.pairs]]`. The other engine's section is
//! accepted and ignored, unchecked beyond its keys and types, like `timestep = "auto"` for
//! the hard engine, so that one scenario can serve both engines.
//!
//! The particle sets are built in file order. Every random choice draws from ChaCha8
//! seeded with `run.seed`, set `i` using stream 2i for positions and diameters and stream
//! 2i + 1 for velocities, so that a set's spheres do not change when another set's
//! parameters do (as long as the spheres placed before it stay the same).

use super::diameter::DiameterSampler;
use super::given::{self, GivenSphere, Origin};
use super::grid::OverlapGrid;
use super::insert::{insert_random, InsertFailure, TRIES_PER_SPHERE};
use super::lattice::Lattice;
use super::schema::{
    CsvSet, EngineKind, LammpsDataSet, LammpsDumpSet, LatticeSet, ListSet, ParticleSetSpec,
    RandomSet, Region, ScenarioSpec, SetMotion,
};
use super::settings::{OutputSettings, RunSettings};
use super::validate::vector;
use super::velocity::VelocitySpec;
use super::{carried, flows, laws, timestep, validate, walls};
use crate::contact::PairTable;
use crate::domain::Domain;
use crate::error::{check_range, check_size, InvalidParameter, Range, MAX_SPHERES};
use crate::hard::config::HardConfig;
use crate::material::Material;
use crate::particles::Particles;
use crate::soft::SoftSettings;
use glam::DVec3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::Path;

/// Everything a run starts from.
#[derive(Clone, Debug)]
pub struct Built {
    /// The spheres, with initial positions and velocities (streaming profile included).
    pub particles: Particles,
    /// The box, walls, gravity and Lees–Edwards images.
    pub domain: Domain,
    /// The material table that `Particles::material` and walls index.
    pub materials: Vec<Material>,
    /// `[run]`.
    pub run: RunSettings,
    /// `[output]`.
    pub output: OutputSettings,
    /// What the chosen engine needs besides the state.
    pub engine: EngineSetup,
    /// `[[sources]]` and `[[sinks]]`.
    pub flows: crate::simulation::Flows,
    /// The file the scenario came from, for messages about it.
    pub source: std::path::PathBuf,
}

/// The chosen engine's own settings, checked.
#[derive(Clone, Debug)]
pub enum EngineSetup {
    /// Time-driven soft spheres.
    Soft {
        /// Contact law of every pair of materials (`[[interactions]]`).
        laws: PairTable,
        /// Time step and Verlet skin (the same as `run.timestep`, `run.skin`).
        settings: SoftSettings,
    },
    /// Event-driven hard spheres: `[hard]`, with the operator of every pair of materials
    /// resolved ([`HardConfig::operators`]).
    Hard(HardConfig),
}

/// A particle set checked and ready to place.
enum Placement {
    Lattice(Lattice, f64),
    Random(Region, u64, DiameterSampler),
    Given(Vec<GivenSphere>, Origin),
}

struct Set<'a> {
    key: String,
    /// The material of a lattice or random set (a given sphere names its own).
    material: u16,
    fixed: bool,
    /// The prescribed motion of a carried frozen set.
    motion: Option<SetMotion>,
    placement: Placement,
    velocity: Option<&'a VelocitySpec>,
    /// Whether the shear's streaming profile is added to the velocities: not for spheres
    /// read from a file, whose velocities are the lab-frame ones a run wrote.
    streaming: bool,
    /// Whether a sphere overlapping one placed before it is refused (all but file sets
    /// with `allow_overlaps = true`).
    refuse_overlaps: bool,
}

fn rng(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}

fn resolve<'a>(
    i: usize,
    spec: &'a ParticleSetSpec,
    materials: &[Material],
    domain: &Domain,
    base: &Path,
) -> Result<Set<'a>, InvalidParameter> {
    let key = format!("particles[{i}]");
    let sub = |k: &str| format!("{key}.{k}");
    let index = |name: &str| laws::material_index(materials, &sub("material"), name);
    let mut refuse_overlaps = true;
    let (material, placement, velocity, fixed, motion) = match spec {
        ParticleSetSpec::Lattice(LatticeSet {
            lattice,
            region,
            spacing,
            solid_fraction,
            diameter,
            material,
            velocity,
            fixed,
            motion,
        }) => {
            let d = check_range(&sub("diameter"), *diameter, Range::Positive)?;
            let region = validate::region(&key, *region, domain)?;
            let (spacing_key, given, a) = match (spacing, solid_fraction) {
                (Some(a), None) => (
                    "spacing",
                    *a,
                    check_range(&sub("spacing"), *a, Range::Positive)?,
                ),
                (None, Some(nu)) => {
                    let nu = check_range(&sub("solid_fraction"), *nu, Range::OpenClosed(0.0, 1.0))?;
                    (
                        "solid_fraction",
                        nu,
                        lattice.spacing_for_solid_fraction(d, nu),
                    )
                }
                (Some(a), Some(_)) => {
                    return Err(InvalidParameter::new(
                        sub("spacing"),
                        a,
                        "give exactly one of `spacing` and `solid_fraction`, not both",
                    ))
                }
                (None, None) => {
                    return Err(InvalidParameter::new(
                        sub("spacing"),
                        "(missing)",
                        "give exactly one of `spacing` and `solid_fraction`",
                    ))
                }
            };
            let size = region.hi - region.lo;
            let points = size
                .to_array()
                .iter()
                .map(|l| (l / a).round().max(1.0))
                .product::<f64>()
                * lattice.points_per_cell() as f64;
            check_size(&sub(spacing_key), points, MAX_SPHERES, "lattice points")?;
            let fitted = Lattice::fit(*lattice, &region, a);
            let nearest = lattice.nearest_distance(fitted.cell);
            if nearest < d * (1.0 - 1e-9) {
                return Err(InvalidParameter::new(
                    sub(spacing_key),
                    given,
                    format!(
                        "spheres of diameter {d} would overlap: the lattice fitted to the region \
                         has cell edges {:?} and neighbours {nearest} apart",
                        fitted.cell.to_array()
                    ),
                ));
            }
            (
                index(material)?,
                Placement::Lattice(fitted, d),
                Some(velocity),
                *fixed,
                *motion,
            )
        }
        ParticleSetSpec::Random(RandomSet {
            count,
            region,
            diameter,
            material,
            velocity,
            fixed,
            motion,
        }) => {
            if *count == 0 {
                return Err(InvalidParameter::new(sub("count"), 0, "must be ≥ 1"));
            }
            check_size(&sub("count"), *count as f64, MAX_SPHERES, "spheres")?;
            let sampler = diameter.sampler().map_err(|e| e.within(&sub("diameter")))?;
            let region = validate::region(&key, *region, domain)?;
            (
                index(material)?,
                Placement::Random(region, *count, sampler),
                Some(velocity),
                *fixed,
                *motion,
            )
        }
        ParticleSetSpec::List(ListSet {
            material,
            spheres,
            fixed,
            motion,
        }) => {
            let material = index(material)?;
            let spheres = given::from_list(&key, spheres, material)?;
            (
                material,
                Placement::Given(spheres, Origin::List),
                None,
                *fixed,
                *motion,
            )
        }
        ParticleSetSpec::LammpsData(LammpsDataSet {
            file,
            types,
            fixed,
            motion,
            allow_overlaps,
        }) => {
            refuse_overlaps = !allow_overlaps;
            let spheres = given::from_lammps_data(&key, base, file, types, materials)?;
            let origin = Origin::File(file.clone());
            (0, Placement::Given(spheres, origin), None, *fixed, *motion)
        }
        ParticleSetSpec::LammpsDump(LammpsDumpSet {
            file,
            types,
            timestep,
            fixed,
            motion,
            allow_overlaps,
        }) => {
            refuse_overlaps = !allow_overlaps;
            let spheres = given::from_lammps_dump(&key, base, file, types, *timestep, materials)?;
            let origin = Origin::File(file.clone());
            (0, Placement::Given(spheres, origin), None, *fixed, *motion)
        }
        ParticleSetSpec::Csv(CsvSet {
            file,
            material,
            fixed,
            motion,
            allow_overlaps,
        }) => {
            refuse_overlaps = !allow_overlaps;
            let spheres = given::from_csv(&key, base, file, material.as_deref(), materials)?;
            let origin = Origin::File(file.clone());
            (0, Placement::Given(spheres, origin), None, *fixed, *motion)
        }
    };
    if let Some(v) = velocity {
        v.validate().map_err(|e| e.within(&sub("velocity")))?;
    }
    if let Some(m) = &motion {
        carried::check(&key, m, fixed, velocity, domain)?;
    }
    let streaming = !matches!(&placement, Placement::Given(_, Origin::File(_)));
    Ok(Set {
        material,
        key,
        fixed,
        motion,
        placement,
        velocity,
        streaming,
        refuse_overlaps,
    })
}

/// Where the spheres of a set go: the particle state and the overlap grid, over a domain.
struct Target<'a> {
    domain: &'a Domain,
    grid: &'a mut OverlapGrid,
    particles: &'a mut Particles,
}

fn overlap(key: &str, x: DVec3) -> InvalidParameter {
    InvalidParameter::new(
        key,
        format!("sphere at {}", vector(x)),
        "overlaps a sphere placed before it",
    )
}

impl Set<'_> {
    /// Places set `i` (random choices from `seed`) and draws its velocities.
    fn place(
        &self,
        i: usize,
        seed: u64,
        materials: &[Material],
        t: &mut Target,
    ) -> Result<(), InvalidParameter> {
        let start = t.particles.len();
        let density = materials[self.material as usize].density;
        match &self.placement {
            Placement::Lattice(lattice, d) => self.place_lattice(lattice, 0.5 * d, density, t)?,
            Placement::Random(region, count, sampler) => {
                let mut rng = rng(seed, 2 * i as u64);
                self.place_random(region, *count, sampler, &mut rng, density, t)?
            }
            Placement::Given(spheres, origin) => self.place_given(spheres, origin, materials, t)?,
        }
        if let Some(spec) = self.velocity {
            let mut rng = rng(seed, 2 * i as u64 + 1);
            let v = spec.sample(&t.particles.mass[start..], &mut rng);
            t.particles.vel[start..].copy_from_slice(&v);
        }
        t.particles.fixed[start..].fill(self.fixed);
        if let Some(m) = &self.motion {
            carried::apply(&self.key, m, t.particles, start)?;
        }
        if self.streaming && t.domain.lees_edwards.is_some() && !self.fixed {
            for i in start..t.particles.len() {
                t.particles.vel[i] += t.domain.streaming_velocity(t.particles.pos[i]);
            }
        }
        Ok(())
    }

    fn place_lattice(
        &self,
        lattice: &Lattice,
        r: f64,
        density: f64,
        t: &mut Target,
    ) -> Result<(), InvalidParameter> {
        for x in lattice.points() {
            validate::inside_walls(&format!("{}.region", self.key), t.domain, x, r, false)?;
            if t.grid.overlaps(t.domain, x, r) {
                return Err(overlap(&self.key, x));
            }
            t.grid.insert(x, r);
            t.particles.push(x, DVec3::ZERO, r, density, self.material);
        }
        Ok(())
    }

    fn place_random(
        &self,
        region: &Region,
        count: u64,
        sampler: &DiameterSampler,
        rng: &mut ChaCha8Rng,
        density: f64,
        t: &mut Target,
    ) -> Result<(), InvalidParameter> {
        let key = &self.key;
        let diameters = (0..count)
            .map(|_| sampler.sample(rng))
            .collect::<Option<Vec<f64>>>()
            .ok_or_else(|| {
                InvalidParameter::new(
                    format!("{key}.diameter"),
                    "lognormal",
                    "draws keep falling outside [min, max]: widen the bounds",
                )
            })?;
        let placed =
            insert_random(t.domain, t.grid, region, diameters, rng).map_err(|f| match f {
                InsertFailure::TooLarge { diameter } => InvalidParameter::new(
                    format!("{key}.diameter"),
                    diameter,
                    "a sphere this large does not fit inside the region between the walls",
                ),
                InsertFailure::Full { placed } => InvalidParameter::new(
                    format!("{key}.count"),
                    count,
                    format!(
                        "only {placed} spheres could be placed ({TRIES_PER_SPHERE} random tries \
                     failed for the next): use a larger region or fewer spheres"
                    ),
                ),
            })?;
        for (x, r) in placed {
            t.particles.push(x, DVec3::ZERO, r, density, self.material);
        }
        Ok(())
    }

    fn place_given(
        &self,
        spheres: &[GivenSphere],
        origin: &Origin,
        materials: &[Material],
        t: &mut Target,
    ) -> Result<(), InvalidParameter> {
        let domain = t.domain;
        let l = domain.lengths();
        // A file's sphere may lie up to a period outside along a periodic axis.
        let slack = |a: usize| {
            if origin.wraps() && domain.periodic[a] {
                l[a]
            } else {
                0.0
            }
        };
        for s in spheres {
            let fail = |value: String, allowed: String| {
                origin.error(&self.key, s.at, "pos", value, allowed)
            };
            let inside = (0..3).all(|a| {
                s.pos[a] >= domain.lo[a] - slack(a) && s.pos[a] <= domain.hi[a] + slack(a)
            });
            if !inside || !s.pos.is_finite() {
                let within = if origin.wraps() {
                    " (on a periodic axis, within one period of it)"
                } else {
                    ""
                };
                return Err(fail(
                    vector(s.pos),
                    format!(
                        "must lie inside the box lo = {}, hi = {}{within}",
                        vector(domain.lo),
                        vector(domain.hi)
                    ),
                ));
            }
            let mut x = s.pos;
            let mut v = s.vel;
            domain.wrap(&mut x, &mut v);
            // A file's spheres that may overlap each other may press into a wall too.
            validate::inside_walls("", domain, x, s.radius, !self.refuse_overlaps)
                .map_err(|e| fail(e.value, e.allowed))?;
            if self.refuse_overlaps && t.grid.overlaps(domain, x, s.radius) {
                let e = overlap("", s.pos);
                return Err(fail(e.value, e.allowed));
            }
            t.grid.insert(x, s.radius);
            let density = materials[usize::from(s.material)].density;
            t.particles.push(x, v, s.radius, density, s.material);
            *t.particles.omega.last_mut().expect("just pushed") = s.omega;
        }
        Ok(())
    }
}

/// Largest diameter a set is expected to hold (sizes the overlap grid only).
fn nominal_diameter(set: &Set) -> f64 {
    match &set.placement {
        Placement::Lattice(_, d) => *d,
        Placement::Random(_, _, sampler) => sampler.nominal_max(),
        Placement::Given(spheres, _) => spheres.iter().map(|s| 2.0 * s.radius).fold(0.0, f64::max),
    }
}

/// Builds the initial state, reading particle files relative to `base`; error keys are
/// full paths.
pub fn build(spec: &ScenarioSpec, base: &Path) -> Result<Built, InvalidParameter> {
    validate::check_materials(&spec.materials)?;
    let materials = spec.materials.clone();
    let laws = match spec.run.engine {
        EngineKind::Soft => Some(laws::pair_table(&materials, &spec.interactions)?),
        EngineKind::Hard => None,
    };
    let mut domain = validate::domain(&spec.domain, &materials)?;
    walls::add(&spec.walls, base, &materials, &mut domain, spec.run.engine)?;
    if spec.particles.is_empty() {
        return Err(InvalidParameter::new(
            "particles",
            "[]",
            "at least one [[particles]] set is needed",
        ));
    }
    let sets = spec
        .particles
        .iter()
        .enumerate()
        .map(|(i, s)| resolve(i, s, &materials, &domain, base))
        .collect::<Result<Vec<_>, _>>()?;
    if let (EngineKind::Hard, Some(set)) = (spec.run.engine, sets.iter().find(|s| s.fixed)) {
        return Err(InvalidParameter::new(
            format!("{}.fixed", set.key),
            true,
            "frozen spheres need the soft engine (`run.engine = \"soft\"`); the event-driven \
             engine has no infinite-mass spheres",
        ));
    }
    let cell = sets.iter().map(nominal_diameter).fold(0.0, f64::max);
    let mut grid = OverlapGrid::new(&domain, cell);
    let mut particles = Particles::default();
    let mut target = Target {
        domain: &domain,
        grid: &mut grid,
        particles: &mut particles,
    };
    for (i, set) in sets.iter().enumerate() {
        set.place(i, spec.run.seed, &materials, &mut target)?;
    }
    let max_diameter = (2.0 * particles.max_radius()).max(flows::largest_diameter(&spec.sources)?);
    if let Some(laws) = &laws {
        timestep::check_impact_speed(&particles, &domain, laws, &materials)?;
    }
    let run = spec
        .run
        .settings(max_diameter, || {
            let laws = laws.as_ref().expect("only the soft engine has a time step");
            timestep::automatic(&particles, &domain, laws, &materials)
        })
        .map_err(|e| e.within("run"))?;
    let output = spec.output.settings(&run).map_err(|e| e.within("output"))?;
    let flows = flows::build(spec, &materials, &domain, &run)?;
    validate::periodic_lengths(&domain, max_diameter, run.skin)?;
    let engine = match laws {
        Some(laws) => {
            if !run.force_timestep {
                timestep::check(run.timestep, &particles, &domain, &laws, &materials)
                    .map_err(|e| e.within("run"))?;
            }
            let settings = SoftSettings {
                dt: run.timestep,
                skin: run.skin,
            };
            EngineSetup::Soft { laws, settings }
        }
        None => {
            let hard = &spec.hard;
            hard.validate().map_err(|e| e.within("hard"))?;
            super::settings::check_output_interval(
                "hard.sample_interval",
                hard.sample_interval,
                &run,
            )?;
            let operators = laws::operator_table(&materials, hard).map_err(|e| e.within("hard"))?;
            EngineSetup::Hard(HardConfig {
                operators: Some(operators),
                ..hard.clone()
            })
        }
    };
    Ok(Built {
        particles,
        domain,
        materials,
        run,
        output,
        engine,
        flows,
        source: std::path::PathBuf::new(),
    })
}
