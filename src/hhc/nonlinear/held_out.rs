//! The study's controllers off their design point (issue #28 item 2): the plant and the
//! GA-tuned design of one flight condition, and the **same** three controllers (the open loop's
//! fixed gain `K`, the LQG compensator, the T-matrix with its `T`), run on the rotor re-trimmed at
//! other conditions. Nothing is re-identified or re-designed: what changes is the rotor the
//! controllers act on (its baseline vibration and its true gain), which is how a fixed HHC
//! design meets a flight envelope.
//!
//! Per condition the result is the three [`ControlRun`]s; [`write_held_out`] writes
//! `hhc_held_out.csv` (one row per condition, controller and component: the N/rev amplitudes
//! before and after, the reduction, the largest HHC input, revolutions, steady, and how HHC moved
//! the trim: the change of the mean thrust (%) and of the mean hub moments (N m) between the
//! baseline revolution and the last one) and the plots of reduction against advance ratio and
//! against C_W/sigma.

use super::control::ControlRun;
use super::output::{component_rows, mean_hub_change};
use super::study::{design_controllers, run_controllers, Stage, StudyOptions};
use super::NonlinearError;
use crate::hhc::lqg::{LqgDesign, LqgProblem};
use crate::hhc::plant::Plant;
use crate::io::write_atomic;
use crate::model::condition::Condition;
use crate::model::rotor::RotorModel;
use crate::report::svg::{self, Panel, Series};
use std::path::Path;

/// The controllers of a study at one held-out condition.
#[derive(Debug, Clone)]
pub struct HeldOut {
    /// The condition's label (its name or file).
    pub label: String,
    /// Its advance ratio (NaN when given as a speed).
    pub mu: f64,
    /// Its C_W / sigma (NaN when given as a thrust).
    pub cw_over_sigma: f64,
    /// Open loop, closed loop, T-matrix.
    pub runs: Vec<ControlRun>,
}

/// Trim rotor `m` at condition `c` (the study's step and trim limit) and run the study's three
/// controllers, made from its `plant` and `design` (sample time `sample_time_s`), on it;
/// `progress` sees the trim and each finished run.
#[allow(clippy::too_many_arguments)]
pub fn run_held_out(
    m: &RotorModel,
    c: &Condition,
    label: &str,
    plant: &Plant,
    design: &LqgDesign,
    sample_time_s: f64,
    opts: &StudyOptions,
    progress: &mut (dyn FnMut(Stage) + Send),
) -> Result<HeldOut, NonlinearError> {
    let tr = opts.trim(m, c, progress)?;
    let problem = LqgProblem::from_plant(plant, sample_time_s)?;
    let run = opts.run_options(&tr);
    let controllers = design_controllers(&problem, plant, design, &run)?;
    progress(Stage::Controllers);
    let runs = run_controllers(&tr, controllers, &run, progress)?;
    Ok(HeldOut {
        label: label.to_string(),
        mu: c.advance_ratio.unwrap_or(f64::NAN),
        cw_over_sigma: c.target.cw_over_sigma.unwrap_or(f64::NAN),
        runs,
    })
}

/// Write `dir/hhc_held_out.csv`, `dir/hhc_held_out_mu.svg` (reduction of fz, mx, my against
/// mu, over the conditions at the design's C_W/sigma) and `dir/hhc_held_out_cw.svg` (against
/// C_W/sigma at the design's mu), the design point (`design`) included in both.
pub fn write_held_out(dir: &Path, design: &HeldOut, held: &[HeldOut]) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)?;
    let all: Vec<(&HeldOut, bool)> = std::iter::once((design, true))
        .chain(held.iter().map(|h| (h, false)))
        .collect();
    write_atomic(dir.join("hhc_held_out.csv"), |w| {
        writeln!(
            w,
            "condition,design_point,mu,cw_over_sigma,controller,component,baseline_4p,controlled_4p,\
             reduction_pct,max_hhc_deg,revs,steady,thrust_change_pct,mean_mx_change_nm,mean_my_change_nm"
        )?;
        for (h, is_design) in &all {
            for r in &h.runs {
                let d = mean_hub_change(r);
                for (comp, b, c, red) in component_rows(r) {
                    writeln!(
                        w,
                        "{},{},{},{},{},{comp},{b:.6e},{c:.6e},{red:.4},{:.5},{},{},{:.5},{:.4},{:.4}",
                        h.label,
                        u8::from(*is_design),
                        h.mu,
                        h.cw_over_sigma,
                        r.controller,
                        r.max_hhc_rad.to_degrees(),
                        r.revs,
                        u8::from(r.steady),
                        d[0],
                        d[1],
                        d[2]
                    )?;
                }
            }
        }
        Ok(())
    })?;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
    // the conditions that share the design's `fixed` value, sorted by `x`
    let along = |x: fn(&HeldOut) -> f64, fixed: fn(&HeldOut) -> f64| {
        let mut v: Vec<&HeldOut> = all
            .iter()
            .map(|(h, _)| *h)
            .filter(|h| close(fixed(h), fixed(design)) && x(h).is_finite())
            .collect();
        v.sort_by(|a, b| x(a).total_cmp(&x(b)));
        v
    };
    let mu = |h: &HeldOut| h.mu;
    let cw = |h: &HeldOut| h.cw_over_sigma;
    let (along_mu, along_cw) = (along(mu, cw), along(cw, mu));
    let plot = |set: &[&HeldOut], x: fn(&HeldOut) -> f64, xl: &str, name: &str| {
        if set.len() < 2 {
            return Ok(());
        }
        let panels: Vec<Panel> = ["fz", "mx", "my"]
            .iter()
            .enumerate()
            .map(|(ci, comp)| Panel {
                title: format!(
                    "N/rev {comp} reduction, design at mu {}, C_W/sigma {}",
                    design.mu, design.cw_over_sigma
                ),
                x_label: xl.into(),
                y_label: "reduction (%)".into(),
                series: design
                    .runs
                    .iter()
                    .map(|r0| Series {
                        label: r0.controller.into(),
                        points: set
                            .iter()
                            .filter_map(|h| {
                                let r = h.runs.iter().find(|r| r.controller == r0.controller)?;
                                Some((x(h), r.reduction_pct()[ci]))
                            })
                            .collect(),
                        dashed: false,
                        markers: false,
                        reference: false,
                    })
                    .collect(),
            })
            .collect();
        svg::write(&panels, &dir.join(name))
    };
    plot(
        &along_mu,
        |h| h.mu,
        "advance ratio mu",
        "hhc_held_out_mu.svg",
    )?;
    plot(
        &along_cw,
        |h| h.cw_over_sigma,
        "C_W / sigma",
        "hhc_held_out_cw.svg",
    )?;
    Ok(())
}
