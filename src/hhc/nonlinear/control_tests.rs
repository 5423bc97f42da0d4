//! The HHC loop on the quasi-static test rotor: the identification experiment recovers its gain,
//! and the three controllers reach the static optimum of the cost that the design predicts.

use super::*;
use crate::hhc::identify::era::EraOptions;
use crate::hhc::identify::Method;
use crate::hhc::lqg::{design, kalman, NoiseOptions};
use crate::hhc::nonlinear::experiment::{run_experiment, ExperimentOptions};
use crate::hhc::nonlinear::testplant::QuasiStaticRotor;
use crate::hhc::nonlinear::Sampling;
use std::f64::consts::PI;

pub(super) use crate::hhc::nonlinear::testplant::{
    example_conversion as conv, example_problem as problem, example_rotor as rotor,
    example_weights as weights, EXAMPLE_OMEGA_RAD_S as OMEGA, EXAMPLE_TRIM_M as TRIM,
};

/// The design problem of the test rotor and its LQG design with [`weights`].
pub(super) fn designed(r: &QuasiStaticRotor) -> (LqgProblem, crate::hhc::lqg::LqgDesign) {
    let p = problem(r);
    let est = kalman(&p, &NoiseOptions::default()).unwrap();
    let d = design(&p, &est, &weights()).unwrap();
    (p, d)
}

fn check_run(run: &ControlRun, u_opt: &[f64; 6], y_opt: &[f64; 6], tol: f64) {
    let red = run.reduction_pct();
    eprintln!(
        "{}: reductions fz {:.3} %, mx {:.3} %, my {:.3} %, max HHC {:.4} deg",
        run.controller,
        red[0],
        red[1],
        red[2],
        run.max_hhc_rad.to_degrees()
    );
    for r in red {
        assert!(r > 90.0, "{}: {red:?}", run.controller);
    }
    let un = u_opt.iter().map(|v| v * v).sum::<f64>().sqrt();
    let yn = run.baseline_y.iter().map(|v| v * v).sum::<f64>().sqrt();
    for i in 0..6 {
        assert!(
            (run.u_final_rad[i] - u_opt[i]).abs() < tol * un,
            "{} u[{i}]: {} vs {}",
            run.controller,
            run.u_final_rad[i],
            u_opt[i]
        );
        assert!(
            (run.controlled_y[i] - y_opt[i]).abs() < tol * yn,
            "{} y[{i}]: {} vs {}",
            run.controller,
            run.controlled_y[i],
            y_opt[i]
        );
    }
}

/// The experiment on the test rotor, sampled once per revolution with the step ramped over a
/// quarter revolution, identified by ERA: the reduced plant's dc gain is the rotor's `G` to
/// rounding, and the baseline is `y0`. The responses are those of a finite impulse response
/// (the step acts, ramped, during revolution 1 and fully from revolution 2, and shows one
/// revolution later: Markov parameters at 2 and 3 revolutions only, at most 18 states), which
/// ERA realizes exactly from 8 revolutions of data and balred's matchdc keeps at dc.
#[test]
fn experiment_on_the_test_rotor_recovers_its_gain() {
    let r = rotor();
    let opts = ExperimentOptions {
        sampling: Sampling::PerRevolution,
        revs: 8,
        ..ExperimentOptions::default()
    };
    let mut calls = 0;
    let exp = run_experiment(&r, TRIM, &conv(), &opts, &mut |_| calls += 1).unwrap();
    assert_eq!(calls, 7);
    assert_eq!(exp.data.samples(), 9);
    for i in 0..6 {
        assert!((exp.baseline_y[i] - r.y0[i]).abs() < 1e-9 * 1500.0);
    }
    let (plant, _) = exp
        .plant(&Method::Era(EraOptions::default()), 18, "test".into())
        .unwrap();
    let dc = plant.reduced.dcgain().unwrap();
    let err = (&dc - DMatrix::from_fn(6, 6, |i, j| r.g[(i, j)])).norm() / r.g.norm();
    eprintln!("identified dc gain: relative error {err:.3e}");
    assert!(err < 1e-8, "{err}");
    // the measured quasi-static gain (the last revolution's response over the amplitude) is the
    // rotor's G once the two-revolution delay has passed, and the record is settled
    let t = plant.quasi_static.as_ref().expect("measured gain");
    let err_t = (t - DMatrix::from_fn(6, 6, |i, j| r.g[(i, j)])).norm() / r.g.norm();
    assert!(err_t < 1e-9, "{err_t}");
    let s = exp.data.settling(exp.samples_per_rev()).unwrap();
    assert!(s < 1e-9, "{s}");
    // a T-matrix started from it: a measured gain of the wrong shape is bad input
    let p = problem(&r);
    assert!(t_matrix(&p, &weights(), &RunOptions::default(), Some(t)).is_ok());
    let wrong = DMatrix::zeros(5, 6);
    assert!(matches!(
        t_matrix(&p, &weights(), &RunOptions::default(), Some(&wrong)),
        Err(NonlinearError::Input(_))
    ));
}

/// Open loop: the static optimum `u* = -K y0` ramped on and held gives, two revolutions later,
/// exactly the residual the design predicts (`y_opt = y0 + G u*`).
#[test]
fn open_loop_reaches_the_static_optimum() {
    let r = rotor();
    let (p, d) = designed(&r);
    let opts = RunOptions {
        revs: 4,
        ..RunOptions::default()
    };
    let run = run_controller(&r, TRIM, &conv(), open_loop(&p, &weights()).unwrap(), &opts).unwrap();
    check_run(&run, &d.u_opt, &d.y_opt, 1e-9);
    assert_eq!(run.last_rev.len(), 24);
}

/// Closed loop: the LQG compensator on the exact plant (input changes as steps at the samples,
/// so that the two-delay model is exact) settles on the same static optimum.
#[test]
fn closed_loop_lqg_settles_on_the_static_optimum() {
    let r = rotor();
    let (_, d) = designed(&r);
    let opts = RunOptions {
        revs: 80,
        steady_tol: 0.0,
        ramp_revs: 0.0,
        ..RunOptions::default()
    };
    let ctrl = Controller::ClosedLoop {
        compensator: d.compensator.clone(),
    };
    let run = run_controller(&r, TRIM, &conv(), ctrl, &opts).unwrap();
    check_run(&run, &d.u_opt, &d.y_opt, 1e-4);
}

/// T-matrix with the exact T, relaxation 0.7, an update every 2 revolutions (changes as steps,
/// so each update measures the previous input exactly): the input error
/// shrinks by 0.3 per update, so 20 updates reach the optimum to about 0.3^20 = 3e-11.
#[test]
fn t_matrix_converges_to_the_static_optimum() {
    let r = rotor();
    let (p, d) = designed(&r);
    let opts = RunOptions {
        revs: 40,
        steady_tol: 0.0,
        ramp_revs: 0.0,
        ..RunOptions::default()
    };
    let run = t_matrix_run(&r, &p, &opts);
    check_run(&run, &d.u_opt, &d.y_opt, 1e-8);
    assert!(!run.steady && run.revs == 40, "{} revs", run.revs);
}

/// The T-matrix controller of the test weights on the test rotor.
fn t_matrix_run(r: &QuasiStaticRotor, p: &LqgProblem, opts: &RunOptions) -> ControlRun {
    let ctrl = t_matrix(p, &weights(), opts, None).unwrap();
    run_controller(r, TRIM, &conv(), ctrl, opts).unwrap()
}

/// Until steady: the T-matrix's error shrinks by 0.3 per update, so once two updates in a row
/// moved every component by less than `tol` of its baseline amplitude, what is left to the
/// optimum is at most 0.3 / 0.7 of the last move (below `tol`); the run stops there (after the
/// hold of `steady_hold_revs`), long before its limit, and the open loop (one ramped input) stops
/// within a few revolutions plus the hold.
#[test]
fn runs_stop_once_steady_within_the_tolerance() {
    let r = rotor();
    let (p, d) = designed(&r);
    let tol = 1e-3;
    let opts = RunOptions {
        revs: 40,
        steady_tol: tol,
        ramp_revs: 0.0,
        ..RunOptions::default()
    };
    let run = t_matrix_run(&r, &p, &opts);
    eprintln!("t-matrix steady after {} revolutions", run.revs);
    assert!(
        run.steady && run.revs < 40 && run.revs.is_multiple_of(2),
        "{}",
        run.revs
    );
    let base = amplitudes(&run.baseline_y);
    for (c, b) in base.iter().enumerate() {
        let e = (run.controlled_y[2 * c] - d.y_opt[2 * c])
            .hypot(run.controlled_y[2 * c + 1] - d.y_opt[2 * c + 1]);
        assert!(e < tol * b, "component {c}: {e} vs {}", tol * b);
    }
    assert_eq!(run.last_rev.len(), 24);
    let t_end = run.samples.last().map_or(0.0, |s| s.t_s);
    assert!(
        (t_end - run.revs as f64 * 2.0 * PI / OMEGA).abs() < 1e-9,
        "{t_end}"
    );
    let ol = run_controller(&r, TRIM, &conv(), open_loop(&p, &weights()).unwrap(), &opts).unwrap();
    // one ramped input: quiet from its second revolution on, then the hold
    assert!(
        ol.steady && ol.revs <= 4 + opts.steady_hold_revs,
        "open loop: {} revs",
        ol.revs
    );
    check_run(&ol, &d.u_opt, &d.y_opt, 1e-9);
}

/// A compensator whose sample time is not the loop's is refused as bad input.
#[test]
fn compensator_sample_time_mismatch_is_input_error() {
    let r = rotor();
    let (_, d) = designed(&r);
    let opts = RunOptions {
        sampling: Sampling::PerStep,
        ..RunOptions::default()
    };
    let ctrl = Controller::ClosedLoop {
        compensator: d.compensator,
    };
    let e = run_controller(&r, TRIM, &conv(), ctrl, &opts).unwrap_err();
    match e {
        NonlinearError::Input(ie) => assert!(ie.0.contains("sample time"), "{ie}"),
        other => panic!("not an input error: {other}"),
    }
}

/// The steady check against the residual: at a 99 % reduction (residual amplitude 1 % of the
/// baseline), a move of 0.4 % of the baseline passes the baseline bound (0.5 %) but is 40 % of
/// the residual, so the check is not quiet with `steady_rel_tol` 0.05 and is without it; a move
/// of 0.04 % of the baseline (4 % of the residual) is quiet under both.
#[test]
fn steady_check_compares_the_change_with_the_residual() {
    let baseline = [1000.0, 0.0, 0.0, 800.0, 600.0, 0.0];
    let residual = [10.0, 0.0, 0.0, 8.0, 6.0, 0.0];
    let moved = |d: f64| {
        let mut y = residual;
        y[0] += d * 1000.0;
        y
    };
    assert!(quiet_check(&moved(0.004), &residual, &baseline, 0.005, 0.0));
    assert!(!quiet_check(
        &moved(0.004),
        &residual,
        &baseline,
        0.005,
        0.05
    ));
    assert!(quiet_check(
        &moved(0.0004),
        &residual,
        &baseline,
        0.005,
        0.05
    ));
    assert!(!quiet_check(
        &moved(0.006),
        &residual,
        &baseline,
        0.005,
        0.0
    ));
}

/// Holding the trim: on the test rotor whose mean loads respond to the mean strokes (`J_m`) and to
/// the HHC input (`q |u|^2`), the open loop's input moves the last revolution's mean fz, mx, my
/// by exactly `q |u|^2` without the hold; with it (the rotor's own `J_m`, relaxation 0.5: with the
/// rotor's one-revolution delay the error obeys `e[k+1] = e[k] - 0.5 e[k-1]`, roots of modulus
/// 0.71) the change is gone to 1e-3 of that after 30 revolutions, the trim strokes have moved by
/// `-J_m^-1 q |u|^2`, and the N/rev result is the same to rounding (a mean stroke does not enter
/// the N/rev demodulation).
#[test]
fn trim_hold_restores_the_mean_loads() {
    use crate::hhc::nonlinear::output::mean_hub_change;
    use nalgebra::{Matrix3, Vector3};
    let jm = Matrix3::new(
        2.0e6, 1.0e5, -1.0e5, 3.0e4, 8.0e5, 2.0e4, -2.0e4, 1.0e4, 9.0e5,
    );
    let q = [4.0e6, -2.0e6, 3.0e6];
    let r = rotor().with_mean_response(jm, q);
    let p = problem(&r);
    let free = RunOptions {
        revs: 30,
        steady_tol: 0.0,
        ..RunOptions::default()
    };
    let held = RunOptions {
        hold_trim: Some(TrimHold {
            jacobian: std::array::from_fn(|i| std::array::from_fn(|j| jm[(i, j)])),
            relax: 0.5,
        }),
        ..free
    };
    let ctrl = open_loop(&p, &weights()).unwrap();
    let a = run_controller(&r, TRIM, &conv(), ctrl.clone(), &free).unwrap();
    let b = run_controller(&r, TRIM, &conv(), ctrl, &held).unwrap();
    let u2 = a.u_final_rad.iter().map(|v| v * v).sum::<f64>();
    let want = [100.0 * q[0] * u2 / r.mean[2], q[1] * u2, q[2] * u2];
    let (da, db) = (mean_hub_change(&a), mean_hub_change(&b));
    eprintln!("mean changes without the hold {da:?} (want {want:?}), with it {db:?}");
    for i in 0..3 {
        assert!(
            (da[i] - want[i]).abs() < 1e-9 * want[i].abs(),
            "{i}: {da:?}"
        );
        assert!(db[i].abs() < 1e-3 * want[i].abs(), "{i}: {db:?}");
    }
    let moved = Vector3::from_fn(|i, _| b.trim_final_m[i] - TRIM[i]);
    let expect = -(jm.try_inverse().unwrap() * Vector3::from(q)) * u2;
    assert!(
        (moved - expect).norm() < 1e-3 * expect.norm(),
        "{moved} vs {expect}"
    );
    assert_eq!(a.trim_final_m, TRIM);
    for i in 0..6 {
        assert!((a.controlled_y[i] - b.controlled_y[i]).abs() < 1e-9 * 1500.0);
    }
    // a singular Jacobian or a relaxation out of (0, 1] is bad input
    let mut bad = held;
    bad.hold_trim = Some(TrimHold {
        jacobian: [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]],
        relax: 0.5,
    });
    assert!(bad.validate().unwrap_err().0.contains("singular"));
    bad.hold_trim = Some(TrimHold {
        jacobian: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        relax: 1.5,
    });
    assert!(bad.validate().unwrap_err().0.contains("(0, 1]"));
}
