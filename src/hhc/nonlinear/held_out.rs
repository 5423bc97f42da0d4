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

#[cfg(test)]
mod tests {
    use super::*;

    /// A run whose N/rev fz, mx, my fall by `cut` (fraction) and whose recorded revolutions have
    /// fz mean 80 kN before and 80 kN (1 + `dthrust`) after, mx mean + 50 N m after, and a 4/rev
    /// fx of 100 N before and 100 (1 - cut) N after.
    fn run(controller: &'static str, cut: f64, dthrust: f64) -> ControlRun {
        let base = [3000.0, 4000.0, 0.0, 1000.0, 600.0, 800.0];
        let rev = |scale: f64, mean_fz: f64, mx: f64| -> Vec<(f64, [f64; 6])> {
            (0..90)
                .map(|k| {
                    let psi = 4.0 * k as f64;
                    let c4 = (4.0 * psi.to_radians()).cos();
                    (psi, [100.0 * scale * c4, 0.0, mean_fz, mx, 0.0, 0.0])
                })
                .collect()
        };
        ControlRun {
            controller,
            baseline_y: base,
            controlled_y: base.map(|v| v * (1.0 - cut)),
            u_final_rad: [0.0; 6],
            max_hhc_rad: 0.01,
            servo_harmonics_m: [0.0; 6],
            samples: Vec::new(),
            baseline_rev: rev(1.0, 80_000.0, 0.0),
            last_rev: rev(1.0 - cut, 80_000.0 * (1.0 + dthrust), 50.0),
            baseline_blade_loads: Vec::new(),
            last_blade_loads: Vec::new(),
            revs: 12,
            blades: 4,
            steady: true,
            trim_final_m: [0.0; 3],
        }
    }

    fn case(label: &str, mu: f64, cw: f64, cut: f64) -> HeldOut {
        HeldOut {
            label: label.into(),
            mu,
            cw_over_sigma: cw,
            runs: vec![
                run("open-loop", cut, 0.02),
                run("closed-loop", 0.5 * cut, 0.0),
                run("t-matrix", cut, -0.01),
            ],
        }
    }

    /// The held-out table: one row per condition, controller and component (3 x 3 x 6), the
    /// design point flagged, the reduction, the thrust and moment change and the uncontrolled fx
    /// computed from the runs; a plot along mu and along C_W/sigma where two conditions share
    /// the design's other coordinate, none where only the design point would be on it.
    #[test]
    fn held_out_table_and_plots() {
        let dir = std::env::temp_dir().join(format!("hhc_held_out_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let design = case("c8513", 0.15, 0.076, 0.9);
        let held = [
            case("mu030", 0.30, 0.076, 0.5),
            case("cw090", 0.15, 0.09, 0.2),
        ];
        write_held_out(&dir, &design, &held).unwrap();
        let text = std::fs::read_to_string(dir.join("hhc_held_out.csv")).unwrap();
        let rows: Vec<Vec<&str>> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect())
            .collect();
        assert_eq!(rows.len(), 3 * 3 * 6);
        let find = |cond: &str, ctrl: &str, comp: &str| {
            rows.iter()
                .find(|r| r[0] == cond && r[4] == ctrl && r[5] == comp)
                .unwrap_or_else(|| panic!("{cond} {ctrl} {comp}"))
        };
        let num = |s: &str| s.parse::<f64>().unwrap();
        for (cond, cut) in [("c8513", 0.9), ("mu030", 0.5), ("cw090", 0.2)] {
            let r = find(cond, "open-loop", "fz");
            assert_eq!(r[1], if cond == "c8513" { "1" } else { "0" });
            assert!((num(r[6]) - 5000.0).abs() < 1e-6, "{r:?}");
            assert!((num(r[8]) - 100.0 * cut).abs() < 1e-3, "{r:?}");
            assert!((num(r[12]) - 2.0).abs() < 1e-6, "{r:?}");
            assert!((num(r[13]) - 50.0).abs() < 1e-6, "{r:?}");
            let fx = find(cond, "open-loop", "fx");
            assert!((num(fx[6]) - 100.0).abs() < 1e-6, "{fx:?}");
            assert!((num(fx[8]) - 100.0 * cut).abs() < 1e-3, "{fx:?}");
            let cl = find(cond, "closed-loop", "my");
            assert!((num(cl[8]) - 50.0 * cut).abs() < 1e-3, "{cl:?}");
            assert!((num(find(cond, "t-matrix", "fz")[12]) + 1.0).abs() < 1e-6);
        }
        assert!(dir.join("hhc_held_out_mu.svg").is_file());
        assert!(dir.join("hhc_held_out_cw.svg").is_file());
        // with only a change of mu, there is nothing to plot against C_W/sigma
        let dir2 = dir.join("mu_only");
        write_held_out(&dir2, &design, &held[..1]).unwrap();
        assert!(dir2.join("hhc_held_out_mu.svg").is_file());
        assert!(!dir2.join("hhc_held_out_cw.svg").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
