//! Analytic derivatives against central finite differences (the finite-difference tangent is
//! only a test oracle): constraint Jacobians and multiplier Hessians of every joint kind, and the
//! spring-damper / revolute-spring / follower-load tangents.

use hhc::structure::assembly::{constraint_outputs, element_outputs};
use hhc::structure::{DamperLaw, Force, Joint, JointKind, NodeId, System, TimeFn};

const N0: NodeId = NodeId::from_index(0);
const N1: NodeId = NodeId::from_index(1);
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// Two nodes in general orientations, moved and rotated away from their reference, with velocities.
fn two_nodes() -> System {
    let mut sys = System::new();
    let r1 = hhc::structure::rotation::exp(&Vector3::new(0.2, -0.3, 0.1));
    let r2 = hhc::structure::rotation::exp(&Vector3::new(-0.1, 0.4, 0.3));
    sys.add_node(Vector3::new(0.1, 0.2, -0.1), r1);
    sys.add_node(Vector3::new(1.0, 0.3, 0.2), r2);
    sys
}

fn perturb(sys: &System) -> System {
    let mut s = sys.clone();
    let mut d = vec![0.0; 12];
    for (i, v) in d.iter_mut().enumerate() {
        *v = 0.03 * ((i as f64 * 1.3).sin());
    }
    s.apply_increment(&d);
    for (i, n) in s.nodes.iter_mut().enumerate() {
        for c in 0..6 {
            n.v[c] = 0.5 * (((6 * i + c) as f64) * 0.7).cos();
        }
    }
    s
}

fn kinds() -> Vec<JointKind> {
    vec![
        JointKind::Clamp,
        JointKind::Spherical,
        JointKind::Universal,
        JointKind::Revolute {
            stiffness: 0.0,
            damping: 0.0,
            angle: Some(TimeFn::Linear {
                offset: 0.0,
                rate: 2.0,
            }),
        },
        JointKind::Prismatic {
            displacement: Some(TimeFn::Constant(0.05)),
        },
    ]
}

#[test]
fn joint_jacobians_and_hessians_match_finite_differences() {
    for ground in [false, true] {
        for kind in kinds() {
            let mut sys = two_nodes();
            let axes = hhc::structure::rotation::exp(&Vector3::new(0.3, 0.2, -0.5));
            let na = if ground { None } else { Some(N0) };
            let j = Joint::new(
                &sys,
                kind.clone(),
                na,
                N1,
                Vector3::new(0.5, 0.25, 0.05),
                axes,
            )
            .unwrap();
            sys.add_joint(j).unwrap();
            let sys = perturb(&sys);
            let ne = sys.n_constraints();
            let lam: Vec<f64> = (0..ne).map(|i| 1.0 + i as f64).collect();
            let t = 0.3;
            let c = constraint_outputs(&sys, t, &lam);
            let mut jac = DMatrix::<f64>::zeros(ne, 12);
            for &(i, d, v) in &c.jac {
                jac[(i - 12, d)] += v;
            }
            let mut hess = DMatrix::<f64>::zeros(12, 12);
            for &(a, b, v) in &c.hess {
                hess[(a, b)] += v;
            }
            let h = 1e-6;
            for k in 0..12 {
                let mut sp = sys.clone();
                let mut sm = sys.clone();
                let mut d = vec![0.0; 12];
                d[k] = h;
                sp.apply_increment(&d);
                d[k] = -h;
                sm.apply_increment(&d);
                let cp = constraint_outputs(&sp, t, &lam);
                let cm = constraint_outputs(&sm, t, &lam);
                for i in 0..ne {
                    let fd: f64 = (cp.phi[i] - cm.phi[i]) / (2.0 * h);
                    assert!(
                        (fd - jac[(i, k)]).abs() < 1e-8,
                        "{kind:?} ground {ground}: dPhi_{i}/dq_{k} {fd} vs {}",
                        jac[(i, k)]
                    );
                }
                // d(B^T lambda)/dq
                let gen = |cc: &hhc::structure::contrib::ConstraintOut| {
                    let mut g = DVector::zeros(12);
                    for &(i, d, v) in &cc.jac {
                        g[d] += v * lam[i - 12];
                    }
                    g
                };
                let col = (gen(&cp) - gen(&cm)) / (2.0 * h);
                assert!(
                    (col - hess.column(k)).norm() < 1e-7,
                    "{kind:?} ground {ground}: Hessian column {k}"
                );
            }
        }
    }
}

#[test]
fn force_element_tangents_match_finite_differences() {
    let mut sys = two_nodes();
    sys.add_force(Force::SpringDamper {
        node_a: Some(N0),
        offset_a: Vector3::new(0.1, -0.2, 0.05),
        node_b: N1,
        offset_b: Vector3::new(-0.1, 0.1, 0.2),
        k: 300.0,
        length0: Some(0.7),
        preload: 5.0,
        damper: DamperLaw::Power {
            c: 20.0,
            n: 0.7,
            v_eps: 1e-3,
        },
    })
    .unwrap();
    sys.add_force(Force::PointLoad {
        node: N1,
        force: Vector3::new(1.0, 2.0, -3.0),
        moment: Vector3::new(0.5, 0.0, 1.0),
        follower: true,
        scale: TimeFn::Constant(1.0),
    })
    .unwrap();
    let j = Joint::new(
        &sys,
        JointKind::Revolute {
            stiffness: 40.0,
            damping: 3.0,
            angle: None,
        },
        Some(N0),
        N1,
        Vector3::new(0.5, 0.2, 0.0),
        Matrix3::identity(),
    )
    .unwrap();
    sys.add_joint(j).unwrap();
    let sys = perturb(&sys);
    let assemble = |s: &System| {
        let mut f = DVector::zeros(12);
        let mut k = DMatrix::zeros(12, 12);
        let mut c = DMatrix::zeros(12, 12);
        for o in element_outputs(s) {
            for (a, &ia) in o.nodes.iter().enumerate() {
                for i in 0..6 {
                    f[6 * ia + i] += o.f[6 * a + i];
                }
                for (b, &ib) in o.nodes.iter().enumerate() {
                    for i in 0..6 {
                        for jj in 0..6 {
                            k[(6 * ia + i, 6 * ib + jj)] += o.k[(6 * a + i, 6 * b + jj)];
                            c[(6 * ia + i, 6 * ib + jj)] += o.c[(6 * a + i, 6 * b + jj)];
                        }
                    }
                }
            }
        }
        (f, k, c)
    };
    let (_, k, c) = assemble(&sys);
    let h = 1e-6;
    let mut worst_k: f64 = 0.0;
    let mut worst_c: f64 = 0.0;
    for q in 0..12 {
        let (mut sp, mut sm) = (sys.clone(), sys.clone());
        let mut d = vec![0.0; 12];
        d[q] = h;
        sp.apply_increment(&d);
        d[q] = -h;
        sm.apply_increment(&d);
        let col = (assemble(&sp).0 - assemble(&sm).0) / (2.0 * h);
        worst_k = worst_k.max((col - k.column(q)).norm() / k.norm());
        let (mut vp, mut vm) = (sys.clone(), sys.clone());
        vp.nodes[q / 6].v[q % 6] += h;
        vm.nodes[q / 6].v[q % 6] -= h;
        let colc = (assemble(&vp).0 - assemble(&vm).0) / (2.0 * h);
        worst_c = worst_c.max((colc - c.column(q)).norm() / c.norm());
    }
    eprintln!("force tangents: relative K error {worst_k:.2e}, C error {worst_c:.2e}");
    // The revolute spring's torque x dg term is left out of the tangent (documented); it bounds
    // the agreement (measured: K 7.6e-3, C 2.4e-10 relative).
    assert!(worst_k < 0.05, "K error {worst_k}");
    assert!(worst_c < 0.05, "C error {worst_c}");
}
