use super::*;
use crate::hhc::identify::fit::fit_report;
use crate::hhc::identify::{identify, Method};
use rand::{Rng, SeedableRng};

/// Known 4-pole, 3-zero plant: poles -0.6 +- 2.94i (omega 3 rad/s, zeta 0.2) and
/// -4.8 +- 11.0i (omega 12 rad/s, zeta 0.4); dc gain 50 / 1296.
fn known() -> (Vec<f64>, Vec<f64>) {
    let q1 = [9.0, 1.2, 1.0];
    let q2 = [144.0, 9.6, 1.0];
    let mut den = vec![0.0; 5];
    for (i, a) in q1.iter().enumerate() {
        for (j, b) in q2.iter().enumerate() {
            den[i + j] += a * b;
        }
    }
    den.truncate(4);
    (den, vec![50.0, 20.0, 3.0, 0.5])
}

fn unit_step(den: &[f64], num: &[f64], dt: f64, k: usize) -> Vec<f64> {
    let tf = ChannelTf {
        t_scale_s: 1.0,
        den_tau: den.to_vec(),
        num_tau: num.to_vec(),
        cost: 0.0,
        iterations: 0,
    };
    let (a, b, c, d) = tf.realize();
    let sys = StateSpace::new(a, b, c, DMatrix::from_element(1, 1, d), None).unwrap();
    let t: Vec<f64> = (0..k).map(|i| i as f64 * dt).collect();
    let u = DMatrix::from_element(k, 1, 1.0);
    sys.lsim(&u, &t, None)
        .unwrap()
        .0
        .column(0)
        .iter()
        .copied()
        .collect()
}

fn sorted(mut p: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
    p.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    p
}

/// Noise-free step response (dt = 0.02 s, 400 samples): the four poles and the dc gain are
/// recovered to 1e-6 relative.
#[test]
fn noise_free_recovers_poles_and_dc_gain() {
    let (den, num) = known();
    let y = unit_step(&den, &num, 0.02, 400);
    let fit = tfest_channel(&y, 0.02, &TfestOptions::default()).unwrap();
    let want = sorted(roots(&den));
    let got = sorted(fit.poles());
    for (w, g) in want.iter().zip(&got) {
        assert!(
            (w - g).norm() < 1e-6 * w.norm(),
            "pole {g} vs {w}; fit {fit:?}"
        );
    }
    let dc = num[0] / den[0];
    assert!(
        (fit.dc_gain() - dc).abs() < 1e-6 * dc,
        "{} vs {dc}",
        fit.dc_gain()
    );
    let den_s = fit.den_s();
    for (w, g) in den.iter().zip(&den_s) {
        assert!((w - g).abs() < 1e-5 * w.abs(), "den {den_s:?} vs {den:?}");
    }
}

/// The same data with white measurement noise of 1 % of the peak response (uniform, seeded):
/// the fit's output-error cost is not above the true model's (the noise energy: measured
/// 1.369e-4 vs 1.389e-4, so the refinement reached the estimator's minimum, not a local one);
/// the dc gain stays within 2e-3 (measured 2.0e-4) and the slow (dominant) pole pair within 1 %
/// (measured 2.3e-3); the fast pair is less well determined by a step and is not
/// checked.
#[test]
fn noisy_data_stays_close() {
    let (den, num) = known();
    let y0 = unit_step(&den, &num, 0.02, 400);
    let mut y = y0.clone();
    let peak = y.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(42);
    for v in &mut y {
        *v += 0.01 * peak * rng.random_range(-1.0..1.0) * 3f64.sqrt();
    }
    let fit = tfest_channel(&y, 0.02, &TfestOptions::default()).unwrap();
    // The fit minimizes the output error: it must do at least as well as the true model, whose
    // cost is the noise energy.
    let noise: f64 = y.iter().zip(&y0).map(|(a, b)| (a - b).powi(2)).sum();
    eprintln!("noisy tfest: cost {:e}, noise energy {noise:e}", fit.cost);
    assert!(
        fit.cost <= noise,
        "cost {} above the true model's {noise}",
        fit.cost
    );
    let dc = num[0] / den[0];
    let e_dc = (fit.dc_gain() - dc).abs() / dc;
    eprintln!("noisy tfest: dc gain relative error {e_dc:e}");
    assert!(e_dc < 2e-3, "dc gain error {e_dc:e}");
    let want = sorted(roots(&den));
    let got = sorted(fit.poles());
    // Slow pair: the two poles nearest the origin.
    let slow = |p: &[Complex<f64>]| {
        let mut v = p.to_vec();
        v.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        v[0]
    };
    let (ws, gs) = (slow(&want), slow(&got));
    let e_slow = ((ws.re - gs.re).powi(2) + (ws.im.abs() - gs.im.abs()).powi(2)).sqrt() / ws.norm();
    eprintln!("noisy tfest: slow pole {gs} (true {ws}), relative error {e_slow:e}");
    assert!(
        e_slow < 1e-2,
        "slow pole {gs} vs {ws}: {e_slow:e}; all {got:?}"
    );
    assert!(fit.poles().iter().all(|p| p.re < 0.0));
}

fn mimo_data(seed: u64) -> (StateSpace, StepData) {
    let sys = crate::control::verify::random_stable(4, 6, 6, seed);
    let data = StepData {
        dt_s: 0.05,
        amplitude: vec![0.5f64.to_radians(); 6],
        y: Vec::new(),
    };
    let data = StepData {
        y: (0..6).map(|_| DMatrix::zeros(300, 6)).collect(),
        ..data
    };
    let sim = data.simulate(&sys).unwrap();
    (sys, sim)
}

/// Full MIMO identification of a known 6x6 plant with 4 states (each channel has at most 4
/// poles): tfest (144 states) and ERA both reproduce every step response with an NRMSE fit above
/// 99 %, and the balred (matchdc) reductions of each to 4 states too; the dc gains match.
#[test]
fn mimo_identification_reproduces_steps() {
    let (sys, data) = mimo_data(3);
    let tf = identify(&data, &Method::Tfest(TfestOptions::default()), 4).unwrap();
    assert_eq!(tf.full.nstates(), 144);
    let era = identify(&data, &Method::Era(Default::default()), 4).unwrap();
    assert_eq!(era.full.nstates(), 4, "hsv {:?}", era.hsv);
    for (name, id) in [("tfest", &tf), ("era", &era)] {
        let rep = fit_report(&data, &[("full", &id.full), ("reduced", &id.reduced)]).unwrap();
        let (wf, wr) = (rep.worst("full"), rep.worst("reduced"));
        eprintln!("mimo {name}: worst NRMSE fit full {wf} %, reduced {wr} %");
        assert!(
            wf > 99.0 && wr > 99.0,
            "{name}: worst fit full {wf} %, reduced {wr} %"
        );
        let g = sys.dcgain().unwrap();
        let gr = id.reduced.dcgain().unwrap();
        let e = (&gr - &g).norm() / g.norm();
        eprintln!("mimo {name}: reduced dc gain relative error {e:e}");
        assert!(e < 1e-3, "{name}: dc gain error {e:e}");
    }
}

#[test]
fn least_squares_matches_the_normal_equations_and_handles_rank_deficiency() {
    // full rank: a tall 200 x 4 system of badly scaled columns; the residual must be orthogonal
    // to every column (the normal equations) to round-off
    let x = DMatrix::from_fn(200, 4, |r, c| {
        let t = r as f64 / 199.0;
        t.powi(c as i32 + 1) * 10f64.powi(3 * c as i32) + (7.0 * t + c as f64).sin()
    });
    let y = DVector::from_fn(200, |r, _| (r as f64 * 0.1).cos() + 0.3);
    let b = least_squares(&x, &y).expect("full-rank solve");
    let res = &y - &x * &b;
    for c in 0..4 {
        let col = x.column(c);
        let rel = col.dot(&res).abs() / (col.norm() * y.norm());
        assert!(rel < 1e-12, "column {c}: residual not orthogonal ({rel:e})");
    }
    // rank 3: a repeated column; the SVD fallback returns the minimum-norm solution, which
    // splits the repeated column's weight equally and fits y exactly when y is in the range
    let mut xd = x.clone();
    let c0 = xd.column(0).clone_owned();
    xd.set_column(3, &c0);
    let yd = &xd * DVector::from_vec(vec![1.0, -2.0, 0.5, 1.0]);
    let bd = least_squares(&xd, &yd).expect("rank-deficient solve");
    assert!((bd[0] - bd[3]).abs() < 1e-8 * bd[0].abs(), "{bd}");
    assert!((&yd - &xd * &bd).norm() < 1e-9 * yd.norm());
}

/// A channel with nothing to identify (white noise, and a slow ramp that no record-length model
/// can settle): the fitted poles stay in the identifiable band, decay at least 0.02 per scaled
/// time unit (a time constant of five records) and at most the Nyquist speed pi / dt, so that
/// the realization keeps every digit of its eigenvalues. Unbounded, the search drifted to
/// coefficients of e^40 beside e^-4, whose roots came out on the imaginary axis (a 144-state
/// UH-60A model then failed the balanced reduction).
#[test]
fn poles_stay_in_the_identifiable_band_on_unidentifiable_data() {
    let dt = 0.0013;
    let k = 900;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let noise: Vec<f64> = (0..k).map(|_| rng.random_range(-1.0..1.0)).collect();
    let ramp: Vec<f64> = (0..k).map(|i| 1e3 * i as f64 / k as f64).collect();
    for (what, y) in [("noise", noise), ("ramp", ramp)] {
        let fit = tfest_channel(&y, dt, &TfestOptions::default()).unwrap();
        let slow = 0.02 / fit.t_scale_s;
        let fast = std::f64::consts::PI / dt;
        for p in fit.poles() {
            assert!(p.re.is_finite() && p.im.is_finite(), "{what}: pole {p}");
            assert!(
                p.re <= -slow * (1.0 - 1e-6),
                "{what}: pole {p} decays slower than {slow:.4} 1/s"
            );
            assert!(
                p.norm() <= 2.0 * fast * (1.0 + 1e-6),
                "{what}: pole {p} faster than the band ({fast:.1} rad/s)"
            );
        }
    }
}
