//! Slice images: disks of given radius in data coordinates, coloured by a scalar.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::{
    ChartBuilder, DrawingArea, DrawingBackend, PathElement, Polygon, Rectangle,
};
use plotters::style::{Color, IntoFont, BLACK};

use super::colour::viridis;
use super::render::{save_png, save_svg, svg_beside, DrawResult};
use crate::error::Result;
use crate::{Domain, Particles};

/// Sides of the polygon that stands for each disk (so radii are exact in data units).
const DISK_SIDES: usize = 32;
/// Pixels of the colour-bar strip at the right.
const BAR_WIDTH: u32 = 120;
/// Pixels around the plot and of the axis label areas.
const MARGIN: u32 = 12;
const X_LABEL_AREA: u32 = 44;
const Y_LABEL_AREA: u32 = 64;

/// A map of disks, e.g. the spheres cut by a plane, coloured by a per-disk value (speed,
/// material, coordination number) with the viridis map and a colour bar.
///
/// The plot keeps equal scales on both axes, so a disk of radius r is a circle of radius r
/// in the units of the axes; the plot area is centred in the image and the unused space
/// is left blank. Disks crossing the edge of the ranges are cut there (draw periodic images
/// as extra disks to show them whole on both sides); a NaN value is drawn grey.
#[derive(Clone, Debug, PartialEq)]
pub struct DiskPlot {
    /// Title above the plot.
    pub title: String,
    /// The disks as (x, y, radius, value).
    pub disks: Vec<(f64, f64, f64, f64)>,
    /// Visible x range.
    pub x_range: (f64, f64),
    /// Visible y range.
    pub y_range: (f64, f64),
    /// Caption of the colour bar (name and unit of the value).
    pub value_label: String,
    /// Values mapped to the ends of the colour map; `None` uses the smallest and largest
    /// finite value. Fix it to compare a series of images.
    pub value_range: Option<(f64, f64)>,
}

impl DiskPlot {
    /// The spheres whose centres lie in the slab `lo.z ≤ z < lo.z + depth` of `domain`,
    /// seen from +z (x to the right, y up) and coloured by their depth z, the higher ones
    /// drawn on top — the view of the chapter's Fig. 25-10.
    pub fn depth_slab(title: String, particles: &Particles, domain: &Domain, depth: f64) -> Self {
        let z_max = domain.lo.z + depth;
        let mut disks: Vec<_> = particles
            .pos
            .iter()
            .zip(&particles.radius)
            .filter(|(x, _)| x.z < z_max)
            .map(|(x, &r)| (x.x, x.y, r, x.z))
            .collect();
        disks.sort_by(|a, b| a.3.total_cmp(&b.3));
        Self {
            title,
            disks,
            x_range: (domain.lo.x, domain.hi.x),
            y_range: (domain.lo.y, domain.hi.y),
            value_label: "depth z (diameters)".into(),
            value_range: Some((domain.lo.z, z_max)),
        }
    }

    /// Draws the plot as a `width` × `height` pixel PNG at `path` and as SVG beside it
    /// ([`super::svg_beside`]), atomically.
    pub fn save(&self, path: &Path, width: u32, height: u32) -> Result<()> {
        save_png(path, width, height, |root| self.draw(root))?;
        save_svg(&svg_beside(path), width, height, |root| self.draw(root))
    }

    fn value_range(&self) -> (f64, f64) {
        let (lo, hi) = self.value_range.unwrap_or_else(|| {
            self.disks
                .iter()
                .map(|d| d.3)
                .filter(|v| v.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                })
        });
        if lo > hi {
            (0.0, 1.0)
        } else if lo == hi {
            (lo - 0.5, hi + 0.5)
        } else {
            (lo, hi)
        }
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let body = root.titled(&self.title, ("sans-serif", 24).into_font())?;
        let (width, _) = body.dim_in_pixel();
        let (map_area, bar_area) = body.split_horizontally(width.saturating_sub(BAR_WIDTH));
        let (v_lo, v_hi) = self.value_range();
        let colour_of = |v: f64| viridis((v - v_lo) / (v_hi - v_lo));

        let map_area = self.equal_scale_area(&map_area);
        let (x0, x1) = self.x_range;
        let (y0, y1) = self.y_range;
        let mut chart = ChartBuilder::on(&map_area)
            .margin(MARGIN)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .label_style(("sans-serif", 14))
            .draw()?;
        let outline = BLACK.mix(0.35);
        for &(x, y, r, v) in &self.disks {
            let corners: Vec<(f64, f64)> = (0..=DISK_SIDES)
                .map(|k| {
                    let phi = std::f64::consts::TAU * k as f64 / DISK_SIDES as f64;
                    (x + r * phi.cos(), y + r * phi.sin())
                })
                .collect();
            chart.draw_series(std::iter::once(Polygon::new(
                corners.clone(),
                colour_of(v).filled(),
            )))?;
            chart.draw_series(std::iter::once(PathElement::new(corners, outline)))?;
        }

        let mut bar = ChartBuilder::on(&bar_area)
            .margin(MARGIN)
            .margin_left(4)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA + 8)
            .build_cartesian_2d(0.0..1.0, v_lo..v_hi)?;
        bar.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(&self.value_label)
            .axis_desc_style(("sans-serif", 16))
            .label_style(("sans-serif", 14))
            .draw()?;
        const STEPS: usize = 128;
        bar.draw_series((0..STEPS).map(|k| {
            let (a, b) = (k as f64 / STEPS as f64, (k + 1) as f64 / STEPS as f64);
            let (va, vb) = (v_lo + a * (v_hi - v_lo), v_lo + b * (v_hi - v_lo));
            Rectangle::new([(0.0, va), (1.0, vb)], viridis(0.5 * (a + b)).filled())
        }))?;
        Ok(())
    }

    /// The part of `area` in which the plot has equal x and y scales, centred.
    fn equal_scale_area<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> DrawingArea<DB, Shift> {
        let (w, h) = area.dim_in_pixel();
        let plot_w = f64::from(w.saturating_sub(2 * MARGIN + Y_LABEL_AREA).max(1));
        let plot_h = f64::from(h.saturating_sub(2 * MARGIN + X_LABEL_AREA).max(1));
        let lx = (self.x_range.1 - self.x_range.0)
            .abs()
            .max(f64::MIN_POSITIVE);
        let ly = (self.y_range.1 - self.y_range.0)
            .abs()
            .max(f64::MIN_POSITIVE);
        let scale = (plot_w / lx).min(plot_h / ly);
        let spare_x = ((plot_w - scale * lx) / 2.0).floor() as i32;
        let spare_y = ((plot_h - scale * ly) / 2.0).floor() as i32;
        area.margin(spare_y, spare_y, spare_x, spare_x)
    }
}
