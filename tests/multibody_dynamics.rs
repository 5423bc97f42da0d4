//! Generalized-alpha integration of multibody systems: conservation, order of accuracy,
//! numerical dissipation and constraint satisfaction.

mod common;

use hhc::structure::integrator::Integrator;
use hhc::structure::{DamperLaw, Force, Joint, JointId, JointKind, RigidBody, System};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

const G: f64 = 9.81;

/// The verification pendulum (`structure::verify::pendulum`): body node at the pivot (origin),
/// c.g. at (l, 0, 0), revolute about global y, gravity -z (G), released from horizontal.
fn pendulum(l: f64) -> System {
    hhc::structure::verify::pendulum(l).unwrap()
}

fn pendulum_energy(sys: &System) -> f64 {
    let n = &sys.nodes[0];
    let cg = n.x + n.r() * sys.bodies[0].cg;
    sys.kinetic_energy() + sys.bodies[0].mass * G * cg.z
}

/// Undamped pendulum (90-degree amplitude), rho_inf = 1, 100 periods at 200 steps per period:
/// the energy error stays bounded (no drift) below 1e-3 of m g l.
#[test]
fn pendulum_energy_bounded_over_100_periods() {
    let l = 1.0;
    let mut sys = pendulum(l);
    // period of the 90-degree pendulum: 4 K(sin 45 deg) sqrt(l/g), K = 1.854075
    let period = 4.0 * 1.854_075 * (l / G).sqrt();
    let mut int = Integrator::new(1.0, period / 200.0).unwrap();
    int.initialize(&mut sys).unwrap();
    let e0 = pendulum_energy(&sys);
    let mut worst: f64 = 0.0;
    for _ in 0..200 * 100 {
        int.step(&mut sys).unwrap();
        worst = worst.max((pendulum_energy(&sys) - e0).abs() / (G * l));
    }
    eprintln!("pendulum: max |E - E0|/(m g l) over 100 periods = {worst:.3e}");
    assert!(worst < 1e-3, "energy drift {worst}");
    // still swinging with its amplitude: the c.g. reaches the horizontal again
}

/// The global error at t = 1 s halves twice over when the step halves (second order).
#[test]
fn generalized_alpha_is_second_order() {
    let run = |dt: f64, rho: f64| {
        let mut sys = pendulum(1.0);
        let mut int = Integrator::new(rho, dt).unwrap();
        int.initialize(&mut sys).unwrap();
        let n = (1.0 / dt).round() as usize;
        for _ in 0..n {
            int.step(&mut sys).unwrap();
        }
        let r = sys.nodes[0].r();
        r.column(0).z
    };
    for rho in [1.0, 0.6] {
        let reference = run(1.0 / 6400.0, rho);
        let e: Vec<f64> = [0.02, 0.01, 0.005]
            .iter()
            .map(|&dt| (run(dt, rho) - reference).abs())
            .collect();
        let p1 = (e[0] / e[1]).log2();
        let p2 = (e[1] / e[2]).log2();
        eprintln!("rho {rho}: errors {e:?}, orders {p1:.2} {p2:.2}");
        assert!(
            p1 > 1.8 && p1 < 2.3 && p2 > 1.8 && p2 < 2.3,
            "orders {p1} {p2}"
        );
    }
}

/// Two masses on springs along prismatic joints: omega h = 10 (stiff) and omega h = 0.1 (soft).
/// With rho_inf = 1 both amplitudes are kept; with rho_inf = 0.5 the stiff one is damped out
/// (the spectral radius at omega h = 10 is about 0.69 per step, so 30 steps leave ~2e-5 of it)
/// while the soft one keeps > 99 % of its amplitude.
#[test]
fn rho_inf_below_one_damps_high_modes_only() {
    let build = || {
        let mut sys = System::new();
        let axes = Matrix3::from_columns(&[Vector3::x(), Vector3::y(), Vector3::z()]);
        for (k, x) in [(1e4, 0.0), (1.0, 5.0)] {
            let n = sys.add_node(Vector3::new(x, 0.0, 0.0), Matrix3::identity());
            sys.add_body(RigidBody {
                node: n,
                mass: 1.0,
                cg: Vector3::zeros(),
                inertia_cg: Matrix3::identity(),
            })
            .unwrap();
            let j = Joint::new(
                &sys,
                JointKind::Prismatic { displacement: None },
                None,
                n,
                Vector3::new(x, 0.0, 0.0),
                axes,
            )
            .unwrap();
            sys.add_joint(j).unwrap();
            sys.add_force(Force::SpringDamper {
                node_a: None,
                offset_a: Vector3::new(x, 0.0, -1.0),
                node_b: n,
                offset_b: Vector3::zeros(),
                k,
                length0: Some(1.0),
                preload: 0.0,
                damper: DamperLaw::None,
            })
            .unwrap();
            // initial displacement 0.01 m
            sys.node_mut(n).x.z = 0.01;
        }
        sys
    };
    let amp = |rho: f64| {
        let mut sys = build();
        let mut int = Integrator::new(rho, 0.1).unwrap();
        int.initialize(&mut sys).unwrap();
        let mut m = [0.0f64; 2];
        for s in 0..40 {
            int.step(&mut sys).unwrap();
            if s >= 30 {
                for (b, mb) in m.iter_mut().enumerate() {
                    // amplitude from the energy of each oscillator
                    let k = if b == 0 { 1e4 } else { 1.0 };
                    let z = sys.nodes[b].x.z;
                    let v = sys.nodes[b].v[2];
                    *mb = mb.max(((z * z) + v * v / k).sqrt());
                }
            }
        }
        m
    };
    let a1 = amp(1.0);
    let a5 = amp(0.5);
    eprintln!("amplitudes after 30-40 steps: rho 1: {a1:?}, rho 0.5: {a5:?}");
    assert!((a1[0] - 0.01).abs() < 1e-6, "rho 1 keeps the stiff mode");
    assert!((a1[1] - 0.01).abs() < 1e-6, "rho 1 keeps the soft mode");
    assert!(a5[0] < 1e-6, "rho 0.5 damps the stiff mode: {}", a5[0]);
    assert!(a5[1] > 0.0099, "rho 0.5 keeps the soft mode: {}", a5[1]);
}

/// Slider-crank driven at 1 rev/s through a revolute joint with a prescribed angle (spherical
/// crank pin, universal at the slider, prismatic slider): the constraints hold to 1e-8 over one
/// revolution, the slider follows the closed-form kinematics
/// `x = r cos th + sqrt(l^2 - r^2 sin^2 th)`, and the work of the drive's reaction torque is
/// the change of the mechanism's kinetic plus potential energy (power balance).
#[test]
fn slider_crank_keeps_constraints() {
    let (r, l): (f64, f64) = (0.5, 1.5);
    let mut sys = System::new();
    sys.gravity = Vector3::new(0.0, -G, 0.0);
    let p = Vector3::new(0.0, r, 0.0);
    let s = Vector3::new((l * l - r * r).sqrt(), 0.0, 0.0);
    let u = (s - p).normalize();
    let rod_frame = Matrix3::from_columns(&[u, Vector3::z().cross(&u), Vector3::z()]);
    let crank = sys.add_node(Vector3::zeros(), Matrix3::identity());
    let rod = sys.add_node(p, rod_frame);
    let slider = sys.add_node(s, Matrix3::identity());
    let inertia = Matrix3::identity() * 0.01;
    sys.add_body(RigidBody {
        node: crank,
        mass: 1.0,
        cg: Vector3::new(0.0, r / 2.0, 0.0),
        inertia_cg: inertia,
    })
    .unwrap();
    sys.add_body(RigidBody {
        node: rod,
        mass: 2.0,
        cg: Vector3::new(l / 2.0, 0.0, 0.0),
        inertia_cg: inertia,
    })
    .unwrap();
    sys.add_body(RigidBody {
        node: slider,
        mass: 1.0,
        cg: Vector3::zeros(),
        inertia_cg: inertia,
    })
    .unwrap();
    let omega = 2.0 * PI;
    let zaxes = Matrix3::from_columns(&[Vector3::x(), Vector3::y(), Vector3::z()]);
    let drive = Joint::new(
        &sys,
        hhc::structure::JointKind::driven_revolute(omega),
        None,
        crank,
        Vector3::zeros(),
        zaxes,
    )
    .unwrap();
    sys.add_joint(drive).unwrap();
    sys.add_joint(Joint::new(&sys, JointKind::Spherical, Some(crank), rod, p, zaxes).unwrap())
        .unwrap();
    let uaxes = Matrix3::from_columns(&[Vector3::z(), u.cross(&Vector3::z()), u]);
    sys.add_joint(Joint::new(&sys, JointKind::Universal, Some(rod), slider, s, uaxes).unwrap())
        .unwrap();
    let xaxes = Matrix3::from_columns(&[Vector3::y(), Vector3::z(), Vector3::x()]);
    sys.add_joint(
        Joint::new(
            &sys,
            JointKind::Prismatic { displacement: None },
            None,
            slider,
            s,
            xaxes,
        )
        .unwrap(),
    )
    .unwrap();
    let mut int = Integrator::new(0.8, 1.0 / 400.0).unwrap();
    int.initialize(&mut sys).unwrap();
    let mut worst_phi: f64 = 0.0;
    let mut worst_x: f64 = 0.0;
    // energy: kinetic plus gravity's potential of the three bodies
    let bodies = [
        (crank, 1.0, 0.0, r / 2.0),
        (rod, 2.0, l / 2.0, 0.0),
        (slider, 1.0, 0.0, 0.0),
    ];
    let energy = |sys: &System| -> f64 {
        let pe: f64 = bodies
            .iter()
            .map(|&(n, mass, cx, cy)| {
                let node = sys.node(n);
                let cg = node.x + node.r() * Vector3::new(cx, cy, 0.0);
                -mass * sys.gravity.dot(&cg)
            })
            .sum();
        sys.kinetic_energy() + pe
    };
    // the drive's power into the crank, M_z omega, integrated by the trapezoid rule from
    // step 20 on (after the start-up of the prescribed motion), against the energy's change
    let (start, steps) = (20, 400);
    let (mut e0, mut work, mut p_prev) = (0.0, 0.0, 0.0);
    let (mut worst_balance, mut swing): (f64, f64) = (0.0, 0.0);
    for k in 0..steps {
        int.step(&mut sys).unwrap();
        let c = hhc::structure::assembly::constraint_outputs(&sys, sys.state.t, &sys.state.lambda);
        worst_phi = worst_phi.max(c.phi.iter().fold(0.0, |m, v| m.max(v.abs())));
        let th = PI / 2.0 + omega * sys.state.t;
        let x = r * th.cos() + (l * l - r * r * th.sin().powi(2)).sqrt();
        worst_x = worst_x.max((sys.node(slider).x.x - x).abs());
        let power = sys.joint_reaction(JointId::from_index(0)).1.z * omega;
        let e = energy(&sys);
        if k == start {
            e0 = e;
        } else if k > start {
            work += 0.5 * (power + p_prev) / 400.0;
            worst_balance = worst_balance.max((work - (e - e0)).abs());
            swing = swing.max((e - e0).abs());
        }
        p_prev = power;
    }
    eprintln!(
        "slider-crank: max |Phi| = {worst_phi:.3e}, max slider error {worst_x:.3e} m, \
         drive work vs energy change: worst {worst_balance:.3e} J of a {swing:.3e} J swing"
    );
    assert!(worst_phi < 1e-8);
    assert!(worst_x < 1e-8);
    // the drive's work is the change of the mechanism's energy (no dissipation but the
    // integrator's, small at 400 steps per revolution)
    assert!(swing > 1.0, "{swing}");
    assert!(
        worst_balance < BALANCE_TOL * swing,
        "{worst_balance} of {swing}"
    );
}

/// Relative tolerance of the slider-crank's energy balance: measured 7.9e-5 of the energy swing
/// (1.4e-3 J of 18 J; the trapezoid rule's error on the drive power at 400 steps per revolution
/// plus the generalized-alpha dissipation, rho_inf 0.8), with a factor 2.5 of margin.
const BALANCE_TOL: f64 = 2e-4;

/// A Newton failure names the time and the step; with step cutting the same step succeeds in
/// sub-steps and lands on the same time.
#[test]
fn newton_failure_is_reported_and_step_cutting_recovers() {
    use hhc::structure::integrator::GenAlpha;
    let period = 4.0 * 1.854_075 * (1.0f64 / G).sqrt();
    let p = GenAlpha {
        rho_inf: 0.9,
        dt: period / 8.0,
        max_iter: 2,
        tol: 1e-10,
        max_cuts: 0,
    };
    let mut sys = pendulum(1.0);
    let mut int = Integrator::with(p.clone()).unwrap();
    int.initialize(&mut sys).unwrap();
    let err = int.step(&mut sys).unwrap_err();
    let msg = err.to_string();
    eprintln!("{msg}");
    assert!(msg.contains("t = ") && msg.contains("step 0"), "{msg}");
    let mut sys = pendulum(1.0);
    let mut int = Integrator::with(GenAlpha { max_cuts: 8, ..p }).unwrap();
    int.initialize(&mut sys).unwrap();
    let info = int.step(&mut sys).unwrap();
    eprintln!("cut into {} sub-steps", info.substeps);
    assert!(info.substeps > 1);
    assert!((sys.state.t - period / 8.0).abs() < 1e-12);
}
