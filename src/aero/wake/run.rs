//! Marching a wake for whole revolutions ([`FreeWake::run_revs`]) and its summary.

use super::rotor::FreeWake;
use super::WakeError;

/// Result of a run of whole revolutions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSummary {
    /// C_T averaged over the last revolution.
    pub ct: f64,
    /// C_Q averaged over the last revolution.
    pub cq: f64,
    /// Steps taken.
    pub steps: usize,
    /// Segments in the last evaluation.
    pub segments: usize,
    /// Mean C_T and C_Q over the averaging window, when one was asked for
    /// ([`super::study::RunConfig::average_revs`]).
    pub mean: Option<(f64, f64)>,
}

impl FreeWake {
    /// Run `revs` revolutions; `on_step` sees the wake after every step.
    pub fn run_revs(
        &mut self,
        revs: f64,
        mut on_step: impl FnMut(&FreeWake),
    ) -> Result<RunSummary, WakeError> {
        let per_rev = (360.0 / self.opts().numerics.dpsi_deg).round() as usize;
        let n = (revs * 360.0 / self.opts().numerics.dpsi_deg).round() as usize;
        let (mut ct, mut cq, mut k) = (0.0, 0.0, 0usize);
        for i in 0..n {
            self.step()?;
            if i + per_rev >= n {
                ct += self.loads().ct;
                cq += self.loads().cq;
                k += 1;
            }
            on_step(self);
        }
        let k = k.max(1) as f64;
        Ok(RunSummary {
            ct: ct / k,
            cq: cq / k,
            steps: n,
            segments: self.counters().last_segments,
            mean: None,
        })
    }
}
