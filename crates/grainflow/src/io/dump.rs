//! OVITO output: LAMMPS text dump files (`dump.NNNNNNNNN.lammpstrj`, one per snapshot).
//!
//! OVITO reads the LAMMPS "atom" dump format, and its `ITEM: BOX BOUNDS xy xz yz` header is
//! how a sheared (triclinic) cell reaches it. Each snapshot is its own file, written
//! atomically; OVITO loads the set as one trajectory through the wildcard pattern
//! `dump.*.lammpstrj`. (Appending frames to one file could not be atomic without
//! rewriting the whole file each time.)
//!
//! Layout, per the LAMMPS `dump` documentation:
//!
//! ```text
//! ITEM: TIMESTEP
//! 100
//! ITEM: NUMBER OF ATOMS
//! 2
//! ITEM: BOX BOUNDS xy xz yz pp pp ff      (or "ITEM: BOX BOUNDS pp pp ff" unsheared)
//! xlo_bound xhi_bound xy
//! ylo_bound yhi_bound xz
//! zlo_bound zhi_bound yz
//! ITEM: ATOMS id type radius x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz contacts pvxx … pvzy
//! 1 1 0.5 …
//! ```
//!
//! Boundary flags are `pp` for a periodic axis and `ff` (fixed) for one closed by walls.
//! For a triclinic cell LAMMPS writes the bounding box of the tilted cell, not the
//! rectangle: xlo_bound = xlo + min(0, xy, xz, xy + xz), xhi_bound = xhi + max(0, xy, xz,
//! xy + xz), ylo_bound = ylo + min(0, yz), yhi_bound = yhi + max(0, yz); readers recover
//! xlo, xhi by undoing this. The tilt is the Lees–Edwards offset reduced to LAMMPS's range
//! [−L_x/2, L_x/2] (xz = yz = 0; a whole strain is 0), and the positions are shifted by
//! whole periods into that cell ([`crate::io::cell`], the convention shared with
//! `box.vtu`). Ids are 1-based (LAMMPS has no atom 0) and
//! `type` is the material index plus one for the same reason.

use std::io::Write;
use std::path::Path;

use crate::domain::Domain;
use crate::error::Result;
use crate::io::atomic::write_atomic_with;
use crate::io::cell::{cell_edges, into_cell};
use crate::io::number::Exact;
use crate::measure::per_sphere::SphereFields;
use crate::measure::stress::entry;
use crate::particles::Particles;

/// The per-atom columns always written, in the order of every atom line.
/// `tqx tqy tqz` is the torque, `contacts` the number of spheres and walls the sphere
/// touches (measure::network::contact_counts; 0 for the event engine).
pub const ATOM_COLUMNS: &str =
    "id type radius x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz contacts";

/// The columns after [`ATOM_COLUMNS`] when the per-sphere tensor W_i is written (soft
/// engine): its entries (row, column) in this order, the six of a symmetric tensor in
/// LAMMPS's `compute stress/atom` order first, then the three below the diagonal
/// ([`crate::measure::per_sphere`]; LAMMPS's stress/atom is −W_i).
pub const PRESSURE_VOLUME_COLUMNS: [(&str, usize, usize); 9] = [
    ("pvxx", 0, 0),
    ("pvyy", 1, 1),
    ("pvzz", 2, 2),
    ("pvxy", 0, 1),
    ("pvxz", 0, 2),
    ("pvyz", 1, 2),
    ("pvyx", 1, 0),
    ("pvzx", 2, 0),
    ("pvzy", 2, 1),
];

/// Writes the spheres at time step `step` to `path` atomically as one LAMMPS dump frame,
/// with sphere i's contact count `fields.contacts[i]` (0 for every sphere when it is
/// shorter) and, when `fields` has the tensor W_i for every sphere, its nine
/// [`PRESSURE_VOLUME_COLUMNS`].
pub fn write_lammps_dump(
    path: &Path,
    particles: &Particles,
    domain: &Domain,
    step: u64,
    fields: &SphereFields,
) -> Result<()> {
    let pressure_volume = fields
        .pressure_volume
        .as_deref()
        .filter(|w| w.len() == particles.len());
    write_atomic_with(path, |w| {
        writeln!(w, "ITEM: TIMESTEP\n{step}")?;
        writeln!(w, "ITEM: NUMBER OF ATOMS\n{}", particles.len())?;
        write_box(w, domain)?;
        write!(w, "ITEM: ATOMS {ATOM_COLUMNS}")?;
        if pressure_volume.is_some() {
            for (name, _, _) in PRESSURE_VOLUME_COLUMNS {
                write!(w, " {name}")?;
            }
        }
        writeln!(w)?;
        for i in 0..particles.len() {
            write!(
                w,
                "{} {} {}",
                i + 1,
                u32::from(particles.material[i]) + 1,
                Exact(particles.radius[i])
            )?;
            for v in [
                into_cell(domain, particles.pos[i]),
                particles.vel[i],
                particles.omega[i],
                particles.force[i],
                particles.torque[i],
            ] {
                write!(w, " {} {} {}", Exact(v.x), Exact(v.y), Exact(v.z))?;
            }
            write!(w, " {}", fields.contacts.get(i).copied().unwrap_or(0))?;
            if let Some(pv) = pressure_volume {
                for (_, row, col) in PRESSURE_VOLUME_COLUMNS {
                    write!(w, " {}", Exact(entry(&pv[i], row, col)))?;
                }
            }
            writeln!(w)?;
        }
        Ok(())
    })
}

/// The `ITEM: BOX BOUNDS` lines of `domain` (shared with the local contact dump).
pub(crate) fn write_box(w: &mut dyn Write, domain: &Domain) -> std::io::Result<()> {
    let flags: Vec<&str> = domain
        .periodic
        .iter()
        .map(|&p| if p { "pp" } else { "ff" })
        .collect();
    let flags = flags.join(" ");
    let (lo, hi) = (domain.lo, domain.hi);
    if domain.lees_edwards.is_none() {
        writeln!(w, "ITEM: BOX BOUNDS {flags}")?;
        for axis in 0..3 {
            writeln!(w, "{} {}", Exact(lo[axis]), Exact(hi[axis]))?;
        }
        return Ok(());
    }
    let [_, b, c] = cell_edges(domain);
    let (xy, xz, yz) = (b.x, c.x, c.y);
    let x_tilts = [0.0, xy, xz, xy + xz];
    let x_min = x_tilts.iter().copied().fold(f64::INFINITY, f64::min);
    let x_max = x_tilts.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    writeln!(w, "ITEM: BOX BOUNDS xy xz yz {flags}")?;
    writeln!(
        w,
        "{} {} {}",
        Exact(lo.x + x_min),
        Exact(hi.x + x_max),
        Exact(xy)
    )?;
    writeln!(
        w,
        "{} {} {}",
        Exact(lo.y + yz.min(0.0)),
        Exact(hi.y + yz.max(0.0)),
        Exact(xz)
    )?;
    writeln!(w, "{} {} {}", Exact(lo.z), Exact(hi.z), Exact(yz))
}
