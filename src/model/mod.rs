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

/// Where `x` falls among the increasing abscissae `xs`: `(i, j, t)`, the interpolated value being
/// `y[i] + t (y[j] - y[i])`, held constant beyond the ends as in [`table_lerp`] (`t` in [0, 1];
/// `i = j = 0` for fewer than two points). For a lookup repeated at fixed abscissae.
pub fn bracket(xs: &[f64], x: f64) -> (usize, usize, f64) {
    match xs.len() {
        0 | 1 => (0, 0, 0.0),
        n => {
            let i = xs.partition_point(|&a| a <= x).saturating_sub(1).min(n - 2);
            let t = ((x - xs[i]) / (xs[i + 1] - xs[i])).clamp(0.0, 1.0);
            (i, i + 1, t)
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

#[cfg(test)]
mod tests {
    use super::{bracket, table_lerp};

    /// A linear function is reproduced exactly inside the abscissae, and beyond them both
    /// lookups hold the end values; with one point the bracket names it.
    #[test]
    fn bracket_interpolates_as_table_lerp() {
        let xs = [0.2, 0.5, 0.55, 1.0];
        let f = |x: f64| 3.0 - 2.0 * x;
        let pts: Vec<(f64, f64)> = xs.iter().map(|&x| (x, f(x))).collect();
        for x in [-1.0, 0.2, 0.3, 0.5, 0.52, 0.9, 1.0, 4.0] {
            let (i, j, t) = bracket(&xs, x);
            let y = pts[i].1 + t * (pts[j].1 - pts[i].1);
            let want = f(x.clamp(0.2, 1.0));
            assert!((y - want).abs() < 1e-14, "x {x}: {y} vs {want}");
            assert!((y - table_lerp(&pts, x)).abs() < 1e-14);
        }
        assert_eq!(bracket(&[0.7], 3.0), (0, 0, 0.0));
    }
}
