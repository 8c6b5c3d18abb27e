//! Ranks as threads of one process, connected by channels: the transport of the default
//! build, with which the decomposed engine is tested against the serial one without MPI.

use super::Comm;
use std::sync::mpsc::{channel, Receiver, Sender};

/// One rank of an in-process world made by [`LocalComm::world`].
pub struct LocalComm {
    rank: usize,
    /// `to[r]` delivers to rank r.
    to: Vec<Sender<Vec<u8>>>,
    /// `from[r]` receives what rank r sent here.
    from: Vec<Receiver<Vec<u8>>>,
}

impl LocalComm {
    /// The `size` ranks of a world, each to be moved to its own thread.
    pub fn world(size: usize) -> Vec<LocalComm> {
        // channel (src, dst): senders grouped by source, receivers by destination.
        let mut to: Vec<Vec<Sender<Vec<u8>>>> = (0..size).map(|_| Vec::new()).collect();
        let mut from: Vec<Vec<Receiver<Vec<u8>>>> = (0..size).map(|_| Vec::new()).collect();
        for senders in to.iter_mut() {
            for receivers in from.iter_mut() {
                let (tx, rx) = channel();
                senders.push(tx);
                receivers.push(rx);
            }
        }
        to.into_iter()
            .zip(from)
            .enumerate()
            .map(|(rank, (to, from))| LocalComm { rank, to, from })
            .collect()
    }
}

impl Comm for LocalComm {
    fn rank(&self) -> usize {
        self.rank
    }

    fn size(&self) -> usize {
        self.to.len()
    }

    fn exchange(&self, outgoing: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
        assert_eq!(outgoing.len(), self.size(), "one buffer per rank");
        for (tx, bytes) in self.to.iter().zip(outgoing) {
            tx.send(bytes).expect("every rank of the world is alive");
        }
        self.from
            .iter()
            .map(|rx| rx.recv().expect("every rank of the world is alive"))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parallel::comm::Flat;

    #[test]
    fn exchange_reductions_and_gather_across_threads() {
        let results: Vec<_> = std::thread::scope(|s| {
            let handles: Vec<_> = LocalComm::world(3)
                .into_iter()
                .map(|c| {
                    s.spawn(move || {
                        let r = c.rank();
                        let got = c.exchange((0..3).map(|d| vec![r as u8, d as u8]).collect());
                        let max = c.max(&[r as f64, -(r as f64)]);
                        let sum = c.sum(&[1.5]);
                        let any = c.any(r == 2);
                        let gathered = c.gather(vec![10 + r as u8]);
                        // Flat: rank r sends r + d bytes of value 10 r + d to rank d
                        // (none from rank 0 to itself).
                        let send_counts: Vec<usize> = (0..3).map(|d| r + d).collect();
                        let send: Vec<u8> = (0..3)
                            .flat_map(|d| vec![(10 * r + d) as u8; r + d])
                            .collect();
                        let receive_counts: Vec<usize> = (0..3).map(|s| s + r).collect();
                        let mut flat = vec![0; receive_counts.iter().sum()];
                        let into = Flat::new(&mut flat[..], &receive_counts);
                        c.exchange_flat(Flat::new(&send[..], &send_counts), into);
                        (got, max, sum, any, gathered, flat)
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        for (r, (got, max, sum, any, gathered, flat)) in results.into_iter().enumerate() {
            let want: Vec<Vec<u8>> = (0..3).map(|s| vec![s as u8, r as u8]).collect();
            assert_eq!(got, want);
            assert_eq!(max, vec![2.0, 0.0]);
            assert_eq!(sum, vec![4.5]);
            assert!(any);
            assert_eq!(
                gathered,
                (r == 0).then(|| vec![vec![10], vec![11], vec![12]])
            );
            let want: Vec<u8> = (0..3)
                .flat_map(|s| vec![(10 * s + r) as u8; s + r])
                .collect();
            assert_eq!(flat, want);
        }
    }
}
