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

/// The lagged plant with unmodelled dynamics: 60 more states in 2 x 2 blocks (lightly damped
/// oscillators, spectral radius 0.55-0.85, a sparse block-diagonal `A` like the identified full
/// model's) driven by every input and seen by every output at about a tenth of the plant's dc
/// gain. Returns the design problem, its estimator and the augmented truth problem.
fn plant_with_unmodelled_dynamics() -> (
    hhc::hhc::lqg::LqgProblem,
    hhc::hhc::lqg::Estimator,
    hhc::hhc::lqg::LqgProblem,
) {
    let p = lagged_plant(0.05, 3).unwrap();
    let est = kalman(&p, &NoiseOptions::default()).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let (n0, extra) = (p.sys.nstates(), 60);
    let n = n0 + extra;
    let mut a = DMatrix::zeros(n, n);
    a.view_mut((0, 0), (n0, n0)).copy_from(&p.sys.a);
    for k in 0..extra / 2 {
        let rho: f64 = rng.random_range(0.55..0.85);
        let th: f64 = rng.random_range(0.3..2.5);
        let i = n0 + 2 * k;
        a[(i, i)] = rho * th.cos();
        a[(i, i + 1)] = -rho * th.sin();
        a[(i + 1, i)] = rho * th.sin();
        a[(i + 1, i + 1)] = rho * th.cos();
    }
    let mut b = DMatrix::zeros(n, 6);
    b.view_mut((0, 0), (n0, 6)).copy_from(&p.sys.b);
    let mut c = DMatrix::zeros(6, n);
    c.view_mut((0, 0), (6, n0)).copy_from(&p.sys.c);
    // the plant's output per rad at dc is about 2000 N / u_max; the extra modes add ~10 %
    let g = 200.0 / p.u_max_rad[0];
    for i in n0..n {
        for j in 0..6 {
            b[(i, j)] = rng.random_range(-1.0..1.0);
            c[(j, i)] = g * rng.random_range(-0.05..0.05);
        }
    }
    let sys = hhc::control::StateSpace::new(a, b, c, p.sys.d.clone(), p.sys.dt).unwrap();
    let truth = hhc::hhc::lqg::LqgProblem::new(sys, p.y0, p.y_max, p.u_max_rad).unwrap();
    (p, est, truth)
}

/// The shader on a truth plant (the main job's full-model check: the loop closed on a 72-state
/// sparse plant, the compensator on the 12-state design plant) against the f32 CPU kernel (1, 63
/// and 130 candidates: one, part of one and three workgroups of the first pass): the
/// same candidates succeed, the fitness agrees to 1e-3 relative over the 200-step loop (f32:
/// the two sum in the same order, but the GPU may fuse multiply-adds), and the truth plant
/// matters (the fitness differs from the design-plant loop's by more than 1e-2 for some).
#[test]
fn gpu_fitness_on_a_truth_plant_matches_cpu_f32() {
    let Some(ctx) = common::gpu_or_skip("gpu_fitness_on_a_truth_plant_matches_cpu_f32") else {
        return;
    };
    let (p, est, truth) = plant_with_unmodelled_dynamics();
    let plain = fitness_plant(&p, &est, None).unwrap();
    let checked = fitness_plant(&p, &est, Some(&truth)).unwrap();
    assert_eq!(checked.truth.as_ref().unwrap().n, 72);
    let prm = FitnessParams::default();
    for count in [1usize, 63, 130] {
        let g = candidates(count, 100 + count as u64);
        let a = gpu::evaluate(ctx, &checked, &prm, &g).unwrap();
        let b = evaluate_cpu_f32(&checked, &prm, &g);
        let base = evaluate_cpu_f32(&plain, &prm, &g);
        let (mut worst, mut moved, mut ok) = (0.0f64, 0.0f64, 0);
        for ((x, y), z) in a.iter().zip(&b).zip(&base) {
            assert_eq!(x.ok, y.ok, "x{count}: {x:?} vs {y:?}");
            if y.ok {
                ok += 1;
                worst = worst.max(rel(x.fitness, y.fitness));
                if z.ok {
                    moved = moved.max(rel(y.fitness, z.fitness));
                }
            }
        }
        println!(
            "truth x{count}: {ok} ok, GPU vs CPU f32 worst {worst:.2e}, truth vs design plant \
             up to {moved:.2e}"
        );
        assert!(ok * 4 >= count * 3, "x{count}: only {ok} succeeded");
        assert!(worst <= 1e-3, "x{count}: {worst:.3e}");
        if count > 1 {
            assert!(moved > 1e-2, "x{count}: the truth plant changed nothing");
        }
    }
}

/// `tune` with a check plant on `--backend gpu`: the GA's fitness goes through the shader (the
/// main job's set-up: design on the reduction, the loop on the full model, the measured steady
/// term on the CPU), and the tuned design's exact f64 fitness is within 10 % of the CPU run's
/// with the same seed (f32 differences in the fitness may change the GA's path, not the
/// quality of what it finds).
#[test]
fn tuning_with_a_check_plant_runs_on_the_shader() {
    let Some(_ctx) = common::gpu_or_skip("tuning_with_a_check_plant_runs_on_the_shader") else {
        return;
    };
    use hhc::compute::Backend;
    use hhc::hhc::ga::tune::{tune, TuneOptions};
    let (p, est, truth) = plant_with_unmodelled_dynamics();
    let mut o = TuneOptions::new();
    o.ga.population = 32;
    o.ga.generations = 8;
    o.backend = Backend::Cpu;
    let cpu = tune(&p, &est, &o, Some(&truth)).unwrap();
    o.backend = Backend::Gpu;
    let gpu = tune(&p, &est, &o, Some(&truth)).unwrap();
    println!(
        "tuned with the check plant: CPU exact fitness {:.5e}, GPU {:.5e}",
        cpu.eval.fitness, gpu.eval.fitness
    );
    assert!(gpu.eval.ok && gpu.eval.residual < 1.0, "{:?}", gpu.eval);
    assert!(
        rel(gpu.eval.fitness, cpu.eval.fitness) <= 0.1,
        "{:?} vs {:?}",
        gpu.eval,
        cpu.eval
    );
}

/// A long fitness loop (3000 samples) is either right or an error, never a silent garbage
/// fitness: Mesa's llvmpipe stops a shader invocation after 65535 loop iterations in all, which
/// cut the design-plant loop at about 400 samples and returned a perfect 0; the shaders count
/// their samples and the host reports the cut. The truth-plant pass spreads its loop over a
/// workgroup and runs to the end.
#[test]
fn long_loops_are_right_or_an_error_on_the_gpu() {
    let Some(ctx) = common::gpu_or_skip("long_loops_are_right_or_an_error_on_the_gpu") else {
        return;
    };
    let p = lagged_plant(0.05, 3).unwrap();
    let est = kalman(&p, &NoiseOptions::default()).unwrap();
    let prm = FitnessParams {
        steps: 3000,
        ..FitnessParams::default()
    };
    let g = candidates(2, 3);
    for (name, plant) in [
        ("design", fitness_plant(&p, &est, None).unwrap()),
        ("truth", fitness_plant(&p, &est, Some(&p)).unwrap()),
    ] {
        let cpu = evaluate_cpu_f32(&plant, &prm, &g);
        match gpu::evaluate(ctx, &plant, &prm, &g) {
            Ok(v) => {
                for (x, y) in v.iter().zip(&cpu) {
                    assert_eq!(x.ok, y.ok, "{name}: {x:?} vs {y:?}");
                    assert!(rel(x.fitness, y.fitness) <= 1e-3, "{name}: {x:?} vs {y:?}");
                }
                println!("{name}: 3000 samples on the GPU agree with the CPU");
            }
            Err(e) => {
                let msg = e.to_string();
                println!("{name}: {msg}");
                assert!(msg.contains("cut the shader"), "{name}: {msg}");
                assert_eq!(name, "design", "the truth pass must not be cut");
            }
        }
    }
}
