//! The CMS super-element inside the multibody solver (issue [cms], "super-element for the
//! multibody solver"): physics against physics.
//!
//! The full-order model is the multibody solver's own cantilever (a geometrically exact beam,
//! linearized about its reference: M, K of 6 DOF per node, global axes, small rotations, which is
//! the super-element's convention); it is reduced by Craig-Bampton (`hhc::cms::reduce`) and
//! mounted back as a super-element. Then:
//! - modal analysis of the super-element alone, boundary clamped by a clamp joint, gives the
//!   reduced model's clamped-interface frequencies (to 1e-8), and with the boundary free the
//!   reduced model's free frequencies (what `hhc cms reduce` writes to freqs.csv; to 1e-6);
//! - a rigid body and a structure beam ("mast") on the super-element "fuselage" (boundary: root
//!   and tip; root clamped) reproduce the first frequencies of the same system assembled fully in
//!   the structure solver within the reduction's error (1e-4, the issue's accuracy for the first
//!   6 modes with 12 fixed-interface modes);
//! - statics: a tip force gives the full-order static flexibility (Guyan exactness, 1e-8);
//! - time integration: undamped energy conserved (rho_inf = 1) and the modal damping ratio
//!   recovered by the modal analysis (1e-6) and from a free decay (log decrement, 1 %).

mod common;

use hhc::cms::superelement::SuperElement;
use hhc::cms::{reduce, Csc, EigenOptions, Method};
use hhc::structure::integrator::Integrator;
use hhc::structure::modal::{linearize, modes};
use hhc::structure::statics::{solve_static, StaticOptions};
use hhc::structure::superelement::strain_energy;
use hhc::structure::{Force, JointId, NodeId, RigidBody, Section, System, TimeFn};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use std::f64::consts::PI;

const L: f64 = 3.0;

/// The reduction's two boundary nodes (root, tip) tied to multibody nodes 0 and 1 with their
/// offsets (m).
const END_TIES: [(NodeId, [f64; 3]); 2] = [
    (NodeId::from_index(0), [0.0; 3]),
    (NodeId::from_index(1), [L, 0.0, 0.0]),
];

/// A system of the beam's end nodes (0 and L on x) carrying the super-element `se`, clamped at
/// the root; returns it and the tip node.
fn clamped_on_end_nodes(se: SuperElement) -> (System, NodeId) {
    let mut sys = System::new();
    let a = sys.add_node(Vector3::zeros(), Matrix3::identity());
    let b = sys.add_node(Vector3::new(L, 0.0, 0.0), Matrix3::identity());
    sys.add_superelement(se).unwrap();
    clamp(&mut sys, a);
    (sys, b)
}

fn section() -> Section {
    Section::uncoupled(1e8, 4e7, 4e7, 1e5, 2e5, 5e5, 10.0, 0.01, 0.02)
}

fn beam(sys: &mut System, root: Option<NodeId>) -> (Vec<NodeId>, NodeId) {
    let ends = [Vector3::zeros(), Vector3::new(L, 0.0, 0.0)];
    let mut b = common::uniform_beam(ends, Vector3::y(), 4, 4, section());
    if let Some(r) = root {
        b = b.root_node(r);
    }
    let i = sys.add_beam(b).unwrap();
    (sys.beam(i).nodes.clone(), sys.beam(i).tip())
}

fn to_csc(a: &DMatrix<f64>) -> Csc {
    let n = a.nrows();
    let mut t = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let v = 0.5 * (a[(i, j)] + a[(j, i)]);
            if v != 0.0 {
                t.push((i, j, v));
            }
        }
    }
    Csc::from_triplets(n, &t).unwrap()
}

/// Full-order (free) M and K of the cantilever beam and its root and tip node indices.
fn full_order() -> (DMatrix<f64>, DMatrix<f64>, NodeId, NodeId) {
    let mut sys = System::new();
    let (nodes, tip) = beam(&mut sys, None);
    let lin = linearize(&sys, None);
    for a in [&lin.m, &lin.k] {
        let asym = (a - a.transpose()).amax() / a.amax();
        assert!(asym < 1e-10, "linearized beam matrix asymmetric: {asym:e}");
    }
    (lin.m, lin.k, nodes[0], tip)
}

fn cb(boundary_nodes: &[NodeId], n_modes: usize) -> hhc::cms::Reduction {
    let (m, k, _, _) = full_order();
    let boundary: Vec<usize> = boundary_nodes
        .iter()
        .flat_map(|&n| 6 * n.index()..6 * n.index() + 6)
        .collect();
    reduce(
        &to_csc(&k),
        &to_csc(&m),
        &boundary,
        Method::CraigBampton,
        n_modes,
        &EigenOptions::new(n_modes),
    )
    .unwrap()
}

fn clamp(sys: &mut System, node: NodeId) {
    sys.clamp_to_ground(node).unwrap();
}

fn freqs(sys: &System, n: usize) -> Vec<f64> {
    let lin = linearize(sys, None);
    modes(sys, &lin, n, None)
        .unwrap()
        .iter()
        .map(|m| m.frequency_hz)
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn clamped_and_free_superelement_reproduce_reduced_model() {
    let (_, _, root, _) = full_order();
    let red = cb(&[root], 10);
    let se = SuperElement::from_reduction(&red, &[(NodeId::from_index(0), [0.0; 3])], &[]).unwrap();
    let interior = se.interior_frequencies_hz.clone();
    // clamped boundary
    let mut sys = System::new();
    let n0 = sys.add_node(Vector3::zeros(), Matrix3::identity());
    sys.add_superelement(se.clone()).unwrap();
    clamp(&mut sys, n0);
    assert_eq!(sys.n_unknowns(), 6 + 6 + 10);
    let f = freqs(&sys, 10);
    assert_eq!(f.len(), 10);
    for (i, (a, b)) in f.iter().zip(&interior).enumerate() {
        assert!(rel(*a, *b) < 1e-8, "clamped mode {i}: {a} vs {b} Hz");
    }
    // the full-order clamped cantilever: the reduced model's lowest modes are accurate
    let mut full = System::new();
    let (nodes, _) = beam(&mut full, None);
    clamp(&mut full, nodes[0]);
    let ff = freqs(&full, 4);
    for i in 0..4 {
        assert!(
            rel(f[i], ff[i]) < 1e-6,
            "mode {i}: {} vs full {}",
            f[i],
            ff[i]
        );
    }
    // free boundary: the reduced model's free modes (as `hhc cms reduce` writes them)
    let mut free = System::new();
    free.add_node(Vector3::zeros(), Matrix3::identity());
    free.add_superelement(se).unwrap();
    // (each rigid-body mode is a double root s = 0 of the first-order form; round-off splits it
    // into one or two near-zero roots)
    let fm = freqs(&free, 18);
    let rm = red.modes_free(12).unwrap();
    let rf: Vec<f64> = rm.lambda.iter().map(|&l| hhc::cms::hz(l)).collect();
    let (rigid, elastic): (Vec<f64>, Vec<f64>) = fm.iter().partition(|&&f| f < 1e-3 * rf[6]);
    assert!((6..=12).contains(&rigid.len()), "near-zero roots {rigid:?}");
    for i in 0..6 {
        assert!(rf[i] < 1e-3 * rf[6], "reduced rigid mode {i}: {} Hz", rf[i]);
        let (a, b) = (elastic[i], rf[6 + i]);
        assert!(rel(a, b) < 1e-6, "free mode {}: {a} vs {b} Hz", 6 + i);
    }
    eprintln!(
        "clamped SE {:?}\nfull {ff:?}\nfree SE {elastic:?}\nreduced free {:?}",
        &f[..4],
        &rf[6..]
    );
}

/// Body with a c.g. offset and a mast beam on the fuselage tip.
fn payload(sys: &mut System, tip: NodeId) {
    sys.add_body(RigidBody {
        node: tip,
        mass: 20.0,
        cg: Vector3::new(0.1, 0.0, 0.2),
        inertia_cg: Matrix3::from_diagonal(&Vector3::new(0.5, 0.8, 0.6)),
    })
    .unwrap();
    let p = sys.node(tip).x0;
    let sec = Section::uncoupled(5e7, 2e7, 2e7, 5e4, 8e4, 8e4, 5.0, 0.005, 0.005);
    let b = common::uniform_beam(
        [p, p + Vector3::new(0.0, 0.0, 1.0)],
        Vector3::y(),
        2,
        3,
        sec,
    )
    .root_node(tip);
    sys.add_beam(b).unwrap();
}

#[test]
fn body_and_beam_on_superelement_fuselage_match_full_model() {
    let (_, _, root, tip) = full_order();
    let red = cb(&[root, tip], 12);
    let se = SuperElement::from_reduction(&red, &END_TIES, &[]).unwrap();
    let (mut sys, b) = clamped_on_end_nodes(se);
    payload(&mut sys, b);
    let f = freqs(&sys, 6);

    let mut full = System::new();
    let (nodes, t) = beam(&mut full, None);
    clamp(&mut full, nodes[0]);
    payload(&mut full, t);
    let ff = freqs(&full, 6);
    eprintln!("fuselage SE {f:?}\nfull {ff:?}");
    for i in 0..6 {
        assert!(
            rel(f[i], ff[i]) < 1e-4,
            "mode {i}: super-element {} vs full {} Hz",
            f[i],
            ff[i]
        );
    }
}

#[test]
fn tip_force_gives_full_order_static_flexibility() {
    let (m, k, root, tip) = full_order();
    let _ = m;
    let red = cb(&[root, tip], 4);
    let se = SuperElement::from_reduction(&red, &END_TIES, &[]).unwrap();
    let (mut sys, b) = clamped_on_end_nodes(se);
    let force = Vector3::new(30.0, -20.0, 50.0);
    let moment = Vector3::new(4.0, 3.0, -2.0);
    sys.add_force(Force::PointLoad {
        node: b,
        force,
        moment,
        follower: false,
        scale: TimeFn::Constant(1.0),
    })
    .unwrap();
    solve_static(&mut sys, &StaticOptions::default()).unwrap();
    // full-order linear flexibility with the root fixed
    let n = k.nrows();
    let free: Vec<usize> = (0..n).filter(|&d| d / 6 != root.index()).collect();
    let kf = DMatrix::from_fn(free.len(), free.len(), |i, j| k[(free[i], free[j])]);
    let mut rhs = DVector::zeros(free.len());
    for c in 0..3 {
        let i = free.iter().position(|&d| d == 6 * tip.index() + c).unwrap();
        rhs[i] = force[c];
        rhs[i + 3] = moment[c];
    }
    let u = kf.lu().solve(&rhs).unwrap();
    let it = free.iter().position(|&d| d == 6 * tip.index()).unwrap();
    let node = sys.node(b);
    let theta = hhc::structure::rotation::log_quat(&(node.q * node.q0.inverse()));
    let got: Vec<f64> = node
        .displacement()
        .iter()
        .chain(theta.iter())
        .copied()
        .collect();
    let umax = u.rows(it, 6).amax();
    for c in 0..6 {
        assert!(
            (got[c] - u[it + c]).abs() < 1e-8 * umax,
            "tip DOF {c}: {} vs full order {}",
            got[c],
            u[it + c]
        );
    }
    // the clamp's reaction balances the load
    let (fr, _) = sys.joint_reaction(JointId::from_index(0));
    assert!((fr + force).norm() < 1e-8 * force.norm(), "reaction {fr}");
}

#[test]
fn gravity_on_superelement_is_carried_by_the_clamp() {
    // the weight of the 3 m, 10 kg/m cantilever (30 kg) and the moment about the root
    // (m g L / 2) reach the clamp
    let (_, _, root, tip) = full_order();
    let red = cb(&[root, tip], 4);
    let se = SuperElement::from_reduction(&red, &END_TIES, &[]).unwrap();
    assert!(rel(se.rigid_translation_mass(2), 30.0) < 1e-10);
    let (mut sys, _) = clamped_on_end_nodes(se);
    sys.gravity = Vector3::new(0.0, 0.0, -9.81);
    solve_static(&mut sys, &StaticOptions::default()).unwrap();
    let (fr, mr) = sys.joint_reaction(JointId::from_index(0));
    let w = 30.0 * 9.81;
    assert!(
        (fr - Vector3::new(0.0, 0.0, w)).norm() < 1e-8 * w,
        "reaction {fr}"
    );
    // weight at L/2 along x, pointing -z: moment (L/2 x) x (-w z) = +w L/2 y, balanced
    let m_expected = Vector3::new(0.0, -w * L / 2.0, 0.0);
    assert!((mr - m_expected).norm() < 1e-6 * w * L, "moment {mr}");
}

/// Single-tie cantilever super-element, root clamped, with modal damping `zeta`.
fn cantilever_se(zeta: &[f64]) -> (System, SuperElement) {
    let (_, _, root, _) = full_order();
    let red = cb(&[root], 6);
    let se =
        SuperElement::from_reduction(&red, &[(NodeId::from_index(0), [0.0; 3])], zeta).unwrap();
    let mut sys = System::new();
    let a = sys.add_node(Vector3::zeros(), Matrix3::identity());
    sys.add_superelement(se.clone()).unwrap();
    clamp(&mut sys, a);
    (sys, se)
}

#[test]
fn undamped_energy_is_conserved_and_modal_damping_recovered() {
    // undamped: a tip (two-tie) model released from a tip velocity
    let (_, _, root, tip) = full_order();
    let red = cb(&[root, tip], 6);
    let se = SuperElement::from_reduction(&red, &END_TIES, &[]).unwrap();
    let f1 = se.interior_frequencies_hz[0];
    let (mut sys, b) = clamped_on_end_nodes(se);
    sys.node_mut(b).v[2] = 0.01;
    sys.node_mut(b).v[1] = 0.005;
    let mut int = Integrator::new(1.0, 1.0 / (40.0 * f1)).unwrap();
    int.initialize(&mut sys).unwrap();
    let e0 = sys.kinetic_energy() + strain_energy(&sys);
    let mut emax: f64 = 0.0;
    for _ in 0..200 {
        int.step(&mut sys).unwrap();
        let e = sys.kinetic_energy() + strain_energy(&sys);
        emax = emax.max((e - e0).abs() / e0);
    }
    assert!(e0 > 0.0);
    eprintln!("undamped energy drift {emax:e}");
    assert!(emax < 1e-6, "energy drift {emax:e}");

    // damped: modal analysis gives zeta for every clamped mode
    let zeta = 0.02;
    let (sys, se) = cantilever_se(&[zeta]);
    let lin = linearize(&sys, None);
    let ms = modes(&sys, &lin, 6, None).unwrap();
    for (i, m) in ms.iter().enumerate() {
        assert!(
            (m.damping_ratio - zeta).abs() < 1e-6,
            "mode {i}: zeta {}",
            m.damping_ratio
        );
        assert!(rel(m.frequency_hz, se.interior_frequencies_hz[i]) < 1e-8);
    }

    // free decay of the first mode: log decrement
    let (mut sys, se) = cantilever_se(&[zeta]);
    let nm = se.n_modal;
    let nb = se.n_boundary;
    let mmm = se.mass.view((nb, nb), (nm, nm)).clone_owned();
    let kmm = se.stiffness.view((nb, nb), (nm, nm)).clone_owned();
    // first clamped mode of the modal block (generalized eigenproblem via Cholesky)
    let l = mmm.clone().cholesky().unwrap().l();
    let li = l.try_inverse().unwrap();
    let eig = (&li * &kmm * li.transpose()).symmetric_eigen();
    let i1 = (0..nm)
        .min_by(|&x, &y| eig.eigenvalues[x].total_cmp(&eig.eigenvalues[y]))
        .unwrap();
    let psi = li.transpose() * eig.eigenvectors.column(i1);
    let w1 = eig.eigenvalues[i1].sqrt();
    assert!(rel(w1 / (2.0 * PI), se.interior_frequencies_hz[0]) < 1e-10);
    let amp = 1e-3 / psi.amax();
    sys.superelements[0].eta = (&psi * amp).as_slice().to_vec();
    let proj = &mmm * &psi;
    let mut int = Integrator::new(1.0, 2.0 * PI / w1 / 60.0).unwrap();
    int.initialize(&mut sys).unwrap();
    let mut hist = vec![DVector::from_column_slice(&sys.superelements[0].eta).dot(&proj)];
    for _ in 0..(6 * 60) {
        int.step(&mut sys).unwrap();
        hist.push(DVector::from_column_slice(&sys.superelements[0].eta).dot(&proj));
    }
    // peaks by parabolic interpolation
    let mut peaks = Vec::new();
    for i in 1..hist.len() - 1 {
        let (y0, y1, y2) = (hist[i - 1], hist[i], hist[i + 1]);
        if y1 > y0 && y1 >= y2 {
            let d = 0.5 * (y0 - y2) / (y0 - 2.0 * y1 + y2);
            peaks.push(y1 - 0.25 * (y0 - y2) * d);
        }
    }
    assert!(peaks.len() >= 4, "{} peaks", peaks.len());
    let n = peaks.len() - 1;
    let delta = (peaks[0] / peaks[n]).ln() / n as f64;
    let z = delta / (4.0 * PI * PI + delta * delta).sqrt();
    eprintln!("log-decrement damping ratio {z} ({} peaks)", peaks.len());
    assert!(
        rel(z, zeta) < 0.01,
        "log-decrement damping ratio {z} vs {zeta}"
    );
}

#[test]
fn bad_superelement_ties_are_rejected() {
    let (_, _, root, _) = full_order();
    let red = cb(&[root], 4);
    let mut sys = System::new();
    sys.add_node(Vector3::new(1.0, 0.0, 0.0), Matrix3::identity());
    // position mismatch
    let se = SuperElement::from_reduction(&red, &[(NodeId::from_index(0), [0.0; 3])], &[]).unwrap();
    let e = sys.add_superelement(se).unwrap_err().to_string();
    assert!(e.contains("tie 0"), "{e}");
    // missing node
    let se = SuperElement::from_reduction(&red, &[(NodeId::from_index(3), [0.0; 3])], &[]).unwrap();
    assert!(sys.add_superelement(se).is_err());
    // wrong matrix size
    let mut se =
        SuperElement::from_reduction(&red, &[(NodeId::from_index(0), [1.0, 0.0, 0.0])], &[])
            .unwrap();
    se.damping = DMatrix::zeros(3, 3);
    let e = sys.add_superelement(se).unwrap_err().to_string();
    assert!(e.contains("damping"), "{e}");
    assert!(sys.superelements.is_empty());
}

#[test]
fn toml_superelement_entry_reads_a_reduced_model_folder() {
    use hhc::structure::model_toml::ModelFile;
    let (_, _, root, _) = full_order();
    let red = cb(&[root], 6);
    let dir = tempfile::tempdir().unwrap();
    let sub = dir.path().join("fuselage");
    std::fs::create_dir(&sub).unwrap();
    hhc::io::mtx::write_dense(&sub.join("M.mtx"), &red.mass, "reduced M").unwrap();
    hhc::io::mtx::write_dense(&sub.join("K.mtx"), &red.stiffness, "reduced K").unwrap();
    let text = r#"
[[node]]
name = "base"
position = [0.0, 0.0, 0.0]

[[joint]]
name = "fix"
type = "clamp"
node_b = "base"

[[superelement]]
name = "fuselage"
dir = "fuselage"
nodes = ["base"]
damping_ratio = [0.03]
"#;
    let m = ModelFile::parse(text, "model.toml").unwrap();
    let (sys, _) = m.build_in(dir.path()).unwrap();
    assert_eq!(sys.superelements.len(), 1);
    let se =
        SuperElement::from_reduction(&red, &[(NodeId::from_index(0), [0.0; 3])], &[0.03]).unwrap();
    let lin = linearize(&sys, None);
    let ms = modes(&sys, &lin, 4, None).unwrap();
    for (i, md) in ms.iter().enumerate() {
        assert!(rel(md.frequency_hz, se.interior_frequencies_hz[i]) < 1e-8);
        assert!((md.damping_ratio - 0.03).abs() < 1e-6);
    }
    // a missing folder and a wrong tie count are input errors naming the entry
    let e = m.build_in(&dir.path().join("nope")).unwrap_err().0;
    assert!(e.contains("superelement 'fuselage'"), "{e}");
    let bad = text.replace("nodes = [\"base\"]", "nodes = [\"base\", \"base\"]");
    let e = ModelFile::parse(&bad, "m")
        .unwrap()
        .build_in(dir.path())
        .unwrap_err()
        .0;
    assert!(e.contains("superelement 'fuselage'"), "{e}");
}
