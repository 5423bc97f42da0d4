//! Plots of the multibody solver's results (module docs in [`super`]).
//!
//! [`history_panels`]: `hhc mbd run` (`history.svg`) — the time histories of `history.csv`, one
//! panel per quantity group: for each output node its position (m), rotation vector (rad) and
//! velocity (m/s) components; for each output joint its reaction force (N) and moment (N m);
//! one panel with every output spring's force (N).
//!
//! [`fan_panel`]: `hhc mbd fan` (`fan.svg`) — the fan (Campbell) diagram: each mode's frequency
//! over the nominal rotor speed, omega / Omega_ref, against the speed ratio Omega / Omega_ref (the
//! non-dimensional axes of the thesis's Fig. 2.4), a line per mode branch (modes followed
//! from speed to speed by their shapes, [`crate::structure::modal::track_branches`]), with the
//! n/rev lines omega = n Omega dashed.

use super::svg::{Panel, Series};

/// Most n/rev lines drawn on a fan diagram.
pub const MAX_PER_REV_LINES: usize = 12;

/// The lines of a fan diagram: for each mode branch (`branches[i][k]`: the branch of mode k at
/// speed i, [`crate::structure::modal::track_branches`]) its label (`label(branch, mode)` where
/// the branch first appears) and its points (speed ratio `ratios[i]`, the mode's `per_rev`).
pub fn fan_lines(
    ratios: &[f64],
    steps: &[Vec<crate::structure::modal::Mode>],
    branches: &[Vec<usize>],
    label: impl Fn(usize, &crate::structure::modal::Mode) -> String,
) -> Vec<(String, Vec<(f64, f64)>)> {
    let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for ((r, modes), ids) in ratios.iter().zip(steps).zip(branches) {
        for (md, &b) in modes.iter().zip(ids) {
            if b >= lines.len() {
                lines.resize(b + 1, (String::new(), Vec::new()));
            }
            if lines[b].1.is_empty() {
                lines[b].0 = label(b, md);
            }
            lines[b].1.push((*r, md.per_rev));
        }
    }
    lines
}

/// The fan diagram of `lines`: (label, points (Omega / Omega_ref, omega / Omega_ref)) per mode
/// branch, with the n/rev lines over the lines' speed range, up to the highest frequency.
pub fn fan_panel(lines: &[(String, Vec<(f64, f64)>)]) -> Panel {
    let pts = || lines.iter().flat_map(|l| l.1.iter());
    let x_min = pts().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let x_max = pts().map(|p| p.0).fold(0.0f64, f64::max);
    let y_max = pts().map(|p| p.1).fold(0.0f64, f64::max);
    let mut series: Vec<Series> = lines
        .iter()
        .map(|(label, points)| Series {
            label: label.clone(),
            points: points.clone(),
            dashed: false,
            markers: false,
            reference: false,
        })
        .collect();
    if x_max > 0.0 {
        let n_lines = ((y_max / x_max).ceil() as usize).clamp(1, MAX_PER_REV_LINES);
        for n in 1..=n_lines {
            series.push(Series {
                label: format!("{n}/rev"),
                points: vec![(x_min, n as f64 * x_min), (x_max, n as f64 * x_max)],
                dashed: true,
                markers: false,
                reference: true,
            });
        }
    }
    Panel {
        title: "Fan diagram".into(),
        x_label: "Omega / Omega_ref".into(),
        y_label: "omega / Omega_ref".into(),
        series,
    }
}

/// Columns per output node in a history row (x, y, z, rx, ry, rz, vx, vy, vz).
pub const NODE_COLUMNS: usize = 9;
/// Columns per output joint (fx, fy, fz, mx, my, mz).
pub const JOINT_COLUMNS: usize = 6;

/// Panels of history rows laid out as `hhc mbd run` writes them: `t_s`, then
/// [`NODE_COLUMNS`] per node, [`JOINT_COLUMNS`] per joint, one per spring.
pub fn history_panels(
    nodes: &[String],
    joints: &[String],
    springs: &[String],
    rows: &[Vec<f64>],
) -> Vec<Panel> {
    let col = |c: usize| -> Vec<(f64, f64)> {
        rows.iter()
            .filter(|r| r.len() > c)
            .map(|r| (r[0], r[c]))
            .collect()
    };
    let group = |title: String, y_label: &str, first: usize, labels: &[&str]| Panel {
        title,
        x_label: "t (s)".into(),
        y_label: y_label.into(),
        series: labels
            .iter()
            .enumerate()
            .map(|(k, l)| Series {
                label: (*l).into(),
                points: col(first + k),
                dashed: false,
                markers: false,
                reference: false,
            })
            .collect(),
    };
    let mut panels = Vec::new();
    for (i, n) in nodes.iter().enumerate() {
        let c0 = 1 + NODE_COLUMNS * i;
        panels.push(group(
            format!("node {n}: position"),
            "m",
            c0,
            &["x", "y", "z"],
        ));
        panels.push(group(
            format!("node {n}: rotation vector"),
            "rad",
            c0 + 3,
            &["rx", "ry", "rz"],
        ));
        panels.push(group(
            format!("node {n}: velocity"),
            "m/s",
            c0 + 6,
            &["vx", "vy", "vz"],
        ));
    }
    let j0 = 1 + NODE_COLUMNS * nodes.len();
    for (i, j) in joints.iter().enumerate() {
        let c0 = j0 + JOINT_COLUMNS * i;
        panels.push(group(
            format!("joint {j}: reaction force"),
            "N",
            c0,
            &["fx", "fy", "fz"],
        ));
        panels.push(group(
            format!("joint {j}: reaction moment"),
            "N m",
            c0 + 3,
            &["mx", "my", "mz"],
        ));
    }
    if !springs.is_empty() {
        let s0 = j0 + JOINT_COLUMNS * joints.len();
        panels.push(Panel {
            title: "spring forces".into(),
            x_label: "t (s)".into(),
            y_label: "N".into(),
            series: springs
                .iter()
                .enumerate()
                .map(|(k, s)| Series {
                    label: s.clone(),
                    points: col(s0 + k),
                    dashed: false,
                    markers: false,
                    reference: false,
                })
                .collect(),
        });
    }
    panels
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fan_panel_lines_per_branch_and_per_rev() {
        let lines = vec![
            ("flap 1".to_string(), vec![(0.5, 0.6), (1.0, 1.1)]),
            ("lag 1".to_string(), vec![(0.5, 2.4), (1.0, 4.2)]),
        ];
        let p = fan_panel(&lines);
        let labels: Vec<&str> = p.series.iter().map(|s| s.label.as_str()).collect();
        // y_max / x_max = 4.2: 5 per-rev lines from x = 0.5 to 1.
        assert_eq!(
            labels,
            vec!["flap 1", "lag 1", "1/rev", "2/rev", "3/rev", "4/rev", "5/rev"]
        );
        assert_eq!(p.series[1].points, lines[1].1);
        assert_eq!(p.series[3].points, vec![(0.5, 1.0), (1.0, 2.0)]);
        assert!(p.series[3].dashed && !p.series[0].dashed);
        assert!(fan_panel(&[]).series.is_empty());
    }

    #[test]
    fn history_columns_map_to_their_panels() {
        let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let (nodes, joints, springs) =
            (names(&["tip"]), names(&["hinge"]), names(&["pl", "damper"]));
        let width = 1 + NODE_COLUMNS + JOINT_COLUMNS + 2;
        // Column c of row k holds 100 k + c; t = k.
        let rows: Vec<Vec<f64>> = (0..3)
            .map(|k| {
                let mut r: Vec<f64> = (0..width).map(|c| (100 * k + c) as f64).collect();
                r[0] = k as f64;
                r
            })
            .collect();
        let p = history_panels(&nodes, &joints, &springs, &rows);
        let titles: Vec<&str> = p.iter().map(|x| x.title.as_str()).collect();
        assert_eq!(
            titles,
            vec![
                "node tip: position",
                "node tip: rotation vector",
                "node tip: velocity",
                "joint hinge: reaction force",
                "joint hinge: reaction moment",
                "spring forces",
            ]
        );
        let value_at_t1 = |panel: usize, s: usize| p[panel].series[s].points[1];
        assert_eq!(value_at_t1(0, 0), (1.0, 101.0)); // tip_x_m: column 1
        assert_eq!(value_at_t1(2, 2), (1.0, 109.0)); // tip_vz: column 9
        assert_eq!(value_at_t1(3, 0), (1.0, 110.0)); // hinge_fx: column 10
        assert_eq!(value_at_t1(4, 2), (1.0, 115.0)); // hinge_mz: column 15
        assert_eq!(value_at_t1(5, 1), (1.0, 117.0)); // damper: column 17
        assert_eq!(p[5].series[1].label, "damper");
        assert!(history_panels(&[], &[], &[], &rows).is_empty());
    }
}
