//! Time averages of a marched wake: the tip-vortex trajectory and the rotor coefficients over a
//! window of steps (`hhc wake hover --average-revs X`, `tip_vortex_mean.csv`; the hover verify
//! cases).
//!
//! A time-marched hover wake is aperiodic after about a revolution (docs/wake.md: the tip vortices
//! wander and pair), so a single snapshot of the geometry is not a result; Landgrebe's formulas
//! are fits to time-averaged measurements. Each sample is one blade's tip-vortex node at one step:
//! the mean over blades and steps of `r/R = sqrt(x^2 + y^2)/R` and `z/R` at every wake age, and the
//! standard deviation of the samples about it (how far the vortex wanders; not the error of the
//! mean, which needs the correlation time: the verify cases use block means for that).

use super::landgrebe;
use super::rotor::FreeWake;
use crate::io::write_atomic;
use std::path::Path;

/// A window's mean tip-vortex trajectory, for plotting ([`TipAverage::curve`]).
#[derive(Debug, Clone, PartialEq)]
pub struct TipMeanCurve {
    /// Steps in the window.
    pub steps: usize,
    /// Blades (samples per step and age).
    pub blades: usize,
    /// Mean thrust coefficient of the window.
    pub ct: f64,
    /// Wake age of each sample (deg).
    pub age_deg: Vec<f64>,
    /// Mean (r/R, z/R) of the tip vortex at each age (NaN where no sample).
    pub mean: Vec<(f64, f64)>,
    /// Landgrebe's (r/R, z/R) at the window's mean C_T (hover only).
    pub landgrebe: Option<Vec<(f64, f64)>>,
}

/// Running sums of the tip-vortex position per wake age and of C_T, C_Q.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TipAverage {
    sum: Vec<[f64; 4]>,
    n: Vec<usize>,
    ct: f64,
    cq: f64,
    steps: usize,
}

impl TipAverage {
    /// An empty average.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add the wake's current state: every blade's tip node at every age present, and the loads.
    pub fn add(&mut self, w: &FreeWake) {
        let big_r = w.model().radius_m;
        let count = w.lattice().count;
        if self.sum.len() < count {
            self.sum.resize(count, [0.0; 4]);
            self.n.resize(count, 0);
        }
        for b in 0..w.model().blades {
            let f = b * w.trailers() + w.trailers() - 1;
            for j in 0..count {
                let p = w.lattice().node(f, j);
                let r = (p[0] * p[0] + p[1] * p[1]).sqrt() / big_r;
                let z = p[2] / big_r;
                let s = &mut self.sum[j];
                s[0] += r;
                s[1] += z;
                s[2] += r * r;
                s[3] += z * z;
                self.n[j] += 1;
            }
        }
        self.ct += w.loads().ct;
        self.cq += w.loads().cq;
        self.steps += 1;
    }

    /// Steps added.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Mean C_T over the steps added.
    pub fn ct(&self) -> f64 {
        self.ct / self.steps.max(1) as f64
    }

    /// Mean C_Q over the steps added.
    pub fn cq(&self) -> f64 {
        self.cq / self.steps.max(1) as f64
    }

    /// Number of wake ages with samples.
    pub fn ages(&self) -> usize {
        self.n.iter().take_while(|&&n| n > 0).count()
    }

    /// Mean (r/R, z/R) of the tip vortex at age index j, if sampled.
    pub fn mean(&self, j: usize) -> Option<(f64, f64)> {
        let n = *self.n.get(j)? as f64;
        (n > 0.0).then(|| (self.sum[j][0] / n, self.sum[j][1] / n))
    }

    /// Mean at wake age `age_deg` for a wake step of `dpsi_deg`.
    pub fn mean_at(&self, age_deg: f64, dpsi_deg: f64) -> Option<(f64, f64)> {
        self.mean((age_deg / dpsi_deg).round() as usize)
    }

    /// Standard deviation (r/R, z/R) of the samples at age index j (0 with one sample).
    pub fn std(&self, j: usize) -> Option<(f64, f64)> {
        let (mr, mz) = self.mean(j)?;
        let n = self.n[j] as f64;
        if n < 2.0 {
            return Some((0.0, 0.0));
        }
        let var = |s2: f64, m: f64| ((s2 / n - m * m) * n / (n - 1.0)).max(0.0).sqrt();
        Some((var(self.sum[j][2], mr), var(self.sum[j][3], mz)))
    }

    /// Landgrebe's tip-vortex (r/R, z/R) at every sampled age index and the window's mean C_T
    /// (solidity, fitted linear twist and blade count of the model).
    pub fn landgrebe(&self, w: &FreeWake) -> Vec<(f64, f64)> {
        let m = w.model();
        let (ct, sigma, tw) = (self.ct(), m.solidity(), landgrebe::linear_twist_deg(m));
        (0..self.ages())
            .map(|j| {
                let a = (j as f64 * w.opts().numerics.dpsi_deg).to_radians();
                (
                    landgrebe::r_over_r(ct, a),
                    landgrebe::z_over_r(ct, sigma, tw, m.blades, a),
                )
            })
            .collect()
    }

    /// The window's mean trajectory as plain numbers for a plot (`crate::report::wake` draws it):
    /// the mean (r/R, z/R) per wake age and, in hover, Landgrebe's trajectory at the window's mean
    /// C_T.
    pub fn curve(&self, w: &FreeWake, hover: bool) -> TipMeanCurve {
        let d = w.opts().numerics.dpsi_deg;
        TipMeanCurve {
            steps: self.steps,
            blades: w.model().blades,
            ct: self.ct(),
            age_deg: (0..self.ages()).map(|j| j as f64 * d).collect(),
            mean: (0..self.ages())
                .map(|j| self.mean(j).unwrap_or((f64::NAN, f64::NAN)))
                .collect(),
            landgrebe: hover.then(|| self.landgrebe(w)),
        }
    }

    /// Write `wake_age_deg,r_over_r,z_over_r,r_std,z_std,samples` per age; in hover also
    /// Landgrebe's tip-vortex position at the window's mean C_T (`landgrebe_r_over_r`,
    /// `landgrebe_z_over_r`: solidity, fitted linear twist and blade count of the model).
    pub fn write_csv(&self, w: &FreeWake, hover: bool, path: &Path) -> anyhow::Result<()> {
        let d = w.opts().numerics.dpsi_deg;
        let refs = if hover { self.landgrebe(w) } else { Vec::new() };
        write_atomic(path, |o| {
            write!(o, "wake_age_deg,r_over_r,z_over_r,r_std,z_std,samples")?;
            if hover {
                write!(o, ",landgrebe_r_over_r,landgrebe_z_over_r")?;
            }
            writeln!(o)?;
            for j in 0..self.ages() {
                let (Some((r, z)), Some((sr, sz))) = (self.mean(j), self.std(j)) else {
                    continue;
                };
                let age = j as f64 * d;
                write!(o, "{age:.4},{r:.6},{z:.6},{sr:.6},{sz:.6},{}", self.n[j])?;
                if let Some((lr, lz)) = refs.get(j) {
                    write!(o, ",{lr:.6},{lz:.6}")?;
                }
                writeln!(o)?;
            }
            Ok(())
        })
    }
}
