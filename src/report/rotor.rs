//! Plots of the rotor studies: hub loads and blade loads against azimuth over a revolution, and
//! the hub-load harmonics (thesis Figs. 2.7-2.8, 3.12).

use super::svg::{Panel, Series};
use crate::rotor::run::{Revolution, CN_STATIONS, MOMENT_STATIONS};
use std::path::Path;

fn series(
    rev: &Revolution,
    label: &str,
    f: impl Fn(&crate::rotor::run::StepRecord) -> f64,
) -> Series {
    let mut pts: Vec<(f64, f64)> = rev.steps.iter().map(|s| (s.psi_deg, f(s))).collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    Series {
        label: label.into(),
        points: pts,
        dashed: false,
        markers: false,
        reference: false,
    }
}

/// Hub forces and moments against azimuth.
pub fn hub_panels(rev: &Revolution) -> Vec<Panel> {
    let names = ["fx", "fy", "fz", "mx", "my", "mz"];
    vec![
        Panel {
            title: "Hub forces (frame H)".into(),
            x_label: "blade-1 azimuth (deg)".into(),
            y_label: "force (N)".into(),
            series: (0..3)
                .map(|c| series(rev, names[c], |s| s.hub[c]))
                .collect(),
        },
        Panel {
            title: "Hub moments (frame H)".into(),
            x_label: "blade-1 azimuth (deg)".into(),
            y_label: "moment (N m)".into(),
            series: (3..6)
                .map(|c| series(rev, names[c], |s| s.hub[c]))
                .collect(),
        },
    ]
}

/// Blade-1 `M^2 c_n` at the airloads stations and the flap / lag / torsion moments.
pub fn blade_panels(rev: &Revolution) -> Vec<Panel> {
    let mut v = vec![Panel {
        title: "Blade 1 normal force".into(),
        x_label: "azimuth (deg)".into(),
        y_label: "M^2 c_n".into(),
        series: CN_STATIONS
            .iter()
            .enumerate()
            .map(|(i, x)| series(rev, &format!("r/R {x}"), |s| s.m2cn[i]))
            .collect(),
    }];
    for (i, x) in MOMENT_STATIONS.iter().enumerate() {
        v.push(Panel {
            title: format!("Blade 1 moments at {x} R"),
            x_label: "azimuth (deg)".into(),
            y_label: "moment (N m)".into(),
            series: ["flap", "lag", "torsion"]
                .iter()
                .enumerate()
                .map(|(j, n)| series(rev, n, |s| s.moments_nm[3 * i + j]))
                .collect(),
        });
    }
    v
}

/// Amplitudes of the hub-load harmonics 1..=n_max (one line per component, markers at the
/// integers): the N/rev peaks of a rotor with N identical blades.
pub fn harmonics_panel(rev: &Revolution, n_max: usize) -> Panel {
    let names = ["fx", "fy", "fz", "mx", "my", "mz"];
    Panel {
        title: "Hub-load harmonics".into(),
        x_label: "harmonic (per rev)".into(),
        y_label: "amplitude (N, N m)".into(),
        series: (0..6)
            .map(|c| Series {
                label: names[c].into(),
                points: rev
                    .hub_harmonics(c, n_max)
                    .into_iter()
                    .skip(1)
                    .map(|(n, a, b)| (n as f64, a.hypot(b)))
                    .collect(),
                dashed: false,
                markers: false,
                reference: false,
            })
            .collect(),
    }
}

/// The airloads disks of a revolution: blade 1's `M^2 c_n` over azimuth and radius, and its
/// part above 10/rev (the blade-vortex interaction), in azimuth order. Empty without stations.
pub fn airloads_disks(rev: &Revolution) -> Vec<super::disk::Disk> {
    let (r, v, hp) = rev.airloads(crate::rotor::study::AIRLOADS_LOW_HARMONICS);
    if r.is_empty() || v.is_empty() {
        return Vec::new();
    }
    let mut order: Vec<usize> = (0..rev.steps.len()).collect();
    order.sort_by(|&a, &b| rev.steps[a].psi_deg.total_cmp(&rev.steps[b].psi_deg));
    let psi: Vec<f64> = order.iter().map(|&k| rev.steps[k].psi_deg).collect();
    let disk = |title: &str, label: &str, m: &[Vec<f64>]| super::disk::Disk {
        title: title.into(),
        label: label.into(),
        psi_deg: psi.clone(),
        r_over_r: r.clone(),
        v: order.iter().map(|&k| m[k].clone()).collect(),
    };
    vec![
        disk("Blade airloads", "M^2 c_n", &v),
        disk(
            "Above 10/rev (blade-vortex interaction)",
            "M^2 c_n, harmonics 11/rev and up",
            &hp,
        ),
    ]
}

/// Write `hub_loads.svg`, `blade_loads.svg`, `hub_harmonics.svg` and `airloads_disk.svg` of a
/// revolution.
pub fn write_revolution_plots(dir: &Path, rev: &Revolution, n_max: usize) -> anyhow::Result<()> {
    super::svg::write(&hub_panels(rev), &dir.join("hub_loads.svg"))?;
    super::svg::write(&blade_panels(rev), &dir.join("blade_loads.svg"))?;
    super::svg::write(
        &[harmonics_panel(rev, n_max)],
        &dir.join("hub_harmonics.svg"),
    )?;
    let disks = airloads_disks(rev);
    if disks.is_empty() {
        return Ok(());
    }
    super::disk::write(&disks, &dir.join("airloads_disk.svg"))
}

/// Write `fan.svg`: the fan diagram's branches (per nominal rev) against the speed ratio, with
/// n/rev lines and the branch labels (thesis Fig. 2.4), and a published fan plot as open circles
/// when one is given (`published`: its points and the nominal rotor speed, rad/s).
pub fn write_fan_plot(
    path: &Path,
    fan: &crate::rotor::fan::Fan,
    published: Option<(&[crate::rotor::verify::FanPoint], f64)>,
) -> anyhow::Result<()> {
    let lines = super::mbd::fan_lines(&fan.ratios, &fan.steps, &fan.branches, |b, _| {
        fan.labels[b].clone()
    });
    let mut panel = super::mbd::fan_panel(&lines);
    if let Some((pts, omega_ref)) = published {
        let rev_hz = omega_ref / (2.0 * std::f64::consts::PI);
        panel.series.push(Series {
            label: "published (Bowen-Davies 2015)".into(),
            points: pts.iter().map(|p| (p.x, p.frequency_hz / rev_hz)).collect(),
            dashed: false,
            markers: true,
            reference: false,
        });
    }
    super::svg::write(&[panel], path)
}

/// Write everything a trim leaves (`hhc rotor trim` and the sweep kind `trim`): `controls.csv`,
/// `trim_history.csv`, `trim.toml`, the revolution after trim (`hub_loads.csv`,
/// `hub_harmonics.csv`, `blade_loads.csv`) and its plots.
pub fn write_trim_outputs(
    dir: &Path,
    t: &crate::rotor::study::Trimmed,
    state: &crate::rotor::study::TrimState,
    blades: usize,
) -> anyhow::Result<()> {
    crate::rotor::study::write_trim(dir, t, state)?;
    crate::rotor::study::write_revolution(dir, &t.revolution, blades)?;
    write_revolution_plots(dir, &t.revolution, 3 * blades)
}

/// Write everything a servo-commanded run leaves (`hhc rotor run` and the sweep kind
/// `rotor-run`): `history.csv`, the last revolution's CSVs and its plots.
pub fn write_run_outputs(
    dir: &Path,
    run: &crate::rotor::history::RunHistory,
    blades: usize,
) -> anyhow::Result<()> {
    run.write_history(&dir.join("history.csv"))?;
    let last = run.last_revolution();
    crate::rotor::study::write_revolution(dir, &last, blades)?;
    write_revolution_plots(dir, &last, 3 * blades)
}

/// Write `stability.csv`: one row per identified mode of the coupled rotor
/// (`hhc rotor stability`), `omega_rad_s` the rotor speed.
pub fn write_stability(
    path: &Path,
    modes: &[crate::rotor::floquet::RotorMode],
    omega_rad_s: f64,
) -> anyhow::Result<()> {
    let rev_hz = omega_rad_s / (2.0 * std::f64::consts::PI);
    crate::io::write_atomic(path, |w| {
        writeln!(
            w,
            "mode,label,multiblade,frequency_per_rev,frequency_hz,decay_per_rev,damping_ratio,multiplier_abs,multiplier_arg_deg,growth_per_rev,fan_per_rev,flap_share,lag_share,torsion_share,size,well_determined"
        )?;
        for (k, m) in modes.iter().enumerate() {
            writeln!(
                w,
                "{},{},{},{:.6},{:.5},{:.6e},{:.6e},{:.8},{:.4},{:.6e},{:.6},{:.4},{:.4},{:.4},{:.3e},{}",
                k + 1,
                m.label,
                m.multiblade,
                m.frequency_per_rev,
                m.frequency_per_rev * rev_hz,
                m.decay_per_rev,
                m.damping_ratio,
                m.multiplier.norm(),
                m.multiplier.arg().to_degrees(),
                m.multiplier.norm() - 1.0,
                m.branch_per_rev,
                m.shares[0],
                m.shares[1],
                m.shares[2],
                m.amplitude,
                m.well_determined
            )?;
        }
        Ok(())
    })
}

/// Write `stability.svg`: damping ratio (%) against frequency (per rev) of the identified modes,
/// one marker series per family (flap, lag, torsion by the shape's content); only the
/// well-determined modes.
pub fn write_stability_plot(
    path: &Path,
    modes: &[crate::rotor::floquet::RotorMode],
) -> anyhow::Result<()> {
    let mut panel = Panel {
        title: "coupled rotor: damping of the identified modes (partial Floquet)".into(),
        x_label: "frequency (per rev)".into(),
        y_label: "damping ratio (%)".into(),
        series: Vec::new(),
    };
    for fam in ["flap", "lag", "torsion"] {
        let pts: Vec<(f64, f64)> = modes
            .iter()
            .filter(|m| m.well_determined && m.family() == fam)
            .map(|m| (m.frequency_per_rev, 100.0 * m.damping_ratio))
            .collect();
        if !pts.is_empty() {
            panel.series.push(Series {
                label: fam.into(),
                points: pts,
                dashed: false,
                markers: true,
                reference: false,
            });
        }
    }
    super::svg::write(&[panel], path)
}
