//! Plots of the control toolbox's results (module docs in [`super`]).
//!
//! [`hsv_panel`]: the Hankel singular values sigma_i of a system on a log10 scale against their
//! index (MATLAB's `hsvplot` view, which a reduced order is chosen from), with the order `balred`
//! kept marked by a dashed line between sigma_r and sigma_{r+1}. Unstable modes (sigma = inf,
//! the balred convention) and zero values have no finite logarithm and are left out.

use super::svg::{Panel, Series};

/// The Hankel singular value panel; `order`: the reduced order to mark.
pub fn hsv_panel(hsv: &[f64], order: Option<usize>) -> Panel {
    let points: Vec<(f64, f64)> = hsv
        .iter()
        .enumerate()
        .filter(|(_, s)| s.is_finite() && **s > 0.0)
        .map(|(i, s)| ((i + 1) as f64, s.log10()))
        .collect();
    let mut series = vec![Series {
        label: "log10 sigma_i".into(),
        points: points.clone(),
        dashed: false,
        markers: false,
        reference: false,
    }];
    if let Some(r) = order {
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                (l.min(p.1), h.max(p.1))
            });
        if lo.is_finite() {
            let x = r as f64 + 0.5;
            series.push(Series {
                label: format!("kept: {r} states"),
                points: vec![(x, lo), (x, hi)],
                dashed: true,
                markers: false,
                reference: false,
            });
        }
    }
    Panel {
        title: format!("Hankel singular values ({} states)", hsv.len()),
        x_label: "index i".into(),
        y_label: "log10 sigma_i".into(),
        series,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hsv_panel_takes_logs_skips_infinite_and_marks_the_order() {
        let p = hsv_panel(&[f64::INFINITY, 10.0, 1.0, 1e-3, 0.0], Some(2));
        assert_eq!(
            p.series[0].points,
            vec![(2.0, 1.0), (3.0, 0.0), (4.0, -3.0)]
        );
        assert_eq!(p.series[1].points, vec![(2.5, -3.0), (2.5, 1.0)]);
        assert!(p.series[1].dashed);
        assert_eq!(p.series[1].label, "kept: 2 states");
        assert_eq!(hsv_panel(&[0.25], None).series.len(), 1);
        // No finite value: no order line (nothing to span).
        assert_eq!(hsv_panel(&[f64::INFINITY], Some(1)).series.len(), 1);
    }
}
