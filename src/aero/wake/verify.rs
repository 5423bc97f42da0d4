//! Verification cases of the free-vortex wake (`hhc verify`).
//!
//! - `wake_landgrebe_hover`: UH-60A (sweeps/examples/uh60a_hover.toml at 18 deg collective) in
//!   hover, 4 revolutions of free wake + 4 of far wake, 8 trailers, 5 deg, from the prescribed
//!   start ([`super::initial`]): 4 revolutions to settle ([`SETTLE_REVS`]), then the tip-vortex
//!   radius and height at wake ages 90, 360 and 720 deg (mean over the blades, averaged over
//!   [`AVERAGE_REVS`] = 8 revolutions) and C_T (same average) against Landgrebe's formulas
//!   ([`super::landgrebe`]) at that C_T, tolerance 0.02 R. Reports ct, sigma, twist_deg (linear
//!   twist fitted to the section table) and blades, and the standard errors of the averages
//!   from 2-revolution blocks (`sem_r_age*`, `sem_z_age*`: the wake is aperiodic). `fast:
//!   false`, as are `wake_landgrebe_hover_coarse` (10 deg) and `wake_landgrebe_hover_fine`
//!   (2.5 deg, velocities from the treecode at 1e-4: the descent between ages 90 and 360 deg
//!   depends on the step, docs/wake.md). The fast test of the near wake is `tests/wake_hover.rs`.
//! - `wake_ring_speed`: a vortex ring (R = 1 m, Gamma = 1 m^2/s, Vatistas core r_c = 0.03 R, 72
//!   segments) marched in time with the wake's velocity evaluation (Heun predictor-corrector);
//!   its translation speed over the thin-ring speed *of the filament model*:
//!   `U = Gamma/(4 pi R) [ (1/2) ln(R/r_c) + (7/4) ln 2 ]`. That constant follows from the
//!   Biot-Savart integral around the ring with the Vatistas factor applied to each segment's
//!   perpendicular distance h ~ R phi^2 / 2 (derivation in docs/wake.md): the regularization acts
//!   at an arc length ~ sqrt(2 R r_c), so the model's ring speed has half the logarithm of
//!   Kelvin's. For comparison the case reports (`speed_ratio_kelvin`, info) the ratio to the
//!   thin-ring formula for a true Vatistas n = 2 vorticity core, `ln(8R/r_c) - 1/2` (the
//!   constant is 1/2 - A with A = lim [4 pi^2/Gamma^2 int_0^r v^2 r dr - ln(r/r_c)] = 0 for the
//!   Vatistas profile; 1/4 for a Rankine core).
//! - `wake_momentum_hover`: free-wake hover C_T over BEMT with uniform momentum inflow
//!   ([`super::bemt`]) at the same collective and the same polar (the wake's; linear here)
//!   (12 trailers, 5 deg, same start and averaging); tolerance 5 %. Reports BEMT with Prandtl's
//!   tip loss as context (`ct_bemt_tip_loss`, `ct_ratio_tip_loss`: the free wake has tip loss
//!   physically, the reference of the check has none). `fast: false`, as is
//!   `wake_momentum_hover_coarse` (8 trailers, 10 deg).
//! - `wake_landgrebe_hover_symmetric`, `wake_momentum_hover_symmetric`: the 5 deg cases with
//!   `blade_symmetry = true` ([`super::symmetry`]: every blade's wake the rotation of blade 0's),
//!   which removes the blade-to-blade disorder that the full wake develops after about one
//!   revolution (docs/wake.md, fifth session) and raises the hover thrust by 5-10 %.
//! - `wake_caradonna_tung_hover`: the Caradonna-Tung model rotor (NASA TM-81232, 1981;
//!   sweeps/examples/caradonna_tung_hover.toml: two untwisted NACA 0012 blades, 8 deg, 1250 rpm)
//!   against its *measured* C_T = 0.00459, tolerance 5 % (5 deg, 12 trailers, airfoil tables,
//!   same start and averaging). Reports uniform and tip-loss BEMT and the measurement's ratio to
//!   them: an external check of the free-wake thrust, where `wake_momentum_hover` compares with
//!   another model (the measured thrust of this untwisted rotor is about 0.7 of uniform BEMT).

use super::average::TipAverage;
use super::eval::Evaluator;
use super::landgrebe;
use super::rotor::FreeWake;
use crate::compute::biot_savart::{CoreModel, Points, Segments};
use crate::compute::Backend;
use crate::model::rotor::{
    RotorModel, WakeInitial, WakeNumerics, WakeOptions, WakePhysics, WakePolar,
};
use crate::verify::{Case, Check};
use std::f64::consts::PI;

/// The UH-60A hover example shipped with the crate.
pub const UH60A_HOVER: &str = include_str!("../../../sweeps/examples/uh60a_hover.toml");

/// The cases of this module.
pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "wake_landgrebe_hover",
            description: "UH-60A hover tip vortex vs Landgrebe (5 deg, 8 trailers)",
            fast: false,
            run: || landgrebe_case(5.0, evaluator()?, false),
        },
        Case {
            name: "wake_landgrebe_hover_symmetric",
            description: "UH-60A hover tip vortex vs Landgrebe (5 deg, 8 trailers, blade symmetry)",
            fast: false,
            run: || landgrebe_case(5.0, evaluator()?, true),
        },
        Case {
            name: "wake_landgrebe_hover_fine",
            description: "UH-60A hover tip vortex vs Landgrebe (2.5 deg, 8 trailers, treecode)",
            fast: false,
            run: || landgrebe_case(2.5, Evaluator::Tree { tol: 1e-4 }, false),
        },
        Case {
            name: "wake_landgrebe_hover_coarse",
            description: "UH-60A hover tip vortex vs Landgrebe (10 deg, coarse)",
            fast: false,
            run: || landgrebe_case(10.0, evaluator()?, false),
        },
        Case {
            name: "wake_caradonna_tung_hover",
            description: "Caradonna-Tung model rotor hover C_T vs measurement (8 deg, 12 trailers)",
            fast: false,
            run: caradonna_tung_case,
        },
        Case {
            name: "wake_ring_speed",
            description: "vortex ring self-induced speed vs thin-ring formula of the model",
            fast: true,
            run: ring_case,
        },
        Case {
            name: "wake_momentum_hover",
            description: "free-wake hover C_T vs BEMT with uniform inflow (5 deg)",
            fast: false,
            run: || momentum_case(5.0, 12, false),
        },
        Case {
            name: "wake_momentum_hover_symmetric",
            description: "free-wake hover C_T vs BEMT with uniform inflow (5 deg, blade symmetry)",
            fast: false,
            run: || momentum_case(5.0, 12, true),
        },
        Case {
            name: "wake_momentum_hover_coarse",
            description: "free-wake hover C_T vs BEMT with uniform inflow (10 deg)",
            fast: false,
            run: || momentum_case(10.0, 8, false),
        },
    ]
}

/// Collective (deg, at the twist zero point r/R = 0.19) of the wake's UH-60A hover cases: with the
/// example's -16 deg twist this is theta_0.75 = 8.35 deg, C_T/sigma about 0.08 (the example file's
/// 9 deg gives almost no thrust: its outboard pitch is negative).
pub const UH60A_COLLECTIVE_DEG: f64 = 18.0;

/// The UH-60A hover model at [`UH60A_COLLECTIVE_DEG`].
pub fn uh60a() -> anyhow::Result<RotorModel> {
    let mut m: RotorModel = crate::model::parse_toml(UH60A_HOVER, "uh60a_hover.toml")?;
    m.control.collective_deg = UH60A_COLLECTIVE_DEG;
    Ok(m)
}

/// Hover options used by the cases.
///
/// The linear section polar is set explicitly: the recorded results of these cases
/// (docs/wake.md) were measured with it, before the airfoil tables became the default (the
/// table polar's runs are not recorded yet). The start is the prescribed wake.
pub fn hover_options(dpsi_deg: f64, trailers: usize) -> WakeOptions {
    WakeOptions {
        physics: WakePhysics {
            trailers,
            revs: 4.0,
            far_wake_revs: 4.0,
            polar: WakePolar::Linear,
            ..Default::default()
        },
        numerics: WakeNumerics {
            dpsi_deg,
            initial: WakeInitial::Prescribed,
            ..Default::default()
        },
    }
}

/// Revolutions marched before averaging, and averaged over, by the hover cases (from the
/// prescribed start: the averages do not depend on the start, docs/wake.md).
pub const SETTLE_REVS: f64 = 4.0;
/// See [`SETTLE_REVS`].
pub const AVERAGE_REVS: f64 = 8.0;

fn evaluator() -> anyhow::Result<Evaluator> {
    Ok(Evaluator::Direct(Backend::from_env()?))
}

/// Mean tip-vortex (r/R, z/R) over the blades at wake age `age_deg`.
pub fn tip_at(w: &FreeWake, age_deg: f64) -> (f64, f64) {
    let j = (age_deg / w.opts().numerics.dpsi_deg).round() as usize;
    let big_r = w.model().radius_m;
    let nb = w.model().blades;
    let (mut r, mut z) = (0.0, 0.0);
    for b in 0..nb {
        let p = w.tip_vortex(b)[j].1;
        r += (p[0] * p[0] + p[1] * p[1]).sqrt() / big_r / nb as f64;
        z += p[2] / big_r / nb as f64;
    }
    (r, z)
}

/// Time averages of a hover run ([`averaged_hover`]).
#[derive(Debug, Clone, PartialEq)]
pub struct HoverAverage {
    /// Mean C_T.
    pub ct: f64,
    /// Mean (r/R, z/R) of the tip vortex at each requested age.
    pub tip: Vec<(f64, f64)>,
    /// Standard error of those means from the scatter of 2-revolution block means (r/R, z/R).
    pub sem: Vec<(f64, f64)>,
}

/// March `settle` revolutions, then average C_T and the mean tip-vortex position at `ages_deg`
/// over `avg` revolutions (the hover free wake is aperiodic; Landgrebe's fit is to
/// time-averaged data), with the standard error from 2-revolution blocks.
pub fn averaged_hover(
    w: &mut FreeWake,
    settle: f64,
    avg: f64,
    ages_deg: &[f64],
) -> anyhow::Result<HoverAverage> {
    w.run_revs(settle, |_| {})?;
    let per_block = (720.0 / w.opts().numerics.dpsi_deg).round() as usize;
    let mut blocks: Vec<TipAverage> = Vec::new();
    let mut i = 0usize;
    w.run_revs(avg, |w| {
        if i.is_multiple_of(per_block) {
            blocks.push(TipAverage::new());
        }
        blocks.last_mut().expect("block").add(w);
        i += 1;
    })?;
    let steps: usize = blocks.iter().map(TipAverage::steps).sum();
    let ct = blocks
        .iter()
        .map(|b| b.ct() * b.steps() as f64)
        .sum::<f64>()
        / steps.max(1) as f64;
    // Only whole blocks enter the statistics.
    if !i.is_multiple_of(per_block) && blocks.len() > 1 {
        blocks.pop();
    }
    let d = w.opts().numerics.dpsi_deg;
    let means: Vec<Vec<(f64, f64)>> = blocks
        .iter()
        .map(|b| {
            ages_deg
                .iter()
                .map(|&a| b.mean_at(a, d).unwrap_or((f64::NAN, f64::NAN)))
                .collect()
        })
        .collect();
    let nbk = blocks.len() as f64;
    let mut tip = vec![(0.0, 0.0); ages_deg.len()];
    let mut sem = vec![(0.0, 0.0); ages_deg.len()];
    for q in 0..ages_deg.len() {
        let (mr, mz) = (
            means.iter().map(|b| b[q].0).sum::<f64>() / nbk,
            means.iter().map(|b| b[q].1).sum::<f64>() / nbk,
        );
        tip[q] = (mr, mz);
        if nbk > 1.0 {
            let vr = means.iter().map(|b| (b[q].0 - mr).powi(2)).sum::<f64>() / (nbk - 1.0);
            let vz = means.iter().map(|b| (b[q].1 - mz).powi(2)).sum::<f64>() / (nbk - 1.0);
            sem[q] = ((vr / nbk).sqrt(), (vz / nbk).sqrt());
        }
    }
    Ok(HoverAverage { ct, tip, sem })
}

fn landgrebe_case(dpsi: f64, eval: Evaluator, symmetric: bool) -> anyhow::Result<Vec<Check>> {
    let m = uh60a()?;
    let opts = {
        let base_opts = hover_options(dpsi, 8);
        WakeOptions {
            physics: WakePhysics {
                blade_symmetry: symmetric,
                ..base_opts.physics
            },
            ..base_opts
        }
    };
    let mut w = FreeWake::new(&m, &opts, eval)?;
    let ages = [90.0, 360.0, 720.0];
    let h = averaged_hover(&mut w, SETTLE_REVS, AVERAGE_REVS, &ages)?;
    let ct = h.ct;
    let sigma = m.solidity();
    let tw = landgrebe::linear_twist_deg(&m);
    let tip_check = |name: &str, age: f64, reference: f64, computed: f64| {
        Check::with_scale(format!("{name}_age{age}"), reference, computed, 1.0, 0.02)
    };
    let mut v = Vec::new();
    for (q, &age) in ages.iter().enumerate() {
        let refr = landgrebe::r_over_r(ct, age.to_radians());
        v.push(tip_check("r_over_r", age, refr, h.tip[q].0));
    }
    for (q, &age) in ages.iter().enumerate() {
        let refz = landgrebe::z_over_r(ct, sigma, tw, m.blades, age.to_radians());
        v.push(tip_check("z_over_r", age, refz, h.tip[q].1));
    }
    v.push(Check::info("ct", ct));
    v.push(Check::info("sigma", sigma));
    v.push(Check::info("twist_deg", tw));
    v.push(Check::info("blades", m.blades as f64));
    for (q, age) in ages.iter().enumerate() {
        v.push(Check::info(format!("sem_r_age{age}"), h.sem[q].0));
        v.push(Check::info(format!("sem_z_age{age}"), h.sem[q].1));
    }
    Ok(v)
}

fn momentum_case(dpsi: f64, trailers: usize, symmetric: bool) -> anyhow::Result<Vec<Check>> {
    let m = uh60a()?;
    let opts = {
        let base_opts = hover_options(dpsi, trailers);
        WakeOptions {
            physics: WakePhysics {
                blade_symmetry: symmetric,
                ..base_opts.physics
            },
            ..base_opts
        }
    };
    let mut w = FreeWake::new(&m, &opts, evaluator()?)?;
    let ct = averaged_hover(&mut w, SETTLE_REVS, AVERAGE_REVS, &[])?.ct;
    // Same polar as the wake (the hover cases use the linear polar).
    let b = super::bemt::hover(&m, w.polar());
    let bt = super::bemt::hover_tip_loss(&m, w.polar());
    Ok(vec![
        Check::new("ct_ratio", 1.0, ct / b.ct, 0.05),
        Check::info("ct_free_wake", ct),
        Check::info("ct_bemt", b.ct),
        Check::info("ct_bemt_tip_loss", bt.ct),
        Check::info("ct_ratio_tip_loss", ct / bt.ct),
    ])
}

/// The Caradonna-Tung hover rotor shipped with the crate (8 deg collective, 1250 rpm).
pub const CARADONNA_TUNG_HOVER: &str =
    include_str!("../../../sweeps/examples/caradonna_tung_hover.toml");

/// Measured thrust coefficient of the Caradonna-Tung rotor at 8 deg collective, 1250 rpm
/// (NASA TM-81232, 1981).
pub const CARADONNA_TUNG_CT: f64 = 0.00459;

/// Free-wake C_T of the Caradonna-Tung rotor against the measurement: 5 deg steps, 12 trailers,
/// the airfoil-table polar (built-in NACA0012), prescribed start, the hover cases' averaging.
/// Uniform-inflow BEMT (the reference of `wake_momentum_hover`) is reported beside it: for this
/// untwisted rotor the measured thrust is about 0.7 of it.
fn caradonna_tung_case() -> anyhow::Result<Vec<Check>> {
    let m: RotorModel =
        crate::model::parse_toml(CARADONNA_TUNG_HOVER, "caradonna_tung_hover.toml")?;
    let opts = {
        let base_opts = hover_options(5.0, 12);
        WakeOptions {
            physics: WakePhysics {
                polar: WakePolar::Table,
                ..base_opts.physics
            },
            ..base_opts
        }
    };
    let mut w = FreeWake::new(&m, &opts, evaluator()?)?;
    let h = averaged_hover(&mut w, SETTLE_REVS, AVERAGE_REVS, &[])?;
    let b = super::bemt::hover(&m, w.polar());
    let bt = super::bemt::hover_tip_loss(&m, w.polar());
    Ok(vec![
        Check::new("ct", CARADONNA_TUNG_CT, h.ct, 0.05),
        Check::info("ct_bemt", b.ct),
        Check::info("ct_bemt_tip_loss", bt.ct),
        Check::info("measured_over_bemt", CARADONNA_TUNG_CT / b.ct),
        Check::info("measured_over_bemt_tip_loss", CARADONNA_TUNG_CT / bt.ct),
        Check::info("ct_ratio", h.ct / b.ct),
    ])
}

/// Segments of a ring through `pos` (closed polygon).
fn ring_segments(pos: &[[f64; 3]], gamma: f64, rc: f64) -> Segments<f64> {
    let n = pos.len();
    let mut s = Segments::with_capacity(n);
    for k in 0..n {
        s.push(pos[k], pos[(k + 1) % n], gamma, rc);
    }
    s
}

/// Time-march a ring; returns its mean translation speed (m/s) along z.
pub fn ring_speed(
    eval: Evaluator,
    n: usize,
    r: f64,
    gamma: f64,
    rc: f64,
    steps: usize,
) -> anyhow::Result<f64> {
    let mut pos: Vec<[f64; 3]> = (0..n)
        .map(|k| {
            let a = 2.0 * PI * k as f64 / n as f64;
            [r * a.cos(), r * a.sin(), 0.0]
        })
        .collect();
    let u_est = gamma / (4.0 * PI * r) * 3.0;
    let dt = 0.02 * r / u_est;
    let vel = |p: &[[f64; 3]]| -> anyhow::Result<Vec<[f64; 3]>> {
        let mut pts = Points::default();
        for q in p {
            pts.push(*q);
        }
        Ok(eval.induce(&ring_segments(p, gamma, rc), &pts, CoreModel::Vatistas)?)
    };
    for _ in 0..steps {
        let v0 = vel(&pos)?;
        let pred: Vec<[f64; 3]> = pos
            .iter()
            .zip(&v0)
            .map(|(p, v)| [p[0] + dt * v[0], p[1] + dt * v[1], p[2] + dt * v[2]])
            .collect();
        let v1 = vel(&pred)?;
        for k in 0..n {
            for c in 0..3 {
                pos[k][c] += 0.5 * dt * (v0[k][c] + v1[k][c]);
            }
        }
    }
    let z: f64 = pos.iter().map(|p| p[2]).sum::<f64>() / n as f64;
    Ok(z / (dt * steps as f64))
}

/// Thin-ring speed of the straight-segment filament model with the Vatistas factor on the
/// perpendicular distance (derived in docs/wake.md).
pub fn ring_speed_model(gamma: f64, r: f64, rc: f64) -> f64 {
    gamma / (4.0 * PI * r) * (0.5 * (r / rc).ln() + 1.75 * 2f64.ln())
}

/// Kelvin's thin-ring speed for a Vatistas n = 2 vorticity core (constant 1/2).
pub fn ring_speed_kelvin_vatistas(gamma: f64, r: f64, rc: f64) -> f64 {
    gamma / (4.0 * PI * r) * ((8.0 * r / rc).ln() - 0.5)
}

fn ring_case() -> anyhow::Result<Vec<Check>> {
    let (r, gamma, rc) = (1.0, 1.0, 0.03);
    let u = ring_speed(evaluator()?, 72, r, gamma, rc, 50)?;
    Ok(vec![
        Check::new("speed_ratio", 1.0, u / ring_speed_model(gamma, r, rc), 0.01),
        Check::info(
            "speed_ratio_kelvin",
            u / ring_speed_kelvin_vatistas(gamma, r, rc),
        ),
    ])
}
