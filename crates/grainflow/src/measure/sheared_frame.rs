//! The box as a plain triply periodic box: coordinates in which a Lees–Edwards box needs
//! no shifted images.
//!
//! A sheared box (docs/conventions.md §2) repeats a sphere at (x + δ, y + L_y, z) with δ
//! the current offset. In the coordinates s = x − a (y − y_lo), a = δ/L_y, that image has
//! the same s as the sphere itself, so the box is periodic along s, y and z with periods
//! L_x, L_y, L_z and no shift: grids, cell lists and Fourier transforms work there as in
//! an unsheared box. A plane wave exp(i(q_s s + q_y y + q_z z)) of the frame is, in the
//! laboratory, the wave of vector k = (q_s, q_y − a q_s, q_z). The offset is taken in
//! (−L_x/2, L_x/2] (it is defined modulo L_x), which keeps |a| ≤ L_x/(2 L_y).

use glam::DVec3;

use crate::Domain;

/// The periodic frame of a fully periodic (possibly sheared) box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShearedFrame {
    lo: DVec3,
    lengths: DVec3,
    /// a = δ/L_y: the frame's s is x − a (y − y_lo).
    slope: f64,
}

impl ShearedFrame {
    /// The frame of `domain`, or `None` unless every axis is periodic.
    pub fn new(domain: &Domain) -> Option<Self> {
        if !domain.periodic.iter().all(|&p| p) {
            return None;
        }
        let lengths = domain.lengths();
        let offset = domain.lees_edwards.map_or(0.0, |le| {
            let d = le.offset.rem_euclid(lengths.x);
            if d > 0.5 * lengths.x {
                d - lengths.x
            } else {
                d
            }
        });
        Some(ShearedFrame {
            lo: domain.lo,
            lengths,
            slope: offset / lengths.y,
        })
    }

    /// The periods L_x, L_y, L_z of the frame.
    pub fn lengths(&self) -> DVec3 {
        self.lengths
    }

    /// |a| = |δ|/L_y, the tilt of the frame.
    pub fn slope(&self) -> f64 {
        self.slope
    }

    /// Frame coordinates (s, y, z) − lo of a point, each wrapped into [0, L).
    pub fn coordinates(&self, x: DVec3) -> DVec3 {
        let d = x - self.lo;
        let framed = DVec3::new(d.x - self.slope * d.y, d.y, d.z);
        let mut w = framed.rem_euclid(self.lengths);
        // (rem_euclid can round up to L itself for a tiny negative input.)
        for axis in 0..3 {
            if w[axis] >= self.lengths[axis] {
                w[axis] = 0.0;
            }
        }
        w
    }

    /// The laboratory wave vector of the frame's wave vector q = (q_s, q_y, q_z).
    pub fn wave_vector(&self, q: DVec3) -> DVec3 {
        DVec3::new(q.x, q.y - self.slope * q.x, q.z)
    }
}
