//! Ghosts and migration: which spheres a rank sends to which, what travels with a sphere,
//! and the per-step refresh of the ghosts from their owners after the drift.
//!
//! A ghost is an exact copy of a sphere another rank owns, at the owner's (wrapped)
//! position: pairs with it are then computed with the serial engine's nearest-image
//! arithmetic, bit for bit. A rank needs as ghosts the spheres any image of which lies
//! within the ghost width (largest diameter + skin) of its sub-box ([`reaches`]), the
//! Lees–Edwards shifted images across the sheared face included; at a rebuild every pair
//! of the serial list that involves a sphere the rank owns is then in its own list.

use crate::contact::ContactHistory;
use crate::{Domain, Particles};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Whether some image of `x` lies within `width` of the box `lo`–`hi` (a sub-box of
/// `domain`, at most half its length along periodic axes). The three y image rows are tried
/// (with their Lees–Edwards shift, through [`Domain::wrap_through_face`]); along x and z the
/// image nearest the sub-box's centre is the nearest to the sub-box, which
/// [`Domain::separation`] gives.
pub fn reaches(domain: &Domain, x: DVec3, lo: DVec3, hi: DVec3, width: f64) -> bool {
    let (centre, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    let mut rows = vec![x];
    if domain.periodic[1] {
        for up in [true, false] {
            let (mut image, mut v) = (x, DVec3::ZERO);
            domain.wrap_through_face(&mut image, &mut v, 1, up);
            rows.push(image);
        }
    }
    rows.into_iter().any(|image| {
        let level = DVec3::new(image.x, centre.y, image.z);
        let mut d = domain.separation(centre, level).delta;
        d.y = image.y - centre.y;
        let outside = (d.abs() - half).max(DVec3::ZERO);
        outside.length_squared() < width * width
    })
}

/// Everything that travels with a sphere to another rank: its state, and the histories of
/// its wall contacts (by wall number).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SphereRecord {
    /// Identity.
    pub id: u64,
    /// Position (wrapped into the box).
    pub pos: DVec3,
    /// Velocity.
    pub vel: DVec3,
    /// Spin.
    pub omega: DVec3,
    /// Force of the last evaluation.
    pub force: DVec3,
    /// Torque of the last evaluation.
    pub torque: DVec3,
    /// Radius.
    pub radius: f64,
    /// Mass.
    pub mass: f64,
    /// Moment of inertia.
    pub inertia: f64,
    /// Material index.
    pub material: u16,
    /// Frozen.
    pub fixed: bool,
    /// Histories of its wall contacts.
    pub walls: Vec<(usize, ContactHistory)>,
}

impl SphereRecord {
    /// Sphere `i` of `p`, without wall histories.
    pub fn of(p: &Particles, i: usize) -> Self {
        SphereRecord {
            id: p.id[i],
            pos: p.pos[i],
            vel: p.vel[i],
            omega: p.omega[i],
            force: p.force[i],
            torque: p.torque[i],
            radius: p.radius[i],
            mass: p.mass[i],
            inertia: p.inertia[i],
            material: p.material[i],
            fixed: p.fixed[i],
            walls: Vec::new(),
        }
    }

    /// Appends the sphere to `p` with its id.
    pub fn push_into(&self, p: &mut Particles) {
        p.pos.push(self.pos);
        p.vel.push(self.vel);
        p.omega.push(self.omega);
        p.force.push(self.force);
        p.torque.push(self.torque);
        p.radius.push(self.radius);
        p.mass.push(self.mass);
        p.inertia.push(self.inertia);
        p.material.push(self.material);
        p.fixed.push(self.fixed);
        // Glued where frozen: carried sets are refused on several ranks
        // (`DecomposedEngine::new`).
        p.carried.push(0);
        p.id.push(self.id);
    }
}

/// Doubles per ghost in a refresh: position, velocity, spin.
pub const REFRESH_VALUES: usize = 9;

/// The ghost exchange between two rebuilds: per peer rank, the local spheres sent to it
/// and the local slots of the ghosts received from it, in the order sent.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HaloPlan {
    /// `send[r]`: local indices of the owned spheres that are ghosts on rank r.
    pub send: Vec<Vec<usize>>,
    /// `receive[r]`: local indices of the ghosts that rank r owns.
    pub receive: Vec<Vec<usize>>,
}

/// Bytes of one ghost's refresh.
const REFRESH_BYTES: usize = REFRESH_VALUES * 8;

impl HaloPlan {
    /// Bytes of the refresh this rank sends to each rank.
    pub fn send_counts(&self) -> Vec<usize> {
        self.send.iter().map(|l| l.len() * REFRESH_BYTES).collect()
    }

    /// Bytes of the refresh each rank sends here ([`HaloPlan::pack`] on that rank).
    pub fn receive_counts(&self) -> Vec<usize> {
        self.receive
            .iter()
            .map(|l| l.len() * REFRESH_BYTES)
            .collect()
    }

    /// Writes the refresh into `buffer` (resized to fit), rank after rank in the order of
    /// [`HaloPlan::send`]: each ghost's position, velocity and spin after a step's drift,
    /// as little-endian doubles — all that the pairs with it read. A ghost is not
    /// integrated: its force and torque are gathered and its kicks applied by its owner.
    pub fn pack(&self, p: &Particles, buffer: &mut Vec<u8>) {
        buffer.resize(
            self.send.iter().map(Vec::len).sum::<usize>() * REFRESH_BYTES,
            0,
        );
        let records = buffer.chunks_exact_mut(REFRESH_BYTES);
        for (record, &i) in records.zip(self.send.iter().flatten()) {
            let vectors = [p.pos[i], p.vel[i], p.omega[i]];
            let values = vectors.iter().flat_map(|v| v.to_array());
            for (bytes, value) in record.chunks_exact_mut(8).zip(values) {
                bytes.copy_from_slice(&value.to_le_bytes());
            }
        }
    }

    /// Writes a received refresh (what every rank's [`HaloPlan::pack`] sent here, by
    /// sender, [`HaloPlan::receive_counts`] bytes each) into the ghosts.
    pub fn unpack(&self, p: &mut Particles, received: &[u8]) {
        let records = received.chunks_exact(REFRESH_BYTES);
        assert_eq!(
            records.len(),
            self.receive.iter().map(Vec::len).sum::<usize>(),
            "refresh size"
        );
        for (record, &i) in records.zip(self.receive.iter().flatten()) {
            let mut values = [0.0; REFRESH_VALUES];
            for (value, bytes) in values.iter_mut().zip(record.chunks_exact(8)) {
                *value = f64::from_le_bytes(bytes.try_into().expect("eight bytes"));
            }
            let vector = |k: usize| DVec3::from_slice(&values[3 * k..3 * k + 3]);
            (p.pos[i], p.vel[i], p.omega[i]) = (vector(0), vector(1), vector(2));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::LeesEdwards;

    #[test]
    fn reach_follows_plain_and_sheared_images() {
        let mut d = Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0);
        let (lo, hi) = (DVec3::new(0.0, 0.0, 0.0), DVec3::new(5.0, 5.0, 10.0));
        assert!(reaches(&d, DVec3::new(5.5, 2.0, 3.0), lo, hi, 1.0));
        assert!(!reaches(&d, DVec3::new(6.5, 2.0, 3.0), lo, hi, 1.0));
        // Through the periodic x face: 9.5 is 0.5 from x = 0.
        assert!(reaches(&d, DVec3::new(9.5, 2.0, 3.0), lo, hi, 1.0));
        // Diagonal corner: 0.6 in x and 0.6 in y is 0.85 away.
        assert!(reaches(&d, DVec3::new(5.6, 5.6, 3.0), lo, hi, 0.9));
        assert!(!reaches(&d, DVec3::new(5.6, 5.6, 3.0), lo, hi, 0.8));
        // Near the top face at x = 8: plainly its image below is at x = 8, far from the
        // sub-box; sheared by 4, the image below sits at x = 4, inside the sub-box's x range.
        let top = DVec3::new(8.0, 9.6, 3.0);
        assert!(!reaches(&d, top, lo, hi, 1.0));
        d.lees_edwards = Some(LeesEdwards {
            shear_rate: 1.0,
            offset: 4.0,
        });
        assert!(reaches(&d, top, lo, hi, 1.0));
        // At x = 1 its plain image below would reach the first sub-box; sheared, the image
        // below sits at x = 1 − 4 → 7, beside the second one instead.
        let (lo2, hi2) = (DVec3::new(5.0, 0.0, 0.0), DVec3::new(10.0, 5.0, 10.0));
        let near_top = DVec3::new(1.0, 9.6, 3.0);
        assert!(!reaches(&d, near_top, lo, hi, 1.0));
        assert!(reaches(&d, near_top, lo2, hi2, 1.0));
    }

    #[test]
    fn a_refresh_carries_the_owners_state_to_the_ghosts() {
        let mut owner = Particles::default();
        let mut ghost = Particles::default();
        for k in 0..3 {
            owner.push(DVec3::splat(k as f64), DVec3::X * k as f64, 0.5, 1.0, 0);
            ghost.push(DVec3::splat(k as f64), DVec3::ZERO, 0.5, 1.0, 0);
        }
        owner.omega[2] = DVec3::new(1.0, 2.0, 3.0);
        owner.pos[0] = DVec3::new(0.25, 0.0, -3.0);
        owner.vel[0] = DVec3::new(0.5, -1.0, 2.0);
        let plan_owner = HaloPlan {
            send: vec![vec![], vec![2, 0]],
            receive: vec![vec![], vec![]],
        };
        let plan_ghost = HaloPlan {
            send: vec![vec![], vec![]],
            receive: vec![vec![1, 2], vec![]],
        };
        let mut buffer = Vec::new();
        plan_owner.pack(&owner, &mut buffer);
        assert_eq!(plan_owner.send_counts(), [0, 2 * REFRESH_VALUES * 8]);
        assert_eq!(plan_ghost.receive_counts(), [2 * REFRESH_VALUES * 8, 0]);
        plan_ghost.unpack(&mut ghost, &buffer);
        assert_eq!(ghost.vel[1], owner.vel[2]);
        assert_eq!(ghost.omega[1], owner.omega[2]);
        assert_eq!(ghost.pos[1], owner.pos[2]);
        assert_eq!(ghost.pos[2], owner.pos[0]);
        assert_eq!(ghost.vel[2], owner.vel[0]);
        assert_eq!((ghost.pos[0], ghost.vel[0]), (DVec3::ZERO, DVec3::ZERO));
    }
}
