//! The contact network as LAMMPS local dump files (`contacts.NNNNNNNNN.lammpstrj`, one per
//! snapshot, `formats = ["contacts"]`), the format of LAMMPS's `dump local` that OVITO
//! reads as bonds/pairs and `read_dump`-style scripts parse:
//!
//! ```text
//! ITEM: TIMESTEP
//! 100
//! ITEM: NUMBER OF ENTRIES
//! 2
//! ITEM: BOX BOUNDS pp pp ff            (the cell of the atom dump, io::dump)
//! xlo xhi
//! ylo yhi
//! zlo zhi
//! ITEM: ENTRIES id1 id2 bx by bz fnx fny fnz ftx fty ftz
//! 1 2 …
//! ```
//!
//! `id1 id2` are the atom ids of the atom dump (index + 1), `bx by bz` the branch vector
//! x_2 − x_1 (nearest image), `fn*` and `ft*` the normal and tangential parts of the force
//! on sphere 2 ([`crate::measure::network::ContactRecord`]). Sphere–wall contacts are not
//! listed (their count is in the atom dump's `contacts` column).

use std::path::Path;

use crate::domain::Domain;
use crate::error::Result;
use crate::io::atomic::write_atomic_with;
use crate::io::dump::write_box;
use crate::io::number::Exact;
use crate::measure::network::ContactRecord;

/// The per-contact columns, in the order of every entry line.
pub const ENTRY_COLUMNS: &str = "id1 id2 bx by bz fnx fny fnz ftx fty ftz";

/// Writes `contacts` at time step `step` to `path` atomically as one local dump frame.
pub fn write_contact_dump(
    path: &Path,
    contacts: &[ContactRecord],
    domain: &Domain,
    step: u64,
) -> Result<()> {
    write_atomic_with(path, |w| {
        writeln!(w, "ITEM: TIMESTEP\n{step}")?;
        writeln!(w, "ITEM: NUMBER OF ENTRIES\n{}", contacts.len())?;
        write_box(w, domain)?;
        writeln!(w, "ITEM: ENTRIES {ENTRY_COLUMNS}")?;
        for c in contacts {
            write!(w, "{} {}", c.a + 1, c.b + 1)?;
            for v in [c.branch, c.normal_force, c.tangential_force] {
                write!(w, " {} {} {}", Exact(v.x), Exact(v.y), Exact(v.z))?;
            }
            writeln!(w)?;
        }
        Ok(())
    })
}
