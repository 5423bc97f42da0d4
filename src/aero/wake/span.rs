//! Spanwise discretization of the wake's lifting line: the trailed-filament and collocation
//! stations, with the chord and twist there (the same on every blade).

use crate::model::rotor::RotorModel;
use std::f64::consts::PI;

/// Spanwise discretization of the lifting line (same on every blade).
#[derive(Debug, Clone)]
pub struct Span {
    /// Trailed-filament stations r/R, root to tip: the mean of uniform and half-sine spacing
    /// (finer at the tip, but no panel shorter than about half the uniform one, which keeps the
    /// explicit circulation update stable).
    pub node_r: Vec<f64>,
    /// Collocation stations r/R (panel midpoints).
    pub colloc_r: Vec<f64>,
    /// Chord at the collocation stations (m).
    pub chord_m: Vec<f64>,
    /// Built-in twist at the collocation stations (rad).
    pub twist_rad: Vec<f64>,
    /// Chord at the filament stations (m), for the initial core radius.
    pub node_chord_m: Vec<f64>,
}

impl Span {
    /// Stations for `trailers` filaments on the blade of `m`.
    pub fn new(m: &RotorModel, trailers: usize) -> Self {
        let r0 = m.root_cutout_m / m.radius_m;
        let n = trailers;
        let node_r: Vec<f64> = (0..n)
            .map(|k| {
                let t = k as f64 / (n - 1) as f64;
                r0 + (1.0 - r0) * 0.5 * (t + (0.5 * PI * t).sin())
            })
            .collect();
        let colloc_r: Vec<f64> = node_r.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
        let chord_m = colloc_r.iter().map(|&r| m.section_at(r).0).collect();
        let twist_rad = colloc_r.iter().map(|&r| m.section_at(r).1).collect();
        let node_chord_m = node_r.iter().map(|&r| m.section_at(r).0).collect();
        Self {
            node_r,
            colloc_r,
            chord_m,
            twist_rad,
            node_chord_m,
        }
    }
    /// Number of panels.
    pub fn panels(&self) -> usize {
        self.colloc_r.len()
    }
}
