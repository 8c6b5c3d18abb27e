//! The static structure factor S(k) of the sphere centres and the correlation length of
//! their density fluctuations: a measure of clustering (Fig. 25-10, §25.7) that does not
//! depend on the box, as long as the clusters are smaller than it.
//!
//! S(k) = |Σ_j exp(−i k·x_j)|² / N. A gas without correlations (Poisson) has S = 1 at every
//! k ≠ 0; clusters of size ξ raise S at k ≲ 1/ξ; a lattice has S ≈ 0 below its first Bragg
//! peak. Here the centres are spread onto an M³ grid of the periodic frame
//! ([`ShearedFrame`], so Lees–Edwards boxes need no special case) with cloud-in-cell
//! weights, Fourier transformed, and corrected for the grid as Jing (ApJ 620:559, 2005)
//! does for the power spectrum: with W(q) = Π_i sinc²(q_i h_i/2) the window of one
//! cloud-in-cell deposit (h = L/M) and C(q) = Π_i (1 − ⅔ sin²(q_i h_i/2)) the aliased sum
//! of W² that a Poisson gas gives,
//!
//!   S(k) = (|ρ̂(q)|²/N − C(q)) / W(q)² + 1,
//!
//! which is 1 on average for a Poisson gas at every q and the exact S(k) wherever the
//! aliases of the correlated part are small. Only modes up to half the grid's Nyquist
//! wave number, |q_i| ≤ π M/(2 L_i), are used.
//!
//! The correlation length is 2π over the mean wave number of the excess S − 1
//! ([`RadialStructureFactor::correlation_length`]).

use glam::DVec3;
use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

use super::sheared_frame::ShearedFrame;
use crate::{Domain, Particles};

/// S at every mode of an M³ grid of a periodic box.
#[derive(Clone, Debug)]
pub struct StructureFactor {
    frame: ShearedFrame,
    grid: usize,
    /// S at frame mode n (n_i in [−M/2, M/2)), stored at index ((n_x mod M) M + n_y mod M) M + n_z mod M;
    /// NaN where the mode is beyond half the Nyquist wave number.
    s: Vec<f64>,
}

/// S(k) averaged over shells of |k|.
#[derive(Clone, Debug, PartialEq)]
pub struct RadialStructureFactor {
    /// Mean |k| of each shell's modes.
    pub k: Vec<f64>,
    /// Mean S of each shell.
    pub s: Vec<f64>,
    /// Standard error of each shell's mean (its modes' spread over √(modes/2): a real
    /// density has S(−k) = S(k)).
    pub error: Vec<f64>,
    /// Number of modes in each shell.
    pub modes: Vec<usize>,
}

impl StructureFactor {
    /// S of the centres of `p` on a `grid`³ mesh of `domain`, which must be periodic along
    /// every axis (`None` otherwise, or for fewer than two spheres or a grid under 4).
    pub fn measure(p: &Particles, domain: &Domain, grid: usize) -> Option<Self> {
        let frame = ShearedFrame::new(domain)?;
        if p.len() < 2 || grid < 4 {
            return None;
        }
        let m = grid;
        let mut rho = vec![Complex::new(0.0, 0.0); m * m * m];
        let cells = frame.lengths() / m as f64;
        for &x in &p.pos {
            let u = frame.coordinates(x) / cells;
            let base = u.floor();
            let f = u - base;
            let i0 = [
                base.x as usize % m,
                base.y as usize % m,
                base.z as usize % m,
            ];
            for corner in 0..8 {
                let mut index = 0;
                let mut weight = 1.0;
                for axis in 0..3 {
                    let up = (corner >> axis) & 1;
                    let i = (i0[axis] + up) % m;
                    index = index * m + i;
                    weight *= if up == 1 { f[axis] } else { 1.0 - f[axis] };
                }
                rho[index].re += weight;
            }
        }
        fft_3d(&mut rho, m);
        let n = p.len() as f64;
        let q_unit = std::f64::consts::TAU / frame.lengths();
        let half_nyquist = (m / 4) as i64;
        let s = (0..m * m * m)
            .map(|index| {
                let n_mode = mode_of(index, m);
                if n_mode.iter().any(|c| c.abs() > half_nyquist) {
                    return f64::NAN;
                }
                let (mut window, mut aliases) = (1.0, 1.0);
                for axis in 0..3 {
                    let half_angle = 0.5 * n_mode[axis] as f64 * q_unit[axis] * cells[axis];
                    let sinc = if half_angle == 0.0 {
                        1.0
                    } else {
                        half_angle.sin() / half_angle
                    };
                    window *= sinc * sinc;
                    aliases *= 1.0 - 2.0 / 3.0 * half_angle.sin().powi(2);
                }
                (rho[index].norm_sqr() / n - aliases) / (window * window) + 1.0
            })
            .collect();
        Some(StructureFactor { frame, grid, s })
    }

    /// The laboratory wave vector of frame mode `n` and S there (NaN beyond half the
    /// Nyquist wave number).
    pub fn at(&self, n: [i64; 3]) -> (DVec3, f64) {
        let m = self.grid as i64;
        let index = n.iter().fold(0, |acc, &c| acc * m + c.rem_euclid(m)) as usize;
        (self.wave_vector(n), self.s[index])
    }

    fn wave_vector(&self, n: [i64; 3]) -> DVec3 {
        let q = DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64) * std::f64::consts::TAU
            / self.frame.lengths();
        self.frame.wave_vector(q)
    }

    /// S averaged over shells of |k| of width `dk`, from the first shell above k = 0 up to
    /// the largest |k| every direction still reaches (half the Nyquist wave number of the
    /// coarsest axis).
    pub fn radial(&self, dk: f64) -> RadialStructureFactor {
        let m = self.grid;
        let k_max = (m / 4) as f64 * std::f64::consts::TAU / self.frame.lengths().max_element();
        let shells = (k_max / dk).floor() as usize;
        let (mut sum_k, mut sum_s, mut sum_s2) =
            (vec![0.0; shells], vec![0.0; shells], vec![0.0; shells]);
        let mut count = vec![0usize; shells];
        for index in 0..m * m * m {
            let s = self.s[index];
            let k = self.wave_vector(mode_of(index, m)).length();
            if s.is_nan() || k == 0.0 || k >= k_max {
                continue;
            }
            let shell = ((k / dk) as usize).min(shells - 1);
            sum_k[shell] += k;
            sum_s[shell] += s;
            sum_s2[shell] += s * s;
            count[shell] += 1;
        }
        let mut radial = RadialStructureFactor {
            k: Vec::new(),
            s: Vec::new(),
            error: Vec::new(),
            modes: Vec::new(),
        };
        for shell in (0..shells).filter(|&i| count[i] > 0) {
            let c = count[shell] as f64;
            let mean = sum_s[shell] / c;
            let variance = (sum_s2[shell] / c - mean * mean).max(0.0);
            radial.k.push(sum_k[shell] / c);
            radial.s.push(mean);
            radial.error.push((variance / (0.5 * c).max(1.0)).sqrt());
            radial.modes.push(count[shell]);
        }
        radial
    }

    /// The correlation length of the density fluctuations from S averaged over shells
    /// of width `dk`, over the shells with k ≤ `k_cut`
    /// ([`RadialStructureFactor::correlation_length`]).
    pub fn correlation_length(&self, dk: f64, k_cut: f64) -> Option<f64> {
        self.radial(dk).correlation_length(k_cut)
    }
}

impl RadialStructureFactor {
    /// The correlation length ℓ = 2π / ⟨k⟩ of the excess S − 1 over a gas without
    /// correlations, ⟨k⟩ = Σ k (S − 1) / Σ (S − 1) over the shells with k ≤ `k_cut` (the
    /// characteristic length of coarsening studies, with the Poisson level removed).
    /// Clusters of size ξ ≪ L give ℓ ∝ ξ whatever the box; clusters as large as the box
    /// give ℓ ≈ L. The cut keeps the short-range order of spheres in contact (k ≳ 2π/d)
    /// out, and makes ℓ independent of the grid as long as the grid reaches it.
    /// `None` unless Σ (S − 1) is above what a gas without correlations gives by
    /// chance, three of its standard deviations √(Σ 2/modes) (S of one mode of a Poisson
    /// gas is exponentially distributed about 1, with S(−k) = S(k)): such a gas has no
    /// length to measure.
    pub fn correlation_length(&self, k_cut: f64) -> Option<f64> {
        let kept = || (0..self.k.len()).filter(|&i| self.k[i] <= k_cut);
        let excess: f64 = kept().map(|i| self.s[i] - 1.0).sum();
        let error = kept()
            .map(|i| 2.0 / self.modes[i] as f64)
            .sum::<f64>()
            .sqrt();
        let moment: f64 = kept().map(|i| self.k[i] * (self.s[i] - 1.0)).sum();
        (excess > 3.0 * error && moment > 0.0).then(|| std::f64::consts::TAU * excess / moment)
    }
}

/// Frame mode n (components in [−M/2, M/2)) of flat grid index `index`.
fn mode_of(index: usize, m: usize) -> [i64; 3] {
    let signed = |i: usize| {
        let i = i as i64;
        if i >= (m as i64 + 1) / 2 {
            i - m as i64
        } else {
            i
        }
    };
    [
        signed(index / (m * m)),
        signed(index / m % m),
        signed(index % m),
    ]
}

/// In-place forward FFT of an M³ array stored with the last index fastest.
fn fft_3d(data: &mut [Complex<f64>], m: usize) {
    let fft = FftPlanner::new().plan_fft_forward(m);
    // Along the last axis the lines are contiguous.
    fft.process(data);
    let mut line = vec![Complex::new(0.0, 0.0); m];
    for stride in [m, m * m] {
        for start in (0..m * m * m).filter(|&i| (i / stride) % m == 0) {
            for (k, value) in line.iter_mut().enumerate() {
                *value = data[start + k * stride];
            }
            fft.process(&mut line);
            for (k, value) in line.iter().enumerate() {
                data[start + k * stride] = *value;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_3d_fft_matches_the_direct_sum() {
        let m = 6;
        let data: Vec<Complex<f64>> = (0..m * m * m)
            .map(|i| Complex::new((i as f64 * 0.37).sin(), 0.0))
            .collect();
        let mut fast = data.clone();
        fft_3d(&mut fast, m);
        for index in [1, 7, 50, 200] {
            let [a, b, c] = mode_of(index, m);
            let mut direct = Complex::new(0.0, 0.0);
            for (j, v) in data.iter().enumerate() {
                let [x, y, z] = [j / (m * m), j / m % m, j % m].map(|v| v as f64);
                let phase = -std::f64::consts::TAU * (a as f64 * x + b as f64 * y + c as f64 * z)
                    / m as f64;
                direct += v * Complex::from_polar(1.0, phase);
            }
            assert!((fast[index] - direct).norm() < 1e-9, "{index}");
        }
    }
}
