//! The plots of a free-wake run (`hhc wake hover|forward`, the `wake` sweep kind): `history.svg`
//! (C_T per step against revolutions) and, with an averaging window, `tip_vortex_mean.svg` (the
//! mean tip-vortex r/R and z/R against wake age, with Landgrebe's trajectory in hover). The wake
//! hands over its series as plain numbers ([`RunRecord`]); this module only draws.

use super::svg::{self, Panel, Series};
use crate::aero::wake::average::TipMeanCurve;
use crate::aero::wake::study::RunRecord;
use std::path::Path;

/// Two panels (r/R and z/R of the tip vortex against wake age): the window's mean and, in
/// hover, Landgrebe's trajectory at the window's mean C_T (dashed).
pub fn tip_vortex_panels(c: &TipMeanCurve) -> Vec<Panel> {
    let pick = |v: &(f64, f64), q: usize| if q == 0 { v.0 } else { v.1 };
    let title = format!(
        "tip vortex, mean over {} steps x {} blades (C_T = {:.5})",
        c.steps, c.blades, c.ct
    );
    let along = |values: &[(f64, f64)], q: usize| -> Vec<(f64, f64)> {
        c.age_deg
            .iter()
            .zip(values)
            .map(|(&a, v)| (a, pick(v, q)))
            .collect()
    };
    let mut out = Vec::new();
    for (q, label) in [(0usize, "r/R"), (1, "z/R")] {
        let mut series = vec![Series {
            label: "free wake (mean)".into(),
            points: along(&c.mean, q),
            dashed: false,
            markers: false,
            reference: false,
        }];
        if let Some(refs) = &c.landgrebe {
            series.push(Series {
                label: "Landgrebe at mean C_T".into(),
                points: along(refs, q),
                dashed: true,
                markers: false,
                reference: false,
            });
        }
        out.push(Panel {
            title: if q == 0 { title.clone() } else { String::new() },
            x_label: "wake age (deg)".into(),
            y_label: label.into(),
            series,
        });
    }
    out
}

/// One panel: the thrust coefficient after every step against revolutions marched.
pub fn history_panel(ct_history: &[(f64, f64)]) -> Panel {
    Panel {
        title: format!("thrust coefficient per step ({} steps)", ct_history.len()),
        x_label: "revolutions".into(),
        y_label: "C_T".into(),
        series: vec![Series {
            label: "free wake".into(),
            points: ct_history.to_vec(),
            dashed: false,
            markers: false,
            reference: false,
        }],
    }
}

/// Write `history.svg` and, when the run averaged, `tip_vortex_mean.svg` into `out`.
pub fn write(out: &Path, record: &RunRecord) -> anyhow::Result<()> {
    if let Some(c) = &record.tip_mean {
        svg::write(&tip_vortex_panels(c), &out.join("tip_vortex_mean.svg"))?;
    }
    svg::write(
        &[history_panel(&record.ct_history)],
        &out.join("history.svg"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hover curves carry a dashed reference series in both panels; forward flight none.
    #[test]
    fn tip_panels_show_landgrebe_only_in_hover() {
        let mut c = TipMeanCurve {
            steps: 3,
            blades: 4,
            ct: 0.0065,
            age_deg: vec![0.0, 10.0],
            mean: vec![(1.0, 0.0), (0.95, -0.01)],
            landgrebe: Some(vec![(1.0, 0.0), (0.97, -0.005)]),
        };
        let p = tip_vortex_panels(&c);
        assert_eq!(p.len(), 2);
        assert!(p.iter().all(|p| p.series.len() == 2 && p.series[1].dashed));
        assert_eq!(p[1].series[0].points, vec![(0.0, 0.0), (10.0, -0.01)]);
        c.landgrebe = None;
        assert!(tip_vortex_panels(&c).iter().all(|p| p.series.len() == 1));
    }
}
