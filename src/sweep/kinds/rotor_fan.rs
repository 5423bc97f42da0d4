//! `rotor-fan`: the fan (Campbell) diagram of the elastic rotor's blade with its pitch link
//! ([`crate::rotor::fan`], as `hhc rotor fan`), over a list of speed ratios, on a rotor model
//! with the sweep's overrides (e.g. `pitch_link.stiffness_lb_per_ft`, thesis Fig. 2.4).
//!
//! Model: a rotor file with `[blade_structure]` (the embedded `uh60a` or a file). Settings
//! (`[settings.rotor-fan]`): `ratios` = the speed ratios Omega / Omega_ref (each in [0, 10],
//! increasing, 1.0 among them, at most 200; default 0, 0.1, ..., 1.2), `modes` per speed (1..=60,
//! default 10). The case folder gets `fan.csv` and `fan.svg`; the results are the frequencies
//! at the nominal speed (per rev and Hz) of the branches named there [`BRANCHES`] (NaN for a
//! branch the model has not among its lowest `modes`).

use super::rotor_input::rotor_model;
use crate::error::InputError;
use crate::model::rotor::RotorModel;
use crate::sweep::{CaseInput, Ctx, Study};
use serde::Deserialize;
use std::path::Path;

/// The branches reported, named at the nominal speed.
pub const BRANCHES: [&str; 7] = [
    "lag1", "flap1", "flap2", "flap3", "lag2", "torsion1", "flap4",
];

/// The `rotor-fan` kind.
pub struct RotorFan;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Settings {
    #[serde(default = "default_ratios")]
    ratios: Vec<f64>,
    #[serde(default = "default_modes")]
    modes: usize,
}

fn default_ratios() -> Vec<f64> {
    (0..=12).map(|k| k as f64 / 10.0).collect()
}
fn default_modes() -> usize {
    10
}

fn prepare(case: &CaseInput) -> Result<(RotorModel, Settings), InputError> {
    let s: Settings = case.settings_as("rotor-fan")?;
    let bad = |m: String| InputError(format!("{}: settings.rotor-fan.{m}", case.label));
    let r = &s.ratios;
    if r.is_empty()
        || r.len() > 200
        || r.iter()
            .any(|x| !(x.is_finite() && (0.0..=10.0).contains(x)))
        || r.windows(2).any(|w| w[1] <= w[0])
    {
        return Err(bad(format!(
            "ratios = {r:?}: 1 to 200 increasing speed ratios in [0, 10]"
        )));
    }
    if !r.iter().any(|x| (x - 1.0).abs() < 1e-9) {
        return Err(bad(format!(
            "ratios = {r:?}: must contain 1.0 (the branches are named at the nominal speed)"
        )));
    }
    if !(1..=60).contains(&s.modes) {
        return Err(bad(format!("modes = {} must be in 1..=60", s.modes)));
    }
    Ok((rotor_model(case)?, s))
}

impl Study for RotorFan {
    fn kind(&self) -> &'static str {
        "rotor-fan"
    }
    fn about(&self) -> &'static str {
        "fan diagram of the elastic rotor blade with its pitch link: branch frequencies at nominal speed"
    }
    fn columns(&self) -> Vec<String> {
        let mut c = vec!["omega_rad_s".to_string()];
        for b in BRANCHES {
            c.push(format!("{b}_per_rev"));
            c.push(format!("{b}_frequency_hz"));
        }
        c
    }
    fn validate(&self, case: &CaseInput) -> Result<(), InputError> {
        prepare(case).map(|_| ())
    }
    fn run(&self, case: &CaseInput, out: &Path, _ctx: &Ctx) -> anyhow::Result<Vec<f64>> {
        let (m, s) = prepare(case)?;
        let fan = crate::rotor::fan::fan(&m, &s.ratios, s.modes, |_, _| {})?;
        fan.write_csv(&out.join("fan.csv"), m.omega_rad_s)?;
        let published = crate::rotor::verify::published_fan_for(&m)?;
        let published = published.as_deref().map(|p| (p, m.omega_rad_s));
        crate::report::rotor::write_fan_plot(&out.join("fan.svg"), &fan, published)?;
        let rev_hz = m.omega_rad_s / (2.0 * std::f64::consts::PI);
        let mut row = vec![m.omega_rad_s];
        for b in BRANCHES {
            let p = fan.per_rev_of(b, 1.0).unwrap_or(f64::NAN);
            row.push(p);
            row.push(p * rev_hz);
        }
        Ok(row)
    }
}
