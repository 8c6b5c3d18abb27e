//! PNG figures decode to images of the requested size.

use std::path::Path;

use grainflow::io::plot::{DiskPlot, Figure, Series, SeriesStyle};

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

/// Width, height and RGB pixels of a PNG file. With `GRAINFLOW_KEEP_PLOTS=DIR` set, the
/// file is also copied to DIR for a person to look at.
fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
    if let Some(keep) = std::env::var_os("GRAINFLOW_KEEP_PLOTS") {
        std::fs::copy(path, Path::new(&keep).join(path.file_name().unwrap())).unwrap();
    }
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(bytes[..8], PNG_SIGNATURE);
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut pixels).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    pixels.truncate(info.buffer_size());
    (info.width, info.height, pixels)
}

fn distinct_colours(pixels: &[u8]) -> usize {
    let mut colours: Vec<[u8; 3]> = pixels.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    colours.sort_unstable();
    colours.dedup();
    colours.len()
}

#[test]
fn log_log_figure_with_error_bars_is_a_png() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("restitution.png");
    let velocities: Vec<f64> = (0..12).map(|k| 1e-3 * 2f64.powi(k)).collect();
    let measured: Vec<(f64, f64)> = velocities
        .iter()
        .map(|&v| (v, 0.9 * v.powf(-0.2)))
        .collect();
    let errors: Vec<f64> = measured.iter().map(|p| 0.15 * p.1).collect();
    let model: Vec<(f64, f64)> = velocities.iter().map(|&v| (v, v.powf(-0.2))).collect();
    let mut figure = Figure::new("Coefficient of restitution", "impact speed [m/s]", "e");
    figure.x_log = true;
    figure.y_log = true;
    figure.series = vec![
        Series::new("measured", measured, SeriesStyle::Markers).with_y_err(errors),
        Series::new("Hertz model", model, SeriesStyle::Line),
        Series::new(
            "",
            vec![(0.0, 1.0), (1e-2, 2.0)],
            SeriesStyle::LineAndMarkers,
        ),
    ];
    figure.save(&path, 800, 600).unwrap();
    let (w, h, pixels) = decode(&path);
    assert_eq!((w, h), (800, 600));
    // White background, black text and axes, three series colours and anti-aliased text.
    assert!(distinct_colours(&pixels) > 10);
    // The SVG twin: well-formed XML, its text as text, the legend beside the axes.
    let svg = std::fs::read_to_string(dir.path().join("restitution.svg")).unwrap();
    assert!(
        svg.contains("<svg") && svg.contains("width=\"800\""),
        "{}",
        &svg[..200]
    );
    let texts = well_formed(&svg);
    for text in [
        "impact speed [m/s]",
        "Coefficient of restitution",
        "measured",
        "Hertz model",
    ] {
        assert!(
            texts.iter().any(|t| t == text),
            "the SVG lacks the text `{text}`: {texts:?}"
        );
    }
    // Markers: the first series' are 12-gons, drawn as polygons (one per point drawn).
    assert!(
        svg.matches("<polygon").count() >= 12,
        "markers are polygons"
    );
}

/// Panics unless `xml` is one well-formed element tree: every tag closed in order, no
/// stray `<` or `>` outside tags (a check independent of the writer). Returns the text
/// between tags, trimmed, where there is some.
fn well_formed(xml: &str) -> Vec<String> {
    let mut texts = Vec::new();
    let mut open: Vec<&str> = Vec::new();
    let mut rest = xml;
    let mut roots = 0;
    while let Some(start) = rest.find('<') {
        let text = rest[..start].trim();
        if !text.is_empty() {
            texts.push(text.to_string());
        }
        assert!(
            !rest[..start].contains('>'),
            "stray `>` before {}",
            &rest[start..][..40.min(rest.len() - start)]
        );
        let tag_end = rest[start..].find('>').expect("an unclosed tag") + start;
        let tag = &rest[start + 1..tag_end];
        assert!(!tag.contains('<'), "`<` inside the tag {tag}");
        if tag.starts_with('?') || tag.starts_with('!') {
        } else if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(open.pop(), Some(name.trim()), "closing tag out of order");
        } else {
            if open.is_empty() {
                roots += 1;
            }
            if !tag.ends_with('/') {
                open.push(tag.split_whitespace().next().unwrap());
            }
        }
        rest = &rest[tag_end + 1..];
    }
    assert!(open.is_empty(), "unclosed elements {open:?}");
    assert_eq!(roots, 1, "one root element");
    texts
}

#[test]
fn linear_figure_of_one_point_has_a_usable_range() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("single.png");
    let mut figure = Figure::new("one point", "x", "y");
    figure.series.push(Series::new(
        "p",
        vec![(2.0, 2.0)],
        SeriesStyle::LineAndMarkers,
    ));
    figure.save(&path, 320, 240).unwrap();
    assert_eq!(decode(&path).0, 320);
}

#[test]
fn disk_plot_is_a_png_coloured_by_value() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("slice.png");
    let mut disks = Vec::new();
    for i in 0..10 {
        for j in 0..6 {
            let (x, y) = (0.5 + i as f64, 0.5 + j as f64 + 0.3 * (i % 2) as f64);
            disks.push((x, y, 0.45 - 0.02 * j as f64, x + y));
        }
    }
    // A disk crossing the left edge (periodic image) is cut at the axis.
    disks.push((0.0, 6.6, 0.4, f64::NAN));
    let plot = DiskPlot {
        title: "slice z = 0".into(),
        disks,
        x_range: (0.0, 10.0),
        y_range: (0.0, 7.0),
        value_label: "speed [m/s]".into(),
        value_range: None,
    };
    plot.save(&path, 900, 560).unwrap();
    let (w, h, pixels) = decode(&path);
    assert_eq!((w, h), (900, 560));
    assert!(distinct_colours(&pixels) > 50);
}
