//! [`ModelFile::build`]: from the file's specs to the solver's nodes, beams, bodies, joints and
//! forces, checking each reference and value and naming the item and field when one is wrong.

use super::super::beam::{BeamBuilder, Interp, Section, SectionTable};
use super::super::forces::{DamperLaw, Force, TimeFn};
use super::super::joints::{Joint, JointKind};
use super::super::rotation;
use super::super::{NodeId, RigidBody, System, V6};
use super::{
    DamperSpec, ForceType, InterpSpec, JointType, ModelFile, Names, SectionSource, TimeFnSpec,
};
use nalgebra::{Matrix3, Vector3};
use std::collections::BTreeMap;

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn err(m: String) -> crate::error::InputError {
    crate::error::InputError(m)
}

/// `v` when finite and >= 0 (a stiffness), else an error naming `what` and `field`.
fn non_negative(v: f64, what: &str, field: &str) -> Result<f64, crate::error::InputError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(err(format!(
            "{what}: {field} = {v} must be finite and >= 0"
        )))
    }
}

fn finite(what: &str, v: &[f64]) -> Result<(), crate::error::InputError> {
    if v.iter().any(|x| !x.is_finite()) {
        return Err(err(format!("{what}: values must be finite")));
    }
    Ok(())
}

impl TimeFnSpec {
    fn build(&self) -> TimeFn {
        match self {
            Self::Constant { value } => TimeFn::Constant(*value),
            &Self::Linear { offset, rate } => TimeFn::Linear { offset, rate },
            &Self::Ramp { t0, t1, value } => TimeFn::Ramp { t0, t1, value },
            &Self::Sine {
                offset,
                amplitude,
                freq_hz,
                phase,
            } => TimeFn::Sine {
                offset,
                amplitude,
                freq_hz,
                phase_rad: phase,
            },
            Self::Table { points } => TimeFn::Table(pairs(points)),
        }
    }
}

fn pairs(points: &[[f64; 2]]) -> Vec<(f64, f64)> {
    points.iter().map(|p| (p[0], p[1])).collect()
}

impl DamperSpec {
    fn build(&self) -> DamperLaw {
        match self {
            &Self::Linear { c } => DamperLaw::Linear { c },
            &Self::Power { c, n, v_eps } => DamperLaw::Power { c, n, v_eps },
            Self::Table { points } => DamperLaw::Table(pairs(points)),
        }
    }
}

impl JointType {
    fn build(&self) -> JointKind {
        match self {
            Self::Clamp {} => JointKind::Clamp,
            Self::Spherical {} => JointKind::Spherical,
            Self::Universal {} => JointKind::Universal,
            Self::ConstantVelocity {} => JointKind::ConstantVelocity,
            Self::Revolute {
                stiffness_n_m_per_rad,
                damping_n_m_s_per_rad,
                angle_rad,
            } => JointKind::Revolute {
                stiffness: *stiffness_n_m_per_rad,
                damping: *damping_n_m_s_per_rad,
                angle: angle_rad.as_ref().map(TimeFnSpec::build),
            },
            Self::Prismatic { displacement_m } => JointKind::Prismatic {
                displacement: displacement_m.as_ref().map(TimeFnSpec::build),
            },
        }
    }
}

/// A node reference: the id of `n`, or an error naming `what` and the defined nodes.
fn node_id(names: &Names, n: &str, what: &str) -> Result<NodeId, crate::error::InputError> {
    names.nodes.get(n).copied().ok_or_else(|| {
        err(format!(
            "{what}: node '{n}' is not defined (nodes: {})",
            names.nodes.keys().cloned().collect::<Vec<_>>().join(", ")
        ))
    })
}

/// An optional node reference, `None` (or `ground`) being the ground.
fn node_or_ground(
    names: &Names,
    n: Option<&str>,
    what: &str,
) -> Result<Option<NodeId>, crate::error::InputError> {
    match n {
        None | Some("ground") => Ok(None),
        Some(n) => node_id(names, n, what).map(Some),
    }
}

fn scale_of(s: &Option<TimeFnSpec>) -> TimeFn {
    s.as_ref()
        .map(TimeFnSpec::build)
        .unwrap_or(TimeFn::Constant(1.0))
}

impl ForceType {
    fn build(&self, names: &Names, what: &str) -> Result<Force, crate::error::InputError> {
        Ok(match self {
            Self::Point {
                node,
                force_n,
                moment_n_m,
                follower,
                scale,
            } => Force::PointLoad {
                node: node_id(names, node, what)?,
                force: v3(*force_n),
                moment: v3(*moment_n_m),
                follower: *follower,
                scale: scale_of(scale),
            },
            Self::SpringDamper {
                node_a,
                offset_a_m,
                node_b,
                offset_b_m,
                k_n_per_m,
                length0_m,
                preload_n,
                damper,
            } => Force::SpringDamper {
                node_a: node_or_ground(names, node_a.as_deref(), what)?,
                offset_a: v3(*offset_a_m),
                node_b: node_id(names, node_b, what)?,
                offset_b: v3(*offset_b_m),
                k: non_negative(*k_n_per_m, what, "k_n_per_m")?,
                length0: *length0_m,
                preload: *preload_n,
                damper: damper.as_ref().map_or(DamperLaw::None, DamperSpec::build),
            },
            Self::LineLoad { beam, load, scale } => Force::LineLoad {
                beam: *names
                    .beams
                    .get(beam)
                    .ok_or_else(|| err(format!("{what}: beam '{beam}' is not defined")))?,
                load: V6::from_row_slice(load),
                scale: scale_of(scale),
            },
        })
    }
}

impl SectionSource {
    fn build(&self, what: &str) -> Result<SectionTable, crate::error::InputError> {
        match self {
            &Self::Builtin { table, ea_n, ga_n } => {
                SectionTable::embedded(table, ea_n, ga_n).map_err(|e| err(format!("{what}: {e}")))
            }
            Self::Rows { interp, rows } => {
                let mut st = Vec::new();
                let mut secs = Vec::new();
                for (k, r) in rows.iter().enumerate() {
                    if r.len() != 10 && r.len() != 12 {
                        return Err(err(format!(
                            "{what}: row {} has {} values (need 10, or 12 with cg2_m, cg3_m)",
                            k + 1,
                            r.len()
                        )));
                    }
                    finite(&format!("{what}: row {}", k + 1), r)?;
                    let mut sec =
                        Section::uncoupled(r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8], r[9]);
                    if r.len() == 12 {
                        sec.mass = Section::mass_matrix(
                            r[7],
                            &Vector3::new(0.0, r[10], r[11]),
                            &Matrix3::from_diagonal(&Vector3::new(r[8] + r[9], r[8], r[9])),
                        );
                    }
                    st.push(r[0]);
                    secs.push(sec);
                }
                let interp = match interp {
                    InterpSpec::Linear => Interp::Linear,
                    InterpSpec::Step => Interp::Step,
                };
                SectionTable::new(st, secs, interp).map_err(|e| err(format!("{what}: {e}")))
            }
        }
    }
}

impl ModelFile {
    /// Parse TOML text; `label` names the source in errors.
    pub fn parse(text: &str, label: &str) -> Result<Self, crate::error::InputError> {
        toml::from_str(text).map_err(|e| err(format!("{label}: {e}")))
    }

    /// Build the system (relative super-element folders from the current directory).
    pub fn build(&self) -> Result<(System, Names), crate::error::InputError> {
        self.build_in(std::path::Path::new("."))
    }

    /// Build the system; relative super-element folders are taken from `base` (the model
    /// file's folder).
    pub fn build_in(
        &self,
        base: &std::path::Path,
    ) -> Result<(System, Names), crate::error::InputError> {
        let mut sys = System::new();
        let mut names = Names::default();
        let s = &self.solver;
        finite("solver.gravity", &s.gravity)?;
        sys.gravity = v3(s.gravity);
        for n in &self.node {
            let what = format!("node '{}'", n.name);
            finite(&what, &n.position)?;
            let a1 = v3(n.axis1.unwrap_or([1.0, 0.0, 0.0]));
            let a2 = v3(n.axis2.unwrap_or([0.0, 1.0, 0.0]));
            let r = rotation::frame_from_tangent(&a1, &a2)
                .ok_or_else(|| err(format!("{what}: axis1 and axis2 are parallel or zero")))?;
            if names.nodes.contains_key(&n.name) {
                return Err(err(format!("{what}: duplicate name")));
            }
            let id = sys.add_node(v3(n.position), r);
            names.nodes.insert(n.name.clone(), id);
        }
        let mut tables: BTreeMap<String, SectionTable> = BTreeMap::new();
        for t in &self.section_table {
            let what = format!("section_table '{}'", t.name);
            let table = t.source.build(&what)?;
            tables.insert(t.name.clone(), table);
        }
        for b in &self.beam {
            let what = format!("beam '{}'", b.name);
            let table = tables.get(&b.sections).cloned().ok_or_else(|| {
                err(format!(
                    "{what}: sections '{}' is not a section_table",
                    b.sections
                ))
            })?;
            let root = b
                .root_node
                .as_ref()
                .map(|n| node_id(&names, n, &what))
                .transpose()?;
            let start = match (b.start, root) {
                (Some(p), _) => v3(p),
                (None, Some(r)) => sys.node(r).x0,
                (None, None) => return Err(err(format!("{what}: needs 'start' or 'root_node'"))),
            };
            let end = v3(b.end.ok_or_else(|| err(format!("{what}: needs 'end'")))?);
            let y = v3(b.y_axis.unwrap_or([0.0, 1.0, 0.0]));
            let tw: Vec<(f64, f64)> = b
                .twist_deg
                .iter()
                .map(|p| (p[0], p[1].to_radians()))
                .collect();
            let twist = move |s: f64| {
                if tw.is_empty() {
                    0.0
                } else {
                    TimeFn::Table(tw.clone()).value(s)
                }
            };
            let mut builder = match b.arc_radius_m {
                None => BeamBuilder::straight(start, end, y, b.elements, b.order, table, twist)
                    .map_err(|e| err(format!("{what}: {e}")))?,
                Some(rad) => {
                    let ang = b
                        .arc_angle_deg
                        .ok_or_else(|| err(format!("{what}: an arc needs arc_angle_deg")))?
                        .to_radians();
                    if !(rad > 0.0 && ang > 0.0) {
                        return Err(err(format!(
                            "{what}: arc radius {rad} m and angle must be > 0"
                        )));
                    }
                    let r0 = rotation::frame_from_tangent(&(end - start), &y)
                        .ok_or_else(|| err(format!("{what}: end - start parallel to y_axis")))?;
                    let (t0, n0) = (r0.column(0).into_owned(), r0.column(1).into_owned());
                    BeamBuilder::from_curve(rad * ang, b.elements, b.order, table, move |s| {
                        let a = s / rad;
                        let t = t0 * a.cos() + n0 * a.sin();
                        let n = -t0 * a.sin() + n0 * a.cos();
                        let x = start + t0 * (rad * a.sin()) + n0 * (rad * (1.0 - a.cos()));
                        (
                            x,
                            rotation::exp(&(t * twist(s)))
                                * Matrix3::from_columns(&[t, n, t.cross(&n)]),
                        )
                    })
                }
            };
            builder = builder.span_offset(b.span_offset_m).damping(b.damping_s);
            if let Some(r) = root {
                builder = builder.root_node(r);
            }
            let bi = sys
                .add_beam(builder)
                .map_err(|e| err(format!("{what}: {e}")))?;
            let bn = sys.beam(bi).nodes.clone();
            for (k, &id) in bn.iter().enumerate() {
                names.nodes.insert(format!("{}.{k}", b.name), id);
            }
            names.nodes.insert(format!("{}.root", b.name), bn[0]);
            names
                .nodes
                .insert(format!("{}.tip", b.name), *bn.last().expect("nodes"));
            names.beams.insert(b.name.clone(), bi);
        }
        for b in &self.body {
            let what = format!("body on node '{}'", b.node);
            let node = node_id(&names, &b.node, &what)?;
            let j = Matrix3::from_fn(|i, k| b.inertia_kg_m2[i][k]);
            sys.add_body(RigidBody {
                node,
                mass: b.mass_kg,
                cg: v3(b.cg_m),
                inertia_cg: j,
            })
            .map_err(|e| err(format!("{what}: {e}")))?;
        }
        for j in &self.joint {
            let what = format!("joint '{}'", j.name);
            let nb = node_id(&names, &j.node_b, &what)?;
            let na = node_or_ground(&names, j.node_a.as_deref(), &what)?;
            let p = j.point.map(v3).unwrap_or(sys.node(nb).x0);
            let a3 = v3(j.axis3.unwrap_or([0.0, 0.0, 1.0]));
            let hint = j.axis1.map(v3).unwrap_or_else(|| {
                if a3.x.abs() < 0.9 {
                    Vector3::x()
                } else {
                    Vector3::y()
                }
            });
            let f = rotation::frame_from_tangent(&a3, &hint)
                .ok_or_else(|| err(format!("{what}: axis1 parallel to axis3")))?;
            // frame_from_tangent gives (a3, a1, a2): reorder to (a1, a2, a3)
            let axes = Matrix3::from_columns(&[
                f.column(1).into_owned(),
                f.column(2).into_owned(),
                f.column(0).into_owned(),
            ]);
            let kind = j.kind.build();
            let jt =
                Joint::new(&sys, kind, na, nb, p, axes).map_err(|e| err(format!("{what}: {e}")))?;
            let ji = sys.add_joint(jt).map_err(|e| err(format!("{what}: {e}")))?;
            names.joints.insert(j.name.clone(), ji);
        }
        for f in &self.force {
            let what = format!("force '{}'", f.name);
            let force = f.kind.build(&names, &what)?;
            let fi = sys
                .add_force(force)
                .map_err(|e| err(format!("{what}: {e}")))?;
            names.forces.insert(f.name.clone(), fi);
        }
        for n in &self.output.nodes {
            node_id(&names, n, "output.nodes")?;
        }
        for j in &self.output.joints {
            if !names.joints.contains_key(j) {
                return Err(err(format!("output.joints: joint '{j}' is not defined")));
            }
        }
        for s in &self.output.springs {
            if !names.forces.contains_key(s) {
                return Err(err(format!("output.springs: force '{s}' is not defined")));
            }
        }
        for se in &self.superelement {
            let what = format!("superelement '{}'", se.name);
            let mut ties = Vec::new();
            for n in &se.nodes {
                let id = node_id(&names, n, &what)?;
                let x = sys.node(id).x0;
                ties.push((id, [x[0], x[1], x[2]]));
            }
            let dir = base.join(&se.dir);
            let (m, k) = crate::io::mtx::read_reduced_folder(&dir)
                .map_err(|e| err(format!("{what}: dir: {}", e.0)))?;
            let e = super::super::superelement::SuperElement::from_matrices(
                m,
                k,
                &ties,
                &se.damping_ratio,
            )
            .map_err(|e| err(format!("{what} ({}): {e}", dir.display())))?;
            sys.add_superelement(e)
                .map_err(|e| err(format!("{what} ({}): {e}", dir.display())))?;
        }
        Ok((sys, names))
    }
}
