//! GA fitness throughput (criterion): population 1024 on the 12-state lagged test plant
//! (`hhc::hhc::lqg::examples::lagged_plant(0.05, 3)`), default fitness (10 SDA steps, 200
//! closed-loop samples); the f32 CPU kernel (`cpu_f32`: lane-batched, rayon over all cores), the
//! per-candidate scalar f32 kernel it reproduces bit for bit (`cpu_f32_scalar`, rayon), the f64
//! reference, and the WGSL shader when an adapter exists (skipped otherwise). A second group,
//! `ga_fitness_uh60a_check_pop1024`, is the main job's fitness: the committed UH-60A plant folder
//! (`data/plants/uh60a_c8513`), design on the 12-state reduction, the loop closed on the
//! 144-state full model (`hhc bench ga` times the same), on the CPU and the GPU. Throughput is
//! reported in candidates (elements) per second.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use hhc::compute::ga_fitness::{
    evaluate_cpu_f32, evaluate_f64, gpu, kernel, seeded_candidates, Eval, FitnessParams, GENES,
};
use hhc::hhc::lqg::examples::lagged_plant;
use hhc::hhc::lqg::{fitness_plant, kalman, NoiseOptions};
use rayon::prelude::*;
use std::hint::black_box;
use std::time::Duration;

fn bench_fitness(c: &mut Criterion) {
    let p = lagged_plant(0.05, 3).unwrap();
    let est = kalman(&p, &NoiseOptions::default()).unwrap();
    let data = fitness_plant(&p, &est, None).unwrap();
    let prm = FitnessParams::default();
    let genes = seeded_candidates(1024, 1);
    let mut g = c.benchmark_group("ga_fitness_pop1024_n12");
    g.sample_size(10).measurement_time(Duration::from_secs(5));
    g.throughput(Throughput::Elements(genes.len() as u64));
    g.bench_function("cpu_f32", |b| {
        b.iter(|| evaluate_cpu_f32(black_box(&data), &prm, &genes))
    });
    let p32 = data.cast::<f32>();
    g.bench_function("cpu_f32_scalar", |b| {
        b.iter(|| {
            genes
                .par_iter()
                .map(|c| kernel::evaluate(black_box(&p32), &prm, &c.map(|v| v as f32)))
                .collect::<Vec<Eval>>()
        })
    });
    g.bench_function("cpu_f64_reference", |b| {
        b.iter(|| evaluate_f64(black_box(&data), &prm, &genes))
    });
    match hhc::compute::gpu::any_context() {
        Ok(ctx) => {
            eprintln!("ga_fitness GPU: {}", ctx.describe());
            g.bench_function("gpu", |b| {
                b.iter(|| gpu::evaluate(ctx, black_box(&data), &prm, &genes).unwrap())
            });
        }
        Err(e) => eprintln!("SKIPPED: no adapter ({e})"),
    }
    g.finish();
}

fn bench_main_job_fitness(c: &mut Criterion) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/plants/uh60a_c8513");
    let plant = hhc::hhc::plant::Plant::read(&dir).unwrap();
    let data = hhc::hhc::lqg::plant_folder_fitness(&plant, true).unwrap();
    assert!(
        data.truth.is_some(),
        "the plant folder's full model is the check"
    );
    let prm = FitnessParams::default();
    let genes = seeded_candidates(1024, 1);
    let mut g = c.benchmark_group("ga_fitness_uh60a_check_pop1024");
    g.sample_size(10).measurement_time(Duration::from_secs(5));
    g.throughput(Throughput::Elements(genes.len() as u64));
    g.bench_function("cpu_f32", |b| {
        b.iter(|| evaluate_cpu_f32(black_box(&data), &prm, &genes))
    });
    // hardware adapters only: lavapipe takes minutes per population here
    match hhc::compute::gpu::hardware_context() {
        Some(ctx) => {
            eprintln!("ga_fitness GPU: {}", ctx.describe());
            g.bench_function("gpu", |b| {
                b.iter(|| gpu::evaluate(ctx, black_box(&data), &prm, &genes).unwrap())
            });
            // the 1e6 candidate-plant evaluations per second of the robust-HHC issue need a
            // large batch to fill a GPU
            let many: Vec<[f64; GENES]> = genes.iter().cycle().take(65536).copied().collect();
            g.throughput(Throughput::Elements(many.len() as u64));
            g.bench_function("gpu_65536", |b| {
                b.iter(|| gpu::evaluate(ctx, black_box(&data), &prm, &many).unwrap())
            });
        }
        None => eprintln!("SKIPPED: no hardware adapter (the main job's fitness on the GPU)"),
    }
    g.finish();
}

criterion_group!(benches, bench_fitness, bench_main_job_fitness);
criterion_main!(benches);
