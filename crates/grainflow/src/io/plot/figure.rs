//! x–y figures: lines and markers (a shape per series as well as a colour), error bars,
//! linear or logarithmic axes, a legend in its own margin right of the axes.

use std::ops::Range;
use std::path::Path;

use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::{
    ChartBuilder, DrawingArea, DrawingBackend, EmptyElement, IntoLogRange, LineSeries, PathElement,
    Polygon, Text,
};
use plotters::style::{Color, IntoFont, RGBColor, BLACK, WHITE};

use super::colour::series_colour;
use super::render::{save_png, save_svg, svg_beside, DrawResult};
use crate::error::Result;

/// How a [`Series`] is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeriesStyle {
    /// Points joined in order by a line.
    Line,
    /// A filled marker at each point (circle, square, triangle, diamond, … by series).
    Markers,
    /// Both.
    LineAndMarkers,
}

/// One data set of a [`Figure`].
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text (an empty label keeps the series out of the legend).
    pub label: String,
    /// The (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// Optional symmetric error of each y, drawn as a capped bar y ± err.
    pub y_err: Option<Vec<f64>>,
    /// Line, markers or both.
    pub style: SeriesStyle,
}

impl Series {
    /// A series without error bars.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: SeriesStyle) -> Self {
        Series {
            label: label.into(),
            points,
            y_err: None,
            style,
        }
    }

    /// The same series with error bars `y_err` (one per point).
    pub fn with_y_err(mut self, y_err: Vec<f64>) -> Self {
        self.y_err = Some(y_err);
        self
    }

    /// Size of the error bar of point `i` (0 without error bars; the sign is ignored).
    fn error(&self, i: usize) -> f64 {
        self.y_err.as_ref().map_or(0.0, |e| e[i].abs())
    }
}

/// A plot of one or more series against common axes.
///
/// Axis ranges are chosen from the data (including the error bars) with a small margin.
/// On a logarithmic axis, points with a coordinate ≤ 0 cannot be drawn and are left out,
/// and an error bar reaching below zero is cut at the bottom of the axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Title above the plot.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// Logarithmic x axis.
    pub x_log: bool,
    /// Logarithmic y axis.
    pub y_log: bool,
    /// The data sets, drawn in order with colours from a ten-colour palette.
    pub series: Vec<Series>,
}

impl Figure {
    /// An empty figure with linear axes.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Figure {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_log: false,
            y_log: false,
            series: Vec::new(),
        }
    }

    /// Draws the figure as a `width` × `height` pixel PNG at `path` and as SVG beside it
    /// ([`super::svg_beside`]: the same name, extension `svg`), atomically.
    ///
    /// # Panics
    /// If a series has `y_err` of a different length than its points.
    pub fn save(&self, path: &Path, width: u32, height: u32) -> Result<()> {
        for s in &self.series {
            if let Some(e) = &s.y_err {
                assert_eq!(
                    e.len(),
                    s.points.len(),
                    "series `{}`: one y_err per point",
                    s.label
                );
            }
        }
        let x = axis_range(
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0)),
            self.x_log,
        );
        let y = axis_range(
            self.series.iter().flat_map(|s| {
                s.points
                    .iter()
                    .enumerate()
                    .flat_map(|(i, p)| [p.1 - s.error(i), p.1 + s.error(i)])
            }),
            self.y_log,
        );
        let (xr, yr) = (x.clone(), y.clone());
        save_png(path, width, height, |area| self.draw_scaled(area, xr, yr))?;
        save_svg(&svg_beside(path), width, height, |area| {
            self.draw_scaled(area, x, y)
        })
    }

    fn draw_scaled<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        x: Range<f64>,
        y: Range<f64>,
    ) -> DrawResult<DB> {
        match (self.x_log, self.y_log) {
            (false, false) => self.draw(area, x, y),
            (true, false) => self.draw(area, x.log_scale(), y),
            (false, true) => self.draw(area, x, y.log_scale()),
            (true, true) => self.draw(area, x.log_scale(), y.log_scale()),
        }
    }

    /// Pixel width of the legend margin: room for the longest label (none without labels).
    fn legend_width(&self, width: u32) -> u32 {
        let longest = self
            .series
            .iter()
            .map(|s| s.label.chars().count())
            .max()
            .filter(|&n| n > 0);
        longest.map_or(0, |n| (48 + 8 * n as u32).min(width * 2 / 5))
    }

    fn draw<DB, X, Y>(&self, area: &DrawingArea<DB, Shift>, x: X, y: Y) -> DrawResult<DB>
    where
        DB: DrawingBackend,
        X: AsRangedCoord<Value = f64>,
        Y: AsRangedCoord<Value = f64>,
        X::CoordDescType: ValueFormatter<f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        let (width, _) = area.dim_in_pixel();
        let (plot, legend) = area.split_horizontally(width - self.legend_width(width));
        let mut chart = ChartBuilder::on(&plot)
            .caption(&self.title, ("sans-serif", 24).into_font())
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d(x, y)?;
        let span = |r: Range<f64>| (r.end - r.start).abs();
        let (x_span, y_span) = (span(chart.x_range()), span(chart.y_range()));
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .axis_desc_style(("sans-serif", 18))
            .label_style(("sans-serif", 14))
            .x_label_formatter(&|v| tick_label(*v, x_span))
            .y_label_formatter(&|v| tick_label(*v, y_span))
            .light_line_style(WHITE.mix(0.0))
            .bold_line_style(BLACK.mix(0.12))
            .draw()?;

        let (x_log, y_log) = (self.x_log, self.y_log);
        let y_floor = chart.y_range().start;
        let drawable = |&(px, py): &(f64, f64)| {
            px.is_finite() && py.is_finite() && (!x_log || px > 0.0) && (!y_log || py > 0.0)
        };
        for (k, s) in self.series.iter().enumerate() {
            let colour = series_colour(k);
            let points: Vec<(f64, f64)> = s.points.iter().copied().filter(drawable).collect();
            if s.style != SeriesStyle::Markers {
                chart.draw_series(LineSeries::new(points.clone(), colour.stroke_width(2)))?;
            }
            if s.style != SeriesStyle::Line {
                let shape = marker_shape(k);
                chart.draw_series(points.iter().map(|&p| {
                    EmptyElement::at(p) + Polygon::new(shape.clone(), colour.filled())
                }))?;
            }
            if s.y_err.is_some() {
                let bars = s.points.iter().enumerate().filter(|(_, p)| drawable(p));
                for (i, &(px, py)) in bars {
                    let e = s.error(i);
                    let low = py - e;
                    let low = if y_log && low <= 0.0 { y_floor } else { low };
                    draw_error_bar(&mut chart, px, low, py + e, colour)?;
                }
            }
        }
        self.draw_legend(&legend)
    }

    /// The legend, one line per labelled series (line sample, marker, label), in its own
    /// margin.
    fn draw_legend<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let labelled = self
            .series
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.label.is_empty());
        for (row, (k, s)) in labelled.enumerate() {
            let colour = series_colour(k);
            let y = 56 + 24 * row as i32;
            if s.style != SeriesStyle::Markers {
                area.draw(&PathElement::new(
                    vec![(4, y), (32, y)],
                    colour.stroke_width(2),
                ))?;
            }
            if s.style != SeriesStyle::Line {
                area.draw(
                    &(EmptyElement::at((18, y)) + Polygon::new(marker_shape(k), colour.filled())),
                )?;
            }
            area.draw(&Text::new(
                s.label.as_str(),
                (40, y - 8),
                ("sans-serif", 14).into_font(),
            ))?;
        }
        Ok(())
    }
}

/// The marker of the `index`-th series as a polygon in pixels about the point: circle,
/// square, triangle, diamond, inverted triangle, plus, then again (with ten colours, the
/// first thirty series differ in colour or shape).
fn marker_shape(index: usize) -> Vec<(i32, i32)> {
    match index % 6 {
        0 => (0..12)
            .map(|k| {
                let a = std::f64::consts::PI * k as f64 / 6.0;
                (
                    (4.0 * a.cos()).round() as i32,
                    (4.0 * a.sin()).round() as i32,
                )
            })
            .collect(),
        1 => vec![(-3, -3), (3, -3), (3, 3), (-3, 3)],
        2 => vec![(0, -5), (4, 3), (-4, 3)],
        3 => vec![(0, -5), (4, 0), (0, 5), (-4, 0)],
        4 => vec![(0, 5), (4, -3), (-4, -3)],
        _ => vec![
            (-1, -5),
            (1, -5),
            (1, -1),
            (5, -1),
            (5, 1),
            (1, 1),
            (1, 5),
            (-1, 5),
            (-1, 1),
            (-5, 1),
            (-5, -1),
            (-1, -1),
        ],
    }
}

/// A vertical bar from `low` to `high` at `x` with 8-pixel caps.
fn draw_error_bar<DB: DrawingBackend, X: Ranged<ValueType = f64>, Y: Ranged<ValueType = f64>>(
    chart: &mut plotters::chart::ChartContext<
        '_,
        DB,
        plotters::coord::cartesian::Cartesian2d<X, Y>,
    >,
    x: f64,
    low: f64,
    high: f64,
    colour: RGBColor,
) -> DrawResult<DB> {
    let style = colour.stroke_width(1);
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(x, low), (x, high)],
        style,
    )))?;
    chart
        .draw_series([low, high].map(|end| {
            EmptyElement::at((x, end)) + PathElement::new(vec![(-4, 0), (4, 0)], style)
        }))?;
    Ok(())
}

/// The most decades a logarithmic axis spans; values further below the top are cut off.
pub const LOG_DECADES: f64 = 200.0;

/// The range of an axis covering `values` with a 5 % margin each side (in log space for a
/// logarithmic axis, where only positive values count).
fn axis_range(values: impl Iterator<Item = f64>, log: bool) -> Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && (!log || *v > 0.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if log {
        let (lo, hi) = if lo > hi { (1.0, 10.0) } else { (lo, hi) };
        let (lo, hi) = (lo.log10(), hi.log10());
        let (lo, hi) = if hi - lo < 1e-12 {
            (lo - 0.5, hi + 0.5)
        } else {
            (lo, hi)
        };
        let pad = 0.05 * (hi - lo);
        // The axis keeps its ends' ratio finite (plotters' ticks divide them) and normal:
        // at most LOG_DECADES decades, the upper end kept, within 1e±300.
        let top = (hi + pad).min(300.0);
        let bottom = (lo - pad).max(top - LOG_DECADES).max(-300.0);
        10f64.powf(bottom)..10f64.powf(top)
    } else {
        let (lo, hi) = if lo > hi { (0.0, 1.0) } else { (lo, hi) };
        let (lo, hi) = if hi - lo <= 1e-12 * hi.abs().max(lo.abs()) {
            // A single value v (or all equal): centre it in a range of width |v| (1 for v = 0).
            let half = if lo == 0.0 { 0.5 } else { 0.5 * lo.abs() };
            (lo - half, hi + half)
        } else {
            (lo, hi)
        };
        let pad = 0.05 * (hi - lo);
        lo - pad..hi + pad
    }
}

/// Tick text: up to six significant digits, exponent notation outside [1e-3, 1e5); a tick
/// within 10⁻⁹ of the axis `span` of zero (a rounding residue of the tick step) is "0".
fn tick_label(v: f64, span: f64) -> String {
    if v.abs() <= 1e-9 * span {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let magnitude = v.abs();
    if (1e-3..1e5).contains(&magnitude) {
        let scale = 10f64.powi(5 - magnitude.log10().floor() as i32);
        format!("{}", (v * scale).round() / scale)
    } else {
        let text = format!("{v:.2e}");
        let (mantissa, exponent) = text.split_once('e').expect("exponent format");
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        format!("{mantissa}e{exponent}")
    }
}

#[cfg(test)]
mod tests {
    use super::{axis_range, tick_label};

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(0.1 + 0.2, 1.0), "0.3");
        assert_eq!(tick_label(12345.0, 1e4), "12345");
        assert_eq!(tick_label(1e-5, 1e-5), "1e-5");
        assert_eq!(tick_label(-2.5e7, 1e8), "-2.5e7");
        assert_eq!(tick_label(0.0, 1.0), "0");
        assert_eq!(tick_label(-1.0 + 5.0 * 0.2, 1.4), "0");
        assert_eq!(tick_label(1e-9, 1e-6), "1e-9");
    }

    #[test]
    fn log_range_ignores_non_positive_values() {
        let r = axis_range([-3.0, 0.0, 1e-2, 1e2].into_iter(), true);
        assert!(r.start > 0.0 && r.start < 1e-2 && r.end > 1e2);
        // Symmetric padding in log space: start · end = 1e-2 · 1e2.
        assert!((r.start * r.end - 1.0).abs() < 1e-12);
    }

    #[test]
    fn degenerate_ranges_are_widened() {
        let close = |r: std::ops::Range<f64>, lo: f64, hi: f64| {
            assert!(
                (r.start - lo).abs() < 1e-12 && (r.end - hi).abs() < 1e-12,
                "{r:?}"
            );
        };
        close(axis_range([2.0, 2.0].into_iter(), false), 0.9, 3.1);
        close(axis_range([0.0].into_iter(), false), -0.55, 0.55);
        close(axis_range(std::iter::empty(), false), -0.05, 1.05);
        let r = axis_range([5.0].into_iter(), true);
        assert!(r.start < 5.0 && r.end > 5.0);
    }
}
