//! The batched GA fitness (`compute::ga_fitness`): the f32 SDA against the f64 `dare` on random
//! well-conditioned 12-state problems, the f32 CPU kernel against the f64 reference, and the WGSL
//! shader against the f32 CPU kernel (1e-3 relative on well-conditioned candidates). The GPU test
//! runs on any adapter (lavapipe in CI); it prints `SKIPPED: no adapter` without one and fails
//! with `HHC_REQUIRE_GPU=1`.

mod common;

use hhc::compute::ga_fitness::{
    evaluate_cpu_f32, evaluate_f64, gpu, kernel, FitnessParams, PlantData, GENES,
};
use hhc::control::dare;
use hhc::hhc::lqg::examples::{lagged_plant, random_problem};
use hhc::hhc::lqg::{fitness_plant, kalman, NoiseOptions};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};

fn rows(m: &DMatrix<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

/// SDA (10 doubling steps) in f32 and f64 against `control::dare` (SDA + Newton, f64) on 40
/// random 12-state problems with spectral radius 0.9, `B` 12 x 6, `Q = C'C + 0.1 I`, `R = I`.
/// VALIDATION.md: about 1e-6 typical, 2e-4 worst in f32. Measured here: median and worst are
/// printed; limits 1e-4 median, 2e-3 worst (f32) and 1e-10 (f64, showing that 10 steps are
/// converged).
#[test]
fn sda_f32_matches_dare_on_random_12_state_problems() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(77);
    let n = 12;
    let mut errs32 = Vec::new();
    let mut worst64 = 0.0f64;
    for _ in 0..40 {
        let a0 = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
        let rho = a0
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        let a = a0 * (0.9 / rho);
        let b = DMatrix::from_fn(n, 6, |_, _| rng.random_range(-1.0..1.0));
        let c = DMatrix::from_fn(6, n, |_, _| rng.random_range(-1.0..1.0));
        let q = c.transpose() * &c + DMatrix::identity(n, n) * 0.1;
        let r = DMatrix::identity(6, 6);
        let (x, _, _) = dare(&a, &b, &q, &r, None).unwrap();
        let g = &b * b.transpose();
        let (a64, g64, q64) = (rows(&a), rows(&g), rows(&q));
        let x64 = kernel::sda(&a64, &g64, &q64, n, 10).unwrap();
        let f32v = |v: &[f64]| v.iter().map(|&e| e as f32).collect::<Vec<f32>>();
        let x32 = kernel::sda(&f32v(&a64), &f32v(&g64), &f32v(&q64), n, 10).unwrap();
        let xr = rows(&x);
        let nrm = xr.iter().map(|v| v * v).sum::<f64>().sqrt();
        let d32 = xr
            .iter()
            .zip(&x32)
            .map(|(a, b)| (a - f64::from(*b)).powi(2))
            .sum::<f64>();
        let d64 = xr
            .iter()
            .zip(&x64)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>();
        errs32.push(d32.sqrt() / nrm);
        worst64 = worst64.max(d64.sqrt() / nrm);
    }
    errs32.sort_by(f64::total_cmp);
    let (med, worst) = (errs32[errs32.len() / 2], errs32[errs32.len() - 1]);
    println!("SDA f32 vs dare: median {med:.2e}, worst {worst:.2e}; f64 worst {worst64:.2e}");
    assert!(
        med <= 1e-4 && worst <= 2e-3,
        "median {med:.3e}, worst {worst:.3e}"
    );
    assert!(worst64 <= 1e-10, "f64 SDA {worst64:.3e}");
}

fn plants() -> Vec<(&'static str, PlantData<f64>)> {
    let mut v = Vec::new();
    for (name, p) in [
        ("lagged", lagged_plant(0.05, 3).unwrap()),
        ("random12", random_problem(12, 5, 1.0, 0.2).unwrap()),
    ] {
        let est = kalman(&p, &NoiseOptions::default()).unwrap();
        v.push((name, fitness_plant(&p, &est, None).unwrap()));
    }
    v
}

/// Well-conditioned candidates: genes in [-1, 1] (weights within a factor 10 of 1).
fn candidates(count: usize, seed: u64) -> Vec<[f64; GENES]> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| std::array::from_fn(|_| rng.random_range(-1.0..1.0)))
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-30)
}

/// f32 CPU kernel against the f64 reference on 200 well-conditioned candidates per plant:
/// the same candidates succeed and the fitness agrees to 1e-3 relative.
#[test]
fn cpu_f32_fitness_matches_the_f64_reference() {
    let prm = FitnessParams::default();
    for (name, p) in plants() {
        let g = candidates(200, 9);
        let a = evaluate_cpu_f32(&p, &prm, &g);
        let b = evaluate_f64(&p, &prm, &g);
        let mut worst = 0.0f64;
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x.ok, y.ok, "{name}: {x:?} vs {y:?}");
            if y.ok {
                worst = worst.max(rel(x.fitness, y.fitness));
            }
        }
        let ok = b.iter().filter(|e| e.ok).count();
        println!("{name}: {ok}/200 ok, f32 vs f64 worst {worst:.2e}");
        assert!(ok >= 150, "{name}: only {ok} candidates succeeded");
        assert!(worst <= 1e-3, "{name}: {worst:.3e}");
    }
}

/// The shader against the f32 CPU kernel: 1e-3 relative, sizes that are not multiples of the
/// workgroup size, and an empty batch.
#[test]
fn gpu_fitness_matches_cpu_f32() {
    let Some(ctx) = common::gpu_or_skip("gpu_fitness_matches_cpu_f32") else {
        return;
    };
    let prm = FitnessParams::default();
    for (name, p) in plants() {
        for count in [1usize, 63, 64, 257] {
            let g = candidates(count, count as u64);
            let a = gpu::evaluate(ctx, &p, &prm, &g).unwrap();
            let b = evaluate_cpu_f32(&p, &prm, &g);
            let mut worst = 0.0f64;
            for (x, y) in a.iter().zip(&b) {
                assert_eq!(x.ok, y.ok, "{name}: {x:?} vs {y:?}");
                if y.ok {
                    worst = worst.max(rel(x.fitness, y.fitness));
                }
            }
            println!("{name} x{count}: GPU vs CPU f32 worst {worst:.2e}");
            assert!(worst <= 1e-3, "{name} x{count}: {worst:.3e}");
        }
        assert!(gpu::evaluate(ctx, &p, &prm, &[]).unwrap().is_empty());
    }
}
