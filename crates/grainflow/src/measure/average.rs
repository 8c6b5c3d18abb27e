//! Block averaging (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)): the mean of a
//! correlated time series and an honest standard error for it.
//!
//! The series is halved repeatedly, each pair of neighbours replaced by its mean. At
//! level j (blocks of 2^j samples, m_j of them) the naive error of the block means,
//! s_j = sqrt(var_j / m_j), grows with j while the blocks are shorter than the correlation
//! time and then stays flat; its own uncertainty is s_j / sqrt(2 (m_j − 1)). The error
//! reported is s_j at the first level whose next two levels (where they exist) lie within
//! their uncertainty of it: the start of the plateau.

use serde::{Deserialize, Serialize};

/// Fewest blocks a level may have to enter the plateau search.
pub const MIN_BLOCKS: usize = 8;

/// Mean and standard error of a correlated series.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BlockAverage {
    /// Arithmetic mean of the samples.
    pub mean: f64,
    /// Standard error of the mean from the plateau of the blocking transformation.
    pub std_error: f64,
    /// Standard error as if the samples were independent, σ/√n (for comparison).
    pub naive_std_error: f64,
    /// Samples per block at the level chosen.
    pub block_size: usize,
    /// Number of samples.
    pub samples: usize,
    /// False when no plateau was found: the series is too short for its correlation
    /// time, and `std_error` (from the longest blocks) is a lower bound.
    pub converged: bool,
}

/// Naive standard error of the mean of `x` and its uncertainty.
fn naive_error(x: &[f64]) -> (f64, f64) {
    let m = x.len() as f64;
    let mean = x.iter().sum::<f64>() / m;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (m - 1.0);
    let s = (var / m).sqrt();
    (s, s / (2.0 * (m - 1.0)).sqrt())
}

/// Mean and blocked standard error of `series`; `None` for fewer than two samples.
pub fn block_average(series: &[f64]) -> Option<BlockAverage> {
    let n = series.len();
    if n < 2 {
        return None;
    }
    let mean = series.iter().sum::<f64>() / n as f64;
    // (block size, error, uncertainty of the error) per level.
    let mut levels = vec![];
    let mut x = series.to_vec();
    let mut size = 1;
    while levels.is_empty() || x.len() >= MIN_BLOCKS {
        let (s, ds) = naive_error(&x);
        levels.push((size, s, ds));
        x = x.chunks_exact(2).map(|c| 0.5 * (c[0] + c[1])).collect();
        size *= 2;
    }
    let plateau = (0..levels.len() - 1).find(|&j| {
        levels[j + 1..levels.len().min(j + 3)]
            .iter()
            .all(|&(_, s, ds)| s - levels[j].1 < ds)
    });
    let chosen = plateau.unwrap_or(levels.len() - 1);
    Some(BlockAverage {
        mean,
        std_error: levels[chosen].1,
        naive_std_error: levels[0].1,
        block_size: levels[chosen].0,
        samples: n,
        converged: plateau.is_some(),
    })
}

/// A mean with its standard error, written as `{ "value": …, "error": … }` (a NaN error
/// — too few samples — as `null`), the form of every measured scalar in summary.json.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Mean over all samples.
    #[serde(rename = "value")]
    pub mean: f64,
    /// Standard error of the mean from block averages (NaN with fewer than 2 samples).
    #[serde(rename = "error")]
    pub stderr: f64,
    /// Whether the block averages reached their plateau ([`BlockAverage::converged`]);
    /// false, `error` is a lower bound (or `null`: too few samples). A constant series
    /// (error exactly 0) counts as converged.
    #[serde(default)]
    pub converged: bool,
}

impl Estimate {
    /// Mean and block-averaged standard error of `values` (NaN for an empty series).
    pub fn of(values: &[f64]) -> Self {
        let mean = values.iter().sum::<f64>() / values.len() as f64;
        let blocks = block_average(values);
        Estimate {
            mean,
            stderr: blocks.map_or(f64::NAN, |b| b.std_error),
            converged: blocks.is_some_and(|b| b.converged || b.std_error == 0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};

    /// x_t = φ x_{t−1} + ε_t with unit-variance ε, started from the stationary law.
    fn ar1(phi: f64, n: usize, seed: u64) -> Vec<f64> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut eps = || -> f64 { StandardNormal.sample(&mut rng) };
        let mut x = eps() / (1.0 - phi * phi).sqrt();
        (0..n)
            .map(|_| {
                let now = x;
                x = phi * x + eps();
                now
            })
            .collect()
    }

    /// Exact standard error of the mean of n stationary AR(1) samples:
    /// Var(x̄) = (σ²/n) [(1+φ)/(1−φ) − 2φ (1 − φⁿ) / (n (1−φ)²)], σ² = 1/(1−φ²).
    fn ar1_error(phi: f64, n: usize) -> f64 {
        let nf = n as f64;
        let var = 1.0 / (1.0 - phi * phi);
        let factor = (1.0 + phi) / (1.0 - phi)
            - 2.0 * phi * (1.0 - phi.powi(n as i32)) / (nf * (1.0 - phi).powi(2));
        (var / nf * factor).sqrt()
    }

    #[test]
    fn correlated_ar1_error_matches_the_closed_form() {
        let (phi, n) = (0.9, 1 << 16);
        let exact = ar1_error(phi, n);
        for seed in 0..4 {
            let b = block_average(&ar1(phi, n, seed)).unwrap();
            let ratio = b.std_error / exact;
            println!(
                "seed {seed}: blocked {:.4e}, exact {exact:.4e} (ratio {ratio:.3}), naive {:.4e}, block {}",
                b.std_error, b.naive_std_error, b.block_size
            );
            assert!(b.converged);
            assert!((ratio - 1.0).abs() < 0.12, "ratio {ratio}");
            // The naive error misses the correlation by √((1+φ)/(1−φ)) ≈ 4.4.
            assert!(b.std_error > 3.0 * b.naive_std_error);
        }
    }

    #[test]
    fn independent_samples_keep_the_naive_error() {
        let n = 1 << 14;
        let b = block_average(&ar1(0.0, n, 7)).unwrap();
        let exact = ar1_error(0.0, n);
        println!(
            "white noise: blocked {:.4e}, exact {exact:.4e}",
            b.std_error
        );
        assert!(b.converged);
        assert!((b.std_error / exact - 1.0).abs() < 0.1);
        assert!(b.mean.abs() < 4.0 * exact);
    }

    #[test]
    fn short_series_are_handled() {
        assert!(block_average(&[1.0]).is_none());
        let b = block_average(&[1.0, 3.0]).unwrap();
        assert_eq!(b.mean, 2.0);
        assert!((b.std_error - 1.0).abs() < 1e-12);
        assert!(!b.converged);
    }
}
