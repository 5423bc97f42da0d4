//! `inflow = "free-wake"` for the blade-element rotor (`hhc aero rotor`): the sections take the
//! free-vortex wake's induced velocity as their inflow.
//!
//! **Method.** The rotor of `[aero]` with rigid blades and prescribed pitch and flapping is run
//! as a [`FreeWake`] lifting line: every azimuth step the induced velocity of the whole wake
//! (Biot-Savart, one batched call) at the collocation points gives each section's angle of
//! attack, the airfoil tables of the sections (the same [`TablePolar`](super::polar::TablePolar) as `hhc aero rotor` with
//! the other inflow models; `[wake] polar` is overridden to `"table"`) give c_l, c_d, and
//! Kutta-Joukowski the bound circulation that is shed into the wake (docs/wake.md). The
//! spanwise stations, azimuth step and wake length are `[wake]`'s (`trailers`, `dpsi_deg`,
//! `revs`, ...); `aero.revolutions` revolutions are marched from an impulsive start and the
//! totals are the means over the last half of them (at least one revolution): the coarse hover
//! free wake is aperiodic after about one revolution, so a revolution-to-revolution periodicity
//! test (`periodic_tolerance`) is reported in `converged` but is not required.
//!
//! Outputs as the other inflow models: thrust, torque, power, C_T, C_P, figure of merit
//! FM = C_T^(3/2)/(sqrt 2 C_P), the inflow distribution lambda_i(r, psi) = -v_z/(Omega R) at the
//! collocation points of blade 1 over the last revolution and its area mean over the blade
//! annulus (root cut-out to tip), the blade-1 section records of the last revolution.
//!
//! Not available with the free wake (bad input): `aero.dynamic_stall` (the wake's lifting line
//! is quasi-steady) and `aero.tip_loss` (the free wake models the tip vortex itself; a Prandtl
//! factor would count the loss twice). `aero.elements`, `spacing` and `azimuth_step_deg` are not
//! used. `[wake] peters_he_blend` blends the blade inflow with Peters-He ([`super::blend`]).

use super::eval::Evaluator;
use super::rotor::FreeWake;
use super::WakeError;
use crate::aero::airfoil::{AirfoilTable, Coeffs};
use crate::aero::rotor::{ElementRecord, RotorRun, RotorTotals};
use crate::aero::AeroError;
use crate::model::rotor::{RotorModel, WakePolar};
use std::f64::consts::PI;

/// The evaluator `[wake] velocity` asks for (direct f32 on `backend`, f64 reference, treecode).
pub fn evaluator_of(model: &RotorModel, backend: crate::compute::Backend) -> Evaluator {
    Evaluator::for_options(&model.wake, backend)
}

fn aero_err(e: WakeError) -> AeroError {
    match e {
        WakeError::Input(i) => AeroError::Input(i.0),
        o => AeroError::Numerical(format!("free-wake inflow: {o}")),
    }
}

/// Run the rotor of `model` with the free-wake inflow; `resolve` gives the airfoil tables.
pub fn run(
    model: &RotorModel,
    resolve: &dyn Fn(&str) -> Result<AirfoilTable, AeroError>,
    eval: Evaluator,
) -> Result<RotorRun, AeroError> {
    model.validate()?;
    model.aero.validate()?;
    let a = &model.aero;
    if a.dynamic_stall {
        return Err(AeroError::Input(
            "rotor model: aero.dynamic_stall = true is not available with aero.inflow = \"free-wake\" (quasi-steady lifting line); set it false".into(),
        ));
    }
    if a.tip_loss {
        return Err(AeroError::Input(
            "rotor model: aero.tip_loss = true is not available with aero.inflow = \"free-wake\" (the wake models the tip vortex); set it false".into(),
        ));
    }
    if a.revolutions < 2 {
        return Err(AeroError::Input(format!(
            "rotor model: aero.revolutions: {} must be >= 2 with aero.inflow = \"free-wake\"",
            a.revolutions
        )));
    }
    let mut opts = model.wake.clone();
    opts.physics.polar = WakePolar::Table;
    let mut w = FreeWake::with_resolver(model, &opts, eval, resolve).map_err(aero_err)?;
    let per_rev = (360.0 / opts.numerics.dpsi_deg).round() as usize;
    let np = w.span().panels();
    let nb = model.blades;
    let rho = model.atmosphere.density_kg_m3;
    let big_r = model.radius_m;
    let area = PI * big_r * big_r;
    let vt = model.tip_speed_m_s();
    let coeff = |t: f64, q: f64| {
        let ct = t / (rho * area * vt * vt);
        let cp = q * model.omega_rad_s / (rho * area * vt * vt * vt);
        (ct, cp)
    };
    let mut history = Vec::with_capacity(a.revolutions);
    let n_avg = (a.revolutions / 2).max(1);
    let (mut t_avg, mut q_avg) = (0.0, 0.0);
    let mut grid = Vec::new();
    let mut blade1 = Vec::new();
    let (mut lam_acc, mut area_acc) = (0.0, 0.0);
    for rev in 1..=a.revolutions {
        let last = rev == a.revolutions;
        let (mut t, mut q) = (0.0, 0.0);
        for _ in 0..per_rev {
            w.step().map_err(aero_err)?;
            t += w.loads().thrust_n;
            q += w.loads().torque_nm;
            if last {
                let psi = w.psi().rem_euclid(2.0 * PI);
                for k in 0..np {
                    let rb = w.span().colloc_r[k];
                    let s = w.samples()[k];
                    let (cl, cd) = w.polar().cl_cd(rb, s.alpha_rad, s.mach);
                    let cm = w.polar().cm(rb, s.alpha_rad, s.mach);
                    grid.push((rb, psi, s.lambda_i));
                    blade1.push(ElementRecord {
                        psi_rad: psi,
                        r_over_r: rb,
                        alpha_rad: s.alpha_rad,
                        mach: s.mach,
                        c: Coeffs { cl, cd, cm },
                        fz_n_m: s.fz_n_m,
                        lambda_i: s.lambda_i,
                    });
                    let dr = w.span().node_r[k + 1] - w.span().node_r[k];
                    for b in 0..nb {
                        lam_acc += w.samples()[b * np + k].lambda_i * rb * dr;
                        area_acc += rb * dr;
                    }
                }
            }
        }
        let (t, q) = (t / per_rev as f64, q / per_rev as f64);
        if !(t.is_finite() && q.is_finite()) {
            return Err(AeroError::Numerical(format!(
                "free-wake inflow: non-finite rotor loads in revolution {rev}"
            )));
        }
        let (ct, cp) = coeff(t, q);
        history.push((rev, ct, cp));
        if rev + n_avg > a.revolutions {
            t_avg += t / n_avg as f64;
            q_avg += q / n_avg as f64;
        }
    }
    let (ct, cp) = coeff(t_avg, q_avg);
    let fm = if ct > 0.0 && cp > 0.0 {
        ct.powf(1.5) / (2f64.sqrt() * cp)
    } else {
        0.0
    };
    let n = history.len();
    let converged = n >= 2 && {
        let (c1, c0) = (history[n - 1].1, history[n - 2].1);
        (c1 - c0).abs() <= a.periodic_tolerance * c1.abs().max(1e-5)
    };
    Ok(RotorRun {
        totals: RotorTotals {
            thrust_n: t_avg,
            torque_n_m: q_avg,
            power_w: q_avg * model.omega_rad_s,
            ct,
            cp,
            fm,
        },
        history,
        converged,
        lambda_mean: if area_acc > 0.0 {
            lam_acc / area_acc
        } else {
            0.0
        },
        inflow_grid: grid,
        blade1,
        solidity: model.solidity(),
    })
}
