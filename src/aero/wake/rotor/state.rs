//! Read-only access to a [`FreeWake`]'s state for its users (the coupled and elastic rotors,
//! the studies, outputs, reports and tests). The fields are private to the wake: those the
//! wake's own step needs are visible inside `aero::wake` (its lifting line, initial condition,
//! driven blades and blade symmetry advance them), the others only here and in `rotor`.

use super::{Counters, FreeWake, Loads, PanelSample};
use crate::aero::wake::blend::NearFieldBlend;
use crate::aero::wake::eval::Evaluator;
use crate::aero::wake::march::Lattice;
use crate::aero::wake::polar::SectionPolar;
use crate::aero::wake::span::Span;
use crate::model::rotor::{RotorModel, WakeOptions};

impl FreeWake {
    /// The rotor.
    pub fn model(&self) -> &RotorModel {
        &self.model
    }
    /// Wake options (from `model.wake`, possibly overridden).
    pub fn opts(&self) -> &WakeOptions {
        &self.opts
    }
    /// Lifting-line stations.
    pub fn span(&self) -> &Span {
        &self.span
    }
    /// Wake markers; filament `b * trailers + m`, node `f * n_age + j`.
    pub fn lattice(&self) -> &Lattice {
        &self.lattice
    }
    /// Bound circulation per blade and panel after roll-up, index `b * panels + k` (m^2/s).
    pub fn gamma(&self) -> &[f64] {
        &self.gamma
    }
    /// Bound circulation before roll-up (the lifting-line solution), index `b * panels + k`
    /// (m^2/s).
    pub fn gamma_bound(&self) -> &[f64] {
        &self.gamma_bound
    }
    /// Blade-1 azimuth (rad).
    pub fn psi(&self) -> f64 {
        self.psi
    }
    /// Steps taken.
    pub fn steps(&self) -> usize {
        self.steps
    }
    /// Ages in the free wake (segments per free filament).
    pub fn n_free(&self) -> usize {
        self.n_free
    }
    /// Nodes per filament when the wake is full (free + far wake + 1).
    pub fn n_age(&self) -> usize {
        self.n_age
    }
    /// Loads of the last step.
    pub fn loads(&self) -> Loads {
        self.loads
    }
    /// Induced velocity at the collocation points of the last evaluation, index
    /// `b * panels + k` (m/s; empty for a driven wake).
    pub fn colloc_vel(&self) -> &[[f64; 3]] {
        &self.colloc_vel
    }
    /// Flow and load per blade and panel at the last load update (index `b * panels + k`).
    pub fn samples(&self) -> &[PanelSample] {
        &self.samples
    }
    /// Section polar.
    pub fn polar(&self) -> &dyn SectionPolar {
        self.polar.as_ref()
    }
    /// Velocity summation.
    pub fn evaluator(&self) -> &Evaluator {
        &self.eval
    }
    /// Peters-He near-field blend of the blade inflow, if `[wake] peters_he_blend` > 0.
    pub fn blend(&self) -> Option<&NearFieldBlend> {
        self.blend.as_ref()
    }
    /// Counters of the velocity evaluations and the guards.
    pub fn counters(&self) -> Counters {
        self.counters
    }
}
