//! Wake runs as the CLI makes them: a rotor model, wake options, a number of revolutions and an
//! output folder; and the small study file (`sweeps/wake_*.toml`, documented in docs/wake.md)
//! that points at a rotor model and sets the run.

use super::average::TipAverage;
use super::eval::Evaluator;
use super::output;
use super::rotor::FreeWake;
use super::run::RunSummary;
use crate::compute::Backend;
use crate::error::InputError;
use crate::io::write_atomic;
use crate::model::rotor::{RotorModel, WakeOptions};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Hover (flight condition ignored, zero free stream) or forward flight (the model's `[flight]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Isolated rotor in hover.
    Hover,
    /// The model's flight condition (speed > 0).
    Forward,
}

/// How a run reports progress on stderr.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// A progress bar (interactive terminal).
    Bar,
    /// One line per revolution (logs, batch jobs): step, C_T, segments, elapsed time and the
    /// last step's time.
    Lines,
    /// Nothing.
    Quiet,
}

/// A wake study file.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WakeStudy {
    /// Rotor model file, relative to the study file.
    pub model: PathBuf,
    /// `hover` or `forward`.
    pub mode: Mode,
    /// Revolutions to march (> 0).
    pub revs: f64,
    /// Override of the model's collective (deg).
    #[serde(default)]
    pub collective_deg: Option<f64>,
    /// Write a `.vtp` snapshot every this many revolutions (the final geometry is always written).
    #[serde(default)]
    pub vtp_every_revs: Option<f64>,
    /// Average the tip-vortex trajectory and C_T, C_Q over the last this many revolutions
    /// (`tip_vortex_mean.csv`).
    #[serde(default)]
    pub average_revs: Option<f64>,
    /// Wake options; replaces the model's `[wake]` table when present.
    #[serde(default)]
    pub wake: Option<WakeOptions>,
}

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

impl WakeStudy {
    /// Read a study file and the model it names.
    pub fn load(path: &Path, backend: Backend) -> Result<RunConfig, InputError> {
        let s: WakeStudy = crate::model::read_toml(path)?;
        let base = path.parent().unwrap_or(Path::new("."));
        let mut model: RotorModel = crate::model::read_toml(&base.join(&s.model))?;
        if let Some(c) = s.collective_deg {
            if !(c.is_finite() && c.abs() <= 60.0) {
                return Err(InputError(format!(
                    "{}: collective_deg = {c} must be within +-60",
                    path.display()
                )));
            }
            model.control.collective_deg = c;
        }
        if let Some(w) = s.wake {
            model.wake = w;
        }
        RunConfig::new(model, s.mode, s.revs, backend, s.vtp_every_revs)
            .and_then(|c| c.with_average_revs(s.average_revs))
            .map_err(|e| InputError(format!("{}: {}", path.display(), e.0)))
    }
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
    /// and `history.csv` into `out`, reporting progress on stderr as `progress` says.
    pub fn run(&self, out: &Path, progress: Progress) -> anyhow::Result<RunSummary> {
        std::fs::create_dir_all(out)
            .map_err(|e| anyhow::anyhow!("cannot create output folder {}: {e}", out.display()))?;
        let mut w = FreeWake::new(&self.model, &self.opts, self.evaluator())?;
        let per_rev = 360.0 / self.opts.dpsi_deg;
        let total = (self.revs * per_rev).round() as u64;
        let bar = if progress == Progress::Bar {
            let b = indicatif::ProgressBar::new(total);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:40}] {pos}/{len} steps, {msg}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b
        } else {
            indicatif::ProgressBar::hidden()
        };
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
            if window.is_some_and(|n| w.steps as u64 + n > total) {
                avg.add(w);
            }
            let step_s = clock.elapsed().as_secs_f64();
            clock = std::time::Instant::now();
            history.push([
                w.steps as f64,
                w.psi.to_degrees(),
                w.loads.ct,
                w.loads.cq,
                w.loads.gamma_max_m2_s,
                w.last_segments as f64,
                step_s,
                (w.clipped - clipped_before) as f64,
            ]);
            clipped_before = w.clipped;
            bar.set_position(w.steps as u64);
            if progress == Progress::Lines && w.steps % per_rev_steps == 0 {
                let el = start.elapsed().as_secs_f64();
                eprintln!(
                    "revolution {:.0}: step {}/{total}, C_T {:.5}, {} segments, {el:.0} s elapsed, last step {step_s:.2} s",
                    w.steps as f64 / per_rev,
                    w.steps,
                    w.loads.ct,
                    w.last_segments
                );
            }
            bar.set_message(format!(
                "C_T {:.5}, {} segments",
                w.loads.ct, w.last_segments
            ));
            if let Some(k) = snap {
                if w.steps % k == 0 && snap_err.is_none() {
                    let p = out.join(format!("wake_step{:06}.vtp", w.steps));
                    if let Err(e) = output::write_vtp(w, &p) {
                        snap_err = Some(e);
                    }
                }
            }
        })?;
        bar.finish_and_clear();
        if let Some(e) = snap_err {
            return Err(e);
        }
        output::write_vtp(&w, &out.join("wake.vtp"))?;
        output::write_tip_csv(&w, &out.join("tip_vortex.csv"))?;
        output::write_disk_csv(&w, &out.join("disk_inflow.csv"), 20, 36)?;
        if window.is_some() {
            let hover = self.mode == Mode::Hover;
            avg.write_csv(&w, hover, &out.join("tip_vortex_mean.csv"))?;
            crate::report::svg::write(&avg.panels(&w, hover), &out.join("tip_vortex_mean.svg"))?;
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
        let ct_plot = crate::report::svg::Panel {
            title: format!("thrust coefficient per step ({} steps)", history.len()),
            x_label: "revolutions".into(),
            y_label: "C_T".into(),
            series: vec![crate::report::svg::Series {
                label: "free wake".into(),
                points: history.iter().map(|h| (h[0] / per_rev, h[2])).collect(),
                dashed: false,
            }],
        };
        crate::report::svg::write(&[ct_plot], &out.join("history.svg"))?;
        if self.opts.velocity == crate::model::rotor::WakeVelocity::TreeChecked {
            eprintln!(
                "tree-checked: {} of {} velocity evaluations exceeded the tolerance at the sampled targets and were redone with the core bound",
                w.checked_fallbacks, w.evaluations
            );
        }
        if w.clipped > 0 {
            eprintln!(
                "warning: the blow-up guard clipped {} node velocities to {} x Omega R (per step: history.csv, column clipped)",
                w.clipped, self.opts.max_induced_over_tip_speed
            );
        }
        if let Some(b) = crate::io::peak_rss_bytes() {
            eprintln!(
                "peak resident memory {:.1} MiB ({} segments in the last evaluation)",
                b as f64 / (1u64 << 20) as f64,
                w.last_segments
            );
        }
        if w.capped_cores > 0 {
            eprintln!(
                "warning: {} core radii reached wake.max_core_radius_over_r = {} (filament strain correction stopped there)",
                w.capped_cores, self.opts.max_core_radius_over_r
            );
        }
        Ok(summary)
    }
}
