//! Domain decomposition of the soft engine over ranks (docs/mpi.md): the process grid
//! ([`decomposition`]), ghosts and migration ([`halo`]), the transport ([`comm`]: ranks as
//! threads of one process, or MPI with the `mpi` feature) and the decomposed engine
//! ([`decomposed`]), which gives the serial engine's states bit for bit, and that engine
//! behind the [`crate::Engine`] seam ([`ranked`]), which `grainflow run` drives.

pub mod comm;
pub mod decomposed;
pub mod decomposition;
pub mod halo;
pub mod local_comm;
#[cfg(feature = "mpi")]
pub mod mpi_comm;
pub mod ranked;

pub use comm::Comm;
pub use decomposed::{DecomposedEngine, GatheredState, StepTimes};
pub use decomposition::Decomposition;
pub use local_comm::LocalComm;
#[cfg(feature = "mpi")]
pub use mpi_comm::{MpiComm, MpiSession};
pub use ranked::{BoxedComm, RankedEngine};

#[cfg(test)]
mod tests;
