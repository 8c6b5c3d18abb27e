//! Validation of steady simple shear against independent references (issue #5). Every
//! number is printed with `--nocapture`. Errors are block averages (Flyvbjerg–Petersen,
//! `measure::block_average`, plateau required) of series of interval means; σ_c is the
//! combined error √(σ_a² + σ_b²) of a difference.
//!
//! 1. `soft_spheres_converge_to_hard_spheres`: the chapter's §25.6 claim for its soft
//!    series. 108 frictionless spheres (fcc start, d = m = γ̇ = 1), ν = 0.4, e = 0.8:
//!    Walton–Braun loading/unloading (25.11, K2 = K1/e², Δt = t_c/12) at K1 = 10⁷ (largest
//!    overlap 0.2% of a radius) and 10⁶ (0.7%), against the event-driven engine with the
//!    smooth operator from the same spheres and start. Strain 20 discarded; then 600 per
//!    soft run and 1,500 per hard run averaged (two runs each at 10⁶ and hard, started at
//!    different offsets, pooled). For P_xx*, P_yy* and −P_xy*: every error below 1%; at
//!    K1 = 10⁷ within 2% of the hard value and within 3 σ_c of it; K1 = 10⁶ within 3 σ_c
//!    and 2% of K1 = 10⁷ (the chapter: insensitive to a tenfold change; whether the change
//!    is below one σ_c is printed, not asserted: with no true change at all that fails a
//!    third of the time). At every sample, every pair found overlapping by brute force
//!    over all pairs must be one the engine lists.
//! 2. `carnahan_starling_from_elastic_soft_spheres`: 256 elastic frictionless linear
//!    springs at ν = 0.3 and T ≈ 1 under a slow shear (γ̇σ/√T = 0.02): Z = P/(nT), instant
//!    by instant, within 2% of Carnahan–Starling's 3.974, its error below 0.5%, the
//!    temperature drifting by less than 5% over the run.
//! 3. `stress_does_not_depend_on_the_lees_edwards_phase`: the interval means of the
//!    K1 = 10⁷ run of test 1 (and of the hard run started at offset 0) in 4 bins of the
//!    shift phase offset/L_x; in every cycle each bin's mean minus the cycle's mean over
//!    the bins. The mean of that series over the cycles must be within 3 of its errors of
//!    zero, for each bin and each of P_xx*, P_yy*, −P_xy*.
//! 4. `runs_started_at_different_offsets_agree`: the K1 = 10⁶ and the hard runs of
//!    test 1, each started at offset 0 and at L_x/3 (one fcc cell, so that the lattice has
//!    no overlap across the sheared face): means within 3 σ_c, the soft errors first
//!    scaled by the 1.6 by which they were seen to underestimate the scatter (below).
//!    Measured: hard 0.22, 0.07, 0.04 σ_c; soft 2.98, 1.76, 2.71 blocked σ_c, i.e.
//!    1.9, 1.1, 1.7 scaled ones.
//!
//! Caveat on the errors: four independent 600-strain runs at K1 = 10⁶ (seed 11 at offsets
//! 0, L_x/3, 2L_x/3 and seed 12) scattered by about 1.6 times their block-averaged errors,
//! a 2.5 σ outlier or a correlation longer than the ~50 strain a run can resolve; the 3 σ_c
//! bounds may then be nearer 2 true σ. Softer than the pair tested the stiffness dependence
//! is resolved: K1 = 5·10⁵ gave P_yy* 1.25% ± 0.2% below hard (strain 2,500), and
//! 5·10⁵ → 5·10⁶ changed it by 1.9% = 3.1 σ_c.
//!
//! The linear velocity profile and the kinetic/collisional split of dilute and dense
//! flows are tested in `shear_flow.rs` and not repeated here.

use grainflow::hard::HardEngine;
use grainflow::measure::stress::entry;
use grainflow::measure::{block_average, BlockAverage, PressureTensor, Temperature};
use grainflow::scenario::{Built, EngineSetup, Scenario};
use grainflow::simulation::Schedule;
use grainflow::soft::{SoftEngine, SoftSettings};
use grainflow::{Domain, Engine, Particles, Simulation};
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;
use std::sync::OnceLock;
use std::time::Instant;

/// Density of unit-mass spheres of unit diameter, ρ_s = 6/π.
const DENSITY: f64 = 6.0 / PI;
/// Shear rate γ̇ of the Fig. 25-9 runs.
const RATE: f64 = 1.0;
/// Solid fraction and restitution of the soft/hard comparison.
const NU: f64 = 0.4;
const RESTITUTION: f64 = 0.8;
/// Reduced mass of two unit spheres.
const REDUCED_MASS: f64 = 0.5;
/// Strain discarded as start-up transient (the fcc lattice melts; the stress overshoots
/// about threefold near strain 2–3 and settles within about 10).
const TRANSIENT: f64 = 20.0;
/// Strain averaged by each soft run and by each of the two hard runs.
const SOFT_STRAIN: f64 = 600.0;
const HARD_STRAIN: f64 = 1500.0;
/// Strain between stress samples (20 per Lees–Edwards cycle, which is 1 in a cubic box).
const SAMPLE: f64 = 0.05;
/// The two loading stiffnesses K1, a factor ten apart.
const K_STIFF: f64 = 1e7;
const K_SOFT: f64 = 1e6;
/// Steps per binary contact time. A head-on Walton–Braun impact keeps e = 0.8 within ±0.3%
/// even at 10 steps, depending on where in a step the spheres first touch, and to 10⁻⁵
/// averaged over that phase.
const STEPS_PER_CONTACT: f64 = 12.0;

/// The 108-sphere scenario: fcc 3³ cells in a cube of solid fraction ν, γ̇ = 1, Gaussian
/// velocities of 0.5 on top of the streaming profile. `engine` is "soft" (Walton–Braun
/// K1 with K2 = K1/e², no friction, step `dt`) or "hard" (smooth operator, e).
fn shear_scenario(engine: &str, k1: f64, dt: f64) -> String {
    let edge = 3.0 * (2.0 * PI / (3.0 * NU)).cbrt();
    let (timestep, hard) = match engine {
        "soft" => (format!("timestep = {dt:e}"), String::new()),
        _ => (
            String::new(),
            format!(
                "[hard]\noperator = \"smooth\"\nrestitution = {RESTITUTION}\n\
                 sample_interval = {SAMPLE}\n"
            ),
        ),
    };
    format!(
        r#"
[run]
engine = "{engine}"
{timestep}
time = 1.0
seed = 11
[domain]
lo = [0.0, 0.0, 0.0]
hi = [{edge}, {edge}, {edge}]
periodic = [true, true, true]
shear = {{ rate = {RATE} }}
[[materials]]
name = "grain"
density = {DENSITY}
[[interactions]]
normal = {{ model = "walton_braun", loading = {k1:e}, restitution = {RESTITUTION} }}
[[particles]]
kind = "lattice"
lattice = "fcc"
solid_fraction = {NU}
diameter = 1.0
material = "grain"
velocity = {{ distribution = "gaussian", std = 0.5, zero_momentum = true }}
{hard}
"#
    )
}

fn build(text: &str) -> Built {
    Scenario::parse(text, Path::new("shear_validation.toml"))
        .and_then(|s| s.build())
        .unwrap()
}

/// Sets the Lees–Edwards offset of a built domain (before an engine is made from it).
fn with_offset(mut domain: Domain, offset: f64) -> Domain {
    domain.lees_edwards.as_mut().unwrap().offset = offset;
    domain
}

/// One stress sample in the chapter's units, P/(ρ_s σ² γ̇²), averaged over an interval of
/// strain [`SAMPLE`] starting at `time`, with the Lees–Edwards cycle coordinate
/// u = (offset₀ + γ̇ L_y t)/L_x (cycle ⌊u⌋, phase u − ⌊u⌋) of the interval's midpoint.
#[derive(Clone, Copy, Debug)]
struct Row {
    time: f64,
    u: f64,
    stress: [f64; 3],
    temperature: f64,
}

/// Names of the three stresses of a [`Row`].
const NAMES: [&str; 3] = ["P_xx*", "P_yy*", "-P_xy*"];

fn stress_star(p: &glam::DMat3) -> [f64; 3] {
    let s = DENSITY * RATE * RATE;
    [entry(p, 0, 0) / s, entry(p, 1, 1) / s, -entry(p, 0, 1) / s]
}

/// The cycle coordinate u of time `t` for a run started at `offset0` (closed form).
fn cycle_coordinate(domain: &Domain, offset0: f64, t: f64) -> f64 {
    let l = domain.lengths();
    (offset0 + RATE * l.y * t) / l.x
}

struct Run {
    label: String,
    rows: Vec<Row>,
    /// Largest overlap seen, as a fraction of the radius (soft only).
    max_overlap: f64,
    seconds: f64,
    detail: String,
}

impl Run {
    fn steady(&self) -> impl Iterator<Item = &Row> {
        self.rows.iter().filter(|r| r.time > TRANSIENT + 1e-9)
    }

    fn average(&self, c: usize) -> BlockAverage {
        let x: Vec<f64> = self.steady().map(|r| r.stress[c]).collect();
        let b = block_average(&x).unwrap();
        assert!(
            b.converged,
            "{}: {} has no error plateau ({} samples)",
            self.label, NAMES[c], b.samples
        );
        b
    }

    fn temperature(&self) -> BlockAverage {
        let x: Vec<f64> = self.steady().map(|r| r.temperature).collect();
        block_average(&x).unwrap()
    }

    fn print(&self) {
        let strain = self.steady().count() as f64 * SAMPLE;
        println!(
            "{}: strain {TRANSIENT} + {strain:.0}, {:.1} s, {}",
            self.label, self.seconds, self.detail
        );
        for (c, name) in NAMES.iter().enumerate() {
            let b = self.average(c);
            let rel = b.std_error / b.mean;
            println!(
                "    {name:7} {:.5} ± {:.5} ({:.2}%, blocks of {} samples); ±0.5% would take strain {:.0}",
                b.mean,
                b.std_error,
                100.0 * rel,
                b.block_size,
                strain * (rel / 0.005).powi(2)
            );
        }
        let t = self.temperature();
        println!("    T       {:.5} ± {:.5}", t.mean, t.std_error);
        // Start-up: the first strain of 20 in windows of 5 against the steady mean.
        let steady = self.average(1).mean;
        let windows: Vec<String> = (0..4)
            .map(|w| {
                let (a, b) = (5.0 * w as f64, 5.0 * (w + 1) as f64);
                let v: Vec<f64> = self
                    .rows
                    .iter()
                    .filter(|r| r.time > a && r.time <= b)
                    .map(|r| r.stress[1])
                    .collect();
                format!("{:.3}", v.iter().sum::<f64>() / v.len() as f64 / steady)
            })
            .collect();
        println!(
            "    P_yy* over strain 0–5, 5–10, 10–15, 15–20 / steady: {}",
            windows.join(", ")
        );
    }
}

/// Whether step `n` is a multiple of `k` (not `u64::is_multiple_of`, which is newer than
/// the workspace's rust-version 1.80).
fn on_stride(n: u64, k: u64) -> bool {
    n.checked_rem(k) == Some(0)
}

/// Binary contact time of the Walton–Braun law with constant K2 = K1/e²: a quarter
/// period on K1 and one on K2, (π/2) √(m*/K1) (1 + e).
fn walton_braun_contact_time(k1: f64) -> f64 {
    FRAC_PI_2 * (REDUCED_MASS / k1).sqrt() * (1.0 + RESTITUTION)
}

/// Overlapping pairs found by brute force over all pairs (nearest image from the domain,
/// no cells, no lists), and the largest overlap.
fn brute_force_contacts(p: &Particles, d: &Domain) -> (usize, f64) {
    let (mut count, mut worst) = (0, 0.0_f64);
    for a in 0..p.len() {
        for b in a + 1..p.len() {
            let gap = d.separation(p.pos[a], p.pos[b]).delta.length() - p.radius[a] - p.radius[b];
            if gap < 0.0 {
                count += 1;
                worst = worst.max(-gap);
            }
        }
    }
    (count, worst)
}

/// Time average of the pressure tensor over an interval, from states every few steps (an
/// instant holds only a couple of contacts: single instants would be mostly noise).
struct Accumulator {
    sum: glam::DMat3,
    temperature: f64,
    n: f64,
}

impl Accumulator {
    // No `Default`: glam's `DMat3::default()` is the identity.
    fn new() -> Self {
        Accumulator {
            sum: glam::DMat3::ZERO,
            temperature: 0.0,
            n: 0.0,
        }
    }

    fn add(&mut self, p: glam::DMat3, t: f64) {
        self.sum += p;
        self.temperature += t;
        self.n += 1.0;
    }

    fn take(&mut self) -> (glam::DMat3, f64) {
        let out = (self.sum * (1.0 / self.n), self.temperature / self.n);
        *self = Accumulator::new();
        out
    }
}

/// A soft run at loading stiffness `k1` started at Lees–Edwards offset `offset0`. Each row
/// averages the pressure tensor over a strain of [`SAMPLE`], taken every quarter of a
/// contact time; the largest overlap is watched at the same instants.
fn soft_run(k1: f64, offset0: f64) -> Run {
    let t_c = walton_braun_contact_time(k1);
    let dt = t_c / STEPS_PER_CONTACT;
    let built = build(&shear_scenario("soft", k1, dt));
    assert_eq!(built.particles.len(), 108);
    let radius = built.particles.radius[0];
    let domain = with_offset(built.domain, offset0);
    let lx = domain.lengths().x;
    let volume = domain.volume();
    let EngineSetup::Soft { laws, .. } = built.engine else {
        panic!("a soft scenario")
    };
    let mut eng = SoftEngine::new(
        built.particles,
        domain,
        laws,
        SoftSettings {
            dt,
            skin: built.run.skin,
        },
    )
    .expect("a valid engine");
    let clock = Instant::now();
    let every = (STEPS_PER_CONTACT / 4.0) as u64;
    let (mut max_overlap, mut checks, mut touching) = (0.0_f64, 0, 0);
    let mut acc = Accumulator::new();
    let mut rows = Vec::new();
    let end = TRANSIENT + SOFT_STRAIN;
    let mut k = 1;
    while (k as f64) * SAMPLE <= end + 1e-9 {
        let start = eng.time();
        let next = k as f64 * SAMPLE / RATE;
        while eng.time() < next - 0.5 * dt {
            eng.step();
            if on_stride(eng.step_count(), every) {
                let (p, d) = (eng.particles(), eng.domain());
                let contact = PressureTensor::contact_part(
                    volume,
                    eng.branch_forces().inspect(|(r, _)| {
                        max_overlap = max_overlap.max(2.0 * radius - r.length());
                    }),
                );
                acc.add(
                    PressureTensor::kinetic_part(p, d) + contact,
                    Temperature::measure(p, d).translational,
                );
            }
        }
        let (p, d) = (eng.particles(), eng.domain());
        // Independent check of the neighbour search: every overlapping pair is listed.
        let listed = eng.pair_contacts();
        let (brute, worst) = brute_force_contacts(p, d);
        assert_eq!(
            listed.len(),
            brute,
            "k1 {k1:e}: {brute} overlapping pairs, {} listed, at t = {} (offset {})",
            listed.len(),
            eng.time(),
            d.lees_edwards.unwrap().offset
        );
        max_overlap = max_overlap.max(worst);
        checks += 1;
        touching += brute;
        // The offset the domain carries against its closed form.
        let u = cycle_coordinate(d, offset0, eng.time());
        let phase = d.lees_edwards.unwrap().offset / lx;
        let wrapped = (u - u.floor() - phase).abs();
        assert!(
            wrapped.min(1.0 - wrapped) < 1e-9,
            "offset {phase} vs closed form {u}"
        );
        let (pressure, temperature) = acc.take();
        rows.push(Row {
            time: start + 1e-12,
            u: cycle_coordinate(d, offset0, 0.5 * (start + eng.time())),
            stress: stress_star(&pressure),
            temperature,
        });
        k += 1;
    }
    Run {
        label: format!("soft K1 = {k1:.0e}, offset {offset0:.4}"),
        rows,
        max_overlap: max_overlap / radius,
        seconds: clock.elapsed().as_secs_f64(),
        detail: format!(
            "Δt = {dt:.3e} = t_c/{STEPS_PER_CONTACT}, {} steps, largest overlap {:.3}% of R, \
             {:.2} touching pairs per check, all listed",
            eng.step_count(),
            100.0 * max_overlap / radius,
            touching as f64 / checks as f64
        ),
    }
}

/// A hard run (smooth operator, e = 0.8) from the same start, at offset `offset0`.
fn hard_run(offset0: f64) -> Run {
    let built = build(&shear_scenario("hard", 1.0, 0.0));
    let domain = with_offset(built.domain, offset0);
    let clock = Instant::now();
    let EngineSetup::Hard(config) = built.engine else {
        panic!("a hard scenario")
    };
    let every = config.sample_interval;
    let engine = HardEngine::new(built.particles, domain, config).unwrap();
    let mut eng = Simulation::from_engine(engine, Schedule::sampled_every(every));
    eng.advance_to((TRANSIENT + HARD_STRAIN) / RATE);
    let d = eng.domain().clone();
    let rows = eng
        .samples()
        .iter()
        .map(|s| {
            let mid = s.time - 0.5 * s.span;
            Row {
                time: s.time - s.span + 1e-12,
                u: cycle_coordinate(&d, offset0, mid),
                stress: stress_star(&s.pressure.total()),
                temperature: s.temperature.translational,
            }
        })
        .collect();
    let c = eng.hard().unwrap().counters();
    Run {
        label: format!("hard, offset {offset0:.4}"),
        rows,
        max_overlap: 0.0,
        seconds: clock.elapsed().as_secs_f64(),
        detail: format!(
            "{} collisions, {} guarded (TC), largest overlap {:.1e} of σ",
            c.collisions,
            c.guarded,
            eng.hard().unwrap().max_overlap()
        ),
    }
}

/// The runs tests 1, 3 and 4 share.
struct Runs {
    stiff: Run,
    soft: [Run; 2],
    hard: [Run; 2],
}

/// Offset of the second start: one fcc cell, L_x/3.
fn second_offset() -> f64 {
    build(&shear_scenario("hard", 1.0, 0.0)).domain.lengths().x / 3.0
}

fn runs() -> &'static Runs {
    static RUNS: OnceLock<Runs> = OnceLock::new();
    RUNS.get_or_init(|| {
        let clock = Instant::now();
        let a = second_offset();
        // Two threads: the stiff run alone (the longest), everything else on the other.
        let (stiff, (soft, hard)) = std::thread::scope(|s| {
            let stiff = s.spawn(|| soft_run(K_STIFF, 0.0));
            let rest = s.spawn(move || {
                let hard = [hard_run(0.0), hard_run(a)];
                let soft = [soft_run(K_SOFT, 0.0), soft_run(K_SOFT, a)];
                (soft, hard)
            });
            (stiff.join().unwrap(), rest.join().unwrap())
        });
        println!(
            "shared runs: {:.1} s wall on two threads",
            clock.elapsed().as_secs_f64()
        );
        let runs = Runs { stiff, soft, hard };
        for r in [
            &runs.stiff,
            &runs.soft[0],
            &runs.soft[1],
            &runs.hard[0],
            &runs.hard[1],
        ] {
            r.print();
        }
        runs
    })
}

/// Mean and error of the average of equally long independent runs.
fn pooled(runs: &[Run], c: usize) -> (f64, f64) {
    let n = runs.len() as f64;
    let (m, v) = runs.iter().fold((0.0, 0.0), |(m, v), r| {
        let b = r.average(c);
        (m + b.mean / n, v + (b.std_error / n).powi(2))
    });
    (m, v.sqrt())
}

#[test]
fn soft_spheres_converge_to_hard_spheres() {
    let r = runs();
    println!(
        "largest overlaps: K1 = {K_STIFF:.0e}: {:.3}% of R; K1 = {K_SOFT:.0e}: {:.3}%, {:.3}%",
        100.0 * r.stiff.max_overlap,
        100.0 * r.soft[0].max_overlap,
        100.0 * r.soft[1].max_overlap
    );
    assert!(
        r.stiff.max_overlap < 0.01,
        "the stiff overlaps must be a fraction of 1% of R"
    );
    for (c, name) in NAMES.iter().enumerate() {
        let (hard, hard_err) = pooled(&r.hard, c);
        let stiff = r.stiff.average(c);
        let (soft, soft_err) = pooled(&r.soft, c);
        let sigma_sh = stiff.std_error.hypot(hard_err);
        let sigma_ss = stiff.std_error.hypot(soft_err);
        let d_sh = stiff.mean - hard;
        let d_ss = stiff.mean - soft;
        println!(
            "{name}: hard {hard:.5} ± {hard_err:.5} ({:.2}%) | K1 {K_STIFF:.0e} {:.5} ± {:.5} ({:.2}%): \
             {:+.2}% of hard, {:.2} σ_c | K1 {K_SOFT:.0e} {soft:.5} ± {soft_err:.5} ({:+.2}% of hard): \
             tenfold stiffer changes it by {:+.2}% = {:.2} σ_c ({} one σ_c)",
            100.0 * hard_err / hard,
            stiff.mean,
            stiff.std_error,
            100.0 * stiff.std_error / stiff.mean,
            100.0 * d_sh / hard,
            d_sh.abs() / sigma_sh,
            100.0 * (soft / hard - 1.0),
            100.0 * d_ss / soft,
            d_ss.abs() / sigma_ss,
            if d_ss.abs() < sigma_ss { "within" } else { "beyond" }
        );
        for (what, rel) in [
            ("hard", hard_err / hard),
            ("stiff", stiff.std_error / stiff.mean),
            ("soft", soft_err / soft),
        ] {
            assert!(rel < 0.01, "{name}: {what} error {rel:.4} not below 1%");
        }
        assert!(
            d_sh.abs() < 0.02 * hard,
            "{name}: stiff soft {d_sh:+.5} from hard"
        );
        assert!(
            d_sh.abs() < 3.0 * sigma_sh,
            "{name}: stiff soft {d_sh:+.5} from hard, σ_c {sigma_sh:.5}"
        );
        assert!(
            d_ss.abs() < 0.02 * soft,
            "{name}: tenfold K1 changes it by {d_ss:+.5}"
        );
        assert!(
            d_ss.abs() < 3.0 * sigma_ss,
            "{name}: tenfold K1 changes it by {d_ss:+.5}, σ_c {sigma_ss:.5}"
        );
    }
}

/// Per-cycle bin means minus the cycle mean, for each of `bins` phase bins: the series
/// over complete cycles, for stress component `c`.
fn phase_deviations(run: &Run, c: usize, bins: usize) -> Vec<Vec<f64>> {
    use std::collections::BTreeMap;
    let mut cycles: BTreeMap<i64, Vec<(f64, f64)>> = BTreeMap::new();
    for r in run.steady() {
        let (sum, n) = &mut cycles
            .entry(r.u.floor() as i64)
            .or_insert(vec![(0.0, 0.0); bins])[((r.u - r.u.floor()) * bins as f64) as usize % bins];
        *sum += r.stress[c];
        *n += 1.0;
    }
    let mut out = vec![Vec::new(); bins];
    for cells in cycles.values().filter(|v| v.iter().all(|&(_, n)| n > 0.0)) {
        let means: Vec<f64> = cells.iter().map(|&(s, n)| s / n).collect();
        let all = means.iter().sum::<f64>() / bins as f64;
        for (b, m) in means.iter().enumerate() {
            out[b].push(m - all);
        }
    }
    out
}

fn check_phase(run: &Run) {
    let bins = 4;
    for (c, name) in NAMES.iter().enumerate() {
        let mean = run.average(c).mean;
        let series = phase_deviations(run, c, bins);
        let mut line = Vec::new();
        for (b, s) in series.iter().enumerate() {
            let d = block_average(s).unwrap();
            assert!(
                d.converged,
                "{}: {name} bin {b}: no error plateau",
                run.label
            );
            line.push(format!(
                "{:+.3}% ± {:.3}% ({:+.1} σ)",
                100.0 * d.mean / mean,
                100.0 * d.std_error / mean,
                d.mean / d.std_error
            ));
            assert!(
                d.mean.abs() < 3.0 * d.std_error,
                "{}: {name} in phase bin {b} deviates by {:+.5} ± {:.5}",
                run.label,
                d.mean,
                d.std_error
            );
        }
        println!(
            "{}, {name} ({} cycles), bins of offset/L_x [0, ¼), [¼, ½), [½, ¾), [¾, 1) vs the cycle mean: {}",
            run.label,
            series[0].len(),
            line.join(", ")
        );
    }
}

#[test]
fn stress_does_not_depend_on_the_lees_edwards_phase() {
    let r = runs();
    check_phase(&r.stiff);
    check_phase(&r.hard[0]);
}

/// How much the scatter of independent soft runs exceeded their blocked errors (module
/// documentation: four 600-strain runs at K1 = 10⁶ scattered by 1.6 times their errors).
const SOFT_ERROR_UNDERESTIMATE: f64 = 1.6;

#[test]
fn runs_started_at_different_offsets_agree() {
    let r = runs();
    for (pair, inflation) in [(&r.soft, SOFT_ERROR_UNDERESTIMATE), (&r.hard, 1.0)] {
        for (c, name) in NAMES.iter().enumerate() {
            let (a, b) = (pair[0].average(c), pair[1].average(c));
            let sigma = a.std_error.hypot(b.std_error);
            println!(
                "{} vs {}: {name} {:.5} ± {:.5} vs {:.5} ± {:.5}, difference {:.2} σ_c",
                pair[0].label,
                pair[1].label,
                a.mean,
                a.std_error,
                b.mean,
                b.std_error,
                (a.mean - b.mean).abs() / sigma
            );
            assert!((a.mean - b.mean).abs() < 3.0 * inflation * sigma);
        }
    }
}

/// Carnahan–Starling P/(n k T) of hard spheres.
fn carnahan_starling(nu: f64) -> f64 {
    (1.0 + nu + nu * nu - nu.powi(3)) / (1.0 - nu).powi(3)
}

#[test]
fn carnahan_starling_from_elastic_soft_spheres() {
    let (nu, k, rate) = (0.3, 2e6, 0.02);
    let edge = 4.0 * (2.0 * PI / (3.0 * nu)).cbrt();
    // Elastic linear spring: t_c = π √(m*/K), 20 steps per contact.
    let t_c = PI * (REDUCED_MASS / k).sqrt();
    let dt = t_c / 20.0;
    let text = format!(
        r#"
[run]
engine = "soft"
timestep = {dt:e}
time = 1.0
seed = 3
[domain]
lo = [0.0, 0.0, 0.0]
hi = [{edge}, {edge}, {edge}]
periodic = [true, true, true]
shear = {{ rate = {rate} }}
[[materials]]
name = "grain"
density = {DENSITY}
[[interactions]]
normal = {{ model = "linear", stiffness = {k:e}, restitution = 1.0 }}
[[particles]]
kind = "lattice"
lattice = "fcc"
solid_fraction = {nu}
diameter = 1.0
material = "grain"
velocity = {{ distribution = "gaussian", std = 1.0, zero_momentum = true }}
"#
    );
    let built = build(&text);
    let n_spheres = built.particles.len();
    assert_eq!(n_spheres, 256);
    let clock = Instant::now();
    let EngineSetup::Soft { laws, .. } = built.engine else {
        panic!("a soft scenario")
    };
    let mut eng = SoftEngine::new(
        built.particles,
        built.domain,
        laws,
        SoftSettings {
            dt,
            skin: built.run.skin,
        },
    )
    .expect("a valid engine");
    let density = n_spheres as f64 / eng.domain().volume();
    let (equilibrate, measure, sample) = (5.0, 50.0, 0.05);
    eng.advance_to(equilibrate);
    // Z = P/(nT) at an instant every quarter contact time, averaged over each sample.
    let every = 5;
    let steps = (sample / dt).round() as u64;
    let (mut z, mut temps, mut shear_sum, mut shear_n) = (Vec::new(), Vec::new(), 0.0, 0.0);
    while eng.time() < equilibrate + measure - 0.5 * dt {
        let (mut z_sum, mut t_sum, mut n) = (0.0, 0.0, 0.0);
        for _ in 0..steps {
            eng.step();
            if on_stride(eng.step_count(), every) {
                let p = PressureTensor::of(&mut eng).total();
                let pressure = (0..3).map(|i| entry(&p, i, i)).sum::<f64>() / 3.0;
                let t = Temperature::measure(eng.particles(), eng.domain()).translational;
                z_sum += pressure / (density * t);
                t_sum += t;
                n += 1.0;
                shear_sum -= entry(&p, 0, 1);
                shear_n += 1.0;
            }
        }
        z.push(z_sum / n);
        temps.push(t_sum / n);
    }
    let b = block_average(&z).unwrap();
    let cs = carnahan_starling(nu);
    let tenth = temps.len() / 10;
    let t_first = temps[..tenth].iter().sum::<f64>() / tenth as f64;
    let t_last = temps[temps.len() - tenth..].iter().sum::<f64>() / tenth as f64;
    let t_mean = temps.iter().sum::<f64>() / temps.len() as f64;
    let drift = t_last / t_first - 1.0;
    // Viscous heating between the two tenths, dT/dt = (2/3) (−P_xy) γ̇ / n for unit masses.
    let heating = 2.0 / 3.0 * (shear_sum / shear_n) * rate / density * 0.9 * measure / t_first;
    // Barker–Henderson diameter of the spring, d = σ − √(π T/(2K)): the softness bias
    // expected, for comparison only.
    let d_eff = 1.0 - (PI * t_mean / (2.0 * k)).sqrt();
    let cs_eff = carnahan_starling(nu * d_eff.powi(3));
    println!(
        "{n_spheres} elastic linear springs, ν = {nu}, K = {k:e}, Δt = t_c/20 = {dt:.3e}, γ̇ = {rate}: \
         γ̇σ/√T = {:.4}; T {t_first:.4} → {t_last:.4} (drift {:+.2}%; viscous heating {:+.2}%) over t = {measure} after {equilibrate}; \
         Z = {:.4} ± {:.4} ({:.2}%, blocks of {}; naive {:.4}) vs CS {cs:.4}: {:+.2}% \
         (CS at the Barker–Henderson diameter {d_eff:.5}: {cs_eff:.4}, {:+.2}%); {:.1} s",
        rate / t_mean.sqrt(),
        100.0 * drift,
        100.0 * heating,
        b.mean,
        b.std_error,
        100.0 * b.std_error / b.mean,
        b.block_size,
        b.naive_std_error,
        100.0 * (b.mean / cs - 1.0),
        100.0 * (b.mean / cs_eff - 1.0),
        clock.elapsed().as_secs_f64()
    );
    assert!(b.converged, "no error plateau");
    assert!(b.std_error < 0.005 * cs, "error {} too large", b.std_error);
    assert!(drift.abs() < 0.05, "temperature drift {drift}");
    assert!((b.mean / cs - 1.0).abs() < 0.02, "Z {} vs CS {cs}", b.mean);
}
