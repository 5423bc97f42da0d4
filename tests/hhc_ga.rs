//! The genetic algorithm (`hhc::hhc::ga`): it finds the minimum of a known function, it beats
//! random search with the same number of evaluations on the LQG weight problem, a seeded run is
//! bit-reproducible on the CPU, and the tuned design respects the amplitude limit.

use hhc::compute::ga_fitness::{evaluate_cpu_f32, FitnessParams, GENES};
use hhc::compute::Backend;
use hhc::hhc::ga::tune::{tune, TuneOptions};
use hhc::hhc::ga::{minimize, random_search, GaOptions};
use hhc::hhc::lqg::examples::lagged_plant;
use hhc::hhc::lqg::{fitness_plant, kalman, NoiseOptions};
use std::convert::Infallible;

fn sphere(c: &[f64]) -> impl Fn(&[Vec<f64>]) -> Result<Vec<f64>, Infallible> + '_ {
    move |batch| {
        Ok(batch
            .iter()
            .map(|g| g.iter().zip(c).map(|(x, y)| (x - y).powi(2)).sum())
            .collect())
    }
}

/// Shifted sphere in 12 dimensions on [-3, 3]: minimum 0 at c. Population 64, 200 generations
/// (19,264 evaluations). Measured: best ~1e-6; limits 1e-4 on the value and 1e-2 per gene.
#[test]
fn ga_finds_the_minimum_of_a_shifted_sphere() {
    let c: Vec<f64> = (0..12).map(|i| -2.5 + 0.4 * i as f64).collect();
    let mut o = GaOptions::new(12, -3.0, 3.0);
    o.generations = 300;
    let r = minimize(&o, sphere(&c)).unwrap();
    let dmax = r
        .best
        .iter()
        .zip(&c)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    println!(
        "sphere: best {:.3e}, max |x - c| {dmax:.3e}",
        r.best_fitness
    );
    assert!(r.best_fitness <= 1e-4 && dmax <= 1e-2);
    // Best-so-far never gets worse, evaluations count up by the offspring.
    for w in r.history.windows(2) {
        assert!(w[1].best <= w[0].best);
        assert_eq!(w[1].evaluations, w[0].evaluations + 64);
    }
}

fn lqg_fitness() -> impl Fn(&[Vec<f64>]) -> Result<Vec<f64>, Infallible> {
    let p = lagged_plant(0.05, 3).unwrap();
    let est = kalman(&p, &NoiseOptions::default()).unwrap();
    let data = fitness_plant(&p, &est, None).unwrap();
    let prm = FitnessParams::default();
    move |batch| {
        let g: Vec<[f64; GENES]> = batch
            .iter()
            .map(|v| std::array::from_fn(|i| v[i]))
            .collect();
        Ok(evaluate_cpu_f32(&data, &prm, &g)
            .iter()
            .map(|e| e.fitness)
            .collect())
    }
}

/// On the lagged 12-state plant (2 deg limit binding), the GA with population 64 and 30
/// generations (1984 evaluations) against the best of 1984 uniform samples (another stream),
/// seeds 1-5: the GA's mean best is lower and it wins on at least 4 of 5 seeds. Measured: mean
/// best 0.187 (GA) vs 0.201 (random), 4/5 wins. The margin is small: this landscape is flat
/// along the amplitude limit, and with population 32 (30 or 60 generations) the GA stagnated
/// and did not beat random search (mean 0.254 vs 0.242 and 0.207 vs 0.201, 2/5 wins).
#[test]
fn ga_beats_random_search_with_the_same_evaluations() {
    let f = lqg_fitness();
    let (mut ga_sum, mut rs_sum, mut wins) = (0.0, 0.0, 0);
    for seed in 1u64..=5 {
        let mut o = GaOptions::new(GENES, -3.0, 3.0);
        o.population = 64;
        o.generations = 30;
        o.seed = seed;
        let ga = minimize(&o, &f).unwrap();
        let evals = ga.history.last().unwrap().evaluations;
        // Another stream than the GA's initial population.
        o.seed = seed + 1000;
        let (_, rs) = random_search(&o, evals, &f).unwrap();
        println!(
            "seed {seed}: GA {:.4e} vs random {rs:.4e} ({evals} evaluations)",
            ga.best_fitness
        );
        ga_sum += ga.best_fitness;
        rs_sum += rs;
        wins += usize::from(ga.best_fitness < rs);
    }
    println!(
        "mean best: GA {:.4e}, random {:.4e}; GA wins {wins}/5",
        ga_sum / 5.0,
        rs_sum / 5.0
    );
    assert!(ga_sum < rs_sum && wins >= 4);
}

/// Two CPU runs with one seed give the same bits (history, population, chosen weights); another
/// seed gives another run.
#[test]
fn seeded_tuning_is_bit_reproducible_on_the_cpu() {
    let p = lagged_plant(0.05, 3).unwrap();
    let est = kalman(&p, &NoiseOptions::default()).unwrap();
    let mut o = TuneOptions::new();
    o.backend = Backend::Cpu;
    o.ga.population = 24;
    o.ga.generations = 6;
    o.ga.seed = 42;
    let a = tune(&p, &est, &o, None).unwrap();
    let b = tune(&p, &est, &o, None).unwrap();
    let bits = |r: &hhc::hhc::ga::GaResult| -> Vec<u64> {
        r.history
            .iter()
            .flat_map(|h| [h.best.to_bits(), h.mean.to_bits()])
            .chain(r.population.iter().flat_map(|(g, f)| {
                g.iter()
                    .map(|x| x.to_bits())
                    .chain([f.to_bits()])
                    .collect::<Vec<_>>()
            }))
            .collect()
    };
    assert_eq!(bits(&a.ga), bits(&b.ga));
    assert_eq!(a.design.weights, b.design.weights);
    assert_eq!(a.design.k_x, b.design.k_x);
    o.ga.seed = 43;
    let c = tune(&p, &est, &o, None).unwrap();
    assert_ne!(bits(&a.ga), bits(&c.ga));
}

/// The tuned design on the lagged plant: its exact (f64) steady state reduces the vibration
/// (residual < 1), stays within the 2 deg limit to 1 % (the limit binds: the unconstrained
/// optimum needs more), and its exact f64 fitness agrees with the GA's f32 fitness of the same
/// weights to 1e-2 relative (the f64 re-synthesis changes the gains, not the answer).
#[test]
fn tuned_design_reduces_vibration_within_the_amplitude_limit() {
    let p = lagged_plant(0.05, 3).unwrap();
    let est = kalman(&p, &NoiseOptions::default()).unwrap();
    let mut o = TuneOptions::new();
    o.backend = Backend::Cpu;
    o.ga.population = 48;
    o.ga.generations = 25;
    let r = tune(&p, &est, &o, None).unwrap();
    let limit = o.fitness.amp_limit_rad;
    let chosen = r
        .candidates
        .iter()
        .find(|c| c.weights == r.design.weights)
        .unwrap();
    println!(
        "tuned: residual {:.3e}, max amplitude {:.3} deg, exact fitness {:.4e}, GA fitness {:.4e}",
        r.eval.residual,
        r.eval.max_amp_rad.to_degrees(),
        r.eval.fitness,
        chosen.ga_fitness
    );
    assert!(r.eval.residual < 1.0, "{:?}", r.eval);
    assert!(r.eval.max_amp_rad <= limit * 1.01, "{:?}", r.eval);
    assert!((r.eval.fitness - chosen.ga_fitness).abs() <= 1e-2 * chosen.ga_fitness);
}

/// The check against a second model: every design for the lagged plant regulates the
/// disturbance with integral action through the plant's dc gain, so closed around the same plant
/// with its gain reversed (`B -> -B`) each loop is unstable; `tune` with that check plant rejects
/// every candidate and says why, while with the plant itself as the check the result is the
/// unchecked one.
#[test]
fn candidates_unstable_on_the_check_plant_are_rejected() {
    let p = lagged_plant(0.05, 3).unwrap();
    let est = kalman(&p, &NoiseOptions::default()).unwrap();
    let mut o = TuneOptions::new();
    o.backend = Backend::Cpu;
    o.ga.population = 16;
    o.ga.generations = 4;
    let free = tune(&p, &est, &o, None).unwrap();
    let same = tune(&p, &est, &o, Some(&p)).unwrap();
    assert_eq!(free.design.weights, same.design.weights);
    let mut flipped = p.clone();
    flipped.sys.b = -&flipped.sys.b;
    flipped.sys.d = -&flipped.sys.d;
    match tune(&p, &est, &o, Some(&flipped)) {
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.contains("check plant") && msg.contains("unstable"),
                "{msg}"
            );
        }
        Ok(r) => panic!(
            "a design for G was accepted on -G: {:?}",
            r.candidates.iter().map(|c| &c.exact).collect::<Vec<_>>()
        ),
    }
}

/// The fitness on a separate truth plant (`PlantData::truth`): with the design plant itself as
/// the truth the loop is the same loop, so the f64 fitness equals the plain one to round-off
/// (measured: bit-identical); with the design plant's gain reversed as the truth every candidate's
/// integral action pushes the wrong way, and no loop keeps the residual below the baseline.
#[test]
fn fitness_on_a_truth_plant() {
    use hhc::compute::ga_fitness::{evaluate_f64, TruthPlant};
    let p = lagged_plant(0.05, 3).unwrap();
    let est = kalman(&p, &NoiseOptions::default()).unwrap();
    let plain = fitness_plant(&p, &est, None).unwrap();
    let same = fitness_plant(&p, &est, Some(&p)).unwrap();
    assert!(same.truth.is_some());
    let prm = FitnessParams::default();
    let genes: Vec<[f64; GENES]> = (0..16)
        .map(|k| std::array::from_fn(|i| ((k * 7 + i * 3) % 11) as f64 * 0.4 - 2.0))
        .collect();
    let a = evaluate_f64(&plain, &prm, &genes);
    let b = evaluate_f64(&same, &prm, &genes);
    let mut compared = 0;
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.ok, y.ok);
        if x.ok {
            compared += 1;
            let e = (x.fitness - y.fitness).abs() / x.fitness.abs().max(1e-300);
            assert!(e < 1e-12, "{x:?} vs {y:?}");
        }
    }
    assert!(compared >= 8, "only {compared} candidates synthesized");
    let mut flipped = plain.clone();
    let t = TruthPlant::from_dense(
        plain.n,
        &plain.a,
        plain.b.iter().map(|v| -v).collect(),
        plain.c.clone(),
        plain.d.iter().map(|v| -v).collect(),
    );
    flipped.truth = Some(t);
    for (x, y) in a.iter().zip(evaluate_f64(&flipped, &prm, &genes)) {
        if x.ok && x.residual < 1.0 {
            assert!(
                !y.ok || y.residual > 1.0,
                "reversed truth kept residual {} (design plant: {})",
                y.residual,
                x.residual
            );
        }
    }
}

/// The lane-batched `evaluate_cpu_f32` gives every candidate exactly (bit for bit, NaN equal to
/// NaN) the per-candidate scalar f32 kernel's `Eval`: 1021 random candidates in [-3, 3] (not a
/// multiple of the lane count) and failing ones (all genes NaN, one gene NaN, overflowing state
/// weights: the synthesis fails; vanishing input weights), on the lagged plant.
#[test]
fn lane_batched_cpu_f32_fitness_is_bit_identical_to_the_scalar_kernel() {
    use hhc::compute::ga_fitness::{kernel, lanes::LANES};
    use rand::{Rng, SeedableRng};
    let p = lagged_plant(0.05, 3).unwrap();
    let est = kalman(&p, &NoiseOptions::default()).unwrap();
    let data = fitness_plant(&p, &est, None).unwrap();
    let prm = FitnessParams::default();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut genes: Vec<[f64; GENES]> = (0..1021)
        .map(|_| std::array::from_fn(|_| rng.random_range(-3.0..3.0)))
        .collect();
    let mut one_nan = genes[1];
    one_nan[7] = f64::NAN;
    let mut huge_q = [0.0; GENES];
    huge_q[..6].fill(30.0);
    let mut tiny_r = [0.0; GENES];
    tiny_r[6..].fill(-30.0);
    for (k, g) in [[f64::NAN; GENES], one_nan, huge_q, tiny_r]
        .into_iter()
        .enumerate()
    {
        genes.insert(100 * k + 5, g);
    }
    assert_ne!(genes.len() % LANES, 0);
    let p32 = data.cast::<f32>();
    let fast = evaluate_cpu_f32(&data, &prm, &genes);
    assert_eq!(fast.len(), genes.len());
    let bits = |v: f64| v.to_bits();
    let mut failed = 0;
    for (k, (g, e)) in genes.iter().zip(&fast).enumerate() {
        let s = kernel::evaluate(&p32, &prm, &g.map(|v| v as f32));
        assert!(
            s.ok == e.ok
                && bits(s.fitness) == bits(e.fitness)
                && bits(s.residual) == bits(e.residual)
                && bits(s.max_amp_rad) == bits(e.max_amp_rad),
            "candidate {k}: scalar {s:?}, batched {e:?}"
        );
        failed += usize::from(!s.ok);
    }
    println!("{} candidates, {failed} failed", genes.len());
    assert!(failed >= 3 && failed < genes.len() / 2);
}

/// The measured-steady-state term's fixed point is the LQG loop's: the compensator designed on
/// the lagged plant, run against the same dynamics whose dc gain is perturbed by 10 % (so the
/// "measured" `T` differs from the model's `G0`), settles at `u = -(G0'Q T + R)^-1 G0'Q y0`;
/// with `T = G0` that is the design's static optimum.
#[test]
fn measured_steady_state_is_the_fixed_point_of_the_loop_on_the_measured_plant() {
    use hhc::hhc::ga::tune::MeasuredSteadyState;
    use hhc::hhc::lqg::{design, Weights};
    use nalgebra::{DMatrix, DVector};
    use rand::{Rng, SeedableRng};
    let p = lagged_plant(0.05, 5).unwrap();
    let est = kalman(&p, &NoiseOptions::default()).unwrap();
    let w = Weights {
        alpha: [1.0, 2.0, 0.5, 1.0, 1.5, 1.0],
        beta: [0.05, 0.1, 0.02, 0.05, 0.1, 0.03],
    };
    let d = design(&p, &est, &w).unwrap();
    let (_, g0) = p.dc().unwrap();

    // T = G0: the static optimum of the design
    let same = MeasuredSteadyState::new(&p, &g0).unwrap();
    let (_, u_same) = same.steady(&w).unwrap();
    for (j, (us, uo)) in u_same.iter().zip(&d.u_opt).enumerate() {
        assert!(
            (us - uo).abs() <= 1e-10 * uo.abs().max(1e-6),
            "input {j}: {us} vs u_opt {uo}"
        );
    }

    // T = G0 (I + 0.1 E): the lagged plant's x2_j states (index 2j + 1) have unit dc gain and
    // C maps them through G's columns, so replacing those columns of C by T's gives the same
    // dynamics with dc gain T
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let e = DMatrix::from_fn(6, 6, |_, _| rng.random_range(-1.0..1.0));
    let t = &g0 * (DMatrix::identity(6, 6) + e * 0.1);
    let mut c = p.sys.c.clone();
    for j in 0..6 {
        c.set_column(2 * j + 1, &t.column(j));
    }
    let meas = MeasuredSteadyState::new(&p, &t).unwrap();
    let (y_pred, u_pred) = meas.steady(&w).unwrap();
    let mut comp = d.compensator.clone();
    let mut x = DVector::zeros(p.sys.nstates());
    let mut u = [0.0; 6];
    let mut y = [0.0; 6];
    for _ in 0..4000 {
        let yv = &c * &x;
        for i in 0..6 {
            y[i] = p.y0[i] + yv[i];
        }
        u = comp.step(&y);
        x = &p.sys.a * &x + &p.sys.b * DVector::from_column_slice(&u);
    }
    let umax = u_pred.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for j in 0..6 {
        assert!(
            (u[j] - u_pred[j]).abs() <= 1e-8 * umax,
            "input {j}: loop {} vs predicted {}",
            u[j],
            u_pred[j]
        );
        assert!((y[j] - y_pred[j]).abs() <= 1e-6 * p.y0[j].abs().max(1.0));
    }
    // and the perturbation moved the fixed point: the term is not the model's optimum
    let moved = (0..6)
        .map(|j| (u_pred[j] - d.u_opt[j]).abs())
        .fold(0.0, f64::max);
    assert!(moved > 1e-3 * umax, "{moved}");
}

/// The GA over an ensemble of plants (`TuneOptions::ensemble`): an ensemble made of the design
/// plant itself changes nothing (worst or mean of equal scores: the same run to the bit); a member
/// whose gain is reversed makes every candidate's loop unstable on it, and the tuning fails
/// naming the member; a member with a weaker and rotated gain (`B` times 0.6 on three inputs, the
/// baseline changed) is scored: the chosen design's combined score is the worst of its scores
/// on the two plants, and its worst case is no worse than that of the design tuned on the
/// design plant alone (the point of the ensemble).
#[test]
fn ga_over_an_ensemble_of_plants() {
    use hhc::hhc::ga::tune::{steady_fitness, EnsemblePlant, EnsembleScore};
    use hhc::hhc::lqg::steady_state;
    let p = lagged_plant(0.05, 3).unwrap();
    let est = kalman(&p, &NoiseOptions::default()).unwrap();
    let mut o = TuneOptions::new();
    o.backend = Backend::Cpu;
    o.ga.population = 32;
    o.ga.generations = 12;
    let single = tune(&p, &est, &o, None).unwrap();
    for score in [EnsembleScore::Worst, EnsembleScore::Mean] {
        let mut oe = o.clone();
        oe.ensemble_score = score;
        oe.ensemble = vec![EnsemblePlant {
            label: "itself".into(),
            problem: p.clone(),
            measured_gain: None,
        }];
        let same = tune(&p, &est, &oe, None).unwrap();
        assert_eq!(same.design.weights, single.design.weights, "{score:?}");
        assert_eq!(same.eval.fitness.to_bits(), single.eval.fitness.to_bits());
    }
    let mut flipped = p.clone();
    flipped.sys.b = -&flipped.sys.b;
    flipped.sys.d = -&flipped.sys.d;
    let mut of = o.clone();
    of.ensemble = vec![EnsemblePlant {
        label: "reversed".into(),
        problem: flipped,
        measured_gain: None,
    }];
    match tune(&p, &est, &of, None) {
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.contains("reversed") && msg.contains("unstable"),
                "{msg}"
            );
        }
        Ok(_) => panic!("a design for G was accepted on an ensemble with -G"),
    }
    let mut weak = p.clone();
    for j in [0, 2, 4] {
        for i in 0..weak.sys.b.nrows() {
            weak.sys.b[(i, j)] *= 0.6;
        }
    }
    weak.y0 = std::array::from_fn(|i| p.y0[(i + 1) % 6]);
    let mut ow = o.clone();
    ow.ensemble = vec![EnsemblePlant {
        label: "weak".into(),
        problem: weak.clone(),
        measured_gain: None,
    }];
    let robust = tune(&p, &est, &ow, None).unwrap();
    let on_weak = |d: &hhc::hhc::lqg::LqgDesign| {
        let (y, _) = steady_state(&weak, &d.compensator).unwrap();
        let n =
            |v: &[f64; 6]| -> f64 { v.iter().zip(&p.y_max).map(|(a, s)| (a / s).powi(2)).sum() };
        n(&y) / n(&weak.y0)
    };
    let nominal = |d: &hhc::hhc::lqg::LqgDesign| steady_fitness(&p, d, &o.fitness).unwrap().fitness;
    let (rw, sw) = (on_weak(&robust.design), on_weak(&single.design));
    println!(
        "single design: nominal {:.4e}, weak plant residual {sw:.4e}; ensemble design: nominal \
         {:.4e}, weak plant residual {rw:.4e}, combined {:.4e}",
        nominal(&single.design),
        nominal(&robust.design),
        robust.eval.fitness
    );
    assert!(robust.eval.fitness >= nominal(&robust.design) * (1.0 - 1e-12));
    let worst = |d: &hhc::hhc::lqg::LqgDesign| nominal(d).max(on_weak(d));
    assert!(
        worst(&robust.design) <= worst(&single.design) * (1.0 + 1e-9),
        "ensemble worst case {} vs single {}",
        worst(&robust.design),
        worst(&single.design)
    );
}
