//! What the rotor kinds (`rotor-fan`, `trim`, `rotor-run`, `hhc`) read from a case: the elastic
//! rotor (docs/rotor.md; the embedded `uh60a` or a file, with the sweep's overrides) and a flight
//! condition named in the settings (`hover`, `c8513`, or a file relative to the sweep's model
//! folder); and the defaults of the settings they share.

use crate::error::InputError;
use crate::model::condition::Condition;
use crate::model::rotor::RotorModel;
use crate::sweep::CaseInput;
use std::path::{Path, PathBuf};

/// Default of the rotor kinds' `condition` setting.
pub fn default_condition() -> String {
    "c8513".into()
}

/// Default of the rotor kinds' `dpsi_deg` setting (azimuth step, deg).
pub fn default_dpsi() -> f64 {
    2.0
}

/// Default of the revolutions a rotor kind's trim may take (`max_revs`, `max_trim_revs`).
pub fn default_max_trim_revs() -> usize {
    40
}

/// The case's rotor model, validated, with its structural parts.
pub fn rotor_model(case: &CaseInput) -> Result<RotorModel, InputError> {
    let mut m: RotorModel = case.model_as()?;
    m.resolve_paths(case.base_dir);
    m.validate()
        .map_err(|e| InputError(format!("{}: model: {}", case.label, e.0)))?;
    m.structural_parts(case.label)?;
    Ok(m)
}

/// Where condition `name` is read from: an embedded name as is, a file relative to
/// `base_dir` (made absolute when it exists, so that a `trim.toml` naming it can be read from
/// anywhere).
pub fn condition_spec(name: &str, base_dir: &Path) -> String {
    match name {
        "hover" | "c8513" => name.to_string(),
        path => {
            let p = PathBuf::from(path);
            let p = if p.is_absolute() { p } else { base_dir.join(p) };
            std::fs::canonicalize(&p).unwrap_or(p).display().to_string()
        }
    }
}

/// Condition `name` of `settings.KIND.condition`, read and checked.
pub fn condition(case: &CaseInput, kind: &str, name: &str) -> Result<Condition, InputError> {
    Condition::load(&condition_spec(name, case.base_dir)).map_err(|e| {
        InputError(format!(
            "{}: settings.{kind}.condition: {}",
            case.label, e.0
        ))
    })
}

/// The case's model tree written to `out/rotor.toml` (so that the folder names the rotor it
/// was computed on and `hhc rotor run --from` can rebuild it); returns the file's name, relative
/// to `out` (the runner renames the case folder when the case is complete).
pub fn write_model(case: &CaseInput, out: &Path) -> anyhow::Result<&'static str> {
    let text = toml::to_string(case.model)?;
    crate::io::write_atomic(out.join(MODEL_FILE), |w| {
        w.write_all(text.as_bytes())?;
        Ok(())
    })?;
    Ok(MODEL_FILE)
}

/// The file a `trim` case's rotor is written to.
pub const MODEL_FILE: &str = "rotor.toml";
