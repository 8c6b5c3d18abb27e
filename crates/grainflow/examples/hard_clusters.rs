//! The cluster-size question of §25.7: Fig. 25-10's gas (smooth spheres, e = 0.01,
//! ν = 0.1, γ̇ = 1, TC guard t_c) at any size, with the correlation length of its density
//! fluctuations measured against strain (docs/clustering.md).
//!
//! `cargo run --release -p grainflow --example hard_clusters -- OUT SIDE [STRAIN [GUARD [SEED]]]`
//! runs SIDE³ spheres (16 is the chapter's 4,096) from a simple cubic lattice to STRAIN
//! (default 90) with the collapse guard GUARD — a number is the TC model's t_c (default
//! 1e-5), `speed=V` the low_speed guard with collapse_speed V — and the initial velocities
//! drawn with random seed SEED (default 2), and writes
//! `OUT/clusters.csv`: at
//! every strain 2.5, the correlation length ℓ (wavelengths ≥ 2π/K_CUT) measured on two
//! grids (spacing ≈ 0.83 d and twice that, which must agree), ℓ over the box side, S of the
//! longest waves, the variance of the solid fraction on a 4³ grid, the temperature, the
//! collisions, all events (collisions, cell crossings, stale and horizon events) and the
//! fraction of collisions the guard made elastic; and at strains 10, 30, 60, 90 and
//! the last, `OUT/slab_STRAIN.png`: the spheres of the slab 0 ≤ z < SLAB_DEPTH seen along
//! the vorticity axis, as in Fig. 25-10.
//!
//! `… --example hard_clusters -- plot FIGURE.png LABEL=RUN …` draws ℓ against strain for
//! the RUNs (a run's OUT directory, or a `.csv` file of its rows), one line each.

use std::io::Write;

use grainflow::hard::bench::simple_cubic;
use grainflow::hard::config::{CollapseKind, HardConfig};
use grainflow::hard::HardEngine;
use grainflow::io::plot::{DiskPlot, Figure, Series, SeriesStyle};
use grainflow::measure::structure::solid_fraction_variance;
use grainflow::measure::StructureFactor;
use grainflow::Engine;

/// Largest wave number counted in the correlation length (in 1/d): clusters, not the
/// contact order of neighbours.
const K_CUT: f64 = 0.8;

/// Depth of the slab drawn in the slice images (in d): about Fig. 25-10's L/5 at 4,096
/// spheres, thin enough at 10⁶ that the disks stay apart.
const SLAB_DEPTH: f64 = 5.0;
/// Strains at which a slice image is drawn (besides the last).
const SLAB_STRAINS: [f64; 4] = [10.0, 30.0, 60.0, 90.0];

/// Smallest even grid size with spacing at most `spacing` over `length`.
fn grid(length: f64, spacing: f64) -> usize {
    let m = (length / spacing).ceil() as usize;
    m + m % 2
}

/// The (strain, ℓ) points of `run` (a `.csv` file, or a directory holding
/// `clusters.csv`), rows without a length left out.
fn lengths(run: &str) -> std::io::Result<Vec<(f64, f64)>> {
    let path = std::path::Path::new(run);
    let file = if path.extension().is_some_and(|e| e == "csv") {
        path.to_path_buf()
    } else {
        path.join("clusters.csv")
    };
    let text = std::fs::read_to_string(file)?;
    Ok(text
        .lines()
        .skip(1)
        .filter_map(|row| {
            let mut fields = row.split(',').map(|f| f.parse::<f64>().unwrap_or(f64::NAN));
            let (strain, length) = (fields.next()?, fields.next()?);
            length.is_finite().then_some((strain, length))
        })
        .collect())
}

/// Draws ℓ against strain for each `LABEL=RUN` into `figure`.
fn plot(figure: &str, runs: &[String]) -> std::io::Result<()> {
    let mut fig = Figure::new(
        "Correlation length of the density, e = 0.01, ν = 0.1",
        "strain γ̇t",
        "ℓ = 2π/⟨k⟩ of S(k) − 1 (diameters)",
    );
    for run in runs {
        let (label, dir) = run.split_once('=').unwrap_or((run, run));
        fig.series.push(Series::new(
            label,
            lengths(dir)?,
            SeriesStyle::LineAndMarkers,
        ));
    }
    fig.save(std::path::Path::new(figure), 900, 600)
        .map_err(std::io::Error::other)
}

fn main() -> std::io::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("plot") && args.len() >= 3 {
        return plot(&args[1], &args[2..]);
    }
    let (Some(out), Some(side)) = (args.first(), args.get(1)) else {
        eprintln!("usage: hard_clusters OUT SIDE [STRAIN [T_C | speed=V [SEED]]] | plot FIGURE.png LABEL=RUN …");
        std::process::exit(2);
    };
    let out = std::path::PathBuf::from(out);
    let side: usize = side.parse().expect("SIDE: a whole number");
    let strain: f64 = args.get(2).map_or(90.0, |s| s.parse().expect("STRAIN"));
    let guard = args.get(3).map_or("1e-5", String::as_str);
    let seed: u64 = args
        .get(4)
        .map_or(2, |s| s.parse().expect("SEED: a whole number"));
    std::fs::create_dir_all(&out)?;
    let (p, d) = simple_cubic(side, 0.1, 0.5f64.sqrt(), 1.0, seed);
    let length = d.lengths().x;
    let (fine, coarse) = (grid(length, 0.83), grid(length, 1.66));
    let dk = std::f64::consts::TAU / length;
    let cfg = match guard.strip_prefix("speed=") {
        Some(v) => HardConfig {
            collapse: CollapseKind::LowSpeed,
            collapse_speed: v.parse().expect("GUARD speed=V: a number"),
            ..HardConfig::smooth(0.01)
        },
        None => HardConfig {
            collapse_time: guard.parse().expect("GUARD: t_c, a number, or speed=V"),
            ..HardConfig::smooth(0.01)
        },
    };
    let mut e = HardEngine::new(p, d, cfg).expect("valid start");
    let mut f = std::fs::File::create(out.join("clusters.csv"))?;
    writeln!(
        f,
        "strain,length_fine,length_coarse,length_over_box,s_longest,solid_fraction_variance,\
         temperature,collisions,events,guarded_fraction"
    )?;
    let started = std::time::Instant::now();
    let rows = (strain / 2.5).round() as usize;
    for k in 0..=rows {
        let t = strain * k as f64 / rows as f64;
        e.advance_to(t);
        let measure = |m| {
            let sf = StructureFactor::measure(e.particles(), e.domain(), m).expect("periodic");
            sf.radial(dk)
        };
        let (radial, radial_coarse) = (measure(fine), measure(coarse));
        let length_fine = radial.correlation_length(K_CUT).unwrap_or(f64::NAN);
        let length_coarse = radial_coarse.correlation_length(K_CUT).unwrap_or(f64::NAN);
        let c = e.counters();
        writeln!(
            f,
            "{t},{length_fine},{length_coarse},{},{},{},{},{},{},{}",
            length_fine / length,
            radial.s[0],
            solid_fraction_variance(e.particles(), e.domain(), 4),
            e.temperatures().0,
            c.collisions,
            c.events(),
            c.guarded as f64 / c.collisions.max(1) as f64
        )?;
        f.flush()?;
        if k == rows || SLAB_STRAINS.iter().any(|&s| (s - t).abs() < 1e-9) {
            let title = format!(
                "{} spheres, e = 0.01, ν = 0.1, strain {t}; slab 0 ≤ z < {SLAB_DEPTH} d",
                e.particles().len()
            );
            let pixels = if side > 32 { 1400 } else { 900 };
            DiskPlot::depth_slab(title, e.particles(), e.domain(), SLAB_DEPTH)
                .save(&out.join(format!("slab_{t}.png")), pixels, pixels - 100)
                .map_err(std::io::Error::other)?;
        }
        eprintln!(
            "{} spheres, strain {t:.1}: ℓ = {length_fine:.3} ({length_coarse:.3} coarse), \
             L = {length:.2}, {:.0} s",
            e.particles().len(),
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
