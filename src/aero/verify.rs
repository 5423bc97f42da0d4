//! Verification cases of the aerodynamics module (`hhc verify`).
//!
//! - `inflow_hover_momentum`: hover inflow for C_T = 0.006 against momentum theory
//!   lambda = sqrt(C_T/2) (Glauert; Johnson, *Rotorcraft Aeromechanics* eq. 4.9): the Newton
//!   solution and the Pitt-Peters states time-marched to steady state.
//! - `inflow_glauert`: edgewise flight mu = 0.15, C_T = 0.006, lambda_c = 0: Glauert's
//!   lambda = C_T / (2 sqrt(mu^2 + lambda^2)) has the closed form
//!   lambda^2 = (sqrt(mu^4 + C_T^2) - mu^2)/2; Newton and time-marched Pitt-Peters.
//! - `bemt_linear_hover`: untwisted rectangular rotor (N = 4, sigma = 0.1, theta = 8 deg, no
//!   root cut-out) with c_l = 2 pi alpha, c_d = 0, uniform momentum inflow, 100 elements,
//!   time-marched: C_T against the closed form C_T = (sigma a / 2)(theta/3 - lambda/2),
//!   lambda = sqrt(C_T/2) (Johnson eq. 5.20; Leishman eq. 3.60). The simulation keeps the
//!   exact inflow angle and the in-plane speed sqrt(U_T^2 + U_P^2), which the closed form
//!   linearizes: a difference of order lambda^2/r^2 (~0.3 % here).
//! - `onera_attached_small_amplitude`: NACA0012 at M = 0, alpha = 1 +- 0.5 deg pitching about
//!   the quarter chord at k = 0.1: first-harmonic c_l amplitude / (a_l amp) and phase against
//!   Theodorsen's function, c_l = pi (ik) - (pi/2) k^2 + a_l C(k)(1 + ik) (per unit pitch
//!   amplitude; Bisplinghoff, Ashley & Halfman eq. 5-311 with the table's slope a_l for 2 pi).
//!   The model's two-pole lag (R. T. Jones) approximates C(0.1) = 0.832 - 0.172i by
//!   0.830 - 0.163i; the Theodorsen checks carry the limits, 3 % and 1 deg (the model's
//!   own transfer function is 0.4 % and 0.6 deg off Theodorsen's at k = 0.1: an approximation of the model,
//!   not numerics); the `_model` checks compare the time march with the model's analytic
//!   transfer function, tightly (numerics).
use super::airfoil::{AirfoilTable, Table2};
use super::c81::by_name;
use super::inflow::{self, InflowInput, InflowKind, InflowParams};
use super::stall::{first_harmonic, oscillate, theodorsen, OneraConstants, OneraParams};
use crate::verify::{Case, Check};
use std::sync::Arc;

/// The cases of this module.
pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "inflow_hover_momentum",
            description: "hover inflow vs sqrt(C_T/2) (momentum; Newton and Pitt-Peters)",
            fast: true,
            run: hover_case,
        },
        Case {
            name: "inflow_glauert",
            description: "Glauert inflow at mu = 0.15, C_T = 0.006 vs closed form",
            fast: true,
            run: glauert_case,
        },
        Case {
            name: "bemt_linear_hover",
            description:
                "blade-element rotor C_T vs closed-form BEMT (sigma a/2)(theta/3 - lambda/2)",
            fast: true,
            run: bemt_case,
        },
        Case {
            name: "onera_attached_small_amplitude",
            description: "ONERA small pitch oscillation at k = 0.1 vs Theodorsen",
            fast: true,
            run: onera_case,
        },
    ]
}

/// March Pitt-Peters under constant [C_T, 0, 0] to its steady state; returns lambda_0.
pub fn pitt_peters_marched(ct: f64, mu: f64) -> anyhow::Result<f64> {
    let p = InflowParams::new(InflowKind::PittPeters)?;
    let u = InflowInput { mu, lambda_c: 0.0 };
    let mut s = inflow::init(&p, &u, None)?;
    s.x[0] = 0.01;
    let f = [ct, 0.0, 0.0];
    for _ in 0..20000 {
        inflow::update_states(&p, 0.05, &u, &f, &mut s)?;
    }
    Ok(s.x[0])
}

fn hover_case() -> anyhow::Result<Vec<Check>> {
    let ct = 0.006;
    let reference = (ct / 2.0f64).sqrt();
    Ok(vec![
        Check::new(
            "lambda",
            reference,
            inflow::glauert_inflow(ct, 0.0, 0.0)?,
            1e-12,
        ),
        // The march (20000 steps of 0.05) reaches the steady state to round-off: measured
        // 1.6e-14, so 1e-12 (was 1e-6).
        Check::new(
            "lambda_pitt_peters",
            reference,
            pitt_peters_marched(ct, 0.0)?,
            1e-12,
        ),
    ])
}

fn glauert_case() -> anyhow::Result<Vec<Check>> {
    let (ct, mu) = (0.006f64, 0.15f64);
    let reference = (((mu.powi(4) + ct * ct).sqrt() - mu * mu) / 2.0).sqrt();
    Ok(vec![
        Check::new(
            "lambda",
            reference,
            inflow::glauert_inflow(ct, mu, 0.0)?,
            1e-12,
        ),
        // Measured 9.6e-15 (as in hover), so 1e-12 (was 1e-6).
        Check::new(
            "lambda_pitt_peters",
            reference,
            pitt_peters_marched(ct, mu)?,
            1e-12,
        ),
    ])
}

/// A linear-lift table: c_l = 2 pi alpha, c_d = c_m = 0 over -90..90 deg, one Mach column.
pub fn linear_table() -> AirfoilTable {
    let alpha: Vec<f64> = (-45..=45).map(|a| 2.0 * a as f64).collect();
    let cl: Vec<f64> = alpha
        .iter()
        .map(|a| 2.0 * std::f64::consts::PI * a.to_radians())
        .collect();
    let z = vec![0.0; alpha.len()];
    let t = |v: Vec<f64>| Table2::new(vec![0.0], alpha.clone(), v).expect("linear table");
    AirfoilTable {
        name: "LINEAR".into(),
        cl: t(cl),
        cd: t(z.clone()),
        cm: t(z),
    }
}

/// The rotor of `bemt_linear_hover` (TOML) with `theta_deg` collective.
pub fn bemt_rotor_toml(theta_deg: f64, inflow: &str) -> String {
    let chord = 0.1 * std::f64::consts::PI * 5.0 / 4.0;
    format!(
        "blades = 4\nradius_m = 5.0\nroot_cutout_m = 0.0\nomega_rad_s = 40.0\n\
         [control]\ncollective_deg = {theta_deg}\n\
         [aero]\nelements = 100\ninflow = \"{inflow}\"\nrevolutions = 60\nazimuth_step_deg = 10.0\nperiodic_tolerance = 1e-7\n\
         [[section]]\nr_over_r = 0.0\nchord_m = {chord}\nairfoil = \"LINEAR\"\n\
         [[section]]\nr_over_r = 1.0\nchord_m = {chord}\nairfoil = \"LINEAR\"\n"
    )
}

/// Closed-form BEMT hover C_T for solidity sigma, slope a, pitch theta (rad).
pub fn bemt_closed_form(sigma: f64, a: f64, theta: f64) -> f64 {
    // u = sqrt(C_T): u^2 + (sigma a / (4 sqrt 2)) u - sigma a theta / 6 = 0.
    let b = sigma * a / (4.0 * 2f64.sqrt());
    let c = -sigma * a * theta / 6.0;
    let u = (-b + (b * b - 4.0 * c).sqrt()) / 2.0;
    u * u
}

fn bemt_case() -> anyhow::Result<Vec<Check>> {
    let theta = 8.0f64;
    let model: crate::model::rotor::RotorModel =
        crate::model::parse_toml(&bemt_rotor_toml(theta, "uniform"), "bemt_linear_hover")?;
    let run = super::isolated::run(&model, &|_| Ok(linear_table())).map_err(|e| e.into_anyhow())?;
    let sigma = 4.0 * model.section[0].chord_m / (std::f64::consts::PI * 5.0);
    let reference = bemt_closed_form(sigma, 2.0 * std::f64::consts::PI, theta.to_radians());
    Ok(vec![
        Check::new("ct", reference, run.totals.ct, 0.01),
        Check::info("lambda_mean", run.lambda_mean),
    ])
}

/// Lift per unit pitch amplitude for pitch about the quarter chord with the circulatory
/// deficiency function `c = (Re, Im)`, divided by the slope a: (amplitude ratio, phase rad).
pub fn pitch_quarter_lift(k: f64, a: f64, c: (f64, f64)) -> (f64, f64) {
    let (f, g) = c;
    let pi = std::f64::consts::PI;
    // pi i k - (pi/2) k^2 + a (f + i g)(1 + i k)
    let re = -0.5 * pi * k * k + a * (f - g * k);
    let im = pi * k + a * (g + f * k);
    (re.hypot(im) / a, im.atan2(re))
}

/// Theodorsen's lift per unit pitch amplitude for pitch about the quarter chord, divided by
/// the slope a: (amplitude ratio, phase rad).
pub fn theodorsen_pitch_quarter(k: f64, a: f64) -> (f64, f64) {
    pitch_quarter_lift(k, a, theodorsen(k))
}

/// The ONERA model's own transfer function for the same motion: Theodorsen's form with C(k)
/// replaced by the model's deficiency function ([`OneraConstants::deficiency`]).
pub fn onera_pitch_quarter(k: f64, a: f64, consts: &OneraConstants) -> (f64, f64) {
    pitch_quarter_lift(k, a, consts.deficiency(k))
}

/// ONERA attached-flow response at reduced frequency `k` (NACA 0012, M = 0, 1 +- 0.5 deg about
/// the quarter chord, 8 cycles of 720 steps): (c_l amplitude / (a_l amplitude), phase rad,
/// a_l).
pub fn onera_attached_response(k: f64) -> Result<(f64, f64, f64), super::AeroError> {
    let table = Arc::new(by_name("NACA0012")?);
    let p = OneraParams::new(OneraConstants::naca0012(), table)?;
    let (a, _, _, _) = p.linear(0.0);
    let n = 720;
    let pts = oscillate(&p, 0.0, 1.0, 0.5, k, 8, n)?;
    let cl: Vec<f64> = pts.iter().map(|x| x.c.cl).collect();
    let (amp, ph) = first_harmonic(&cl[..cl.len() - 1], n);
    Ok((amp / (a * 0.5f64.to_radians()), ph, a))
}

fn onera_case() -> anyhow::Result<Vec<Check>> {
    let k = 0.1;
    let (amp_ratio, ph, a) = onera_attached_response(k).map_err(|e| e.into_anyhow())?;
    let (ref_amp, ref_ph) = theodorsen_pitch_quarter(k, a);
    let (on_amp, on_ph) = onera_pitch_quarter(k, a, &OneraConstants::naca0012());
    Ok(vec![
        Check::new("cl_amp_ratio", ref_amp, amp_ratio, 0.03),
        Check::with_scale(
            "cl_phase_deg",
            ref_ph.to_degrees(),
            ph.to_degrees(),
            1.0,
            1.0,
        ),
        // Time discretisation (720 steps per cycle): measured 1.7e-4 and 0.007 deg.
        Check::new("cl_amp_ratio_model", on_amp, amp_ratio, 5e-4),
        Check::with_scale(
            "cl_phase_deg_model",
            on_ph.to_degrees(),
            ph.to_degrees(),
            1.0,
            0.02,
        ),
    ])
}
