//! Checkpoints: the whole run state in one file that a later run can continue from.
//!
//! Layout (all integers little-endian):
//!
//! | bytes | content |
//! |---|---|
//! | 14 | magic `GRAINFLOW-CKPT` |
//! | 4 | format version ([`FORMAT_VERSION`]) |
//! | 8 | scenario fingerprint ([`fingerprint`] of the scenario's physics, [`crate::scenario::changes::physics_fingerprint`]) |
//! | 8 | payload length |
//! | 8 | FNV-1a 64 checksum of the payload |
//! | … | payload: the state in postcard encoding |
//!
//! postcard (docs/conventions.md §7) stores every `f64` as its 8 raw bytes, so a continued run starts
//! from bit-for-bit the same state. The fingerprint ties the file to the scenario that
//! wrote it: continuing with an edited scenario would silently mix two runs. The length
//! and checksum catch a file cut short or damaged on disk (the write itself is atomic, so
//! a run killed while saving leaves the previous checkpoint intact).

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::io::atomic::write_atomic_durable_with;

/// First bytes of every checkpoint.
pub const MAGIC: &[u8; 14] = b"GRAINFLOW-CKPT";
/// Version of the layout above; bump it when the layout, the encoding or the serialised
/// state types change (4: the run state is a `Simulation`, particles carry ids, the soft
/// engine keeps its touching contacts' forces, the domain's walls are `boundary::Wall`,
/// contact histories are per-model slots; 5: the event engine's calendar is a calendar
/// queue of bucket lists in front of a heap). The test `checkpoint_layout` fails when the
/// traced serde format of the state changes without a bump here.
pub const FORMAT_VERSION: u32 = 12;

const HEADER_LEN: usize = MAGIC.len() + 4 + 8 + 8 + 8;

/// A stable 64-bit hash of a text or a file's bytes (FNV-1a 64).
///
/// Stable across Rust versions, platforms and runs, unlike `std`'s `DefaultHasher`, whose
/// algorithm may change, so a checkpoint written today still matches its scenario after an
/// upgrade.
pub fn fingerprint(data: impl AsRef<[u8]>) -> u64 {
    fnv1a(data.as_ref())
}

const FNV_OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;

fn fnv1a(bytes: &[u8]) -> u64 {
    fnv1a_continue(FNV_OFFSET_BASIS, bytes)
}

/// FNV-1a 64 of the bytes hashed so far (`hash`) followed by `bytes`.
fn fnv1a_continue(hash: u64, bytes: &[u8]) -> u64 {
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    bytes.iter().fold(hash, |hash, &byte| {
        (hash ^ u64::from(byte)).wrapping_mul(PRIME)
    })
}

/// Length and FNV-1a 64 hash of everything written to it: the header's payload fields,
/// computed without holding the payload in memory.
struct Digest {
    length: u64,
    hash: u64,
}

impl std::io::Write for Digest {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.length += buf.len() as u64;
        self.hash = fnv1a_continue(self.hash, buf);
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Writes `state` to `path` atomically, tagged with the scenario `fingerprint`.
///
/// The state is encoded twice, streaming: once into a [`Digest`] for the header's length
/// and checksum, then into the file. A checkpoint of a million spheres thus never exists
/// as a second copy in memory (it was the peak of a run's memory use when it was built in
/// a growing buffer first).
pub fn save<T: Serialize + ?Sized>(path: &Path, state: &T, fingerprint: u64) -> Result<()> {
    let mut digest = Digest {
        length: 0,
        hash: FNV_OFFSET_BASIS,
    };
    postcard::to_io(state, &mut digest).map_err(|e| Error::Checkpoint {
        path: path.into(),
        message: format!("cannot encode the state: {e}"),
    })?;
    write_atomic_durable_with(path, |w| {
        w.write_all(MAGIC)?;
        w.write_all(&FORMAT_VERSION.to_le_bytes())?;
        w.write_all(&fingerprint.to_le_bytes())?;
        w.write_all(&digest.length.to_le_bytes())?;
        w.write_all(&digest.hash.to_le_bytes())?;
        encode_into(state, w)
    })
}

/// Streams the postcard encoding of `state` into `w`. postcard reports any failed write as
/// "the serialize buffer is full"; the writer's own error (a full disk, a closed pipe) is
/// kept and returned instead, so the message says what went wrong.
fn encode_into<T: Serialize + ?Sized>(
    state: &T,
    w: &mut dyn std::io::Write,
) -> std::io::Result<()> {
    let mut keep = KeepFirstError {
        inner: w,
        error: None,
    };
    // postcard writes a few bytes at a time: buffered here, they reach the two writers
    // behind (this one and `w`, both called through `dyn`) in large blocks.
    let mut buffered = std::io::BufWriter::with_capacity(1 << 16, &mut keep);
    let result = match postcard::to_io(state, &mut buffered) {
        Ok(_) => std::io::Write::flush(&mut buffered),
        Err(e) => Err(std::io::Error::other(e)),
    };
    drop(buffered);
    result.map_err(|e| keep.error.take().unwrap_or(e))
}

/// A writer that remembers the first error of the writer it wraps.
struct KeepFirstError<'a> {
    inner: &'a mut dyn std::io::Write,
    error: Option<std::io::Error>,
}

impl std::io::Write for KeepFirstError<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.inner.write(buf).map_err(|e| {
            let kind = e.kind();
            self.error.get_or_insert(e);
            kind.into()
        })
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

/// The checkpoint of `state` in memory: the same header and payload as [`save`] writes.
pub fn encode<T: Serialize + ?Sized>(state: &T, fingerprint: u64) -> Result<Vec<u8>> {
    let payload = postcard::to_stdvec(state).map_err(|e| Error::Checkpoint {
        path: "(memory)".into(),
        message: format!("cannot encode the state: {e}"),
    })?;
    let mut bytes = Vec::with_capacity(HEADER_LEN + payload.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&fingerprint.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&fnv1a(&payload).to_le_bytes());
    bytes.extend_from_slice(&payload);
    Ok(bytes)
}

/// Reads the state saved at `path`, checking that it is a grainflow checkpoint of this
/// format version, written for the scenario with `fingerprint`, complete and undamaged.
///
/// Every failure other than an unreadable file is an [`Error::Checkpoint`] saying which
/// check failed. A decoded simulation is not yet checked against itself nor complete
/// (the soft engine's stored contact forces are placed by the check): use
/// [`crate::run::RunState::load`] or [`crate::Simulation::validate_restored`] before
/// relying on it.
pub fn load<T: DeserializeOwned>(path: &Path, fingerprint: u64) -> Result<T> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    decode(&bytes, fingerprint, path)
}

/// The state in the checkpoint `bytes` (as [`load`] checks it; `origin` names them in
/// errors).
pub fn decode<T: DeserializeOwned>(bytes: &[u8], fingerprint: u64, origin: &Path) -> Result<T> {
    let path = origin;
    let fail = |message: String| Error::Checkpoint {
        path: path.into(),
        message,
    };
    let prefix = &bytes[..bytes.len().min(MAGIC.len())];
    if prefix != &MAGIC[..prefix.len()] {
        return Err(fail(
            "not a grainflow checkpoint (wrong magic bytes)".into(),
        ));
    }
    if bytes.len() < HEADER_LEN {
        return Err(fail(format!(
            "truncated: {} bytes, shorter than the {HEADER_LEN}-byte header",
            bytes.len()
        )));
    }
    let word = |at: usize| u64::from_le_bytes(bytes[at..at + 8].try_into().expect("8 bytes"));
    let version = u32::from_le_bytes(bytes[14..18].try_into().expect("4 bytes"));
    let (written_fingerprint, length, checksum) = (word(18), word(26), word(34));
    if version != FORMAT_VERSION {
        return Err(fail(format!(
            "checkpoint format version {version}, this build reads version {FORMAT_VERSION}"
        )));
    }
    if written_fingerprint != fingerprint {
        return Err(fail(format!(
            "checkpoint was written by a different scenario (fingerprint {written_fingerprint:016x}, \
             this scenario {fingerprint:016x}); continue only with the unchanged scenario file"
        )));
    }
    let payload = &bytes[HEADER_LEN..];
    if (payload.len() as u64) < length {
        return Err(fail(format!(
            "truncated: header announces {length} bytes of state, file has {}",
            payload.len()
        )));
    }
    if payload.len() as u64 != length || fnv1a(payload) != checksum {
        return Err(fail(
            "damaged: the state does not match its checksum".into(),
        ));
    }
    postcard::from_bytes(payload).map_err(|e| {
        fail(format!(
            "cannot decode the state (written by another build?): {e}"
        ))
    })
}

/// The scenario fingerprint in the header of the checkpoint at `path`, or `None` when the
/// file is missing or is not a checkpoint of this format version (nothing else is checked).
pub fn read_fingerprint(path: &Path) -> Option<u64> {
    use std::io::Read;
    let mut header = [0u8; HEADER_LEN];
    std::fs::File::open(path)
        .ok()?
        .read_exact(&mut header)
        .ok()?;
    let version = u32::from_le_bytes(header[14..18].try_into().expect("4 bytes"));
    (&header[..MAGIC.len()] == MAGIC && version == FORMAT_VERSION)
        .then(|| u64::from_le_bytes(header[18..26].try_into().expect("8 bytes")))
}

/// Checks a decoded particle state before it is used (a checkpoint whose checksum holds
/// may still have been edited by hand): every array as long as the positions, every
/// number finite, radii, masses and inertias > 0, positions within a box length of
/// `domain`, ids below `next_id`, and, when `expected` is given, that many spheres (the
/// scenario's). The message names the first failure.
pub fn check_particles(
    p: &crate::Particles,
    domain: &crate::Domain,
    expected: Option<usize>,
) -> std::result::Result<(), String> {
    let n = p.pos.len();
    let lengths = [
        ("vel", p.vel.len()),
        ("omega", p.omega.len()),
        ("force", p.force.len()),
        ("torque", p.torque.len()),
        ("radius", p.radius.len()),
        ("mass", p.mass.len()),
        ("inertia", p.inertia.len()),
        ("material", p.material.len()),
        ("fixed", p.fixed.len()),
        ("carried", p.carried.len()),
        ("id", p.id.len()),
    ];
    if let Some((name, len)) = lengths.iter().find(|(_, len)| *len != n) {
        return Err(format!(
            "inconsistent state: {len} {name} entries for {n} spheres"
        ));
    }
    if !p.is_consistent() {
        return Err(
            "inconsistent state: two spheres have the same id, or a sphere's carried set \
             has no motion"
                .into(),
        );
    }
    if let Some(want) = expected.filter(|&want| want != n) {
        return Err(format!(
            "holds {n} spheres where the scenario builds {want}: not this scenario's checkpoint"
        ));
    }
    let (lo, l) = (domain.lo, domain.lengths());
    if !(lo.is_finite() && l.is_finite() && l.min_element() > 0.0) {
        return Err("inconsistent state: the box is not finite".into());
    }
    for i in 0..n {
        let finite = p.pos[i].is_finite()
            && p.vel[i].is_finite()
            && p.omega[i].is_finite()
            && p.force[i].is_finite()
            && p.torque[i].is_finite()
            && p.motion(i).is_none_or(|m| {
                m.velocity.is_finite() && m.angular_velocity.is_finite() && m.pivot.is_finite()
            });
        let positive = [p.radius[i], p.mass[i], p.inertia[i]]
            .iter()
            .all(|v| v.is_finite() && *v > 0.0);
        let inside = (0..3).all(|a| {
            let x = p.pos[i][a];
            x >= lo[a] - l[a] && x <= lo[a] + 2.0 * l[a]
        });
        if !(finite && positive && inside) || p.id[i] >= p.next_id {
            return Err(format!(
                "inconsistent state: sphere {i} (id {}) has position {}, radius {}, mass {}",
                p.id[i], p.pos[i], p.radius[i], p.mass[i]
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A disk that fills after `room` bytes.
    struct FullDisk {
        room: usize,
    }

    impl std::io::Write for FullDisk {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            if self.room == 0 {
                return Err(std::io::Error::from_raw_os_error(28)); // ENOSPC
            }
            let n = buf.len().min(self.room);
            self.room -= n;
            Ok(n)
        }

        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_full_disk_is_reported_as_such() {
        let state = vec![1.0f64; 10_000];
        let e = encode_into(&state, &mut FullDisk { room: 1000 }).unwrap_err();
        assert_eq!(e.raw_os_error(), Some(28), "{e}");
        assert!(encode_into(&state, &mut FullDisk { room: 1 << 20 }).is_ok());
    }
}
