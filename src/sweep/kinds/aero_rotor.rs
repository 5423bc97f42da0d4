//! `aero-rotor`: the isolated rotor with rigid blades of `hhc aero rotor` ([`crate::aero::rotor`]):
//! blade elements, the model's inflow, marched to a periodic state. Model: a rotor model
//! (docs/rotor_model.md, docs/aero.md); no settings. The case folder gets the files of `hhc aero
//! rotor` (summary.csv, history.csv, inflow.csv, blade1.csv, loads.svg).

use crate::aero::AeroError;
use crate::error::InputError;
use crate::model::rotor::RotorModel;
use crate::sweep::{CaseInput, Ctx, Study};
use serde::Deserialize;
use std::path::Path;

/// The `aero-rotor` kind.
pub struct AeroRotor;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Settings {}

fn prepare(case: &CaseInput) -> Result<RotorModel, InputError> {
    let _: Settings = case.settings_as("aero-rotor")?;
    let m: RotorModel = case.model_as()?;
    m.validate()
        .and_then(|_| m.aero.validate())
        .map_err(|e| InputError(format!("{}: model: {}", case.label, e.0)))?;
    Ok(m)
}

impl Study for AeroRotor {
    fn kind(&self) -> &'static str {
        "aero-rotor"
    }
    fn about(&self) -> &'static str {
        "isolated rotor with rigid blades (blade elements and inflow): thrust, power, figure of merit"
    }
    fn columns(&self) -> Vec<String> {
        [
            "thrust_n",
            "torque_n_m",
            "power_w",
            "ct",
            "cp",
            "figure_of_merit",
            "ct_over_sigma",
            "lambda_i_mean",
            "revolutions",
        ]
        .map(String::from)
        .to_vec()
    }
    fn validate(&self, case: &CaseInput) -> Result<(), InputError> {
        prepare(case).map(|_| ())
    }
    fn run(&self, case: &CaseInput, out: &Path, _ctx: &Ctx) -> anyhow::Result<Vec<f64>> {
        let m = prepare(case)?;
        let run = crate::aero::isolated::run(&m, &|n: &str| {
            crate::aero::c81::resolve_in(case.base_dir, n)
        })
        .map_err(|e| match e {
            AeroError::Input(msg) => crate::error::bad_input(format!("{}: {msg}", case.label)),
            o => anyhow::Error::new(o),
        })?;
        crate::report::aero::write_rotor_run(&run, out)?;
        let t = run.totals;
        Ok(vec![
            t.thrust_n,
            t.torque_n_m,
            t.power_w,
            t.ct,
            t.cp,
            t.fm,
            t.ct / run.solidity,
            run.lambda_mean,
            run.history.len() as f64,
        ])
    }
}
