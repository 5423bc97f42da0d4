//! The files of a GA tuning run ([`super::tune::TuneResult`]): `ga_history.csv`
//! (`generation,best,mean,evaluations`), `ga_convergence.svg` (best and mean fitness, log10, per
//! generation) and `ga_candidates.csv` (the candidates re-synthesized in f64 with their GA and
//! exact fitness, residual, largest amplitude and weights; NaN where the f64 design failed or the
//! check plant rejected it). Written atomically, each on its own.

use super::tune::Candidate;
use super::GenerationStats;
use crate::io::write_atomic;
use crate::report::svg::{self, Panel, Series};
use std::path::Path;

/// Write the three files of a tuning run into `dir` (which must exist).
pub fn write_tuning(
    dir: &Path,
    history: &[GenerationStats],
    candidates: &[Candidate],
) -> anyhow::Result<()> {
    write_atomic(dir.join("ga_history.csv"), |w| {
        writeln!(w, "generation,best,mean,evaluations")?;
        for s in history {
            writeln!(
                w,
                "{},{:e},{:e},{}",
                s.generation, s.best, s.mean, s.evaluations
            )?;
        }
        Ok(())
    })?;
    let line = |label: &str, f: &dyn Fn(&GenerationStats) -> f64, dashed| Series {
        label: label.into(),
        points: history
            .iter()
            .map(|s| (s.generation as f64, f(s).log10()))
            .collect(),
        dashed,
        markers: false,
        reference: false,
    };
    let panel = Panel {
        title: "GA convergence (LQG weights)".into(),
        x_label: "generation".into(),
        y_label: "log10 fitness (-)".into(),
        series: vec![
            line("best", &|s| s.best, false),
            line("mean", &|s| s.mean, true),
        ],
    };
    svg::write(&[panel], &dir.join("ga_convergence.svg"))?;
    write_atomic(dir.join("ga_candidates.csv"), |w| {
        write!(w, "rank,ga_fitness,exact_fitness,residual,max_amp_deg")?;
        for i in 1..=6 {
            write!(w, ",alpha_{i}")?;
        }
        for i in 1..=6 {
            write!(w, ",beta_{i}")?;
        }
        writeln!(w)?;
        for (k, c) in candidates.iter().enumerate() {
            let (f, r, m) = match &c.exact {
                Ok(e) => (e.fitness, e.residual, e.max_amp_rad.to_degrees()),
                Err(_) => (f64::NAN, f64::NAN, f64::NAN),
            };
            write!(w, "{},{:e},{:e},{:e},{:e}", k + 1, c.ga_fitness, f, r, m)?;
            for v in c.weights.alpha.iter().chain(&c.weights.beta) {
                write!(w, ",{v:e}")?;
            }
            writeln!(w)?;
        }
        Ok(())
    })
}
