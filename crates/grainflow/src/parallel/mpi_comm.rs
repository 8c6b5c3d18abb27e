//! The system's MPI as a [`Comm`] (feature `mpi`, through rsmpi): the collective
//! exchange is one `MPI_Alltoall` of the byte counts and one `MPI_Alltoallv` of the bytes.

use super::Comm;
use mpi::datatype::{Partition, PartitionMut};
use mpi::environment::Threading;
use mpi::topology::{Communicator, SimpleCommunicator};
use mpi::traits::CommunicatorCollectives;
use mpi::Count;
use std::cell::Cell;
use std::marker::PhantomData;

/// MPI initialised, for as long as this lives: dropping it finalises MPI. It stays on the
/// thread that initialised MPI (it is not `Send`), which MPI requires of the finalisation.
pub struct MpiSession {
    universe: mpi::environment::Universe,
    /// Kept on its thread (a raw pointer is neither `Send` nor `Sync`).
    not_send: PhantomData<*const ()>,
}

impl MpiSession {
    /// Initialises MPI for calls from any one thread at a time (`MPI_THREAD_SERIALIZED`:
    /// `grainflow run` calls it from a worker of its thread pool). `Err` when MPI was
    /// initialised before or offers less thread support.
    pub fn init() -> Result<Self, String> {
        let (universe, threading) = mpi::initialize_with_threading(Threading::Serialized)
            .ok_or("MPI was initialised before")?;
        if !matches!(threading, Threading::Serialized | Threading::Multiple) {
            return Err(format!(
                "this MPI offers thread support {threading:?}; grainflow needs Serialized                  (MPI_THREAD_SERIALIZED) or Multiple"
            ));
        }
        Ok(MpiSession {
            universe,
            not_send: PhantomData,
        })
    }

    /// `MPI_COMM_WORLD`, for an engine (or any thread) to use.
    pub fn world(&self) -> MpiComm {
        MpiComm {
            world: self.universe.world(),
            not_sync: PhantomData,
        }
    }
}

/// `MPI_COMM_WORLD` of an initialised MPI ([`MpiSession::world`]).
pub struct MpiComm {
    world: SimpleCommunicator,
    /// One thread at a time: never shared between threads (see the `Send` impl).
    not_sync: PhantomData<Cell<()>>,
}

// SAFETY: `MpiComm` holds rsmpi's handle of MPI_COMM_WORLD, a unit variant that carries no
// pointer and frees nothing when dropped, so moving it between threads moves no data.
// What remains is MPI's rule on threads: `MpiSession::init` refuses an MPI without
// MPI_THREAD_SERIALIZED, under which any thread may call MPI provided no two calls
// overlap. `MpiComm` is not `Sync` (the `PhantomData<Cell<()>>` field; checked below at
// compile time), so only the one thread that holds it can call through it: moving it to
// another thread cannot make two calls overlap. Finalisation stays with `MpiSession`, which
// is not `Send`. A call after the session ended is an MPI error, which aborts the process
// (MPI_ERRORS_ARE_FATAL), not undefined behaviour.
unsafe impl Send for MpiComm {}
static_assertions::assert_not_impl_any!(MpiComm: Sync);
static_assertions::assert_not_impl_any!(MpiSession: Send);

impl MpiComm {
    /// Ends every rank of the world with `code` (`MPI_Abort`): for an error found on one
    /// rank only, after it has been printed.
    pub fn abort(&self, code: i32) -> ! {
        self.world.abort(code)
    }
}

impl Comm for MpiComm {
    fn rank(&self) -> usize {
        self.world.rank() as usize
    }

    fn size(&self) -> usize {
        self.world.size() as usize
    }

    fn exchange(&self, outgoing: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
        let counts: Vec<Count> = outgoing.iter().map(|b| b.len() as Count).collect();
        let mut incoming = vec![0 as Count; self.size()];
        self.world.all_to_all_into(&counts[..], &mut incoming[..]);
        self.exchange_counted(outgoing, &counts, &incoming)
    }

    /// One `MPI_Alltoallv`: the counts are known on both sides.
    fn exchange_sized(&self, outgoing: Vec<Vec<u8>>, incoming: &[usize]) -> Vec<Vec<u8>> {
        let counts: Vec<Count> = outgoing.iter().map(|b| b.len() as Count).collect();
        let incoming: Vec<Count> = incoming.iter().map(|&n| n as Count).collect();
        self.exchange_counted(outgoing, &counts, &incoming)
    }
}

impl MpiComm {
    /// The `MPI_Alltoallv` of `outgoing` (`counts` bytes to each rank), `incoming[r]`
    /// bytes from rank r.
    fn exchange_counted(
        &self,
        outgoing: Vec<Vec<u8>>,
        counts: &[Count],
        incoming: &[Count],
    ) -> Vec<Vec<u8>> {
        assert_eq!(outgoing.len(), self.size(), "one buffer per rank");
        let offsets = |c: &[Count]| {
            c.iter()
                .scan(0, |at, &n| {
                    let start = *at;
                    *at += n;
                    Some(start)
                })
                .collect::<Vec<Count>>()
        };
        // One byte more than is sent or received, so that neither buffer is empty: Open MPI
        // refuses the dangling pointer of an empty Vec even with zero counts.
        let mut send: Vec<u8> = outgoing.concat();
        send.push(0);
        let mut receive = vec![0u8; incoming.iter().map(|&c| c as usize).sum::<usize>() + 1];
        {
            let send = Partition::new(&send[..], counts, offsets(counts));
            let mut recv = PartitionMut::new(&mut receive[..], incoming, offsets(incoming));
            self.world.all_to_all_varcount_into(&send, &mut recv);
        }
        let mut at = 0;
        incoming
            .iter()
            .map(|&c| {
                let part = receive[at..at + c as usize].to_vec();
                at += c as usize;
                part
            })
            .collect()
    }
}
