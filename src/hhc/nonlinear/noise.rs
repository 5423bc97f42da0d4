//! Sensor noise on the measured hub loads: white, Gaussian, seeded, added to every sample of
//! fz, mx and my before the harmonic filter, in the identification experiment and in every
//! controller run.
//!
//! # Level
//! The level `l` is the standard deviation of each **measured N/rev cosine and sine
//! coefficient**, as a fraction of its component's N/rev amplitude at trim `A_c` (the baseline
//! the run measures, noise-free, over the revolution before it starts). The one-revolution
//! Fourier filter of `M` samples turns a white per-sample noise of standard deviation `sigma`
//! into coefficients of standard deviation `sigma sqrt(2 / M)`
//! (`Var f_nc = (2/M)^2 sum sigma^2 cos^2 = 2 sigma^2 / M`), so each sample gets
//!
//! ```text
//! sigma_c = l A_c sqrt(M / 2)        (N for fz, N m for mx, my)
//! ```
//!
//! and the level means the same on any time step. At 2 deg steps (`M = 180`), a level of 5 %
//! is a per-sample noise of 47 % of the N/rev amplitude: broadband noise the filter averages
//! down, as a real rotating balance's.
//!
//! # Streams
//! Every run draws from its own ChaCha8 stream of the one seed ([`SensorNoise::sensor`]), so runs
//! that go in parallel stay independent and every result repeats to the bit. The noise is
//! additive and the filter linear: the measured harmonics are the noise-free ones plus those of
//! a filter fed with the noise alone ([`Sensor`]). A sensor attached mid-run fills that noise
//! filter with one revolution of fresh samples at the window's azimuths, which has the same
//! distribution as having measured that revolution with it.

use crate::error::InputError;
use crate::rotor::harmonics::FourierFilter;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The noise model of the hub-load sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorNoise {
    /// Standard deviation of each measured N/rev coefficient, fraction of its component's
    /// baseline N/rev amplitude (>= 0; 0: noise-free) [0].
    pub level: f64,
    /// Seed of every run's stream [1].
    pub seed: u64,
}

impl Default for SensorNoise {
    fn default() -> Self {
        Self {
            level: 0.0,
            seed: 1,
        }
    }
}

/// Stream numbers of the runs: the experiment's run `j` (0 baseline, 1..=6 the inputs), repeat
/// `r` of `repeats`, and the controller runs, apart from them.
pub fn experiment_stream(j: usize, r: usize, repeats: usize) -> u64 {
    (j * repeats + r) as u64
}

/// See [`experiment_stream`]: controller run `i` (0 open loop, 1 closed loop, 2 T-matrix).
pub fn controller_stream(i: usize) -> u64 {
    (1u64 << 32) + i as u64
}

impl SensorNoise {
    /// Check the level (`what`: the field or flag named in the message).
    pub fn validate(&self, what: &str) -> Result<(), InputError> {
        if !(self.level.is_finite() && (0.0..=10.0).contains(&self.level)) {
            return Err(InputError(format!(
                "{what} = {}: the sensor-noise level must be in [0, 10] (a fraction of the baseline N/rev amplitude)",
                self.level
            )));
        }
        Ok(())
    }

    /// True when the level is zero.
    pub fn is_off(&self) -> bool {
        self.level == 0.0
    }

    /// The sensor of one run on stream `stream`, for a filter of `steps_per_rev` samples and the
    /// baseline N/rev amplitudes `baseline_amp` `[fz, mx, my]` (N, N m); `None` when off.
    pub fn sensor(
        &self,
        baseline_amp: [f64; 3],
        steps_per_rev: usize,
        blades: usize,
        stream: u64,
    ) -> Option<Sensor> {
        if self.is_off() {
            return None;
        }
        let k = self.level * (steps_per_rev as f64 / 2.0).sqrt();
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(stream);
        let f = FourierFilter::new(steps_per_rev, &[blades]).ok()?;
        Some(Sensor {
            sigma: baseline_amp.map(|a| k * a),
            rng,
            blades,
            filters: [f.clone(), f.clone(), f],
        })
    }
}

/// The noise of one run's sensor: its per-sample standard deviations, its stream and the
/// harmonic filters of the noise alone.
#[derive(Debug, Clone)]
pub struct Sensor {
    sigma: [f64; 3],
    rng: ChaCha8Rng,
    blades: usize,
    filters: [FourierFilter; 3],
}

/// A standard normal deviate (Box-Muller).
pub fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.random::<f64>().max(f64::MIN_POSITIVE);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

impl Sensor {
    /// Draw one sample of noise at azimuth `psi_rad` into the noise filters.
    pub fn push(&mut self, psi_rad: f64) {
        for (f, s) in self.filters.iter_mut().zip(self.sigma) {
            let e = s * normal(&mut self.rng);
            f.push(psi_rad, e);
        }
    }

    /// Fill the window with one revolution of noise ending at azimuth `psi_now_rad`.
    pub fn fill(&mut self, psi_now_rad: f64) {
        let m = self.filters[0].samples_per_rev();
        let dpsi = 2.0 * std::f64::consts::PI / m as f64;
        for j in 0..m {
            self.push(psi_now_rad - (m - 1 - j) as f64 * dpsi);
        }
    }

    /// The noise's N/rev harmonics `[fz_c, fz_s, mx_c, mx_s, my_c, my_s]` over the window.
    pub fn y(&self) -> [f64; 6] {
        super::harmonic_pairs(&self.filters, self.blades)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The level is the standard deviation of the measured coefficients: over many independent
    /// windows the sample standard deviation of each coefficient is `l A_c` (to the sampling
    /// error of 4000 windows, 1.1 % rms; 4 % allowed), its mean zero, at two step sizes.
    #[test]
    fn level_is_the_standard_deviation_of_the_measured_harmonics() {
        let amp = [1500.0, 900.0, 2400.0];
        for m in [90, 180] {
            let noise = SensorNoise {
                level: 0.05,
                seed: 7,
            };
            let mut s = noise.sensor(amp, m, 4, 3).unwrap();
            let n = 4000;
            let mut sum = [0.0; 6];
            let mut sq = [0.0; 6];
            for w in 0..n {
                s.fill(0.3 + w as f64);
                let y = s.y();
                for i in 0..6 {
                    sum[i] += y[i];
                    sq[i] += y[i] * y[i];
                }
            }
            for i in 0..6 {
                let want = 0.05 * amp[i / 2];
                let mean = sum[i] / n as f64;
                let sd = (sq[i] / n as f64 - mean * mean).sqrt();
                assert!((sd / want - 1.0).abs() < 0.04, "m {m}, {i}: {sd} vs {want}");
                assert!(mean.abs() < 0.1 * want, "m {m}, {i}: mean {mean}");
            }
        }
    }

    /// Streams of one seed differ; the same stream repeats to the bit; off means no sensor; a
    /// bad level is refused with the field named.
    #[test]
    fn streams_are_independent_and_repeatable() {
        let noise = SensorNoise {
            level: 0.02,
            seed: 11,
        };
        let amp = [1.0e3; 3];
        let draw = |stream| {
            let mut s = noise.sensor(amp, 90, 4, stream).unwrap();
            s.fill(0.0);
            s.y()
        };
        assert_eq!(draw(5), draw(5));
        assert_ne!(draw(5), draw(6));
        assert_ne!(draw(experiment_stream(0, 0, 1)), draw(controller_stream(0)));
        assert!(SensorNoise::default().sensor(amp, 90, 4, 0).is_none());
        let bad = SensorNoise {
            level: -0.1,
            seed: 1,
        };
        let e = bad.validate("sensor_noise").unwrap_err().to_string();
        assert!(e.contains("sensor_noise") && e.contains("[0, 10]"), "{e}");
        assert!(SensorNoise {
            level: f64::NAN,
            seed: 1
        }
        .validate("x")
        .is_err());
    }
}
