//! Biot-Savart kernels against analytic answers: the infinite line vortex, the vortex ring's axis
//! velocity (with its O(N^-2) polygon convergence), each core law across h/r_c in [0, 10], and the
//! f32 CPU kernel against the f64 reference.

mod common;

use hhc::compute::biot_savart::verify::{filament, ring, ring_axis_velocity};
use hhc::compute::biot_savart::{cpu_f32, induce_f64, CoreModel, Points, Segments};
use std::f64::consts::PI;

fn one_point(p: [f64; 3]) -> Points<f64> {
    let mut pts = Points::default();
    pts.push(p);
    pts
}

/// A long straight filament gives Gamma/(2 pi h) outside the core (Batchelor 1967, sec. 2.6).
#[test]
fn straight_filament_matches_line_vortex() {
    let gamma = 3.0;
    let seg = filament(4000, 2000.0, gamma, 0.0);
    for &h in &[0.05, 0.3, 1.0, 4.0] {
        let v = induce_f64(&seg, &one_point([0.3, 0.0, h]), CoreModel::None);
        let exact = gamma / (2.0 * PI * h);
        // Finite length: factor L/sqrt(L^2+h^2) ~ 1 - h^2/(2 L^2) < 2e-6.
        assert!(
            ((-v.v[0]) / exact - 1.0).abs() < 3e-6,
            "h = {h}: {}",
            -v.v[0] / exact
        );
        assert!(v.u[0].abs() < 1e-12 * exact && v.w[0].abs() < 1e-12 * exact);
    }
}

/// Ring axis velocity converges to the closed form at second order in the segment count.
#[test]
fn ring_axis_converges_second_order() {
    let (r, gamma, z) = (1.0, 1.0, 0.4);
    let exact = ring_axis_velocity(gamma, r, z);
    let mut errs = Vec::new();
    for &n in &[16usize, 32, 64, 128, 256] {
        let v = induce_f64(
            &ring(n, r, gamma, 0.0),
            &one_point([0.0, 0.0, z]),
            CoreModel::None,
        );
        errs.push((v.w[0] - exact).abs() / exact);
    }
    for k in 1..errs.len() {
        let order = (errs[k - 1] / errs[k]).log2();
        assert!(
            (order - 2.0).abs() < 0.05,
            "observed order {order} (errors {errs:?})"
        );
    }
    assert!(errs[4] < 1e-3, "{errs:?}");
}

/// Each core law: the velocity at distance h from a long filament is Gamma/(2 pi h) K(h), with K
/// the law's closed form, for h/r_c from 0 to 10.
#[test]
fn core_laws_follow_their_formulas() {
    let (gamma, rc) = (2.0, 0.1);
    let seg = filament(2000, 1000.0, gamma, rc);
    for core in [
        CoreModel::Vatistas,
        CoreModel::LambOseen,
        CoreModel::Rankine,
    ] {
        for k in 1..=50 {
            let h = rc * k as f64 / 5.0;
            let v = induce_f64(&seg, &one_point([0.0, 0.0, h]), core);
            let x = h / rc;
            let kf = match core {
                CoreModel::Vatistas => x * x / (1.0 + x.powi(4)).sqrt(),
                CoreModel::LambOseen => 1.0 - (-1.25643 * x * x).exp(),
                CoreModel::Rankine => (x * x).min(1.0),
                CoreModel::None => 1.0,
            };
            let expect = gamma / (2.0 * PI * h) * kf;
            assert!(
                (-v.v[0] - expect).abs() <= 1e-5 * expect.abs() + 1e-12,
                "{core:?} h/rc = {x}: {} vs {expect}",
                -v.v[0]
            );
        }
        // On the axis: zero for every regularized law.
        let v = induce_f64(&seg, &one_point([0.0, 0.0, 0.0]), core);
        assert_eq!((v.u[0], v.v[0], v.w[0]), (0.0, 0.0, 0.0));
    }
    // The f32 kernel follows the same laws, at the axis and across the core.
    let s32 = seg.to_f32();
    for core in [
        CoreModel::Vatistas,
        CoreModel::LambOseen,
        CoreModel::Rankine,
        CoreModel::None,
    ] {
        let mut pts = Points::default();
        for k in 0..=50 {
            pts.push([0.0, 0.0, rc * k as f64 / 5.0]);
        }
        let v64 = induce_f64(&seg, &pts, core);
        let v32 = cpu_f32::induce(&s32, &pts.to_f32(), core);
        for i in 0..pts.len() {
            let d = (v32.v[i] as f64 - v64.v[i]).abs();
            assert!(
                d <= 1e-4 * v64.v[i].abs().max(1e-3),
                "{core:?} point {i}: {} vs {}",
                v32.v[i],
                v64.v[i]
            );
            assert!(v32.v[i].is_finite());
        }
    }
}

/// f32 CPU kernel against the f64 reference: max|dv| / max|v| <= 1e-4, every core law, sizes that
/// are not multiples of the block size.
#[test]
fn f32_kernel_matches_f64_reference() {
    for &(ns, np) in &[(1usize, 1usize), (7, 17), (129, 33), (500, 301)] {
        let (s, p) = common::random_geometry(ns, np, (ns * 1000 + np) as u64);
        for core in [
            CoreModel::Vatistas,
            CoreModel::LambOseen,
            CoreModel::Rankine,
        ] {
            let v64 = induce_f64(&s, &p, core);
            let v32 = cpu_f32::induce(&s.to_f32(), &p.to_f32(), core).to_f64();
            let e = common::rel_max_diff(&[&v32.u, &v32.v, &v32.w], &[&v64.u, &v64.v, &v64.w]);
            assert!(e <= 1e-4, "{core:?} {ns}x{np}: {e}");
        }
    }
}

/// Empty inputs are valid and give an empty (or zero) answer.
#[test]
fn empty_inputs() {
    let (s, p) = common::random_geometry(10, 10, 1);
    let none = Segments::<f64>::default();
    let v = cpu_f32::induce(&none.to_f32(), &p.to_f32(), CoreModel::Vatistas);
    assert_eq!(v.len(), 10);
    assert!(v.u.iter().chain(&v.v).chain(&v.w).all(|&x| x == 0.0));
    let v = cpu_f32::induce(&s.to_f32(), &Points::default(), CoreModel::Vatistas);
    assert!(v.is_empty());
    assert!(induce_f64(&s, &Points::default(), CoreModel::Vatistas).is_empty());
}

/// Superposition: the velocity of a closed ring is the sum of the velocities of its halves, and
/// reversing every segment flips the velocity (antisymmetry in Gamma's sense).
#[test]
fn superposition_and_reversal() {
    let full = ring(64, 1.0, 1.0, 0.01);
    let mut first = Segments::default();
    let mut second = Segments::default();
    let mut reversed = Segments::default();
    for j in 0..full.len() {
        let a = [full.x1[j], full.y1[j], full.z1[j]];
        let b = [full.x2[j], full.y2[j], full.z2[j]];
        if j < 32 {
            first.push(a, b, 1.0, 0.01)
        } else {
            second.push(a, b, 1.0, 0.01)
        }
        reversed.push(b, a, 1.0, 0.01);
    }
    let p = one_point([0.3, -0.2, 0.25]);
    let v = induce_f64(&full, &p, CoreModel::Vatistas);
    let v1 = induce_f64(&first, &p, CoreModel::Vatistas);
    let v2 = induce_f64(&second, &p, CoreModel::Vatistas);
    let vr = induce_f64(&reversed, &p, CoreModel::Vatistas);
    for (a, (b, (c, d))) in [v.u[0], v.v[0], v.w[0]].iter().zip(
        [v1.u[0], v1.v[0], v1.w[0]].iter().zip(
            [v2.u[0], v2.v[0], v2.w[0]]
                .iter()
                .zip([vr.u[0], vr.v[0], vr.w[0]]),
        ),
    ) {
        assert!((a - (b + c)).abs() < 1e-14);
        assert!((a + d).abs() < 1e-14);
    }
}

/// Points at segment end points (shared nodes of a filament) and on the line get nothing from
/// that segment in every kernel, for every core law including the singular one: the f32 kernels
/// must not turn the rounding residue of r0 x r1 there into a huge velocity.
#[test]
fn end_points_and_line_points_get_nothing() {
    let mut seg = Segments::default();
    let nodes = [
        [0.1f64, 0.2, 0.3],
        [0.7, -0.4, 0.9],
        [1.3, 0.5, 1.1],
        [2.0, 0.1, 0.4],
    ];
    for k in 0..3 {
        seg.push(nodes[k], nodes[k + 1], 1.7, 0.0);
    }
    let mut pts = Points::default();
    for n in &nodes {
        pts.push(*n);
    }
    // Midpoint of the first segment and a point on its line beyond b.
    pts.push([0.4, -0.1, 0.6]);
    pts.push([1.3, -1.0, 1.5]);
    for core in [
        CoreModel::None,
        CoreModel::Vatistas,
        CoreModel::Rankine,
        CoreModel::LambOseen,
    ] {
        let v64 = induce_f64(&seg, &pts, core);
        let v32 = cpu_f32::induce(&seg.to_f32(), &pts.to_f32(), core).to_f64();
        let scale = v64
            .u
            .iter()
            .chain(&v64.v)
            .chain(&v64.w)
            .fold(0.0f64, |m, x| m.max(x.abs()));
        let e = common::rel_max_diff(&[&v32.u, &v32.v, &v32.w], &[&v64.u, &v64.v, &v64.w]);
        assert!(
            scale.is_finite() && scale < 10.0,
            "{core:?}: reference {scale}"
        );
        assert!(e <= 1e-4, "{core:?}: f32 differs by {e} of max {scale}");
    }
}
