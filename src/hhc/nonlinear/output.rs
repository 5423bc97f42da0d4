//! Files of the HHC runs (each written atomically):
//!
//! ```text
//! hhc_summary.csv     controller,component,baseline_4p,controlled_4p,reduction_pct,max_hhc_deg
//!                     (components fz, mx, my, the controlled ones, then fx, fy, mz; the N/rev
//!                     amplitudes in N and N m, the reduction in %, the largest harmonic-pair HHC
//!                     amplitude of the run in deg. fz, mx, my are the controller's filtered
//!                     outputs over the revolution before HHC and the last one; fx, fy, mz the
//!                     N/rev Fourier coefficients of the same two recorded revolutions)
//! hhc_inputs.csv      controller,input,u_deg,servo_harmonic,stroke_m  (final HHC inputs and the
//!                     N/rev servo-stroke harmonics F_c, F_s, L_c, L_s, A_c, A_s)
//! hhc_runs.csv        controller,revs,steady  (revolutions each run took; whether it met the
//!                     steady criterion of `control` or stopped at its limit)
//! hhc_history.csv     controller,t_s,fz_c_n,...,my_s_nm,th_c_N_deg,...,th_s_Nm1_deg,
//!                     servo_f_m,servo_l_m,servo_a_m  (one row per sample)
//! hhc_hub_loads.csv   controller,case,psi_deg,fx_n,fy_n,fz_n,mx_nm,my_nm,mz_nm  (case baseline |
//!                     controlled: the revolution before HHC and the last one)
//! hhc_blade_loads.csv controller,case,blade,load,mean_n,peak_to_peak_n,h1_n,...,h8_n  (load
//!                     pitch_link | damper: the force of each blade's pitch link and lag damper,
//!                     tension positive, over the baseline and the last revolution: mean, peak to
//!                     peak and the amplitudes of harmonics 1-8 of the blade's own azimuth; written
//!                     when the rotor has blades)
//! hhc_amplitudes.svg  N/rev amplitudes of fz, mx, my against time, per controller
//! hhc_hub_loads_<controller>.svg   last-revolution hub loads, baseline vs controlled
//! ```

use super::control::{mean_targets, ControlRun};
use super::{amplitudes, COMPONENT_NAMES, HUB_COMPONENTS};
use crate::hhc::identify::fit::OUTPUT_UNITS;
use crate::hhc::{INPUT_NAMES, OUTPUT_NAMES};
use crate::io::write_atomic;
use crate::report::svg::{self, Panel, Series};
use crate::rotor::harmonics::revolution_harmonics;
use std::io::Write;
use std::path::Path;

/// Servo-stroke harmonic names, [`crate::hhc::conversion::HhcConversion`] order.
pub const SERVO_HARMONICS: [&str; 6] = ["F_c", "F_s", "L_c", "L_s", "A_c", "A_s"];

/// The hub components that the controllers do not control: fx, fy, mz, with their indices in
/// `[fx, fy, fz, mx, my, mz]`.
const OTHER_COMPONENTS: [(&str, usize); 3] = [("fx", 0), ("fy", 1), ("mz", 5)];

/// Amplitude of the `n`/rev harmonic of hub component `c` over one recorded revolution
/// (`(psi_deg, hub)` at equal azimuth steps).
fn rev_amplitude(rev: &[(f64, [f64; 6])], c: usize, n: usize) -> f64 {
    let x: Vec<f64> = rev.iter().map(|(_, h)| h[c]).collect();
    let psi0 = rev.first().map_or(0.0, |(p, _)| p.to_radians());
    revolution_harmonics(&x, psi0, n)
        .last()
        .map_or(f64::NAN, |&(_, a, b)| a.hypot(b))
}

/// The hub components of [`component_rows`], in its order.
pub const ALL_COMPONENTS: [&str; 6] = ["fz", "mx", "my", "fx", "fy", "mz"];

/// Per hub component of run `r`: its name, the baseline and
/// controlled N/rev amplitudes (N, N m) and the reduction (%): fz, mx, my (the controlled
/// outputs), then fx, fy, mz ([`ALL_COMPONENTS`]).
pub fn component_rows(r: &ControlRun) -> impl Iterator<Item = (&'static str, f64, f64, f64)> + '_ {
    let (b, c, red) = (
        amplitudes(&r.baseline_y),
        amplitudes(&r.controlled_y),
        r.reduction_pct(),
    );
    let controlled = (0..3).map(move |i| (COMPONENT_NAMES[i], b[i], c[i], red[i]));
    let others = OTHER_COMPONENTS.iter().map(move |&(name, k)| {
        let (b, c) = (
            rev_amplitude(&r.baseline_rev, k, r.blades),
            rev_amplitude(&r.last_rev, k, r.blades),
        );
        (name, b, c, 100.0 * (1.0 - c / b))
    });
    controlled.chain(others)
}

/// How HHC moved the trim in run `r`: the change of the mean fz from the baseline revolution to
/// the last one, as a percentage of the baseline mean, and of the mean mx and my (N m).
pub fn mean_hub_change(r: &ControlRun) -> [f64; 3] {
    let (b, l) = (mean_targets(&r.baseline_rev), mean_targets(&r.last_rev));
    [100.0 * (l[0] - b[0]) / b[0], l[1] - b[1], l[2] - b[2]]
}

/// The largest peak-to-peak force (N) over the blades of load `load` (0 pitch link, 1 damper) in
/// a recorded revolution ([`ControlRun::baseline_blade_loads`]); NaN without blade loads.
pub fn blade_peak_to_peak_n(rev: &[Vec<[f64; 2]>], load: usize) -> f64 {
    let blades = rev.first().map_or(0, Vec::len);
    (0..blades)
        .map(|b| {
            let x: Vec<f64> = rev.iter().map(|s| s[b][load]).collect();
            revolution_stats(&x).1
        })
        .fold(f64::NAN, f64::max)
}

/// Harmonics 1..=8 written per blade load.
const BLADE_HARMONICS: usize = 8;

/// Mean, peak to peak and the amplitudes of harmonics `1..=BLADE_HARMONICS` of a signal sampled
/// at equal steps over one revolution (the harmonics of the revolution's own azimuth).
fn revolution_stats(x: &[f64]) -> (f64, f64, [f64; BLADE_HARMONICS]) {
    let (lo, hi) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let h = revolution_harmonics(x, 0.0, BLADE_HARMONICS);
    let amp = std::array::from_fn(|j| h[j + 1].1.hypot(h[j + 1].2));
    (h[0].1, hi - lo, amp)
}

/// The summary table as text (one line per controller and component).
pub fn summary_table(runs: &[ControlRun]) -> String {
    let mut s = format!(
        "{:<12} {:<4} {:>14} {:>14} {:>10} {:>12} {:>6}\n",
        "controller", "comp", "baseline_4p", "controlled_4p", "reduction%", "max_hhc_deg", "revs"
    );
    for r in runs {
        for (comp, b, c, red) in component_rows(r) {
            s += &format!(
                "{:<12} {:<4} {:>14.4e} {:>14.4e} {:>10.2} {:>12.4} {:>6}\n",
                r.controller,
                comp,
                b,
                c,
                red,
                r.max_hhc_rad.to_degrees(),
                format!("{}{}", r.revs, if r.steady { "" } else { "*" })
            );
        }
    }
    if runs.iter().any(|r| !r.steady) {
        s += "* not steady: the run reached its revolution limit first\n";
    }
    s
}

/// `dir/name`, atomically: the line `header`, then what `rows` writes for each run.
fn write_per_run(
    dir: &Path,
    name: &str,
    header: &str,
    runs: &[ControlRun],
    mut rows: impl FnMut(&mut dyn Write, &ControlRun) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    write_atomic(dir.join(name), |w| {
        writeln!(w, "{header}")?;
        for r in runs {
            rows(w, r)?;
        }
        Ok(())
    })
}

/// Write `hhc_summary.csv`, `hhc_runs.csv`, `hhc_inputs.csv`, `hhc_history.csv`,
/// `hhc_hub_loads.csv` and the plots into `dir` (created if missing).
pub fn write_runs(dir: &Path, runs: &[ControlRun]) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)?;
    write_per_run(
        dir,
        "hhc_summary.csv",
        "controller,component,baseline_4p,controlled_4p,reduction_pct,max_hhc_deg",
        runs,
        |w, r| {
            for (comp, b, c, red) in component_rows(r) {
                writeln!(
                    w,
                    "{},{comp},{b:e},{c:e},{red},{}",
                    r.controller,
                    r.max_hhc_rad.to_degrees()
                )?;
            }
            Ok(())
        },
    )?;
    write_per_run(
        dir,
        "hhc_inputs.csv",
        "controller,input,u_deg,servo_harmonic,stroke_m",
        runs,
        |w, r| {
            for j in 0..6 {
                writeln!(
                    w,
                    "{},{},{},{},{:e}",
                    r.controller,
                    INPUT_NAMES[j],
                    r.u_final_rad[j].to_degrees(),
                    SERVO_HARMONICS[j],
                    r.servo_harmonics_m[j]
                )?;
            }
            Ok(())
        },
    )?;
    write_per_run(
        dir,
        "hhc_runs.csv",
        "controller,revs,steady",
        runs,
        |w, r| {
            writeln!(w, "{},{},{}", r.controller, r.revs, r.steady)?;
            Ok(())
        },
    )?;
    let mut head = String::from("controller,t_s");
    for (o, u) in OUTPUT_NAMES.iter().zip(OUTPUT_UNITS) {
        head += &format!(",{o}_{u}");
    }
    for i in INPUT_NAMES {
        head += &format!(",{i}_deg");
    }
    head += ",servo_f_m,servo_l_m,servo_a_m";
    write_per_run(dir, "hhc_history.csv", &head, runs, |w, r| {
        for s in &r.samples {
            let mut line = format!("{},{}", r.controller, s.t_s);
            for v in s.y {
                line += &format!(",{v:e}");
            }
            for v in s.u_rad {
                line += &format!(",{}", v.to_degrees());
            }
            for v in s.strokes_m {
                line += &format!(",{v:e}");
            }
            writeln!(w, "{line}")?;
        }
        Ok(())
    })?;
    write_per_run(
        dir,
        "hhc_hub_loads.csv",
        "controller,case,psi_deg,fx_n,fy_n,fz_n,mx_nm,my_nm,mz_nm",
        runs,
        |w, r| {
            for (case, rev) in [("baseline", &r.baseline_rev), ("controlled", &r.last_rev)] {
                for (psi, h) in rev.iter() {
                    writeln!(
                        w,
                        "{},{case},{psi},{:e},{:e},{:e},{:e},{:e},{:e}",
                        r.controller, h[0], h[1], h[2], h[3], h[4], h[5]
                    )?;
                }
            }
            Ok(())
        },
    )?;
    if runs
        .iter()
        .any(|r| r.baseline_blade_loads.iter().any(|b| !b.is_empty()))
    {
        let mut head = String::from("controller,case,blade,load,mean_n,peak_to_peak_n");
        for j in 1..=BLADE_HARMONICS {
            head += &format!(",h{j}_n");
        }
        write_per_run(dir, "hhc_blade_loads.csv", &head, runs, |w, r| {
            let cases = [
                ("baseline", &r.baseline_blade_loads),
                ("controlled", &r.last_blade_loads),
            ];
            for (case, rev) in cases {
                let blades = rev.first().map_or(0, Vec::len);
                for b in 0..blades {
                    for (l, load) in ["pitch_link", "damper"].iter().enumerate() {
                        let x: Vec<f64> = rev.iter().map(|s| s[b][l]).collect();
                        let (mean, p2p, h) = revolution_stats(&x);
                        let mut line =
                            format!("{},{case},{},{load},{mean:e},{p2p:e}", r.controller, b + 1);
                        for v in h {
                            line += &format!(",{v:e}");
                        }
                        writeln!(w, "{line}")?;
                    }
                }
            }
            Ok(())
        })?;
    }
    write_plots(dir, runs)
}

fn write_plots(dir: &Path, runs: &[ControlRun]) -> anyhow::Result<()> {
    let units = ["N", "N m", "N m"];
    let amp_panels: Vec<Panel> = (0..3)
        .map(|i| Panel {
            title: format!("N/rev {} amplitude", COMPONENT_NAMES[i]),
            x_label: "t (s)".into(),
            y_label: format!("{} ({})", COMPONENT_NAMES[i], units[i]),
            series: runs
                .iter()
                .map(|r| Series {
                    label: r.controller.into(),
                    points: r
                        .samples
                        .iter()
                        .map(|s| (s.t_s, amplitudes(&s.y)[i]))
                        .collect(),
                    dashed: false,
                    markers: false,
                    reference: false,
                })
                .collect(),
        })
        .collect();
    svg::write(&amp_panels, &dir.join("hhc_amplitudes.svg"))?;
    for r in runs {
        let panels: Vec<Panel> = (0..3)
            .map(|i| {
                let c = HUB_COMPONENTS[i];
                let pts = |rev: &[(f64, [f64; 6])]| {
                    let mut p: Vec<(f64, f64)> = rev.iter().map(|(psi, h)| (*psi, h[c])).collect();
                    p.sort_by(|a, b| a.0.total_cmp(&b.0));
                    p
                };
                Panel {
                    title: format!("{} hub {}", r.controller, COMPONENT_NAMES[i]),
                    x_label: "blade-1 azimuth (deg)".into(),
                    y_label: format!("{} ({})", COMPONENT_NAMES[i], units[i]),
                    series: vec![
                        Series {
                            label: "baseline".into(),
                            points: pts(&r.baseline_rev),
                            dashed: true,
                            markers: false,
                            reference: false,
                        },
                        Series {
                            label: "controlled".into(),
                            points: pts(&r.last_rev),
                            dashed: false,
                            markers: false,
                            reference: false,
                        },
                    ],
                }
            })
            .collect();
        svg::write(
            &panels,
            &dir.join(format!("hhc_hub_loads_{}.svg", r.controller)),
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A revolution of 90 equal steps starting at an arbitrary azimuth, with a known mean and
    /// known 1/rev and 4/rev amplitudes on one hub component: the helpers return them to
    /// rounding (discrete orthogonality over the revolution), and the peak to peak of a pure
    /// sinusoid sampled on its crests is twice its amplitude.
    #[test]
    fn revolution_harmonics_of_a_synthetic_signal_are_exact() {
        let n = 90;
        let psi0 = 37.0f64;
        let f = |psi: f64| 500.0 + 120.0 * (psi + 0.3).cos() + 80.0 * (4.0 * psi - 1.1).sin();
        let rev: Vec<(f64, [f64; 6])> = (0..n)
            .map(|k| {
                let deg = psi0 + 360.0 * k as f64 / n as f64;
                let mut h = [0.0; 6];
                h[5] = f(deg.to_radians());
                (deg, h)
            })
            .collect();
        assert!((rev_amplitude(&rev, 5, 4) - 80.0).abs() < 1e-9);
        assert!((rev_amplitude(&rev, 5, 1) - 120.0).abs() < 1e-9);
        assert!(rev_amplitude(&rev, 0, 4).abs() < 1e-12);
        let x: Vec<f64> = (0..n)
            .map(|k| 300.0 + 50.0 * (2.0 * std::f64::consts::PI * 3.0 * k as f64 / n as f64).cos())
            .collect();
        let (mean, p2p, h) = revolution_stats(&x);
        assert!((mean - 300.0).abs() < 1e-9);
        assert!((p2p - 100.0).abs() < 1e-9);
        assert!((h[2] - 50.0).abs() < 1e-9);
        assert!(h.iter().enumerate().all(|(j, a)| j == 2 || a.abs() < 1e-9));
        let loads: Vec<Vec<[f64; 2]>> = x.iter().map(|v| vec![[*v, 0.0], [2.0 * v, 0.0]]).collect();
        assert!((blade_peak_to_peak_n(&loads, 0) - 200.0).abs() < 1e-9);
        assert!(blade_peak_to_peak_n(&[], 0).is_nan());
    }
}
