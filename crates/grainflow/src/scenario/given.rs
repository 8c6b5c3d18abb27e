//! Spheres given one by one: a `kind = "list"` set, or a file read by a
//! `kind = "lammps_data"`, `kind = "lammps_dump"` or `kind = "csv"` set.
//!
//! All four become a list of [`GivenSphere`]s, placed by one rule: each centre must lie in
//! the box and its sphere between the walls, and must not overlap a sphere placed before it
//! (of this set or an earlier one), as for every other set. A file's sphere may lie up to
//! one period outside the box along a periodic axis (a sheared `final.data` holds the
//! tilted cell) and is wrapped into it. Errors of a list name the sphere's key
//! (`particles[0].spheres[3].pos`); errors of a file name the set's `file` key, the file
//! and the line.

use std::path::Path;

use glam::DVec3;

use super::laws::material_index;
use super::schema::SphereSpec;
use super::validate::vector;
use crate::error::{check_range, InvalidParameter, Range};
use crate::io::csv_particles::read_csv_particles;
use crate::io::dump_reader::read_lammps_dump;
use crate::io::lammps_data::{read_lammps_data, FileError};
use crate::material::Material;

/// Relative difference allowed between a data file's density and its material's (the
/// material's is used: in grainflow a density belongs to the material).
const DENSITY_TOLERANCE: f64 = 1e-6;

/// One sphere as given.
#[derive(Clone, Copy, Debug)]
pub(super) struct GivenSphere {
    /// Index in the list, or line of the file.
    pub at: usize,
    pub pos: DVec3,
    pub vel: DVec3,
    pub omega: DVec3,
    pub radius: f64,
    pub material: u16,
}

impl GivenSphere {
    /// The sphere on line `line` of a file: its centre, velocity and angular velocity
    /// `[pos, vel, omega]`, its diameter (checked) and material.
    fn read(
        origin: &Origin,
        set: &str,
        line: usize,
        [pos, vel, omega]: [DVec3; 3],
        diameter: f64,
        material: u16,
    ) -> Result<Self, InvalidParameter> {
        Ok(GivenSphere {
            at: line,
            pos,
            vel,
            omega,
            radius: check_diameter(origin, set, line, diameter)?,
            material,
        })
    }
}

/// Where a set's spheres came from, for the messages about them.
#[derive(Clone, Debug)]
pub(super) enum Origin {
    /// `kind = "list"`: key `set.spheres[j]`.
    List,
    /// A file (as written in the scenario): key `set.file`, value naming the line.
    File(String),
}

impl Origin {
    /// An error about sphere `at` of set `set`: `field` is the list key's last part
    /// (`pos`), `value` what was found.
    pub fn error(
        &self,
        set: &str,
        at: usize,
        field: &str,
        value: impl std::fmt::Display,
        allowed: impl Into<String>,
    ) -> InvalidParameter {
        match self {
            Origin::List => {
                InvalidParameter::new(format!("{set}.spheres[{at}].{field}"), value, allowed)
            }
            Origin::File(file) => InvalidParameter::new(
                format!("{set}.file"),
                format!("\"{file}\" line {at}: {value}"),
                allowed,
            ),
        }
    }

    /// Whether a centre may lie up to a period outside the box on periodic axes.
    pub fn wraps(&self) -> bool {
        matches!(self, Origin::File(_))
    }
}

/// The spheres of a `kind = "list"` set, checked.
pub(super) fn from_list(
    set: &str,
    spheres: &[SphereSpec],
    material: u16,
) -> Result<Vec<GivenSphere>, InvalidParameter> {
    if spheres.is_empty() {
        return Err(InvalidParameter::new(
            format!("{set}.spheres"),
            "[]",
            "must list at least one sphere",
        ));
    }
    spheres
        .iter()
        .enumerate()
        .map(|(j, s)| {
            let k = format!("{set}.spheres[{j}]");
            check_range(&format!("{k}.diameter"), s.diameter, Range::Positive)?;
            for (name, v) in [("vel", s.vel), ("omega", s.omega)] {
                if !v.is_finite() {
                    return Err(InvalidParameter::new(
                        format!("{k}.{name}"),
                        vector(v),
                        "must be finite",
                    ));
                }
            }
            Ok(GivenSphere {
                at: j,
                pos: s.pos,
                vel: s.vel,
                omega: s.omega,
                radius: 0.5 * s.diameter,
                material,
            })
        })
        .collect()
}

/// Reads `file` (relative to `base`) as text; the error names the set's `file` key.
fn read(set: &str, base: &Path, file: &str) -> Result<String, InvalidParameter> {
    let path = base.join(file);
    std::fs::read_to_string(&path).map_err(|e| {
        InvalidParameter::new(
            format!("{set}.file"),
            format!("\"{file}\""),
            format!(
                "cannot be read as {} ({e}): give a text file, its path relative to the \
                 scenario file",
                path.display()
            ),
        )
    })
}

fn file_error(set: &str, file: &str, e: FileError) -> InvalidParameter {
    let value = if e.line == 0 {
        format!("\"{file}\"")
    } else {
        format!("\"{file}\" line {}", e.line)
    };
    InvalidParameter::new(format!("{set}.file"), value, e.message)
}

fn check_diameter(origin: &Origin, set: &str, at: usize, d: f64) -> Result<f64, InvalidParameter> {
    if d > 0.0 {
        Ok(0.5 * d)
    } else {
        Err(origin.error(set, at, "diameter", format!("diameter {d}"), "must be > 0"))
    }
}

fn not_empty(set: &str, file: &str, n: usize) -> Result<(), InvalidParameter> {
    if n == 0 {
        Err(InvalidParameter::new(
            format!("{set}.file"),
            format!("\"{file}\""),
            "holds no sphere: a set needs at least one",
        ))
    } else {
        Ok(())
    }
}

/// The materials of a LAMMPS file's atom types, from the set's `types` (type t is
/// `types[t − 1]`).
struct AtomTypes<'a> {
    names: &'a [String],
    materials: Vec<u16>,
}

impl<'a> AtomTypes<'a> {
    fn of(
        set: &str,
        types: &'a [String],
        materials: &[Material],
    ) -> Result<Self, InvalidParameter> {
        if types.is_empty() {
            return Err(InvalidParameter::new(
                format!("{set}.types"),
                "[]",
                "name the material of each atom type: types = [\"type 1's material\", …]",
            ));
        }
        let materials = types
            .iter()
            .enumerate()
            .map(|(k, name)| material_index(materials, &format!("{set}.types[{k}]"), name))
            .collect::<Result<Vec<u16>, _>>()?;
        Ok(Self {
            names: types,
            materials,
        })
    }

    /// The material of atom type `atom_type`, of the atom on line `line`.
    fn material(
        &self,
        origin: &Origin,
        set: &str,
        line: usize,
        atom_type: u64,
    ) -> Result<u16, InvalidParameter> {
        usize::try_from(atom_type)
            .ok()
            .and_then(|t| t.checked_sub(1))
            .and_then(|t| self.materials.get(t))
            .copied()
            .ok_or_else(|| {
                origin.error(
                    set,
                    line,
                    "type",
                    format!("atom type {atom_type}"),
                    format!(
                        "unknown type: `types` names the materials of types 1 to {}",
                        self.names.len()
                    ),
                )
            })
    }
}

/// The spheres of a `kind = "lammps_data"` set, atom type t taking material `types[t − 1]`.
pub(super) fn from_lammps_data(
    set: &str,
    base: &Path,
    file: &str,
    types: &[String],
    materials: &[Material],
) -> Result<Vec<GivenSphere>, InvalidParameter> {
    let atom_types = AtomTypes::of(set, types, materials)?;
    let atoms = read_lammps_data(&read(set, base, file)?).map_err(|e| file_error(set, file, e))?;
    not_empty(set, file, atoms.len())?;
    let origin = Origin::File(file.to_string());
    atoms
        .iter()
        .map(|a| {
            let material = atom_types.material(&origin, set, a.line, a.atom_type)?;
            let m = &materials[usize::from(material)];
            if (a.density - m.density).abs() > DENSITY_TOLERANCE * m.density {
                return Err(origin.error(
                    set,
                    a.line,
                    "density",
                    format!("density {}", a.density),
                    format!(
                        "differs from the density {} of material \"{}\" (type {}): a sphere \
                         takes its material's density",
                        m.density, m.name, a.atom_type
                    ),
                ));
            }
            GivenSphere::read(
                &origin,
                set,
                a.line,
                [a.pos, a.vel, a.omega],
                a.diameter,
                material,
            )
        })
        .collect()
}

/// The spheres of a `kind = "lammps_dump"` set: the frame of time step `step` (the last
/// frame when `None`), atom type t taking material `types[t − 1]` and its density.
pub(super) fn from_lammps_dump(
    set: &str,
    base: &Path,
    file: &str,
    types: &[String],
    step: Option<u64>,
    materials: &[Material],
) -> Result<Vec<GivenSphere>, InvalidParameter> {
    let atom_types = AtomTypes::of(set, types, materials)?;
    let atoms =
        read_lammps_dump(&read(set, base, file)?, step).map_err(|e| file_error(set, file, e))?;
    not_empty(set, file, atoms.len())?;
    let origin = Origin::File(file.to_string());
    atoms
        .iter()
        .map(|a| {
            let material = atom_types.material(&origin, set, a.line, a.atom_type)?;
            GivenSphere::read(
                &origin,
                set,
                a.line,
                [a.pos, a.vel, a.omega],
                a.diameter,
                material,
            )
        })
        .collect()
}

/// The spheres of a `kind = "csv"` set, of material `material` or the file's `material`
/// column (exactly one of the two).
pub(super) fn from_csv(
    set: &str,
    base: &Path,
    file: &str,
    material: Option<&str>,
    materials: &[Material],
) -> Result<Vec<GivenSphere>, InvalidParameter> {
    let rows = read_csv_particles(&read(set, base, file)?).map_err(|e| file_error(set, file, e))?;
    not_empty(set, file, rows.len())?;
    let has_column = rows[0].material.is_some();
    let set_material = match (material, has_column) {
        (Some(name), false) => Some(material_index(materials, &format!("{set}.material"), name)?),
        (None, true) => None,
        (Some(name), true) => {
            return Err(InvalidParameter::new(
                format!("{set}.material"),
                format!("\"{name}\""),
                format!("\"{file}\" has a material column: give the material in one place"),
            ))
        }
        (None, false) => {
            return Err(InvalidParameter::new(
                format!("{set}.material"),
                "(missing)",
                format!("\"{file}\" has no material column: name the spheres' material"),
            ))
        }
    };
    let origin = Origin::File(file.to_string());
    rows.iter()
        .map(|r| {
            let material = match set_material {
                Some(m) => m,
                None => {
                    let name = r.material.as_deref().unwrap_or_default();
                    material_index(materials, "", name).map_err(|e| {
                        let value = format!("material {}", e.value);
                        origin.error(set, r.line, "material", value, e.allowed)
                    })?
                }
            };
            GivenSphere::read(
                &origin,
                set,
                r.line,
                [r.pos, r.vel, r.omega],
                r.diameter,
                material,
            )
        })
        .collect()
}
