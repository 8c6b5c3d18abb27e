//! A command launched as one of several processes (`mpirun -np N grainflow run …`): which
//! one it is, from the launcher's environment, and MPI itself when the build has it
//! (feature `mpi`, docs/mpi.md).

use std::sync::atomic::{AtomicBool, Ordering};

/// Set on every process but the first of a launch: only rank 0 speaks.
static SILENT: AtomicBool = AtomicBool::new(false);

/// Whether this process keeps quiet (`say!` checks it).
pub fn silent() -> bool {
    SILENT.load(Ordering::Relaxed)
}

/// This process's place in a launch of several, as the launcher's environment says
/// (Open MPI's `OMPI_COMM_WORLD_*`, the PMI variables of MPICH's Hydra and Slurm).
#[derive(Clone, Copy, Debug)]
pub struct Launch {
    /// Processes in the launch.
    pub size: usize,
    /// Processes of the launch on this machine.
    pub local_size: usize,
}

fn number(names: &[&str]) -> Option<usize> {
    names
        .iter()
        .find_map(|n| std::env::var(n).ok()?.trim().parse().ok())
}

/// The launch this process is part of, when it is one of several; the other processes
/// are then told to keep quiet.
pub fn launch() -> Option<Launch> {
    let size = number(&["OMPI_COMM_WORLD_SIZE", "PMI_SIZE"])?;
    let rank = number(&["OMPI_COMM_WORLD_RANK", "PMI_RANK"]).unwrap_or(0);
    let local_size = number(&["OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS"]).unwrap_or(1);
    (size > 1).then(|| {
        SILENT.store(rank != 0, Ordering::Relaxed);
        Launch {
            size,
            local_size: local_size.max(1),
        }
    })
}
