//! The WGSL Biot-Savart shader against the CPU f32 kernel: max|dv| / max|v| <= 1e-4 for every
//! core law, sizes that are not multiples of the workgroup size, and empty inputs. Runs on any
//! adapter (lavapipe in CI); prints `SKIPPED: no adapter` without one, fails with
//! `HHC_REQUIRE_GPU=1`.

mod common;

use hhc::compute::biot_savart::{cpu_f32, gpu, induce_f32, CoreModel, Points, Segments};
use hhc::compute::Backend;

fn random(ns: usize, np: usize, seed: u64) -> (Segments<f32>, Points<f32>) {
    let (s, p) = common::random_geometry(ns, np, seed);
    (s.to_f32(), p.to_f32())
}

#[test]
fn gpu_matches_cpu_f32() {
    let Some(ctx) = common::gpu_or_skip("gpu_matches_cpu_f32") else {
        return;
    };
    for &(ns, np) in &[
        (1usize, 1usize),
        (127, 129),
        (128, 128),
        (300, 1000),
        (2049, 257),
    ] {
        let (s, p) = random(ns, np, (ns * 7 + np) as u64);
        for core in [
            CoreModel::Vatistas,
            CoreModel::LambOseen,
            CoreModel::Rankine,
            CoreModel::None,
        ] {
            let vc = cpu_f32::induce(&s, &p, core).to_f64();
            let vg = gpu::induce(ctx, &s, &p, core)
                .expect("GPU dispatch")
                .to_f64();
            let e = common::rel_max_diff(&[&vg.u, &vg.v, &vg.w], &[&vc.u, &vc.v, &vc.w]);
            assert!(e <= 1e-4, "{core:?} {ns}x{np}: {e}");
        }
    }
}

#[test]
fn gpu_empty_inputs() {
    let Some(ctx) = common::gpu_or_skip("gpu_empty_inputs") else {
        return;
    };
    let (s, p) = random(5, 5, 3);
    let v = gpu::induce(ctx, &Segments::default(), &p, CoreModel::Vatistas).unwrap();
    assert_eq!(v.len(), 5);
    assert!(v.u.iter().all(|&x| x == 0.0));
    assert!(
        gpu::induce(ctx, &s, &Points::default(), CoreModel::Vatistas)
            .unwrap()
            .is_empty()
    );
}

/// The backend dispatcher reaches the GPU with `Backend::Gpu` and gives the same answer.
#[test]
fn backend_gpu_dispatch() {
    if common::gpu_or_skip("backend_gpu_dispatch").is_none() {
        return;
    }
    let (s, p) = random(64, 100, 9);
    let vg = induce_f32(Backend::Gpu, &s, &p, CoreModel::Vatistas)
        .unwrap()
        .to_f64();
    let vc = induce_f32(Backend::Cpu, &s, &p, CoreModel::Vatistas)
        .unwrap()
        .to_f64();
    let e = common::rel_max_diff(&[&vg.u, &vg.v, &vg.w], &[&vc.u, &vc.v, &vc.w]);
    assert!(e <= 1e-4, "{e}");
}

/// Inputs split across several storage bindings and dispatches give the same answer as one pass.
#[test]
fn gpu_chunked_dispatch_matches() {
    let Some(ctx) = common::gpu_or_skip("gpu_chunked_dispatch_matches") else {
        return;
    };
    let (s, p) = random(1000, 700, 11);
    let whole = cpu_f32::induce(&s, &p, CoreModel::Vatistas).to_f64();
    for (sc, pc) in [(128usize, 256usize), (333, 700), (1000, 128), (7, 1000)] {
        let v = gpu::induce_chunked(ctx, &s, &p, CoreModel::Vatistas, sc, pc)
            .unwrap()
            .to_f64();
        let e = common::rel_max_diff(&[&v.u, &v.v, &v.w], &[&whole.u, &whole.v, &whole.w]);
        assert!(e <= 1e-4, "chunks {sc}/{pc}: {e}");
    }
}

/// The shader applies the same end-point / on-line guard as the CPU kernel.
#[test]
fn gpu_end_points_get_nothing() {
    let Some(ctx) = common::gpu_or_skip("gpu_end_points_get_nothing") else {
        return;
    };
    let mut seg = Segments::default();
    let nodes = [[0.1f32, 0.2, 0.3], [0.7, -0.4, 0.9], [1.3, 0.5, 1.1]];
    seg.push(nodes[0], nodes[1], 1.0, 0.0);
    seg.push(nodes[1], nodes[2], 1.0, 0.0);
    let mut p = Points::default();
    for n in &nodes {
        p.push(*n);
    }
    for core in [CoreModel::None, CoreModel::Vatistas] {
        let vc = cpu_f32::induce(&seg, &p, core).to_f64();
        let vg = gpu::induce(ctx, &seg, &p, core).unwrap().to_f64();
        let e = common::rel_max_diff(&[&vg.u, &vg.v, &vg.w], &[&vc.u, &vc.v, &vc.w]);
        assert!(
            e <= 1e-4 && vg.u.iter().all(|x| x.abs() < 10.0),
            "{core:?}: {e}"
        );
    }
}
