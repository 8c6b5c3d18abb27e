//! Fig. 25-10: 4,096 smooth spheres with e = 0.01 in Lees–Edwards shear to strain 90.
//! `cargo run --release -p grainflow --example hard_fig25_10 -- [OUT_DIR [NU [STRAIN]]]`
//! writes, under OUT_DIR: `slice_start.csv` and `slice_end.csv` (x, y, z, r of the spheres
//! in the slab 0 ≤ z < L/5, the chapter's "1/5 of the total calculation space"),
//! `clustering.csv` (strain, variance of the local solid fraction on a 4³ grid, T,
//! collisions, guarded fraction) and `gr_start.csv`, `gr_end.csv` (g(r) to r = 6 d), and the figures
//! `slice_start.png`, `slice_end.png` (the slabs seen along z, disks coloured by depth z),
//! `clustering.png` (variance against strain) and `gr.png` (g(r) at start and end).
//! ν defaults to 0.1 (the chapter gives none).

use std::io::Write;

use grainflow::hard::bench::simple_cubic;
use grainflow::hard::config::HardConfig;
use grainflow::hard::HardEngine;
use grainflow::io::plot::{DiskPlot, Figure, Series, SeriesStyle};
use grainflow::measure::structure::{radial_distribution, solid_fraction_variance};
use grainflow::{Domain, Engine, Particles};

/// Writes the spheres of the slab 0 ≤ z < L/5 as `<name>.csv` and as the image `<name>.png`
/// (seen from +z, flow x to the right, gradient y up, coloured by depth z, higher z on top).
fn slice(
    out: &std::path::Path,
    name: &str,
    title: &str,
    p: &Particles,
    d: &Domain,
) -> std::io::Result<()> {
    let depth = d.lengths().z / 5.0;
    let plot = DiskPlot::depth_slab(format!("{title}; x flow, y gradient"), p, d, depth);
    let mut f = std::fs::File::create(out.join(format!("{name}.csv")))?;
    writeln!(f, "x,y,z,r")?;
    for &(x, y, r, z) in &plot.disks {
        writeln!(f, "{x},{y},{z},{r}")?;
    }
    plot.save(&out.join(format!("{name}.png")), 900, 760)
        .map_err(std::io::Error::other)
}

/// Writes g(r) out to six diameters as CSV and returns it.
fn gr(path: &std::path::Path, p: &Particles, d: &Domain) -> std::io::Result<Vec<(f64, f64)>> {
    let mut f = std::fs::File::create(path)?;
    writeln!(f, "r,g")?;
    let g = radial_distribution(p, d, 6.0, 240);
    for (r, g) in &g {
        writeln!(f, "{r},{g}")?;
    }
    Ok(g)
}

fn main() -> std::io::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = std::path::PathBuf::from(args.first().map_or(".", String::as_str));
    let nu: f64 = args.get(1).map_or(0.1, |s| s.parse().expect("NU"));
    let strain: f64 = args.get(2).map_or(90.0, |s| s.parse().expect("STRAIN"));
    std::fs::create_dir_all(&out)?;
    let (p, d) = simple_cubic(16, nu, 0.5f64.sqrt(), 1.0, 2);
    let cfg = HardConfig {
        collapse_time: 1e-5,
        ..HardConfig::smooth(0.01)
    };
    let mut e = HardEngine::new(p, d, cfg).expect("valid start");
    slice(
        &out,
        "slice_start",
        "Strain 0, slab 0 ≤ z < L/5",
        e.particles(),
        e.domain(),
    )?;
    let gr_start = gr(&out.join("gr_start.csv"), e.particles(), e.domain())?;
    let mut clustering = Vec::new();
    let mut f = std::fs::File::create(out.join("clustering.csv"))?;
    writeln!(
        f,
        "strain,solid_fraction_variance,temperature,collisions,guarded_fraction"
    )?;
    let steps = (strain * 4.0).round() as usize;
    for k in 0..=steps {
        let t = strain * k as f64 / steps as f64;
        e.advance_to(t);
        let c = e.counters();
        let var = solid_fraction_variance(e.particles(), e.domain(), 4);
        clustering.push((t, var));
        writeln!(
            f,
            "{t},{var},{},{},{}",
            e.temperatures().0,
            c.collisions,
            c.guarded as f64 / c.collisions.max(1) as f64
        )?;
    }
    slice(
        &out,
        "slice_end",
        &format!("Strain {strain}, slab 0 ≤ z < L/5"),
        e.particles(),
        e.domain(),
    )?;
    let gr_end = gr(&out.join("gr_end.csv"), e.particles(), e.domain())?;
    let title = format!(
        "Clustering: {} spheres, e = 0.01, ν = {nu}",
        e.particles().len()
    );
    let mut fig = Figure::new(
        title,
        "strain γ̇t",
        "variance of local solid fraction (4³ cells)",
    );
    fig.series
        .push(Series::new("", clustering, SeriesStyle::Line));
    fig.save(&out.join("clustering.png"), 900, 600)
        .map_err(std::io::Error::other)?;
    let mut fig = Figure::new("Radial distribution function", "r / d", "g(r)");
    fig.series
        .push(Series::new("strain 0", gr_start, SeriesStyle::Line));
    fig.series.push(Series::new(
        format!("strain {strain}"),
        gr_end,
        SeriesStyle::Line,
    ));
    fig.save(&out.join("gr.png"), 900, 600)
        .map_err(std::io::Error::other)?;
    eprintln!(
        "wrote {} ({} collisions)",
        out.display(),
        e.counters().collisions
    );
    Ok(())
}
