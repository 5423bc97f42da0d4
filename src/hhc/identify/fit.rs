//! Fit report and output files of the identification (thesis Figs. 3.3-3.11).
//!
//! The fit of a model to a measured channel is MATLAB's normalized root-mean-square fit
//! `100 (1 - ||y - y^|| / ||y - mean(y)||)` (%), per input-output pair, for the full and the
//! reduced model. The control authority of input `j` on output `i` is the steady-state gain
//! `G_ij(0)` (output unit per rad), from the model's `dcgain`.
//!
//! Files ([`write_identification`]):
//! ```text
//! DIR/plant.toml, DIR/full/*.mtx, DIR/reduced/*.mtx   the plant folder (super::super::plant)
//! DIR/fit.csv            model,input,output,nrmse_fit_pct,rms_residual (output unit)
//! DIR/authority.csv      input,output,dc_gain_full_per_rad,dc_gain_reduced_per_rad,measured_final_per_rad
//! DIR/step_<input>.csv   t_s, then <output>_<unit>_{measured,full,reduced} per output
//! DIR/step_<input>.svg   one panel per output: measured, full, reduced
//! ```

use super::{IdentError, StepData};
use crate::control::StateSpace;
use crate::hhc::plant::Plant;
use crate::io::write_atomic;
use crate::report::svg::{self, Panel, Series};
use std::path::Path;

/// NRMSE fit (%) of `y_hat` to `y`: `100 (1 - ||y - y_hat|| / ||y - mean(y)||)`. A constant `y`
/// gives 100 when matched exactly and `-inf` otherwise.
pub fn nrmse_fit_pct(y: &[f64], y_hat: &[f64]) -> f64 {
    let mean = y.iter().sum::<f64>() / y.len().max(1) as f64;
    let err = y
        .iter()
        .zip(y_hat)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    let spread = y.iter().map(|a| (a - mean).powi(2)).sum::<f64>().sqrt();
    if spread > 0.0 {
        100.0 * (1.0 - err / spread)
    } else if err == 0.0 {
        100.0
    } else {
        f64::NEG_INFINITY
    }
}

/// One line of `fit.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct FitRow {
    /// Model label (`full`, `reduced`).
    pub model: String,
    /// Input index.
    pub input: usize,
    /// Output index.
    pub output: usize,
    /// NRMSE fit (%).
    pub nrmse_fit_pct: f64,
    /// Root-mean-square residual `||y - y^|| / sqrt(samples)` (the output's unit): with sensor
    /// noise, at best the noise's standard deviation in the response.
    pub rms_residual: f64,
}

/// Fit of each model on each channel, and the models' simulated step responses.
#[derive(Debug, Clone)]
pub struct FitReport {
    /// Rows, model by model, input-major.
    pub rows: Vec<FitRow>,
    /// `(label, simulated responses)` per model.
    pub simulated: Vec<(String, StepData)>,
}

impl FitReport {
    /// Smallest fit (%) of the model `label` over all channels.
    pub fn worst(&self, label: &str) -> f64 {
        self.rows
            .iter()
            .filter(|r| r.model == label)
            .map(|r| r.nrmse_fit_pct)
            .fold(f64::INFINITY, f64::min)
    }
}

impl FitReport {
    /// One fit (%) of model `label` over every channel of `data` at once: the NRMSE fit of all
    /// responses stacked, each output divided by its `scale` (e.g. the plant's `y_max`) so that
    /// forces and moments count alike. Unlike [`Self::worst`], a channel with almost no response
    /// (whose own fit can be far below zero on rounding-size errors) weighs as little as it
    /// moves. NaN for an unknown label.
    pub fn overall(&self, label: &str, data: &StepData, scale: &[f64]) -> f64 {
        let Some((_, sim)) = self.simulated.iter().find(|(l, _)| l == label) else {
            return f64::NAN;
        };
        let (mut err, mut spread) = (0.0, 0.0);
        for (y, yh) in data.y.iter().zip(&sim.y) {
            for i in 0..y.ncols() {
                let s = scale.get(i).copied().unwrap_or(1.0);
                let mean = y.column(i).mean();
                for k in 0..y.nrows() {
                    err += ((y[(k, i)] - yh[(k, i)]) / s).powi(2);
                    spread += ((y[(k, i)] - mean) / s).powi(2);
                }
            }
        }
        if spread > 0.0 {
            100.0 * (1.0 - (err / spread).sqrt())
        } else {
            f64::NAN
        }
    }
}

/// Simulate each model's step responses and score them against `data`.
pub fn fit_report(
    data: &StepData,
    models: &[(&str, &StateSpace)],
) -> Result<FitReport, IdentError> {
    let mut rows = Vec::new();
    let mut simulated = Vec::new();
    for (label, sys) in models {
        let sim = data.simulate(sys)?;
        for j in 0..data.ninputs() {
            for i in 0..data.noutputs() {
                let y: Vec<f64> = data.y[j].column(i).iter().copied().collect();
                let yh: Vec<f64> = sim.y[j].column(i).iter().copied().collect();
                rows.push(FitRow {
                    model: label.to_string(),
                    input: j,
                    output: i,
                    nrmse_fit_pct: nrmse_fit_pct(&y, &yh),
                    rms_residual: (y.iter().zip(&yh).map(|(a, b)| (a - b).powi(2)).sum::<f64>()
                        / y.len().max(1) as f64)
                        .sqrt(),
                });
            }
        }
        simulated.push((label.to_string(), sim));
    }
    Ok(FitReport { rows, simulated })
}

/// Unit suffixes of the HHC outputs in column names (docs/architecture.md order).
pub const OUTPUT_UNITS: [&str; 6] = ["n", "n", "nm", "nm", "nm", "nm"];

/// Write the plant folder, `fit.csv`, `authority.csv` and the step-response CSVs and SVGs for the
/// HHC plant (6 inputs named [`crate::hhc::INPUT_NAMES`], 6 outputs [`crate::hhc::OUTPUT_NAMES`]).
pub fn write_identification(
    dir: &Path,
    plant: &Plant,
    data: &StepData,
) -> anyhow::Result<FitReport> {
    use crate::hhc::{INPUT_NAMES, OUTPUT_NAMES};
    if data.ninputs() != 6 || data.noutputs() != 6 {
        anyhow::bail!(
            "the HHC identification needs 6 inputs and 6 outputs, the data have {} and {}",
            data.ninputs(),
            data.noutputs()
        );
    }
    let report = fit_report(data, &[("full", &plant.full), ("reduced", &plant.reduced)])?;
    std::fs::create_dir_all(dir)?;
    plant.write(dir)?;
    write_atomic(dir.join("fit.csv"), |w| {
        writeln!(w, "model,input,output,nrmse_fit_pct,rms_residual")?;
        for r in &report.rows {
            writeln!(
                w,
                "{},{},{},{:.6},{:.6e}",
                r.model,
                INPUT_NAMES[r.input],
                OUTPUT_NAMES[r.output],
                r.nrmse_fit_pct,
                r.rms_residual
            )?;
        }
        Ok(())
    })?;
    let g_full = plant.full.dcgain()?;
    let g_red = plant.reduced.dcgain()?;
    write_atomic(dir.join("authority.csv"), |w| {
        writeln!(
            w,
            "input,output,dc_gain_full_per_rad,dc_gain_reduced_per_rad,measured_final_per_rad"
        )?;
        for j in 0..6 {
            for i in 0..6 {
                let last = data.y[j][(data.samples() - 1, i)] / data.amplitude[j];
                writeln!(
                    w,
                    "{},{},{:.9e},{:.9e},{:.9e}",
                    INPUT_NAMES[j],
                    OUTPUT_NAMES[i],
                    g_full[(i, j)],
                    g_red[(i, j)],
                    last
                )?;
            }
        }
        Ok(())
    })?;
    let t = data.times();
    for (j, name) in INPUT_NAMES.iter().enumerate() {
        write_atomic(dir.join(format!("step_{name}.csv")), |w| {
            write!(w, "t_s")?;
            for (i, o) in OUTPUT_NAMES.iter().enumerate() {
                for kind in ["measured", "full", "reduced"] {
                    write!(w, ",{o}_{}_{kind}", OUTPUT_UNITS[i])?;
                }
            }
            writeln!(w)?;
            for (k, tk) in t.iter().enumerate() {
                write!(w, "{tk:.9e}")?;
                for i in 0..6 {
                    write!(
                        w,
                        ",{:.9e},{:.9e},{:.9e}",
                        data.y[j][(k, i)],
                        report.simulated[0].1.y[j][(k, i)],
                        report.simulated[1].1.y[j][(k, i)]
                    )?;
                }
                writeln!(w)?;
            }
            Ok(())
        })?;
        let panels: Vec<Panel> = (0..6)
            .map(|i| {
                let line = |label: &str, src: &StepData, dashed| Series {
                    label: label.into(),
                    points: t
                        .iter()
                        .enumerate()
                        .map(|(k, &tk)| (tk, src.y[j][(k, i)]))
                        .collect(),
                    dashed,
                    markers: false,
                    reference: false,
                };
                Panel {
                    title: format!("step in {name}: {}", OUTPUT_NAMES[i]),
                    x_label: "t (s)".into(),
                    y_label: format!("{} ({})", OUTPUT_NAMES[i], if i < 2 { "N" } else { "N m" }),
                    series: vec![
                        line("measured", data, false),
                        line("full", &report.simulated[0].1, true),
                        line("reduced", &report.simulated[1].1, true),
                    ],
                }
            })
            .collect();
        svg::write(&panels, &dir.join(format!("step_{name}.svg")))?;
    }
    Ok(report)
}
