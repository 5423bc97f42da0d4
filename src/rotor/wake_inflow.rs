//! The free-vortex wake as the inflow of the coupled elastic rotor (`aero.inflow =
//! "free-wake"` in [`super::aeroelastic`]): the wake of [`crate::aero::wake`] driven by the
//! deformed blades ([`FreeWake::start_driven`], [`FreeWake::step_driven`]) instead of its own
//! rigid lifting line.
//!
//! # Method
//! Every `k = wake.dpsi_deg / dpsi_deg` rotor steps (the wake's azimuth step is a whole multiple
//! of the rotor's; default 10 deg against 2 deg, `k = 5`), after the rotor step is accepted:
//! 1. **lifting line**: the wake's span nodes `r_m` (`wake.trailers` of them, root cut-out to
//!    tip, [`crate::aero::wake::rotor::Span`]) are placed on the deformed blade: the beam's load
//!    points (position `x(s)` of the reference line and section frame `[span, leading edge,
//!    normal]`) are interpolated linearly in the undeformed arc length `s = r_m - r_root`
//!    (extrapolated linearly beyond the first and last point) and moved from the reference line
//!    (the feathering axis, at `pitch_axis_over_c` of the chord from the leading edge) to the
//!    quarter chord, `x_qc = x + (x_ref / c - 1/4) c e_2`, along the interpolated leading-edge
//!    axis `e_2`. (The rigid wake's lifting line is the pitch axis; with the default 0.25 both
//!    are the quarter chord.)
//! 2. **bound circulation**: Kutta-Joukowski at every aerodynamic station from the accepted
//!    step's section output, `Gamma = 1/2 |U| c c_l` (`|U|` the section's in-plane speed, `c_l`
//!    the static or ONERA lift coefficient the section used), times the ramp-on load factor,
//!    interpolated linearly in r/R from the stations to the wake's panel midpoints (held
//!    constant beyond the outermost stations);
//! 3. **wake step**: the wake relaxes that circulation into its bound vortex (`wake.relax`),
//!    rolls it up, sheds it and convects its markers with the lifting line at the new nodes
//!    (the same march as the rigid-blade wake), in the free stream of the flight state the
//!    rotor flies (not the rotor file's own `[flight]`);
//! 4. **induced velocity**: the Biot-Savart sum of the whole wake (every blade's bound vortex
//!    and trailed and shed filaments, the wake's evaluator) at the actual positions of the
//!    stations (the beam load points) is stored and **held** over the next `k` rotor steps,
//!    like the finite-state inflow states: the air velocity of a station is the free stream plus
//!    its held induced velocity, on every Newton iterate of those steps.
//!
//! The coupling of circulation and inflow is explicit and lagged by one wake step: the
//! induced velocity that sets a section's lift comes from the circulation shed at the previous
//! wake step. The rigid lifting line solves its own near wake implicitly (Weissinger-type,
//! [`crate::aero::wake::lifting`]); here the relaxation `wake.relax` (default 0.5) stands in for
//! it: the explicit update's spanwise saw-tooth mode has a gain of about `2 c / dr` (panel
//! width `dr`), stable while `1 - relax (1 + 2 c / dr) > -1`, which the default 8 trailers
//! (narrowest panel about 0.5 m, chord 0.53 m on the UH-60A) satisfy.
//!
//! # Inputs refused (exit 2)
//! `aero.tip_loss = true` (the wake models the tip vortex; a Prandtl factor would count the
//! loss twice), `wake.dpsi_deg` not a whole multiple of the rotor step, `wake.peters_he_blend >
//! 0` and `wake.initial = "prescribed"` (the blend and the prescribed start need the wake's own
//! rigid lifting line; the elastic rotor's loads ramp on from zero, so its wake starts
//! impulsively). ONERA dynamic stall (`aero.dynamic_stall`) is allowed: the sections run it with
//! the wake's inflow.
//!
//! Reference: Bhagwat & Leishman, JAHS 46(1) 2001 (the time-marching wake); Johnson,
//! *Rotorcraft Aeromechanics* (2013), ch. 8 (lifting line with a free wake on elastic blades).

use super::build::BladeHandles;
use crate::aero::blade::SectionOutput;
use crate::aero::wake::driven::BladeDrive;
use crate::aero::wake::{Evaluator, FreeWake, WakeError};
use crate::aero::AeroError;
use crate::compute::biot_savart::Points;
use crate::model::rotor::{Flight, RotorModel, WakeInitial};
use crate::structure::beam::LoadPoint;
use crate::structure::System;
use nalgebra::Vector3;

/// An aerodynamic station as the wake sees it.
#[derive(Debug, Clone, Copy)]
pub(super) struct StationRef {
    /// Index of the load point in the beam's order.
    pub point: usize,
    /// Undeformed r/R.
    pub r_over_r: f64,
    /// Chord (m).
    pub chord_m: f64,
}

/// The driven wake, its stations and the induced velocities held between wake steps.
#[derive(Clone)]
pub(super) struct WakeInflow {
    wake: FreeWake,
    /// Rotor steps per wake step.
    every: usize,
    /// Stations per blade.
    stations: Vec<Vec<StationRef>>,
    /// Held induced velocity per blade and station (m/s, frame H).
    held: Vec<Vec<Vector3<f64>>>,
    /// Node radii (m).
    node_r_m: Vec<f64>,
    /// Reference line to quarter chord at the nodes, along e_2: `(x_ref / c - 1/4) c` (m).
    qc_offset_m: Vec<f64>,
}

fn input(m: String) -> AeroError {
    AeroError::Input(m)
}

fn wake_err(e: WakeError) -> AeroError {
    match e {
        WakeError::Input(i) => AeroError::Input(i.0),
        o => AeroError::Numerical(format!("free-wake inflow of the elastic rotor: {o}")),
    }
}

/// Check the rotor file's options for the elastic rotor's free wake at rotor step `dpsi_deg`;
/// returns the rotor steps per wake step.
pub(super) fn steps_per_wake_step(m: &RotorModel, dpsi_deg: f64) -> Result<usize, AeroError> {
    if m.aero.tip_loss {
        return Err(input(
            "rotor model: aero.tip_loss = true is not available with aero.inflow = \"free-wake\" (the wake models the tip vortex; a Prandtl factor would count the loss twice); set it false".into(),
        ));
    }
    let w = &m.wake;
    let ratio = w.numerics.dpsi_deg / dpsi_deg;
    let k = ratio.round();
    if !(k >= 1.0 && (ratio - k).abs() < 1e-9) {
        return Err(input(format!(
            "rotor model: wake.dpsi_deg = {} must be a whole multiple (1, 2, ...) of the rotor's azimuth step {dpsi_deg} deg with aero.inflow = \"free-wake\" (the induced velocity is held between wake steps)",
            w.numerics.dpsi_deg
        )));
    }
    if w.physics.peters_he_blend != 0.0 {
        return Err(input(
            "rotor model: wake.peters_he_blend must be 0 for the elastic rotor's free wake (the blend acts on the rigid wake's own lifting line)".into(),
        ));
    }
    if w.numerics.initial != WakeInitial::Impulsive {
        return Err(input(
            "rotor model: wake.initial must be \"impulsive\" for the elastic rotor's free wake (its loads ramp on from zero)".into(),
        ));
    }
    Ok(k as usize)
}

/// Linear interpolation of `f` over the load points at arc length `s` (extrapolated beyond the
/// ends by the end intervals).
fn interp<T>(pts: &[LoadPoint], s: f64, f: impl Fn(&LoadPoint) -> T) -> T
where
    T: std::ops::Sub<Output = T> + std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T>,
{
    let n = pts.len();
    let i = pts[1..n - 1].partition_point(|p| p.s_m < s);
    let (a, b) = (&pts[i], &pts[i + 1]);
    let t = (s - a.s_m) / (b.s_m - a.s_m);
    f(a) + (f(b) - f(a)) * t
}

/// The lifting-line nodes at radii `node_r_m` with the quarter-chord offsets `qc_offset_m`
/// (module docs, step 1).
fn lifting_line(
    node_r_m: &[f64],
    qc_offset_m: &[f64],
    sys: &System,
    blades: &[BladeHandles],
) -> Vec<[f64; 3]> {
    let mut v = Vec::with_capacity(blades.len() * node_r_m.len());
    for b in blades {
        let pts = sys.beam(b.beam).load_points(&sys.nodes);
        for (&r, &d) in node_r_m.iter().zip(qc_offset_m) {
            let s = r - b.root_radius_m;
            let x = interp(&pts, s, |p| p.position_m);
            let e2 = interp(&pts, s, |p| p.frame.column(1).into_owned());
            let e2 = e2 / e2.norm();
            v.push((x + e2 * d).into());
        }
    }
    v
}

impl WakeInflow {
    /// The driven wake of `m` in the flight state `flight` on the rotor `sys` (its present
    /// configuration gives the start's lifting line), stepped every `every` rotor steps
    /// ([`steps_per_wake_step`]), with the aerodynamic stations of each blade.
    pub(super) fn new(
        m: &RotorModel,
        flight: &Flight,
        every: usize,
        sys: &System,
        blades: &[BladeHandles],
        stations: Vec<Vec<StationRef>>,
    ) -> Result<Self, AeroError> {
        let backend = crate::compute::Backend::from_env()?;
        let eval = Evaluator::for_options(&m.wake, backend);
        // The wake convects with the free stream of the flight state the rotor flies, not with
        // the rotor file's own `[flight]` (a trim or run takes its condition from elsewhere).
        let flown = RotorModel {
            flight: flight.clone(),
            ..m.clone()
        };
        let mut wake = FreeWake::new(&flown, &m.wake, eval).map_err(wake_err)?;
        let node_r_m: Vec<f64> = wake.span().node_r.iter().map(|r| r * m.radius_m).collect();
        let qc_offset_m: Vec<f64> = wake
            .span()
            .node_r
            .iter()
            .map(|&r| {
                let (c, _, xr, _) = m.section_at(r);
                (xr - 0.25) * c
            })
            .collect();
        let held = stations
            .iter()
            .map(|s| vec![Vector3::zeros(); s.len()])
            .collect();
        wake.start_driven(&lifting_line(&node_r_m, &qc_offset_m, sys, blades))
            .map_err(wake_err)?;
        Ok(Self {
            wake,
            every,
            stations,
            held,
            node_r_m,
            qc_offset_m,
        })
    }

    /// The lifting-line nodes of the deformed blades (module docs, step 1), index
    /// `b * trailers + m` (m, frame H).
    pub(super) fn lifting_line(&self, sys: &System, blades: &[BladeHandles]) -> Vec<[f64; 3]> {
        lifting_line(&self.node_r_m, &self.qc_offset_m, sys, blades)
    }

    /// The held induced velocity (m/s, frame H) at station `i` of blade `b`.
    pub(super) fn induced(&self, b: usize, i: usize) -> Vector3<f64> {
        self.held[b][i]
    }

    /// Area-weighted mean induced inflow ratio `-v_z / (Omega R)` over the stations.
    pub(super) fn mean_inflow(&self, tip_speed_m_s: f64) -> f64 {
        let (mut s, mut w) = (0.0, 0.0);
        for (st, h) in self.stations.iter().zip(&self.held) {
            for (x, v) in st.iter().zip(h) {
                s -= v.z / tip_speed_m_s * x.r_over_r;
                w += x.r_over_r;
            }
        }
        if w > 0.0 {
            s / w
        } else {
            0.0
        }
    }

    /// After rotor step number `step` (1-based count) has been accepted: on every `k`-th step,
    /// shed the sections' circulation (`section(b, i)`: the output of station `i` of blade `b`; scaled by the load
    /// factor `lf`), step the wake with the deformed blades' lifting line and refresh the held
    /// induced velocities at the stations (module docs, steps 1-4). `hub` gives the wake's
    /// thrust and torque.
    pub(super) fn after_step(
        &mut self,
        step: usize,
        sys: &System,
        blades: &[BladeHandles],
        section: impl Fn(usize, usize) -> SectionOutput,
        lf: f64,
        hub: [f64; 6],
    ) -> Result<(), AeroError> {
        if !step.is_multiple_of(self.every) {
            return Ok(());
        }
        let colloc = &self.wake.span().colloc_r;
        let mut gamma = Vec::with_capacity(blades.len() * colloc.len());
        for (b, st) in self.stations.iter().enumerate() {
            let g: Vec<(f64, f64)> = st
                .iter()
                .enumerate()
                .map(|(i, s)| {
                    let o = section(b, i);
                    let kj = 0.5 * o.flow.speed_m_s * s.chord_m * o.coeffs.cl * lf;
                    (s.r_over_r, kj)
                })
                .collect();
            gamma.extend(colloc.iter().map(|&r| crate::model::table_lerp(&g, r)));
        }
        let nodes = self.lifting_line(sys, blades);
        self.wake
            .step_driven(&BladeDrive {
                nodes: &nodes,
                gamma_m2_s: &gamma,
                thrust_n: hub[2],
                torque_nm: -hub[5],
            })
            .map_err(wake_err)?;
        let mut pts = Points::default();
        for (b, st) in blades.iter().zip(&self.stations) {
            let lp = sys.beam(b.beam).load_points(&sys.nodes);
            for s in st {
                pts.push(lp[s.point].position_m.into());
            }
        }
        let v = self.wake.induced_at(&pts).map_err(wake_err)?;
        let mut it = v.into_iter();
        for h in self.held.iter_mut() {
            for x in h.iter_mut() {
                let vi = it.next().unwrap_or_default();
                if !vi.iter().all(|c| c.is_finite()) {
                    return Err(AeroError::Numerical(format!(
                        "free-wake inflow of the elastic rotor: non-finite induced velocity at step {step}"
                    )));
                }
                *x = Vector3::from(vi);
            }
        }
        Ok(())
    }
}
