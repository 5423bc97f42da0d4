//! Verification cases of the rotor (`hhc verify`): the embedded UH-60A's fan plot against the
//! published one, and the Floquet analysis on the rigid flapping blade.
//!
//! # Rigid flapping blade (`rigid_flap_floquet`)
//! [`super::stability::rigid_flap_exponents`] at Lock number 12 and nu = 1/rev (the case of
//! Peters and Hohenemser 1971): the hover exponents against the closed form
//! `-gamma/16 +- i sqrt(1 - (gamma/16)^2)` (the imaginary part modulo 1/rev, as a monodromy over
//! one revolution gives it: 1 - 0.6614 = 0.3386), and at mu = 0.5, 1.0, 1.5, 2.0 the sum of the two
//! real parts against `-gamma/8` (Liouville's formula, exact for this equation); the advance
//! ratios where the frequency locks to 1/2 rev and where the blade goes unstable are reported.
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
    ]
}
