//! The wake driven by external blades (the elastic rotor, `crate::rotor::wake_inflow`): the caller
//! supplies the lifting-line nodes and the bound circulation of every step, and the wake sheds and
//! convects them by the same [`FreeWake::march`] as its own rigid blades ([`FreeWake::step`]).

use super::lifting;
use super::march::Lattice;
use super::rotor::{FreeWake, Loads, PanelSample};
use super::WakeError;
use crate::model::rotor::WakeInitial;
use std::f64::consts::PI;

/// The blades of one externally driven wake step ([`FreeWake::step_driven`]).
#[derive(Debug, Clone, Copy)]
pub struct BladeDrive<'a> {
    /// Lifting-line node positions (the wake's span nodes, where the trailers leave the blade)
    /// at the end of the step, index `b * trailers + m` (m, frame H).
    pub nodes: &'a [[f64; 3]],
    /// Bound circulation per panel to shed, before roll-up and relaxation, index
    /// `b * panels + k` (m^2/s).
    pub gamma_m2_s: &'a [f64],
    /// Rotor thrust along the shaft (N), for [`FreeWake::loads`] (the far wake's
    /// `far_wake_motion = "momentum"` reads its C_T).
    pub thrust_n: f64,
    /// Rotor aerodynamic torque (N m), for [`FreeWake::loads`].
    pub torque_nm: f64,
}

impl FreeWake {
    /// Hand the blades to a caller: the wake restarts impulsively from the lifting-line nodes
    /// `nodes` (index `b * trailers + m`, m, frame H) with zero circulation, and from now on
    /// advances only by [`FreeWake::step_driven`]. Only before the first step and from an
    /// impulsive start; the Peters-He blend needs the wake's own lifting line and is refused.
    pub fn start_driven(&mut self, nodes: &[[f64; 3]]) -> Result<(), WakeError> {
        let bad = |m: String| Err(WakeError::Input(crate::error::InputError(m)));
        if self.steps > 0 || self.opts.numerics.initial != WakeInitial::Impulsive {
            return bad(
                "rotor model: wake.initial: a wake driven by external blades starts impulsively (\"impulsive\") and before its first step".into(),
            );
        }
        if self.blend.is_some() {
            return bad(
                "rotor model: wake.peters_he_blend must be 0 for a wake driven by external blades (the blend acts on the wake's own lifting line)".into(),
            );
        }
        self.check_nodes(nodes)?;
        self.lattice = Lattice::new(self.n_age, nodes);
        self.gamma.fill(0.0);
        self.gamma_bound.fill(0.0);
        self.ring.fill(0.0);
        self.samples.fill(PanelSample::default());
        self.colloc_vel.clear();
        self.loads = Loads::default();
        self.driven = true;
        Ok(())
    }

    fn check_nodes(&self, nodes: &[[f64; 3]]) -> Result<(), WakeError> {
        let n = self.nb() * self.nt();
        if nodes.len() != n {
            return Err(WakeError::Input(crate::error::InputError(format!(
                "driven wake: {} lifting-line nodes given, {n} expected (blades x wake.trailers)",
                nodes.len()
            ))));
        }
        if let Some(i) = nodes.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
            return Err(WakeError::NonFinite(format!(
                "lifting-line node {i} at step {}",
                self.steps + 1
            )));
        }
        Ok(())
    }

    /// One step driven by the caller's blades ([`FreeWake::start_driven`] first): the bound
    /// circulation `d.gamma_m2_s` is relaxed into the wake's (`gamma_bound += relax (Gamma -
    /// gamma_bound)`, `wake.relax`) and rolled up as in [`FreeWake::step`], and the wake sheds it
    /// and convects with the lifting line at `d.nodes` (the new level) by the same
    /// [`FreeWake::march`] as the rigid blades. No collocation points are evaluated: the caller
    /// asks for the induced velocity where it needs it ([`FreeWake::induced_at`]).
    pub fn step_driven(&mut self, d: &BladeDrive) -> Result<(), WakeError> {
        if !self.driven {
            return Err(WakeError::Input(crate::error::InputError(
                "FreeWake::step_driven before FreeWake::start_driven".into(),
            )));
        }
        self.check_nodes(d.nodes)?;
        let (nb, np) = (self.nb(), self.np());
        if d.gamma_m2_s.len() != nb * np || !d.gamma_m2_s.iter().all(|g| g.is_finite()) {
            return Err(WakeError::NonFinite(format!(
                "driven wake: {} bound circulations given ({} expected, all finite) at step {}",
                d.gamma_m2_s.len(),
                nb * np,
                self.steps + 1
            )));
        }
        let relax = self.opts.numerics.relax;
        for (gb, g) in self.gamma_bound.iter_mut().zip(d.gamma_m2_s) {
            *gb += relax * (g - *gb);
        }
        let gmax = self.roll_up_bound();
        let m = &self.model;
        let rho = m.atmosphere.density_kg_m3;
        let big_r = m.radius_m;
        let area = PI * big_r * big_r;
        let vt = m.tip_speed_m_s();
        self.loads = Loads {
            thrust_n: d.thrust_n,
            torque_nm: d.torque_nm,
            ct: d.thrust_n / (rho * area * vt * vt),
            cq: d.torque_nm / (rho * area * big_r * vt * vt),
            gamma_max_m2_s: gmax,
        };
        self.march(d.nodes)?;
        if self.opts.physics.blade_symmetry {
            self.copy_blade0();
        }
        Ok(())
    }

    /// Replace the bound circulation of the newest age (after [`FreeWake::step_driven`]) by
    /// `gamma_m2_s` (index `b * panels + k`): the implicit near-wake solve of the driven wake
    /// corrects what it shed. Only the strengths change; the markers stay where the step put
    /// them.
    pub fn set_driven_bound(&mut self, gamma_m2_s: &[f64]) -> Result<(), WakeError> {
        let (nb, np, na) = (self.nb(), self.np(), self.n_age);
        if !self.driven || gamma_m2_s.len() != nb * np || !gamma_m2_s.iter().all(|g| g.is_finite())
        {
            return Err(WakeError::NonFinite(format!(
                "driven wake: corrected bound circulation ({} given, {} expected, all finite) at step {}",
                gamma_m2_s.len(),
                nb * np,
                self.steps
            )));
        }
        self.gamma_bound.copy_from_slice(gamma_m2_s);
        let gmax = self.roll_up_bound();
        for b in 0..nb {
            for k in 0..np {
                self.ring[(b * np + k) * na] = if self.n_rollup == 0 {
                    self.gamma[b * np + k]
                } else {
                    self.gamma_bound[b * np + k]
                };
            }
        }
        self.loads.gamma_max_m2_s = gmax;
        Ok(())
    }

    /// Roll up every blade's bound circulation into the rings it sheds (outboard of the peak,
    /// the peak); returns the largest |bound circulation| (m^2/s).
    fn roll_up_bound(&mut self) -> f64 {
        let (nb, np) = (self.nb(), self.np());
        let search = self.rollup_panels();
        for b in 0..nb {
            let r = b * np..(b + 1) * np;
            let (rolled, _) = lifting::roll_up(&self.gamma_bound[r.clone()], search);
            self.gamma[r].copy_from_slice(&rolled);
        }
        self.gamma_bound.iter().fold(0.0f64, |m, g| m.max(g.abs()))
    }
}
