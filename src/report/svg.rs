//! Line charts as SVG (module docs in [`super`]).
//!
//! Layout: a figure `WIDTH` px wide, panels of `PANEL_H` px stacked from the top, each with a
//! plot area inset by `MARGIN_L`, `MARGIN_R`, `MARGIN_T`, `MARGIN_B`. Data map linearly to the
//! plot area: `x_px = left + (x - x0) / (x1 - x0) * width`, `y_px = bottom - (y - y0) / (y1 - y0) *
//! height`, with `[x0, x1]`, `[y0, y1]` the data range widened to "nice" tick values (1, 2, 2.5 or
//! 5 times a power of ten, about 5 ticks). Non-finite points are skipped (they break the line).

use crate::io::write_atomic;
use std::path::Path;

/// Figure width (px).
pub const WIDTH: f64 = 720.0;
/// Height of one panel (px).
pub const PANEL_H: f64 = 300.0;
/// Left margin of a panel's plot area (px).
pub const MARGIN_L: f64 = 80.0;
/// Right margin (px).
pub const MARGIN_R: f64 = 20.0;
/// Top margin (px).
pub const MARGIN_T: f64 = 36.0;
/// Bottom margin (px).
pub const MARGIN_B: f64 = 50.0;

/// Line colours, in order; twelve distinct ones (the first six as before), then repeated.
const COLORS: [&str; 12] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2",
    "#7f7f7f", "#bcbd22", "#393b79", "#637939",
];

/// One line of a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// (x, y) points in data units.
    pub points: Vec<(f64, f64)>,
    /// Dashed line (e.g. a reference).
    pub dashed: bool,
    /// Points as open circles without a line (e.g. published data).
    pub markers: bool,
    /// A reference line (e.g. an n/rev ray of a fan plot): thin, grey and dashed, labelled at its
    /// last point instead of in the legend, so that it does not compete with the data.
    pub reference: bool,
}

/// One panel: axes, labels and its series.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Title above the plot area.
    pub title: String,
    /// x-axis label (with its unit).
    pub x_label: String,
    /// y-axis label (with its unit).
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
}

/// "Nice" axis range and tick step covering `[lo, hi]` with about `n` intervals.
pub fn nice_range(lo: f64, hi: f64, n: usize) -> (f64, f64, f64) {
    let (lo, hi) = if (hi - lo).abs() <= f64::EPSILON * lo.abs().max(hi.abs()).max(1e-300) {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - d, hi + d)
    } else {
        (lo, hi)
    };
    let raw = (hi - lo) / n.max(1) as f64;
    let p = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| *s >= raw * (1.0 - 1e-12))
        .unwrap_or(10.0 * p);
    ((lo / step).floor() * step, (hi / step).ceil() * step, step)
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Tick label: as few digits as the step needs.
fn tick(v: f64, step: f64) -> String {
    let e = step.log10().floor();
    let extra = f64::from(u8::from((step / 10f64.powf(e) - 2.5).abs() < 1e-9));
    let digits = (extra - e).max(0.0) as usize;
    let v = if v.abs() < step * 1e-9 { 0.0 } else { v };
    format!("{v:.digits$}")
}

/// Tick positions v0, v0 + step, ... up to v1 (inclusive to rounding).
fn tick_values(v0: f64, v1: f64, step: f64) -> impl Iterator<Item = f64> {
    (0..)
        .map(move |k| v0 + k as f64 * step)
        .take_while(move |v| *v <= v1 + 1e-9 * step)
}

/// The SVG text of the panels.
pub fn render(panels: &[Panel]) -> String {
    let height = PANEL_H * panels.len().max(1) as f64;
    let mut o = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{height}\" viewBox=\"0 0 {WIDTH} {height}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    for (i, p) in panels.iter().enumerate() {
        let top = i as f64 * PANEL_H + MARGIN_T;
        let bottom = (i + 1) as f64 * PANEL_H - MARGIN_B;
        let (left, right) = (MARGIN_L, WIDTH - MARGIN_R);
        let finite = p
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|q| q.0.is_finite() && q.1.is_finite());
        let (mut xl, mut xh, mut yl, mut yh) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for q in finite {
            xl = xl.min(q.0);
            xh = xh.max(q.0);
            yl = yl.min(q.1);
            yh = yh.max(q.1);
        }
        if xl > xh {
            (xl, xh, yl, yh) = (0.0, 1.0, 0.0, 1.0);
        }
        let (x0, x1, xs) = nice_range(xl, xh, 6);
        let (y0, y1, ys) = nice_range(yl, yh, 5);
        let px = |x: f64| left + (x - x0) / (x1 - x0) * (right - left);
        let py = |y: f64| bottom - (y - y0) / (y1 - y0) * (bottom - top);
        o += &format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"14\">{}</text>\n",
            (left + right) / 2.0,
            top - 12.0,
            esc(&p.title)
        );
        // Grid and ticks.
        for x in tick_values(x0, x1, xs) {
            o += &format!(
                "<line x1=\"{0:.1}\" y1=\"{top:.1}\" x2=\"{0:.1}\" y2=\"{bottom:.1}\" stroke=\"#ddd\"/>\n<text x=\"{0:.1}\" y=\"{1:.1}\" text-anchor=\"middle\">{2}</text>\n",
                px(x),
                bottom + 16.0,
                tick(x, xs)
            );
        }
        for y in tick_values(y0, y1, ys) {
            o += &format!(
                "<line x1=\"{left:.1}\" y1=\"{0:.1}\" x2=\"{right:.1}\" y2=\"{0:.1}\" stroke=\"#ddd\"/>\n<text x=\"{1:.1}\" y=\"{2:.1}\" text-anchor=\"end\">{3}</text>\n",
                py(y),
                left - 6.0,
                py(y) + 4.0,
                tick(y, ys)
            );
        }
        o += &format!(
            "<rect x=\"{left:.1}\" y=\"{top:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"black\"/>\n",
            right - left,
            bottom - top
        );
        o += &format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>\n",
            (left + right) / 2.0,
            bottom + 36.0,
            esc(&p.x_label)
        );
        let ymid = (top + bottom) / 2.0;
        o += &format!(
            "<text x=\"20\" y=\"{ymid:.1}\" text-anchor=\"middle\" transform=\"rotate(-90 20 {ymid:.1})\">{}</text>\n",
            esc(&p.y_label)
        );
        // legend slots and colours count the data series only; a series labelled "" or "-" is
        // drawn without a legend entry
        let (mut slot, mut leg) = (0usize, 0usize);
        for s in p.series.iter() {
            if s.reference {
                let pts: Vec<String> = s
                    .points
                    .iter()
                    .filter(|q| q.0.is_finite() && q.1.is_finite())
                    .map(|q| format!("{:.2},{:.2}", px(q.0), py(q.1)))
                    .collect();
                if let Some(q) = s
                    .points
                    .iter()
                    .rev()
                    .find(|q| q.0.is_finite() && q.1.is_finite())
                {
                    o += &format!(
                        "<polyline fill=\"none\" stroke=\"#aaa\" stroke-width=\"0.8\" stroke-dasharray=\"3 3\" points=\"{}\"/>\n",
                        pts.join(" ")
                    );
                    let (x, y) = (px(q.0).min(right - 2.0), py(q.1).max(top + 10.0));
                    o += &format!(
                        "<text x=\"{x:.1}\" y=\"{y:.1}\" text-anchor=\"end\" font-size=\"10\" fill=\"#888\">{}</text>\n",
                        esc(&s.label)
                    );
                }
                continue;
            }
            let si = slot;
            slot += 1;
            let in_legend = !(s.label.is_empty() || s.label == "-");
            let ly = top + 16.0 + 16.0 * leg as f64;
            leg += usize::from(in_legend);
            let color = COLORS[si % COLORS.len()];
            let dash = if s.dashed {
                " stroke-dasharray=\"6 4\""
            } else {
                ""
            };
            if s.markers {
                for q in s
                    .points
                    .iter()
                    .filter(|q| q.0.is_finite() && q.1.is_finite())
                {
                    o += &format!(
                        "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"3.5\" fill=\"none\" stroke=\"{color}\" stroke-width=\"1.5\"/>\n",
                        px(q.0),
                        py(q.1)
                    );
                }
                if !in_legend {
                    continue;
                }
                o += &format!(
                    "<circle cx=\"{:.1}\" cy=\"{ly:.1}\" r=\"3.5\" fill=\"none\" stroke=\"{color}\" stroke-width=\"1.5\"/>\n<text x=\"{:.1}\" y=\"{:.1}\">{}</text>\n",
                    right - 175.0,
                    right - 154.0,
                    ly + 4.0,
                    esc(&s.label)
                );
                continue;
            }
            // Polylines between non-finite points.
            for run in s
                .points
                .split(|q| !(q.0.is_finite() && q.1.is_finite()))
                .filter(|r| !r.is_empty())
            {
                let pts: Vec<String> = run
                    .iter()
                    .map(|q| format!("{:.2},{:.2}", px(q.0), py(q.1)))
                    .collect();
                o += &format!(
                    "<polyline fill=\"none\" stroke=\"{color}\" stroke-width=\"1.5\"{dash} points=\"{}\"/>\n",
                    pts.join(" ")
                );
            }
            if !in_legend {
                continue;
            }
            o += &format!(
                "<line x1=\"{:.1}\" y1=\"{ly:.1}\" x2=\"{:.1}\" y2=\"{ly:.1}\" stroke=\"{color}\" stroke-width=\"1.5\"{dash}/>\n<text x=\"{:.1}\" y=\"{:.1}\">{}</text>\n",
                right - 190.0,
                right - 160.0,
                right - 154.0,
                ly + 4.0,
                esc(&s.label)
            );
        }
    }
    o += "</svg>\n";
    o
}

/// Write the panels to `path` (atomically).
pub fn write(panels: &[Panel], path: &Path) -> anyhow::Result<()> {
    let text = render(panels);
    write_atomic(path, |o| {
        o.write_all(text.as_bytes())?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_use_the_digits_of_the_step() {
        assert_eq!(tick(600.0, 200.0), "600");
        assert_eq!(tick(-0.4, 0.2), "-0.4");
        assert_eq!(tick(0.75, 0.05), "0.75");
        assert_eq!(tick(0.5, 0.25), "0.50");
        assert_eq!(tick(25.0, 2.5), "25.0");
        assert_eq!(tick(50.0, 25.0), "50");
        assert_eq!(tick(1e-17, 0.1), "0.0");
    }

    #[test]
    fn nice_ranges_cover_the_data_with_round_steps() {
        assert_eq!(nice_range(0.0, 720.0, 6), (0.0, 800.0, 200.0));
        let (a, b, s) = nice_range(-0.7611, -0.0202, 5);
        assert!(
            (s - 0.2).abs() < 1e-12 && a <= -0.7611 && b >= -0.0202,
            "{a} {b} {s}"
        );
        let (a, b, s) = nice_range(0.78, 1.0, 5);
        assert!((s - 0.05).abs() < 1e-12 && (a - 0.75).abs() < 1e-12 && (b - 1.0).abs() < 1e-12);
        // A flat series still gets a range.
        let (a, b, _) = nice_range(3.0, 3.0, 5);
        assert!(a < 3.0 && b > 3.0);
    }

    /// Reference lines are grey, dashed and labelled at their end, out of the legend; a series
    /// labelled "-" has no legend entry; twelve data series get twelve colours.
    #[test]
    fn reference_lines_and_unnamed_series_stay_out_of_the_legend() {
        let line = |label: &str, k: f64, reference: bool| Series {
            label: label.into(),
            points: vec![(0.0, 0.0), (1.0, k)],
            dashed: reference,
            markers: false,
            reference,
        };
        let mut series: Vec<Series> = (0..12)
            .map(|k| line(&format!("mode{k}"), k as f64, false))
            .collect();
        series.push(line("-", 0.5, false));
        series.push(line("3/rev", 3.0, true));
        let svg = render(&[Panel {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series,
        }]);
        let colours: std::collections::BTreeSet<&str> = COLORS.iter().copied().collect();
        assert_eq!(colours.len(), 12);
        for c in COLORS {
            assert!(svg.contains(&format!("stroke=\"{c}\"")), "{c}");
        }
        // 12 named data series in the legend (one legend line each), none for "-" or 3/rev
        assert_eq!(
            svg.matches("<line x1=").count() - svg.matches("stroke=\"#ddd\"").count(),
            12
        );
        assert!(svg.contains("fill=\"#888\">3/rev</text>") && !svg.contains(">-</text>"));
        assert!(svg.contains("stroke=\"#aaa\""));
    }

    /// The end points of a series land on the corners of the plot area when they span the
    /// nice range; labels are escaped; a NaN breaks the line into two polylines.
    #[test]
    fn points_map_onto_the_plot_area() {
        let p = Panel {
            title: "r <&> z".into(),
            x_label: "wake age (deg)".into(),
            y_label: "r/R".into(),
            series: vec![
                Series {
                    label: "free wake".into(),
                    points: vec![(0.0, 0.0), (50.0, f64::NAN), (100.0, 1.0)],
                    dashed: false,
                    markers: false,
                    reference: false,
                },
                Series {
                    label: "Landgrebe".into(),
                    points: vec![(0.0, 0.0), (100.0, 1.0)],
                    dashed: true,
                    markers: false,
                    reference: false,
                },
            ],
        };
        let svg = render(&[p]);
        assert!(svg.starts_with("<svg ") && svg.ends_with("</svg>\n"));
        assert!(svg.contains("r &lt;&amp;&gt; z"));
        let left = MARGIN_L;
        let bottom = PANEL_H - MARGIN_B;
        let (right, top) = (WIDTH - MARGIN_R, MARGIN_T);
        let want = format!("points=\"{left:.2},{bottom:.2} {right:.2},{top:.2}\"");
        assert!(svg.contains(&want), "{svg}");
        assert_eq!(svg.matches("<polyline").count(), 3);
        assert_eq!(svg.matches("stroke-dasharray").count(), 2);
    }
}
