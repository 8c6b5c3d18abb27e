//! Where a run's steady state begins: the start-up transient detected, not guessed.
//!
//! Method: MSER-5, the marginal standard error rule (White, Simulation 69, 323 (1997);
//! Franklin & White, Proc. Winter Simulation Conf. 2008) on batch means of five samples.
//! For each candidate truncation d (in batches, 0 ≤ d ≤ k/2 of k batches) it computes
//! MSER(d) = Σ_{j ≥ d} (b_j − b̄_d)² / (k − d)², the squared standard error of the mean of
//! what is kept as if the batches were independent, and keeps the d that minimises it: a
//! transient far from the steady mean inflates the sum more than cutting it shortens the
//! series. A series is taken to have reached a steady state only when
//!
//! - the minimum lies strictly inside the first half (a minimum at the edge means the
//!   series is still drifting at the midpoint: run longer), and
//! - the running mean has settled: the means of the two halves of what is kept agree within
//!   three of their combined standard errors (block averages, [`super::block_average`]).
//!
//! Several observables (the stress components and the temperature) are tested together and
//! the latest truncation of all of them is used. A series whose whole spread is at
//! round-off level ([`at_round_off`]: max − min ≤ [`ROUND_OFF`] × max |x|, e.g. P_xx of a
//! bed at rest) is steady from its first sample: MSER would read its last-digit drift as
//! a transient.

use super::block_average;
use serde::{Deserialize, Serialize};

/// Samples per batch mean (the "5" of MSER-5).
pub const BATCH: usize = 5;

/// Fewest batches for which a detection is attempted.
pub const MIN_BATCHES: usize = 10;

/// Agreement asked of the two halves' means, in combined standard errors.
pub const SETTLED_SIGMAS: f64 = 3.0;

/// Relative spread below which a series is constant up to round-off.
pub const ROUND_OFF: f64 = 1e-10;

/// True when `series` varies only at round-off level (see the module documentation).
pub fn at_round_off(series: &[f64]) -> bool {
    let (lo, hi, big) = series.iter().fold(
        (f64::INFINITY, f64::NEG_INFINITY, 0.0f64),
        |(lo, hi, big), &x| (lo.min(x), hi.max(x), big.max(x.abs())),
    );
    hi - lo <= ROUND_OFF * big
}

/// The outcome of a steady-state search over a sampled series.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SteadyState {
    /// Index of the first sample of the steady part (all series truncated together).
    pub start: usize,
    /// True when every observable passed both tests; otherwise `start` is only the best
    /// truncation found and `reason` says what failed.
    pub detected: bool,
    /// Why no steady state was accepted (`None` when detected).
    pub reason: Option<String>,
}

/// MSER truncation of one series, in samples, and whether its minimum lies inside the
/// first half. `None` when the series has fewer than [`MIN_BATCHES`] batches.
pub fn mser_truncation(series: &[f64]) -> Option<(usize, bool)> {
    let batches: Vec<f64> = series
        .chunks_exact(BATCH)
        .map(|c| c.iter().sum::<f64>() / BATCH as f64)
        .collect();
    let k = batches.len();
    if k < MIN_BATCHES {
        return None;
    }
    // Suffix sums of b and b² give each MSER(d) in O(1).
    let (mut s1, mut s2) = (0.0, 0.0);
    let mut suffix = vec![(0.0, 0.0); k + 1];
    for j in (0..k).rev() {
        s1 += batches[j];
        s2 += batches[j] * batches[j];
        suffix[j] = (s1, s2);
    }
    let half = k / 2;
    let mser = |d: usize| {
        let (s1, s2) = suffix[d];
        let m = (k - d) as f64;
        ((s2 - s1 * s1 / m) / (m * m)).max(0.0)
    };
    let best = (0..=half)
        .min_by(|&a, &b| mser(a).total_cmp(&mser(b)))
        .unwrap_or(0);
    Some((best * BATCH, best < half))
}

/// True when the two halves of `series` have means within [`SETTLED_SIGMAS`] combined
/// standard errors.
fn settled(series: &[f64]) -> bool {
    let (first, second) = series.split_at(series.len() / 2);
    match (block_average(first), block_average(second)) {
        (Some(a), Some(b)) => {
            let sigma = (a.std_error.powi(2) + b.std_error.powi(2)).sqrt();
            (a.mean - b.mean).abs() <= SETTLED_SIGMAS * sigma
        }
        _ => false,
    }
}

/// Finds the steady part shared by the named `observables` (all of equal length).
pub fn detect(observables: &[(&str, Vec<f64>)]) -> SteadyState {
    let n = observables.first().map_or(0, |(_, s)| s.len());
    let mut start = 0;
    let mut failures = vec![];
    for (name, series) in observables {
        if n >= BATCH * MIN_BATCHES && at_round_off(series) {
            continue;
        }
        match mser_truncation(series) {
            None => {
                return SteadyState {
                    start: n / 2,
                    detected: false,
                    reason: Some(format!(
                        "{n} samples are too few to detect a steady state (at least {} needed)",
                        BATCH * MIN_BATCHES
                    )),
                }
            }
            Some((d, inside)) => {
                start = start.max(d);
                if !inside {
                    failures.push(format!("{name} still drifts at mid-run"));
                }
            }
        }
    }
    for (name, series) in observables {
        if !at_round_off(&series[start..]) && !settled(&series[start..]) {
            failures.push(format!(
                "{name}: the two halves of the kept part differ by more than {SETTLED_SIGMAS} standard errors"
            ));
        }
    }
    SteadyState {
        start,
        detected: failures.is_empty(),
        reason: (!failures.is_empty()).then(|| failures.join("; ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};

    /// Unit white noise around `level(t)`.
    fn noisy(n: usize, seed: u64, level: impl Fn(usize) -> f64) -> Vec<f64> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|t| {
                level(t) + <StandardNormal as Distribution<f64>>::sample(&StandardNormal, &mut rng)
            })
            .collect()
    }

    #[test]
    fn an_exponential_transient_is_cut_near_where_it_fades() {
        // Relaxation from +20 with a time constant of 50 samples: below one noise unit
        // after about 150 samples.
        for seed in 0..4 {
            let x = noisy(2000, seed, |t| 20.0 * (-(t as f64) / 50.0).exp());
            let (d, inside) = mser_truncation(&x).unwrap();
            assert!(inside);
            assert!((75..=400).contains(&d), "seed {seed}: cut at {d}");
            let s = detect(&[("x", x)]);
            assert!(s.detected, "{:?}", s.reason);
            assert_eq!(s.start, d);
        }
    }

    #[test]
    fn a_stationary_series_keeps_nearly_everything() {
        let x = noisy(1000, 9, |_| 3.0);
        let s = detect(&[("x", x)]);
        assert!(s.detected);
        assert!(s.start <= 250, "cut at {}", s.start);
    }

    #[test]
    fn a_steady_ramp_is_not_steady() {
        let x = noisy(1000, 3, |t| 0.02 * t as f64);
        let s = detect(&[("x", x)]);
        assert!(!s.detected);
        assert!(s.reason.unwrap().contains("x"));
    }

    #[test]
    fn the_latest_truncation_of_several_observables_wins() {
        let fast = noisy(2000, 1, |t| 20.0 * (-(t as f64) / 10.0).exp());
        let slow = noisy(2000, 2, |t| 20.0 * (-(t as f64) / 80.0).exp());
        let (d_fast, _) = mser_truncation(&fast).unwrap();
        let (d_slow, _) = mser_truncation(&slow).unwrap();
        assert!(d_slow > d_fast);
        assert_eq!(detect(&[("a", fast), ("b", slow)]).start, d_slow);
    }

    #[test]
    fn a_series_drifting_at_round_off_is_steady() {
        // P_xx of a bed at rest: its last digits creep, the rest is fixed.
        let pxx: Vec<f64> = (0..200).map(|k| 5.0 + 1e-14 * k as f64).collect();
        let noise = noisy(200, 4, |_| 3.0);
        let s = detect(&[("P_xx", pxx), ("P_zz", vec![7.0; 200]), ("x", noise)]);
        assert!(s.detected, "{:?}", s.reason);
        assert!(s.start <= 50, "cut at {}", s.start);
        // A visible drift is still a drift.
        let ramp: Vec<f64> = (0..200).map(|k| 5.0 + 1e-3 * k as f64).collect();
        assert!(!detect(&[("P_xx", ramp)]).detected);
    }

    #[test]
    fn short_series_are_refused_with_a_reason() {
        let s = detect(&[("x", vec![1.0; 20])]);
        assert!(!s.detected);
        assert_eq!(s.start, 10);
        assert!(s.reason.unwrap().contains("too few"));
    }
}
