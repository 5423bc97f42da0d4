//! The TOML multibody model format (documented in `docs/multibody.md`).
//!
//! A [`ModelFile`] (serde, `deny_unknown_fields`) lists named nodes, section tables, beams,
//! rigid bodies, joints, forces, solver settings and outputs; [`ModelFile::build`] turns it into
//! a [`System`] and a [`Names`] map, with errors that name the item and field. A joint's or a
//! force's `type`, a time function's `kind` and a damper's `law` select a variant of a tagged
//! enum holding that variant's fields only, so a field of another type is a parse error. Units are SI;
//! angles in fields ending in `_deg` are degrees (converted at the edge).
//!
//! This module holds the file's types; `build.rs` turns them into the solver's objects.

use super::{BeamId, ForceId, JointId, NodeId};
use serde::Deserialize;
use std::collections::BTreeMap;

mod build;

/// Top level of a model file.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// Solver settings.
    #[serde(default)]
    pub solver: SolverSpec,
    /// Free nodes (beams create their own).
    #[serde(default)]
    pub node: Vec<NodeSpec>,
    /// Section tables.
    #[serde(default, deserialize_with = "item::list")]
    pub section_table: Vec<SectionTableSpec>,
    /// Beams.
    #[serde(default)]
    pub beam: Vec<BeamSpec>,
    /// Rigid bodies.
    #[serde(default)]
    pub body: Vec<BodySpec>,
    /// Joints.
    #[serde(default, deserialize_with = "item::list")]
    pub joint: Vec<JointSpec>,
    /// Force elements.
    #[serde(default, deserialize_with = "item::list")]
    pub force: Vec<ForceSpec>,
    /// Super-elements (reduced models written by `hhc cms reduce`).
    #[serde(default)]
    pub superelement: Vec<SuperElementSpec>,
    /// Outputs of `hhc mbd run`.
    #[serde(default)]
    pub output: OutputSpec,
}

/// `[[superelement]]`: a reduced model folder (`M.mtx`, `K.mtx`) whose first `6 * nodes.len()`
/// coordinates are the boundary nodes' DOFs (u_x, u_y, u_z, theta_x, theta_y, theta_z, node by
/// node, global axes), tied to the named nodes (at the same positions).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuperElementSpec {
    /// Name.
    pub name: String,
    /// Folder with `M.mtx` and `K.mtx` (relative paths: to the model file's folder).
    pub dir: String,
    /// Tied nodes, in the boundary order.
    pub nodes: Vec<String>,
    /// Modal damping ratio: one value for all modes or one per mode (default: undamped).
    #[serde(default)]
    pub damping_ratio: Vec<f64>,
}

/// `[solver]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// Gravity (m/s^2).
    #[serde(default)]
    pub gravity: [f64; 3],
    /// Generalized-alpha spectral radius (default 0.8).
    #[serde(default = "d_rho")]
    pub rho_inf: f64,
    /// Time step (s, default 1e-3).
    #[serde(default = "d_dt")]
    pub dt: f64,
    /// End time (s, default 1).
    #[serde(default = "d_one")]
    pub t_end: f64,
    /// Newton iterations per step (default 30).
    #[serde(default = "d_iter")]
    pub max_iter: usize,
    /// Newton tolerance (default 1e-10).
    #[serde(default = "d_tol")]
    pub tol: f64,
    /// Step halvings allowed on Newton failure (default 4).
    #[serde(default = "d_cuts")]
    pub max_cuts: usize,
    /// Steady spin (rad/s, about the origin) for `modes` and for the initial state of `run`.
    #[serde(default)]
    pub spin: [f64; 3],
    /// Load increments of the static solve (default 1).
    #[serde(default = "d_steps")]
    pub load_steps: usize,
    /// Modes to report (default 10).
    #[serde(default = "d_modes")]
    pub n_modes: usize,
    /// Reference rotation frequency for per-rev (Hz); default |spin| / 2 pi.
    pub rev_hz: Option<f64>,
    /// Solve the static (steady-spin) equilibrium before `run` (default false).
    #[serde(default)]
    pub static_first: bool,
}

fn d_rho() -> f64 {
    0.8
}
fn d_dt() -> f64 {
    1e-3
}
fn d_one() -> f64 {
    1.0
}
fn d_iter() -> usize {
    30
}
fn d_tol() -> f64 {
    1e-10
}
fn d_cuts() -> usize {
    4
}
fn d_steps() -> usize {
    1
}
fn d_modes() -> usize {
    10
}
fn d_order() -> usize {
    4
}

impl Default for SolverSpec {
    fn default() -> Self {
        toml::from_str("").expect("defaults parse")
    }
}

/// `[[node]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeSpec {
    /// Name.
    pub name: String,
    /// Position (m).
    pub position: [f64; 3],
    /// Body axis 1 (default x).
    pub axis1: Option<[f64; 3]>,
    /// Hint for body axis 2 (default y; orthogonalised).
    pub axis2: Option<[f64; 3]>,
}

/// `[[section_table]]`: rows `[s_m, ea_n, ga2_n, ga3_n, gj_n_m2, ei2_n_m2, ei3_n_m2,
/// m_kg_per_m, i2_kg_m, i3_kg_m]`, optionally followed by `cg2_m, cg3_m` (c.g. offset), or the
/// embedded UH-60A table (`builtin = "uh60a"` with `ea_n`, `ga_n`; no `rows`).
#[derive(Debug, Clone, Deserialize)]
#[serde(try_from = "RawSectionTable")]
pub struct SectionTableSpec {
    /// Name.
    pub name: String,
    /// Where the sections come from.
    pub source: SectionSource,
}

/// The sections of a [`SectionTableSpec`].
#[derive(Debug, Clone, PartialEq)]
pub enum SectionSource {
    /// Inline rows, interpolated by `interp`.
    Rows {
        /// `interp`: `linear` (default) or `step`.
        interp: InterpSpec,
        /// `rows`.
        rows: Vec<Vec<f64>>,
    },
    /// `builtin`: an embedded table (piecewise constant).
    Builtin {
        /// Which table.
        table: crate::structure::BladeTable,
        /// Axial stiffness (N).
        ea_n: f64,
        /// Shear stiffness (N).
        ga_n: f64,
    },
}

/// `interp` of a section table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InterpSpec {
    /// Linear between stations.
    #[default]
    Linear,
    /// Piecewise constant.
    Step,
}

/// `[[section_table]]` as written; [`SectionTableSpec`] checks which fields go together.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSectionTable {
    name: String,
    interp: Option<InterpSpec>,
    rows: Option<Vec<Vec<f64>>>,
    builtin: Option<crate::structure::BladeTable>,
    ea_n: Option<f64>,
    ga_n: Option<f64>,
}

impl TryFrom<RawSectionTable> for SectionTableSpec {
    type Error = String;

    fn try_from(r: RawSectionTable) -> Result<Self, String> {
        let source = match r.builtin {
            None => {
                if let Some(f) = [("ea_n", r.ea_n.is_some()), ("ga_n", r.ga_n.is_some())]
                    .into_iter()
                    .find_map(|(f, set)| set.then_some(f))
                {
                    return Err(format!(
                        "{f} applies only with builtin (rows give the stiffness per station)"
                    ));
                }
                SectionSource::Rows {
                    interp: r.interp.unwrap_or_default(),
                    rows: r.rows.unwrap_or_default(),
                }
            }
            Some(table) => {
                if r.rows.is_some() {
                    return Err("builtin and rows are exclusive".into());
                }
                if r.interp == Some(InterpSpec::Linear) {
                    return Err(
                        "builtin tables are piecewise constant: interp = \"linear\" does not apply"
                            .into(),
                    );
                }
                let need =
                    |v: Option<f64>, f: &str| v.ok_or_else(|| format!("builtin needs field '{f}'"));
                SectionSource::Builtin {
                    table,
                    ea_n: need(r.ea_n, "ea_n")?,
                    ga_n: need(r.ga_n, "ga_n")?,
                }
            }
        };
        Ok(Self {
            name: r.name,
            source,
        })
    }
}

/// `[[beam]]`: straight from `start` to `end`, or a circular arc when `arc_radius_m` is set.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeamSpec {
    /// Name (its nodes are `NAME.root`, `NAME.tip`, `NAME.K`).
    pub name: String,
    /// Start point (m); default the root node's position.
    pub start: Option<[f64; 3]>,
    /// End point (m) of a straight beam; for an arc, the initial tangent direction.
    pub end: Option<[f64; 3]>,
    /// Section axis 2 hint (default y).
    pub y_axis: Option<[f64; 3]>,
    /// Arc radius (m): the beam curves towards `y_axis`.
    pub arc_radius_m: Option<f64>,
    /// Arc angle (deg).
    pub arc_angle_deg: Option<f64>,
    /// Built-in twist: (s m, angle deg) points, linear.
    #[serde(default)]
    pub twist_deg: Vec<[f64; 2]>,
    /// Elements.
    pub elements: usize,
    /// Element order (default 4).
    #[serde(default = "d_order")]
    pub order: usize,
    /// Section table name.
    pub sections: String,
    /// Table coordinate at the root (m).
    #[serde(default)]
    pub span_offset_m: f64,
    /// Use this node as the root.
    pub root_node: Option<String>,
    /// Stiffness-proportional damping coefficients (s) per strain component.
    #[serde(default)]
    pub damping_s: [f64; 6],
}

/// `[[body]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Node.
    pub node: String,
    /// Mass (kg).
    pub mass_kg: f64,
    /// C.g. offset, body frame (m).
    #[serde(default)]
    pub cg_m: [f64; 3],
    /// Inertia about the c.g., body frame (kg m^2), rows.
    pub inertia_kg_m2: [[f64; 3]; 3],
}

/// A time function: `{ kind = "constant", value }`, `{ kind = "linear", offset, rate }`,
/// `{ kind = "ramp", t0, t1, value }`, `{ kind = "sine", offset, amplitude, freq_hz, phase }`,
/// `{ kind = "table", points = [[t, v], ...] }`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TimeFnSpec {
    /// `value`.
    Constant {
        /// Value.
        value: f64,
    },
    /// `offset + rate t`.
    Linear {
        /// Offset (default 0).
        #[serde(default)]
        offset: f64,
        /// Rate per s.
        rate: f64,
    },
    /// 0 before `t0`, `value` after `t1`, linear between.
    Ramp {
        /// Ramp start (s).
        t0: f64,
        /// Ramp end (s).
        t1: f64,
        /// Final value.
        value: f64,
    },
    /// `offset + amplitude sin(2 pi freq_hz t + phase)`.
    Sine {
        /// Offset (default 0).
        #[serde(default)]
        offset: f64,
        /// Amplitude.
        amplitude: f64,
        /// Frequency (Hz).
        freq_hz: f64,
        /// Phase (rad, default 0).
        #[serde(default)]
        phase: f64,
    },
    /// Linear between `(t, v)` points.
    Table {
        /// Points.
        #[serde(default)]
        points: Vec<[f64; 2]>,
    },
}

/// `[[joint]]`: the fields every joint has, and its `type` with that type's own fields.
///
/// No `deny_unknown_fields` here: every field this struct does not name goes to the flattened
/// [`JointType`], which rejects those its variant does not have.
#[derive(Debug, Clone, Deserialize)]
pub struct JointSpec {
    /// Name.
    pub name: String,
    /// First node (default `ground`).
    pub node_a: Option<String>,
    /// Second node.
    pub node_b: String,
    /// Joint point (m); default node_b's position.
    pub point: Option<[f64; 3]>,
    /// Joint axis 3 (revolute/prismatic axis; default z).
    pub axis3: Option<[f64; 3]>,
    /// Joint axis 1 hint (universal: A's hinge axis; default any perpendicular).
    pub axis1: Option<[f64; 3]>,
    /// `type` and its fields.
    #[serde(flatten)]
    pub kind: JointType,
}

/// `type` of a joint, with the fields only that type has.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum JointType {
    /// All six relative motions fixed.
    Clamp {},
    /// Rotation about axis 3, optionally sprung, damped or prescribed.
    Revolute {
        /// Torsional stiffness (N m/rad).
        #[serde(default)]
        stiffness_n_m_per_rad: f64,
        /// Torsional damping (N m s/rad).
        #[serde(default)]
        damping_n_m_s_per_rad: f64,
        /// Prescribed angle (rad).
        #[serde(default, deserialize_with = "field::angle_rad")]
        angle_rad: Option<TimeFnSpec>,
    },
    /// Translation along axis 3, optionally prescribed.
    Prismatic {
        /// Prescribed displacement (m).
        #[serde(default, deserialize_with = "field::displacement_m")]
        displacement_m: Option<TimeFnSpec>,
    },
    /// Relative rotation free, translation fixed.
    Spherical {},
    /// Two hinges (A's about axis 1, B's about axis 2).
    Universal {},
    /// Homokinetic joint: points coincide, bend free, no twist about axis 3.
    ConstantVelocity {},
}

/// A damper law: `{ law = "linear", c }`, `{ law = "power", c, n, v_eps }`,
/// `{ law = "table", points = [[v, f], ...] }`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum DamperSpec {
    /// `c v`.
    Linear {
        /// Coefficient (N s/m).
        c: f64,
    },
    /// `c sign(v) |v|^n`, smoothed below `v_eps`.
    Power {
        /// Coefficient.
        c: f64,
        /// Exponent.
        n: f64,
        /// Smoothing speed (m/s, default 1e-3).
        #[serde(default = "d_v_eps")]
        v_eps: f64,
    },
    /// Linear between `(v, f)` points.
    Table {
        /// Points (m/s, N).
        #[serde(default)]
        points: Vec<[f64; 2]>,
    },
}

fn d_v_eps() -> f64 {
    1e-3
}

/// `[[force]]`: its name, and its `type` with that type's fields.
///
/// As for [`JointSpec`], the flattened [`ForceType`] rejects unknown fields.
#[derive(Debug, Clone, Deserialize)]
pub struct ForceSpec {
    /// Name.
    pub name: String,
    /// `type` and its fields.
    #[serde(flatten)]
    pub kind: ForceType,
}

/// `type` of a force element, with its fields.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ForceType {
    /// A force and moment on a node.
    Point {
        /// Node.
        node: String,
        /// Force (N, default 0).
        #[serde(default)]
        force_n: [f64; 3],
        /// Moment (N m, default 0).
        #[serde(default)]
        moment_n_m: [f64; 3],
        /// Follower components (body frame).
        #[serde(default)]
        follower: bool,
        /// Time scaling (default constant 1).
        #[serde(default, deserialize_with = "field::scale")]
        scale: Option<TimeFnSpec>,
    },
    /// An axial spring-damper between two points.
    SpringDamper {
        /// End A (default ground).
        node_a: Option<String>,
        /// Offset on A (body frame; ground: global point), m.
        #[serde(default)]
        offset_a_m: [f64; 3],
        /// End B.
        node_b: String,
        /// Offset on B (body frame), m.
        #[serde(default)]
        offset_b_m: [f64; 3],
        /// Stiffness (N/m, default 0).
        #[serde(default)]
        k_n_per_m: f64,
        /// Free length (m; default the initial length).
        length0_m: Option<f64>,
        /// Preload (N, default 0).
        #[serde(default)]
        preload_n: f64,
        /// Damper (default none).
        #[serde(default, deserialize_with = "field::damper")]
        damper: Option<DamperSpec>,
    },
    /// A distributed load on a beam.
    LineLoad {
        /// Beam.
        beam: String,
        /// `[fx, fy, fz, mx, my, mz]` (N/m, N m/m, global).
        load: [f64; 6],
        /// Time scaling (default constant 1).
        #[serde(default, deserialize_with = "field::scale")]
        scale: Option<TimeFnSpec>,
    },
}

/// Nested tables whose errors name their field: serde's messages inside a tagged enum say what
/// was wrong (`missing field `rate``) but not where.
mod field {
    use super::{DamperSpec, TimeFnSpec};
    use serde::{de::Error, Deserialize, Deserializer};

    fn named<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
        d: D,
        field: &str,
    ) -> Result<Option<T>, D::Error> {
        Option::<T>::deserialize(d)
            .map_err(|e| D::Error::custom(format!("{field}: {}", e.to_string().trim_end())))
    }

    pub(super) fn angle_rad<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Option<TimeFnSpec>, D::Error> {
        named(d, "angle_rad")
    }

    pub(super) fn displacement_m<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Option<TimeFnSpec>, D::Error> {
        named(d, "displacement_m")
    }

    pub(super) fn scale<'de, D: Deserializer<'de>>(d: D) -> Result<Option<TimeFnSpec>, D::Error> {
        named(d, "scale")
    }

    pub(super) fn damper<'de, D: Deserializer<'de>>(d: D) -> Result<Option<DamperSpec>, D::Error> {
        named(d, "damper")
    }
}

/// The `[[joint]]`, `[[force]]` and `[[section_table]]` lists: each item is read on its own so
/// that an error names it (`joint 'hinge': unknown variant ...`); toml adds the item's line.
mod item {
    use serde::de::{DeserializeOwned, Error};
    use serde::{Deserialize, Deserializer};

    /// A list item: what the file calls it and its type tag.
    pub(super) trait Item: DeserializeOwned {
        /// `joint`, `force`, ...
        const WHAT: &'static str;
        /// The key of its type tag, if it has one.
        const TAG: Option<&'static str>;
        /// The fields every item has, whatever its type (named in unknown-field errors, where
        /// serde lists only the type's own).
        const COMMON: &'static [&'static str] = &[];
    }

    impl Item for super::JointSpec {
        const WHAT: &'static str = "joint";
        const TAG: Option<&'static str> = Some("type");
        const COMMON: &'static [&'static str] = &[
            "name", "type", "node_a", "node_b", "point", "axis3", "axis1",
        ];
    }

    impl Item for super::ForceSpec {
        const WHAT: &'static str = "force";
        const TAG: Option<&'static str> = Some("type");
        const COMMON: &'static [&'static str] = &["name", "type"];
    }

    impl Item for super::SectionTableSpec {
        const WHAT: &'static str = "section_table";
        const TAG: Option<&'static str> = None;
    }

    struct Named<T>(T);

    impl<'de, T: Item> Deserialize<'de> for Named<T> {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            let table = toml::Table::deserialize(d)?;
            let s = |k: &str| table.get(k).and_then(|v| v.as_str()).map(str::to_owned);
            let mut what = match s("name") {
                Some(n) => format!("{} '{n}'", T::WHAT),
                None => T::WHAT.to_owned(),
            };
            let tag = T::TAG.and_then(|k| s(k).map(|v| (k, v)));
            if let Some((k, v)) = &tag {
                what = format!("{what} ({k} = \"{v}\")");
            }
            toml::Value::Table(table)
                .try_into()
                .map(Named)
                .map_err(|e| {
                    // toml's own rendering ("message\nin `key`\n") on one line
                    let mut m = e.to_string().trim().lines().collect::<Vec<_>>().join(", ");
                    if let Some((_, v)) = &tag {
                        m = m.replace(
                            ", there are no fields",
                            &format!(": {} type '{v}' has no fields of its own", T::WHAT),
                        );
                    }
                    if m.starts_with("unknown field") && !T::COMMON.is_empty() {
                        m = format!(
                            "{m} (besides those of every {}: {})",
                            T::WHAT,
                            T::COMMON.join(", ")
                        );
                    }
                    D::Error::custom(format!("{what}: {m}"))
                })
        }
    }

    /// Deserialize a list of [`Item`]s, each error naming its item.
    pub(super) fn list<'de, D: Deserializer<'de>, T: Item>(d: D) -> Result<Vec<T>, D::Error> {
        Ok(Vec::<Named<T>>::deserialize(d)?
            .into_iter()
            .map(|n| n.0)
            .collect())
    }
}

/// `[output]`.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Nodes whose motion is written.
    #[serde(default)]
    pub nodes: Vec<String>,
    /// Joints whose reactions are written.
    #[serde(default)]
    pub joints: Vec<String>,
    /// Spring-dampers whose force is written.
    #[serde(default)]
    pub springs: Vec<String>,
    /// Write every k-th step (default 1).
    pub every: Option<usize>,
}

/// Names of the built system's items.
#[derive(Debug, Clone, Default)]
pub struct Names {
    /// Node name -> id.
    pub nodes: BTreeMap<String, NodeId>,
    /// Joint name -> id.
    pub joints: BTreeMap<String, JointId>,
    /// Force name -> id.
    pub forces: BTreeMap<String, ForceId>,
    /// Beam name -> id.
    pub beams: BTreeMap<String, BeamId>,
}

#[cfg(test)]
mod tests;
