//! `[[sources]]` and `[[sinks]]` → the [`Flows`] of a simulation, with full key paths in
//! the errors: a region inside the box, a positive finite rate, spheres that fit their
//! region, names that prefix thermo columns. The soft engine only.

use super::laws::material_index;
use super::schema::{CylinderRegion, EngineKind, Region, ScenarioSpec, SinkSpec, SourceSpec};
use super::settings::RunSettings;
use super::validate::{self, vector};
use super::walls::checked_name;
use crate::domain::Domain;
use crate::error::{check_range, InvalidParameter, Range};
use crate::material::Material;
use crate::simulation::{Cadence, Flows, Rate, Shape, Sink, Sizes, Source};

/// Sources and sinks act every this many time steps unless `interval` says otherwise.
pub const DEFAULT_INTERVAL_STEPS: f64 = 100.0;

/// Regions may poke out of the box by this fraction of its edge (round-off in the file).
const BOX_TOLERANCE: f64 = 1e-9;

/// The largest diameter the sources insert (0 without sources), their diameters checked.
pub fn largest_diameter(sources: &[SourceSpec]) -> Result<f64, InvalidParameter> {
    sources.iter().enumerate().try_fold(0.0, |largest, (i, s)| {
        let sampler = s
            .diameter
            .sampler()
            .map_err(|e| e.within(&format!("sources[{i}].diameter")))?;
        Ok(f64::max(largest, sampler.nominal_max()))
    })
}

/// The region of a source or sink at `key`: exactly one of `region` and `cylinder`, inside
/// the box.
fn shape(
    key: &str,
    region: Option<Region>,
    cylinder: Option<CylinderRegion>,
    domain: &Domain,
) -> Result<Shape, InvalidParameter> {
    match (region, cylinder) {
        (Some(r), None) => {
            let r = validate::region(key, Some(r), domain)?;
            Ok(Shape::Box { lo: r.lo, hi: r.hi })
        }
        (None, Some(c)) => {
            let sub = |k: &str| format!("{key}.cylinder.{k}");
            let finite = c.point.is_finite() && c.axis.is_finite();
            if !finite || c.axis.length_squared() == 0.0 {
                return Err(InvalidParameter::new(
                    sub("axis"),
                    format!("point = {}, axis = {}", vector(c.point), vector(c.axis)),
                    "must be finite, the axis of nonzero length",
                ));
            }
            let radius = check_range(&sub("radius"), c.radius, Range::Positive)?;
            let [e0, e1] = c.extent;
            if !(e0.is_finite() && e1.is_finite() && e1 > e0) {
                return Err(InvalidParameter::new(
                    sub("extent"),
                    format!("[{e0}, {e1}]"),
                    "must be finite and increasing",
                ));
            }
            let shape = Shape::Cylinder {
                point: c.point,
                axis: c.axis.normalize(),
                radius,
                extent: (e0, e1),
            };
            let (lo, hi) = shape.bounds();
            let tol = BOX_TOLERANCE * domain.lengths().max_element();
            let inside = (0..3).all(|a| lo[a] >= domain.lo[a] - tol && hi[a] <= domain.hi[a] + tol);
            if !inside {
                return Err(InvalidParameter::new(
                    format!("{key}.cylinder"),
                    format!("bounding box lo = {}, hi = {}", vector(lo), vector(hi)),
                    format!(
                        "must lie inside the box lo = {}, hi = {}",
                        vector(domain.lo),
                        vector(domain.hi)
                    ),
                ));
            }
            Ok(shape)
        }
        (Some(_), Some(_)) => Err(InvalidParameter::new(
            format!("{key}.cylinder"),
            "given with `region`",
            "give exactly one of `region` (a box) and `cylinder`, not both",
        )),
        (None, None) => Err(InvalidParameter::new(
            format!("{key}.region"),
            "(missing)",
            "give exactly one of `region` (a box) and `cylinder`",
        )),
    }
}

/// The cadence of an entry at `key`: every `interval` (default
/// [`DEFAULT_INTERVAL_STEPS`] time steps) from time 0.
fn cadence(
    key: &str,
    interval: Option<f64>,
    run: &RunSettings,
) -> Result<Cadence, InvalidParameter> {
    let interval = match interval {
        Some(t) => check_range(&format!("{key}.interval"), t, Range::Positive)?,
        None => DEFAULT_INTERVAL_STEPS * run.timestep,
    };
    Ok(Cadence::new(0.0, interval))
}

fn source(
    (key, index, name): (&str, usize, String),
    spec: &SourceSpec,
    materials: &[Material],
    domain: &Domain,
    run: &RunSettings,
) -> Result<Source, InvalidParameter> {
    let sub = |k: &str| format!("{key}.{k}");
    let shape = shape(key, spec.region, spec.cylinder, domain)?;
    let rate = match (spec.rate, spec.mass_rate) {
        (Some(r), None) => Rate::Count(check_range(&sub("rate"), r, Range::Positive)?),
        (None, Some(r)) => Rate::Mass(check_range(&sub("mass_rate"), r, Range::Positive)?),
        (Some(r), Some(_)) => {
            return Err(InvalidParameter::new(
                sub("rate"),
                r,
                "give exactly one of `rate` (spheres per unit time) and `mass_rate`, not both",
            ))
        }
        (None, None) => {
            return Err(InvalidParameter::new(
                sub("rate"),
                "(missing)",
                "give exactly one of `rate` (spheres per unit time) and `mass_rate`",
            ))
        }
    };
    let largest = spec
        .diameter
        .sampler()
        .map_err(|e| e.within(&sub("diameter")))?
        .nominal_max();
    if !shape.fits(0.5 * largest) {
        let (lo, hi) = shape.bounds();
        return Err(InvalidParameter::new(
            sub("diameter"),
            largest,
            format!(
                "a sphere this large does not fit inside the region (bounding box lo = {}, \
                 hi = {})",
                vector(lo),
                vector(hi)
            ),
        ));
    }
    let material = material_index(materials, &sub("material"), &spec.material)?;
    if !spec.velocity.is_finite() {
        return Err(InvalidParameter::new(
            sub("velocity"),
            vector(spec.velocity),
            "must be finite",
        ));
    }
    if spec.total == Some(0) {
        return Err(InvalidParameter::new(sub("total"), 0, "must be ≥ 1"));
    }
    Ok(Source::new(
        name,
        shape,
        rate,
        Sizes::from(&spec.diameter),
        (material, materials[usize::from(material)].density),
        spec.velocity,
        spec.total,
        cadence(key, spec.interval, run)?,
        (run.seed, index),
    ))
}

fn sink(
    (key, name): (&str, String),
    spec: &SinkSpec,
    domain: &Domain,
    run: &RunSettings,
) -> Result<Sink, InvalidParameter> {
    let shape = shape(key, spec.region, spec.cylinder, domain)?;
    Ok(Sink::new(name, shape, cadence(key, spec.interval, run)?))
}

/// The sources and sinks of `spec` over `domain` (its walls and their names in place).
pub fn build(
    spec: &ScenarioSpec,
    materials: &[Material],
    domain: &Domain,
    run: &RunSettings,
) -> Result<Flows, InvalidParameter> {
    if spec.run.engine == EngineKind::Hard {
        let key = match (spec.sources.is_empty(), spec.sinks.is_empty()) {
            (false, _) => "sources",
            (true, false) => "sinks",
            (true, true) => return Ok(Flows::default()),
        };
        return Err(InvalidParameter::new(
            key,
            "(given)",
            "sources and sinks need the soft engine (`run.engine = \"soft\"`); the \
             event-driven engine does not insert or remove spheres",
        ));
    }
    let mut taken = domain.reported_walls.clone();
    let mut name = |key: &str, given: &Option<String>, default: String| {
        let name = match given {
            Some(n) => checked_name(key, n, &taken)?,
            None => default,
        };
        taken.push((usize::MAX, name.clone()));
        Ok::<_, InvalidParameter>(name)
    };
    let mut flows = Flows::default();
    for (i, s) in spec.sources.iter().enumerate() {
        let key = format!("sources[{i}]");
        let named = name(&key, &s.name, format!("source{i}"))?;
        flows
            .sources
            .push(source((&key, i, named), s, materials, domain, run)?);
    }
    for (i, s) in spec.sinks.iter().enumerate() {
        let key = format!("sinks[{i}]");
        let named = name(&key, &s.name, format!("sink{i}"))?;
        flows.sinks.push(sink((&key, named), s, domain, run)?);
    }
    Ok(flows)
}
