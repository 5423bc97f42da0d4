//! The sweep file (TOML, docs/sweeps.md): what is swept, over which model, by which study kind.
//!
//! Reading is strict: unknown keys and wrong types are serde errors with the file and line; every
//! axis, override and option is checked here, and every case is checked by its study kind
//! ([`super::Sweep::load`]) before anything runs.

use super::cases::{Axis, Combine, Override, RawAxis};
use crate::error::InputError;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::{Spanned, Value};

/// Models compiled into the binary, usable as `model = "NAME"` without a file.
pub const EMBEDDED_MODELS: &[(&str, &str)] = &[
    ("uh60a", crate::model::rotor::UH60A_TOML),
    (
        "uh60a_hover",
        include_str!("../../sweeps/examples/uh60a_hover.toml"),
    ),
    (
        "mbd_rigid_blade_fan",
        include_str!("../../sweeps/examples/mbd_rigid_blade_fan.toml"),
    ),
];

/// The sweep file as written (serde).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSweep {
    /// One study kind, or a list of kinds run in order on every case (a pipeline).
    pub study: Spanned<Value>,
    /// Base model: an embedded name, a file relative to the sweep file, or an inline table.
    #[serde(default)]
    pub model: Option<Spanned<Value>>,
    /// Free text shown in the report.
    #[serde(default)]
    pub description: Option<String>,
    /// `grid` (default), `zip` or `lhs`.
    #[serde(default)]
    pub combine: Option<Spanned<String>>,
    /// Latin hypercube: number of samples.
    #[serde(default)]
    pub samples: Option<Spanned<i64>>,
    /// Latin hypercube: seed.
    #[serde(default)]
    pub seed: Option<u64>,
    /// Result columns kept in summary.csv (default: all).
    #[serde(default)]
    pub outputs: Option<Spanned<Vec<String>>>,
    /// Fixed overrides applied to every case, by dotted path.
    #[serde(default)]
    pub set: BTreeMap<String, Spanned<Value>>,
    /// Settings of each study kind, `[settings.KIND]`.
    #[serde(default)]
    pub settings: BTreeMap<String, Spanned<toml::Table>>,
    /// Parameter axes.
    #[serde(default)]
    pub axis: Vec<Spanned<RawAxis>>,
}

/// 1-based line of byte offset `at` in `text`.
pub fn line_of(text: &str, at: usize) -> usize {
    text[..at.min(text.len())].matches('\n').count() + 1
}

/// Where the base model comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelSource {
    /// No model (a study kind that needs none, e.g. `cms`).
    None,
    /// An embedded model of [`EMBEDDED_MODELS`].
    Embedded(String),
    /// A file.
    File(PathBuf),
    /// A table written in the sweep file.
    Inline,
}

/// The base model: its value tree, where it came from and the folder its relative paths start
/// from.
#[derive(Debug, Clone)]
pub struct BaseModel {
    /// Source.
    pub source: ModelSource,
    /// The model's TOML tree before overrides.
    pub tree: toml::Table,
    /// Its text (hashed with the sweep file, so a changed model is a different sweep).
    pub text: String,
    /// Folder for the model's relative paths (the model file's, else the sweep file's).
    pub dir: PathBuf,
}

/// Read the base model named by `model = ...` (`line`: its line in the sweep file).
pub(super) fn base_model(
    label: &str,
    sweep_dir: &Path,
    model: Option<&Spanned<Value>>,
    text: &str,
) -> Result<BaseModel, InputError> {
    let Some(m) = model else {
        return Ok(BaseModel {
            source: ModelSource::None,
            tree: toml::Table::new(),
            text: String::new(),
            dir: sweep_dir.to_path_buf(),
        });
    };
    let line = line_of(text, m.span().start);
    match m.get_ref() {
        Value::Table(t) => Ok(BaseModel {
            source: ModelSource::Inline,
            tree: t.clone(),
            text: String::new(),
            dir: sweep_dir.to_path_buf(),
        }),
        Value::String(name) => {
            if let Some((_, body)) = EMBEDDED_MODELS.iter().find(|(n, _)| n == name) {
                let tree = crate::model::parse_toml(body, &format!("embedded model {name}"))?;
                return Ok(BaseModel {
                    source: ModelSource::Embedded(name.clone()),
                    tree,
                    text: body.to_string(),
                    dir: sweep_dir.to_path_buf(),
                });
            }
            let path = sweep_dir.join(name);
            let body = std::fs::read_to_string(&path).map_err(|e| {
                InputError(format!(
                    "{label}: line {line}: model = {name:?}: cannot read {}: {e} (embedded models: {})",
                    path.display(),
                    EMBEDDED_MODELS
                        .iter()
                        .map(|(n, _)| *n)
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })?;
            let tree = crate::model::parse_toml(&body, &path.display().to_string())?;
            Ok(BaseModel {
                source: ModelSource::File(path.clone()),
                tree,
                text: body,
                dir: path.parent().unwrap_or(Path::new(".")).to_path_buf(),
            })
        }
        other => Err(InputError(format!(
            "{label}: line {line}: model must be a name, a file or a table, not {}",
            other.type_str()
        ))),
    }
}

/// The study kinds named by `study = ...`.
pub(super) fn study_kinds(
    label: &str,
    text: &str,
    s: &Spanned<Value>,
) -> Result<Vec<String>, InputError> {
    let line = line_of(text, s.span().start);
    let bad = |what: &str| {
        InputError(format!(
            "{label}: line {line}: study: {what} (a kind such as \"wake\", or a list of kinds run in order)"
        ))
    };
    let kinds: Vec<String> = match s.get_ref() {
        Value::String(k) => vec![k.clone()],
        Value::Array(a) => a
            .iter()
            .map(|v| v.as_str().map(str::to_string))
            .collect::<Option<_>>()
            .ok_or_else(|| bad("every stage must be a string"))?,
        other => return Err(bad(&format!("{} given", other.type_str()))),
    };
    if kinds.is_empty() {
        return Err(bad("the list is empty"));
    }
    for (i, k) in kinds.iter().enumerate() {
        if kinds[..i].contains(k) {
            return Err(bad(&format!("stage {k:?} is listed twice")));
        }
        if super::study::find(k).is_none() {
            return Err(InputError(format!(
                "{label}: line {line}: study: unknown kind {k:?} (known: {})",
                super::study::registry()
                    .iter()
                    .map(|s| s.kind())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
    }
    Ok(kinds)
}

/// Fixed overrides of `[set]`, flattened to dotted paths (a nested table written with dotted
/// keys gives its leaves).
pub(super) fn fixed_overrides(text: &str, set: &BTreeMap<String, Spanned<Value>>) -> Vec<Override> {
    fn walk(prefix: &str, v: &Value, line: usize, out: &mut Vec<Override>) {
        match v {
            Value::Table(t) => {
                for (k, v) in t {
                    walk(&format!("{prefix}.{k}"), v, line, out);
                }
            }
            leaf => out.push(Override::new(prefix, leaf.clone(), line)),
        }
    }
    let mut out = Vec::new();
    for (k, v) in set {
        walk(k, v.get_ref(), line_of(text, v.span().start), &mut out);
    }
    out
}

/// The axes and how they combine.
pub(super) fn axes(
    label: &str,
    text: &str,
    raw: &RawSweep,
) -> Result<(Vec<Axis>, Combine), InputError> {
    let combine_line = raw
        .combine
        .as_ref()
        .map(|c| line_of(text, c.span().start))
        .unwrap_or(1);
    let combine = match raw.combine.as_ref().map(|c| c.get_ref().as_str()) {
        None | Some("grid") => Combine::Grid,
        Some("zip") => Combine::Zip,
        Some("lhs") => {
            let Some(n) = &raw.samples else {
                return Err(InputError(format!(
                    "{label}: line {combine_line}: combine = \"lhs\" needs samples = N (1..=100000)"
                )));
            };
            let v = *n.get_ref();
            if !(1..=100_000).contains(&v) {
                return Err(InputError(format!(
                    "{label}: line {}: samples = {v} must be in 1..=100000",
                    line_of(text, n.span().start)
                )));
            }
            Combine::Lhs {
                samples: v as usize,
                seed: raw.seed.unwrap_or(0),
            }
        }
        Some(o) => {
            return Err(InputError(format!(
            "{label}: line {combine_line}: combine = {o:?}: expected \"grid\", \"zip\" or \"lhs\""
        )))
        }
    };
    if !matches!(combine, Combine::Lhs { .. }) && (raw.samples.is_some() || raw.seed.is_some()) {
        return Err(InputError(format!(
            "{label}: samples and seed belong to combine = \"lhs\""
        )));
    }
    let mut out = Vec::with_capacity(raw.axis.len());
    for a in &raw.axis {
        let line = line_of(text, a.span().start);
        let ax = Axis::from_raw(a.get_ref(), matches!(combine, Combine::Lhs { .. }), line)
            .map_err(|m| {
                InputError(format!(
                    "{label}: line {line}: axis {:?}: {m}",
                    a.get_ref().path
                ))
            })?;
        if let Some(prev) = out.iter().find(|p: &&Axis| p.path == ax.path) {
            return Err(InputError(format!(
                "{label}: line {line}: axis {:?} is already swept (line {})",
                ax.path, prev.line
            )));
        }
        out.push(ax);
    }
    if matches!(combine, Combine::Zip) {
        if let Some(first) = out.first() {
            if let Some(b) = out.iter().find(|a| a.values.len() != first.values.len()) {
                return Err(InputError(format!(
                    "{label}: line {}: combine = \"zip\": axis {:?} has {} values but axis {:?} (line {}) has {}",
                    b.line,
                    b.path,
                    b.values.len(),
                    first.path,
                    first.line,
                    first.values.len()
                )));
            }
        }
    }
    Ok((out, combine))
}
