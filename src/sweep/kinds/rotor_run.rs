//! `rotor-run`: time histories of the coupled rotor under commanded servo strokes
//! ([`crate::rotor::history`], as `hhc rotor run`), from the trimmed state of an earlier `trim`
//! stage of the same pipeline or from a cold start in a flight condition.
//!
//! Model: a rotor file with `[blade_structure]`. Settings (`[settings.rotor-run]`):
//! `condition` (`hover`, `c8513` or a file; default `c8513`) and `dpsi_deg` (default 2) for a
//! cold start — after a `trim` stage the trim's condition, step and strokes are used instead
//! (its `trim.toml`); `revs` recorded (1..=400, default 4), `settle_revs` at the starting
//! strokes before recording (0..=100, default 4), `servo_cmd` (optional CSV
//! `t_s,servo_f_m,servo_l_m,servo_a_m` of increments, relative to the sweep's model folder). The
//! case folder gets what `hhc rotor run` writes (`history.csv`, the last revolution's
//! `hub_loads.csv`, `hub_harmonics.csv`, `blade_loads.csv` and plots). Results: the mean hub
//! loads and the N/rev amplitudes of fz, mx, my over the last revolution, whether the run
//! started from a trim (1) or a cold start (0), and the wall time.

use super::rotor_input::{condition, default_condition, default_dpsi, rotor_model};
use crate::error::InputError;
use crate::model::condition::Condition;
use crate::model::rotor::RotorModel;
use crate::rotor::history::{run_rotor, RunSpec, ServoTable};
use crate::rotor::study::{cold_start_servo, hub_amplitude, TrimState};
use crate::sweep::{CaseInput, Ctx, Study};
use serde::Deserialize;
use std::path::Path;

/// The `rotor-run` kind.
pub struct RotorRun;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Settings {
    #[serde(default = "default_condition")]
    condition: String,
    #[serde(default = "default_dpsi")]
    dpsi_deg: f64,
    #[serde(default = "default_revs")]
    revs: usize,
    #[serde(default = "default_revs")]
    settle_revs: usize,
    #[serde(default)]
    servo_cmd: Option<String>,
}

fn default_revs() -> usize {
    4
}

struct Prepared {
    model: RotorModel,
    condition: Condition,
    settings: Settings,
    command: Option<ServoTable>,
}

fn prepare(case: &CaseInput) -> Result<Prepared, InputError> {
    let s: Settings = case.settings_as("rotor-run")?;
    let bad = |m: String| InputError(format!("{}: settings.rotor-run: {m}", case.label));
    RunSpec {
        u0_m: [0.0; 3],
        dpsi_deg: s.dpsi_deg,
        settle_revs: s.settle_revs,
        revs: s.revs,
        command: None,
        backend: crate::compute::Backend::Cpu,
        wake_vtp: None,
    }
    .validate()
    .map_err(|e| bad(e.0))?;
    let command = s
        .servo_cmd
        .as_deref()
        .map(|f| ServoTable::read(&case.base_dir.join(f)))
        .transpose()
        .map_err(|e| bad(format!("servo_cmd: {}", e.0)))?;
    Ok(Prepared {
        model: rotor_model(case)?,
        condition: condition(case, "rotor-run", &s.condition)?,
        settings: s,
        command,
    })
}

impl Study for RotorRun {
    fn kind(&self) -> &'static str {
        "rotor-run"
    }
    fn about(&self) -> &'static str {
        "time histories of the coupled rotor under commanded servo strokes (after a trim stage or from a cold start)"
    }
    fn columns(&self) -> Vec<String> {
        [
            "fx_mean_n",
            "fy_mean_n",
            "fz_mean_n",
            "mx_mean_nm",
            "my_mean_nm",
            "mz_mean_nm",
            "fz_nrev_n",
            "mx_nrev_nm",
            "my_nrev_nm",
            "from_trim",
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
        let trim = ctx.previous.iter().rev().find(|s| s.kind == "trim");
        let (cond, u0, dpsi) = match trim {
            Some(stage) => {
                let st: TrimState = crate::model::read_toml(&stage.dir.join("trim.toml"))?;
                let (_, condition) = st.resolved(&stage.dir);
                (Condition::load(&condition)?, st.servo_m, st.dpsi_deg)
            }
            None => (
                p.condition.clone(),
                cold_start_servo(&p.model, &p.condition)?,
                p.settings.dpsi_deg,
            ),
        };
        let spec = RunSpec {
            u0_m: u0,
            dpsi_deg: dpsi,
            settle_revs: p.settings.settle_revs,
            revs: p.settings.revs,
            command: p.command.as_ref(),
            backend: ctx.backend,
            wake_vtp: None,
        };
        let run = run_rotor(&p.model, &cond, &spec, &mut |_, _, _, _| {})?;
        let n = p.model.blades;
        crate::report::rotor::write_run_outputs(out, &run, n)?;
        let last = run.last_revolution();
        let mut row = last.mean_hub().to_vec();
        row.extend([
            hub_amplitude(&last, 2, n),
            hub_amplitude(&last, 3, n),
            hub_amplitude(&last, 4, n),
            if trim.is_some() { 1.0 } else { 0.0 },
            t0.elapsed().as_secs_f64(),
        ]);
        Ok(row)
    }
}
