//! LAMMPS data files (`atom_style sphere`): `final.data` out, `kind = "lammps_data"` in.
//!
//! LAMMPS (and LIGGGHTS) start a run from a data file with `read_data`; grainflow writes
//! one with every checkpoint of a run (the last at its end), `final.data`, and reads one as a `[[particles]]` set.
//! Layout, per the LAMMPS `read_data` documentation for `atom_style sphere`:
//!
//! ```text
//! LAMMPS data file from grainflow (atom_style sphere), time 2.5
//!
//! 2 atoms
//! 1 atom types
//! # type 1 = material "grain"
//!
//! 0 10 xlo xhi
//! 0 10 ylo yhi
//! 0 10 zlo zhi
//! 1.25 0 0 xy xz yz                 (only for a Lees–Edwards box)
//!
//! Atoms # sphere
//!
//! 1 1 1 1.909859317102744 0.5 0.5 0.5 0 0 0
//! …
//!
//! Velocities
//!
//! 1 0.1 0 0 0 0 0
//! …
//! ```
//!
//! An Atoms line is `id type diameter density x y z ix iy iz`, a Velocities line
//! `id vx vy vz wx wy wz` (w the angular velocity). Ids are 1-based and `type` is the
//! material index plus one, as in the dumps ([`crate::io::dump`]); the density is the
//! sphere's material's. A sheared box is written as LAMMPS' triclinic cell: `xlo xhi` …
//! are the rectangle and `xy xz yz` the tilt of [`crate::io::cell::cell_edges`] (the
//! Lees–Edwards offset reduced to [−L_x/2, L_x/2]), the positions shifted by whole
//! periods into that cell ([`crate::io::cell::into_cell`]). Image flags are written 0.
//! Numbers are written with the shortest digits that parse back to the same bits, so
//! reading the file back gives the state exactly. Frozen spheres and contact histories
//! have no place in the format and are not written.
//!
//! Reading ([`read_lammps_data`]) takes the Atoms section (7 columns, or 10 with image
//! flags, which are ignored: a position is taken as it is) and the optional Velocities
//! section (an atom it does not list stays at rest); the header's atom count must match the
//! Atoms lines. Everything else (the
//! box, Masses, other sections) is skipped: the box of a scenario is its `[domain]`.

use std::collections::HashMap;
use std::path::Path;

use glam::DVec3;

use crate::domain::Domain;
use crate::error::{check_size, Result, MAX_SPHERES};
use crate::io::atomic::write_atomic_with;
use crate::io::cell::{cell_edges, into_cell};
use crate::io::number::Exact;
use crate::material::Material;
use crate::particles::Particles;

/// Name of the data file a run writes at its end.
pub const FINAL_DATA_FILE: &str = "final.data";

/// Writes the spheres to `path` atomically as a LAMMPS data file (`atom_style sphere`),
/// `materials` naming the atom types and giving the densities, `time` the simulated time
/// noted in the title line.
pub fn write_lammps_data(
    path: &Path,
    particles: &Particles,
    domain: &Domain,
    materials: &[Material],
    time: f64,
) -> Result<()> {
    write_atomic_with(path, |w| {
        writeln!(
            w,
            "LAMMPS data file from grainflow (atom_style sphere), time {}\n",
            Exact(time)
        )?;
        writeln!(w, "{} atoms", particles.len())?;
        writeln!(w, "{} atom types", materials.len().max(1))?;
        for (i, m) in materials.iter().enumerate() {
            writeln!(w, "# type {} = material \"{}\"", i + 1, m.name)?;
        }
        writeln!(w)?;
        for (axis, name) in ["x", "y", "z"].iter().enumerate() {
            writeln!(
                w,
                "{} {} {name}lo {name}hi",
                Exact(domain.lo[axis]),
                Exact(domain.hi[axis])
            )?;
        }
        if domain.lees_edwards.is_some() {
            let [_, b, c] = cell_edges(domain);
            writeln!(w, "{} {} {} xy xz yz", Exact(b.x), Exact(c.x), Exact(c.y))?;
        }
        writeln!(w, "\nAtoms # sphere\n")?;
        for i in 0..particles.len() {
            let m = particles.material[i];
            let x = into_cell(domain, particles.pos[i]);
            writeln!(
                w,
                "{} {} {} {} {} {} {} 0 0 0",
                i + 1,
                u32::from(m) + 1,
                Exact(2.0 * particles.radius[i]),
                Exact(
                    materials
                        .get(usize::from(m))
                        .map_or(f64::NAN, |m| m.density)
                ),
                Exact(x.x),
                Exact(x.y),
                Exact(x.z)
            )?;
        }
        writeln!(w, "\nVelocities\n")?;
        for i in 0..particles.len() {
            let (v, o) = (particles.vel[i], particles.omega[i]);
            writeln!(
                w,
                "{} {} {} {} {} {} {}",
                i + 1,
                Exact(v.x),
                Exact(v.y),
                Exact(v.z),
                Exact(o.x),
                Exact(o.y),
                Exact(o.z)
            )?;
        }
        Ok(())
    })
}

/// One atom of a data file, in file order of the Atoms section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DataAtom {
    /// 1-based line number of its Atoms line.
    pub line: usize,
    /// LAMMPS atom id.
    pub id: u64,
    /// LAMMPS atom type (≥ 1).
    pub atom_type: u64,
    /// Diameter.
    pub diameter: f64,
    /// Density.
    pub density: f64,
    /// Centre.
    pub pos: DVec3,
    /// Velocity (zero without a Velocities line).
    pub vel: DVec3,
    /// Angular velocity (zero without a Velocities line).
    pub omega: DVec3,
}

/// What is wrong where in a data or particle file: the 1-based line (0 for the file as a
/// whole) and what was found and is allowed.
#[derive(Clone, Debug, PartialEq)]
pub struct FileError {
    /// Line number, 1-based; 0 when the error concerns the whole file.
    pub line: usize,
    /// What was found and what is allowed.
    pub message: String,
}

impl FileError {
    pub(crate) fn at(line: usize, message: impl Into<String>) -> Self {
        FileError {
            line,
            message: message.into(),
        }
    }
}

/// Parses field `name` of a line as a finite number.
pub(crate) fn finite(line: usize, name: &str, text: &str) -> std::result::Result<f64, FileError> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(FileError::at(
            line,
            format!("{name} = {text:?}: must be a finite number"),
        )),
    }
}

fn integer(line: usize, name: &str, text: &str) -> std::result::Result<u64, FileError> {
    text.parse::<u64>().map_err(|_| {
        FileError::at(
            line,
            format!("{name} = {text:?}: must be a whole number ≥ 0"),
        )
    })
}

fn vector(line: usize, names: [&str; 3], f: &[&str]) -> std::result::Result<DVec3, FileError> {
    Ok(DVec3::new(
        finite(line, names[0], f[0])?,
        finite(line, names[1], f[1])?,
        finite(line, names[2], f[2])?,
    ))
}

/// The section a line of the body belongs to.
#[derive(Clone, Copy, PartialEq)]
enum Section {
    Header,
    Atoms,
    Velocities,
    Other,
}

/// Reads the spheres of a LAMMPS data file (`atom_style sphere`) from `text`.
pub fn read_lammps_data(text: &str) -> std::result::Result<Vec<DataAtom>, FileError> {
    let mut section = Section::Header;
    let mut declared: Option<(usize, u64)> = None;
    let mut atoms: Vec<DataAtom> = Vec::new();
    let mut index: HashMap<u64, usize> = HashMap::new();
    // The first line is the title, never parsed.
    for (n, raw) in text.lines().enumerate().skip(1) {
        let line = n + 1;
        let (content, comment) = raw.split_once('#').unwrap_or((raw, ""));
        let fields: Vec<&str> = content.split_whitespace().collect();
        let Some(first) = fields.first() else {
            continue;
        };
        if first.starts_with(|c: char| c.is_ascii_alphabetic()) {
            section = match content.trim() {
                "Atoms" => {
                    let style = comment.trim();
                    if !(style.is_empty() || style == "sphere") {
                        return Err(FileError::at(
                            line,
                            format!(
                                "Atoms # {style}: only atom_style sphere is read \
                                 (id type diameter density x y z)"
                            ),
                        ));
                    }
                    let Some((_, count)) = declared else {
                        return Err(FileError::at(
                            line,
                            "the header has no `N atoms` line before the Atoms section",
                        ));
                    };
                    let count =
                        check_size("atoms", count as f64, MAX_SPHERES, "spheres").map_err(|e| {
                            FileError::at(line, format!("{} atoms: {}", count, e.allowed))
                        })?;
                    atoms.reserve(count);
                    Section::Atoms
                }
                "Velocities" => Section::Velocities,
                _ => Section::Other,
            };
            continue;
        }
        match section {
            Section::Header => {
                if fields.len() == 2 && fields[1] == "atoms" {
                    declared = Some((line, integer(line, "atoms", fields[0])?));
                }
            }
            Section::Atoms => {
                if fields.len() != 7 && fields.len() != 10 {
                    return Err(FileError::at(
                        line,
                        format!(
                            "{} fields: an Atoms line of atom_style sphere has 7 \
                             (id type diameter density x y z) or 10 (with image flags)",
                            fields.len()
                        ),
                    ));
                }
                let id = integer(line, "id", fields[0])?;
                if let Some(&first) = index.get(&id) {
                    return Err(FileError::at(
                        line,
                        format!("id {id}: already used on line {}", atoms[first].line),
                    ));
                }
                index.insert(id, atoms.len());
                atoms.push(DataAtom {
                    line,
                    id,
                    atom_type: integer(line, "type", fields[1])?,
                    diameter: finite(line, "diameter", fields[2])?,
                    density: finite(line, "density", fields[3])?,
                    pos: vector(line, ["x", "y", "z"], &fields[4..7])?,
                    vel: DVec3::ZERO,
                    omega: DVec3::ZERO,
                });
            }
            Section::Velocities => {
                if fields.len() != 7 {
                    return Err(FileError::at(
                        line,
                        format!(
                            "{} fields: a Velocities line of atom_style sphere has 7 \
                             (id vx vy vz wx wy wz)",
                            fields.len()
                        ),
                    ));
                }
                let id = integer(line, "id", fields[0])?;
                let Some(&i) = index.get(&id) else {
                    return Err(FileError::at(
                        line,
                        format!("id {id}: no atom of the Atoms section has this id"),
                    ));
                };
                atoms[i].vel = vector(line, ["vx", "vy", "vz"], &fields[1..4])?;
                atoms[i].omega = vector(line, ["wx", "wy", "wz"], &fields[4..7])?;
            }
            Section::Other => {}
        }
    }
    let Some((line, count)) = declared else {
        return Err(FileError::at(
            0,
            "no `N atoms` header line: not a LAMMPS data file",
        ));
    };
    if atoms.len() as u64 != count {
        return Err(FileError::at(
            line,
            format!(
                "{count} atoms declared, but the Atoms section lists {}",
                atoms.len()
            ),
        ));
    }
    Ok(atoms)
}
