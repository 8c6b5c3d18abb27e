//! STL files: the triangles of a surface, in ASCII or binary form.
//!
//! Binary: an 80-byte header, a little-endian u32 facet count n, then n records of 50 bytes
//! (normal and three vertices as 12 little-endian f32, a u16 attribute). ASCII:
//! `solid NAME`, then per facet `facet normal nx ny nz`, `outer loop`, three
//! `vertex x y z`, `endloop`, `endfacet`, and `endsolid`. A file whose length is exactly
//! 84 + 50 n is read as binary (binary files may also begin with `solid`); any other file
//! beginning with `solid` as ASCII. The stored normals are ignored: a mesh wall is
//! touched from either side.

use glam::DVec3;
use std::fmt;
use std::path::Path;

/// Why an STL file could not be read.
#[derive(Debug)]
pub enum StlError {
    /// The file could not be read.
    Io(std::io::Error),
    /// Not an STL file, or damaged: what is wrong and where.
    Format(String),
    /// A facet that is not a triangle: its index (from 0) and what is wrong.
    Facet {
        /// Index of the facet in the file.
        index: usize,
        /// What is wrong with it.
        reason: String,
    },
}

impl fmt::Display for StlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StlError::Io(e) => write!(f, "cannot be read: {e}"),
            StlError::Format(what) => write!(f, "is not a readable STL file: {what}"),
            StlError::Facet { index, reason } => write!(f, "facet {index} {reason}"),
        }
    }
}

/// Reads the triangles of the STL file at `path`; refuses a facet with a non-finite
/// coordinate or zero area, and a file with no facet.
pub fn read(path: &Path) -> Result<Vec<[DVec3; 3]>, StlError> {
    parse(&std::fs::read(path).map_err(StlError::Io)?)
}

/// The triangles of an STL file's contents (see [`read`]).
pub fn parse(bytes: &[u8]) -> Result<Vec<[DVec3; 3]>, StlError> {
    let facets = if is_binary(bytes) {
        binary(bytes)
    } else if bytes.trim_ascii_start().starts_with(b"solid") {
        ascii(bytes)?
    } else if bytes.len() >= 84 {
        let n = u32::from_le_bytes(bytes[80..84].try_into().expect("4 bytes"));
        return Err(StlError::Format(format!(
            "a binary file of {n} facets is 84 + 50 × {n} = {} bytes long, this one {} \
             (truncated?)",
            84 + 50 * u64::from(n),
            bytes.len()
        )));
    } else {
        return Err(StlError::Format(format!(
            "{} bytes, shorter than a binary header (84 bytes), and no `solid` keyword",
            bytes.len()
        )));
    };
    if facets.is_empty() {
        return Err(StlError::Format("it holds no facet".into()));
    }
    for (index, t) in facets.iter().enumerate() {
        check_facet(index, t)?;
    }
    Ok(facets)
}

/// Whether the length matches the facet count of a binary header.
fn is_binary(bytes: &[u8]) -> bool {
    bytes.len() >= 84 && {
        let n = u32::from_le_bytes(bytes[80..84].try_into().expect("4 bytes"));
        bytes.len() as u64 == 84 + 50 * u64::from(n)
    }
}

fn binary(bytes: &[u8]) -> Vec<[DVec3; 3]> {
    let f32_at = |at: usize| {
        f64::from(f32::from_le_bytes(
            bytes[at..at + 4].try_into().expect("4 bytes"),
        ))
    };
    bytes[84..]
        .chunks_exact(50)
        .enumerate()
        .map(|(k, _)| {
            let base = 84 + 50 * k + 12;
            let v = |j: usize| {
                let at = base + 12 * j;
                DVec3::new(f32_at(at), f32_at(at + 4), f32_at(at + 8))
            };
            [v(0), v(1), v(2)]
        })
        .collect()
}

fn ascii(bytes: &[u8]) -> Result<Vec<[DVec3; 3]>, StlError> {
    let text = std::str::from_utf8(bytes)
        .map_err(|e| StlError::Format(format!("an ASCII file that is not text ({e})")))?;
    let mut facets = Vec::new();
    let mut vertices: Vec<DVec3> = Vec::new();
    let mut in_facet = false;
    for (line_no, line) in text.lines().enumerate() {
        let at = |what: String| StlError::Format(format!("line {}: {what}", line_no + 1));
        let mut words = line.split_whitespace();
        match words.next() {
            Some("facet") => {
                if in_facet {
                    return Err(at("`facet` before the previous `endfacet`".into()));
                }
                in_facet = true;
                vertices.clear();
            }
            Some("vertex") => {
                if !in_facet {
                    return Err(at("`vertex` outside a facet".into()));
                }
                let mut c = [0.0; 3];
                for x in &mut c {
                    let word = words
                        .next()
                        .ok_or_else(|| at("a vertex needs three coordinates".into()))?;
                    *x = word
                        .parse()
                        .map_err(|_| at(format!("`{word}` is not a number")))?;
                }
                vertices.push(DVec3::from_array(c));
            }
            Some("endfacet") => {
                if vertices.len() != 3 {
                    return Err(StlError::Facet {
                        index: facets.len(),
                        reason: format!(
                            "has {} vertices (line {}), a triangle 3",
                            vertices.len(),
                            line_no + 1
                        ),
                    });
                }
                facets.push([vertices[0], vertices[1], vertices[2]]);
                in_facet = false;
            }
            _ => {}
        }
    }
    if in_facet {
        return Err(StlError::Format(format!(
            "facet {} has no `endfacet` (truncated?)",
            facets.len()
        )));
    }
    Ok(facets)
}

/// Refuses a non-finite coordinate and a triangle of zero area (to round-off relative to
/// its longest edge).
fn check_facet(index: usize, t: &[DVec3; 3]) -> Result<(), StlError> {
    let bad = |reason: String| Err(StlError::Facet { index, reason });
    if let Some(v) = t.iter().find(|v| !v.is_finite()) {
        return bad(format!("has a vertex that is not finite: {v}"));
    }
    let edge2 = [t[1] - t[0], t[2] - t[1], t[0] - t[2]]
        .iter()
        .map(|e| e.length_squared())
        .fold(0.0, f64::max);
    let twice_area = (t[1] - t[0]).cross(t[2] - t[0]).length();
    if twice_area <= 1e-12 * edge2 {
        return bad(format!(
            "has zero area (vertices {}, {}, {})",
            t[0], t[1], t[2]
        ));
    }
    Ok(())
}
