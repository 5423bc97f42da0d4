//! Verification cases of the rotor (`hhc verify`): the embedded UH-60A's fan plot against the
//! published one.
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

/// The rotor's verification cases.
pub fn cases() -> Vec<Case> {
    vec![Case {
        name: "uh60a_fan_plot",
        description: "embedded UH-60A fan plot at 100 % N_R against Bowen-Davies (2015, digitized): lag1 within 0.02/rev, flap1-2 within 2 %, flap3, lag2, torsion1, flap4 within 5 %",
        fast: true,
        run: fan_checks,
    }]
}
