//! Prescribed initial condition of the free wake (`[wake] initial = "prescribed"`).
//!
//! An impulsive start leaves, after `n` revolutions, only `n` revolutions of wake, the far wake
//! forms last and the starting vortex is still below the rotor, so the early loads and geometry
//! carry the start-up. Bhagwat & Leishman (JAHS 46(1), 2001) and Leishman (*Principles of
//! Helicopter Aerodynamics*, 2nd ed., ch. 10) start the free wake instead from a prescribed
//! full-length wake. Here:
//!
//! 1. C_T from blade-element theory with uniform momentum inflow ([`super::bemt::hover`]), and
//!    the bound circulation of the lifting line under that uniform inflow;
//! 2. the tip vortex of every blade on Landgrebe's geometry at that C_T
//!    ([`super::landgrebe`]: contraction `r/R = A + (1 - A) exp(-Lambda zeta)` and the two-slope
//!    descent), over the whole free + far wake; the inboard filaments contract in proportion
//!    to the tip vortex and descend with it (a ruled sheet between the root and the tip
//!    vortex: a simplification of Landgrebe's inboard sheet, whose shape is only an initial
//!    condition here);
//! 3. steady in the rotating frame: the level `i-1` positions are the same wake rotated back by
//!    one step, so PC2B uses its full stencil from the first step;
//! 4. cores grown by Squire's law to each node's age; ring strengths of all ages set to the bound
//!    circulation, which is then iterated a few times with the induced inflow of this wake
//!    (under-relaxed by `relax`).
//!
//! The converged (long-time) hover solution must not depend on this choice; docs/wake.md shows
//! the impulsive and prescribed runs side by side.

use super::bemt;
use super::landgrebe;
use super::rotor::FreeWake;
use super::WakeError;
use crate::compute::biot_savart::LAMB_OSEEN_ALPHA;

/// Lifting-line iterations with the prescribed wake's inflow before the first step.
const LOAD_ITERATIONS: usize = 6;

impl FreeWake {
    /// Replace the impulsive-start state by a full-length prescribed hover wake (module docs).
    pub(super) fn prescribe(&mut self) -> Result<(), WakeError> {
        let (nb, nt, na) = (self.nb(), self.nt(), self.n_age);
        let m = &self.model;
        let big_r = m.radius_m;
        let vt = m.tip_speed_m_s();
        let b0 = bemt::hover(m, self.polar.as_ref());
        // 1. Bound circulation under the uniform momentum inflow.
        for v in self.colloc_vel.iter_mut() {
            *v = [0.0, 0.0, -b0.lambda * vt];
        }
        self.update_loads(0.0, 1.0);
        // 2. Geometry: Landgrebe's tip vortex at the BEMT C_T.
        let sigma = self.model.solidity();
        let tw = landgrebe::linear_twist_deg(&self.model);
        let d = self.dpsi();
        let roots = self.roots(0.0);
        let mut pos = vec![[0.0; 3]; nb * nt * na];
        for b in 0..nb {
            for k in 0..nt {
                let f = b * nt + k;
                let p0 = roots[f];
                let rho0 = (p0[0] * p0[0] + p0[1] * p0[1]).sqrt();
                let th0 = p0[1].atan2(p0[0]);
                for j in 0..na {
                    let zeta = j as f64 * d;
                    let s = landgrebe::r_over_r(b0.ct, zeta);
                    let z = landgrebe::z_over_r(b0.ct, sigma, tw, nb, zeta) * big_r;
                    let th = th0 - zeta;
                    pos[f * na + j] = [rho0 * s * th.cos(), rho0 * s * th.sin(), p0[2] + z];
                }
            }
        }
        // 3. Steady in the rotating frame: level i-1 is the same wake one step back.
        let (c, sn) = (d.cos(), (-d).sin());
        let prev: Vec<[f64; 3]> = pos
            .iter()
            .map(|p| [c * p[0] - sn * p[1], sn * p[0] + c * p[1], p[2]])
            .collect();
        self.lattice.pos = pos;
        self.lattice.prev = prev;
        self.lattice.count = na;
        self.lattice.prev_count = na;
        for f in 0..nb * nt {
            for j in 0..na - 1 {
                let (a, e) = (
                    self.lattice.pos[f * na + j],
                    self.lattice.pos[f * na + j + 1],
                );
                let l =
                    ((e[0] - a[0]).powi(2) + (e[1] - a[1]).powi(2) + (e[2] - a[2]).powi(2)).sqrt();
                self.len[f * na + j] = l;
            }
        }
        // 4. Strengths and cores, iterated with the wake's own inflow.
        for it in 0..=LOAD_ITERATIONS {
            self.fill_history();
            let v = self.evaluate_current(0.0)?;
            if it == LOAD_ITERATIONS {
                self.lattice.vel = v;
            } else {
                self.update_loads(0.0, self.opts.numerics.relax);
            }
        }
        Ok(())
    }

    /// Ring strengths of every age = the current (rolled-up) bound circulation; cores grown by
    /// Squire's law to each age.
    fn fill_history(&mut self) {
        let (nb, nt, np, na) = (self.nb(), self.nt(), self.np(), self.n_age);
        let jr = self.n_rollup;
        for b in 0..nb {
            for k in 0..np {
                let base = (b * np + k) * na;
                self.ring[base..base + na].fill(self.gamma[b * np + k]);
                self.ring[base..base + jr].fill(self.gamma_bound[b * np + k]);
            }
        }
        let nu = self.model.atmosphere.kinematic_viscosity_m2_s;
        let dt = self.dpsi() / self.model.omega_rad_s;
        let cap = self.max_core_m();
        for b in 0..nb {
            for k in 0..nt {
                let f = b * nt + k;
                let rc0 = self.filament_core0(k);
                for j in 0..na {
                    let g = self.trailed_gamma(f, j).abs();
                    let delta = 1.0 + self.opts.physics.squire_a1 * g / nu;
                    let t = j as f64 * dt;
                    self.rc[f * na + j] = (rc0 * rc0 + 4.0 * LAMB_OSEEN_ALPHA * delta * nu * t)
                        .sqrt()
                        .min(cap);
                }
            }
        }
    }
}
