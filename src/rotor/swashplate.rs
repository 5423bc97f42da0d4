//! Servo strokes <-> blade pitch controls: the small-angle swashplate kinematics of the thesis's
//! eqs. 3.1-3.2, with the constants derived from the rotor geometry.
//!
//! # Relation
//! With the non-rotating plate's height `dz` and tilts, the three servos (F, L, A at azimuths
//! `psi_F`, `psi_F + 90 deg`, `psi_F + 180 deg`, radius `r_s`) and the pitch links (on the rotating
//! plate at radius `r_pl`, leading their blade by the angle `delta`, horn arm `a`), the blade at
//! azimuth psi has, to first order in the angles, the pitch
//! `theta(psi) = theta_0 + theta_1c cos psi + theta_1s sin psi` (docs/architecture.md) with
//!
//! ```text
//! u_F = K_cz theta_0 + r ( theta_1c cos(phi_pl)          + theta_1s sin(phi_pl)          )
//! u_L = K_cz theta_0 + r ( theta_1c cos(phi_pl + 90 deg) + theta_1s sin(phi_pl + 90 deg) )
//! u_A = K_cz theta_0 + r ( theta_1c cos(phi_pl + 180 deg)+ theta_1s sin(phi_pl + 180 deg))
//! ```
//!
//! which is the thesis's eq. 3.2 form, where `K_cz = a` (m/rad: a plate rise `dz` turns the horn by
//! `dz / a`), `r = r_s a / r_pl` (m/rad) and `phi_pl = psi_F - delta`. Derivation: the plate
//! height under the pitch link of the blade at psi is `dz + r_pl (t_c cos(psi + delta) + t_s
//! sin(psi + delta))` for plate slopes `t_c, t_s`, and the servo tops sit on the same plane at
//! radius `r_s`; eliminating the slopes gives the relation above. The model places the servos at
//! `psi_F = phi_pl + delta` so that `phi_pl` is the input phase. Second-order terms (angles
//! squared, the link's compliance under load) are left out; the test on the multibody model
//! measures them.

use super::error::RotorError;
use crate::error::InputError;
use crate::model::rotor::RotorModel;
use nalgebra::{Matrix3, Vector3};

/// The servo -> pitch constants of a rotor geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwashplateKinematics {
    /// Collective gain K_cz: servo stroke per radian of collective (m/rad).
    pub k_cz_m_per_rad: f64,
    /// Cyclic gain r: servo stroke per radian of cyclic (m/rad).
    pub radius_m: f64,
    /// Phase phi_pl (rad).
    pub phi_pl_rad: f64,
}

impl SwashplateKinematics {
    /// The constants of `m`'s geometry (its `[pitch_link]`, `[servos]` and hinge tables).
    pub fn from_model(m: &RotorModel) -> Result<Self, RotorError> {
        let p = m.parts().ok_or_else(|| {
            RotorError::Input(InputError(
                "rotor model: blade_structure: missing (no swashplate geometry)".into(),
            ))
        })?;
        let a = p.pitch_link.horn_m;
        let rh = p.horn_radius(m.hinge_offset_m);
        let r_pl = rh.hypot(a);
        Ok(Self {
            k_cz_m_per_rad: a,
            radius_m: p.servos.radius_m * a / r_pl,
            phi_pl_rad: p.servos.phi_pl_deg.to_radians(),
        })
    }

    /// The matrix of eq. 3.2: `u = T [theta_0, theta_1c, theta_1s]` (m per rad).
    pub fn matrix(&self) -> Matrix3<f64> {
        let mut t = Matrix3::zeros();
        for k in 0..3 {
            let a = self.phi_pl_rad + k as f64 * std::f64::consts::FRAC_PI_2;
            t[(k, 0)] = self.k_cz_m_per_rad;
            t[(k, 1)] = self.radius_m * a.cos();
            t[(k, 2)] = self.radius_m * a.sin();
        }
        t
    }

    /// Servo strokes (m, F, L, A) for the controls `[theta_0, theta_1c, theta_1s]` (rad).
    pub fn servo_strokes(&self, controls_rad: [f64; 3]) -> [f64; 3] {
        (self.matrix() * Vector3::from(controls_rad)).into()
    }

    /// Controls `[theta_0, theta_1c, theta_1s]` (rad) of the servo strokes (m, F, L, A): the
    /// inverse of [`Self::servo_strokes`] in closed form.
    pub fn controls(&self, strokes_m: [f64; 3]) -> [f64; 3] {
        let [uf, ul, ua] = strokes_m;
        let th0 = 0.5 * (uf + ua) / self.k_cz_m_per_rad;
        let (s, c) = self.phi_pl_rad.sin_cos();
        let d = 0.5 * (uf - ua);
        let e = ul - self.k_cz_m_per_rad * th0;
        [
            th0,
            (c * d - s * e) / self.radius_m,
            (s * d + c * e) / self.radius_m,
        ]
    }

    /// Azimuth of servo `k` (0 = F, 1 = L, 2 = A) in frame H (rad): `phi_pl + delta + k 90 deg`,
    /// delta the pitch link's lead over its blade.
    pub fn servo_azimuth_rad(&self, k: usize, m: &RotorModel) -> f64 {
        let delta = m
            .parts()
            .map(|p| p.pitch_link.horn_m.atan2(p.horn_radius(m.hinge_offset_m)))
            .unwrap_or(0.0);
        self.phi_pl_rad + delta + k as f64 * std::f64::consts::FRAC_PI_2
    }

    /// Blade pitch (rad) the relation predicts at blade azimuth `psi_rad` for the strokes.
    pub fn pitch_at(&self, strokes_m: [f64; 3], psi_rad: f64) -> f64 {
        let [t0, tc, ts] = self.controls(strokes_m);
        t0 + tc * psi_rad.cos() + ts * psi_rad.sin()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uh60a_constants_and_inverse() {
        let m = RotorModel::load("uh60a").unwrap();
        let k = SwashplateKinematics::from_model(&m).unwrap();
        // K_cz = 1.13 ft/rad (thesis value read in ft/rad) = 0.3444 m/rad
        assert!((k.k_cz_m_per_rad / 0.3048 - 1.13).abs() < 1e-3, "{k:?}");
        assert!((k.phi_pl_rad.to_degrees() - 31.2).abs() < 1e-12);
        let c = [0.1, -0.03, 0.05];
        let u = k.servo_strokes(c);
        let back = k.controls(u);
        for i in 0..3 {
            assert!((back[i] - c[i]).abs() < 1e-14, "{back:?}");
        }
        // the closed-form inverse is the matrix inverse
        let inv = k.matrix().try_inverse().unwrap();
        let v: Vector3<f64> = inv * Vector3::from(u);
        assert!((v - Vector3::from(c)).norm() < 1e-14);
    }
}
