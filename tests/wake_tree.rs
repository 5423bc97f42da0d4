//! The treecode on marched UH-60A wakes: error against the direct f64 sum for tolerances 1e-3,
//! 1e-4 and 1e-5 (max-norm over the largest velocity component), and a `FreeWake` marched with
//! the treecode evaluator against one marched with the direct sum.

mod common;
use hhc::aero::wake::{verify, Evaluator, FreeWake};
use hhc::compute::biot_savart::tree;
use hhc::compute::biot_savart::Points;
use hhc::compute::Backend;

use hhc::compute::biot_savart::tree::max_norm_rel_error as rel_err;

/// The prescribed hover wake of the benchmarks (6000 segments, its nodes as targets): the error
/// meets each tolerance in {1e-3, 1e-4, 1e-5} against the f64 direct sum (was a treecode unit test
/// before the treecode moved under `compute`, which knows no wake).
#[test]
fn treecode_meets_tolerance_on_the_prescribed_hover_wake() {
    use hhc::compute::biot_savart::{induce_f64, CoreModel};
    let (seg, pts) = hhc::aero::wake::prescribed::hover_wake(6000);
    let v = induce_f64(&seg, &pts, CoreModel::Vatistas);
    let d: Vec<[f64; 3]> = (0..pts.len()).map(|i| [v.u[i], v.v[i], v.w[i]]).collect();
    for tol in [1e-3, 1e-4, 1e-5] {
        let t = tree::Tree::build(&seg, tree::Params::for_tolerance(tol));
        let v = t.induce(&pts, CoreModel::Vatistas);
        let e = rel_err(&v, &d);
        eprintln!("hover wake: tol {tol:e}: error {e:.2e}, {:?}", t.stats());
        assert!(t.stats().proxy_cells > 0);
        assert!(e <= tol, "hover wake tol {tol}: error {e}");
    }
}

/// A marched wake (10 deg steps, 10 trailers, 3 revolutions): wake nodes as targets.
#[test]
fn treecode_meets_tolerance_on_a_marched_wake() {
    let m = verify::uh60a().unwrap();
    let opts = common::wake_opts(10, 3.0, 10.0);
    let mut w = FreeWake::new(&m, &opts, Evaluator::Direct(Backend::Cpu)).unwrap();
    w.run_revs(3.0, |_| {}).unwrap();
    let seg = w.current_segments();
    let mut pts = Points::default();
    for p in &w.lattice().pos {
        pts.push(*p);
    }
    let d = Evaluator::DirectF64
        .induce(&seg, &pts, w.core_model())
        .unwrap();
    for tol in [1e-3, 1e-4, 1e-5] {
        let v = tree::induce(&seg, &pts, w.core_model(), tol);
        let e = rel_err(&v, &d);
        eprintln!("{} segments, tol {tol:e}: error {e:.2e}", seg.len());
        assert!(e <= tol, "tol {tol}: {e}");
    }
    // Without the core bound (`velocity = "tree-unbounded"`): no guarantee on the core part,
    // measured within the tolerance on this marched wake (and faster on thick-core wakes).
    let v = tree::induce_unbounded(&seg, &pts, w.core_model(), 1e-4);
    let e = rel_err(&v, &d);
    eprintln!("unbounded, tol 1e-4: error {e:.2e}");
    assert!(e <= 1e-4, "unbounded: {e}");
    let via = Evaluator::TreeUnbounded { tol: 1e-4 }
        .induce(&seg, &pts, w.core_model())
        .unwrap();
    assert_eq!(via, v);
    // Checked (`velocity = "tree-checked"`): the sampled error is within the tolerance, so the
    // unbounded evaluation is returned as it is.
    let c = tree::induce_checked(&seg, &pts, w.core_model(), 1e-4);
    eprintln!("checked: sampled error {:.2e}", c.sampled_error);
    assert!(
        !c.fell_back && c.sampled_error <= 1e-4,
        "{}",
        c.sampled_error
    );
    assert_eq!(c.velocity, v);
    let via = Evaluator::TreeChecked { tol: 1e-4 }
        .induce(&seg, &pts, w.core_model())
        .unwrap();
    assert_eq!(via, v);
}

/// `[wake] velocity = "tree-unbounded"` selects the treecode without its core bound,
/// `"tree-checked"` the one checked at sample points.
#[test]
fn tree_unbounded_is_a_velocity_option() {
    use hhc::model::rotor::WakeVelocity;
    for (name, v, e) in [
        (
            "tree-unbounded",
            WakeVelocity::TreeUnbounded,
            Evaluator::TreeUnbounded { tol: 1e-3 },
        ),
        (
            "tree-checked",
            WakeVelocity::TreeChecked,
            Evaluator::TreeChecked { tol: 1e-3 },
        ),
    ] {
        let mut text = verify::UH60A_HOVER.to_string();
        text.push_str(&format!(
            "\n[wake]\nvelocity = \"{name}\"\ntree_tolerance = 1e-3\n"
        ));
        let m: hhc::model::rotor::RotorModel = hhc::model::parse_toml(&text, "t.toml").unwrap();
        assert_eq!(m.wake.numerics.evaluator.velocity(), v);
        assert_eq!(hhc::aero::wake::coupled::evaluator_of(&m, Backend::Cpu), e);
    }
}

/// Marching with the treecode (tolerance 1e-5) follows the direct-sum wake: after half a
/// revolution the nodes agree to 1e-4 R (the coarse hover wake is chaotic only after about one
/// revolution, see tests/wake_hover.rs).
#[test]
fn free_wake_marches_with_the_treecode() {
    let m = verify::uh60a().unwrap();
    let opts = common::wake_opts(6, 1.0, 15.0);
    let mut a = FreeWake::new(&m, &opts, Evaluator::Direct(Backend::Cpu)).unwrap();
    let mut b = FreeWake::new(&m, &opts, Evaluator::Tree { tol: 1e-5 }).unwrap();
    a.run_revs(0.5, |_| {}).unwrap();
    b.run_revs(0.5, |_| {}).unwrap();
    let big_r = m.radius_m;
    let worst = a
        .lattice()
        .pos
        .iter()
        .zip(&b.lattice().pos)
        .map(|(p, q)| {
            ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
        })
        .fold(0.0f64, f64::max);
    eprintln!("max node distance after 0.5 rev: {:.2e} R", worst / big_r);
    assert!(worst <= 1e-4 * big_r, "{worst}");
}
