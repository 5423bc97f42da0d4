//! Harmonics of a periodic signal over the last revolution: a recursive (sliding-window) Fourier
//! filter, as used in HHC to extract the N/rev hub-load harmonics step by step (thesis sec. 3.2).
//!
//! # Equation
//! For a signal `f(psi)` sampled `M` times per revolution at azimuths `psi_k = psi_0 + k dpsi`,
//! `dpsi = 2 pi / M`, the harmonics over the window of the last `M` samples are
//!
//! ```text
//! f_0   = (1/M) sum_{j=k-M+1..k} f_j
//! f_nc  = (2/M) sum_{j=k-M+1..k} f_j cos(n psi_j),   f_ns = (2/M) sum f_j sin(n psi_j)
//! ```
//!
//! so that `f(psi) = f_0 + sum_n (f_nc cos n psi + f_ns sin n psi)` (docs/architecture.md
//! convention). The sliding update uses `psi_{k-M} = psi_k - 2 pi`, hence
//! `cos(n psi_{k-M}) = cos(n psi_k)`:
//!
//! ```text
//! f_nc(k) = f_nc(k-1) + (2/M) (f_k - f_{k-M}) cos(n psi_k)     (and likewise for sin, f_0)
//! ```
//!
//! which costs O(number of harmonics) per sample. To keep rounding from accumulating over long
//! runs, the sums are recomputed from the stored window once per revolution. For a signal whose
//! harmonics are all below `M/2` the window sums are exact (discrete orthogonality).

use std::f64::consts::PI;

/// Sliding-window Fourier filter of one scalar signal.
#[derive(Debug, Clone)]
pub struct FourierFilter {
    m: usize,
    harmonics: Vec<usize>,
    window: Vec<f64>,
    psi: Vec<f64>,
    next: usize,
    count: usize,
    mean: f64,
    cos: Vec<f64>,
    sin: Vec<f64>,
}

impl FourierFilter {
    /// A filter over `samples_per_rev` samples (>= 2) for the listed harmonic numbers (n >= 1;
    /// the mean is always kept).
    pub fn new(samples_per_rev: usize, harmonics: &[usize]) -> Result<Self, String> {
        if samples_per_rev < 2 {
            return Err(format!(
                "samples per revolution {samples_per_rev} must be >= 2"
            ));
        }
        if let Some(&n) = harmonics
            .iter()
            .find(|&&n| n == 0 || 2 * n >= samples_per_rev)
        {
            return Err(format!(
                "harmonic {n} must be in 1..{} for {samples_per_rev} samples per revolution",
                samples_per_rev.div_ceil(2)
            ));
        }
        Ok(Self {
            m: samples_per_rev,
            harmonics: harmonics.to_vec(),
            window: vec![0.0; samples_per_rev],
            psi: vec![0.0; samples_per_rev],
            next: 0,
            count: 0,
            mean: 0.0,
            cos: vec![0.0; harmonics.len()],
            sin: vec![0.0; harmonics.len()],
        })
    }

    /// Samples per revolution.
    pub fn samples_per_rev(&self) -> usize {
        self.m
    }

    /// True once a whole revolution of samples is in the window.
    pub fn is_full(&self) -> bool {
        self.count >= self.m
    }

    /// Add the sample `f` taken at azimuth `psi_rad` (successive samples `2 pi / M` apart).
    pub fn push(&mut self, psi_rad: f64, f: f64) {
        let old = self.window[self.next];
        let w = 1.0 / self.m as f64;
        let df = if self.is_full() { f - old } else { f };
        self.mean += w * df;
        for (i, &n) in self.harmonics.iter().enumerate() {
            let (s, c) = (n as f64 * psi_rad).sin_cos();
            self.cos[i] += 2.0 * w * df * c;
            self.sin[i] += 2.0 * w * df * s;
        }
        self.window[self.next] = f;
        self.psi[self.next] = psi_rad;
        self.next = (self.next + 1) % self.m;
        self.count += 1;
        if self.next == 0 && self.is_full() {
            self.recompute();
        }
    }

    fn recompute(&mut self) {
        let w = 1.0 / self.m as f64;
        self.mean = w * self.window.iter().sum::<f64>();
        for (i, &n) in self.harmonics.iter().enumerate() {
            let (mut c, mut s) = (0.0, 0.0);
            for (f, p) in self.window.iter().zip(&self.psi) {
                let (sn, cs) = (n as f64 * p).sin_cos();
                c += f * cs;
                s += f * sn;
            }
            self.cos[i] = 2.0 * w * c;
            self.sin[i] = 2.0 * w * s;
        }
    }

    /// Mean over the window.
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// `(cos, sin)` amplitudes of harmonic `n` (one of those given to [`Self::new`]).
    pub fn harmonic(&self, n: usize) -> Option<(f64, f64)> {
        let i = self.harmonics.iter().position(|&h| h == n)?;
        Some((self.cos[i], self.sin[i]))
    }

    /// Harmonic numbers kept.
    pub fn harmonics(&self) -> &[usize] {
        &self.harmonics
    }
}

/// Harmonics `(n, cos, sin)` for n = 0..=n_max of one revolution of equally spaced samples
/// `f[k]` at `psi_k = psi0 + 2 pi k / M` (n = 0 gives the mean in `cos`).
pub fn revolution_harmonics(f: &[f64], psi0_rad: f64, n_max: usize) -> Vec<(usize, f64, f64)> {
    let m = f.len();
    let w = 1.0 / m.max(1) as f64;
    (0..=n_max)
        .map(|n| {
            let (mut c, mut s) = (0.0, 0.0);
            for (k, v) in f.iter().enumerate() {
                let p = n as f64 * (psi0_rad + 2.0 * PI * k as f64 * w);
                c += v * p.cos();
                s += v * p.sin();
            }
            if n == 0 {
                (0, w * c, 0.0)
            } else {
                (n, 2.0 * w * c, 2.0 * w * s)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn signal(psi: f64) -> f64 {
        3.0 + 2.0 * (4.0 * psi).cos() - 1.5 * (4.0 * psi).sin()
            + 0.7 * (8.0 * psi).cos()
            + 0.2 * (3.0 * psi).sin()
    }

    #[test]
    fn sliding_filter_recovers_harmonics_exactly_after_one_revolution() {
        let m = 180;
        let mut f = FourierFilter::new(m, &[3, 4, 8]).unwrap();
        let dpsi = 2.0 * PI / m as f64;
        for k in 0..(5 * m + 37) {
            let psi = 0.3 + k as f64 * dpsi;
            f.push(psi, signal(psi));
            if f.is_full() {
                let (c4, s4) = f.harmonic(4).unwrap();
                assert!((f.mean() - 3.0).abs() < 1e-12, "mean {}", f.mean());
                assert!((c4 - 2.0).abs() < 1e-12 && (s4 + 1.5).abs() < 1e-12);
                let (c8, s8) = f.harmonic(8).unwrap();
                assert!((c8 - 0.7).abs() < 1e-12 && s8.abs() < 1e-12);
                let (c3, s3) = f.harmonic(3).unwrap();
                assert!(c3.abs() < 1e-12 && (s3 - 0.2).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn filter_tracks_a_step_change_within_one_revolution() {
        let m = 90;
        let mut f = FourierFilter::new(m, &[4]).unwrap();
        let dpsi = 2.0 * PI / m as f64;
        for k in 0..(4 * m) {
            let psi = k as f64 * dpsi;
            let a = if k < 2 * m { 1.0 } else { 5.0 };
            f.push(psi, a * (4.0 * psi).cos());
            if k + 1 == 2 * m + m / 2 {
                // half the window holds each amplitude
                let (c, _) = f.harmonic(4).unwrap();
                assert!((c - 3.0).abs() < 1e-12, "{c}");
            }
        }
        assert!((f.harmonic(4).unwrap().0 - 5.0).abs() < 1e-12);
    }

    #[test]
    fn revolution_harmonics_match_the_filter() {
        let m = 72;
        let psi0 = 0.1;
        let f: Vec<f64> = (0..m)
            .map(|k| signal(psi0 + 2.0 * PI * k as f64 / m as f64))
            .collect();
        let h = revolution_harmonics(&f, psi0, 8);
        assert!((h[0].1 - 3.0).abs() < 1e-12);
        assert!((h[4].1 - 2.0).abs() < 1e-12 && (h[4].2 + 1.5).abs() < 1e-12);
        assert!(h[5].1.abs() < 1e-12 && h[5].2.abs() < 1e-12);
    }

    #[test]
    fn harmonic_at_or_above_nyquist_is_refused() {
        assert!(FourierFilter::new(8, &[4]).is_err());
        assert!(FourierFilter::new(8, &[0]).is_err());
        assert!(FourierFilter::new(1, &[]).is_err());
    }
}
