//! Isolated rotor with rigid blades and prescribed pitch and flapping (`hhc aero rotor`).
//!
//! Blade pitch theta = theta_0 + theta_1c cos psi + theta_1s sin psi + twist(r); rigid flapping
//! beta = beta_0 + beta_1c cos psi + beta_1s sin psi about a hinge at offset e. Each blade carries
//! `elements` blade elements between the root cut-out and the tip; every azimuth step each
//! element goes through the blade-element path of [`super::blade`]: its motion from
//! [`super::blade::RigidBlade`], the air velocity from the free stream and the inflow model, the
//! loads from the static tables (quasi-steady, flow at the 3/4-chord point) or the ONERA-EDLIN
//! states (flow at the pitch axis plus pitch rates, constants per airfoil), and the normal loads
//! drive the inflow states ([`super::inflow`]). Sections in reverse flow or slower than
//! 0.1 Omega R use the static table (the stall states restart from their steady values when the
//! section leaves that region). The march runs revolution by
//! revolution until the revolution-mean C_T changes by less than `periodic_tolerance` (relative)
//! between two revolutions: a periodic steady state.
//!
//! C_T = T/(rho pi R^2 (Omega R)^2), C_P = P/(rho pi R^2 (Omega R)^3), figure of merit
//! FM = C_T^(3/2) / (sqrt 2 C_P).

use super::airfoil::{AirfoilTable, Coeffs};
use super::blade::{
    self, RigidBlade, SectionInput, SectionParams, SectionState, SpanAirfoils, TipLoss,
};
use super::inflow::{self, InflowInput, InflowKind, InflowParams, InflowState};
use super::AeroError;
use crate::model::rotor::{ElementSpacing, RotorModel};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// One blade element.
#[derive(Debug, Clone)]
pub struct Element {
    /// Mid radius (m).
    pub r_m: f64,
    /// Width (m).
    pub dr_m: f64,
    /// Chord (m).
    pub chord_m: f64,
    /// Built-in twist (rad).
    pub twist_rad: f64,
    /// Pitch axis behind the leading edge / chord.
    pub x_ref_over_c: f64,
    /// The section's blade-element parameters (airfoil model, chord, atmosphere).
    pub section: SectionParams,
    /// Inflow shape values at this radius (one per inflow state).
    pub shapes: Vec<f64>,
}

/// Per-element record of one azimuth step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementRecord {
    /// Blade azimuth (rad).
    pub psi_rad: f64,
    /// r/R.
    pub r_over_r: f64,
    /// Angle of attack (rad).
    pub alpha_rad: f64,
    /// Mach number.
    pub mach: f64,
    /// Coefficients used.
    pub c: Coeffs,
    /// Normal (thrust-direction) force per span in H (N/m).
    pub fz_n_m: f64,
    /// Induced inflow ratio at the element.
    pub lambda_i: f64,
}

/// Rotor totals over one revolution (means).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorTotals {
    /// Thrust (N).
    pub thrust_n: f64,
    /// Shaft torque (N m).
    pub torque_n_m: f64,
    /// Power (W).
    pub power_w: f64,
    /// C_T.
    pub ct: f64,
    /// C_P.
    pub cp: f64,
    /// Figure of merit.
    pub fm: f64,
}

/// The time-marching simulation.
pub struct RotorSim {
    /// The rotor.
    pub model: RotorModel,
    /// Elements of one blade.
    pub elements: Vec<Element>,
    /// Inflow model.
    pub inflow: InflowParams,
    /// Inflow state.
    pub inflow_state: InflowState,
    /// Section states, index `blade * elements + element`.
    section_states: Vec<SectionState>,
    /// Steps per revolution.
    pub steps_per_rev: usize,
    /// Current step count.
    pub step_count: usize,
    flow_in: InflowInput,
    /// Records of blade 1 over the current revolution.
    pub blade1: Vec<ElementRecord>,
    acc: [f64; 2],
}

fn inflow_kind(m: &RotorModel) -> Result<InflowKind, AeroError> {
    inflow::kind_of(&m.aero).ok_or_else(|| {
        AeroError::Input(format!(
            "rotor model: aero.inflow = \"{}\" is run by `aero::isolated::run` through the free-vortex wake (aero::wake::coupled), not by RotorSim",
            m.aero.inflow
        ))
    })
}

impl RotorSim {
    /// Set up from a validated model; `resolve` gives the table of an airfoil name.
    pub fn new(
        model: &RotorModel,
        resolve: &dyn Fn(&str) -> Result<AirfoilTable, AeroError>,
    ) -> Result<Self, AeroError> {
        model.validate()?;
        model.aero.validate()?;
        let a = &model.aero;
        let kind = inflow_kind(model)?;
        let (r0, rr) = (model.root_cutout_m, model.radius_m);
        let n = a.elements;
        let edge = |k: usize| {
            let x = k as f64 / n as f64;
            match a.spacing {
                ElementSpacing::Cosine => r0 + (rr - r0) * (0.5 * PI * x).sin(),
                ElementSpacing::Uniform => r0 + (rr - r0) * x,
            }
        };
        let airfoils = SpanAirfoils::from_model(model, resolve)?;
        // One section model per distinct airfoil (ONERA constants by airfoil name).
        let models = super::blade::section_models(&airfoils, a.dynamic_stall)?;
        let mut elements = Vec::with_capacity(n);
        for k in 0..n {
            let (e0, e1) = (edge(k), edge(k + 1));
            let r = 0.5 * (e0 + e1);
            let (_, twist, _, _) = model.section_at(r / rr);
            let section = SectionParams::of_rotor(model, &airfoils, &models, r / rr);
            elements.push(Element {
                r_m: r,
                dr_m: e1 - e0,
                chord_m: section.chord_m,
                twist_rad: twist,
                x_ref_over_c: section.x_ref_over_c,
                section,
                shapes: Vec::new(),
            });
        }
        let inflow = InflowParams::new(kind)?;
        for el in &mut elements {
            el.shapes = inflow.shapes(el.r_m / rr);
        }
        let vr = model.tip_speed_m_s();
        let vinf = model.flight.freestream_h();
        let flow_in = InflowInput {
            mu: vinf[0].hypot(vinf[1]) / vr,
            lambda_c: -vinf[2] / vr,
        };
        let inflow_state = inflow::init(&inflow, &flow_in, None)?;
        let nsec = n * model.blades;
        Ok(Self {
            model: model.clone(),
            elements,
            inflow,
            inflow_state,
            section_states: vec![SectionState::default(); nsec],
            steps_per_rev: (360.0 / a.azimuth_step_deg).round() as usize,
            step_count: 0,
            flow_in,
            blade1: Vec::new(),
            acc: [0.0; 2],
        })
    }

    /// Azimuth step (rad).
    pub fn dpsi(&self) -> f64 {
        2.0 * PI / self.steps_per_rev as f64
    }

    /// One azimuth step: loads at the current azimuth, then advance stall and inflow states.
    pub fn step(&mut self) -> Result<(), AeroError> {
        let m = &self.model;
        let om = m.omega_rad_s;
        let rr = m.radius_m;
        let vr = om * rr;
        let rho = m.atmosphere.density_kg_m3;
        let dpsi = self.dpsi();
        let dt = dpsi / om;
        let psi0 = self.step_count as f64 * dpsi;
        let t = psi0 / om;
        let vinf = Vector3::from(m.flight.freestream_h());
        let nb = m.blades;
        let ne = self.elements.len();
        let mut loads = Vec::with_capacity(nb * ne);
        let (mut thrust, mut torque) = (0.0, 0.0);
        let first_of_rev = self.step_count.is_multiple_of(self.steps_per_rev);
        if first_of_rev {
            self.blade1.clear();
        }
        for k in 0..nb {
            let psi = psi0 + 2.0 * PI * k as f64 / nb as f64;
            let blade = RigidBlade::from_model(m, psi);
            for (i, el) in self.elements.iter().enumerate() {
                let sec = k * ne + i;
                let (p, motion) = blade.section(el.r_m, el.twist_rad);
                let rb = el.r_m / rr;
                let lam_i = self
                    .inflow
                    .induced_from_shapes(&self.inflow_state.x, &el.shapes, psi);
                let input = SectionInput {
                    motion,
                    v_air_m_s: vinf - Vector3::z() * (lam_i * vr),
                    tip_loss: m.aero.tip_loss.then_some(TipLoss {
                        blades: nb,
                        r_over_r: rb,
                        pitch_rad: blade.theta[0] + el.twist_rad,
                    }),
                };
                let state = &mut self.section_states[sec];
                let out = blade::calc_output(&el.section, t, &input, state)?;
                blade::update_states(&el.section, t, dt, &input, state)?;
                let fh = out.force_n_m;
                let fz = fh[2];
                thrust += fz * el.dr_m;
                torque -= p.cross(&fh)[2] * el.dr_m;
                loads.push((
                    el.shapes.as_slice(),
                    psi,
                    fz * el.dr_m / (rho * om * om * rr.powi(4)),
                ));
                if k == 0 {
                    self.blade1.push(ElementRecord {
                        psi_rad: psi0,
                        r_over_r: rb,
                        alpha_rad: out.flow.alpha_rad,
                        mach: out.flow.mach,
                        c: out.coeffs,
                        fz_n_m: fz,
                        lambda_i: lam_i,
                    });
                }
            }
        }
        if !(thrust.is_finite() && torque.is_finite()) {
            return Err(AeroError::Numerical(format!(
                "non-finite rotor loads at step {}",
                self.step_count
            )));
        }
        self.acc[0] += thrust;
        self.acc[1] += torque;
        let forcing = self.inflow.forcing_from_shapes(&loads);
        inflow::update_states(
            &self.inflow,
            dpsi,
            &self.flow_in,
            &forcing,
            &mut self.inflow_state,
        )?;
        self.step_count += 1;
        Ok(())
    }

    /// March one revolution; returns its mean totals.
    pub fn revolution(&mut self) -> Result<RotorTotals, AeroError> {
        self.acc = [0.0; 2];
        for _ in 0..self.steps_per_rev {
            self.step()?;
        }
        let n = self.steps_per_rev as f64;
        let m = &self.model;
        let (t, q) = (self.acc[0] / n, self.acc[1] / n);
        let area = PI * m.radius_m * m.radius_m;
        let vr = m.tip_speed_m_s();
        let rho = m.atmosphere.density_kg_m3;
        let ct = t / (rho * area * vr * vr);
        let p = q * m.omega_rad_s;
        let cp = p / (rho * area * vr * vr * vr);
        let fm = if ct > 0.0 && cp > 0.0 {
            ct.powf(1.5) / (2f64.sqrt() * cp)
        } else {
            0.0
        };
        Ok(RotorTotals {
            thrust_n: t,
            torque_n_m: q,
            power_w: p,
            ct,
            cp,
            fm,
        })
    }

    /// Area-weighted mean induced inflow over the disk (root cut-out included as 0..R).
    pub fn mean_induced(&self) -> f64 {
        let (nr, np) = (200, 72);
        let mut acc = 0.0;
        for i in 0..nr {
            let rb = (i as f64 + 0.5) / nr as f64;
            for j in 0..np {
                let psi = 2.0 * PI * j as f64 / np as f64;
                acc += inflow::calc_output(&self.inflow, &self.inflow_state, rb, psi) * 2.0 * rb
                    / nr as f64
                    / np as f64;
            }
        }
        acc
    }
}

/// Result of [`run`].
#[derive(Debug, Clone)]
pub struct RotorRun {
    /// Totals of the last revolution.
    pub totals: RotorTotals,
    /// Revolution-mean C_T and C_P of every revolution.
    pub history: Vec<(usize, f64, f64)>,
    /// Whether the periodicity tolerance was met.
    pub converged: bool,
    /// Area-mean induced inflow at the end.
    pub lambda_mean: f64,
    /// Inflow grid at the end: (r/R, psi rad, lambda_i).
    pub inflow_grid: Vec<(f64, f64, f64)>,
    /// Blade 1 records over the last revolution.
    pub blade1: Vec<ElementRecord>,
    /// Solidity.
    pub solidity: f64,
}

/// March the finite-state inflow rotor ([`RotorSim`]: uniform, Pitt-Peters or Peters-He) to a
/// periodic steady state (at least 3 revolutions, at most `aero.revolutions`). Not converging
/// within `aero.revolutions` is a numerical error. `aero.inflow = "free-wake"` is an input
/// error here: [`super::isolated::run`] chooses the driver.
pub fn run_finite_state(
    model: &RotorModel,
    resolve: &dyn Fn(&str) -> Result<AirfoilTable, AeroError>,
) -> Result<RotorRun, AeroError> {
    let mut sim = RotorSim::new(model, resolve)?;
    let mut history = Vec::new();
    let mut last: Option<RotorTotals> = None;
    let mut converged = false;
    let mut totals = None;
    for rev in 1..=model.aero.revolutions {
        let t = sim.revolution()?;
        history.push((rev, t.ct, t.cp));
        if let Some(p) = last {
            let scale = t.ct.abs().max(1e-5);
            if rev >= 3 && (t.ct - p.ct).abs() <= model.aero.periodic_tolerance * scale {
                converged = true;
                totals = Some(t);
                break;
            }
        }
        last = Some(t);
        totals = Some(t);
    }
    let totals = totals.expect("at least one revolution");
    if !converged {
        return Err(AeroError::Numerical(format!(
            "no periodic steady state after {} revolutions (C_T history {:?}); raise aero.revolutions or aero.periodic_tolerance",
            model.aero.revolutions,
            history.iter().map(|h| h.1).collect::<Vec<_>>()
        )));
    }
    let mut grid = Vec::new();
    for el in &sim.elements {
        for j in 0..36 {
            let psi = 2.0 * PI * j as f64 / 36.0;
            let rb = el.r_m / model.radius_m;
            grid.push((
                rb,
                psi,
                inflow::calc_output(&sim.inflow, &sim.inflow_state, rb, psi),
            ));
        }
    }
    Ok(RotorRun {
        totals,
        history,
        converged,
        lambda_mean: sim.mean_induced(),
        inflow_grid: grid,
        blade1: sim.blade1.clone(),
        solidity: model.solidity(),
    })
}
