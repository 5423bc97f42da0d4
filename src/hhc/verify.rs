//! The HHC loop's verification case (`hhc verify --case hhc_quasi_static_optimum`): on the
//! quasi-static example rotor (`y = y0 + G u`, [`super::nonlinear::testplant::example_rotor`])
//! the static optimum of the LQG cost `J = y' Q y + u' R u` is `u* = -(G'QG + R)^-1 G'Q y0`, and
//! each controller run on the rotor (the fixed-gain open loop, the closed-loop LQG compensator,
//! the T-matrix with the exact T) must end on it: the residual's distance from
//! `y_opt = y0 + G u*` against |y0|. The T-matrix's input error shrinks by (1 - relaxation) per
//! update, the LQG's by its closed-loop poles. Measured: 7e-14, 4.5e-9 and 3.4e-11 of |y0|;
//! the tolerances 1e-9, 1e-6 and 1e-8 leave the closed loop's 80 revolutions room.

use super::lqg::{design, kalman, NoiseOptions};
use super::nonlinear::control::{open_loop, run_controller, t_matrix, Controller, RunOptions};
use super::nonlinear::testplant::{
    example_conversion, example_problem, example_rotor, example_weights, EXAMPLE_TRIM_M,
};
use crate::verify::{Case, Check};

fn optimum_checks() -> anyhow::Result<Vec<Check>> {
    let r = example_rotor();
    let p = example_problem(&r);
    let w = example_weights();
    let d = design(&p, &kalman(&p, &NoiseOptions::default())?, &w)?;
    let exact = RunOptions {
        revs: 80,
        steady_tol: 0.0,
        ramp_revs: 0.0,
        ..RunOptions::default()
    };
    let runs = [
        (
            "open_loop",
            open_loop(&p, &w)?,
            RunOptions {
                revs: 4,
                ..RunOptions::default()
            },
            1e-9,
        ),
        (
            "closed_loop",
            Controller::ClosedLoop {
                compensator: d.compensator.clone(),
            },
            exact,
            1e-6,
        ),
        (
            "t_matrix",
            t_matrix(&p, &w, &RunOptions { revs: 40, ..exact }, None)?,
            RunOptions { revs: 40, ..exact },
            1e-8,
        ),
    ];
    let y0 = r.y0.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut out = Vec::new();
    for (name, ctrl, opts, tol) in runs {
        let run = run_controller(&r, EXAMPLE_TRIM_M, &example_conversion(), ctrl, &opts)?;
        let dist = (0..6)
            .map(|i| (run.controlled_y[i] - d.y_opt[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        out.push(Check::with_scale(
            format!("{name}_residual_minus_optimum"),
            0.0,
            dist,
            y0,
            tol,
        ));
        let red = run.reduction_pct();
        out.push(Check::info(format!("{name}_fz_reduction_pct"), red[0]));
    }
    Ok(out)
}

/// The HHC loop's verification cases.
pub fn cases() -> Vec<Case> {
    vec![Case {
        name: "hhc_quasi_static_optimum",
        description: "open loop, closed-loop LQG and T-matrix on the quasi-static example rotor end on the LQG cost's static optimum y0 + G u* (analytic)",
        fast: true,
        run: optimum_checks,
    }]
}
