//! What a decomposed run needs from its transport: one collective exchange of byte
//! buffers, on which the reductions and the gather are built.
//!
//! Two transports implement it: [`super::LocalComm`], ranks as threads of one process
//! (the default build's tests), and `MpiComm` over the system's MPI (feature `mpi`).
//! Reductions combine the ranks' values in rank order, so their result is the same on
//! every rank and for every transport.

/// A communicator: this rank, the number of ranks, and a collective exchange.
pub trait Comm {
    /// This rank, 0..size.
    fn rank(&self) -> usize;

    /// Number of ranks.
    fn size(&self) -> usize;

    /// Sends `outgoing[r]` to rank r (one buffer per rank, this one's and empty ones
    /// included) and returns the buffer every rank sent here, by sender. Collective: every
    /// rank calls it.
    fn exchange(&self, outgoing: Vec<Vec<u8>>) -> Vec<Vec<u8>>;

    /// [`Comm::exchange`] where this rank knows how many bytes each rank sends it
    /// (`incoming[r]`), which spares a transport the exchange of the sizes (the per-step
    /// refresh and reductions, whose sizes follow from the halo plan). Collective. The
    /// default exchanges as usual and checks the sizes.
    fn exchange_sized(&self, outgoing: Vec<Vec<u8>>, incoming: &[usize]) -> Vec<Vec<u8>> {
        let received = self.exchange(outgoing);
        let sizes: Vec<usize> = received.iter().map(Vec::len).collect();
        assert_eq!(
            sizes, incoming,
            "the sizes a rank expects are the sizes sent"
        );
        received
    }

    /// [`Comm::exchange_sized`] between flat buffers that the caller keeps from call to
    /// call (the per-step refresh): `send` holds the bytes for rank 0, then rank 1, …, and
    /// `receive` is overwritten with what each rank sends here, by sender. Collective. The
    /// default goes through [`Comm::exchange_sized`]; a transport that can read and write
    /// the callers' buffers in place (MPI) overrides it.
    fn exchange_flat(&self, send: FlatSend<'_>, receive: FlatReceive<'_>) {
        let outgoing = send.parts().map(<[u8]>::to_vec).collect();
        let received = self.exchange_sized(outgoing, receive.counts);
        let mut at = 0;
        for from in &received {
            receive.bytes[at..at + from.len()].copy_from_slice(from);
            at += from.len();
        }
    }

    /// The largest of each entry of `values` over all ranks (collective).
    fn max(&self, values: &[f64]) -> Vec<f64> {
        self.combine(values, f64::max)
    }

    /// The sum of each entry of `values` over all ranks, added in rank order (collective).
    fn sum(&self, values: &[f64]) -> Vec<f64> {
        self.combine(values, |a, b| a + b)
    }

    /// Whether `flag` holds on any rank (collective).
    fn any(&self, flag: bool) -> bool {
        self.max(&[f64::from(u8::from(flag))])[0] > 0.0
    }

    /// Every rank's `bytes` at rank 0, by sender; `None` on the other ranks (collective).
    fn gather(&self, bytes: Vec<u8>) -> Option<Vec<Vec<u8>>> {
        let mut outgoing = vec![Vec::new(); self.size()];
        outgoing[0] = bytes;
        let received = self.exchange(outgoing);
        (self.rank() == 0).then_some(received)
    }

    /// Each entry of `values` combined over all ranks by `op`, in rank order.
    fn combine(&self, values: &[f64], op: fn(f64, f64) -> f64) -> Vec<f64> {
        let bytes = encode_f64(values);
        let sizes = vec![bytes.len(); self.size()];
        let received = self.exchange_sized(vec![bytes; self.size()], &sizes);
        let mut ranks = received.iter().map(|b| decode_f64(b));
        let first = ranks.next().expect("at least one rank");
        ranks.fold(first, |acc, other| {
            acc.iter().zip(&other).map(|(&a, &b)| op(a, b)).collect()
        })
    }
}

/// Little-endian f64s, as [`encode_f64`] writes them.
pub(crate) fn decode_f64(bytes: &[u8]) -> Vec<f64> {
    bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("eight bytes")))
        .collect()
}

/// Bytes for (or from) every rank in one buffer: `counts[r]` of them for rank r, in rank
/// order. `B` is `&[u8]` to send, `&mut [u8]` to receive into.
#[derive(Debug)]
pub struct Flat<'a, B> {
    /// The bytes, rank after rank.
    pub bytes: B,
    /// How many belong to each rank.
    pub counts: &'a [usize],
}

impl<'a, B: AsRef<[u8]>> Flat<'a, B> {
    /// `bytes` cut into `counts`; panics if they do not add up.
    pub fn new(bytes: B, counts: &'a [usize]) -> Self {
        let (have, want) = (bytes.as_ref().len(), counts.iter().sum::<usize>());
        assert_eq!(have, want, "flat buffer size");
        Flat { bytes, counts }
    }
}

impl<'a> Flat<'a, &'a [u8]> {
    /// Each rank's part.
    pub(crate) fn parts(self) -> impl Iterator<Item = &'a [u8]> {
        self.counts.iter().scan(0, move |at, &n| {
            *at += n;
            Some(&self.bytes[*at - n..*at])
        })
    }
}

/// What [`Comm::exchange_flat`] sends.
pub type FlatSend<'a> = Flat<'a, &'a [u8]>;
/// Where [`Comm::exchange_flat`] receives.
pub type FlatReceive<'a> = Flat<'a, &'a mut [u8]>;

/// `values` as little-endian bytes.
pub(crate) fn encode_f64(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// A communicator behind a pointer is one too: borrowed (a caller keeps its world, to
/// report an error on every rank, say, while an engine uses it) or boxed (an engine that
/// does not name its transport).
macro_rules! comm_through_pointer {
    ($($pointer:ty),*) => {$(
        impl<C: Comm + ?Sized> Comm for $pointer {
            fn rank(&self) -> usize {
                (**self).rank()
            }

            fn size(&self) -> usize {
                (**self).size()
            }

            fn exchange(&self, outgoing: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
                (**self).exchange(outgoing)
            }

            fn exchange_sized(&self, outgoing: Vec<Vec<u8>>, incoming: &[usize]) -> Vec<Vec<u8>> {
                (**self).exchange_sized(outgoing, incoming)
            }

            fn exchange_flat(&self, send: FlatSend<'_>, receive: FlatReceive<'_>) {
                (**self).exchange_flat(send, receive)
            }
        }
    )*};
}

comm_through_pointer!(&C, Box<C>);

/// A communicator behind a lock is one too: an engine that several threads may read
/// (a `Sync` one, as Python's bindings need) over a transport that one thread at a time may
/// call (`MpiComm`). Every call takes the lock for its duration.
impl<C: Comm> Comm for std::sync::Mutex<C> {
    fn rank(&self) -> usize {
        self.lock().unwrap_or_else(|e| e.into_inner()).rank()
    }

    fn size(&self) -> usize {
        self.lock().unwrap_or_else(|e| e.into_inner()).size()
    }

    fn exchange(&self, outgoing: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
        self.lock()
            .unwrap_or_else(|e| e.into_inner())
            .exchange(outgoing)
    }

    fn exchange_sized(&self, outgoing: Vec<Vec<u8>>, incoming: &[usize]) -> Vec<Vec<u8>> {
        self.lock()
            .unwrap_or_else(|e| e.into_inner())
            .exchange_sized(outgoing, incoming)
    }
}
