//! The rotor built from its parts as a flexible multibody system ([`crate::structure::System`]).
//!
//! # Model
//! From one rotor description ([`RotorModel`] with its structural tables,
//! [`crate::model::parts`]) in frame H (x aft, y starboard, z up the shaft; blade k at azimuth
//! `psi + 2 pi (k-1)/N`):
//!
//! - **Shaft**: the hub node, driven about z by a revolute joint to the ground (or to the
//!   fuselage's shaft base, below) with the prescribed angle `Omega t`; its reaction is the hub
//!   load ([`RotorStructure::hub_loads`]).
//! - **Per blade**: hub -> flap revolute (axis tangential) -> lag revolute (axis along the
//!   shaft) -> feathering revolute (axis along the blade, optional torsional spring) -> the
//!   elastic blade, a geometrically exact beam from the lag hinge to the tip with the sectional
//!   table (built-in twist from the rotor's `[[section]]` table). The hinge links between the
//!   joints are massless nodes. The lag damper is an axial spring-damper from a hub point to a
//!   point on the blade root with the force-velocity table; the pitch link is an axial spring
//!   (stiffness K_pl, a two-force member: spherical ends) from the pitch horn tip on the blade
//!   root to the rotating swashplate.
//! - **Swashplate**: the rotating plate (rigid body) is driven by the shaft through the
//!   scissors, whose two symmetric links together apply a pure torque about the shaft: they are
//!   modelled by that net effect, a massless slider turning with the hub and sliding along the
//!   shaft (prismatic joint) and a constant-velocity joint to the plate (free tilts, no relative
//!   twist, so the tilted plate turns at exactly the hub's rate).
//!   The non-rotating plate (rigid body) sits on it through a revolute bearing; a stationary
//!   scissors (ground arm and link on revolute joints, a spherical joint at the plate) holds its
//!   azimuth. The plates translate (collective) and tilt (cyclic) as the servos move them.
//!   The plates' in-plane loads reach the shaft through the slider (on the aircraft they reach
//!   the stationary standpipe; they are small: the pitch links are nearly vertical).
//! - **Servos**: three legs under the non-rotating plate (F, L, A at 90 deg steps), each a
//!   universal joint to the ground, a prismatic joint with prescribed stroke and a spherical
//!   joint at the plate. The strokes are the only control inputs
//!   ([`RotorStructure::set_servo_strokes`]).
//! - **Fuselage** (optional, [`super::fuselage`]): a super-element whose shaft-base node carries
//!   the drive joint, the servos' bases and the stationary scissors' arm instead of the ground.
//!
//! The reference configuration has zero strokes, zero pitch, flap and lag; the pitch-link and
//! damper springs are unstretched there. The kinematics of servo strokes to blade pitch are in
//! [`super::swashplate`].
//!
//! For modal analysis in the rotating frame (which spins every node), [`IsolatedBlade`] is one
//! blade with its pitch link ending on the hub (the rotating swashplate held rigid in the
//! rotating frame): see `docs/rotor.md` for when that is valid.

use super::error::RotorError;
use super::swashplate::SwashplateKinematics;
use crate::error::InputError;
use crate::model::parts::{LagDamper, Parts};
use crate::model::rotor::RotorModel;
use crate::structure::statics::{solve_static, StaticOptions};
use crate::structure::{
    BeamBuilder, BeamId, DamperLaw, Force, ForceId, Joint, JointId, JointKind, NodeId, RigidBody,
    SectionTable, System, TimeFn,
};
use nalgebra::{Matrix3, Rotation3, Vector3};

/// Handles of one blade's elements in [`System`].
#[derive(Debug, Clone, PartialEq)]
pub struct BladeHandles {
    /// Azimuth offset of the blade from blade 1, `2 pi (k-1)/N` (rad).
    pub azimuth_offset_rad: f64,
    /// Beam index (the elastic blade, root at the lag hinge).
    pub beam: BeamId,
    /// Flap hinge joint (revolute; its angle is the flap angle, positive up).
    pub flap_joint: JointId,
    /// Lag hinge joint (revolute; its angle is the lag angle, positive lagging back).
    pub lag_joint: JointId,
    /// Feathering hinge joint (revolute; its angle is the pitch, positive nose up).
    pub feathering_joint: JointId,
    /// Lag damper force element (spring-damper), if the model has one.
    pub damper_force: Option<ForceId>,
    /// Pitch link force element (spring-damper).
    pub pitch_link_force: ForceId,
    /// Aerodynamic span along the beam (arc length from the beam root, m): root cut-out to tip.
    pub aero_span_m: (f64, f64),
    /// Radius of the beam root (m), so that `r = root_radius_m + s` on the undeformed blade.
    pub root_radius_m: f64,
}

/// The whole rotor structure with the handles a coupling needs.
#[derive(Debug, Clone)]
pub struct RotorStructure {
    /// The multibody system.
    pub system: System,
    /// Per blade, blade 1 first.
    pub blades: Vec<BladeHandles>,
    /// Hub node (at the hub centre).
    pub hub_node: NodeId,
    /// Shaft drive joint (revolute to the ground, prescribed angle Omega t).
    pub drive_joint: JointId,
    /// Servo actuator joints (prismatic, prescribed stroke), order F, L, A.
    pub servo_joints: [JointId; 3],
    /// Rotating swashplate node.
    pub rotating_swashplate_node: NodeId,
    /// Non-rotating swashplate node.
    pub nonrotating_swashplate_node: NodeId,
    /// Rotor speed (rad/s).
    pub omega_rad_s: f64,
    /// Servo -> pitch kinematics of this geometry.
    pub kinematics: SwashplateKinematics,
    /// Nodes that do not turn with the shaft (non-rotating plate, stationary scissors, servo
    /// legs, the fuselage's tie nodes).
    pub nonrotating_nodes: Vec<NodeId>,
    /// The fuselage super-element under the shaft, if the model has one.
    pub fuselage: Option<super::fuselage::FuselageHandles>,
    /// The swashplate's rotating and non-rotating plate nodes.
    pub plate_nodes: [NodeId; 2],
}

/// One blade in the rotating frame, its pitch link ending on the hub (modal analysis, fan plot).
#[derive(Debug, Clone)]
pub struct IsolatedBlade {
    /// The multibody system.
    pub system: System,
    /// The blade.
    pub blade: BladeHandles,
    /// Hub node.
    pub hub_node: NodeId,
    /// Rotor speed (rad/s).
    pub omega_rad_s: f64,
}

/// Geometry shared by the full rotor and the isolated blade.
struct Geometry {
    flap_r: f64,
    lag_r: f64,
    horn_r: f64,
    horn_m: f64,
    link_length: f64,
}

fn parts_of(m: &RotorModel) -> Result<Parts<'_>, RotorError> {
    m.validate().map_err(RotorError::Input)?;
    check_airfoils(m)?;
    m.parts().ok_or_else(|| {
        RotorError::Input(InputError(
            "rotor model: blade_structure: the table is missing: a rotor without it has no structural description".into(),
        ))
    })
}

/// Every `[[section]]` airfoil must be a built-in table or an existing C81 file.
fn check_airfoils(m: &RotorModel) -> Result<(), RotorError> {
    for (k, s) in m.section.iter().enumerate() {
        let known = crate::aero::c81::BUILTIN
            .iter()
            .any(|(n, _)| n.eq_ignore_ascii_case(&s.airfoil));
        if !known && !std::path::Path::new(&s.airfoil).exists() {
            let names: Vec<&str> = crate::aero::c81::BUILTIN.iter().map(|x| x.0).collect();
            return Err(RotorError::Input(InputError(format!(
                "rotor model: section[{k}].airfoil: '{}' is not a built-in table ({}) nor a C81 file",
                s.airfoil,
                names.join(", ")
            ))));
        }
    }
    Ok(())
}

fn geometry(m: &RotorModel, p: &Parts) -> Geometry {
    let (flap_r, lag_r) = p.hinge_offsets(m.hinge_offset_m);
    Geometry {
        flap_r,
        lag_r,
        horn_r: p.horn_radius(m.hinge_offset_m),
        horn_m: p.pitch_link.horn_m,
        link_length: p.pitch_link.length_m,
    }
}

/// Blade frame at azimuth `psi`: columns radial, tangential (leading edge), up.
fn arm_frame(psi: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::z_axis(), psi).matrix()
}

/// Body-frame offset of the global point `p` on `node` (reference configuration).
fn body_offset(sys: &System, node: NodeId, p: Vector3<f64>) -> Vector3<f64> {
    let n = sys.node(node);
    n.r().transpose() * (p - n.x)
}

/// Joint axes with `axis3` as the third column (right-handed), `axis1` orthogonalized.
fn axes(axis1: Vector3<f64>, axis3: Vector3<f64>) -> Matrix3<f64> {
    let a3 = axis3.normalize();
    let a1 = (axis1 - a3 * a3.dot(&axis1)).normalize();
    Matrix3::from_columns(&[a1, a3.cross(&a1), a3])
}

fn revolute(stiffness: f64) -> JointKind {
    hinge(stiffness, 0.0)
}

fn hinge(stiffness: f64, damping: f64) -> JointKind {
    JointKind::Revolute {
        stiffness,
        damping,
        angle: None,
    }
}

fn damper_law(d: &LagDamper) -> Result<DamperLaw, RotorError> {
    let cols = ["v_m_s", "f_n"];
    let t = if d.table == "uh60a" {
        crate::io::read_csv_numeric_from(
            include_str!("../../data/uh60a_lag_damper.csv").as_bytes(),
            "data/uh60a_lag_damper.csv",
            &cols,
        )
    } else {
        crate::io::read_csv_numeric(std::path::Path::new(&d.table), &cols)
    }
    .map_err(|e| {
        RotorError::Input(InputError(format!(
            "rotor model: lag_damper.table: {}",
            e.0
        )))
    })?;
    let pts: Vec<(f64, f64)> = t.columns[0]
        .iter()
        .copied()
        .zip(t.columns[1].iter().copied())
        .collect();
    if pts.len() < 2 || pts.windows(2).any(|w| w[1].0 <= w[0].0) {
        return Err(RotorError::Input(InputError(format!(
            "rotor model: lag_damper.table '{}': needs at least two rows with increasing v_m_s",
            d.table
        ))));
    }
    Ok(DamperLaw::Table(pts))
}

fn section_table(p: &Parts) -> Result<SectionTable, RotorError> {
    let b = p.blade;
    let table = crate::structure::BladeTable::by_name(&b.sections).ok_or_else(|| {
        RotorError::Input(InputError(format!(
            "blade_structure.sections: '{}' is not a known table",
            b.sections
        )))
    })?;
    let mut t = SectionTable::embedded(table, b.ea_n, b.ga_n)?;
    for s in &mut t.sections {
        for i in 3..6 {
            s.stiffness[(i, i)] *= b.stiffness_scale;
        }
    }
    Ok(t)
}

/// Built-in twist (rad) as a function of the radius (m), from the rotor's `[[section]]` table.
fn twist_fn(m: &RotorModel) -> impl Fn(f64) -> f64 + 'static {
    let pts: Vec<(f64, f64)> = m
        .section
        .iter()
        .map(|s| (s.r_over_r * m.radius_m, s.twist_deg.to_radians()))
        .collect();
    move |r| crate::model::table_lerp(&pts, r)
}

/// Add the hub node with its body and the drive joint at `omega` (rad/s) from `base` (None:
/// the ground); returns (hub, drive).
fn add_shaft(
    sys: &mut System,
    p: &Parts,
    omega: f64,
    base: Option<NodeId>,
) -> Result<(NodeId, JointId), RotorError> {
    let hub = sys.add_node(Vector3::zeros(), Matrix3::identity());
    let i = p.shaft.hub_inertia_kg_m2;
    sys.add_body(RigidBody {
        node: hub,
        mass: p.shaft.hub_mass_kg,
        cg: Vector3::zeros(),
        inertia_cg: Matrix3::from_diagonal(&Vector3::new(i[0], i[1], i[2])),
    })?;
    let drive = Joint::new(
        sys,
        JointKind::driven_revolute(omega),
        base,
        hub,
        Vector3::zeros(),
        Matrix3::identity(),
    )?;
    let drive = sys.add_joint(drive)?;
    Ok((hub, drive))
}

/// Add one blade at azimuth offset `psi`: hinges, beam, damper and the pitch link to
/// `link_node` at the global point below the horn. Returns the handles.
fn add_blade(
    sys: &mut System,
    m: &RotorModel,
    p: &Parts,
    g: &Geometry,
    hub: NodeId,
    psi: f64,
    link_node: NodeId,
) -> Result<BladeHandles, RotorError> {
    let f = arm_frame(psi);
    let (er, et, ez) = (
        f.column(0).into_owned(),
        f.column(1).into_owned(),
        f.column(2).into_owned(),
    );
    let flap_pt = er * g.flap_r;
    let lag_pt = er * g.lag_r;
    let n_flap = sys.add_node(flap_pt, f);
    let n_lag = sys.add_node(lag_pt, f);
    let b = p.blade;
    let twist = twist_fn(m);
    let r0 = g.lag_r;
    let builder = BeamBuilder::straight(
        lag_pt,
        er * m.radius_m,
        et,
        b.elements,
        b.order,
        section_table(p)?,
        move |s| twist(r0 + s),
    )?
    .span_offset(r0)
    .damping([b.damping_s; 6]);
    let beam = sys.add_beam(builder)?;
    let root = sys.beam(beam).nodes[0];
    let h = p.hinges;
    // Flap: axis -e_t (positive = tip up); lag: axis -z (positive = lagging back);
    // feathering: axis e_r (positive = leading edge up).
    let j = Joint::new(
        sys,
        hinge(h.flap_spring_n_m_per_rad, h.flap_damping_n_m_s_per_rad),
        Some(hub),
        n_flap,
        flap_pt,
        axes(er, -et),
    )?;
    let flap_joint = sys.add_joint(j)?;
    let j = Joint::new(
        sys,
        hinge(h.lag_spring_n_m_per_rad, h.lag_damping_n_m_s_per_rad),
        Some(n_flap),
        n_lag,
        lag_pt,
        axes(er, -ez),
    )?;
    let lag_joint = sys.add_joint(j)?;
    let j = Joint::new(
        sys,
        revolute(h.feathering_spring_n_m_per_rad),
        Some(n_lag),
        root,
        lag_pt,
        axes(et, er),
    )?;
    let feathering_joint = sys.add_joint(j)?;
    let damper_force = match p.damper {
        Some(d) => {
            let at = |q: [f64; 3]| er * q[0] + et * q[1] + ez * q[2];
            let ph = at(d.hub_point_m);
            let pb = at(d.blade_point_m);
            let force = Force::SpringDamper {
                node_a: Some(hub),
                offset_a: body_offset(sys, hub, ph),
                node_b: root,
                offset_b: body_offset(sys, root, pb),
                k: d.stiffness_n_per_m,
                length0: None,
                preload: 0.0,
                damper: damper_law(d)?,
            };
            Some(sys.add_force(force)?)
        }
        None => None,
    };
    let horn = er * g.horn_r + et * g.horn_m;
    let bottom = horn - ez * g.link_length;
    let link = Force::SpringDamper {
        node_a: Some(link_node),
        offset_a: body_offset(sys, link_node, bottom),
        node_b: root,
        offset_b: body_offset(sys, root, horn),
        k: p.pitch_link.stiffness_n_per_m(),
        length0: None,
        preload: 0.0,
        damper: DamperLaw::None,
    };
    let pitch_link_force = sys.add_force(link)?;
    Ok(BladeHandles {
        azimuth_offset_rad: psi,
        beam,
        flap_joint,
        lag_joint,
        feathering_joint,
        damper_force,
        pitch_link_force,
        aero_span_m: (m.root_cutout_m - r0, m.radius_m - r0),
        root_radius_m: r0,
    })
}

fn plate(sys: &mut System, node: NodeId, mass: f64, k: f64) -> Result<(), RotorError> {
    let i = mass * k * k;
    sys.add_body(RigidBody {
        node,
        mass,
        cg: Vector3::zeros(),
        inertia_cg: Matrix3::from_diagonal(&Vector3::new(i, i, 2.0 * i)),
    })?;
    Ok(())
}

impl RotorStructure {
    /// Build the whole rotor from `m` (which must have its structural tables).
    pub fn build(m: &RotorModel) -> Result<Self, RotorError> {
        let p = parts_of(m)?;
        let g = geometry(m, &p);
        let kinematics = SwashplateKinematics::from_model(m)?;
        let mut sys = System::new();
        let fuselage = p
            .fuselage
            .map(|f| super::fuselage::add_fuselage(&mut sys, f))
            .transpose()?;
        let deck = fuselage.as_ref().map(|f| f.base_node); // None: the ground
        let (hub, drive_joint) = add_shaft(&mut sys, &p, m.omega_rad_s, deck)?;
        let zc = Vector3::new(0.0, 0.0, -g.link_length);
        let id = Matrix3::identity();
        let rs = sys.add_node(zc, id);
        let nrs = sys.add_node(zc, id);
        let sw = p.swashplate;
        plate(&mut sys, rs, sw.rotating_mass_kg, sw.gyration_radius_m)?;
        plate(&mut sys, nrs, sw.nonrotating_mass_kg, sw.gyration_radius_m)?;
        let mut blades = Vec::with_capacity(m.blades);
        for k in 0..m.blades {
            let psi = 2.0 * std::f64::consts::PI * k as f64 / m.blades as f64;
            blades.push(add_blade(&mut sys, m, &p, &g, hub, psi, rs)?);
        }
        // Scissors: the two symmetric scissors act on the rotating plate as a pure torque about
        // the shaft; their net effect is a coupling on the shaft axis: a massless slider node
        // that turns with the hub and slides along it (prismatic joint), and a constant-velocity
        // joint from it to the rotating plate (free tilts, no relative twist: the plate turns at
        // the hub's rate; a universal joint made it fluctuate at 2/rev with the tilt squared).
        let slider = sys.add_node(zc, id);
        let j = Joint::new(
            &sys,
            JointKind::Prismatic { displacement: None },
            Some(hub),
            slider,
            zc,
            id,
        )?;
        sys.add_joint(j)?;
        let j = Joint::new(&sys, JointKind::ConstantVelocity, Some(slider), rs, zc, id)?;
        sys.add_joint(j)?;
        // Bearing between the plates.
        let j = Joint::new(&sys, revolute(0.0), Some(rs), nrs, zc, id)?;
        sys.add_joint(j)?;
        // Stationary scissors holding the non-rotating plate's azimuth: ground arm (revolute),
        // link (revolute at the elbow), spherical joint at the plate, in the plane x-z at radius
        // r_sc.
        let r_sc = sw.scissors_radius_m;
        let top = Vector3::new(r_sc, 0.0, -1.8 * g.link_length);
        // elbow 0.35 m out: links of 0.40 m reach 0.81 m, so the plate can rise 0.4 m before the
        // linkage straightens (with 0.15 m it locked at 0.1 m, about 17 deg of collective)
        let elbow = Vector3::new(r_sc + 0.35, 0.0, -1.4 * g.link_length);
        let foot = Vector3::new(r_sc, 0.0, -g.link_length);
        let tang = axes(Vector3::x(), Vector3::y());
        let arm = sys.add_node(top, id);
        let link = sys.add_node(elbow, id);
        let j = Joint::new(&sys, revolute(0.0), deck, arm, top, tang)?;
        sys.add_joint(j)?;
        let j = Joint::new(&sys, revolute(0.0), Some(arm), link, elbow, tang)?;
        sys.add_joint(j)?;
        let j = Joint::new(&sys, JointKind::Spherical, Some(link), nrs, foot, id)?;
        sys.add_joint(j)?;
        // Servos.
        let mut servo_joints = Vec::with_capacity(3);
        let mut nonrotating_nodes = vec![nrs, arm, link];
        for k in 0..3 {
            let a = kinematics.servo_azimuth_rad(k, m);
            let top = zc + Vector3::new(a.cos(), a.sin(), 0.0) * p.servos.radius_m;
            let base = top - Vector3::z() * p.servos.length_m;
            let nb = sys.add_node(base, id);
            let np = sys.add_node(top, id);
            let j = Joint::new(&sys, JointKind::Universal, deck, nb, base, id)?;
            sys.add_joint(j)?;
            let j = Joint::new(
                &sys,
                JointKind::Prismatic {
                    displacement: Some(TimeFn::Constant(0.0)),
                },
                Some(nb),
                np,
                top,
                id,
            )?;
            servo_joints.push(sys.add_joint(j)?);
            let j = Joint::new(&sys, JointKind::Spherical, Some(np), nrs, top, id)?;
            sys.add_joint(j)?;
            nonrotating_nodes.extend([nb, np]);
        }
        nonrotating_nodes.extend(fuselage.iter().flat_map(|f| f.tie_nodes.clone()));
        let servo_joints: [JointId; 3] = servo_joints.try_into().expect("three servos");
        Ok(Self {
            system: sys,
            blades,
            hub_node: hub,
            drive_joint,
            servo_joints,
            rotating_swashplate_node: rs,
            nonrotating_swashplate_node: nrs,
            omega_rad_s: m.omega_rad_s,
            kinematics,
            nonrotating_nodes,
            fuselage,
            plate_nodes: [rs, nrs],
        })
    }

    /// Prescribe the servo strokes (m, order F, L, A, positive up): `s0_m` at `t0_s`, `s1_m` at
    /// `t1_s`, linear in between and held outside (a step when `t1_s <= t0_s`: `s1_m` from then
    /// on). Trim and HHC command the rotor only through this.
    pub fn set_servo_strokes(&mut self, t0_s: f64, s0_m: [f64; 3], t1_s: f64, s1_m: [f64; 3]) {
        for (k, &j) in self.servo_joints.iter().enumerate() {
            let f = if t1_s > t0_s {
                TimeFn::Table(vec![(t0_s, s0_m[k]), (t1_s, s1_m[k])])
            } else {
                TimeFn::Constant(s1_m[k])
            };
            self.system.joint_mut(j).kind = JointKind::Prismatic {
                displacement: Some(f),
            };
        }
    }

    /// The prescribed servo strokes (m) at the system's current time.
    pub fn servo_strokes_m(&self) -> [f64; 3] {
        let t = self.system.state.t;
        self.servo_joints.map(|j| match &self.system.joint(j).kind {
            JointKind::Prismatic {
                displacement: Some(f),
            } => f.value(t),
            _ => 0.0,
        })
    }

    /// Force and moment the rotor applies to the shaft at the hub centre, frame H:
    /// `[fx, fy, fz (N), mx, my, mz (N m)]`: minus the drive joint's reaction on the hub. On a
    /// fuselage the drive joint is relative to the shaft base and its reaction is turned into
    /// the base's axes (frame H moving with the airframe).
    pub fn hub_loads(&self) -> [f64; 6] {
        let (f, mo) = self.system.joint_reaction(self.drive_joint);
        let (f, mo) = match &self.fuselage {
            Some(fu) => fu.to_base_axes(&self.system, f, mo),
            None => (f, mo),
        };
        [-f.x, -f.y, -f.z, -mo.x, -mo.y, -mo.z]
    }

    /// Blade-1 azimuth (rad): the drive angle `Omega t`.
    pub fn azimuth_rad(&self) -> f64 {
        self.system
            .joint(self.drive_joint)
            .revolute_angle(&self.system)
            .0
            .rem_euclid(2.0 * std::f64::consts::PI)
    }

    /// Blade `k`'s feathering angle (rad, nose up) at the feathering hinge.
    pub fn blade_pitch_rad(&self, k: usize) -> f64 {
        blade_pitch(&self.system, &self.blades[k])
    }

    /// Blade `k`'s flap angle (rad, up) at the flap hinge.
    pub fn blade_flap_rad(&self, k: usize) -> f64 {
        let j = self.blades[k].flap_joint;
        self.system.joint(j).revolute_angle(&self.system).0
    }

    /// Blade `k`'s lag angle (rad, lagging back) at the lag hinge.
    pub fn blade_lag_rad(&self, k: usize) -> f64 {
        let j = self.blades[k].lag_joint;
        self.system.joint(j).revolute_angle(&self.system).0
    }

    /// Blade `k`'s pitch-link axial force (N, tension positive).
    pub fn pitch_link_force_n(&self, k: usize) -> f64 {
        let f = self.system.force(self.blades[k].pitch_link_force);
        f.spring_force(&self.system).unwrap_or(0.0)
    }

    /// Blade `k`'s lag damper force (N, tension positive) and stroke (m, extension from the
    /// reference length), `None` without a damper.
    pub fn damper_force_and_stroke(&self, k: usize) -> Option<(f64, f64)> {
        let f = self.system.force(self.blades[k].damper_force?);
        let (l, _) = f.spring_state(&self.system)?;
        let l0 = match f {
            Force::SpringDamper {
                node_a,
                offset_a,
                offset_b,
                node_b,
                ..
            } => {
                let pa = node_a.map_or(*offset_a, |n| {
                    let nd = self.system.node(n);
                    nd.x0 + nd.q0 * offset_a
                });
                let nd = self.system.node(*node_b);
                (nd.x0 + nd.q0 * offset_b - pa).norm()
            }
            _ => l,
        };
        Some((f.spring_force(&self.system)?, l - l0))
    }

    /// Blade `k`'s internal force (N) and moment (N m) at the beam's stiffness point nearest to
    /// radius `r_m`, in the blade's hub-rotating frame `[radial, chordwise (leading edge), up]`:
    /// the load the outboard part applies to the inboard part. Moment component 1 is the
    /// torsion, 2 the flap bending, 3 the lag bending moment.
    pub fn blade_section_loads(&self, k: usize, r_m: f64) -> ([f64; 3], [f64; 3]) {
        let b = &self.blades[k];
        let res = self.system.beam_resultants(b.beam);
        let frame = arm_frame(self.azimuth_rad() + b.azimuth_offset_rad);
        let target = frame.column(0) * r_m;
        let best = res
            .iter()
            .min_by(|a, c| {
                let da = (a.0 - target).norm();
                let dc = (c.0 - target).norm();
                da.total_cmp(&dc)
            })
            .expect("a beam has stiffness points");
        let f = frame.transpose() * best.1;
        let mo = frame.transpose() * best.2;
        ([f.x, f.y, f.z], [mo.x, mo.y, mo.z])
    }
}

fn blade_pitch(sys: &System, b: &BladeHandles) -> f64 {
    sys.joint(b.feathering_joint).revolute_angle(sys).0
}

impl IsolatedBlade {
    /// One blade of `m` on the hub driven at `omega_rad_s`, its pitch link ending on the hub
    /// (rigid rotating swashplate, rotating frame).
    pub fn build(m: &RotorModel, omega_rad_s: f64) -> Result<Self, RotorError> {
        let p = parts_of(m)?;
        let g = geometry(m, &p);
        let mut sys = System::new();
        let (hub, _) = add_shaft(&mut sys, &p, omega_rad_s, None)?;
        let blade = add_blade(&mut sys, m, &p, &g, hub, 0.0, hub)?;
        Ok(Self {
            system: sys,
            blade,
            hub_node: hub,
            omega_rad_s,
        })
    }

    /// Steady-spin statics, linearization in the rotating frame and the `n_modes` lowest modes
    /// (`per_rev` relative to `rev_hz`).
    pub fn modes(
        &mut self,
        n_modes: usize,
        rev_hz: f64,
    ) -> Result<Vec<crate::structure::modal::Mode>, RotorError> {
        let spin = (self.omega_rad_s > 0.0).then(|| Vector3::z() * self.omega_rad_s);
        solve_static(
            &mut self.system,
            &StaticOptions {
                spin,
                ..Default::default()
            },
        )?;
        let lin = crate::structure::modal::linearize(&self.system, spin);
        Ok(crate::structure::modal::modes(
            &self.system,
            &lin,
            n_modes,
            Some(rev_hz),
        )?)
    }

    /// The blade's feathering angle (rad).
    pub fn blade_pitch_rad(&self) -> f64 {
        blade_pitch(&self.system, &self.blade)
    }
}
