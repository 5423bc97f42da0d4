//! Wake runs: a rotor model, wake options, a number of revolutions and an output folder. Progress
//! goes to a [`RunProgress`] the caller implements. The study files `sweeps/wake_*.toml` are sweep
//! files (docs/sweeps.md) of the `wake` kind ([`crate::sweep::kinds::wake`]).

use super::average::{TipAverage, TipMeanCurve};
use super::eval::Evaluator;
use super::output;
use super::rotor::FreeWake;
use super::run::RunSummary;
use crate::compute::Backend;
use crate::error::InputError;
use crate::io::write_atomic;
use crate::model::rotor::{RotorModel, WakeOptions};
use serde::Deserialize;
use std::path::Path;

/// Hover (flight condition ignored, zero free stream) or forward flight (the model's `[flight]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Isolated rotor in hover.
    Hover,
    /// The model's flight condition (speed > 0).
    Forward,
}

/// One step of a run, as reported to a [`RunProgress`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Steps taken.
    pub step: u64,
    /// Steps of the run.
    pub total: u64,
    /// Revolutions marched.
    pub revolutions: f64,
    /// True on the last step of a whole revolution.
    pub revolution_done: bool,
    /// Thrust coefficient of this step.
    pub ct: f64,
    /// Segments in this step's evaluation.
    pub segments: usize,
    /// Wall time since the first step (s).
    pub elapsed_s: f64,
    /// Wall time of this step (s).
    pub step_s: f64,
}

/// A run's series for its plots, as plain numbers (drawn by `crate::report::wake`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunRecord {
    /// (revolutions marched, C_T) after every step.
    pub ct_history: Vec<(f64, f64)>,
    /// The averaging window's mean tip-vortex trajectory, when one was asked for.
    pub tip_mean: Option<TipMeanCurve>,
}

/// Receives a run's progress; the library prints none (the CLI draws a bar or writes lines).
pub trait RunProgress {
    /// Before the first step.
    fn start(&mut self, _total_steps: u64) {}
    /// After every step.
    fn step(&mut self, _s: &StepReport) {}
    /// After the last step.
    fn finish(&mut self) {}
}

/// Reports nothing.
pub struct Quiet;

impl RunProgress for Quiet {}

/// Everything a run needs.
#[derive(Debug, Clone)]
pub struct RunConfig {
    /// The rotor (validated).
    pub model: RotorModel,
    /// Wake options (validated).
    pub opts: WakeOptions,
    /// Hover or forward flight.
    pub mode: Mode,
    /// Revolutions to march.
    pub revs: f64,
    /// Compute backend for the direct sum.
    pub backend: Backend,
    /// Snapshot interval (revolutions).
    pub vtp_every_revs: Option<f64>,
    /// Averaging window at the end of the run (revolutions, at most `revs`), written to
    /// `tip_vortex_mean.csv` ([`super::average`]).
    pub average_revs: Option<f64>,
}

impl RunConfig {
    /// Check and assemble a run.
    pub fn new(
        mut model: RotorModel,
        mode: Mode,
        revs: f64,
        backend: Backend,
        vtp_every_revs: Option<f64>,
    ) -> Result<Self, InputError> {
        if !(revs.is_finite() && revs > 0.0 && revs <= 1000.0) {
            return Err(InputError(format!("revs = {revs} must be in (0, 1000]")));
        }
        if let Some(v) = vtp_every_revs {
            if !(v.is_finite() && v > 0.0) {
                return Err(InputError(format!("vtp_every_revs = {v} must be > 0")));
            }
        }
        match mode {
            Mode::Hover => model.flight = Default::default(),
            Mode::Forward => {
                if model.flight.speed_m_s <= 0.0 {
                    return Err(InputError(
                        "forward flight needs flight.speed_m_s > 0 in the rotor model".into(),
                    ));
                }
            }
        }
        model.validate()?;
        Ok(Self {
            opts: model.wake.clone(),
            model,
            mode,
            revs,
            backend,
            vtp_every_revs,
            average_revs: None,
        })
    }

    /// Set the averaging window (revolutions, in (0, revs]).
    pub fn with_average_revs(mut self, average_revs: Option<f64>) -> Result<Self, InputError> {
        if let Some(a) = average_revs {
            if !(a.is_finite() && a > 0.0 && a <= self.revs) {
                return Err(InputError(format!(
                    "average_revs = {a} must be in (0, revs = {}]",
                    self.revs
                )));
            }
        }
        self.average_revs = average_revs;
        Ok(self)
    }

    /// The evaluator the options ask for.
    pub fn evaluator(&self) -> Evaluator {
        Evaluator::for_options(&self.opts, self.backend)
    }

    /// Run and write `wake.vtp`, `wake_rev*.vtp` snapshots, `tip_vortex.csv`, `disk_inflow.csv`
    /// and `history.csv` (and `tip_vortex_mean.csv` with an averaging window) into `out`,
    /// reporting progress to `progress`. The plots of the run are drawn from the returned
    /// [`RunRecord`] by `crate::report::wake::write`.
    pub fn run(
        &self,
        out: &Path,
        progress: &mut dyn RunProgress,
    ) -> anyhow::Result<(RunSummary, RunRecord)> {
        std::fs::create_dir_all(out)
            .map_err(|e| anyhow::anyhow!("cannot create output folder {}: {e}", out.display()))?;
        let mut w = FreeWake::new(&self.model, &self.opts, self.evaluator())?;
        let per_rev = 360.0 / self.opts.numerics.dpsi_deg;
        let total = (self.revs * per_rev).round() as u64;
        progress.start(total);
        let snap = self
            .vtp_every_revs
            .map(|r| ((r * per_rev).round() as usize).max(1));
        let mut history = Vec::with_capacity(total as usize);
        let mut snap_err = None;
        let mut clock = std::time::Instant::now();
        let start = clock;
        let per_rev_steps = (per_rev.round() as usize).max(1);
        let mut clipped_before = 0usize;
        let window = self
            .average_revs
            .map(|a| ((a * per_rev).round() as u64).clamp(1, total));
        let mut avg = TipAverage::new();
        let mut summary = w.run_revs(self.revs, |w| {
            if window.is_some_and(|n| w.steps() as u64 + n > total) {
                avg.add(w);
            }
            let step_s = clock.elapsed().as_secs_f64();
            clock = std::time::Instant::now();
            history.push([
                w.steps() as f64,
                w.psi().to_degrees(),
                w.loads().ct,
                w.loads().cq,
                w.loads().gamma_max_m2_s,
                w.counters().last_segments as f64,
                step_s,
                (w.counters().clipped - clipped_before) as f64,
            ]);
            clipped_before = w.counters().clipped;
            progress.step(&StepReport {
                step: w.steps() as u64,
                total,
                revolutions: w.steps() as f64 / per_rev,
                revolution_done: w.steps() % per_rev_steps == 0,
                ct: w.loads().ct,
                segments: w.counters().last_segments,
                elapsed_s: start.elapsed().as_secs_f64(),
                step_s,
            });
            if let Some(k) = snap {
                if w.steps() % k == 0 && snap_err.is_none() {
                    let p = out.join(format!("wake_step{:06}.vtp", w.steps()));
                    if let Err(e) = output::write_vtp(w, &p) {
                        snap_err = Some(e);
                    }
                }
            }
        })?;
        progress.finish();
        if let Some(e) = snap_err {
            return Err(e);
        }
        output::write_vtp(&w, &out.join("wake.vtp"))?;
        output::write_tip_csv(&w, &out.join("tip_vortex.csv"))?;
        output::write_disk_csv(&w, &out.join("disk_inflow.csv"), 20, 36)?;
        let mut record = RunRecord::default();
        if window.is_some() {
            let hover = self.mode == Mode::Hover;
            avg.write_csv(&w, hover, &out.join("tip_vortex_mean.csv"))?;
            record.tip_mean = Some(avg.curve(&w, hover));
            summary.mean = Some((avg.ct(), avg.cq()));
        }
        write_atomic(out.join("history.csv"), |o| {
            writeln!(
                o,
                "step,psi_deg,ct,cq,gamma_max_m2_s,segments,step_wall_s,clipped"
            )?;
            for h in &history {
                writeln!(
                    o,
                    "{},{:.4},{:.8e},{:.8e},{:.6e},{},{:.4},{}",
                    h[0] as usize, h[1], h[2], h[3], h[4], h[5] as usize, h[6], h[7] as usize
                )?;
            }
            Ok(())
        })?;
        record.ct_history = history.iter().map(|h| (h[0] / per_rev, h[2])).collect();
        if matches!(
            self.opts.numerics.evaluator,
            crate::model::rotor::WakeEvaluator::TreeChecked { .. }
        ) {
            eprintln!(
                "tree-checked: {} of {} velocity evaluations exceeded the tolerance at the sampled targets and were redone with the core bound",
                w.counters().checked_fallbacks, w.counters().evaluations
            );
        }
        if w.counters().clipped > 0 {
            eprintln!(
                "warning: the blow-up guard clipped {} node velocities to {} x Omega R (per step: history.csv, column clipped)",
                w.counters().clipped, self.opts.numerics.max_induced_over_tip_speed
            );
        }
        if let Some(b) = crate::io::peak_rss_bytes() {
            eprintln!(
                "peak resident memory {:.1} MiB ({} segments in the last evaluation)",
                b as f64 / (1u64 << 20) as f64,
                w.counters().last_segments
            );
        }
        if w.counters().capped_cores > 0 {
            eprintln!(
                "warning: {} core radii reached wake.max_core_radius_over_r = {} (filament strain correction stopped there)",
                w.counters().capped_cores, self.opts.physics.max_core_radius_over_r
            );
        }
        Ok((summary, record))
    }
}
