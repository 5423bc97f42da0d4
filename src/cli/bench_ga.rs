//! `hhc bench ga [--plant DIR] [--population N] [--no-check] [--dump DIR]`: the GA's batched
//! fitness on an identified plant folder, set up as `hhc design` sets it up (the reduced model is
//! the design plant, the full model the check plant the loop is closed on, the default Kalman
//! noise), timed on the backend; `--dump` writes the kernel's arrays, the candidates and their
//! fitness for `benches/peers/ga_fitness_numpy.py`.

use super::BackendArg;
use anyhow::Context;
use hhc::compute::ga_fitness::{self, Eval, FitnessParams, PlantData, GENES};
use hhc::error::bad_input;
use hhc::hhc::lqg;
use hhc::hhc::plant::Plant;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct GaArgs {
    /// Plant folder written by `hhc identify` (plant.toml, reduced/, full/).
    #[arg(long, default_value = "data/plants/uh60a_c8513")]
    pub plant: PathBuf,
    /// Candidates per population (random genes in [-3, 3], seeded).
    #[arg(long, default_value_t = 1024)]
    pub population: usize,
    /// Close the loop on the design plant instead of the full model.
    #[arg(long)]
    pub no_check: bool,
    /// Minimum timed duration (s).
    #[arg(long, default_value_t = 2.0)]
    pub seconds: f64,
    /// Write the kernel's inputs and results as CSV files to this folder.
    #[arg(long)]
    pub dump: Option<PathBuf>,
    #[command(flatten)]
    pub backend: BackendArg,
}

pub fn run(a: GaArgs) -> anyhow::Result<i32> {
    if !(1..=10_000_000).contains(&a.population) {
        return Err(bad_input(format!(
            "--population {}: must be in 1..=10000000",
            a.population
        )));
    }
    if !(a.seconds.is_finite() && a.seconds > 0.0 && a.seconds <= 3600.0) {
        return Err(bad_input(format!(
            "--seconds {}: must be in (0, 3600]",
            a.seconds
        )));
    }
    let plant = Plant::read(&a.plant)?;
    let data = lqg::plant_folder_fitness(&plant, !a.no_check)?;
    let prm = FitnessParams::default();
    let genes = ga_fitness::seeded_candidates(a.population, 1);
    let backend = a.backend.backend;
    let eval = || ga_fitness::evaluate(backend, &data, &prm, &genes).map_err(super::compute_error);
    let evals = eval()?; // warm-up (pipeline build, first touch)
    let mut best = f64::INFINITY;
    let start = Instant::now();
    let mut reps = 0;
    while reps == 0 || start.elapsed().as_secs_f64() < a.seconds {
        let t = Instant::now();
        eval()?;
        best = best.min(t.elapsed().as_secs_f64());
        reps += 1;
    }
    let ok = evals.iter().filter(|e| e.ok).count();
    let loop_on = match &data.truth {
        Some(t) => format!(
            "the full model ({} states, {} nonzeros in A)",
            t.n,
            t.a_vals.len()
        ),
        None => "the design plant".to_string(),
    };
    println!(
        "ga fitness: {}: design plant {} states, loop on {loop_on}; {} candidates ({ok} stable), \
         {} steps, backend {}: best of {reps} {:.2} ms per population, {:.3e} candidates/s",
        a.plant.display(),
        data.n,
        genes.len(),
        prm.steps,
        where_it_runs(backend)?,
        best * 1e3,
        genes.len() as f64 / best
    );
    if let Some(dir) = &a.dump {
        dump(dir, &data, &prm, &genes, &evals)?;
        println!("wrote {}", dir.display());
    }
    Ok(0)
}

/// The adapter the fitness runs on, or the CPU with its thread count.
fn where_it_runs(backend: hhc::compute::Backend) -> anyhow::Result<String> {
    Ok(
        match hhc::compute::resolve(backend).map_err(super::compute_error)? {
            hhc::compute::Resolved::Gpu(ctx) => format!("gpu ({})", ctx.describe()),
            hhc::compute::Resolved::Cpu => format!(
                "cpu (lane-batched f32, {} threads)",
                rayon::current_num_threads()
            ),
        },
    )
}

/// Row-major values as one CSV line per row of `cols` entries.
fn write_rows(dir: &Path, name: &str, v: &[f64], cols: usize) -> anyhow::Result<()> {
    hhc::io::write_atomic(dir.join(name), |w| {
        for row in v.chunks(cols.max(1)) {
            let line: Vec<String> = row.iter().map(|x| format!("{x:e}")).collect();
            writeln!(w, "{}", line.join(","))?;
        }
        Ok(())
    })
}

fn dump(
    dir: &Path,
    p: &PlantData<f64>,
    prm: &FitnessParams,
    genes: &[[f64; GENES]],
    evals: &[Eval],
) -> anyhow::Result<()> {
    super::create_out_dir(dir)?;
    let n = p.n;
    for (name, v, cols) in [
        ("a.csv", &p.a, n),
        ("b.csv", &p.b, 6),
        ("c.csv", &p.c, n),
        ("d.csv", &p.d, 6),
        ("l.csv", &p.l, 6),
        ("pdc.csv", &p.pdc, 6),
        ("gdc.csv", &p.gdc, 6),
    ] {
        write_rows(dir, name, v, cols)?;
    }
    write_rows(dir, "y0.csv", &p.y0, 6)?;
    write_rows(dir, "y_scale.csv", &p.y_scale, 6)?;
    write_rows(dir, "u_scale.csv", &p.u_scale, 6)?;
    if let Some(t) = &p.truth {
        let mut a = vec![0.0; t.n * t.n];
        for i in 0..t.n {
            for q in t.a_rows[i]..t.a_rows[i + 1] {
                a[i * t.n + t.a_cols[q]] = t.a_vals[q];
            }
        }
        write_rows(dir, "truth_a.csv", &a, t.n)?;
        write_rows(dir, "truth_b.csv", &t.b, 6)?;
        write_rows(dir, "truth_c.csv", &t.c, t.n)?;
        write_rows(dir, "truth_d.csv", &t.d, 6)?;
    }
    let flat: Vec<f64> = genes.iter().flatten().copied().collect();
    write_rows(dir, "genes.csv", &flat, GENES)?;
    hhc::io::write_atomic(dir.join("fitness.csv"), |w| {
        writeln!(w, "fitness,residual,max_amp_rad,ok")?;
        for e in evals {
            writeln!(
                w,
                "{:e},{:e},{:e},{}",
                e.fitness,
                e.residual,
                e.max_amp_rad,
                u8::from(e.ok)
            )?;
        }
        Ok(())
    })?;
    hhc::io::write_atomic(dir.join("params.csv"), |w| {
        writeln!(
            w,
            "steps,window,sda_iters,amp_limit_rad,amp_penalty,diverged_ratio,fail_fitness"
        )?;
        writeln!(
            w,
            "{},{},{},{:e},{:e},{:e},{:e}",
            prm.steps,
            prm.window,
            prm.sda_iters,
            prm.amp_limit_rad,
            prm.amp_penalty,
            prm.diverged_ratio,
            prm.fail_fitness
        )?;
        Ok(())
    })
    .context("GA bench dump")
}
