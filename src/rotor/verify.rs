//! Verification cases of the rotor (`hhc verify`): the embedded UH-60A's fan plot against the
//! published one, the Floquet analysis on the rigid flapping blade and the flap-lag stability of a
//! hingeless blade in hover.
//!
//! # Rigid flapping blade (`rigid_flap_floquet`)
//! [`super::stability::rigid_flap_exponents`] at Lock number 12 and nu = 1/rev (the case of
//! Peters and Hohenemser 1971): the hover exponents against the closed form
//! `-gamma/16 +- i sqrt(1 - (gamma/16)^2)` (the imaginary part modulo 1/rev, as a monodromy over
//! one revolution gives it: 1 - 0.6614 = 0.3386), and at mu = 0.5, 1.0, 1.5, 2.0 the sum of the two
//! real parts against `-gamma/8` (Liouville's formula, exact for this equation); the advance
//! ratios where the frequency locks to 1/2 rev and where the blade goes unstable are reported.
//!
//! # Flap-lag of a hingeless blade in hover (`flap_lag_hover`)
//! [`super::flap_lag`] on Ormiston and Hodges's baseline blade (Lock number 5, solidity 0.1,
//! flap frequency 1.15/rev, `cd0 = 0.01`). Closed forms at zero pitch (no thrust, so no coning
//! and no coupling): the lag damping `-(gamma/8) cd0/a` and the flap exponent
//! `-gamma/16 + i sqrt(nu_beta^2 - (gamma/16)^2)`; at 0.3 rad pitch the four exponents add up to
//! the trace of the system matrix; without air (`gamma = 0`) the gyroscopic system is
//! conservative, every exponent imaginary. The paper's finding, asserted: without elastic
//! coupling (`R = 0`) the lag mode is least damped where its frequency matches the flap
//! frequency (here within 10 % of 1.15/rev at 0.3 rad). Reported: the pitch where that matched
//! blade goes unstable, and the largest lag damping exponent over `nu_zeta` 0.7-1.8,
//! `theta` 0-0.4 rad at `R = 0` (unstable), `R = 1` (stable: the structural coupling) and
//! `R = 0` with 1 % lag damping (stable: the instability is weak).
//!
//! # Trim and energy of the coupled rotor (`uh60a_trim_c8513`, slow)
//! The embedded UH-60A trimmed on its servos at c8513 (2 deg steps, Peters-He, ONERA-EDLIN): the
//! revolution after the trim, which the autopilot did not see, against the trim targets (thrust
//! within 1 %, hub moments within 1 % of T* R: the autopilot's own bounds are 0.5 % and 1 %), and
//! its energy balance: with the strokes held, kinetic and strain energy return to their start
//! over a periodic revolution, so the shaft power equals the aerodynamic power absorbed from the
//! blades plus the damper dissipation (within 1 % of the shaft power, as the hover test holds),
//! over a revolution 31 revolutions after the trim: the lag motion settles slowly, and the
//! balance measured on the revolution right after the trim was off by 10.3 % (shaft 628 kW
//! against 693 kW), 13 revolutions later by 2.0 %, 31 later by 0.72 % (2026-12-25).
//!
//! # Fan plot
//! Bowen-Davies's UH-60A fan plot (PhD dissertation, University of Maryland, 2015, as digitized in
//! the public SONATA repository: `data/uh60a_fan_bowen_davies.csv`) at 100 % N_R against
//! [`super::fan::fan`] of the embedded rotor: each published curve against the branch of the same
//! family (by mode shape, `lag1`, `flap1`, ..., `torsion1`). Tolerances are the issue's: flap1
//! and flap2 within 2 %, lag1 within the digitizing uncertainty (0.02/rev), the others within 5 %.

use super::fan::fan;
use crate::model::rotor::RotorModel;
use crate::verify::{Case, Check};

/// One published point: curve family, speed fraction and frequency (Hz).
#[derive(Debug, Clone, PartialEq)]
pub struct FanPoint {
    /// The family name as hhc labels the branch (`lag1`, `flap1`, ...).
    pub family: String,
    /// Omega / Omega_ref.
    pub x: f64,
    /// Frequency (Hz).
    pub frequency_hz: f64,
}

/// The published UH-60A fan plot (`data/uh60a_fan_bowen_davies.csv`).
pub fn bowen_davies_fan() -> anyhow::Result<Vec<FanPoint>> {
    let label = "data/uh60a_fan_bowen_davies.csv";
    let text = include_str!("../../data/uh60a_fan_bowen_davies.csv");
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let mut out = Vec::new();
    for (k, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| anyhow::anyhow!("{label}: {e}"))?;
        let num = |i: usize| -> anyhow::Result<f64> {
            rec.get(i).and_then(|s| s.parse().ok()).ok_or_else(|| {
                anyhow::anyhow!(
                    "{label}: record {}: column {} is not a number",
                    k + 1,
                    i + 1
                )
            })
        };
        out.push(FanPoint {
            family: rec.get(1).unwrap_or_default().to_string(),
            x: num(2)?,
            frequency_hz: num(3)?,
        });
    }
    Ok(out)
}

/// The published fan plot to draw with the fan of `m`: Bowen-Davies's for a rotor named
/// "UH-60A" (the embedded rotor and its edited copies), none for other rotors.
pub fn published_fan_for(m: &RotorModel) -> anyhow::Result<Option<Vec<FanPoint>>> {
    Ok(if m.name == "UH-60A" {
        Some(bowen_davies_fan()?)
    } else {
        None
    })
}

/// Allowed error of a published curve at 100 % N_R: `(tolerance, relative)`.
pub fn fan_tolerance(family: &str) -> (f64, bool) {
    match family {
        "lag1" => (0.02, false),
        "flap1" | "flap2" => (0.02, true),
        _ => (0.05, true),
    }
}

/// The fan-plot checks: every published curve at 100 % N_R against the embedded UH-60A.
pub fn fan_checks() -> anyhow::Result<Vec<Check>> {
    let m = RotorModel::load("uh60a")?;
    let rev_hz = m.omega_rad_s / (2.0 * std::f64::consts::PI);
    // the speeds around 100 % are needed for the branch tracking and the labels' purest shapes
    let ratios = [0.0, 0.25, 0.5, 0.75, 0.9, 1.0];
    let f = fan(&m, &ratios, 12, |_, _| {})?;
    let mut out = Vec::new();
    for p in bowen_davies_fan()?.iter().filter(|p| p.x == 1.0) {
        let reference = p.frequency_hz / rev_hz;
        let computed = f.per_rev_of(&p.family, 1.0).unwrap_or(f64::NAN);
        let (tol, relative) = fan_tolerance(&p.family);
        let q = format!("{} at 100 % N_R (per rev)", p.family);
        out.push(if relative {
            Check::new(q, reference, computed, tol)
        } else {
            Check::with_scale(q, reference, computed, 1.0, tol)
        });
    }
    Ok(out)
}

/// RK4 steps per revolution of the Floquet checks.
const FLOQUET_STEPS: usize = 2000;

/// The first advance ratio in `[lo, hi]` where `pred(mu)` turns true: a scan in 60 steps, then
/// bisection; NaN when it is true at `lo` or nowhere on the scan.
fn first_crossing(lo: f64, hi: f64, pred: impl Fn(f64) -> bool) -> f64 {
    let n = 60;
    let at = |k: usize| lo + (hi - lo) * k as f64 / n as f64;
    if pred(lo) {
        return f64::NAN;
    }
    let Some(k) = (1..=n).find(|&k| pred(at(k))) else {
        return f64::NAN;
    };
    let (mut a, mut b) = (at(k - 1), at(k));
    for _ in 0..40 {
        let m = 0.5 * (a + b);
        if pred(m) {
            b = m;
        } else {
            a = m;
        }
    }
    0.5 * (a + b)
}

/// The rigid flapping blade's Floquet checks (module docs).
pub fn rigid_flap_checks() -> anyhow::Result<Vec<Check>> {
    use super::stability::rigid_flap_exponents;
    let gamma = 12.0;
    let mut out = Vec::new();
    let hover = rigid_flap_exponents(gamma, 0.0, 1.0, FLOQUET_STEPS);
    let (re, im) = (-gamma / 16.0, (1.0 - (gamma / 16.0f64).powi(2)).sqrt());
    out.push(Check::new(
        "hover: Re s (per rev)",
        re,
        hover[0].exponent.re,
        1e-8,
    ));
    out.push(Check::new(
        "hover: |Im s| modulo 1/rev (per rev)",
        1.0 - im,
        hover[0].exponent.im.abs(),
        1e-8,
    ));
    for mu in [0.5, 1.0, 1.5, 2.0] {
        let e = rigid_flap_exponents(gamma, mu, 1.0, FLOQUET_STEPS);
        let sum: f64 = e.iter().map(|x| x.exponent.re).sum();
        out.push(Check::new(
            format!("mu {mu}: Re s1 + Re s2 (per rev)"),
            -gamma / 8.0,
            sum,
            1e-8,
        ));
    }
    let locked = |mu: f64| {
        rigid_flap_exponents(gamma, mu, 1.0, FLOQUET_STEPS)
            .iter()
            .all(|x| x.multiplier.re < 0.0 && x.multiplier.im.abs() < 1e-12)
    };
    let unstable = |mu: f64| {
        rigid_flap_exponents(gamma, mu, 1.0, FLOQUET_STEPS)[0]
            .exponent
            .re
            > 0.0
    };
    out.push(Check::info(
        "advance ratio where the frequency locks to 1/2 rev",
        first_crossing(0.0, 3.0, locked),
    ));
    out.push(Check::info(
        "advance ratio of the flapping instability",
        first_crossing(0.0, 4.0, unstable),
    ));
    Ok(out)
}

/// The hingeless blade's flap-lag checks in hover ([`super::flap_lag`], module docs of this
/// file).
pub fn flap_lag_checks() -> anyhow::Result<Vec<Check>> {
    use super::flap_lag::{least_damped_lag_frequency, reference_blade};
    let mut out = Vec::new();
    // zero pitch: no thrust, no coning, no coupling: the closed forms
    let b = reference_blade(1.4, 0.0, 0.0);
    let (g, cd) = (b.gamma, b.cd0 / b.lift_slope);
    let lag = b.lag_exponent();
    out.push(Check::new(
        "theta 0: lag Re s = -(gamma/8) cd0/a (per rev)",
        -g / 8.0 * cd,
        lag.re,
        1e-10,
    ));
    let flap = b
        .exponents()
        .into_iter()
        .filter(|s| s.im > 0.0)
        .min_by(|x, y| b.lag_share(*x).total_cmp(&b.lag_share(*y)))
        .unwrap_or_default();
    out.push(Check::new(
        "theta 0: flap Re s = -gamma/16 (per rev)",
        -g / 16.0,
        flap.re,
        1e-10,
    ));
    out.push(Check::new(
        "theta 0: flap Im s = sqrt(nu_beta^2 - (gamma/16)^2) (per rev)",
        (b.nu_beta.powi(2) - (g / 16.0).powi(2)).sqrt(),
        flap.im,
        1e-10,
    ));
    // high thrust, coupled: the exponents add up to tr A = -tr(M^-1 C)
    let b = reference_blade(1.15, 0.0, 0.3);
    let (m, c, _) = b.matrices();
    let tr = -(m.try_inverse().unwrap_or_default() * c).trace();
    let sum: f64 = b.exponents().iter().map(|s| s.re).sum();
    out.push(Check::new(
        "theta 0.3, R 0: sum of Re s = -tr(M^-1 C) (per rev)",
        tr,
        sum,
        1e-10,
    ));
    // no air: a conservative gyroscopic system, every exponent on the imaginary axis
    let vac = super::flap_lag::FlapLagBlade {
        gamma: 0.0,
        ..reference_blade(1.15, 1.0, 0.3)
    };
    let max_re = vac
        .exponents()
        .iter()
        .map(|s| s.re.abs())
        .fold(0.0, f64::max);
    out.push(Check::with_scale(
        "gamma 0: largest |Re s| (per rev)",
        0.0,
        max_re,
        1.0,
        1e-10,
    ));
    // the published finding: without elastic coupling the instability sits about nu_zeta = nu_beta
    let nz = least_damped_lag_frequency(0.7, 1.8, |nz| reference_blade(nz, 0.0, 0.3));
    out.push(Check::new(
        "R 0, theta 0.3: lag frequency of the least lag damping (per rev) against nu_beta",
        1.15,
        nz,
        0.1,
    ));
    let onset = first_crossing(0.0, 0.5, |th| {
        reference_blade(1.15, 0.0, th).lag_exponent().re > 0.0
    });
    out.push(Check::info(
        "R 0, nu_zeta = nu_beta = 1.15: pitch of the flap-lag instability (rad)",
        onset,
    ));
    let worst = |r: f64, eta: f64| {
        let mut w = f64::NEG_INFINITY;
        for i in 0..=22 {
            for j in 0..=8 {
                let mut b = reference_blade(0.7 + 0.05 * i as f64, r, 0.05 * j as f64);
                b.lag_damping_ratio = eta;
                w = w.max(b.lag_exponent().re);
            }
        }
        w
    };
    out.push(Check::info(
        "R 0: largest lag Re s, nu_zeta 0.7-1.8, theta 0-0.4 (per rev)",
        worst(0.0, 0.0),
    ));
    out.push(Check::info(
        "R 1: largest lag Re s, same grid (per rev)",
        worst(1.0, 0.0),
    ));
    out.push(Check::info(
        "R 0, 1 % lag damping: largest lag Re s, same grid (per rev)",
        worst(0.0, 0.01),
    ));
    Ok(out)
}

/// Revolutions marched at the trimmed strokes before the energy balance of `uh60a_trim_c8513`.
const ENERGY_SETTLE_REVS: usize = 30;

/// `uh60a_trim_c8513` (module docs).
pub fn trim_checks() -> anyhow::Result<Vec<Check>> {
    let m = RotorModel::load("uh60a")?;
    let c = crate::model::condition::Condition::load("c8513")?;
    let t = super::study::trim_rotor(
        &m,
        &c,
        super::aeroelastic::AeroelasticOptions::default(),
        super::study::trim_options(40)?,
        &mut |_| {},
    )?;
    let h = t.revolution.mean_hub();
    let tr = t.targets.thrust_n * t.targets.radius_m;
    // the energy balance needs a periodic revolution: the lag motion settles slowly (the lag
    // damper alone takes tens of revolutions), so march on at the trimmed strokes first (module
    // docs: 10.3 % off right after the trim, 0.72 % after 30 more revolutions)
    let mut r = t.rotor;
    let u = t.trim.u_m;
    let mut rev = r.revolution(&mut |_| u)?;
    for _ in 0..ENERGY_SETTLE_REVS {
        rev = r.revolution(&mut |_| u)?;
    }
    let [shaft, aero, damper] = rev.mean_power();
    Ok(vec![
        Check::new("thrust_n", t.targets.thrust_n, h[2], 0.01),
        Check::with_scale("mx_nm", t.targets.mx_nm, h[3], tr, 0.01),
        Check::with_scale("my_nm", t.targets.my_nm, h[4], tr, 0.01),
        Check::new(
            "shaft_power_w_vs_aero_plus_damper",
            shaft,
            aero + damper,
            0.01,
        ),
        Check::info("trim_revolutions", t.trim.revs as f64),
    ])
}

/// The rotor's verification cases.
pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "uh60a_fan_plot",
            description: "embedded UH-60A fan plot at 100 % N_R against Bowen-Davies (2015, digitized): lag1 within 0.02/rev, flap1-2 within 2 %, flap3, lag2, torsion1, flap4 within 5 %",
            fast: true,
            run: fan_checks,
        },
        Case {
            name: "rigid_flap_floquet",
            description: "rigid flapping blade in forward flight, Lock number 12 (Peters & Hohenemser 1971): Floquet exponents in hover (closed form) and their sum against -gamma/8 at mu 0.5-2 (Liouville)",
            fast: true,
            run: rigid_flap_checks,
        },
        Case {
            name: "flap_lag_hover",
            description: "hingeless rigid blade on root springs in hover, flap-lag (Ormiston & Hodges 1972): closed forms at zero pitch, trace and conservative limits, the instability band about nu_zeta = nu_beta without elastic coupling",
            fast: true,
            run: flap_lag_checks,
        },
        Case {
            name: "uh60a_trim_c8513",
            description: "embedded UH-60A trimmed on its servos at c8513: the revolution after the trim against the targets (1 %), shaft power against aerodynamic plus damper power (energy balance, 1 %)",
            fast: false,
            run: trim_checks,
        },
    ]
}
