//! Spheres from a LAMMPS text dump (`[[particles]] kind = "lammps_dump"`): a frame that
//! LAMMPS's `dump custom` (or grainflow's own `dump.*.lammpstrj`, [`super::dump`]) wrote.
//!
//! A dump is a sequence of frames, each `ITEM: TIMESTEP`, `ITEM: NUMBER OF ATOMS`,
//! `ITEM: BOX BOUNDS …` (three lines) and `ITEM: ATOMS` followed by its column names and
//! one line per atom. The frame read is the last one, or the one whose time step is asked
//! for. Columns, by LAMMPS's names:
//!
//! | columns | meaning | |
//! |---|---|---|
//! | `id`, `type` | atom id and type | required |
//! | `x y z` or `xu yu zu` | centre (wrapped or unwrapped) | required |
//! | `radius` or `diameter` | size | exactly one of the two |
//! | `vx vy vz` | velocity | optional, 0 when absent |
//! | `omegax omegay omegaz` | angular velocity | optional, 0 when absent |
//!
//! Every other column (forces, computes, `c_…`, `v_…`) is ignored, as a dump usually
//! carries many. Scaled coordinates (`xs`, `xsu`) are refused: they need the cell's
//! tilt to be turned back into positions, which `x y z` avoid. LAMMPS writes the atoms
//! of a parallel run in no fixed order: they are returned sorted by id.

use glam::DVec3;

use crate::error::{check_size, MAX_SPHERES};
use crate::io::columns::{size_column, Row};
use crate::io::lammps_data::FileError;

/// One atom of the frame read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DumpAtom {
    /// 1-based line number of its line in the dump.
    pub line: usize,
    /// LAMMPS atom id.
    pub id: u64,
    /// LAMMPS atom type (≥ 1).
    pub atom_type: u64,
    /// Diameter (twice the `radius` column when that one is given).
    pub diameter: f64,
    /// Centre.
    pub pos: DVec3,
    /// Velocity.
    pub vel: DVec3,
    /// Angular velocity.
    pub omega: DVec3,
}

/// A frame's place in the file: its time step and the 0-based index of its
/// `ITEM: TIMESTEP` line.
struct Frame {
    step: u64,
    at: usize,
}

/// Reads the atoms of the last frame of the dump `text`, or of the frame of time step
/// `step` when one is given.
pub fn read_lammps_dump(text: &str, step: Option<u64>) -> Result<Vec<DumpAtom>, FileError> {
    let lines: Vec<&str> = text.lines().collect();
    let frames = frames(&lines)?;
    let frame = match step {
        None => frames.last(),
        Some(s) => frames.iter().find(|f| f.step == s),
    };
    let Some(frame) = frame else {
        let steps: Vec<String> = frames.iter().map(|f| f.step.to_string()).collect();
        return Err(match step {
            None => FileError::at(0, "no `ITEM: TIMESTEP` frame: not a LAMMPS dump"),
            Some(s) => FileError::at(
                0,
                format!(
                    "no frame of time step {s}; the file has {}",
                    list_of(&steps)
                ),
            ),
        });
    };
    read_frame(&lines, frame.at)
}

/// "steps 0, 100 and 200", shortened to the first and last few when there are many.
fn list_of(steps: &[String]) -> String {
    if steps.len() > 6 {
        format!(
            "{} frames, steps {} … {}",
            steps.len(),
            steps[..3].join(", "),
            steps[steps.len() - 3..].join(", ")
        )
    } else {
        format!("steps {}", steps.join(", "))
    }
}

/// The frames of the file, in file order.
fn frames(lines: &[&str]) -> Result<Vec<Frame>, FileError> {
    let mut frames = Vec::new();
    for (k, l) in lines.iter().enumerate() {
        if l.trim() == "ITEM: TIMESTEP" {
            let text = lines.get(k + 1).map_or("", |s| s.trim());
            let step = text.parse::<u64>().map_err(|_| {
                FileError::at(
                    k + 2,
                    format!("time step {text:?}: must be a whole number ≥ 0"),
                )
            })?;
            frames.push(Frame { step, at: k });
        }
    }
    Ok(frames)
}

/// Where `name` (or the first of `alternatives` present) is among the column names.
fn column(names: &[&str], alternatives: &[&str]) -> Option<usize> {
    alternatives
        .iter()
        .find_map(|a| names.iter().position(|n| n == a))
}

/// The atoms of the frame whose `ITEM: TIMESTEP` line is `lines[at]`.
fn read_frame(lines: &[&str], at: usize) -> Result<Vec<DumpAtom>, FileError> {
    let item = |from: usize, head: &str| {
        (from..lines.len())
            .take_while(|&k| k == from || !lines[k].starts_with("ITEM: TIMESTEP"))
            .find(|&k| lines[k].starts_with(head))
            .ok_or_else(|| {
                FileError::at(
                    at + 1,
                    format!("the frame starting here has no `{head}` line"),
                )
            })
    };
    let count_at = item(at, "ITEM: NUMBER OF ATOMS")?;
    let count_text = lines.get(count_at + 1).map_or("", |s| s.trim());
    let count = count_text.parse::<u64>().map_err(|_| {
        FileError::at(
            count_at + 2,
            format!("number of atoms {count_text:?}: must be a whole number ≥ 0"),
        )
    })?;
    let count = check_size("atoms", count as f64, MAX_SPHERES, "spheres")
        .map_err(|e| FileError::at(count_at + 2, format!("{count} atoms: {}", e.allowed)))?;
    let header_at = item(at, "ITEM: ATOMS")?;
    let header = header_at + 1;
    let names: Vec<&str> = lines[header_at].split_whitespace().skip(2).collect();
    for scaled in ["xs", "xsu", "ys", "ysu", "zs", "zsu"] {
        if names.contains(&scaled) && column(&names, &["x", "xu"]).is_none() {
            return Err(FileError::at(
                header,
                format!(
                    "column {scaled:?}: scaled coordinates are not read; write the dump \
                     with x y z (dump custom … id type radius x y z vx vy vz)"
                ),
            ));
        }
    }
    let required = |alternatives: &[&str]| {
        column(&names, alternatives).ok_or_else(|| {
            FileError::at(
                header,
                format!(
                    "no column {}: a frame needs id, type, x y z (or xu yu zu) and radius \
                     (or diameter)",
                    alternatives.join(" or ")
                ),
            )
        })
    };
    let id = required(&["id"])?;
    let atom_type = required(&["type"])?;
    let centre = [
        required(&["x", "xu"])?,
        required(&["y", "yu"])?,
        required(&["z", "zu"])?,
    ];
    let (size, size_scale) = size_column(&names, header, || {
        "no column radius or diameter: a frame needs id, type, x y z (or xu yu zu) and radius \
         (or diameter)"
            .into()
    })?;
    let optional = |axes: [&str; 3]| axes.map(|a| column(&names, &[a]));
    let velocity = optional(["vx", "vy", "vz"]);
    let spin = optional(["omegax", "omegay", "omegaz"]);

    let mut atoms = Vec::with_capacity(count);
    for k in 0..count {
        let line = header + 1 + k;
        let Some(text) = lines.get(line - 1) else {
            return Err(FileError::at(
                line,
                format!("the frame declares {count} atoms but ends after {k}"),
            ));
        };
        let fields: Vec<&str> = text.split_whitespace().collect();
        if fields.len() != names.len() {
            return Err(FileError::at(
                line,
                format!(
                    "{} fields: the ITEM: ATOMS line names {} columns",
                    fields.len(),
                    names.len()
                ),
            ));
        }
        let integer = |c: usize| {
            fields[c].parse::<u64>().map_err(|_| {
                FileError::at(
                    line,
                    format!("{} = {:?}: must be a whole number ≥ 0", names[c], fields[c]),
                )
            })
        };
        let row = Row {
            line,
            names: &names,
            fields: &fields,
        };
        atoms.push(DumpAtom {
            line,
            id: integer(id)?,
            atom_type: integer(atom_type)?,
            diameter: size_scale * row.number(size)?,
            pos: row.vector(centre.map(Some))?,
            vel: row.vector(velocity)?,
            omega: row.vector(spin)?,
        });
    }
    atoms.sort_by_key(|a| a.id);
    if let Some(pair) = atoms.windows(2).find(|w| w[0].id == w[1].id) {
        return Err(FileError::at(
            pair[1].line.max(pair[0].line),
            format!(
                "id {}: already used on line {}",
                pair[0].id,
                pair[1].line.min(pair[0].line)
            ),
        ));
    }
    Ok(atoms)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO_FRAMES: &str = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n\
        ITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ATOMS id type x y z radius\n\
        1 1 0.5 0.5 0.5 0.1\n\
        ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\n\
        ITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n\
        ITEM: ATOMS id type xu yu zu diameter vx fx\n\
        7 2 0.25 0.5 0.75 0.2 1.5 9\n3 1 0.75 0.5 0.25 0.3 -1 9\n";

    #[test]
    fn the_last_frame_is_read_sorted_by_id_with_absent_columns_zero() {
        let atoms = read_lammps_dump(TWO_FRAMES, None).unwrap();
        assert_eq!(atoms.len(), 2);
        assert_eq!((atoms[0].id, atoms[0].atom_type), (3, 1));
        assert_eq!(atoms[0].pos, DVec3::new(0.75, 0.5, 0.25));
        assert_eq!(atoms[0].vel, DVec3::new(-1.0, 0.0, 0.0));
        assert_eq!(atoms[1].diameter, 0.2);
        assert_eq!(atoms[1].omega, DVec3::ZERO);
        assert_eq!(atoms[1].line, 20);
    }

    #[test]
    fn a_frame_is_chosen_by_its_time_step() {
        let atoms = read_lammps_dump(TWO_FRAMES, Some(0)).unwrap();
        assert_eq!(atoms.len(), 1);
        assert_eq!(atoms[0].diameter, 0.2, "twice the radius");
        let e = read_lammps_dump(TWO_FRAMES, Some(50)).unwrap_err();
        assert!(e.message.contains("steps 0, 100"), "{}", e.message);
    }

    #[test]
    fn bad_frames_say_what_is_wrong_where() {
        let cases = [
            ("", "not a LAMMPS dump"),
            (
                "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS id type x y z radius\n1 1 0 0 0 1\n",
                "declares 2 atoms but ends after 1",
            ),
            (
                "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id type xs ys zs radius\n1 1 0 0 0 1\n",
                "scaled coordinates",
            ),
            (
                "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id x y z radius\n1 0 0 0 1\n",
                "no column type",
            ),
            (
                "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS id type x y z radius\n1 1 0 0 0 1\n1 1 2 0 0 1\n",
                "id 1: already used on line 6",
            ),
            (
                "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id type x y z radius\n1 1 0 nan 0 1\n",
                "y = \"nan\": must be a finite number",
            ),
        ];
        for (text, words) in cases {
            let e = read_lammps_dump(text, None).unwrap_err();
            assert!(e.message.contains(words), "{text:?}: {}", e.message);
        }
    }
}
