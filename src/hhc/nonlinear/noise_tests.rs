//! Sensor noise in the HHC loop on the quasi-static test rotor: the experiment's responses carry
//! the noise of two runs divided by the square root of the repeats, the open loop acts on
//! exactly what it measured, and the closed loop and T-matrix read the noisy harmonics while the
//! summary judges the noise-free ones.

use super::tests::{conv, designed, rotor, weights, TRIM};
use super::*;
use crate::hhc::nonlinear::experiment::{run_experiment, Experiment, ExperimentOptions};
use crate::hhc::nonlinear::noise::SensorNoise;
use crate::hhc::nonlinear::Sampling;

fn experiment(level: f64, repeats: usize) -> Experiment {
    let opts = ExperimentOptions {
        sampling: Sampling::PerRevolution,
        revs: 100,
        noise: SensorNoise { level, seed: 3 },
        repeats,
        ..ExperimentOptions::default()
    };
    run_experiment(&rotor(), TRIM, &conv(), &opts, &mut |_| {}).unwrap()
}

/// Standard deviation per output of the noisy responses minus the noise-free ones, over the six
/// inputs and every sample (one a revolution: non-overlapping windows, independent draws).
fn noise_sd(noisy: &Experiment, clean: &Experiment) -> [f64; 6] {
    std::array::from_fn(|i| {
        let mut sq = 0.0;
        let mut n = 0;
        for j in 0..6 {
            for k in 0..noisy.data.samples() {
                sq += (noisy.data.y[j][(k, i)] - clean.data.y[j][(k, i)]).powi(2);
                n += 1;
            }
        }
        (sq / n as f64).sqrt()
    })
}

/// A step response is a step run minus the baseline run, each measured through its own sensor:
/// its noise has standard deviation `sqrt(2 / repeats) l A_c` (A_c the baseline N/rev amplitude
/// of the output's component). Measured over 6 x 101 windows (sampling error about 4 % rms; 12 %
/// allowed) at one and four repeats, and the four-repeat noise is half the single one's.
#[test]
fn experiment_noise_is_two_runs_over_the_root_of_the_repeats() {
    let r = rotor();
    let amp = amplitudes(&r.y0);
    let clean = experiment(0.0, 1);
    let level = 0.05;
    let noisy1 = experiment(level, 1);
    // the noise-free record of a noisy experiment is the noise-free experiment, to the bit
    assert_eq!(noisy1.noise_free.y, clean.data.y);
    assert_ne!(noisy1.data.y, clean.data.y);
    let sd1 = noise_sd(&noisy1, &clean);
    let sd4 = noise_sd(&experiment(level, 4), &clean);
    for i in 0..6 {
        for (sd, reps) in [(sd1[i], 1.0), (sd4[i], 4.0)] {
            let want = (2.0_f64 / reps).sqrt() * level * amp[i / 2];
            assert!(
                (sd / want - 1.0).abs() < 0.12,
                "output {i}, {reps} repeats: {sd} vs {want}"
            );
        }
        eprintln!(
            "output {i}: sd1 {:.3}, sd4 {:.3} of sqrt(2) l A",
            sd1[i] / (2f64.sqrt() * level * amp[i / 2]),
            sd4[i] / (2f64.sqrt() * level * amp[i / 2])
        );
        let ratio = sd1[i] / sd4[i];
        assert!((ratio - 2.0).abs() < 0.25, "output {i}: ratio {ratio}");
    }
    // the noise-free experiment is the one without a sensor, to the bit
    let opts = ExperimentOptions {
        sampling: Sampling::PerRevolution,
        revs: 100,
        ..ExperimentOptions::default()
    };
    let plain = run_experiment(&r, TRIM, &conv(), &opts, &mut |_| {}).unwrap();
    assert_eq!(plain.data.y, clean.data.y);
}

/// The open loop measures the baseline once and holds `u = -K (y0 + e)`: the rotor's residual
/// is the design's `y_opt` moved by exactly `-G K e`, with `e` what the sensor added to the one
/// measurement (to rounding), and the summary's baseline is the noise-free `y0`.
#[test]
fn open_loop_acts_on_what_it_measured() {
    let r = rotor();
    let (p, d) = designed(&r);
    let opts = RunOptions {
        revs: 4,
        noise: SensorNoise {
            level: 0.05,
            seed: 9,
        },
        ..RunOptions::default()
    };
    let ctrl = open_loop(&p, &weights()).unwrap();
    let Controller::OpenLoop { gain } = &ctrl else {
        unreachable!()
    };
    let gk = DMatrix::from_fn(6, 6, |i, j| r.g[(i, j)]) * gain;
    let run = run_controller(&r, TRIM, &conv(), ctrl.clone(), &opts).unwrap();
    let s0 = run.samples[0];
    let e = DVector::from_fn(6, |i, _| s0.y_measured[i] - s0.y[i]);
    let shift = -(&gk * &e);
    let scale = r.y0.iter().map(|v| v * v).sum::<f64>().sqrt();
    assert!(e.norm() > 0.01 * scale, "noise {e}");
    for i in 0..6 {
        assert!((run.baseline_y[i] - r.y0[i]).abs() < 1e-9 * scale);
        let want = d.y_opt[i] + shift[i];
        assert!(
            (run.controlled_y[i] - want).abs() < 1e-8 * scale,
            "y[{i}]: {} vs {want}",
            run.controlled_y[i]
        );
    }
}

/// The closed loop and the T-matrix read the noisy harmonics: what they measured differs from
/// the rotor's harmonics by the sensor's noise (standard deviation `l A_c` per coefficient, 30
/// % allowed over 40 windows), they still cut the vibration, and with noise they no longer
/// reach the noise-free optimum exactly, though the residual stays within a few noise levels
/// of it.
#[test]
fn feedback_controllers_read_the_noisy_harmonics() {
    let r = rotor();
    let amp = amplitudes(&r.y0);
    let (p, d) = designed(&r);
    let level = 0.02;
    let opts = RunOptions {
        revs: 40,
        steady_tol: 0.0,
        ramp_revs: 0.0,
        noise: SensorNoise { level, seed: 5 },
        ..RunOptions::default()
    };
    let cl = Controller::ClosedLoop {
        compensator: d.compensator.clone(),
    };
    let tm = t_matrix(&p, &weights(), &opts, None).unwrap();
    for ctrl in [cl, tm] {
        let run = run_controller(&r, TRIM, &conv(), ctrl, &opts).unwrap();
        for (c, a) in amp.iter().enumerate() {
            let mut sq = 0.0;
            for s in &run.samples {
                for i in [2 * c, 2 * c + 1] {
                    sq += (s.y_measured[i] - s.y[i]).powi(2);
                }
            }
            let sd = (sq / (2 * run.samples.len()) as f64).sqrt();
            let want = level * a;
            assert!(
                (sd / want - 1.0).abs() < 0.3,
                "{} component {c}: {sd} vs {want}",
                run.controller
            );
        }
        let red = run.reduction_pct();
        eprintln!("{} with {level} noise: reductions {red:?}", run.controller);
        let off = (0..6)
            .map(|i| (run.controlled_y[i] - d.y_opt[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        let noise = level * amp.iter().map(|a| a * a).sum::<f64>().sqrt();
        assert!(
            off > 0.0 && off < 5.0 * noise,
            "{}: {off} vs {noise}",
            run.controller
        );
        for v in red {
            assert!(
                v > 100.0 * (1.0 - 5.0 * level),
                "{}: {red:?}",
                run.controller
            );
        }
    }
}
