//! Shared rendering: embedded font, in-memory bitmap and PNG encoding, SVG text, atomic
//! writes.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::{
    BitMapBackend, DrawingArea, DrawingAreaErrorKind, DrawingBackend, IntoDrawingArea, SVGBackend,
};
use plotters::style::{register_font, FontStyle, WHITE};

use crate::error::{Error, Result};
use crate::io::atomic::{write_atomic, write_atomic_with};

/// DejaVu Sans, registered with plotters as the `sans-serif` family.
static FONT: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");

/// The result of drawing onto a plotters area of backend `DB`.
pub(super) type DrawResult<DB> =
    std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn register_embedded_font() {
    static REGISTER: Once = Once::new();
    REGISTER.call_once(|| {
        for style in [FontStyle::Normal, FontStyle::Bold] {
            if register_font("sans-serif", style, FONT).is_err() {
                panic!("the embedded DejaVu Sans font does not parse");
            }
        }
    });
}

/// Draws with `draw` on a white `width` × `height` canvas and writes it to `path` as an
/// 8-bit RGB PNG, atomically. A drawing failure is reported as [`Error::Io`] on `path`.
pub(super) fn save_png<F>(path: &Path, width: u32, height: u32, draw: F) -> Result<()>
where
    F: for<'a> FnOnce(&DrawingArea<BitMapBackend<'a>, Shift>) -> DrawResult<BitMapBackend<'a>>,
{
    register_embedded_font();
    let mut pixels = vec![0u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (width, height)).into_drawing_area();
        let drawn = root
            .fill(&WHITE)
            .and_then(|()| draw(&root))
            .and_then(|()| root.present());
        drawn.map_err(|e| drawing_failed(path, e))?;
    }
    write_atomic_with(path, |w| {
        let mut encoder = png::Encoder::new(w, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(std::io::Error::other)?;
        writer
            .write_image_data(&pixels)
            .map_err(std::io::Error::other)?;
        writer.finish().map_err(std::io::Error::other)
    })
}

/// Draws with `draw` on a white `width` × `height` canvas and writes it to `path` as SVG
/// (vector lines, text as `<text>` elements a journal's editor can restyle), atomically.
pub(super) fn save_svg<F>(path: &Path, width: u32, height: u32, draw: F) -> Result<()>
where
    F: for<'a> FnOnce(&DrawingArea<SVGBackend<'a>, Shift>) -> DrawResult<SVGBackend<'a>>,
{
    register_embedded_font();
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, (width, height)).into_drawing_area();
        root.fill(&WHITE)
            .and_then(|()| draw(&root))
            .and_then(|()| root.present())
            .map_err(|e| drawing_failed(path, e))?;
    }
    write_atomic(path, text.as_bytes())
}

/// The SVG twin of the PNG at `png`: the same name with extension `svg`.
pub fn svg_beside(png: &Path) -> std::path::PathBuf {
    png.with_extension("svg")
}

fn drawing_failed(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::io(
        path,
        std::io::Error::other(format!("drawing the figure failed: {e}")),
    )
}
