//! Input data types (serde, TOML) shared by the physics modules, with validation that names the
//! field and the limit. Data only (the solvers' settings read from the same files included, as
//! [`wake_options`]): no solver code lives here.
//!
//! The settings enums parse from text with [`parse_name`] (`FromStr`), using the names their TOML
//! fields take, so the command line (which wraps no library enum in clap types) and the files accept
//! the same words.

pub mod condition;
pub mod parts;
pub mod rotor;
#[cfg(test)]
mod rotor_file_tests;
pub mod wake_options;

use crate::error::InputError;
use std::path::Path;

/// Linear interpolation of the table `pts` (`(x, y)`, x increasing) at `x`, held constant beyond
/// its ends (0 for an empty table): the lookup of the input files' tables (twist, Mach
/// characteristics, spanwise samples).
pub fn table_lerp(pts: &[(f64, f64)], x: f64) -> f64 {
    match pts {
        [] => 0.0,
        [(_, y)] => *y,
        [first, .., last] => {
            if x <= first.0 {
                return first.1;
            }
            if x >= last.0 {
                return last.1;
            }
            let k = pts.partition_point(|q| q.0 <= x) - 1;
            let f = (x - pts[k].0) / (pts[k + 1].0 - pts[k].0);
            pts[k].1 + f * (pts[k + 1].1 - pts[k].1)
        }
    }
}

/// A unit variant of a settings enum from its file name (`"lamb-oseen"`, `"pc2b"`); `what` names
/// the setting in the error, which lists the accepted names.
pub fn parse_name<T: serde::de::DeserializeOwned>(what: &str, s: &str) -> Result<T, InputError> {
    use serde::de::IntoDeserializer;
    T::deserialize(s.into_deserializer())
        .map_err(|e: serde::de::value::Error| InputError(format!("{what} '{s}': {e}")))
}

/// `impl FromStr` through [`parse_name`] for settings enums: `from_str_by_name!(Type => "what")`.
#[macro_export]
macro_rules! from_str_by_name {
    ($($t:ty => $what:literal),* $(,)?) => {
        $(impl std::str::FromStr for $t {
            type Err = $crate::error::InputError;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                $crate::model::parse_name($what, s)
            }
        })*
    };
}

/// Read and parse a TOML file into `T`, with errors naming the file, the line and the field.
pub fn read_toml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, InputError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError(format!("{}: cannot read: {e}", path.display())))?;
    parse_toml(&text, &path.display().to_string())
}

/// Parse TOML text; `label` names the source in messages.
pub fn parse_toml<T: serde::de::DeserializeOwned>(
    text: &str,
    label: &str,
) -> Result<T, InputError> {
    toml::from_str(text).map_err(|e| {
        let line = e
            .span()
            .map(|s| {
                format!(
                    "line {}: ",
                    text[..s.start.min(text.len())].lines().count().max(1)
                )
            })
            .unwrap_or_default();
        InputError(format!("{label}: {line}{}", e.message()))
    })
}
