//! The event calendar: one pending event per sphere in an indexed binary heap.
//!
//! Every sphere keeps only its earliest predicted event (after Paul 2007 and Smallenburg
//! 2022): a pair collision, a wall collision, a cell crossing or a re-prediction horizon.
//! A pair event stores the partner's collision counter at prediction time; when the event
//! comes up and the partner has collided since, the event is stale and the sphere is simply
//! predicted again. Re-predicting a sphere replaces its entry in place (sift up or down),
//! so the heap always holds exactly N entries and memory stays O(N). Ties in time are
//! broken by sphere index, which keeps runs deterministic. Keys compare with
//! `f64::total_cmp`; "never" is `f64::INFINITY`.

use serde::{Deserialize, Serialize};

/// What a pending event is.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum EventKind {
    /// Collision with sphere `partner`, valid while its counter still equals `count`.
    Pair {
        /// The other sphere.
        partner: u32,
        /// The partner's collision counter when this was predicted.
        count: u32,
    },
    /// Collision with wall number `wall` of the domain.
    Wall {
        /// Index into `Domain::walls`.
        wall: u32,
    },
    /// Crossing of a cell face along `axis`, upwards when `up`.
    Cell {
        /// 0, 1 or 2.
        axis: u8,
        /// Direction of the crossing.
        up: bool,
    },
    /// No event before this time; predict again (Lees–Edwards horizon).
    Horizon,
}

/// A sphere's pending event.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// Absolute simulated time.
    pub time: f64,
    /// What happens.
    pub kind: EventKind,
}

impl Event {
    /// An event that never happens.
    pub const NEVER: Event = Event {
        time: f64::INFINITY,
        kind: EventKind::Horizon,
    };
}

/// Indexed min-heap of the spheres' pending events. The heap holds (time, sphere) pairs
/// inline, so a sift walks one contiguous array; `slot` finds a sphere's heap position.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Calendar {
    events: Vec<Event>,
    heap: Vec<(f64, u32)>,
    slot: Vec<u32>,
}

#[inline]
fn less(a: (f64, u32), b: (f64, u32)) -> bool {
    match a.0.total_cmp(&b.0) {
        std::cmp::Ordering::Less => true,
        std::cmp::Ordering::Greater => false,
        std::cmp::Ordering::Equal => a.1 < b.1,
    }
}

impl Calendar {
    /// A calendar for `n` spheres, every one with no event.
    pub fn new(n: usize) -> Self {
        Calendar {
            events: vec![Event::NEVER; n],
            heap: (0..n as u32).map(|i| (f64::INFINITY, i)).collect(),
            slot: (0..n as u32).collect(),
        }
    }

    /// The sphere with the earliest event and that event.
    #[inline]
    pub fn first(&self) -> Option<(usize, Event)> {
        self.heap
            .first()
            .map(|&(_, i)| (i as usize, self.events[i as usize]))
    }

    /// The pending event of sphere `i`.
    #[cfg(test)]
    pub fn event(&self, i: usize) -> Event {
        self.events[i]
    }

    /// Replaces the pending event of sphere `i`.
    #[inline]
    pub fn set(&mut self, i: usize, ev: Event) {
        let k = self.slot[i] as usize;
        let old = self.heap[k];
        self.events[i] = ev;
        let new = (ev.time, i as u32);
        if less(new, old) {
            self.sift_up(k, new);
        } else {
            self.sift_down(k, new);
        }
    }

    #[inline]
    fn place(&mut self, k: usize, e: (f64, u32)) {
        self.heap[k] = e;
        self.slot[e.1 as usize] = k as u32;
    }

    fn sift_up(&mut self, mut k: usize, e: (f64, u32)) {
        while k > 0 {
            let p = (k - 1) / 2;
            let parent = self.heap[p];
            if !less(e, parent) {
                break;
            }
            self.place(k, parent);
            k = p;
        }
        self.place(k, e);
    }

    fn sift_down(&mut self, mut k: usize, e: (f64, u32)) {
        let n = self.heap.len();
        loop {
            let l = 2 * k + 1;
            if l >= n {
                break;
            }
            let r = l + 1;
            let c = if r < n && less(self.heap[r], self.heap[l]) {
                r
            } else {
                l
            };
            if !less(self.heap[c], e) {
                break;
            }
            self.place(k, self.heap[c]);
            k = c;
        }
        self.place(k, e);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pops_in_time_order_after_arbitrary_updates() {
        let n = 200;
        let mut c = Calendar::new(n);
        let mut x: u64 = 12345;
        let mut rand = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % 10_000) as f64 / 100.0
        };
        for _ in 0..5 {
            for i in 0..n {
                let time = rand();
                c.set(
                    i,
                    Event {
                        time,
                        kind: EventKind::Horizon,
                    },
                );
            }
        }
        let mut expect: Vec<(f64, usize)> = (0..n).map(|i| (c.event(i).time, i)).collect();
        expect.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for (t, i) in expect {
            let (j, ev) = c.first().unwrap();
            assert_eq!((j, ev.time), (i, t));
            c.set(j, Event::NEVER);
        }
        assert_eq!(c.first().unwrap().1.time, f64::INFINITY);
    }
}
