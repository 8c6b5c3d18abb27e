//! The touching pairs of a neighbour list: each one's contact history and last force
//! evaluation, kept only while the pair touches.
//!
//! Most listed pairs are apart (in `shear-1m` 3 listed pairs per sphere, a quarter of a
//! touching one): a listed pair that does not touch costs only its entry in
//! [`PairContacts::index`]. The listed pairs are cut into blocks of [`BLOCK`] in list
//! order, and each block keeps its touching pairs in a table of its own, which only the
//! task running that block's pairs edits. The pair pass visits a block's pairs in list
//! order ([`BlockContacts`]): a pair coming into contact is inserted at its place, a
//! separating pair is taken out, and the others keep their order. Every table is
//! therefore in list order at all times, so that the passes over the contacts (the pair
//! pass, the force gather) read them front to back: with the contacts out of order, a
//! state far larger than the caches (10⁶ spheres and more) spent half of each step
//! waiting for memory. The contacts that go on are updated where they stand, and only a
//! block whose contacts changed is copied, run by run, into a buffer of the task, which
//! then changes places with the block's table: one spare table per task, not per block.
//!
//! A checkpoint keeps the (pair, history, force) of each touching pair in list order (the
//! torques are not kept: the next step recomputes every touching pair before reading
//! them). A decoded checkpoint holds them as *restored* contacts until
//! [`PairContacts::place_restored`] has checked them against the number of listed pairs.

use super::forces::ContactSlot;
use super::verlet::VerletList;
use crate::contact::ContactHistory;
use glam::DVec3;
use rayon::prelude::*;
use serde::ser::SerializeSeq;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Listed pairs per block: the pair pass runs one block per task.
pub(crate) const BLOCK: usize = 4096;

/// [`PairContacts::index`] of a pair that does not touch.
const APART: u32 = u32::MAX;

/// One touching pair: its place in its block, its memory and its last force evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct TouchingPair {
    /// The pair's number within its block.
    pub pair: u32,
    /// The contact's memory.
    pub history: ContactHistory,
    /// The last force evaluation.
    pub slot: ContactSlot,
}

/// The touching pairs of a neighbour list of [`PairContacts::len`] pairs.
#[derive(Clone, Debug, Default)]
pub(crate) struct PairContacts {
    /// For each listed pair, the place of its contact in its block's table, or [`APART`].
    index: Vec<u32>,
    /// The touching pairs of each block of [`BLOCK`] listed pairs, in list order.
    blocks: Vec<Vec<TouchingPair>>,
    /// The contacts of a decoded checkpoint by list number, not yet placed (see
    /// [`PairContacts::place_restored`]); [`PairContacts::iter`] reads them meanwhile.
    restored: Vec<(usize, TouchingPair)>,
}

/// One block's share of [`PairContacts`] for one pass of the task that runs its pairs.
/// The pass must say of every pair of the block, in list order, whether it touches
/// ([`BlockContacts::touching`]) or not ([`BlockContacts::apart`]). A contact that goes
/// on is updated where it stands; the first contact made or lost in the block starts a new
/// table in the task's buffer, into which the runs of contacts between such changes are
/// copied whole, so the table stays in list order without copying a block whose contacts
/// did not change.
pub(crate) struct BlockContacts<'a> {
    /// The block's entries of [`PairContacts::index`].
    index: &'a mut [u32],
    /// The block's table as the last pass left it; contacts that go on are updated in it.
    table: &'a mut Vec<TouchingPair>,
    /// The new table once a contact was made or lost (the task's buffer, empty before).
    new: &'a mut Vec<TouchingPair>,
    /// Whether a contact was made or lost: the new table is `new`.
    changed: bool,
    /// The first entry of `table` not yet passed.
    cursor: usize,
    /// The first entry of `table` not yet copied into `new`.
    copied: usize,
}

impl<'a> BlockContacts<'a> {
    /// The pass over a block whose contacts are `table`, with the task's buffer `spare`.
    fn new(
        index: &'a mut [u32],
        table: &'a mut Vec<TouchingPair>,
        spare: &'a mut Vec<TouchingPair>,
    ) -> Self {
        spare.clear();
        BlockContacts {
            index,
            table,
            new: spare,
            changed: false,
            cursor: 0,
            copied: 0,
        }
    }

    /// Checks (in debug builds) that the contact the pass reaches is `pair`'s: the table is
    /// in list order and the pass visits the pairs in it.
    #[inline]
    fn at_cursor_is(&self, pair: usize) {
        debug_assert_eq!(
            self.table[self.cursor].pair as usize, pair,
            "the pairs of a block are visited in list order"
        );
    }

    /// Copies the contacts passed since the last change into the new table.
    #[inline]
    fn copy_run(&mut self) {
        self.changed = true;
        self.new
            .extend_from_slice(&self.table[self.copied..self.cursor]);
    }

    /// The contact of the block's pair `pair`, carried from the last pass or made (with an
    /// empty history) if the pair was apart. Always inlined: left to the compiler, it was
    /// not inlined into the pair pass once that marked the touching spheres (+1.3 % of
    /// gas-32k's instructions).
    #[inline(always)]
    pub(crate) fn touching(&mut self, pair: usize) -> &mut TouchingPair {
        if self.index[pair] != APART {
            // The table is in list order: the pair's contact is the next entry.
            self.at_cursor_is(pair);
            let at = self.cursor;
            self.cursor += 1;
            if self.changed {
                self.index[pair] = (self.new.len() + at - self.copied) as u32;
            }
            return &mut self.table[at];
        }
        self.copy_run();
        self.copied = self.cursor;
        self.index[pair] = self.new.len() as u32;
        self.new.push(TouchingPair {
            pair: pair as u32,
            ..Default::default()
        });
        self.new.last_mut().expect("just pushed")
    }

    /// Leaves the block's pair `pair` without a contact (it forgets its history, if it had
    /// one).
    #[inline]
    pub(crate) fn apart(&mut self, pair: usize) {
        if self.index[pair] != APART {
            self.at_cursor_is(pair);
            self.copy_run();
            self.cursor += 1;
            self.copied = self.cursor;
            self.index[pair] = APART;
        }
    }

    /// Ends the pass: the block's table becomes the new one if a contact was made or lost.
    fn finish(mut self) {
        debug_assert_eq!(self.cursor, self.table.len(), "every pair was visited");
        if self.changed {
            self.copy_run();
            std::mem::swap(self.table, self.new);
        }
    }
}

impl PairContacts {
    /// No touching pair among `pairs` listed ones.
    pub(crate) fn apart(pairs: usize) -> Self {
        Self::from_histories(pairs, |_| None)
    }

    /// The contacts of `pairs` listed pairs, pair k touching with history `history(k)`
    /// where that is `Some`.
    pub(crate) fn from_histories(
        pairs: usize,
        history: impl Fn(usize) -> Option<ContactHistory> + Sync,
    ) -> Self {
        let mut index = vec![APART; pairs];
        let blocks = index
            .par_chunks_mut(BLOCK)
            .enumerate()
            .map(|(b, index)| {
                let mut table = Vec::new();
                for (pair, at) in index.iter_mut().enumerate() {
                    if let Some(history) = history(b * BLOCK + pair) {
                        *at = table.len() as u32;
                        table.push(TouchingPair {
                            pair: pair as u32,
                            history,
                            slot: ContactSlot::default(),
                        });
                    }
                }
                table
            })
            .collect();
        PairContacts {
            index,
            blocks,
            restored: Vec::new(),
        }
    }

    /// The contacts of `list`, carried over from `old` on the list `old_list` by pair
    /// identity (so rebuilding never changes a force): a pair touching in `old` keeps its
    /// history, every other starts apart. Nothing is carried across a change of sphere
    /// count.
    pub(crate) fn carried(list: &VerletList, old_list: &VerletList, old: &PairContacts) -> Self {
        let same_spheres = old_list.row.len() == list.row.len();
        Self::from_histories(list.len(), |k| {
            if !same_spheres {
                return None;
            }
            let (a, b) = (list.first[k] as usize, list.second[k]);
            let row = old_list.row_of(a);
            let o = old_list.second[row.clone()].binary_search(&b).ok()?;
            old.get(row.start + o).map(|c| c.history)
        })
    }

    /// The contact of listed pair `k`, if it touches.
    #[inline]
    pub(crate) fn get(&self, k: usize) -> Option<&TouchingPair> {
        let at = *self.index.get(k)?;
        (at != APART).then(|| &self.blocks[k / BLOCK][at as usize])
    }

    /// The contact of listed pair `k` to edit, if it touches.
    #[cfg(test)]
    pub(crate) fn get_mut(&mut self, k: usize) -> Option<&mut TouchingPair> {
        let at = *self.index.get(k)?;
        (at != APART).then(|| &mut self.blocks[k / BLOCK][at as usize])
    }

    /// The last force evaluation of listed pair `k`, if it touches.
    #[inline]
    pub(crate) fn slot(&self, k: usize) -> Option<&ContactSlot> {
        self.get(k).map(|c| &c.slot)
    }

    /// The history of listed pair `k` (empty when it does not touch).
    pub(crate) fn history(&self, k: usize) -> ContactHistory {
        self.get(k).map(|c| c.history).unwrap_or_default()
    }

    /// The touching pairs, in list order (those of a decoded checkpoint as decoded, until
    /// they are placed).
    pub(crate) fn iter(&self) -> impl Iterator<Item = (usize, &TouchingPair)> + '_ {
        let placed = self
            .index
            .iter()
            .enumerate()
            .filter(|(_, &at)| at != APART)
            .map(|(k, &at)| (k, &self.blocks[k / BLOCK][at as usize]));
        placed.chain(self.restored.iter().map(|(k, c)| (*k, c)))
    }

    /// Number of touching pairs.
    pub(crate) fn count(&self) -> usize {
        self.blocks.iter().map(Vec::len).sum::<usize>() + self.restored.len()
    }

    /// Runs `pass(block, contacts)` on each block's share, the blocks as tasks of the
    /// thread pool: the pair pass.
    pub(crate) fn for_each_block(
        &mut self,
        pass: impl Fn(usize, &mut BlockContacts) + Sync + Send,
    ) {
        self.index
            .par_chunks_mut(BLOCK)
            .zip(self.blocks.par_iter_mut())
            .enumerate()
            .for_each_init(Vec::new, |spare, (block, (index, table))| {
                let mut contacts = BlockContacts::new(index, table, spare);
                pass(block, &mut contacts);
                contacts.finish();
            });
    }

    /// Sets the history of every touching pair to its history in `before` (empty for a
    /// pair that did not touch there), on the same list.
    pub(crate) fn keep_histories_of(&mut self, before: &PairContacts) {
        for (b, table) in self.blocks.iter_mut().enumerate() {
            for c in table {
                c.history = before.history(b * BLOCK + c.pair as usize);
            }
        }
    }

    /// Places the restored contacts of a decoded checkpoint on a list of `pairs` pairs:
    /// refused when their pairs are not ascending or not below `pairs`, or a history or
    /// force is not finite.
    pub(crate) fn place_restored(&mut self, pairs: usize) -> Result<(), String> {
        let restored = std::mem::take(&mut self.restored);
        let ascending = restored.windows(2).all(|w| w[0].0 < w[1].0);
        if let Some(&(k, _)) = restored.last() {
            if !ascending || k >= pairs {
                return Err(format!(
                    "a pair contact at pair {k} of only {pairs} listed pairs, or pairs out of order"
                ));
            }
        }
        if let Some((k, _)) = restored.iter().find(|(_, c)| !c.history.is_finite()) {
            return Err(format!("the contact history of pair {k} is not finite"));
        }
        if restored.iter().any(|(_, c)| !c.slot.force.is_finite()) {
            return Err("a stored contact force is not finite".into());
        }
        let found = |k: usize| restored.binary_search_by_key(&k, |r| r.0).ok();
        *self = Self::from_histories(pairs, |k| found(k).map(|i| restored[i].1.history));
        for (k, c) in restored {
            let i = self.index[k] as usize;
            self.blocks[k / BLOCK][i].slot.force = c.slot.force;
        }
        Ok(())
    }
}

impl Serialize for PairContacts {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(self.count()))?;
        for (k, c) in self.iter() {
            seq.serialize_element(&(k as u32, c.history, c.slot.force))?;
        }
        seq.end()
    }
}

impl<'de> Deserialize<'de> for PairContacts {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let stored = Vec::<(u32, ContactHistory, DVec3)>::deserialize(d)?;
        let restored = stored
            .into_iter()
            .map(|(k, history, force)| {
                let contact = TouchingPair {
                    pair: (k as usize % BLOCK) as u32,
                    history,
                    slot: ContactSlot {
                        force,
                        ..Default::default()
                    },
                };
                (k as usize, contact)
            })
            .collect();
        Ok(PairContacts {
            restored,
            ..Default::default()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A history told apart by its first normal scalar, made through its serde form.
    fn marked(x: f64) -> ContactHistory {
        let fields = ([x, 0.0, 0.0], [0.0; 3], [0.0; 2], false);
        postcard::from_bytes(&postcard::to_stdvec(&fields).unwrap()).unwrap()
    }

    /// One pass over every block of `contacts`: the pairs in `touching` touch, with the
    /// history `marked(k + mark)` where they came into contact in this pass; each touching
    /// pair's force counts the passes it touched in (in x).
    fn pass(contacts: &mut PairContacts, touching: &[usize], mark: usize) {
        let pairs = contacts.index.len();
        contacts.for_each_block(|b, block| {
            for pair in 0..BLOCK.min(pairs - b * BLOCK) {
                let k = b * BLOCK + pair;
                if touching.contains(&k) {
                    let c = block.touching(pair);
                    if c.history == ContactHistory::default() {
                        c.history = marked((k + mark) as f64);
                    }
                    c.slot.force.x += 1.0;
                } else {
                    block.apart(pair);
                }
            }
        });
    }

    #[test]
    fn contacts_made_and_dropped_stay_with_their_pairs_in_list_order() {
        let pairs = BLOCK + 10;
        let mut contacts = PairContacts::apart(pairs);
        pass(&mut contacts, &[3, 7, 9, 12, BLOCK + 2], 0);
        // The first of block 0's contacts separates and another pair comes into contact
        // before the others: each keeps its own history, the tables stay in list order.
        pass(&mut contacts, &[5, 7, 9, 12, BLOCK + 2], 100);
        // Nothing changes, then a contact is lost after the others were updated.
        pass(&mut contacts, &[5, 7, 9, 12, BLOCK + 2], 200);
        pass(&mut contacts, &[5, 7, 9, BLOCK + 2], 300);
        let passes: Vec<(usize, f64)> = contacts.iter().map(|(k, c)| (k, c.slot.force.x)).collect();
        assert_eq!(passes, [(5, 3.0), (7, 4.0), (9, 4.0), (BLOCK + 2, 4.0)]);
        let tables_in_order = contacts
            .blocks
            .iter()
            .all(|t| t.windows(2).all(|w| w[0].pair < w[1].pair));
        assert!(tables_in_order);
        let left: Vec<(usize, ContactHistory)> =
            contacts.iter().map(|(k, c)| (k, c.history)).collect();
        let want: Vec<(usize, ContactHistory)> = [5, 7, 9, BLOCK + 2]
            .iter()
            .map(|&k| (k, marked((k + if k == 5 { 100 } else { 0 }) as f64)))
            .collect();
        assert_eq!(left, want);
        assert_eq!(contacts.count(), 4);
        assert!(contacts.get(3).is_none() && contacts.history(3) == ContactHistory::default());
        let back: PairContacts =
            postcard::from_bytes(&postcard::to_stdvec(&contacts).unwrap()).unwrap();
        let mut placed = back.clone();
        placed.place_restored(pairs).unwrap();
        let again: Vec<(usize, ContactHistory)> =
            placed.iter().map(|(k, c)| (k, c.history)).collect();
        assert_eq!(again, want);
        let mut short = back;
        let e = short.place_restored(BLOCK).unwrap_err();
        assert!(e.contains(&format!("pair {}", BLOCK + 2)), "{e}");
    }
}
