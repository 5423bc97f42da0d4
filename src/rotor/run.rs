//! Marching the coupled rotor revolution by revolution: per-step records (hub loads, servo
//! strokes, blade motion and loads, powers), revolution means and harmonics, and the
//! [`super::trim::TrimPlant`] the autopilot drives.
//!
//! Blade outputs follow the UH-60A Airloads Program conventions (thesis Figs. 2.7-2.8): the
//! section normal force as `M^2 c_n` at r/R = 0.675, 0.865, 0.965 (linear between the nearest
//! aerodynamic stations) and the flap, lag and torsion moments at 0.3 R and 0.5 R (the beam's
//! stress resultants at the nearest stiffness point), all of blade 1.
//!
//! Powers (W), for the energy balance of a periodic revolution: the shaft power
//! `P_shaft = Q Omega` with `Q = -m_z` the drive torque; the aerodynamic power absorbed from the
//! blades `-sum w (f.v + m.omega)` over the load points; the damper dissipation
//! `sum F_d dl/dt` over the lag dampers (tension positive, a pure damper dissipates). Over a
//! periodic revolution with constant strokes the kinetic and strain energies return to their
//! start, so `P_shaft = P_aero + P_damper` (structural damping is zero by default).

use super::aeroelastic::{AeroelasticError, AeroelasticRotor};
use super::harmonics::revolution_harmonics;
use super::trim::TrimPlant;

/// r/R of the normal-force outputs.
pub const CN_STATIONS: [f64; 3] = [0.675, 0.865, 0.965];
/// r/R of the blade-moment outputs.
pub const MOMENT_STATIONS: [f64; 2] = [0.3, 0.5];

/// One step's record.
#[derive(Debug, Clone, PartialEq)]
pub struct StepRecord {
    /// Time at the end of the step (s).
    pub t_s: f64,
    /// Blade-1 azimuth at the end of the step (deg, 0..360).
    pub psi_deg: f64,
    /// Hub loads `[fx, fy, fz (N), mx, my, mz (N m)]`, frame H.
    pub hub: [f64; 6],
    /// Servo strokes (m), F/L/A.
    pub servo_m: [f64; 3],
    /// Blade-1 pitch, flap and lag angles (rad).
    pub blade1_pitch_flap_lag_rad: [f64; 3],
    /// Pitch-link forces (N, tension positive), per blade.
    pub pitch_link_n: Vec<f64>,
    /// Blade-1 damper force (N) and stroke (m) (zeros without damper).
    pub damper1: [f64; 2],
    /// Blade-1 `M^2 c_n` at [`CN_STATIONS`].
    pub m2cn: [f64; 3],
    /// Blade-1 `(r/R, M^2 c_n)` at every aerodynamic station, root to tip (the airloads disk).
    pub m2cn_span: Vec<[f64; 2]>,
    /// Per blade on the free wake: the tip-vortex miss distance `[distance / tip chord, r/R,
    /// wake age (deg), vortex's blade (0-based)]` ([`AeroelasticRotor::tip_vortex_miss`]);
    /// empty with a finite-state inflow.
    pub tip_vortex_miss: Vec<[f64; 4]>,
    /// Blade-1 flap, lag and torsion moments (N m) at [`MOMENT_STATIONS`]:
    /// `[flap_0.3, lag_0.3, torsion_0.3, flap_0.5, lag_0.5, torsion_0.5]`.
    pub moments_nm: [f64; 6],
    /// Shaft, aerodynamic and damper (lag dampers and hinge damping) powers (W).
    pub power_w: [f64; 3],
}

/// Revolution means and harmonics.
#[derive(Debug, Clone, PartialEq)]
pub struct Revolution {
    /// The steps of the revolution.
    pub steps: Vec<StepRecord>,
}

impl Revolution {
    /// Mean hub loads over the revolution.
    pub fn mean_hub(&self) -> [f64; 6] {
        let n = self.steps.len().max(1) as f64;
        let mut m = [0.0; 6];
        for s in &self.steps {
            for (a, b) in m.iter_mut().zip(&s.hub) {
                *a += b / n;
            }
        }
        m
    }

    /// Mean powers `[shaft, aero, damper]` (W).
    pub fn mean_power(&self) -> [f64; 3] {
        let n = self.steps.len().max(1) as f64;
        let mut m = [0.0; 3];
        for s in &self.steps {
            for (a, b) in m.iter_mut().zip(&s.power_w) {
                *a += b / n;
            }
        }
        m
    }

    /// Harmonics `(n, cos, sin)` for n = 0..=n_max of hub component `c` (0..6), with the
    /// revolution's first azimuth as the phase origin of the samples.
    pub fn hub_harmonics(&self, c: usize, n_max: usize) -> Vec<(usize, f64, f64)> {
        let f: Vec<f64> = self.steps.iter().map(|s| s.hub[c]).collect();
        let psi0 = self.steps.first().map_or(0.0, |s| s.psi_deg.to_radians());
        revolution_harmonics(&f, psi0, n_max)
    }

    /// Blade 1's airloads over the revolution: the stations' r/R and, per step, `M^2 c_n` at
    /// each and its part above the `n_low`/rev harmonic (the signal less its harmonics 0..=n_low
    /// over the revolution: the blade-vortex interaction's impulsive part). Empty without
    /// aerodynamic stations.
    pub fn airloads(&self, n_low: usize) -> (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let r: Vec<f64> = self
            .steps
            .first()
            .map(|s| s.m2cn_span.iter().map(|p| p[0]).collect())
            .unwrap_or_default();
        let v: Vec<Vec<f64>> = self
            .steps
            .iter()
            .map(|s| s.m2cn_span.iter().map(|p| p[1]).collect())
            .collect();
        let m = v.len();
        let mut hp = v.clone();
        if m >= 2 * n_low + 3 {
            let psi0 = self.steps[0].psi_deg.to_radians();
            for j in 0..r.len() {
                let f: Vec<f64> = v.iter().map(|row| row[j]).collect();
                for (n, a, b) in revolution_harmonics(&f, psi0, n_low) {
                    for (k, row) in hp.iter_mut().enumerate() {
                        let p =
                            n as f64 * (psi0 + 2.0 * std::f64::consts::PI * k as f64 / m as f64);
                        row[j] -= a * p.cos() + b * p.sin();
                    }
                }
            }
        }
        (r, v, hp)
    }
}

impl AeroelasticRotor {
    /// The record of the current state (after a step).
    pub fn record(&self) -> StepRecord {
        let r = &self.rotor;
        let omega = self.omega_rad_s();
        let hub = r.hub_loads();
        let blades = r.blades.len();
        let mut damper_power = 0.0;
        for k in 0..blades {
            if let Some(fi) = r.blades[k].damper_force {
                let f = r.system.force(fi);
                if let (Some(force), Some((_, rate))) =
                    (f.spring_force(&r.system), f.spring_state(&r.system))
                {
                    damper_power += force * rate;
                }
            }
            // viscous hinge damping c (d angle / dt)^2 at the flap and lag hinges
            for j in [r.blades[k].flap_joint, r.blades[k].lag_joint] {
                let joint = r.system.joint(j);
                if let crate::structure::JointKind::Revolute { damping, .. } = joint.kind {
                    let (_, rate) = joint.revolute_angle(&r.system);
                    damper_power += damping * rate * rate;
                }
            }
        }
        let cn: Vec<(f64, f64)> = self
            .records
            .first()
            .map(|rec| {
                rec.iter()
                    .map(|s| (s.r_over_r, s.out.flow.mach.powi(2) * s.out.cn))
                    .collect()
            })
            .unwrap_or_default();
        let mut moments = [0.0; 6];
        for (i, x) in MOMENT_STATIONS.iter().enumerate() {
            let (_, m) = r.blade_section_loads(0, x * self.radius_m());
            // blade frame [radial, chordwise, up]: torsion about radial, flap bending about
            // the chordwise axis, lag bending about the normal
            moments[3 * i] = m[1];
            moments[3 * i + 1] = m[2];
            moments[3 * i + 2] = m[0];
        }
        let (df, ds) = r.damper_force_and_stroke(0).unwrap_or((0.0, 0.0));
        StepRecord {
            t_s: self.t_s(),
            psi_deg: self.psi_rad().to_degrees().rem_euclid(360.0),
            hub,
            servo_m: self.servo_m(),
            blade1_pitch_flap_lag_rad: [
                r.blade_pitch_rad(0),
                r.blade_flap_rad(0),
                r.blade_lag_rad(0),
            ],
            pitch_link_n: (0..blades).map(|k| r.pitch_link_force_n(k)).collect(),
            damper1: [df, ds],
            m2cn: CN_STATIONS.map(|x| crate::model::table_lerp(&cn, x)),
            m2cn_span: cn.iter().map(|&(r, v)| [r, v]).collect(),
            tip_vortex_miss: self.tip_vortex_miss(),
            moments_nm: moments,
            power_w: [-hub[5] * omega, self.aero_power_w, damper_power],
        }
    }

    /// March one revolution; `servo(step_in_rev)` gives the strokes (m) at the end of each step.
    pub fn revolution(
        &mut self,
        servo: &mut dyn FnMut(usize) -> [f64; 3],
    ) -> Result<Revolution, AeroelasticError> {
        let n = self.steps_per_rev();
        let mut steps = Vec::with_capacity(n);
        for i in 0..n {
            self.command_servos(servo(i));
            self.step()?;
            steps.push(self.record());
        }
        Ok(Revolution { steps })
    }
}

/// Steps over which a change of the held strokes is ramped in [`TrimPlant::advance`]: an eighth
/// of a revolution (a step change would jerk the pitch links).
fn ramp_steps(steps_per_rev: usize) -> usize {
    (steps_per_rev / 8).max(1)
}

impl TrimPlant for AeroelasticRotor {
    type Error = AeroelasticError;

    fn advance(&mut self, u_m: &[f64; 3], revs: usize) -> Result<[f64; 3], AeroelasticError> {
        let from = self.servo_m();
        let nr = ramp_steps(self.steps_per_rev());
        let mut last = None;
        for r in 0..revs.max(1) {
            let mut cmd = |i: usize| {
                if r > 0 || i + 1 >= nr {
                    *u_m
                } else {
                    let f = (i + 1) as f64 / nr as f64;
                    [0, 1, 2].map(|j| from[j] + f * (u_m[j] - from[j]))
                }
            };
            last = Some(self.revolution(&mut cmd)?);
        }
        let m = last.map(|r| r.mean_hub()).unwrap_or([0.0; 6]);
        Ok([m[2], m[3], m[4]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The airloads' high-pass part is the signal less its harmonics 0..=n_low: a mean, a 4/rev
    /// and a 20/rev component at two stations give back the 20/rev alone.
    #[test]
    fn airloads_high_pass_keeps_only_the_high_harmonics() {
        let m = 180;
        let steps: Vec<StepRecord> = (0..m)
            .map(|k| {
                let psi = 2.0 * std::f64::consts::PI * (k + 1) as f64 / m as f64;
                let f = |r: f64| r * (0.1 + 0.05 * (4.0 * psi).cos()) + 0.01 * (20.0 * psi).sin();
                StepRecord {
                    t_s: 0.0,
                    psi_deg: psi.to_degrees().rem_euclid(360.0),
                    hub: [0.0; 6],
                    servo_m: [0.0; 3],
                    blade1_pitch_flap_lag_rad: [0.0; 3],
                    pitch_link_n: Vec::new(),
                    damper1: [0.0; 2],
                    m2cn: [0.0; 3],
                    m2cn_span: vec![[0.5, f(0.5)], [0.9, f(0.9)]],
                    tip_vortex_miss: Vec::new(),
                    moments_nm: [0.0; 6],
                    power_w: [0.0; 3],
                }
            })
            .collect();
        let rev = Revolution { steps };
        let (r, v, hp) = rev.airloads(10);
        assert_eq!(r, vec![0.5, 0.9]);
        assert_eq!(v.len(), m);
        for (k, row) in hp.iter().enumerate() {
            let psi = 2.0 * std::f64::consts::PI * (k + 1) as f64 / m as f64;
            for x in row {
                assert!((x - 0.01 * (20.0 * psi).sin()).abs() < 1e-12, "{x}");
            }
        }
    }
}
