//! Long no-overlap check (the 10⁷ collisions, too long for CI):
//! `cargo run --release -p grainflow --example hard_robustness -- [gas|shear] [COLLISIONS]`.
//! `gas`: 4,096 elastic smooth spheres at ν = 0.45; `shear`: 4,096 Walton spheres
//! (e = 0.8, μ = 0.5, β0 = 0.3) at ν = 0.4 in Lees–Edwards shear. Every 0.01 time units
//! the largest pair overlap is measured; prints the worst and exits 1 above 1e-9.

use grainflow::hard::bench::simple_cubic;
use grainflow::hard::config::{CollapseKind, HardConfig};
use grainflow::hard::HardEngine;
use grainflow::Engine;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let case = args.first().map_or("gas", String::as_str);
    let target: u64 = args
        .get(1)
        .map_or(10_000_000, |s| s.parse().expect("COLLISIONS"));
    let (p, d, cfg) = match case {
        "gas" => {
            let (p, d) = simple_cubic(16, 0.45, 1.0, 0.0, 1);
            let cfg = HardConfig {
                collapse: CollapseKind::None,
                ..HardConfig::smooth(1.0)
            };
            (p, d, cfg)
        }
        "shear" => {
            let (p, d) = simple_cubic(16, 0.4, 0.5f64.sqrt(), 1.0, 1);
            (p, d, HardConfig::walton(0.8, 0.5, 0.3))
        }
        _ => panic!("case is gas or shear"),
    };
    let e0 = p.kinetic_energy();
    let start = std::time::Instant::now();
    let mut e = HardEngine::new(p, d, cfg).expect("valid start");
    let mut worst: f64 = 0.0;
    let mut checks = 0u64;
    while e.counters().collisions < target {
        let t = e.time() + 0.01;
        e.advance_to(t);
        worst = worst.max(e.max_overlap());
        checks += 1;
    }
    let c = e.counters();
    println!(
        "{case}: {} collisions, {} events, {checks} overlap checks, worst overlap {worst:.3e}, \
         energy {e0:.6} -> {:.6}, guarded {}, {:.0} s",
        c.collisions,
        c.events(),
        e.particles().kinetic_energy(),
        c.guarded,
        start.elapsed().as_secs_f64()
    );
    if worst > 1e-9 {
        std::process::exit(1);
    }
}
