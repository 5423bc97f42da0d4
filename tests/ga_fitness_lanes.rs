//! The lane-batched f32 GA fitness (`compute::ga_fitness::lanes`) against the per-candidate
//! scalar f32 kernel: bit-identical on every field, through the default path (AVX lanes where
//! the CPU has them) and the portable lanes, on the design plant and on two truth plants, with
//! synthesis failures and diverged loops among the candidates.

use hhc::compute::ga_fitness::lanes::{evaluate_portable, LANES};
use hhc::compute::ga_fitness::{
    evaluate_cpu_f32, kernel, Eval, FitnessParams, TruthPlant, GENES, NY,
};
use hhc::hhc::lqg::examples::lagged_plant;
use hhc::hhc::lqg::{fitness_plant, kalman, NoiseOptions};
use rand::{Rng, SeedableRng};

/// Bit equality of every field (so NaN equals NaN, and -0 differs from +0).
fn same(a: &Eval, b: &Eval) -> bool {
    a.ok == b.ok
        && a.fitness.to_bits() == b.fitness.to_bits()
        && a.residual.to_bits() == b.residual.to_bits()
        && a.max_amp_rad.to_bits() == b.max_amp_rad.to_bits()
}

/// Random genes in [-3, 3] (a count that is no multiple of the lanes) and candidates that
/// fail: NaN genes, overflowing weights (synthesis fails), vanishing input weights.
fn candidates() -> Vec<[f64; GENES]> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let mut g: Vec<[f64; GENES]> = (0..202)
        .map(|_| std::array::from_fn(|_| rng.random_range(-3.0..3.0)))
        .collect();
    let mut one_nan = g[0];
    one_nan[4] = f64::NAN;
    let mut tiny_r = [0.0; GENES];
    tiny_r[NY..].fill(-30.0);
    let mut huge_q = [0.0; GENES];
    huge_q[..NY].fill(30.0);
    for (k, c) in [[f64::NAN; GENES], one_nan, tiny_r, huge_q, [30.0; GENES]]
        .into_iter()
        .enumerate()
    {
        g.insert(17 * k + 3, c);
    }
    g
}

#[test]
fn ga_fitness_lanes_are_bit_identical_to_the_scalar_kernel() {
    let p = lagged_plant(0.05, 3).unwrap();
    let est = kalman(&p, &NoiseOptions::default()).unwrap();
    let plain = fitness_plant(&p, &est, None).unwrap();
    let same_truth = fitness_plant(&p, &est, Some(&p)).unwrap();
    let mut flipped = plain.clone();
    flipped.truth = Some(TruthPlant::from_dense(
        plain.n,
        &plain.a,
        plain.b.iter().map(|v| -v).collect(),
        plain.c.clone(),
        plain.d.iter().map(|v| -v).collect(),
    ));
    let prm = FitnessParams::default();
    let genes = candidates();
    assert_ne!(genes.len() % LANES, 0);
    for (name, plant) in [
        ("design", &plain),
        ("truth", &same_truth),
        ("flipped", &flipped),
    ] {
        let p32 = plant.cast::<f32>();
        let scalar: Vec<Eval> = genes
            .iter()
            .map(|g| kernel::evaluate(&p32, &prm, &g.map(|v| v as f32)))
            .collect();
        let lanes = evaluate_cpu_f32(plant, &prm, &genes);
        let portable = evaluate_portable(plant, &prm, &genes);
        assert_eq!(portable.len(), genes.len());
        assert_eq!(lanes.len(), genes.len());
        let (mut synth_failed, mut diverged) = (0, 0);
        for (k, g) in genes.iter().enumerate() {
            assert!(
                same(&scalar[k], &lanes[k]),
                "{name} {k}: {:?} vs {:?}",
                scalar[k],
                lanes[k]
            );
            assert!(
                same(&scalar[k], &portable[k]),
                "{name} {k}: {:?} vs portable {:?}",
                scalar[k],
                portable[k]
            );
            if !scalar[k].ok {
                let g32 = g.map(|v| v as f32);
                let (q, r) = kernel::weights(&p32, &g32);
                match kernel::gains(&p32, &q, &r, prm.sda_iters as usize) {
                    None => synth_failed += 1,
                    Some(_) => diverged += 1,
                }
            }
        }
        let ok = scalar.iter().filter(|e| e.ok).count();
        println!("{name}: {ok} ok, {synth_failed} synthesis failed, {diverged} diverged");
        assert!(ok > 0 && synth_failed >= 3);
        if name == "flipped" {
            assert!(diverged > 0);
        }
    }
}
