//! The system's MPI as a [`Comm`] (feature `mpi`, through rsmpi): the collective
//! exchange is one `MPI_Alltoall` of the byte counts and one `MPI_Alltoallv` of the bytes.

use super::comm::{Flat, FlatReceive, FlatSend};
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

    /// One `MPI_Alltoall` of the sizes, then the `MPI_Alltoallv` of the bytes.
    fn exchange(&self, outgoing: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
        let counts: Vec<Count> = outgoing.iter().map(|b| b.len() as Count).collect();
        let mut incoming = vec![0 as Count; self.size()];
        self.world.all_to_all_into(&counts[..], &mut incoming[..]);
        let incoming: Vec<usize> = incoming.iter().map(|&n| n as usize).collect();
        self.exchange_sized(outgoing, &incoming)
    }

    /// One `MPI_Alltoallv`: the counts are known on both sides.
    fn exchange_sized(&self, outgoing: Vec<Vec<u8>>, incoming: &[usize]) -> Vec<Vec<u8>> {
        let counts: Vec<usize> = outgoing.iter().map(Vec::len).collect();
        let mut receive = vec![0u8; incoming.iter().sum()];
        let send = outgoing.concat();
        let into = Flat::new(&mut receive[..], incoming);
        self.exchange_flat(Flat::new(&send[..], &counts), into);
        let received = Flat::new(&receive[..], incoming);
        received.parts().map(<[u8]>::to_vec).collect()
    }

    /// One `MPI_Alltoallv` straight from `send` into `receive`.
    fn exchange_flat(&self, send: FlatSend<'_>, receive: FlatReceive<'_>) {
        assert_eq!(send.counts.len(), self.size(), "one count per rank");
        let counts = |c: &[usize]| c.iter().map(|&n| n as Count).collect::<Vec<Count>>();
        let offsets = |c: &[usize]| {
            c.iter()
                .scan(0, |at, &n| {
                    let start = *at;
                    *at += n as Count;
                    Some(start)
                })
                .collect::<Vec<Count>>()
        };
        // Open MPI refuses the dangling pointer of an empty slice even with zero counts:
        // an empty buffer is replaced by an empty part of a real one.
        let (no_send, mut no_receive) = ([0u8; 1], [0u8; 1]);
        let bytes = if send.bytes.is_empty() {
            &no_send[..0]
        } else {
            send.bytes
        };
        let send = Partition::new(bytes, counts(send.counts), offsets(send.counts));
        let bytes = if receive.bytes.is_empty() {
            &mut no_receive[..0]
        } else {
            receive.bytes
        };
        let mut recv = PartitionMut::new(bytes, counts(receive.counts), offsets(receive.counts));
        self.world.all_to_all_varcount_into(&send, &mut recv);
    }
}
