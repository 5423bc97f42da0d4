//! `hhc design --plant DIR --out DIR`: LQG design on the reduced plant of a plant folder, with
//! the penalty weights tuned by the genetic algorithm (or given by `--weights FILE`).
//!
//! Writes the design folder of `hhc::hhc::lqg::write_design` (design.toml, weights.toml,
//! gains/, compensator/) and, when the GA ran, `ga_history.csv`
//! (`generation,best,mean,evaluations`), `ga_candidates.csv` (the f64 re-synthesized candidates)
//! and `ga_convergence.svg`. Every input is checked before anything is written; bad input exits 2
//! naming the file or flag, a numerical failure exits 1, and neither leaves output behind.

use super::{compute_error, BackendArg};
use hhc::error::bad_input;
use hhc::hhc::ga::tune::{check_term_weight, gene_bounds, tune, TuneError, TuneOptions};
use hhc::hhc::lqg::{self, DesignFile, LqgProblem, NoiseOptions, Weights};
use hhc::hhc::plant::Plant;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct DesignArgs {
    /// Plant folder written by `hhc identify` (plant.toml, full/, reduced/).
    #[arg(long)]
    pub plant: PathBuf,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// GA population (>= 4).
    #[arg(long, default_value_t = 64)]
    pub ga_pop: usize,
    /// GA generations after the initial population.
    #[arg(long, default_value_t = 40)]
    pub ga_gens: usize,
    /// Seed of the GA.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// HHC amplitude limit per harmonic pair in the GA fitness (deg, > 0).
    #[arg(long, default_value_t = 2.0)]
    pub ga_amp_limit_deg: f64,
    /// Lower bound of the genes log10(alpha), log10(beta).
    #[arg(long, default_value_t = -3.0, allow_negative_numbers = true)]
    pub gene_min: f64,
    /// Upper bound of the genes.
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    pub gene_max: f64,
    /// Upper bound of the log10(alpha) genes only (default: --gene-max). With --beta-min it
    /// bounds the loop's aggressiveness: alpha / beta <= 10^(alpha_max - beta_min).
    #[arg(long, allow_negative_numbers = true)]
    pub alpha_max: Option<f64>,
    /// Lower bound of the log10(beta) genes only (default: --gene-min).
    #[arg(long, allow_negative_numbers = true)]
    pub beta_min: Option<f64>,
    /// Fixed weights (TOML with `alpha = [6 numbers]`, `beta = [6 numbers]`): no GA.
    #[arg(long)]
    pub weights: Option<PathBuf>,
    /// Compensator sample time (s) for a continuous plant; default one rotor revolution
    /// (2 pi / omega_rad_s of plant.toml), the harmonic filter's rate.
    #[arg(long)]
    pub sample_time_s: Option<f64>,
    /// Measurement noise of the harmonics, fraction of y_max.
    #[arg(long, default_value_t = 0.02)]
    pub meas_noise: f64,
    /// Random-walk step of the baseline disturbance per sample, fraction of y_max.
    #[arg(long, default_value_t = 0.005)]
    pub dist_walk: f64,
    /// Process noise entering with the inputs, fraction of u_max.
    #[arg(long, default_value_t = 0.01)]
    pub input_noise: f64,
    /// Weight of the dc sensitivity in the GA's objective (the mean residual ratio for a
    /// disturbance of random direction), >= 0; 0 (default): the residual for the baseline only.
    #[arg(long, default_value_t = 0.0)]
    pub sensitivity_weight: f64,
    /// Weight of the measured steady state in the GA's objective (the design's steady state on
    /// the plant folder's measured quasi-static gain, quasi_static_gain.mtx, when it has one),
    /// >= 0; 0: off.
    #[arg(long, default_value_t = 1.0)]
    pub measured_weight: f64,
    #[command(flatten)]
    pub backend: BackendArg,
}

fn tune_error(e: TuneError) -> anyhow::Error {
    match e {
        TuneError::Compute(c) => compute_error(c),
        other => anyhow::Error::new(other),
    }
}

pub fn run(a: DesignArgs) -> anyhow::Result<i32> {
    // Flags first, then the files: nothing is written before every input is known good.
    if a.ga_pop < 4 {
        return Err(bad_input(format!(
            "--ga-pop {}: the population must be >= 4",
            a.ga_pop
        )));
    }
    if !(a.ga_amp_limit_deg.is_finite() && a.ga_amp_limit_deg > 0.0) {
        return Err(bad_input(format!(
            "--ga-amp-limit-deg {}: the HHC amplitude limit must be finite and > 0 deg",
            a.ga_amp_limit_deg
        )));
    }
    let (alpha_max, beta_min) = (
        a.alpha_max.unwrap_or(a.gene_max),
        a.beta_min.unwrap_or(a.gene_min),
    );
    let bounds = gene_bounds(a.gene_min, a.gene_max, alpha_max, beta_min).map_err(|m| {
        bad_input(format!(
            "--gene-min {} / --gene-max {} / --alpha-max {alpha_max} / --beta-min {beta_min}: {m}",
            a.gene_min, a.gene_max
        ))
    })?;
    check_term_weight(a.sensitivity_weight).map_err(|m| {
        bad_input(format!(
            "--sensitivity-weight {}: {m}",
            a.sensitivity_weight
        ))
    })?;
    check_term_weight(a.measured_weight)
        .map_err(|m| bad_input(format!("--measured-weight {}: {m}", a.measured_weight)))?;
    let noise = NoiseOptions {
        meas_noise_rel: a.meas_noise,
        dist_walk_rel: a.dist_walk,
        input_noise_rel: a.input_noise,
    };
    noise.validate("--meas-noise / --dist-walk / --input-noise")?;
    let plant = Plant::read(&a.plant)?;
    let fixed: Option<Weights> = match &a.weights {
        Some(p) => {
            let w: Weights = hhc::model::read_toml(p)?;
            w.validate(&p.display().to_string())?;
            Some(w)
        }
        None => None,
    };
    let dt = a.sample_time_s.unwrap_or_else(|| plant.sample_time_s());
    if !(dt.is_finite() && dt > 0.0) {
        return Err(bad_input(format!(
            "--sample-time-s {dt}: must be finite and > 0"
        )));
    }
    let problem = LqgProblem::from_plant(&plant, dt)?;
    let est = lqg::kalman(&problem, &noise)?;

    let mut opts = TuneOptions::new();
    opts.ga.population = a.ga_pop;
    opts.ga.generations = a.ga_gens;
    opts.ga.seed = a.seed;
    (opts.ga.lower, opts.ga.upper) = bounds;
    opts.fitness.amp_limit_rad = a.ga_amp_limit_deg.to_radians();
    opts.backend = a.backend.backend;
    opts.sensitivity_weight = a.sensitivity_weight;
    opts.measured_weight = a.measured_weight;
    opts.measured_gain = plant.quasi_static.clone();

    let (design, eval, ga) = match fixed {
        Some(w) => {
            let d = lqg::design(&problem, &est, &w)?;
            let e = hhc::hhc::ga::tune::steady_fitness(&problem, &d, &opts.fitness)?;
            (d, e, None)
        }
        None => {
            let check = LqgProblem::check_of(&plant, dt)?;
            let r = tune(&problem, &est, &opts, check.as_ref()).map_err(tune_error)?;
            (r.design, r.eval, Some((r.ga, r.candidates)))
        }
    };
    let source = match &ga {
        Some(_) => format!(
            "GA: population {}, generations {}, seed {}, genes in [{}, {}], limit {} deg, \
             backend {}",
            a.ga_pop, a.ga_gens, a.seed, a.gene_min, a.gene_max, a.ga_amp_limit_deg, opts.backend
        ),
        None => format!(
            "fixed weights from {}",
            a.weights
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default()
        ),
    };
    let meta = DesignFile {
        sample_time_s: dt,
        weights: design.weights,
        noise,
        u_opt_rad: design.u_opt,
        y_opt: design.y_opt,
        fitness: eval.fitness,
        residual: eval.residual,
        max_amp_deg: eval.max_amp_rad.to_degrees(),
        plant: a.plant.display().to_string(),
        source,
    };
    super::create_out_dir(&a.out)?;
    lqg::write_design(&a.out, &meta, &design)?;
    if let Some((ga, cands)) = &ga {
        hhc::hhc::ga::output::write_tuning(&a.out, &ga.history, cands)?;
    }
    println!(
        "design: residual {:.4e} of the baseline, max HHC amplitude {:.3} deg, fitness {:.4e}; \
         written to {}",
        eval.residual,
        eval.max_amp_rad.to_degrees(),
        eval.fitness,
        a.out.display()
    );
    Ok(0)
}
