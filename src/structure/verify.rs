//! Verification cases of the multibody solver (`hhc verify`), and the model builders the tests
//! share with them. References (see the project's VALIDATION.md):
//!
//! - `beam_rollup_full`: cantilever under end moment `M = 2 pi EI/L` rolls into a full circle,
//!   the tip returns to the root (Simo & Vu-Quoc 1986; exact: Euler elastica). 16 elements of
//!   order 4.
//! - `beam_rollup_partial`: L = 10, EI = 100, M = 12.5664: tip (u, w) = (-2.432, 5.499)
//!   (closed form `R sin(L/R) - L`, `R (1 - cos(L/R))`, R = EI/M).
//! - `bathe_bolourchi`: 45-degree bend of radius 100 in, 1 x 1 in section, E = 1e7 psi, nu = 0,
//!   600 lbf out-of-plane tip load: tip displacement compared with BeamDyn's converged
//!   (-13.5, 53.4, -23.7) in (Bathe & Bolourchi 1979 give (-13.4, 53.4, -23.5); this build gives
//!   (-13.60, 53.48, -23.56): 1.5 % from Bathe-Bolourchi on the first component, 0.7 % from
//!   BeamDyn; torsion constant J = 1/6 in^4 as in Simo & Vu-Quoc 1986) in the reference's axes (1: in-plane towards the centre of
//!   curvature, 2: load direction, 3: the root tangent).
//! - `beam_rotating_clamped`, `beam_rotating_hinged`: uniform rotating cantilever, Wright et al.
//!   (1982) nondimensional flap frequencies.
//! - `rigid_blade_flap`: rigid blade hinged at e R: nu_beta^2 = 1 + 3e/(2(1-e)),
//!   nu_zeta^2 = 3e/(2(1-e)).
//! - `pendulum_energy`: energy drift of an undamped rigid pendulum over 100 periods, rho_inf = 1.

use super::beam::{BeamBuilder, Section, SectionTable};
use super::forces::{Force, TimeFn};
use super::joints::{Joint, JointKind};
use super::statics::{solve_static, StaticOptions};
use super::{BeamId, NodeId, StructureError, System};
use crate::verify::{Case, Check};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// The cases of this module.
pub fn cases() -> Vec<Case> {
    vec![
        Case { name: "beam_rollup_full", description: "cantilever rolled into a full circle by M = 2 pi EI/L: tip back at the root (16 order-4 elements)", fast: true, run: rollup_full_case },
        Case { name: "beam_rollup_partial", description: "cantilever L=10, EI=100, M=12.5664: tip (-2.432, 5.499) (elastica)", fast: true, run: rollup_partial_case },
        Case { name: "beam_rotating_clamped", description: "rotating uniform cantilever, clamped at the axis: flap mu_1..3 at lambda = 0, 4, 8, 12 (Wright et al. 1982)", fast: true, run: rotating_clamped_case },
        Case { name: "beam_rotating_hinged", description: "rotating uniform beam hinged at the axis: flap mu_2, mu_3 at lambda = 4, 12 (Wright et al. 1982)", fast: true, run: rotating_hinged_case },
        Case { name: "rigid_blade_flap", description: "rigid blade hinged at e = 0.05: nu_beta^2 = 1 + 3e/(2(1-e)), nu_zeta^2 = 3e/(2(1-e))", fast: true, run: rigid_blade_case },
        Case { name: "pendulum_energy", description: "undamped 90-degree pendulum, rho_inf = 1, 200 steps/period: energy drift over 100 periods / (m g l)", fast: true, run: pendulum_case },
        Case { name: "bathe_bolourchi", description: "45-degree bend, 600 lbf tip load: tip displacement vs BeamDyn (-13.5, 53.4, -23.7) in (Bathe & Bolourchi 1979 benchmark)", fast: true, run: bathe_case },
    ]
}

/// A uniform, untwisted straight beam of length `l` along x from the origin (y its second axis).
fn along_x(
    l: f64,
    n_elem: usize,
    order: usize,
    sec: Section,
) -> Result<BeamBuilder, StructureError> {
    BeamBuilder::straight(
        Vector3::zeros(),
        Vector3::new(l, 0.0, 0.0),
        Vector3::y(),
        n_elem,
        order,
        SectionTable::uniform(sec),
        |_| 0.0,
    )
}

/// A straight cantilever along x from the origin, clamped to the ground at the root.
pub fn cantilever(
    l: f64,
    n_elem: usize,
    order: usize,
    sec: Section,
) -> Result<(System, BeamId), StructureError> {
    let mut sys = System::new();
    let bi = sys.add_beam(along_x(l, n_elem, order, sec)?)?;
    sys.clamp_to_ground(sys.beam(bi).nodes[0])?;
    Ok((sys, bi))
}

/// Tip position (x, z) of a cantilever of length `l`, bending stiffness `ei`, under the end
/// moment `m` that bends it towards +z, solved in `steps` load increments.
pub fn rollup(
    l: f64,
    ei: f64,
    m: f64,
    n_elem: usize,
    order: usize,
    steps: usize,
) -> Result<(f64, f64), StructureError> {
    let sec = Section::uncoupled(
        1e4 * ei / (l * l) * 100.0,
        1e4 * ei,
        1e4 * ei,
        ei,
        ei,
        ei,
        1.0,
        0.01,
        0.01,
    );
    let (mut sys, b) = cantilever(l, n_elem, order, sec)?;
    let tip = sys.beam(b).tip();
    load_statically(
        &mut sys,
        tip,
        Vector3::zeros(),
        Vector3::new(0.0, -m, 0.0),
        steps,
    )?;
    let x = sys.node(tip).x;
    Ok((x.x, x.z))
}

fn rollup_full_case() -> anyhow::Result<Vec<Check>> {
    let (l, ei) = (10.0, 100.0);
    let (x, z) = rollup(l, ei, 2.0 * PI * ei / l, 16, 4, 8)?;
    Ok(vec![
        // The geometrically exact beam rolls up into the exact circle; measured 2.8e-10 (x) and
        // 5.9e-11 (z) of L, the static Newton's convergence, so 1e-8 (was 1e-4).
        Check::with_scale("tip_x_over_l", 0.0, x / l, 1.0, 1e-8),
        Check::with_scale("tip_z_over_l", 0.0, z / l, 1.0, 1e-8),
    ])
}

fn rollup_partial_case() -> anyhow::Result<Vec<Check>> {
    let (x, z) = rollup(10.0, 100.0, 12.5664, 8, 4, 4)?;
    // reference: elastica closed form, 4 digits as published
    Ok(vec![
        Check::new("tip_u", -2.432, x - 10.0, 1e-3),
        Check::new("tip_w", 5.499, z, 1e-3),
    ])
}

/// Tip displacement of the Bathe-Bolourchi bend in the reference's axes.
pub fn bathe_bolourchi(
    n_elem: usize,
    order: usize,
    steps: usize,
) -> Result<Vector3<f64>, StructureError> {
    bathe_bolourchi_load(n_elem, order, steps, 600.0)
}

/// As [`bathe_bolourchi`] with tip load `p` (lbf).
pub fn bathe_bolourchi_load(
    n_elem: usize,
    order: usize,
    steps: usize,
    p: f64,
) -> Result<Vector3<f64>, StructureError> {
    let rad = 100.0;
    let (e, g) = (1e7, 0.5e7);
    // J = 1/6 in^4 (the polar moment I_2 + I_3), as in Simo & Vu-Quoc (1986); with the St-Venant
    // constant of the square, 0.1406, the tip moves to (-13.73, 53.61, -23.82).
    let (a, i, j) = (1.0, 1.0 / 12.0, 1.0 / 6.0);
    let sec = Section::uncoupled(
        e * a,
        g * a * 5.0 / 6.0,
        g * a * 5.0 / 6.0,
        g * j,
        e * i,
        e * i,
        1.0,
        0.01,
        0.01,
    );
    let mut sys = System::new();
    let l = rad * PI / 4.0;
    let b = BeamBuilder::from_curve(l, n_elem, order, SectionTable::uniform(sec), move |s| {
        let ang = s / rad;
        let t = Vector3::new(ang.cos(), ang.sin(), 0.0);
        let n = Vector3::new(-ang.sin(), ang.cos(), 0.0);
        (
            Vector3::new(rad * ang.sin(), rad * (1.0 - ang.cos()), 0.0),
            Matrix3::from_columns(&[t, n, Vector3::z()]),
        )
    });
    let bi = sys.add_beam(b)?;
    sys.clamp_to_ground(sys.beam(bi).nodes[0])?;
    let tip = sys.beam(bi).tip();
    load_statically(
        &mut sys,
        tip,
        Vector3::new(0.0, 0.0, p),
        Vector3::zeros(),
        steps,
    )?;
    let d = sys.node(tip).displacement();
    Ok(Vector3::new(d.y, d.z, d.x))
}

fn bathe_case() -> anyhow::Result<Vec<Check>> {
    let d = bathe_bolourchi(8, 4, 20)?;
    // converged reference: BeamDyn (-13.5, 53.4, -23.7); Bathe & Bolourchi's own (-13.4, 53.4, -23.5)
    Ok(vec![
        Check::new("tip_x", -13.5, d.x, 0.01),
        Check::new("tip_y", 53.4, d.y, 0.01),
        Check::new("tip_z", -23.7, d.z, 0.01),
    ])
}

/// Wright et al. (1982) flap frequencies mu = omega sqrt(m L^4/EI) of the uniform rotating beam,
/// clamped at the axis, at lambda = 0, 4, 8, 12 (VALIDATION.md).
pub const WRIGHT_CLAMPED: [(f64, [f64; 3]); 4] = [
    (0.0, [3.5160, 22.0345, 61.6972]),
    (4.0, [5.5850, 24.2733, 63.9668]),
    (8.0, [9.2568, 29.9954, 70.2930]),
    (12.0, [13.1702, 37.6031, 79.6145]),
];

/// Wright et al. (1982), hinged at the axis: (lambda, [mu_2, mu_3]) (mu_1 = lambda).
pub const WRIGHT_HINGED: [(f64, [f64; 2]); 2] =
    [(4.0, [18.4313, 52.7463]), (12.0, [33.7603, 70.8373])];

/// A uniform beam of unit length, mass and flap stiffness (lag stiffness `ei_lag`) along x,
/// driven about z at `omega` rad/s through a revolute joint with a prescribed angle; `hinged`
/// puts a flap hinge (axis y) at the axis. Returns the system at steady-spin equilibrium.
pub fn rotating_beam(
    omega: f64,
    hinged: bool,
    ei_lag: f64,
    n_elem: usize,
    order: usize,
) -> Result<System, StructureError> {
    let sec = Section::uncoupled(1e6, 1e6, 1e6, 1.0, 1.0, ei_lag, 1.0, 1e-7, 1e-7);
    let mut sys = System::new();
    let hub = sys.add_node(Vector3::zeros(), Matrix3::identity());
    drive_hub(&mut sys, hub, omega)?;
    let mut b = along_x(1.0, n_elem, order, sec)?;
    if !hinged {
        b = b.root_node(hub);
    }
    let bi = sys.add_beam(b)?;
    if hinged {
        let root = sys.beam(bi).nodes[0];
        let axes = Matrix3::from_columns(&[Vector3::z(), Vector3::x(), Vector3::y()]);
        add_hinge(&mut sys, Some(hub), root, Vector3::zeros(), axes)?;
    }
    solve_in_spin(&mut sys, omega)?;
    Ok(sys)
}

/// Flap-dominated natural frequencies (rad/s), ascending, of a system in steady spin.
pub fn flap_frequencies(sys: &System, omega: f64, n: usize) -> Result<Vec<f64>, StructureError> {
    let spin = Vector3::new(0.0, 0.0, omega);
    let lin = super::modal::linearize(sys, if omega != 0.0 { Some(spin) } else { None });
    let modes = super::modal::modes(sys, &lin, 4 * n + 8, None)?;
    Ok(modes
        .iter()
        .filter(|m| m.fractions[0] > 0.5 && m.frequency_hz > 1e-9)
        .take(n)
        .map(|m| 2.0 * PI * m.frequency_hz)
        .collect())
}

/// Checks of the rotating-beam flap frequencies against a Wright et al. table: the modes
/// `first..first + count` (0-based) of the model, named from mode `first + 1`.
fn rotating_beam_checks<const K: usize>(
    table: &[(f64, [f64; K])],
    hinged: bool,
    first: usize,
) -> anyhow::Result<Vec<Check>> {
    let mut v = Vec::new();
    for &(lam, mu) in table {
        let sys = rotating_beam(lam, hinged, 4.0, 8, 4)?;
        let f = flap_frequencies(&sys, lam, 3)?;
        for (k, &reference) in mu.iter().enumerate() {
            v.push(Check::new(
                format!("mu{}_l{}", k + first + 1, lam as i32),
                reference,
                *f.get(k + first).unwrap_or(&f64::NAN),
                2e-3,
            ));
        }
    }
    Ok(v)
}

fn rotating_clamped_case() -> anyhow::Result<Vec<Check>> {
    rotating_beam_checks(&WRIGHT_CLAMPED, false, 0)
}

fn rotating_hinged_case() -> anyhow::Result<Vec<Check>> {
    // The hinged beam's first mode is the rigid flap (mu_1 = lambda); the table starts at mu_2.
    rotating_beam_checks(&WRIGHT_HINGED, true, 1)
}

/// Rigid uniform blade (unit radius R = 1, unit mass) hinged at `e` by a universal joint (flap
/// axis y, lag axis z) on a hub driven at `omega`; returns (nu_beta, nu_zeta) per rev.
pub fn rigid_blade(e: f64, omega: f64) -> Result<(f64, f64), StructureError> {
    let l = 1.0 - e;
    let mut sys = System::new();
    let hub = sys.add_node(Vector3::zeros(), Matrix3::identity());
    drive_hub(&mut sys, hub, omega)?;
    let hinge = Vector3::new(e, 0.0, 0.0);
    let blade = sys.add_node(hinge, Matrix3::identity());
    let j = Matrix3::from_diagonal(&Vector3::new(0.0, l * l / 12.0, l * l / 12.0));
    sys.add_body(super::RigidBody {
        node: blade,
        mass: 1.0,
        cg: Vector3::new(l / 2.0, 0.0, 0.0),
        inertia_cg: j,
    })?;
    let axes = Matrix3::from_columns(&[Vector3::y(), Vector3::z(), Vector3::x()]);
    sys.add_joint(Joint::new(
        &sys,
        JointKind::Universal,
        Some(hub),
        blade,
        hinge,
        axes,
    )?)?;
    solve_in_spin(&mut sys, omega)?;
    let spin = Vector3::new(0.0, 0.0, omega);
    let lin = super::modal::linearize(&sys, Some(spin));
    let rev = omega / (2.0 * PI);
    let modes = super::modal::modes(&sys, &lin, 4, Some(rev))?;
    let flap = modes
        .iter()
        .find(|m| m.fractions[0] > 0.5)
        .map(|m| m.per_rev)
        .unwrap_or(f64::NAN);
    let lag = modes
        .iter()
        .find(|m| m.fractions[1] > 0.5)
        .map(|m| m.per_rev)
        .unwrap_or(f64::NAN);
    Ok((flap, lag))
}

fn rigid_blade_case() -> anyhow::Result<Vec<Check>> {
    let e = 0.05;
    let (b, z) = rigid_blade(e, 27.0)?;
    let c = 3.0 * e / (2.0 * (1.0 - e));
    Ok(vec![
        // A rigid body on a universal joint: the modal solution is the closed form to round-off
        // (measured 0 and 2.0e-16), so 1e-10 (was 1e-4), room for the static solve's tolerance.
        Check::new("nu_beta", (1.0 + c).sqrt(), b, 1e-10),
        Check::new("nu_zeta", c.sqrt(), z, 1e-10),
    ])
}

/// A rigid pendulum: body node at the pivot (origin), c.g. at (l, 0, 0), unit mass, revolute
/// about global y, gravity -z (9.81), released from the horizontal.
pub fn pendulum(l: f64) -> Result<System, StructureError> {
    let mut sys = System::new();
    sys.gravity = Vector3::new(0.0, 0.0, -9.81);
    let n = sys.add_node(Vector3::zeros(), Matrix3::identity());
    sys.add_body(super::RigidBody {
        node: n,
        mass: 1.0,
        cg: Vector3::new(l, 0.0, 0.0),
        inertia_cg: Matrix3::identity() * 1e-3,
    })?;
    let axes = Matrix3::from_columns(&[Vector3::z(), Vector3::x(), Vector3::y()]);
    add_hinge(&mut sys, None, n, Vector3::zeros(), axes)?;
    Ok(sys)
}

/// Largest |E - E0| / (m g l) of the pendulum over `periods` periods at `steps` steps per period.
pub fn pendulum_drift(periods: usize, steps: usize, rho_inf: f64) -> Result<f64, StructureError> {
    let (l, g) = (1.0, 9.81);
    let mut sys = pendulum(l)?;
    // 90-degree amplitude: T = 4 K(sin 45 deg) sqrt(l/g), K = 1.854075
    let period = 4.0 * 1.854_075 * (l / g).sqrt();
    let mut int = super::integrator::Integrator::new(rho_inf, period / steps as f64)?;
    int.initialize(&mut sys)?;
    let energy = |s: &System| {
        let n = &s.nodes[0];
        s.kinetic_energy() + g * (n.x + n.r() * s.bodies[0].cg).z
    };
    let e0 = energy(&sys);
    let mut worst: f64 = 0.0;
    for _ in 0..periods * steps {
        int.step(&mut sys)?;
        worst = worst.max((energy(&sys) - e0).abs() / (g * l));
    }
    Ok(worst)
}

fn pendulum_case() -> anyhow::Result<Vec<Check>> {
    let d = pendulum_drift(100, 200, 1.0)?;
    Ok(vec![Check::with_scale("rel_drift", 0.0, d, 1.0, 1e-3)])
}

/// A rotor-sized model for benchmarks and examples: `n_blades` uniform blades (8 m from a hinge at
/// 0.4 m, m = 10 kg/m, EI flap 1e5, EI lag 2e6, GJ 1e5 N m^2), each of `n_elem` elements of
/// `order`, on flap hinges (revolute joints) on a hub driven at `omega` rad/s about z, gravity on,
/// started in rigid rotation. Returns the system with consistent initial accelerations.
pub fn demo_rotor(
    n_blades: usize,
    n_elem: usize,
    order: usize,
    omega: f64,
) -> Result<System, StructureError> {
    let sec = Section::uncoupled(1e9, 1e8, 1e8, 1e5, 1e5, 2e6, 10.0, 0.05, 0.5);
    let mut sys = System::new();
    sys.gravity = Vector3::new(0.0, 0.0, -9.81);
    let hub = sys.add_node(Vector3::zeros(), Matrix3::identity());
    sys.add_body(super::RigidBody {
        node: hub,
        mass: 50.0,
        cg: Vector3::zeros(),
        inertia_cg: Matrix3::identity() * 5.0,
    })?;
    drive_hub(&mut sys, hub, omega)?;
    let e = 0.4;
    for k in 0..n_blades {
        let psi = 2.0 * PI * k as f64 / n_blades as f64;
        let dir = Vector3::new(psi.cos(), psi.sin(), 0.0);
        let tan = Vector3::z().cross(&dir);
        let b = BeamBuilder::straight(
            dir * e,
            dir * (e + 8.0),
            tan,
            n_elem,
            order,
            SectionTable::uniform(sec.clone()),
            |_| 0.0,
        )?;
        let bi = sys.add_beam(b)?;
        let root = sys.beam(bi).nodes[0];
        // flap hinge: axis 3 along the tangential direction
        let axes = Matrix3::from_columns(&[Vector3::z(), dir, tan]);
        add_hinge(&mut sys, Some(hub), root, dir * e, axes)?;
    }
    sys.set_rigid_velocity(Vector3::zeros(), Vector3::new(0.0, 0.0, omega));
    Ok(sys)
}

/// The rotor drive of the verification models: a revolute joint to ground at the origin about z
/// whose angle is prescribed as `omega t` (rad/s).
fn drive_hub(sys: &mut System, hub: NodeId, omega: f64) -> Result<(), StructureError> {
    let drive = JointKind::driven_revolute(omega);
    let joint = Joint::new(sys, drive, None, hub, Vector3::zeros(), Matrix3::identity())?;
    sys.add_joint(joint)?;
    Ok(())
}

/// A constant dead load (`force_n`, `moment_nm`) at `node`, solved statically in `steps` load
/// increments.
fn load_statically(
    sys: &mut System,
    node: NodeId,
    force_n: Vector3<f64>,
    moment_nm: Vector3<f64>,
    steps: usize,
) -> Result<(), StructureError> {
    sys.add_force(Force::PointLoad {
        node,
        force: force_n,
        moment: moment_nm,
        follower: false,
        scale: TimeFn::Constant(1.0),
    })?;
    solve_static(
        sys,
        &StaticOptions {
            load_steps: steps,
            ..Default::default()
        },
    )?;
    Ok(())
}

/// The static equilibrium of `sys` spinning about z at `omega` rad/s.
fn solve_in_spin(sys: &mut System, omega: f64) -> Result<(), StructureError> {
    solve_static(
        sys,
        &StaticOptions {
            spin: Some(Vector3::new(0.0, 0.0, omega)),
            ..Default::default()
        },
    )?;
    Ok(())
}

/// A free revolute joint (no stiffness, damping or prescribed angle) from `parent` (the ground
/// when `None`) to `child` at `at`, its axis 3 the third column of `axes`.
fn add_hinge(
    sys: &mut System,
    parent: Option<NodeId>,
    child: NodeId,
    at: Vector3<f64>,
    axes: Matrix3<f64>,
) -> Result<(), StructureError> {
    let joint = Joint::new(sys, JointKind::free_revolute(), parent, child, at, axes)?;
    sys.add_joint(joint)?;
    Ok(())
}
