//! The event calendar: one pending event per sphere, in a calendar queue of linked
//! lists in front of a small indexed binary heap (after Paul 2007 and Smallenburg 2022).
//!
//! Every sphere keeps only its earliest predicted event (a pair collision, a wall
//! collision, a cell crossing, or a time to predict again). A pair event stores the
//! partner's collision counter at prediction time; when the event comes up and the partner
//! has collided since, the event is stale and the sphere is simply predicted again.
//!
//! **Queue.** Time is cut into buckets of equal width w; bucket k holds the events with
//! ⌊t/w⌋ = k. The events of the current bucket (and any earlier) are in a binary heap
//! ordered by (time, sphere index); later ones wait unsorted in a ring of doubly linked
//! lists, bucket k in list k mod (ring length), and events that never happen (t = ∞) in a
//! list of their own. Every heap event is earlier than every list event, so the heap's
//! first entry is the earliest event. When the heap runs empty, the next bucket's events
//! (those of this round of the ring; later rounds stay) move into it. Filing an event
//! into a later bucket is O(1), a heap operation O(log m) with m the few events of one
//! bucket, instead of O(log N) in a heap of all N spheres (whose sifts miss the cache
//! at 10⁶ spheres).
//!
//! **Same order as a heap.** Whatever the bucket width, the events come out in the one
//! total order (time, then sphere index), so runs are deterministic and the width only
//! changes the speed. The width is chosen from the pending events ([`Calendar::retune`]:
//! about [`EVENTS_PER_BUCKET`] events per bucket) when the engine has predicted every
//! sphere, and again when the buckets turn out much too full or empty over a round of the
//! ring, or the heap much too full (the event rate changed: a cooling gas). Keys compare with `f64::total_cmp`; "never" is `f64::INFINITY`.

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
    /// No event before this time; predict again (with an infinite time: nothing pending).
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

/// Target mean number of events per bucket when the width is (re)chosen.
pub const EVENTS_PER_BUCKET: f64 = 16.0;
/// Buckets in the ring per sphere (at least [`MIN_BUCKETS`]): the ring spans about this
/// × [`EVENTS_PER_BUCKET`] mean waiting times, so few events wait a whole round.
const BUCKETS_PER_SPHERE: f64 = 0.25;
/// See [`BUCKETS_PER_SPHERE`].
const MIN_BUCKETS: usize = 16;
/// The width is chosen again when the mean events moved per bucket, over a round of the
/// ring, leaves [`EVENTS_PER_BUCKET`] / this … [`EVENTS_PER_BUCKET`] × this.
const RETUNE_FACTOR: f64 = 8.0;

const NONE: u32 = u32::MAX;
/// `place` of a sphere whose event is in the heap.
const IN_HEAP: u32 = u32::MAX;

/// The spheres' pending events: heap of the current bucket, ring of later buckets, and
/// the list of events that never happen.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Calendar {
    events: Vec<Event>,
    /// (time, sphere) of the events of the current bucket (and earlier), a binary min-heap.
    heap: Vec<(f64, u32)>,
    /// Where sphere i's event is: its heap position when `place[i]` is [`IN_HEAP`] (then
    /// `link[i].0`), else the list index (ring bucket, or `ring` for "never").
    place: Vec<u32>,
    /// Heap position, or (next, prev) in its list.
    link: Vec<(u32, u32)>,
    /// First sphere of each list: the ring's buckets, then the "never" list.
    head: Vec<u32>,
    /// Bucket width w.
    width: f64,
    /// Number of the current bucket: heap events have ⌊t/w⌋ ≤ current, list events more.
    current: u64,
    /// Events in the ring's lists (not counting "never").
    waiting: usize,
    /// Buckets advanced and events moved into the heap since the last tuning check.
    advanced: u64,
    moved: u64,
    /// Events filed since the heap's size was last checked.
    filed: u64,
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
    /// A calendar for `n` spheres, every one with no event, all buckets one of infinite
    /// width (a plain heap) until [`Calendar::retune`].
    pub fn new(n: usize) -> Self {
        let mut c = Calendar {
            events: vec![Event::NEVER; n],
            heap: Vec::with_capacity(n),
            place: vec![0; n],
            link: vec![(NONE, NONE); n],
            head: vec![NONE; 2],
            width: f64::INFINITY,
            current: 0,
            waiting: 0,
            advanced: 0,
            moved: 0,
            filed: 0,
        };
        for i in 0..n {
            c.file(i);
        }
        c
    }

    /// Checks a calendar restored from a checkpoint for `n` spheres at time `now` in a
    /// domain with `walls` walls: one event per sphere, none before `now` and none NaN,
    /// partners, walls and axes in range; and the queue's own structure — each sphere
    /// filed exactly once, in the heap (ordered, its position recorded, bucket ≤ the
    /// current one) or in the list of its bucket (later than the current one) or, at
    /// t = ∞, in the "never" list, with consistent links. Walks every list at most `n`
    /// steps, so a corrupted link cannot hang it. The message names the first violation.
    pub(crate) fn validate(&self, n: usize, now: f64, walls: usize) -> Result<(), String> {
        let fail = |m: String| Err(format!("event calendar: {m}"));
        if self.events.len() != n || self.place.len() != n || self.link.len() != n {
            return fail(format!(
                "{} events, {} places and {} links for {n} spheres",
                self.events.len(),
                self.place.len(),
                self.link.len()
            ));
        }
        if self.head.len() < 2 || self.width.is_nan() || self.width <= 0.0 {
            return fail(format!(
                "{} lists and bucket width {}: needs a ring and a width > 0",
                self.head.len(),
                self.width
            ));
        }
        for (i, ev) in self.events.iter().enumerate() {
            let kind_ok = match ev.kind {
                EventKind::Pair { partner, .. } => (partner as usize) < n && partner as usize != i,
                EventKind::Wall { wall } => (wall as usize) < walls,
                EventKind::Cell { axis, .. } => axis < 3,
                EventKind::Horizon => true,
            };
            if ev.time.is_nan() || ev.time < now || !kind_ok {
                return fail(format!(
                    "sphere {i} has the event {:?} at t = {}: must be at or after t = {now} \
                     with partners below {n} and walls below {walls}",
                    ev.kind, ev.time
                ));
            }
        }
        let mut seen = vec![false; n];
        for (pos, &(t, i)) in self.heap.iter().enumerate() {
            let i = i as usize;
            let ordered = pos == 0 || !less((t, i as u32), self.heap[(pos - 1) / 2]);
            if i >= n
                || seen[i]
                || self.place[i] != IN_HEAP
                || self.link[i].0 as usize != pos
                || t.to_bits() != self.events[i].time.to_bits()
                || !t.is_finite()
                || self.bucket(t) > self.current
                || !ordered
            {
                return fail(format!(
                    "heap entry {pos} (sphere {i}, t = {t}) is inconsistent"
                ));
            }
            seen[i] = true;
        }
        let ring = self.ring();
        let mut waiting = 0;
        for list in 0..=ring {
            let (mut j, mut prev, mut steps) = (self.head[list], NONE, 0);
            while j != NONE {
                let i = j as usize;
                steps += 1;
                if i >= n || seen[i] || steps > n {
                    return fail(format!(
                        "list {list} links sphere {i} twice or out of range"
                    ));
                }
                let t = self.events[i].time;
                let filed_right = if list == ring {
                    t == f64::INFINITY
                } else {
                    t.is_finite()
                        && self.bucket(t) > self.current
                        && (self.bucket(t) % ring as u64) as usize == list
                };
                if self.place[i] as usize != list || self.link[i].1 != prev || !filed_right {
                    return fail(format!(
                        "sphere {i} (t = {t}) is filed in list {list} inconsistently"
                    ));
                }
                seen[i] = true;
                waiting += usize::from(list < ring);
                (prev, j) = (j, self.link[i].0);
            }
        }
        if let Some(i) = seen.iter().position(|s| !s) {
            return fail(format!("sphere {i}'s event is filed nowhere"));
        }
        if waiting != self.waiting {
            return fail(format!(
                "{} events counted as waiting, {waiting} in the lists",
                self.waiting
            ));
        }
        Ok(())
    }

    /// Number of ring buckets (the "never" list follows them in `head`).
    #[inline]
    fn ring(&self) -> usize {
        self.head.len() - 1
    }

    /// Bucket number of time `t` (saturating; only finite times are asked for).
    #[inline]
    fn bucket(&self, t: f64) -> u64 {
        (t / self.width).floor() as u64
    }

    /// The sphere with the earliest event and that event; `None` when no sphere has an
    /// event that happens. Moves later buckets into the heap as it runs empty.
    #[inline]
    pub fn first(&mut self) -> Option<(usize, Event)> {
        if self.heap.is_empty() && !self.refill() {
            return None;
        }
        let i = self.heap[0].1 as usize;
        Some((i, self.events[i]))
    }

    /// Whether any sphere has an event that happens (t < ∞).
    pub fn has_pending(&self) -> bool {
        !self.heap.is_empty() || self.waiting > 0
    }

    /// The pending event of sphere `i`.
    #[cfg(test)]
    pub fn event(&self, i: usize) -> Event {
        self.events[i]
    }

    /// Replaces the pending event of sphere `i`.
    #[inline]
    pub fn set(&mut self, i: usize, ev: Event) {
        self.unfile(i);
        self.events[i] = ev;
        self.file(i);
        self.filed += 1;
        if self.filed >= self.events.len() as u64 {
            // Once per N events: a heap far fuller than a bucket should be means the
            // events now come much faster than the width was chosen for.
            self.filed = 0;
            if self.width.is_finite() && self.heap.len() as f64 > EVENTS_PER_BUCKET * RETUNE_FACTOR
            {
                self.retune(self.heap[0].0);
            }
        }
    }

    /// Files sphere i's event (in no structure yet).
    #[inline]
    fn file(&mut self, i: usize) {
        let t = self.events[i].time;
        // +∞ (and NaN, which no prediction gives) never happens.
        if t == f64::INFINITY || t.is_nan() {
            self.push_list(i, self.ring());
            return;
        }
        let k = self.bucket(t);
        if k <= self.current {
            let pos = self.heap.len();
            self.heap.push((t, i as u32));
            self.place[i] = IN_HEAP;
            self.sift_up(pos, (t, i as u32));
        } else {
            self.push_list(i, (k % self.ring() as u64) as usize);
            self.waiting += 1;
        }
    }

    /// Takes sphere i's event out of the heap or its list.
    #[inline]
    fn unfile(&mut self, i: usize) {
        let list = self.place[i];
        if list == IN_HEAP {
            let pos = self.link[i].0 as usize;
            let last = self.heap.pop().expect("sphere i is in the heap");
            if pos < self.heap.len() {
                if less(last, self.heap[pos]) {
                    self.sift_up(pos, last);
                } else {
                    self.sift_down(pos, last);
                }
            }
        } else {
            let (next, prev) = self.link[i];
            if prev == NONE {
                self.head[list as usize] = next;
            } else {
                self.link[prev as usize].0 = next;
            }
            if next != NONE {
                self.link[next as usize].1 = prev;
            }
            if (list as usize) < self.ring() {
                self.waiting -= 1;
            }
        }
    }

    #[inline]
    fn push_list(&mut self, i: usize, list: usize) {
        let h = self.head[list];
        self.link[i] = (h, NONE);
        if h != NONE {
            self.link[h as usize].1 = i as u32;
        }
        self.head[list] = i as u32;
        self.place[i] = list as u32;
    }

    /// Advances the current bucket until the heap holds events; false when no sphere has
    /// an event that happens.
    fn refill(&mut self) -> bool {
        let ring = self.ring() as u64;
        let mut empty_round = 0;
        while self.heap.is_empty() {
            if self.waiting == 0 {
                return false;
            }
            if empty_round == ring {
                // A whole round without an event: jump to the earliest waiting one.
                let earliest = (0..self.ring())
                    .flat_map(|b| self.list(b))
                    .map(|i| self.bucket(self.events[i].time))
                    .min()
                    .expect("events are waiting");
                self.current = earliest - 1;
                empty_round = 0;
            }
            self.current += 1;
            self.advanced += 1;
            empty_round += 1;
            let b = (self.current % ring) as usize;
            let mut j = self.head[b];
            while j != NONE {
                let i = j as usize;
                j = self.link[i].0;
                if self.bucket(self.events[i].time) <= self.current {
                    self.unfile(i);
                    self.file(i);
                    self.moved += 1;
                }
            }
        }
        if self.advanced >= ring {
            let per_bucket = self.moved as f64 / self.advanced as f64;
            (self.advanced, self.moved) = (0, 0);
            if !(EVENTS_PER_BUCKET / RETUNE_FACTOR..=EVENTS_PER_BUCKET * RETUNE_FACTOR)
                .contains(&per_bucket)
            {
                let now = self.heap[0].0;
                self.retune(now);
            }
        }
        true
    }

    /// The spheres in list `b`.
    fn list(&self, b: usize) -> impl Iterator<Item = usize> + '_ {
        let mut j = self.head[b];
        std::iter::from_fn(move || {
            (j != NONE).then(|| {
                let i = j as usize;
                j = self.link[i].0;
                i
            })
        })
    }

    /// Chooses the bucket width for the pending events at time `now` (about
    /// [`EVENTS_PER_BUCKET`] per bucket: w = that × mean waiting time / number of events)
    /// and files them all again. Changes no event and not the order they come out in.
    pub fn retune(&mut self, now: f64) {
        let (mut sum, mut count) = (0.0, 0usize);
        for ev in &self.events {
            if ev.time.is_finite() {
                sum += (ev.time - now).max(0.0);
                count += 1;
            }
        }
        let mean = sum / count.max(1) as f64;
        let width = EVENTS_PER_BUCKET * mean / count.max(1) as f64;
        // A width a bucket number cannot resolve (or none at all) leaves one heap.
        self.width = if width > 0.0 && (now.abs() / width) < 1e15 {
            width
        } else {
            f64::INFINITY
        };
        let ring = if self.width.is_finite() {
            ((BUCKETS_PER_SPHERE * count as f64) as usize).max(MIN_BUCKETS)
        } else {
            1
        };
        self.current = if self.width.is_finite() {
            self.bucket(now)
        } else {
            0
        };
        self.head = vec![NONE; ring + 1];
        self.heap.clear();
        self.waiting = 0;
        (self.advanced, self.moved, self.filed) = (0, 0, 0);
        for i in 0..self.events.len() {
            self.file(i);
        }
    }

    #[inline]
    fn place_heap(&mut self, k: usize, e: (f64, u32)) {
        self.heap[k] = e;
        self.link[e.1 as usize].0 = k as u32;
    }

    fn sift_up(&mut self, mut k: usize, e: (f64, u32)) {
        while k > 0 {
            let p = (k - 1) / 2;
            let parent = self.heap[p];
            if !less(e, parent) {
                break;
            }
            self.place_heap(k, parent);
            k = p;
        }
        self.place_heap(k, e);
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
            self.place_heap(k, self.heap[c]);
            k = c;
        }
        self.place_heap(k, e);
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
        assert!(c.first().is_none());
    }

    /// The earliest (time, sphere) by brute force.
    fn earliest(c: &Calendar, n: usize) -> (f64, usize) {
        (0..n)
            .map(|i| (c.event(i).time, i))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            .unwrap()
    }

    #[test]
    fn calendar_queue_gives_the_heap_order_while_the_engine_pops_and_refiles() {
        // As the engine uses it: take the first event, file that sphere's next one later
        // (sometimes within the current bucket, sometimes rounds of the ring ahead, sometimes
        // never), and re-file other spheres' events (stale predictions). Every pop must be
        // the brute-force earliest, through re-tunings for a rate that changes 1000-fold.
        let n = 300;
        let mut c = Calendar::new(n);
        let mut x: u64 = 987654321;
        let mut rand = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % 1_000_000) as f64 / 1_000_000.0
        };
        let at = |time| Event {
            time,
            kind: EventKind::Horizon,
        };
        for i in 0..n {
            c.set(i, at(rand()));
        }
        c.retune(0.0);
        assert!(c.width.is_finite());
        let (mut widths, mut waited) = (vec![c.width], false);
        let mut scale = 1.0;
        let mut now = 0.0;
        for step in 0..60_000 {
            if step == 20_000 {
                scale = 1000.0; // the events come 1000 times more slowly
            }
            if step == 40_000 {
                scale = 0.01;
            }
            let (i, ev) = c.first().unwrap();
            assert_eq!((ev.time, i), earliest(&c, n), "pop {step}");
            waited |= c.waiting > 0;
            if c.width != *widths.last().unwrap() {
                widths.push(c.width);
            }
            assert!(ev.time >= now);
            now = ev.time;
            let u = rand();
            let next = if u < 0.01 {
                f64::INFINITY
            } else if u < 0.03 {
                now + 50.0 * scale * rand() // far beyond one round of the ring
            } else {
                now + scale * rand()
            };
            c.set(i, at(next));
            if u > 0.9 {
                let j = (rand() * n as f64) as usize;
                c.set(j, at(now + scale * rand()));
            }
        }
        // The ring was used, and the width followed the rate both ways.
        assert!(waited);
        assert!(widths.len() >= 3, "{widths:?}");
        // Spheres whose event never happens are not popped.
        for i in 0..n {
            c.set(i, Event::NEVER);
        }
        assert!(c.first().is_none());
    }
}
