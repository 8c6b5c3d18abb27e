//! The shipped shear benchmarks are shear-32k and shear-1m of docs/benchmarks.md §3 exactly.

use grainflow::measure::peculiar_velocity;
use grainflow::scenario::{Interval, RunLength, Scenario};
use std::path::Path;

fn check(name: &str, per_axis: usize, steps: u64) {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../examples/bench/{name}.toml"));
    let built = Scenario::load(&path).unwrap().build().unwrap();
    let (p, d) = (&built.particles, &built.domain);
    assert_eq!(p.len(), per_axis.pow(3));
    let a = (std::f64::consts::PI / 3.0).cbrt();
    for axis in 0..3 {
        assert!((d.lengths()[axis] - per_axis as f64 * a).abs() < 1e-5);
        assert!(d.periodic[axis]);
    }
    assert!(d.walls.is_empty());
    assert_eq!(d.gravity.length(), 0.0);
    assert_eq!(d.shear_rate(), 1.0);
    assert!((p.solid_volume() / d.volume() - 0.5).abs() < 1e-5);
    assert!(p.mass.iter().all(|m| (m - 1.0).abs() < 1e-12));
    // Random part ⟨c_x²⟩ = 0.5 about u_x = γ̇ (y − y_c), within sampling error √(2/N)·0.5.
    let n = p.len() as f64;
    let c: Vec<_> = (0..p.len())
        .map(|i| peculiar_velocity(d, p.pos[i], p.vel[i]))
        .collect();
    for axis in 0..3 {
        let mean_sq = c.iter().map(|c| c[axis] * c[axis]).sum::<f64>() / n;
        assert!(
            (mean_sq - 0.5).abs() < 4.0 * 0.5 * (2.0 / n).sqrt(),
            "{name} {mean_sq}"
        );
    }
    assert!(p.momentum().length() < 1e-9 * n);
    assert_eq!(built.run.timestep, 1e-4);
    assert_eq!(built.run.length, RunLength::Steps(steps));
    assert_eq!(built.run.skin, 0.2);
    assert_eq!(built.output.snapshot_every, Interval::Off);
}

#[test]
fn shear_32k_matches_the_benchmark_definition() {
    check("shear-32k", 32, 2000);
}

#[test]
fn shear_1m_matches_the_benchmark_definition() {
    check("shear-1m", 100, 200);
}
