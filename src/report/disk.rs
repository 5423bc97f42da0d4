//! Rotor-disk maps as SVG: a quantity over azimuth and radius (the airloads plot of the UH-60A
//! Airloads Program and of HART II: `M^2 c_n` over the disk), viewed from above with the free
//! stream from the top, blade azimuth psi = 0 at the tail (bottom), psi = 90 deg on the
//! advancing side (right), counter-clockwise rotation.
//!
//! Each sample `(psi_i, r_j)` colours the annular cell between the midpoints to its neighbours
//! (azimuth wraps around; radius clamped to the first and last sample), drawn as a polygon of
//! four to twelve points. The colour scale is diverging (blue - white - red) and symmetric about
//! zero when the data change sign, sequential (white - red) otherwise; a colour bar gives the
//! scale.

use crate::io::write_atomic;
use std::fmt::Write as _;
use std::path::Path;

/// One disk: values `v[i][j]` at azimuth `psi_deg[i]` (ascending, within one revolution) and
/// radius `r_over_r[j]` (ascending, in (0, 1]).
#[derive(Debug, Clone, PartialEq)]
pub struct Disk {
    /// Title above the disk.
    pub title: String,
    /// Label of the colour bar (with its unit).
    pub label: String,
    /// Azimuths (deg).
    pub psi_deg: Vec<f64>,
    /// Radii / R.
    pub r_over_r: Vec<f64>,
    /// Values, one row per azimuth.
    pub v: Vec<Vec<f64>>,
}

const SIZE: f64 = 360.0;
const RADIUS: f64 = 140.0;

/// The colour of `t` in [-1, 1] (diverging) as `#rrggbb`.
fn colour(t: f64) -> String {
    let t = if t.is_finite() {
        t.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let (r, g, b) = if t >= 0.0 {
        (1.0, 1.0 - 0.85 * t, 1.0 - 0.9 * t)
    } else {
        (1.0 + 0.9 * t, 1.0 + 0.6 * t, 1.0)
    };
    let c = |x: f64| (255.0 * x.clamp(0.0, 1.0)).round() as u8;
    format!("#{:02x}{:02x}{:02x}", c(r), c(g), c(b))
}

/// The colour scale of the values: `(lo, hi)` mapped to `[-1, 1]` (symmetric about zero when
/// the values change sign) or to `[0, 1]`.
fn scale(d: &Disk) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::MAX, f64::MIN);
    for x in d.v.iter().flatten().filter(|x| x.is_finite()) {
        lo = lo.min(*x);
        hi = hi.max(*x);
    }
    if lo > hi {
        return (-1.0, 1.0);
    }
    if lo < 0.0 && hi > 0.0 {
        let m = lo.abs().max(hi);
        (-m, m)
    } else if hi > lo {
        (lo, hi)
    } else {
        (lo - 1.0, hi + 1.0)
    }
}

/// The point of the disk at azimuth `psi` (rad) and radius `r` / R, centred at `(cx, cy)`.
fn at(cx: f64, cy: f64, psi: f64, r: f64) -> (f64, f64) {
    (cx + RADIUS * r * psi.sin(), cy + RADIUS * r * psi.cos())
}

/// Cell edges: midpoints between neighbours.
fn edges(x: &[f64], wrap: Option<f64>) -> Vec<(f64, f64)> {
    let n = x.len();
    (0..n)
        .map(|i| {
            let lo = match (i, wrap) {
                (0, Some(p)) => 0.5 * (x[n - 1] - p + x[0]),
                (0, None) => x[0],
                _ => 0.5 * (x[i - 1] + x[i]),
            };
            let hi = match (i + 1 == n, wrap) {
                (true, Some(p)) => 0.5 * (x[n - 1] + x[0] + p),
                (true, None) => x[n - 1],
                _ => 0.5 * (x[i] + x[i + 1]),
            };
            (lo, hi)
        })
        .collect()
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The SVG text of the disks side by side.
pub fn render(disks: &[Disk]) -> String {
    let width = SIZE * disks.len().max(1) as f64;
    let height = SIZE + 40.0;
    let mut o = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" viewBox=\"0 0 {width} {height}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    for (k, d) in disks.iter().enumerate() {
        let cx = k as f64 * SIZE + SIZE / 2.0;
        let cy = 30.0 + RADIUS + 10.0;
        let (lo, hi) = scale(d);
        let diverging = lo < 0.0 && hi > 0.0;
        let norm = |x: f64| {
            if diverging {
                x / hi
            } else {
                (x - lo) / (hi - lo)
            }
        };
        let _ = writeln!(
            o,
            "<text x=\"{cx}\" y=\"18\" text-anchor=\"middle\" font-size=\"13\">{}</text>",
            esc(&d.title)
        );
        let pe = edges(&d.psi_deg, Some(360.0));
        let re = edges(&d.r_over_r, None);
        for (i, row) in d.v.iter().enumerate() {
            let (p0, p1) = (pe[i].0.to_radians(), pe[i].1.to_radians());
            // enough points along the arc for a smooth outline of a wide cell
            let arc = ((p1 - p0).abs() / 6f64.to_radians()).ceil().max(1.0) as usize;
            for (j, x) in row.iter().enumerate() {
                let (r0, r1) = re[j];
                let mut pts = Vec::with_capacity(2 * arc + 2);
                for s in 0..=arc {
                    pts.push(at(cx, cy, p0 + (p1 - p0) * s as f64 / arc as f64, r1));
                }
                for s in (0..=arc).rev() {
                    pts.push(at(cx, cy, p0 + (p1 - p0) * s as f64 / arc as f64, r0));
                }
                let path: Vec<String> = pts.iter().map(|(a, b)| format!("{a:.1},{b:.1}")).collect();
                let c = colour(norm(*x));
                let _ = writeln!(
                    o,
                    "<polygon points=\"{}\" fill=\"{c}\" stroke=\"{c}\" stroke-width=\"0.3\"/>",
                    path.join(" ")
                );
            }
        }
        // outline, azimuth labels, free-stream arrow
        let _ = writeln!(
            o,
            "<circle cx=\"{cx}\" cy=\"{cy}\" r=\"{RADIUS}\" fill=\"none\" stroke=\"#444\"/>"
        );
        for (deg, dx, dy) in [
            (0, 0.0, 16.0),
            (90, 20.0, 4.0),
            (180, 0.0, -8.0),
            (270, -22.0, 4.0),
        ] {
            let (x, y) = at(cx, cy, f64::from(deg).to_radians(), 1.0);
            let _ = writeln!(
                o,
                "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" fill=\"#444\">{deg}°</text>",
                x + dx,
                y + dy
            );
        }
        let _ = writeln!(
            o,
            "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"#444\">V ↓</text>",
            cx - RADIUS,
            cy - RADIUS + 4.0
        );
        // colour bar
        let (bx, by, bw) = (cx - 100.0, cy + RADIUS + 22.0, 200.0);
        for s in 0..40 {
            let t = s as f64 / 39.0;
            let x = lo + t * (hi - lo);
            let _ = writeln!(
                o,
                "<rect x=\"{:.1}\" y=\"{by}\" width=\"{:.1}\" height=\"8\" fill=\"{}\"/>",
                bx + t * bw - bw / 80.0,
                bw / 39.0,
                colour(norm(x))
            );
        }
        let _ = writeln!(
            o,
            "<text x=\"{bx}\" y=\"{:.1}\" text-anchor=\"end\" font-size=\"10\">{lo:.3} </text><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"10\"> {hi:.3}</text><text x=\"{cx}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"11\">{}</text>",
            by + 8.0,
            bx + bw,
            by + 8.0,
            by - 3.0,
            esc(&d.label)
        );
    }
    o.push_str("</svg>\n");
    o
}

/// Write the disks to `path` (atomically).
pub fn write(disks: &[Disk], path: &Path) -> anyhow::Result<()> {
    let s = render(disks);
    write_atomic(path, |w| Ok(w.write_all(s.as_bytes())?))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every sample gets one cell, the cells tile the annulus (azimuth edges wrap, radius edges
    /// end at the outer samples), and the scale is symmetric for data of both signs.
    #[test]
    fn cells_tile_the_disk_and_the_scale_is_symmetric() {
        let psi: Vec<f64> = (0..36).map(|i| 10.0 * i as f64).collect();
        let e = edges(&psi, Some(360.0));
        assert!((e[0].0 - -5.0).abs() < 1e-12 && (e[35].1 - 355.0).abs() < 1e-12);
        let span: f64 = e.iter().map(|(a, b)| b - a).sum();
        assert!((span - 360.0).abs() < 1e-9, "{span}");
        let r = [0.2, 0.5, 1.0];
        let er = edges(&r, None);
        assert_eq!(er, vec![(0.2, 0.35), (0.35, 0.75), (0.75, 1.0)]);
        let d = Disk {
            title: "t".into(),
            label: "x".into(),
            psi_deg: psi.clone(),
            r_over_r: r.to_vec(),
            v: psi
                .iter()
                .map(|p| r.iter().map(|x| x * p.to_radians().sin()).collect())
                .collect(),
        };
        let (lo, hi) = scale(&d);
        assert!((lo + hi).abs() < 1e-12 && hi > 0.99);
        let svg = render(&[d]);
        assert_eq!(svg.matches("<polygon").count(), 36 * 3);
        assert_eq!(colour(0.0), "#ffffff");
        assert_ne!(colour(1.0), colour(-1.0));
    }
}
