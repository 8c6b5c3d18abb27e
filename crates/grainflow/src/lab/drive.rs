//! Contact models driven through prescribed histories, without any dynamics.
//!
//! These are the quasi-static experiments of the chapter: Fig. 25-5/25-6 (normal load,
//! unload, reload at a prescribed overlap) and the tangential loading curve of eq. 25.14
//! (a prescribed tangential displacement at fixed normal load). The models are called
//! exactly as the engine calls them, through [`ContactKinematics`].

use crate::contact::{
    ContactKinematics, NormalForce, NormalHistory, NormalLaw, NormalModel, TangentialHistory,
    TangentialLaw, TangentialModel,
};
use glam::DVec3;

/// Values along straight legs between `turning_points`, `steps` per leg, starting with the
/// first turning point and ending exactly on the last.
pub fn piecewise_linear(turning_points: &[f64], steps: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(turning_points.len().saturating_sub(1) * steps + 1);
    if let Some(&first) = turning_points.first() {
        out.push(first);
    }
    for leg in turning_points.windows(2) {
        for i in 1..=steps {
            out.push(leg[0] + (leg[1] - leg[0]) * i as f64 / steps as f64);
        }
    }
    out
}

/// One point of a force–displacement curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePoint {
    /// Displacement (overlap α, or tangential displacement δ).
    pub displacement: f64,
    /// Force (normal force N, or tangential force along the displacement axis).
    pub force: f64,
}

/// Drives a normal model through the overlaps `overlaps`, one step of length `dt` apart
/// (the overlap rate is the finite difference; make `dt` large for a quasi-static cycle).
/// `radius` and `mass` are the contact's R* and m*.
pub fn drive_normal(
    model: &NormalModel,
    overlaps: &[f64],
    dt: f64,
    radius: f64,
    mass: f64,
) -> Vec<CurvePoint> {
    let mut history = NormalHistory::default();
    let mut previous = overlaps.first().copied().unwrap_or(0.0);
    overlaps
        .iter()
        .map(|&overlap| {
            let k = ContactKinematics {
                overlap,
                overlap_rate: (overlap - previous) / dt,
                normal: DVec3::Z,
                slip_velocity: DVec3::ZERO,
                relative_spin: DVec3::ZERO,
                radius,
                mass,
                dt,
            };
            previous = overlap;
            CurvePoint {
                displacement: overlap,
                force: model.force(&k, &mut history).force,
            }
        })
        .collect()
}

/// Drives a tangential model through the tangential displacements `displacements` (along
/// x, in the plane normal to z) at a fixed normal force. Returns the force resisting the
/// displacement, −T·x̂, so that a positive displacement gives a positive force (the
/// chapter's F of eq. 25.14). `normal` carries N, the loading stiffness and the contact
/// radius as the normal model would have returned them.
pub fn drive_tangential(
    model: &TangentialModel,
    normal: &NormalForce,
    displacements: &[f64],
    radius: f64,
    mass: f64,
) -> Vec<CurvePoint> {
    let dt = 1.0;
    let mut history = TangentialHistory::default();
    let mut previous = displacements.first().copied().unwrap_or(0.0);
    let overlap = normal.contact_radius * normal.contact_radius / radius;
    displacements
        .iter()
        .map(|&delta| {
            let k = ContactKinematics {
                overlap,
                overlap_rate: 0.0,
                normal: DVec3::Z,
                slip_velocity: DVec3::X * ((delta - previous) / dt),
                relative_spin: DVec3::ZERO,
                radius,
                mass,
                dt,
            };
            previous = delta;
            CurvePoint {
                displacement: delta,
                force: -model.force(&k, normal, &mut history).x,
            }
        })
        .collect()
}

/// Area enclosed by a closed curve (shoelace formula), positive when traversed clockwise in
/// the (displacement, force) plane — the energy a load–unload cycle dissipates.
pub fn dissipated_energy(curve: &[CurvePoint]) -> f64 {
    let n = curve.len();
    let twice: f64 = (0..n)
        .map(|i| {
            let (p, q) = (curve[i], curve[(i + 1) % n]);
            q.displacement * p.force - p.displacement * q.force
        })
        .sum();
    0.5 * twice
}
