//! The start of a march: the rotor structure in steady rotation at its servo strokes.
//!
//! # Method
//! Steady-spin statics ([`crate::structure::statics`], spin Omega about the shaft) at the current
//! time and strokes gives the quasi-static configuration (dampers out: their rate vanishes in a
//! steady spin; a fuselage held at its reference, [`super::fuselage`]). The velocities of that
//! quasi-static path are the exact rigid spin plus a central difference of the motion relative to
//! the turning hub ([`RotorStructure::initialize`]), and the integrator's consistent start gives
//! the accelerations.

use super::build::RotorStructure;
use super::error::RotorError;
use crate::structure::integrator::Integrator;
use crate::structure::statics::{solve_static, StaticOptions};
use crate::structure::{DamperLaw, Force, JointKind, NodeId, System};
use nalgebra::{Rotation3, UnitQuaternion, Vector3};

/// Half-width of the central difference of the start's quasi-static relative motion, as a rotor
/// azimuth (rad): [`RotorStructure::initialize`].
pub const START_DIFFERENCE_RAD: f64 = 1e-3;

impl RotorStructure {
    /// Put the structure in steady rotation at Omega about the shaft at the current time with the
    /// current servo strokes (steady-spin statics, `structure::statics`), with the velocities of
    /// that quasi-static path, then the consistent initial accelerations for `integ`, ready for
    /// [`Integrator::step`]. Returns the Newton iterations of the static solves.
    ///
    /// The velocities are the exact rigid spin plus the motion relative to the turning hub: with
    /// `x(t) = R(Omega t) x_r(t)`, `v = Omega e_z x x + R(Omega t) x_r'(t)`, and `x_r'` from a
    /// central difference of the steady solutions at `t -+ eps` turned back by `-+Omega eps`
    /// (`eps = `[`START_DIFFERENCE_RAD`]` / Omega`; orientations alike through the rotation
    /// vector of `q_r(t + eps) q_r(t - eps)^-1`). The relative motion is slow (the blades
    /// feathering with the cyclic, the swashplate parts at rest) and zero with collective
    /// strokes, so a wide step can be taken: the rounding of the ~10 m coordinates divided by a
    /// small time step (a forward difference of the whole motion at 1e-5 rad) put about 1e-8 m/s
    /// of blade-to-blade noise in the start, which the stiffness-proportional and hinge damping
    /// turned into hub in-plane loads of 1e-5 of the thrust (`tests/rotor_structure.rs`).
    /// Non-rotating nodes take the plain central difference.
    pub fn initialize(&mut self, integ: &Integrator) -> Result<usize, RotorError> {
        let mut it = self.solve_steady()?;
        if self.omega_rad_s > 0.0 {
            let eps = START_DIFFERENCE_RAD / self.omega_rad_s;
            let here = self.system.clone();
            let mut at = |me: &mut Self, dt: f64| -> Result<System, RotorError> {
                me.system = here.clone();
                me.system.state.t += dt;
                it += me.solve_steady()?;
                Ok(std::mem::replace(&mut me.system, here.clone()))
            };
            let ahead = at(self, eps)?;
            let behind = at(self, -eps)?;
            let turn = |a: f64| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a);
            let (back, fwd) = (turn(-START_DIFFERENCE_RAD), turn(START_DIFFERENCE_RAD));
            let spin = Vector3::z() * self.omega_rad_s;
            for (i, (n, (a, b))) in self
                .system
                .nodes
                .iter_mut()
                .zip(ahead.nodes.iter().zip(&behind.nodes))
                .enumerate()
            {
                let (v, w) = if self.nonrotating_nodes.contains(&NodeId::from_index(i)) {
                    let w = crate::structure::rotation::log_quat(&(a.q * b.q.inverse()));
                    ((a.x - b.x) / (2.0 * eps), w / (2.0 * eps))
                } else {
                    let (xa, xb) = (back * a.x, fwd * b.x);
                    let w_rel = crate::structure::rotation::log_quat(
                        &((back * a.q) * (fwd * b.q).inverse()),
                    );
                    (
                        spin.cross(&n.x) + (xa - xb) / (2.0 * eps),
                        spin + w_rel / (2.0 * eps),
                    )
                };
                n.v.fixed_rows_mut::<3>(0).copy_from(&v);
                n.v.fixed_rows_mut::<3>(3).copy_from(&w);
            }
        }
        integ.initialize(&mut self.system)?;
        Ok(it)
    }

    /// Steady-spin statics only (no integrator): the quasi-static configuration at the current
    /// time and strokes. The rotating parts are first turned rigidly to the drive angle at the
    /// current time (Newton's starting point), and the dampers, whose rate is zero in a steady
    /// spin, are left out of the solve. A fuselage is held at its reference meanwhile
    /// ([`super::fuselage`]: the held base is unloaded in vacuo). Returns the Newton iterations.
    pub fn solve_steady(&mut self) -> Result<usize, RotorError> {
        self.turn_to_drive_angle();
        let spin = Vector3::z() * self.omega_rad_s;
        let laws: Vec<(usize, DamperLaw)> = self
            .system
            .forces
            .iter_mut()
            .enumerate()
            .filter_map(|(i, f)| match f {
                Force::SpringDamper { damper, .. } => {
                    Some((i, std::mem::replace(damper, DamperLaw::None)))
                }
                _ => None,
            })
            .collect();
        let opts = StaticOptions {
            spin: (self.omega_rad_s > 0.0).then_some(spin),
            ..Default::default()
        };
        let solve = |sys: &mut System| solve_static(sys, &opts).map_err(RotorError::from);
        let res = match &mut self.fuselage {
            Some(f) => f.held(&mut self.system, solve),
            None => solve(&mut self.system),
        };
        for (i, law) in laws {
            if let Force::SpringDamper { damper, .. } = &mut self.system.forces[i] {
                *damper = law;
            }
        }
        res
    }

    /// Turn every rotating node rigidly about the shaft so that the hub sits at the drive angle
    /// of the current time.
    fn turn_to_drive_angle(&mut self) {
        let sys = &self.system;
        let target = match &sys.joint(self.drive_joint).kind {
            JointKind::Revolute { angle: Some(f), .. } => f.value(sys.state.t),
            _ => return,
        };
        let now = sys.joint(self.drive_joint).revolute_angle(sys).0;
        let d = (target - now + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
            - std::f64::consts::PI;
        if d.abs() < 1e-12 {
            return;
        }
        let rz = *Rotation3::from_axis_angle(&Vector3::z_axis(), d).matrix();
        let mut dq = vec![0.0; 6 * sys.nodes.len()];
        for (i, n) in sys.nodes.iter().enumerate() {
            if self.nonrotating_nodes.contains(&NodeId::from_index(i)) {
                continue;
            }
            let dx = rz * n.x - n.x;
            dq[6 * i..6 * i + 3].copy_from_slice(dx.as_slice());
            dq[6 * i + 5] = d;
        }
        self.system.apply_increment(&dq);
    }
}
