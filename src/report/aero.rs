//! Plots of the aero commands' results (module docs in [`super`]).
//!
//! - [`stall_loop_panels`]: `hhc aero oscillate --plot`: c_l, c_d, c_m against the angle of attack
//!   over the last cycle of a pitch oscillation (the ONERA-EDLIN hysteresis loop) with the static
//!   table at the same Mach number dashed, the usual way dynamic-stall loops are shown against
//!   measured ones (e.g. McAlister et al., NASA TM-84245).
//! - [`rotor_panels`]: `hhc aero rotor` (`loads.svg`): C_T per revolution (the periodic-steady-state
//!   convergence), the induced inflow ratio lambda_i and the blade-1 normal force per span
//!   against r/R at the azimuths 0, 90, 180 and 270 deg of the last revolution.

use super::svg::{Panel, Series};
use crate::aero::airfoil::AirfoilTable;
use crate::aero::rotor::RotorRun;
use crate::aero::stall::LoopPoint;
use crate::aero::AeroError;

/// Points of the static table plotted against a loop (evenly spaced in alpha).
const STATIC_POINTS: usize = 121;

/// Azimuths (deg) of the rotor's spanwise plots.
const AZIMUTHS_DEG: [f64; 4] = [0.0, 90.0, 180.0, 270.0];

/// The three loop panels (c_l, c_d, c_m against alpha, deg) of the last `steps_per_cycle + 1`
/// samples of `pts`, each with the static coefficients of `table` at `mach` dashed over the
/// loop's range of alpha.
pub fn stall_loop_panels(
    pts: &[LoopPoint],
    steps_per_cycle: usize,
    table: &AirfoilTable,
    mach: f64,
) -> Result<Vec<Panel>, AeroError> {
    let last = &pts[pts.len().saturating_sub(steps_per_cycle + 1)..];
    let (lo, hi) = last
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
            (l.min(p.alpha_deg), h.max(p.alpha_deg))
        });
    let mut stat = Vec::with_capacity(STATIC_POINTS);
    if lo.is_finite() && hi.is_finite() {
        for i in 0..STATIC_POINTS {
            let a = lo + (hi - lo) * i as f64 / (STATIC_POINTS - 1) as f64;
            stat.push((a, table.coeffs(a.to_radians(), mach)?));
        }
    }
    let panel = |name: &str, sym: &str, f: &dyn Fn(&crate::aero::airfoil::Coeffs) -> f64| Panel {
        title: format!("{name}, {} at M = {mach}: last cycle", table.name),
        x_label: "alpha (deg)".into(),
        y_label: sym.into(),
        series: vec![
            Series {
                label: "ONERA-EDLIN".into(),
                points: last.iter().map(|p| (p.alpha_deg, f(&p.c))).collect(),
                dashed: false,
                markers: false,
                reference: false,
            },
            Series {
                label: "static table".into(),
                points: stat.iter().map(|(a, c)| (*a, f(c))).collect(),
                dashed: true,
                markers: false,
                reference: false,
            },
        ],
    };
    Ok(vec![
        panel("Lift", "c_l", &|c| c.cl),
        panel("Drag", "c_d", &|c| c.cd),
        panel("Pitching moment (quarter chord)", "c_m", &|c| c.cm),
    ])
}

/// The azimuth in `psis` (rad) nearest to `target_deg` on the circle.
fn nearest_azimuth(psis: &[f64], target_deg: f64) -> Option<f64> {
    let d = |p: f64| {
        let x = (p.to_degrees() - target_deg).rem_euclid(360.0);
        x.min(360.0 - x)
    };
    psis.iter().copied().min_by(|a, b| d(*a).total_cmp(&d(*b)))
}

/// Series of `(r/R, value)` at each of [`AZIMUTHS_DEG`] from records `(psi_rad, r/R, value)`
/// (psi may count revolutions: it is compared and labelled modulo 360 deg).
fn spanwise(records: &[(f64, f64, f64)]) -> Vec<Series> {
    let mut psis: Vec<f64> = records.iter().map(|r| r.0).collect();
    psis.sort_by(f64::total_cmp);
    psis.dedup();
    AZIMUTHS_DEG
        .iter()
        .filter_map(|&t| {
            let psi = nearest_azimuth(&psis, t)?;
            let mut points: Vec<(f64, f64)> = records
                .iter()
                .filter(|r| r.0 == psi)
                .map(|r| (r.1, r.2))
                .collect();
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            Some(Series {
                label: format!(
                    "psi = {} deg",
                    (psi.to_degrees().round() as i64).rem_euclid(360)
                ),
                points,
                dashed: false,
                markers: false,
                reference: false,
            })
        })
        .collect()
}

/// The rotor run's panels: C_T per revolution, lambda_i(r/R) and f_z(r/R) of blade 1.
pub fn rotor_panels(run: &RotorRun) -> Vec<Panel> {
    let inflow: Vec<(f64, f64, f64)> = run.inflow_grid.iter().map(|&(r, p, l)| (p, r, l)).collect();
    let loads: Vec<(f64, f64, f64)> = run
        .blade1
        .iter()
        .map(|e| (e.psi_rad, e.r_over_r, e.fz_n_m))
        .collect();
    vec![
        Panel {
            title: "Thrust coefficient per revolution".into(),
            x_label: "revolution".into(),
            y_label: "C_T".into(),
            series: vec![Series {
                label: "C_T".into(),
                points: run.history.iter().map(|h| (h.0 as f64, h.1)).collect(),
                dashed: false,
                markers: false,
                reference: false,
            }],
        },
        Panel {
            title: "Induced inflow ratio, last revolution".into(),
            x_label: "r/R".into(),
            y_label: "lambda_i".into(),
            series: spanwise(&inflow),
        },
        Panel {
            title: "Blade 1 normal force per span, last revolution".into(),
            x_label: "r/R".into(),
            y_label: "f_z (N/m)".into(),
            series: spanwise(&loads),
        },
    ]
}

/// Write an isolated-rotor run into `out` (created): `summary.csv` (quantity,value),
/// `history.csv` (revolution,ct,cp), `inflow.csv` (r_over_r,psi_deg,lambda_i), `blade1.csv`
/// (blade 1's sections over the last revolution) and `loads.svg`.
pub fn write_rotor_run(run: &RotorRun, out: &std::path::Path) -> anyhow::Result<()> {
    use crate::io::write_atomic;
    std::fs::create_dir_all(out)
        .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", out.display()))?;
    let t = run.totals;
    write_atomic(out.join("summary.csv"), |w| {
        writeln!(w, "quantity,value")?;
        for (k, v) in [
            ("thrust_n", t.thrust_n),
            ("torque_n_m", t.torque_n_m),
            ("power_w", t.power_w),
            ("ct", t.ct),
            ("cp", t.cp),
            ("figure_of_merit", t.fm),
            ("ct_over_sigma", t.ct / run.solidity),
            ("solidity", run.solidity),
            ("lambda_i_mean", run.lambda_mean),
            ("revolutions", run.history.len() as f64),
        ] {
            writeln!(w, "{k},{v:.8e}")?;
        }
        Ok(())
    })?;
    write_atomic(out.join("history.csv"), |w| {
        writeln!(w, "revolution,ct,cp")?;
        for (r, ct, cp) in &run.history {
            writeln!(w, "{r},{ct:.8e},{cp:.8e}")?;
        }
        Ok(())
    })?;
    write_atomic(out.join("inflow.csv"), |w| {
        writeln!(w, "r_over_r,psi_deg,lambda_i")?;
        for (r, p, l) in &run.inflow_grid {
            writeln!(w, "{r:.6},{:.3},{l:.8e}", p.to_degrees())?;
        }
        Ok(())
    })?;
    write_atomic(out.join("blade1.csv"), |w| {
        writeln!(
            w,
            "psi_deg,r_over_r,alpha_deg,mach,cl,cd,cm,fz_n_m,lambda_i"
        )?;
        for e in &run.blade1 {
            writeln!(
                w,
                "{:.3},{:.6},{:.5},{:.5},{:.6},{:.6},{:.6},{:.6e},{:.6e}",
                e.psi_rad.to_degrees(),
                e.r_over_r,
                e.alpha_rad.to_degrees(),
                e.mach,
                e.c.cl,
                e.c.cd,
                e.c.cm,
                e.fz_n_m,
                e.lambda_i
            )?;
        }
        Ok(())
    })?;
    super::svg::write(&rotor_panels(run), &out.join("loads.svg"))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::airfoil::Coeffs;
    use crate::aero::c81::by_name;

    #[test]
    fn nearest_azimuth_wraps_the_circle() {
        let psis: Vec<f64> = (0..36)
            .map(|j| (j as f64 * 10.0 + 3.0).to_radians())
            .collect();
        let deg = |t: f64| nearest_azimuth(&psis, t).unwrap().to_degrees();
        // 0 deg is 3 deg from 3 deg and 7 deg from 353 deg.
        assert!((deg(0.0) - 3.0).abs() < 1e-9);
        assert!((deg(359.0) - 3.0).abs() < 1e-9);
        assert!((deg(270.0) - 273.0).abs() < 1e-9);
        assert!(nearest_azimuth(&[], 90.0).is_none());
    }

    #[test]
    fn spanwise_series_take_one_azimuth_each_sorted_in_radius() {
        let mut rec = Vec::new();
        for j in 0..8 {
            // Azimuths of the fourth revolution (as the rotor's blade-1 records count them).
            let psi = (1080.0 + j as f64 * 45.0).to_radians();
            for &r in &[0.9, 0.3, 0.6] {
                rec.push((psi, r, 100.0 * j as f64 + r));
            }
        }
        let s = spanwise(&rec);
        assert_eq!(s.len(), 4);
        for (k, series) in s.iter().enumerate() {
            let j = 2 * k; // 0, 90, 180, 270 deg are samples 0, 2, 4, 6
            assert_eq!(series.label, format!("psi = {} deg", 90 * k));
            let r: Vec<f64> = series.points.iter().map(|p| p.0).collect();
            assert_eq!(r, vec![0.3, 0.6, 0.9]);
            for p in &series.points {
                assert!((p.1 - (100.0 * j as f64 + p.0)).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn loop_panels_hold_the_last_cycle_and_the_static_table() {
        let t = by_name("NACA0012").unwrap();
        // Two "cycles" of 4 steps: the plot takes the last 5 samples.
        let pts: Vec<LoopPoint> = (0..9)
            .map(|i| LoopPoint {
                t_s: i as f64,
                alpha_deg: 5.0 + 5.0 * (i as f64 * std::f64::consts::FRAC_PI_2).sin(),
                c: Coeffs {
                    cl: i as f64,
                    cd: 0.01,
                    cm: -0.01,
                },
            })
            .collect();
        let p = stall_loop_panels(&pts, 4, &t, 0.3).unwrap();
        assert_eq!(p.len(), 3);
        let dyn_cl: Vec<f64> = p[0].series[0].points.iter().map(|q| q.1).collect();
        assert_eq!(dyn_cl, vec![4.0, 5.0, 6.0, 7.0, 8.0]);
        let stat = &p[0].series[1].points;
        assert_eq!(stat.len(), STATIC_POINTS);
        assert!((stat[0].0 - 0.0).abs() < 1e-9 && (stat[STATIC_POINTS - 1].0 - 10.0).abs() < 1e-9);
        // The dashed line is the table itself.
        let c5 = t.coeffs(5f64.to_radians(), 0.3).unwrap();
        let mid = stat[(STATIC_POINTS - 1) / 2];
        assert!((mid.0 - 5.0).abs() < 1e-9 && (mid.1 - c5.cl).abs() < 1e-12);
        assert!(p[0].series[1].dashed && !p[0].series[0].dashed);
        assert!((p[2].series[1].points[0].1 - t.coeffs(0.0, 0.3).unwrap().cm).abs() < 1e-12);
    }
}
