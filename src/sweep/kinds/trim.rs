//! `trim`: the coupled aeroelastic rotor trimmed on its three servos for a flight condition
//! ([`crate::rotor::study::trim_rotor`], as `hhc rotor trim`).
//!
//! Model: a rotor file with `[blade_structure]`. Settings (`[settings.trim]`): `condition`
//! (`hover`, `c8513` or a condition file; default `c8513`), `dpsi_deg` (azimuth step, in (0, 10],
//! dividing 360; default 2), `max_revs` (revolutions allowed, settling included, 8..=400;
//! default 40). The case folder gets what `hhc rotor trim` writes (`controls.csv`,
//! `trim_history.csv`, `hub_loads.csv`, `hub_harmonics.csv`, `blade_loads.csv`, plots,
//! `trim.toml`) and the case's rotor as `rotor.toml`, which `trim.toml` names, so that
//! `hhc rotor run --from CASE_DIR` and a later `rotor-run` stage restart from it. Results: the
//! trimmed thrust and hub moments, the servo strokes and equivalent blade pitch controls, the
//! revolutions taken, the N/rev hub-load amplitudes of the revolution after trim and the wall
//! time.

use super::rotor_input::{
    condition, condition_spec, default_condition, default_dpsi, default_max_trim_revs, rotor_model,
    write_model,
};
use crate::error::InputError;
use crate::model::condition::Condition;
use crate::model::rotor::RotorModel;
use crate::rotor::aeroelastic::AeroelasticOptions;
use crate::rotor::study::{hub_amplitude, trim_options, trim_rotor, TrimState, Trimmed};
use crate::rotor::trim::TrimOptions;
use crate::sweep::{CaseInput, Ctx, Study};
use serde::Deserialize;
use std::path::Path;

/// The `trim` kind.
pub struct Trim;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Settings {
    #[serde(default = "default_condition")]
    condition: String,
    #[serde(default = "default_dpsi")]
    dpsi_deg: f64,
    #[serde(default = "default_max_trim_revs")]
    max_revs: usize,
}

/// A trim case's inputs, read and checked once: the `trim` kind and the kinds that trim the
/// rotor as their first step (`rotor-stability`).
pub(super) struct TrimCase {
    pub(super) model: RotorModel,
    pub(super) condition: Condition,
    condition_spec: String,
    aopts: AeroelasticOptions,
    topts: TrimOptions,
    dpsi_deg: f64,
}

impl TrimCase {
    /// The case's rotor and the settings `condition`, `dpsi_deg`, `max_revs` of `[settings.KIND]`
    /// checked (errors name the case and the field).
    pub(super) fn prepare(
        case: &CaseInput,
        kind: &str,
        condition_name: &str,
        dpsi_deg: f64,
        max_revs: usize,
    ) -> Result<Self, InputError> {
        let bad = |m: String| InputError(format!("{}: settings.{kind}.{m}", case.label));
        let aopts = AeroelasticOptions {
            dpsi_deg,
            ..Default::default()
        };
        aopts
            .validate()
            .map_err(|e| bad(format!("dpsi_deg: {}", e.0)))?;
        let topts = trim_options(max_revs).map_err(|e| bad(e.0))?;
        Ok(Self {
            model: rotor_model(case)?,
            condition: condition(case, kind, condition_name)?,
            condition_spec: condition_spec(condition_name, case.base_dir),
            aopts,
            topts,
            dpsi_deg,
        })
    }

    /// Trim the rotor (a free wake's sums on the run's `--backend`, a progress note per trim
    /// revolution) and write what `hhc rotor trim` writes, with the case's rotor as
    /// `rotor.toml` (named by `trim.toml`, so that the folder restarts).
    pub(super) fn trim_and_write(
        &self,
        case: &CaseInput,
        out: &Path,
        ctx: &Ctx,
    ) -> anyhow::Result<(Trimmed, TrimState)> {
        let aopts = AeroelasticOptions {
            backend: ctx.backend,
            ..self.aopts
        };
        let trimmed = trim_rotor(&self.model, &self.condition, aopts, self.topts, &mut |r| {
            (ctx.note)(&r.describe())
        })?;
        let model_file = write_model(case, out)?;
        let state = TrimState::of(model_file, &self.condition_spec, self.dpsi_deg, &trimmed);
        crate::report::rotor::write_trim_outputs(out, &trimmed, &state, self.model.blades)?;
        Ok((trimmed, state))
    }
}

fn prepare(case: &CaseInput) -> Result<TrimCase, InputError> {
    let s: Settings = case.settings_as("trim")?;
    TrimCase::prepare(case, "trim", &s.condition, s.dpsi_deg, s.max_revs)
}

impl Study for Trim {
    fn kind(&self) -> &'static str {
        "trim"
    }
    fn about(&self) -> &'static str {
        "trim of the coupled aeroelastic rotor on its servos for a flight condition"
    }
    fn columns(&self) -> Vec<String> {
        [
            "thrust_n",
            "mx_nm",
            "my_nm",
            "servo_f_m",
            "servo_l_m",
            "servo_a_m",
            "theta0_deg",
            "theta1c_deg",
            "theta1s_deg",
            "revs",
            "fz_nrev_n",
            "mx_nrev_nm",
            "my_nrev_nm",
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
        let (trimmed, state) = p.trim_and_write(case, out, ctx)?;
        let n = p.model.blades;
        let (y, u, c) = (trimmed.trim.y, state.servo_m, state.controls_deg);
        let rev = &trimmed.revolution;
        Ok(vec![
            y[0],
            y[1],
            y[2],
            u[0],
            u[1],
            u[2],
            c[0],
            c[1],
            c[2],
            state.revs as f64,
            hub_amplitude(rev, 2, n),
            hub_amplitude(rev, 3, n),
            hub_amplitude(rev, 4, n),
            t0.elapsed().as_secs_f64(),
        ])
    }
}
