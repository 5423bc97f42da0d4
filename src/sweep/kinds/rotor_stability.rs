//! `rotor-stability`: the coupled rotor trimmed for a flight condition and its partial Floquet
//! analysis about the trimmed periodic solution ([`crate::rotor::floquet`], as `hhc rotor
//! stability`), so that a sweep over rotor speed (`omega_rad_s`), the condition or any model
//! value plots the damping against it.
//!
//! Model: a rotor file with `[blade_structure]`. Settings (`[settings.rotor-stability]`):
//! `condition` (`hover`, `c8513` or a condition file; default `c8513`), `dpsi_deg` (default 2),
//! `max_revs` (trim revolutions, 8..=400; default 40), `revs` (revolutions of the perturbed
//! response, 6..=200; default 24), `perturbation_m_s` (tip velocity perturbation, (0, 5]; default
//! 0.2). The case folder gets the trim's files (restartable: `trim.toml`, `rotor.toml`) and
//! `stability.csv`, `stability.svg`. Results (well-determined modes only): the smallest lag1
//! damping ratio and its frequency; the least stable mode's `Re s` (per rev), frequency and
//! damping ratio; the count of modes with `Re s > 0` and of modes; the trim's revolutions and the
//! wall time.

use super::rotor_input::{default_condition, default_dpsi, default_max_trim_revs};
use super::trim::TrimCase;
use crate::error::InputError;
use crate::rotor::floquet::{fan_branches, rotor_stability, StabilityOptions, StabilitySummary};
use crate::sweep::{CaseInput, Ctx, Study};
use serde::Deserialize;
use std::path::Path;

/// The `rotor-stability` kind.
pub struct RotorStability;

fn default_revs() -> usize {
    24
}

fn default_perturbation() -> f64 {
    0.2
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Settings {
    #[serde(default = "default_condition")]
    condition: String,
    #[serde(default = "default_dpsi")]
    dpsi_deg: f64,
    #[serde(default = "default_max_trim_revs")]
    max_revs: usize,
    #[serde(default = "default_revs")]
    revs: usize,
    #[serde(default = "default_perturbation")]
    perturbation_m_s: f64,
}

const KIND: &str = "rotor-stability";

/// A case's inputs, read and checked once.
struct Prepared {
    trim: TrimCase,
    opts: StabilityOptions,
}

fn prepare(case: &CaseInput) -> Result<Prepared, InputError> {
    let s: Settings = case.settings_as(KIND)?;
    let trim = TrimCase::prepare(case, KIND, &s.condition, s.dpsi_deg, s.max_revs)?;
    let opts = StabilityOptions {
        revs: s.revs,
        perturbation_m_s: s.perturbation_m_s,
        ..Default::default()
    };
    opts.validate()
        .map_err(|e| InputError(format!("{}: settings.{KIND}.{}", case.label, e.0)))?;
    Ok(Prepared { trim, opts })
}

impl Study for RotorStability {
    fn kind(&self) -> &'static str {
        KIND
    }
    fn about(&self) -> &'static str {
        "aeroelastic stability of the trimmed coupled rotor (partial Floquet analysis)"
    }
    fn columns(&self) -> Vec<String> {
        [
            "lag1_damping_ratio",
            "lag1_per_rev",
            "least_re_s_per_rev",
            "least_per_rev",
            "least_damping_ratio",
            "unstable_modes",
            "modes",
            "trim_revs",
            "time_s",
        ]
        .map(String::from)
        .to_vec()
    }
    fn validate(&self, case: &CaseInput) -> Result<(), InputError> {
        prepare(case).map(|_| ())
    }
    fn run(&self, case: &CaseInput, out: &Path, ctx: &Ctx) -> anyhow::Result<Vec<f64>> {
        let p = prepare(case)?;
        let t0 = std::time::Instant::now();
        let (trimmed, state) = p.trim.trim_and_write(case, out, ctx)?;
        let branches = fan_branches(&p.trim.model)?;
        let modes = rotor_stability(&trimmed.rotor, &branches, &p.opts, |_, _| {})?;
        let omega = p.trim.model.omega_rad_s;
        crate::report::rotor::write_stability(&out.join("stability.csv"), &modes, omega)?;
        crate::report::rotor::write_stability_plot(&out.join("stability.svg"), &modes)?;
        let x = StabilitySummary::of(&modes);
        Ok(vec![
            x.lag1_damping_ratio,
            x.lag1_per_rev,
            x.least_re_s,
            x.least_per_rev,
            x.least_damping_ratio,
            x.unstable as f64,
            x.modes as f64,
            state.revs as f64,
            t0.elapsed().as_secs_f64(),
        ])
    }
}
