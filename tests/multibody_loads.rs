//! Loads and reactions: line loads, gravity and centrifugal loads reach the joints as reactions
//! equal to the applied resultants (the rotor's hub loads are joint reactions).

mod common;

use hhc::structure::statics::{solve_static, StaticOptions};
use hhc::structure::verify::{cantilever, rotating_beam};
use hhc::structure::{Force, JointId, Section, TimeFn, V6};
use nalgebra::Vector3;

/// Cantilever (L = 2, EI = 1e4) under a small uniform line load q in z: the root reaction is
/// -(q L) in z with moment q L^2 / 2 about y, and the tip deflection is q L^4 / (8 EI) (Euler-
/// Bernoulli; shear stiffness 1e9 makes the Timoshenko correction < 1e-6).
#[test]
fn line_load_reaction_and_tip_deflection() {
    let (l, ei, q) = (2.0, 1e4, 1.0);
    let sec = Section::uncoupled(1e9, 1e9, 1e9, 1e4, ei, ei, 1.0, 1e-3, 1e-3);
    let (mut sys, b) = cantilever(l, 4, 4, sec).unwrap();
    let mut load = V6::zeros();
    load[2] = q;
    sys.add_force(Force::LineLoad {
        beam: b,
        load,
        scale: TimeFn::Constant(1.0),
    })
    .unwrap();
    solve_static(&mut sys, &StaticOptions::default()).unwrap();
    let (f, m) = sys.joint_reaction(JointId::from_index(0));
    // reaction applied to the beam root by the clamp: balances the load
    assert!((f.z + q * l).abs() < 1e-9 * q * l, "{f:?}");
    assert!((m.y - q * l * l / 2.0).abs() < 1e-6 * q * l * l, "{m:?}");
    let w = sys.node(sys.beam(b).tip()).displacement().z;
    let exact = q * l.powi(4) / (8.0 * ei);
    assert!((w - exact).abs() < 1e-5 * exact, "{w} vs {exact}");
    // internal shear at the stiffness points: the outboard part pulls the inboard one with
    // n_z(s) = q (L - s)
    for (x, n, _) in sys.beam_resultants(b) {
        assert!(
            (n.z - q * (l - x.x)).abs() < 1e-6 * q * l,
            "at {x:?}: {n:?}"
        );
    }
}

/// Gravity on the same cantilever: the clamp carries the weight m g L.
#[test]
fn gravity_reaction_is_the_weight() {
    let sec = Section::uncoupled(1e9, 1e9, 1e9, 1e4, 1e4, 1e4, 3.0, 1e-3, 1e-3);
    let (mut sys, _) = cantilever(2.0, 3, 4, sec).unwrap();
    sys.gravity = Vector3::new(0.0, 0.0, -9.81);
    solve_static(&mut sys, &StaticOptions::default()).unwrap();
    let (f, _) = sys.joint_reaction(JointId::from_index(0));
    assert!((f.z - 3.0 * 2.0 * 9.81).abs() < 1e-9 * 58.86, "{f:?}");
}

/// Uniform beam (m = 1, L = 1) spinning at Omega about z: the hub joint carries the centrifugal
/// force m Omega^2 L^2 / 2 (inwards on the beam), to the small elastic stretch.
#[test]
fn centrifugal_hub_reaction() {
    let omega = 6.0;
    let sys = rotating_beam(omega, false, 4.0, 4, 4).unwrap();
    let (f, _) = sys.joint_reaction(JointId::from_index(0));
    let want = omega * omega / 2.0;
    eprintln!("hub reaction {f:?}, want -{want} in x");
    assert!((f.x + want).abs() < 1e-4 * want, "{f:?}");
    assert!(f.y.abs() < 1e-9 && f.z.abs() < 1e-9);
}

/// Steady rotation: starting from the steady-spin static equilibrium, generalized-alpha keeps
/// the hub reaction (centrifugal force) and the tip on the rotating blade axis up to its
/// second-order error (the node translations follow the circle through the Newmark update, the
/// rotations exactly): the tip's azimuth lag and the reaction change fall by 4 when the step
/// halves, and stay below (Omega h)^2.
#[test]
fn steady_spin_is_kept_to_second_order() {
    let omega = 8.0;
    let run = |h: f64| {
        let mut sys = rotating_beam(omega, false, 4.0, 4, 4).unwrap();
        let f0 = sys.joint_reaction(JointId::from_index(0)).0.norm();
        let tip = sys.beams[0].tip();
        let mut int = hhc::structure::integrator::Integrator::new(0.9, h).unwrap();
        int.initialize(&mut sys).unwrap();
        let n = (0.1 / h).round() as usize;
        for _ in 0..n {
            int.step(&mut sys).unwrap();
        }
        let ang = sys.node(tip).x.y.atan2(sys.node(tip).x.x);
        (
            (ang - omega * sys.state.t).abs(),
            (sys.joint_reaction(JointId::from_index(0)).0.norm() - f0).abs() / f0,
        )
    };
    let (a1, f1) = run(0.002);
    let (a2, f2) = run(0.001);
    eprintln!("azimuth lag {a1:.3e} -> {a2:.3e}, reaction change {f1:.3e} -> {f2:.3e}");
    let wh: f64 = omega * 0.002;
    assert!(a1 < wh * wh && f1 < wh * wh);
    assert!(
        (a1 / a2) > 3.0 && (a1 / a2) < 5.0,
        "azimuth error ratio {}",
        a1 / a2
    );
}

/// The per-point hook (`Beam::set_line_load`) on the cantilever of
/// `line_load_reaction_and_tip_deflection` (L = 2, EI = 1e4, 4 order-4 elements):
/// - a uniform fixed load q = 1 N/m in z set point by point: tip deflection q L^4 / (8 EI) =
///   4e-4 m (Euler-Bernoulli) to 1e-5, the same as the built-in uniform `Force::LineLoad`;
/// - a uniform distributed moment m = 1 N m/m about y: bending moment m (L - s), tip rotation
///   m L^2 / (2 EI) = 2e-4 rad about y and tip deflection -m L^3 / (3 EI) = -2.667e-4 m;
/// - a follower load (along the deformed section's third axis, read from the hook's frame) of the
///   same small size gives the fixed-load deflection to the geometric nonlinearity
///   (w/L)^2 ~ 4e-8.
///
/// The hook visits the points in the order of `load_points` and the stored loads read back.
#[test]
fn line_load_hook_cantilever_closed_forms() {
    use hhc::structure::statics::{solve_static, StaticOptions};
    let (l, ei) = (2.0, 1e4);
    let sec = Section::uncoupled(1e9, 1e9, 1e9, 1e4, ei, ei, 1.0, 1e-3, 1e-3);
    let solve = |f: &dyn Fn(&hhc::structure::beam::LoadPoint) -> V6| {
        let (mut sys, b) = cantilever(l, 4, 4, sec.clone()).unwrap();
        for _ in 0..3 {
            // Re-set the (possibly follower) load at the deformed state and solve again.
            let nodes = sys.nodes.clone();
            sys.beam_mut(b).set_line_load(&nodes, |p| f(p));
            solve_static(&mut sys, &StaticOptions::default()).unwrap();
        }
        let tip = &sys.node(sys.beam(b).tip());
        let rot = (tip.q * tip.q0.inverse()).scaled_axis();
        (tip.displacement(), rot, sys)
    };
    let q = 1.0;
    let (w, _, sys) = solve(&|_| {
        let mut v = V6::zeros();
        v[2] = q;
        v
    });
    let exact = q * l.powi(4) / (8.0 * ei);
    assert!((w.z - exact).abs() < 1e-5 * exact, "{} vs {exact}", w.z);
    // the loads read back in load-point order, and the points lie on the beam in arc length
    let pts = sys.beams[0].load_points(&sys.nodes);
    let loads = sys.beams[0].line_loads();
    assert_eq!(pts.len(), loads.len());
    assert!(loads.iter().all(|v| v[2] == q));
    assert!(pts.windows(2).all(|p| p[1].s_m >= p[0].s_m));
    for p in &pts {
        assert!((p.position_m.x - p.s_m).abs() < 1e-6, "{p:?}");
    }
    let m = 1.0;
    let (w, rot, _) = solve(&|_| {
        let mut v = V6::zeros();
        v[4] = m;
        v
    });
    let th = m * l * l / (2.0 * ei);
    let wz = -m * l.powi(3) / (3.0 * ei);
    assert!((rot.y - th).abs() < 1e-5 * th, "{rot:?} vs {th}");
    assert!((w.z - wz).abs() < 1e-5 * wz.abs(), "{} vs {wz}", w.z);
    let (w, _, _) = solve(&|p| {
        let mut v = V6::zeros();
        v.fixed_rows_mut::<3>(0).copy_from(&(p.frame.column(2) * q));
        v
    });
    // the section's third axis is z for this beam (y hint = y)
    assert!(
        (w.z - exact).abs() < 1e-5 * exact,
        "follower {} vs {exact}",
        w.z
    );
}

/// The hook's section motion on spinning beams, after a time march of 0.1 s (h = 1 ms,
/// generalized-alpha): a beam along the spin axis z (spinning about its own axis: the whole
/// angular velocity is the section's pitch rate, frame column 0 . omega = Omega) and the
/// rotating blade of `rotating_beam` (along x, spun about z). At every load point the angular
/// velocity is Omega z, the velocity is Omega z x position and the frame is the initial one
/// turned by the hub angle Omega t. On the axis the motion is a rigid rotation and all three
/// are exact (measured 3e-13 relative, 2e-12 m/s, 8e-15); the flexible blade carries the
/// integrator's second-order error (the steady-spin start is kept to O((Omega h)^2), see
/// `steady_spin_is_kept_to_second_order`): measured 1.1e-5 relative, 1.1e-5 m/s, 9.4e-6, all
/// below (Omega h)^2 = 6.4e-5 (times Omega L for the velocity).
#[test]
fn line_load_hook_angular_velocity_of_spinning_beams() {
    use hhc::structure::statics::{solve_static, StaticOptions};
    use hhc::structure::{Joint, System};
    use nalgebra::{Matrix3, Rotation3};
    let omega = 8.0;
    let h = 1e-3;
    let axial = || {
        let sec = Section::uncoupled(1e6, 1e6, 1e6, 1.0, 1.0, 1.0, 1.0, 1e-3, 1e-3);
        let mut sys = System::new();
        let hub = sys.add_node(Vector3::zeros(), Matrix3::identity());
        let j = Joint::new(
            &sys,
            hhc::structure::JointKind::driven_revolute(omega),
            None,
            hub,
            Vector3::zeros(),
            Matrix3::identity(),
        )
        .unwrap();
        sys.add_joint(j).unwrap();
        let b = common::uniform_beam([Vector3::zeros(), Vector3::z()], Vector3::x(), 3, 4, sec)
            .root_node(hub);
        sys.add_beam(b).unwrap();
        solve_static(
            &mut sys,
            &StaticOptions {
                spin: Some(Vector3::new(0.0, 0.0, omega)),
                ..Default::default()
            },
        )
        .unwrap();
        sys
    };
    for (name, mut sys) in [
        ("axial", axial()),
        (
            "rotating blade",
            rotating_beam(omega, false, 4.0, 4, 4).unwrap(),
        ),
    ] {
        let bi = sys.beams.len() - 1;
        let p0 = sys.beams[bi].load_points(&sys.nodes);
        let mut int = hhc::structure::integrator::Integrator::new(0.9, h).unwrap();
        int.initialize(&mut sys).unwrap();
        for _ in 0..100 {
            int.step(&mut sys).unwrap();
        }
        let turn = Rotation3::from_axis_angle(&Vector3::z_axis(), omega * sys.state.t).into_inner();
        let (mut ew, mut ev, mut ef) = (0.0f64, 0.0f64, 0.0f64);
        for (p, q0) in sys.beams[bi].load_points(&sys.nodes).iter().zip(&p0) {
            let w = Vector3::new(0.0, 0.0, omega);
            ew = ew.max((p.angular_velocity_rad_s - w).norm() / omega);
            ev = ev.max((p.velocity_m_s - w.cross(&p.position_m)).norm());
            ef = ef.max((p.frame - turn * q0.frame).norm());
            if name == "axial" {
                let pitch_rate = p.frame.column(0).dot(&p.angular_velocity_rad_s);
                assert!((pitch_rate - omega).abs() < 1e-9 * omega, "{pitch_rate}");
            }
        }
        eprintln!(
            "{name}: omega error {ew:.2e}, velocity error {ev:.2e} m/s, frame error {ef:.2e}"
        );
        let tol = if name == "axial" {
            1e-10
        } else {
            (omega * h).powi(2)
        };
        assert!(ew < tol, "{name}: angular velocity error {ew}");
        assert!(ev < tol * omega, "{name}: velocity error {ev}");
        assert!(ef < tol, "{name}: frame error {ef}");
    }
}

/// Loads refreshed per Newton iteration (`Integrator::step_with`) act as the physics they
/// represent. A free uniform beam (m = 2 kg/m, L = 1 m, no joints, no gravity) translating at
/// v0 = 1 m/s under the viscous line load q = -c v (c = 4 N s/m^2) decays as the damped rigid body
/// m dv/dt = -c v: v(t) = v0 exp(-c t / m). Over 1 s (h = 0.01 s, rho_inf = 0.9):
/// - refreshed loads follow the exact decay with generalized-alpha's second-order error: measured
///   6.7e-5 at h = 0.01 and 1.7e-5 at h = 0.005 (ratio 4.00), below (c h / m)^2 = 4e-4;
/// - loads frozen over each step (set from the step's start, `step`) lag by a step: a first-order
///   error, measured 4.0e-2 at h = 0.01 (600 times the refreshed one; asserted > 10 times).
#[test]
fn loads_refreshed_per_iteration_act_as_damping() {
    use hhc::structure::integrator::Integrator;
    use hhc::structure::{StructureError, System};
    let (m, c, v0) = (2.0, 4.0, 1.0);
    let run = |h: f64, refreshed: bool| -> f64 {
        let sec = Section::uncoupled(1e6, 1e6, 1e6, 1e3, 1e3, 1e3, m, 1e-3, 1e-3);
        let mut sys = System::new();
        let b = common::uniform_beam([Vector3::zeros(), Vector3::x()], Vector3::y(), 2, 3, sec);
        let bi = sys.add_beam(b).unwrap();
        for n in &mut sys.nodes {
            n.v[2] = v0;
        }
        let damp = move |sys: &mut System| -> Result<(), StructureError> {
            let nodes = sys.nodes.clone();
            sys.beam_mut(bi).set_line_load(&nodes, |p| {
                let mut q = V6::zeros();
                q.fixed_rows_mut::<3>(0).copy_from(&(-c * p.velocity_m_s));
                q
            });
            Ok(())
        };
        damp(&mut sys).unwrap();
        let mut int = Integrator::new(0.9, h).unwrap();
        int.initialize(&mut sys).unwrap();
        let n = (1.0 / h).round() as usize;
        for _ in 0..n {
            if refreshed {
                int.step_with(&mut sys, &mut |s: &mut System| damp(s))
                    .unwrap();
            } else {
                damp(&mut sys).unwrap();
                int.step(&mut sys).unwrap();
            }
        }
        let exact = v0 * (-c * sys.state.t / m).exp();
        let vz: f64 = sys.nodes.iter().map(|n| n.v[2]).sum::<f64>() / sys.nodes.len() as f64;
        (vz - exact).abs() / exact
    };
    let (e1, e2) = (run(0.01, true), run(0.005, true));
    let frozen = run(0.01, false);
    eprintln!("refreshed: error {e1:.3e} (h = 0.01), {e2:.3e} (h = 0.005), ratio {:.2}; frozen {frozen:.3e}", e1 / e2);
    assert!(e1 < (c * 0.01 / m).powi(2), "refreshed error {e1}");
    assert!(e1 / e2 > 3.0 && e1 / e2 < 5.0, "order: ratio {}", e1 / e2);
    assert!(frozen > 10.0 * e1, "frozen {frozen} vs refreshed {e1}");
}
