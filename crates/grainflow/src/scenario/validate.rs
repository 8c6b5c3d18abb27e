//! Checks of `[[materials]]`, `[domain]` and regions, with full key paths in the errors.

use super::laws::material_index;
use super::schema::{DomainSpec, Region};
use crate::domain::{Domain, LeesEdwards};
use crate::error::{check_range, InvalidParameter, Range};
use crate::material::Material;
use glam::DVec3;

/// Regions may poke out of the box by this fraction of its edge (round-off in the file).
const REGION_TOLERANCE: f64 = 1e-9;

/// Neighbour cells need each periodic length to hold this many interaction ranges.
pub const PERIODIC_CELLS: f64 = 3.0;

/// Checks every material: density > 0, Young's modulus > 0, 0 ≤ ν < 0.5, unique names.
pub fn check_materials(materials: &[Material]) -> Result<(), InvalidParameter> {
    if materials.is_empty() {
        return Err(InvalidParameter::new(
            "materials",
            "[]",
            "at least one material is needed",
        ));
    }
    for (i, m) in materials.iter().enumerate() {
        let key = |k: &str| format!("materials[{i}].{k}");
        if materials[..i].iter().any(|o| o.name == m.name) {
            return Err(InvalidParameter::new(
                key("name"),
                format!("\"{}\"", m.name),
                "is used by an earlier material",
            ));
        }
        check_range(&key("density"), m.density, Range::Positive)?;
        if let Some(e) = m.youngs_modulus {
            check_range(&key("youngs_modulus"), e, Range::Positive)?;
        }
        if let Some(nu) = m.poisson_ratio {
            check_range(&key("poisson_ratio"), nu, Range::ClosedOpen(0.0, 0.5))?;
        }
    }
    Ok(())
}

/// A vector as a scenario file writes it.
pub(super) fn vector(v: DVec3) -> String {
    use crate::io::number::Exact;
    format!("[{}, {}, {}]", Exact(v.x), Exact(v.y), Exact(v.z))
}

/// The box, walls, gravity and shear of `[domain]` (keys are full paths).
pub fn domain(spec: &DomainSpec, materials: &[Material]) -> Result<Domain, InvalidParameter> {
    let finite = spec.lo.is_finite() && spec.hi.is_finite();
    if !finite || (0..3).any(|a| spec.hi[a] <= spec.lo[a]) {
        return Err(InvalidParameter::new(
            "domain.hi",
            vector(spec.hi),
            format!(
                "must be finite and above `domain.lo` = {} on every axis",
                vector(spec.lo)
            ),
        ));
    }
    if !spec.gravity.is_finite() {
        return Err(InvalidParameter::new(
            "domain.gravity",
            vector(spec.gravity),
            "must be finite",
        ));
    }
    let wall_material = match (&spec.wall_material, spec.periodic.iter().all(|p| *p)) {
        (Some(name), _) => material_index(materials, "domain.wall_material", name)?,
        (None, true) => 0,
        (None, false) => {
            return Err(InvalidParameter::new(
                "domain.wall_material",
                "(missing)",
                format!(
                    "the box has walls (periodic = {:?}); name their material",
                    spec.periodic
                ),
            ))
        }
    };
    let mut domain = Domain::new(spec.lo, spec.hi, spec.periodic, wall_material);
    domain.gravity = spec.gravity;
    if let Some(shear) = &spec.shear {
        if !shear.rate.is_finite() {
            return Err(InvalidParameter::new(
                "domain.shear.rate",
                shear.rate,
                "must be finite",
            ));
        }
        if !(spec.periodic[0] && spec.periodic[1]) {
            return Err(InvalidParameter::new(
                "domain.shear",
                format!("periodic = {:?}", spec.periodic),
                "simple shear (flow x, gradient y) needs x and y periodic",
            ));
        }
        domain.lees_edwards = Some(LeesEdwards {
            shear_rate: shear.rate,
            offset: 0.0,
        });
    }
    Ok(domain)
}

/// Each periodic length must be ≥ 3 × (largest diameter + skin), so that the neighbour
/// cells of both engines see every contact once.
pub fn periodic_lengths(
    domain: &Domain,
    max_diameter: f64,
    skin: f64,
) -> Result<(), InvalidParameter> {
    let need = PERIODIC_CELLS * (max_diameter + skin);
    let l = domain.lengths();
    for axis in 0..3 {
        if domain.periodic[axis] && l[axis] < need {
            return Err(InvalidParameter::new(
                "domain.hi",
                vector(domain.hi),
                format!(
                    "the periodic length along {} is {}; it must be ≥ 3 × (largest diameter {} + skin {}) = {}",
                    ["x", "y", "z"][axis],
                    l[axis],
                    max_diameter,
                    skin,
                    need
                ),
            ));
        }
    }
    Ok(())
}

/// A set's region (default: the whole box), checked to lie inside the box; `key` is the
/// set's path.
pub fn region(
    key: &str,
    region: Option<Region>,
    domain: &Domain,
) -> Result<Region, InvalidParameter> {
    let Some(r) = region else {
        return Ok(Region {
            lo: domain.lo,
            hi: domain.hi,
        });
    };
    let tol = REGION_TOLERANCE * domain.lengths().max_element();
    let ordered = (0..3).all(|a| r.hi[a] > r.lo[a]) && r.lo.is_finite() && r.hi.is_finite();
    if !ordered {
        return Err(InvalidParameter::new(
            format!("{key}.region"),
            format!("lo = {}, hi = {}", vector(r.lo), vector(r.hi)),
            "must be finite with hi above lo on every axis",
        ));
    }
    let inside = (0..3).all(|a| r.lo[a] >= domain.lo[a] - tol && r.hi[a] <= domain.hi[a] + tol);
    if !inside {
        return Err(InvalidParameter::new(
            format!("{key}.region"),
            format!("lo = {}, hi = {}", vector(r.lo), vector(r.hi)),
            format!(
                "must lie inside the box lo = {}, hi = {}",
                vector(domain.lo),
                vector(domain.hi)
            ),
        ));
    }
    Ok(r)
}

/// Refuses a sphere that crosses a wall; `key` names the sphere or its set. With
/// `pressed` a sphere may overlap a wall as long as its centre lies on the spheres' side
/// (a soft run's state, whose spheres press into the walls they rest on).
pub fn inside_walls(
    key: &str,
    domain: &Domain,
    x: DVec3,
    radius: f64,
    pressed: bool,
) -> Result<(), InvalidParameter> {
    let (what, rule) = if pressed {
        ("its centre lies on or past", "the centres")
    } else {
        ("crosses", "spheres")
    };
    for wall in &domain.walls {
        let gap = wall.gap(x);
        let refused = if pressed {
            gap <= 0.0
        } else {
            gap < radius * (1.0 - REGION_TOLERANCE)
        };
        if refused {
            return Err(InvalidParameter::new(
                key,
                format!("sphere at {} of diameter {}", vector(x), 2.0 * radius),
                format!(
                    "{what} the wall at {wall}; {rule} must lie inside the box, on the \
                     spheres' side of every wall"
                ),
            ));
        }
    }
    Ok(())
}
