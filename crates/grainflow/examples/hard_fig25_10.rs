//! Fig. 25-10: 4,096 smooth spheres with e = 0.01 in Lees–Edwards shear to strain 90.
//! `cargo run --release -p grainflow --example hard_fig25_10 -- [OUT_DIR [NU [STRAIN]]]`
//! writes, under OUT_DIR: `slice_start.csv` and `slice_end.csv` (x, y, z, r of the spheres
//! in the slab 0 ≤ z < L/5, the chapter's "1/5 of the total calculation space"),
//! `clustering.csv` (strain, variance of the local solid fraction on a 4³ grid, T,
//! collisions, guarded fraction) and `gr_start.csv`, `gr_end.csv` (g(r)). The PNG slices
//! are left to the plotting module (`io::plot`). ν defaults to 0.1 (the chapter gives none).

use std::io::Write;

use grainflow::hard::bench::simple_cubic;
use grainflow::hard::config::HardConfig;
use grainflow::hard::measure::{radial_distribution, solid_fraction_variance};
use grainflow::hard::HardEngine;
use grainflow::{Domain, Engine, Particles};

fn slice(path: &std::path::Path, p: &Particles, d: &Domain) -> std::io::Result<()> {
    let mut f = std::fs::File::create(path)?;
    writeln!(f, "x,y,z,r")?;
    let z_max = d.lo.z + d.lengths().z / 5.0;
    for (x, r) in p.pos.iter().zip(&p.radius) {
        if x.z < z_max {
            writeln!(f, "{},{},{},{r}", x.x, x.y, x.z)?;
        }
    }
    Ok(())
}

fn gr(path: &std::path::Path, p: &Particles, d: &Domain) -> std::io::Result<()> {
    let mut f = std::fs::File::create(path)?;
    writeln!(f, "r,g")?;
    for (r, g) in radial_distribution(p, d, 0.45 * d.lengths().min_element(), 200) {
        writeln!(f, "{r},{g}")?;
    }
    Ok(())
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
    slice(&out.join("slice_start.csv"), e.particles(), e.domain())?;
    gr(&out.join("gr_start.csv"), e.particles(), e.domain())?;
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
        writeln!(
            f,
            "{t},{},{},{},{}",
            solid_fraction_variance(e.particles(), e.domain(), 4),
            e.temperatures().0,
            c.collisions,
            c.guarded as f64 / c.collisions.max(1) as f64
        )?;
    }
    slice(&out.join("slice_end.csv"), e.particles(), e.domain())?;
    gr(&out.join("gr_end.csv"), e.particles(), e.domain())?;
    eprintln!(
        "wrote {} ({} collisions)",
        out.display(),
        e.counters().collisions
    );
    Ok(())
}
