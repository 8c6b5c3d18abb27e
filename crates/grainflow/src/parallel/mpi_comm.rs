//! The system's MPI as a [`Comm`] (feature `mpi`, through rsmpi): the collective
//! exchange is one `MPI_Alltoall` of the byte counts and one `MPI_Alltoallv` of the bytes.

use super::Comm;
use mpi::datatype::{Partition, PartitionMut};
use mpi::topology::{Communicator, SimpleCommunicator};
use mpi::traits::CommunicatorCollectives;
use mpi::Count;

/// `MPI_COMM_WORLD` of an initialised MPI, which stays initialised while this lives.
pub struct MpiComm {
    // The world before the universe: dropping the universe finalises MPI.
    world: SimpleCommunicator,
    _universe: mpi::environment::Universe,
}

impl MpiComm {
    /// Initialises MPI (once per process; `None` when it was initialised before).
    pub fn init() -> Option<Self> {
        let universe = mpi::initialize()?;
        Some(MpiComm {
            world: universe.world(),
            _universe: universe,
        })
    }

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
        let size = self.size();
        assert_eq!(outgoing.len(), size, "one buffer per rank");
        let counts: Vec<Count> = outgoing.iter().map(|b| b.len() as Count).collect();
        let mut incoming = vec![0 as Count; size];
        self.world.all_to_all_into(&counts[..], &mut incoming[..]);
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
            let send = Partition::new(&send[..], &counts[..], offsets(&counts));
            let mut recv = PartitionMut::new(&mut receive[..], &incoming[..], offsets(&incoming));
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
