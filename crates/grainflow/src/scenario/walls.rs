//! `[[walls]]` → [`Wall`]s added to the domain after its face planes, and [`Mesh`]es read
//! from STL files, with full key paths in the errors.

use super::laws::material_index;
use super::schema::{EngineKind, WallKind, WallSpec};
use super::validate::vector;
use crate::boundary::{stl, Cone, Cylinder, Mesh, Plane, Rectangle, Wall};
use crate::domain::Domain;
use crate::error::{check_range, InvalidParameter, Range};
use crate::material::Material;
use glam::DVec3;
use std::path::Path;

/// Walls may reach this fraction of the box's edge outside it (round-off in the file).
const BOX_TOLERANCE: f64 = 1e-9;

/// Builds every `[[walls]]` entry, appends it to `domain.walls` (a mesh to
/// `domain.meshes`) and reports its loads under its name (`Domain::reported_walls`, whose
/// loads list the walls and then the meshes). The event-driven engine takes only planes
/// whose geometry and surface velocity are fixed in time. Mesh files are read relative to
/// `base`, the scenario file's directory (an absolute path stays as it is).
pub fn add(
    specs: &[WallSpec],
    base: &Path,
    materials: &[Material],
    domain: &mut Domain,
    engine: EngineKind,
) -> Result<(), InvalidParameter> {
    let mut mesh_names = Vec::new();
    for (i, spec) in specs.iter().enumerate() {
        let key = format!("walls[{i}]");
        let name = match &spec.name {
            Some(name) => {
                let taken: Vec<_> = domain
                    .reported_walls
                    .iter()
                    .chain(&mesh_names)
                    .cloned()
                    .collect();
                checked_name(&key, name, &taken)?
            }
            None => format!("wall{i}"),
        };
        if spec.kind == WallKind::Mesh {
            let mesh = build_mesh(&key, spec, base, materials, domain)?;
            if engine == EngineKind::Hard {
                return Err(refused_by_hard_engine(&key, spec.kind));
            }
            mesh_names.push((domain.meshes.len(), name));
            domain.meshes.push(mesh);
            continue;
        }
        let wall = build(&key, spec, materials, domain)?;
        if engine == EngineKind::Hard {
            hard_engine_accepts(&key, spec, &wall)?;
        }
        domain.reported_walls.push((domain.walls.len(), name));
        domain.walls.push(wall);
    }
    let walls = domain.walls.len();
    domain
        .reported_walls
        .extend(mesh_names.into_iter().map(|(m, name)| (walls + m, name)));
    Ok(())
}

/// The keys of each type besides `type`, `name`, `material` and the motion.
fn geometry_keys(kind: WallKind) -> &'static [&'static str] {
    match kind {
        WallKind::Plane => &["point", "normal"],
        WallKind::Rectangle => &["centre", "normal", "edge", "half_lengths"],
        WallKind::Cylinder => &["point", "axis", "radius", "extent", "inside"],
        WallKind::Cone => &["point", "axis", "radii", "extent"],
        WallKind::Mesh => &["file", "scale", "translate"],
    }
}

fn type_name(kind: WallKind) -> &'static str {
    match kind {
        WallKind::Plane => "plane",
        WallKind::Rectangle => "rectangle",
        WallKind::Cylinder => "cylinder",
        WallKind::Cone => "cone",
        WallKind::Mesh => "mesh",
    }
}

/// Which geometry keys `spec` gives.
fn given_keys(spec: &WallSpec) -> Vec<&'static str> {
    let given = [
        ("point", spec.point.is_some()),
        ("normal", spec.normal.is_some()),
        ("centre", spec.centre.is_some()),
        ("edge", spec.edge.is_some()),
        ("half_lengths", spec.half_lengths.is_some()),
        ("axis", spec.axis.is_some()),
        ("radius", spec.radius.is_some()),
        ("radii", spec.radii.is_some()),
        ("extent", spec.extent.is_some()),
        ("inside", spec.inside.is_some()),
        ("file", spec.file.is_some()),
        ("scale", spec.scale.is_some()),
        ("translate", spec.translate.is_some()),
    ];
    given.iter().filter(|(_, g)| *g).map(|(k, _)| *k).collect()
}

/// Refuses a geometry key that `spec`'s type does not take.
fn only_own_keys(key: &str, spec: &WallSpec) -> Result<(), InvalidParameter> {
    let allowed = geometry_keys(spec.kind);
    if let Some(extra) = given_keys(spec).into_iter().find(|k| !allowed.contains(k)) {
        return Err(InvalidParameter::new(
            format!("{key}.{extra}"),
            "(given)",
            format!(
                "a {} takes the keys {} (with name, material, velocity, angular_velocity, pivot)",
                type_name(spec.kind),
                allowed.join(", ")
            ),
        ));
    }
    Ok(())
}

/// A `type = "mesh"` entry: the STL file's triangles, scaled by `scale` and shifted by
/// `translate`, every vertex inside the box (the cell grid).
fn build_mesh(
    key: &str,
    spec: &WallSpec,
    base: &Path,
    materials: &[Material],
    domain: &Domain,
) -> Result<Mesh, InvalidParameter> {
    let sub = |k: &str| format!("{key}.{k}");
    only_own_keys(key, spec)?;
    let material = material_index(materials, &sub("material"), &spec.material)?;
    let file = spec.file.as_ref().ok_or_else(|| {
        InvalidParameter::new(sub("file"), "(missing)", "a mesh needs `file`, an STL file")
    })?;
    let scale = check_range(&sub("scale"), spec.scale.unwrap_or(1.0), Range::Positive)?;
    let translate = finite(&sub("translate"), spec.translate.unwrap_or(DVec3::ZERO))?;
    let facets = stl::read(&base.join(file)).map_err(|e| {
        InvalidParameter::new(
            sub("file"),
            format!("\"{}\"", file.display()),
            e.to_string(),
        )
    })?;
    let facets: Vec<[DVec3; 3]> = facets
        .into_iter()
        .map(|t| t.map(|v| scale * v + translate))
        .collect();
    let (lo, hi) = (domain.lo, domain.hi);
    let tol = BOX_TOLERANCE * domain.lengths().max_element();
    let outside = facets.iter().enumerate().find_map(|(f, t)| {
        t.iter()
            .find(|v| (0..3).any(|a| v[a] < lo[a] - tol || v[a] > hi[a] + tol))
            .map(|v| (f, *v))
    });
    if let Some((f, v)) = outside {
        return Err(InvalidParameter::new(
            sub("file"),
            format!("\"{}\"", file.display()),
            format!(
                "facet {f} has the vertex {} (after scale and translate) outside the box lo = {}, \
                 hi = {}; the box is the cell grid, every vertex must lie in it",
                vector(v),
                vector(lo),
                vector(hi)
            ),
        ));
    }
    if domain.lees_edwards.is_some() {
        return Err(InvalidParameter::new(
            sub("type"),
            "\"mesh\"",
            "meshes are not supported with Lees–Edwards shear ([domain.shear])",
        ));
    }
    let mut mesh = Mesh::new(facets, material);
    mesh.velocity = finite(&sub("velocity"), spec.velocity)?;
    mesh.angular_velocity = finite(&sub("angular_velocity"), spec.angular_velocity)?;
    if let Some(pivot) = spec.pivot {
        mesh.pivot = finite(&sub("pivot"), pivot)?;
    }
    Ok(mesh)
}

fn build(
    key: &str,
    spec: &WallSpec,
    materials: &[Material],
    domain: &Domain,
) -> Result<Wall, InvalidParameter> {
    let sub = |k: &str| format!("{key}.{k}");
    only_own_keys(key, spec)?;
    let material = material_index(materials, &sub("material"), &spec.material)?;
    let required = |k: &str, v: Option<DVec3>| {
        let v = v.ok_or_else(|| {
            InvalidParameter::new(
                sub(k),
                "(missing)",
                format!("a {} needs `{k}`", type_name(spec.kind)),
            )
        })?;
        finite(&sub(k), v)
    };
    let direction = |k: &str, v: Option<DVec3>| {
        let v = required(k, v)?;
        if v.length() == 0.0 {
            return Err(InvalidParameter::new(
                sub(k),
                vector(v),
                "must be a non-zero direction",
            ));
        }
        Ok(v.normalize())
    };
    let pair = |k: &str, v: Option<[f64; 2]>| {
        v.ok_or_else(|| {
            InvalidParameter::new(
                sub(k),
                "(missing)",
                format!("a {} needs `{k}`", type_name(spec.kind)),
            )
        })
    };
    let extent = |v: [f64; 2]| {
        if !(v[0].is_finite() && v[1].is_finite() && v[0] < v[1]) {
            return Err(InvalidParameter::new(
                sub("extent"),
                format!("[{}, {}]", v[0], v[1]),
                "must be two finite axial coordinates [s0, s1] with s0 < s1",
            ));
        }
        Ok((v[0], v[1]))
    };
    let velocity = finite(&sub("velocity"), spec.velocity)?;
    let angular_velocity = finite(&sub("angular_velocity"), spec.angular_velocity)?;
    let pivot = spec.pivot.map(|p| finite(&sub("pivot"), p)).transpose()?;
    let (mut wall, anchor) = match spec.kind {
        WallKind::Plane => {
            let point = required("point", spec.point)?;
            let normal = direction("normal", spec.normal)?;
            (Wall::Plane(Plane::new(point, normal, material)), point)
        }
        WallKind::Rectangle => {
            let centre = required("centre", spec.centre)?;
            let normal = direction("normal", spec.normal)?;
            let edge = direction("edge", spec.edge)?;
            if edge.cross(normal).length() < 1e-6 {
                return Err(InvalidParameter::new(
                    sub("edge"),
                    vector(edge),
                    "must not be parallel to `normal`: it is a direction in the rectangle",
                ));
            }
            let h = pair("half_lengths", spec.half_lengths)?;
            for (j, v) in h.iter().enumerate() {
                check_range(&sub(&format!("half_lengths[{j}]")), *v, Range::Positive)?;
            }
            let w = Rectangle::new(centre, normal, edge, h[0], h[1], material);
            (Wall::Rectangle(w), centre)
        }
        WallKind::Cylinder => {
            let point = required("point", spec.point)?;
            let axis = direction("axis", spec.axis)?;
            let radius = spec.radius.ok_or_else(|| {
                InvalidParameter::new(sub("radius"), "(missing)", "a cylinder needs `radius`")
            })?;
            let radius = check_range(&sub("radius"), radius, Range::Positive)?;
            let ext = spec.extent.map(extent).transpose()?;
            let inside = spec.inside.unwrap_or(true);
            let middle = ext.map_or(0.0, |(s0, s1)| 0.5 * (s0 + s1));
            let w = Cylinder::new(point, axis, radius, ext, inside, material);
            (Wall::Cylinder(w), point + middle * axis)
        }
        WallKind::Cone => {
            let point = required("point", spec.point)?;
            let axis = direction("axis", spec.axis)?;
            let radii = pair("radii", spec.radii)?;
            for (j, v) in radii.iter().enumerate() {
                check_range(&sub(&format!("radii[{j}]")), *v, Range::NonNegative)?;
            }
            if radii[0] == 0.0 && radii[1] == 0.0 {
                return Err(InvalidParameter::new(
                    sub("radii"),
                    "[0, 0]",
                    "at least one radius must be > 0",
                ));
            }
            let (s0, s1) = extent(pair("extent", spec.extent)?)?;
            let w = Cone::new(point, axis, (radii[0], radii[1]), (s0, s1), material);
            (Wall::Cone(w), point + 0.5 * (s0 + s1) * axis)
        }
        WallKind::Mesh => unreachable!("meshes are built by build_mesh"),
    };
    set_motion(&mut wall, velocity, angular_velocity, pivot);
    inside_box(key, spec, &wall, anchor, domain)?;
    Ok(wall)
}

/// Gives the wall its rigid motion (the pivot defaults to the one its constructor chose).
fn set_motion(wall: &mut Wall, velocity: DVec3, angular_velocity: DVec3, pivot: Option<DVec3>) {
    let (u, w, a) = match wall {
        Wall::Plane(p) => (&mut p.velocity, &mut p.angular_velocity, &mut p.pivot),
        Wall::Rectangle(r) => (&mut r.velocity, &mut r.angular_velocity, &mut r.pivot),
        Wall::Cylinder(c) => (&mut c.velocity, &mut c.angular_velocity, &mut c.pivot),
        Wall::Cone(c) => (&mut c.velocity, &mut c.angular_velocity, &mut c.pivot),
    };
    *u = velocity;
    *w = angular_velocity;
    if let Some(pivot) = pivot {
        *a = pivot;
    }
}

/// The cell grid is the box, so a wall must be in it: a plane must leave some of the box
/// on its spheres' side; a rectangle's centre, or the middle of a cylinder's or cone's
/// axis (its `point` when infinite), must lie in the box.
fn inside_box(
    key: &str,
    spec: &WallSpec,
    wall: &Wall,
    anchor: DVec3,
    domain: &Domain,
) -> Result<(), InvalidParameter> {
    let (lo, hi) = (domain.lo, domain.hi);
    let tol = BOX_TOLERANCE * domain.lengths().max_element();
    let box_text = format!("the box lo = {}, hi = {}", vector(lo), vector(hi));
    if let Wall::Plane(p) = wall {
        let corners = (0..8).map(|c| {
            DVec3::new(
                if c & 1 == 0 { lo.x } else { hi.x },
                if c & 2 == 0 { lo.y } else { hi.y },
                if c & 4 == 0 { lo.z } else { hi.z },
            )
        });
        let reach = corners
            .map(|x| (x - p.point).dot(p.normal))
            .fold(f64::NEG_INFINITY, f64::max);
        if reach <= tol {
            return Err(InvalidParameter::new(
                format!("{key}.point"),
                vector(p.point),
                format!(
                    "the plane with normal {} leaves none of {box_text} on its spheres' side",
                    vector(p.normal)
                ),
            ));
        }
        return Ok(());
    }
    let inside = (0..3).all(|a| anchor[a] >= lo[a] - tol && anchor[a] <= hi[a] + tol);
    if !inside {
        let k = if spec.kind == WallKind::Rectangle {
            "centre"
        } else {
            "point"
        };
        return Err(InvalidParameter::new(
            format!("{key}.{k}"),
            vector(anchor),
            format!(
                "the {} must lie in {box_text} (its centre, or the middle of its axis); \
                 the box is the cell grid, walls keep spheres inside it",
                type_name(spec.kind)
            ),
        ));
    }
    Ok(())
}

/// The event-driven engine predicts wall contacts for planes fixed in time only.
fn hard_engine_accepts(key: &str, spec: &WallSpec, wall: &Wall) -> Result<(), InvalidParameter> {
    let Wall::Plane(p) = wall else {
        return Err(refused_by_hard_engine(key, spec.kind));
    };
    if p.angular_velocity != DVec3::ZERO {
        return Err(InvalidParameter::new(
            format!("{key}.angular_velocity"),
            vector(p.angular_velocity),
            "the event-driven engine takes walls fixed in time only: a plane may slide \
             along itself but not turn",
        ));
    }
    if !p.keeps_its_place() {
        return Err(InvalidParameter::new(
            format!("{key}.velocity"),
            vector(p.velocity),
            format!(
                "the event-driven engine takes walls fixed in time only: the velocity must \
                 lie in the plane (normal {})",
                vector(p.normal)
            ),
        ));
    }
    Ok(())
}

fn refused_by_hard_engine(key: &str, kind: WallKind) -> InvalidParameter {
    InvalidParameter::new(
        format!("{key}.type"),
        format!("\"{}\"", type_name(kind)),
        "the event-driven engine (`run.engine = \"hard\"`) takes plane walls only",
    )
}

/// A wall name: letters, digits and `_`, unique.
/// `name` at `key` if it can prefix thermo columns and is not in `taken` (the walls',
/// sources' and sinks' names before it).
pub(super) fn checked_name(
    key: &str,
    name: &str,
    taken: &[(usize, String)],
) -> Result<String, InvalidParameter> {
    let ok = !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !ok {
        return Err(InvalidParameter::new(
            format!("{key}.name"),
            format!("\"{name}\""),
            "must be letters, digits and `_` (it prefixes thermo column names)",
        ));
    }
    if taken.iter().any(|(_, n)| n == name) {
        return Err(InvalidParameter::new(
            format!("{key}.name"),
            format!("\"{name}\""),
            "is the name of an earlier wall, source or sink",
        ));
    }
    Ok(name.to_string())
}

fn finite(key: &str, v: DVec3) -> Result<DVec3, InvalidParameter> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(InvalidParameter::new(key, vector(v), "must be finite"))
    }
}
