//! One snapshot of the spheres as a `.vtu` file.

use std::path::Path;

use glam::DVec3;

pub use super::xml::VtkEncoding;
use super::xml::{write_unstructured_grid, PointArray, UniformCells, VTK_VERTEX};
use crate::domain::Domain;
use crate::error::Result;
use crate::io::atomic::write_atomic_with;
use crate::io::cell::into_cell;
use crate::measure::per_sphere::SphereFields;
use crate::particles::Particles;

/// Writes the spheres at simulation time `time` to `path` atomically.
///
/// Each sphere is a point (its centre) with a `VTK_VERTEX` cell. Point arrays:
/// `radius`, `diameter`, `velocity`, `omega`, `force`, `torque`, `material` (index into the
/// scenario's material table), `id` (the sphere's index in [`Particles`], 0-based; the
/// LAMMPS dump writes it plus one), and from `fields` (when it has one entry per sphere)
/// `contacts` (spheres and walls touched) and `pressure_volume` (the sphere's share W_i of
/// the box's V P, eq. 25.6, nine components row by row: [`crate::measure::per_sphere`]). In a Lees–Edwards box there is also
/// `velocity_fluctuation`, v − γ̇ (y − y_c) x̂, the velocity relative to the mean shear
/// flow, which is what granular temperature measures; the points are shifted by whole
/// periods into the tilted cell of `box.vtu` (`io::cell::into_cell`). Field data: `TimeValue` (which
/// ParaView shows as the time of a lone file) and, when sheared, `shear_offset`.
pub fn write_vtu(
    path: &Path,
    particles: &Particles,
    domain: &Domain,
    time: f64,
    fields: &SphereFields,
) -> Result<()> {
    write_vtu_encoded(path, particles, domain, time, fields, VtkEncoding::Ascii)
}

/// [`write_vtu`] with the data arrays in `encoding` (appended raw binary for
/// `formats = ["vtk-binary"]`, see docs/outputs.md).
pub fn write_vtu_encoded(
    path: &Path,
    particles: &Particles,
    domain: &Domain,
    time: f64,
    fields: &SphereFields,
    encoding: VtkEncoding,
) -> Result<()> {
    let diameter: Vec<f64> = particles.radius.iter().map(|r| 2.0 * r).collect();
    let connectivity: Vec<u64> = (0..particles.len() as u64).collect();
    let fluctuation: Option<Vec<DVec3>> = domain.lees_edwards.map(|_| {
        particles
            .pos
            .iter()
            .zip(&particles.vel)
            .map(|(x, v)| *v - domain.streaming_velocity(*x))
            .collect()
    });

    let points: Vec<DVec3> = particles
        .pos
        .iter()
        .map(|x| into_cell(domain, *x))
        .collect();
    let mut point_data = vec![
        PointArray::Scalar("radius", &particles.radius),
        PointArray::Scalar("diameter", &diameter),
        PointArray::Vector("velocity", &particles.vel),
        PointArray::Vector("omega", &particles.omega),
        PointArray::Vector("force", &particles.force),
        PointArray::Vector("torque", &particles.torque),
        PointArray::UInt16("material", &particles.material),
        PointArray::Index("id"),
    ];
    if fields.contacts.len() == particles.len() {
        point_data.push(PointArray::UInt32("contacts", &fields.contacts));
    }
    if let Some(w) = fields
        .pressure_volume
        .as_ref()
        .filter(|w| w.len() == particles.len())
    {
        point_data.push(PointArray::Tensor("pressure_volume", w));
    }
    let mut field_data = vec![("TimeValue", time)];
    if let (Some(le), Some(fluctuation)) = (domain.lees_edwards, &fluctuation) {
        point_data.push(PointArray::Vector("velocity_fluctuation", fluctuation));
        field_data.push(("shear_offset", le.offset));
    }

    let cells = UniformCells {
        cell_type: VTK_VERTEX,
        connectivity: &connectivity,
        points_per_cell: 1,
    };
    write_atomic_with(path, |w| {
        write_unstructured_grid(w, &field_data, &points, &point_data, &cells, encoding)
    })
}
