//! The last force evaluation of one kind of surface contact (sphere–wall pairs or mesh
//! candidates; sphere pairs keep theirs in [`super::pair_contacts`]), one [`ContactSlot`]
//! per contact, and how a checkpoint keeps it.
//!
//! A checkpoint keeps only the (slot, force) of the slots carrying a force, so that a
//! loaded engine measures what the running one did (the torques are not kept: the next
//! step recomputes every slot before reading them). A decoded checkpoint holds these as
//! *restored* forces until [`ForceSlots::place_restored`] has checked them against the
//! number of contacts they belong to: the slots are then allocated no larger than the
//! contacts, whatever slot number an edited checkpoint carries.

use super::forces::ContactSlot;
use glam::DVec3;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::ops::{Deref, DerefMut};

/// One slot per contact (a `Vec<ContactSlot>` to every reader), and the forces of a decoded
/// checkpoint not yet placed.
#[derive(Clone, Debug, Default)]
pub(crate) struct ForceSlots {
    slots: Vec<ContactSlot>,
    restored: Vec<(u32, DVec3)>,
}

impl ForceSlots {
    /// Places the restored forces of a decoded checkpoint into slots for `contacts`
    /// contacts (the slots after the last force stay empty until the engine sizes them):
    /// refused when their slots are not ascending or not below `contacts`. `what` names
    /// the kind of contact in the message.
    pub(crate) fn place_restored(&mut self, contacts: usize, what: &str) -> Result<(), String> {
        let restored = std::mem::take(&mut self.restored);
        let ascending = restored.windows(2).all(|w| w[0].0 < w[1].0);
        if let Some(&(k, _)) = restored.last() {
            if !ascending || k as usize >= contacts {
                return Err(format!(
                    "a {what} contact force at slot {k} of only {contacts} {what} contacts, \
                     or slots out of order"
                ));
            }
            self.slots = vec![ContactSlot::default(); k as usize + 1];
        }
        for (k, force) in restored {
            self.slots[k as usize].force = force;
        }
        Ok(())
    }
}

impl Deref for ForceSlots {
    type Target = Vec<ContactSlot>;

    fn deref(&self) -> &Vec<ContactSlot> {
        &self.slots
    }
}

impl DerefMut for ForceSlots {
    fn deref_mut(&mut self) -> &mut Vec<ContactSlot> {
        &mut self.slots
    }
}

impl Serialize for ForceSlots {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let touching: Vec<(u32, DVec3)> = self
            .slots
            .iter()
            .enumerate()
            .filter(|(_, slot)| slot.force != DVec3::ZERO)
            .map(|(k, slot)| (k as u32, slot.force))
            .collect();
        touching.serialize(s)
    }
}

impl<'de> Deserialize<'de> for ForceSlots {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(ForceSlots {
            slots: Vec::new(),
            restored: Vec::deserialize(d)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decoded(touching: &[(u32, DVec3)]) -> ForceSlots {
        let bytes = postcard::to_allocvec(&touching.to_vec()).unwrap();
        postcard::from_bytes(&bytes).unwrap()
    }

    #[test]
    fn forces_round_trip_through_their_slots() {
        let mut slots = ForceSlots::default();
        slots.resize(5, ContactSlot::default());
        slots[1].force = DVec3::X;
        slots[3].force = -DVec3::Y;
        let bytes = postcard::to_allocvec(&slots).unwrap();
        let mut back: ForceSlots = postcard::from_bytes(&bytes).unwrap();
        assert!(back.is_empty(), "nothing is placed before the check");
        back.place_restored(5, "pair").unwrap();
        let forces: Vec<DVec3> = back.iter().map(|s| s.force).collect();
        assert_eq!(forces, [DVec3::ZERO, DVec3::X, DVec3::ZERO, -DVec3::Y]);
    }

    #[test]
    fn a_slot_beyond_the_contacts_is_refused_before_anything_is_allocated() {
        // An edited slot number of 2³² − 1 would have asked for 300 GB of slots.
        let mut slots = decoded(&[(3, DVec3::X), (u32::MAX, DVec3::Y)]);
        let e = slots.place_restored(10, "pair").unwrap_err();
        assert!(
            e.contains("slot 4294967295 of only 10 pair contacts"),
            "{e}"
        );
        assert!(slots.is_empty() && slots.capacity() == 0);
    }

    #[test]
    fn slots_out_of_order_are_refused() {
        let mut slots = decoded(&[(3, DVec3::X), (2, DVec3::Y)]);
        assert!(slots.place_restored(10, "wall").is_err());
        let mut twice = decoded(&[(2, DVec3::X), (2, DVec3::Y)]);
        assert!(twice.place_restored(10, "wall").is_err());
    }
}
