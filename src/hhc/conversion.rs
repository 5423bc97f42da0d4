//! Swashplate conversion (thesis sec. 3.1, eqs. 3.1-3.6, re-derived): the 6 HHC inputs
//! `u = [th_c_N, th_s_N, th_c_Np1, th_s_Np1, th_c_Nm1, th_s_Nm1]` (rad) <-> the N/rev cosine and
//! sine amplitudes of the three servo strokes `[F_c, F_s, L_c, L_s, A_c, A_s]` (m), and the
//! time-domain servo command generator.
//!
//! # Derivation
//! Blade `k` (1-based) sits at `psi_k = psi + 2 pi (k-1)/N` (docs/architecture.md). Eq. 3.3 of the
//! thesis is the rotating-frame pitch of every blade in its own azimuth: since
//! `N psi_k = N psi + 2 pi (k-1)`, `(N+1) psi_k = (N+1) psi + 2 pi (k-1)/N (mod 2 pi)` and
//! `(N-1) psi_k = (N-1) psi - 2 pi (k-1)/N (mod 2 pi)`,
//!
//! ```text
//! theta_k = thc_N cos N psi_k + ths_N sin N psi_k + thc_Np1 cos (N+1) psi_k
//!         + ths_Np1 sin (N+1) psi_k + thc_Nm1 cos (N-1) psi_k + ths_Nm1 sin (N-1) psi_k.
//! ```
//!
//! A swashplate sets `theta_k = theta0 + theta1c cos psi_k + theta1s sin psi_k` with fixed-frame
//! angles that vary at N/rev, `theta0 = A_c cos N psi + A_s sin N psi`,
//! `theta1c = C_c cos N psi + C_s sin N psi`, `theta1s = S_c cos N psi + S_s sin N psi`.
//! With `cos N psi = cos N psi_k` and the product formulas, the blade sees
//! `(C_c - S_s)/2` on `cos (N+1) psi_k`, `(C_s + S_c)/2` on `sin (N+1) psi_k`, `(C_c + S_s)/2` on
//! `cos (N-1) psi_k` and `(C_s - S_c)/2` on `sin (N-1) psi_k`, so (eq. 3.4, which the thesis
//! prints correctly):
//!
//! ```text
//! A_c = thc_N,              A_s = ths_N,
//! C_c = thc_Np1 + thc_Nm1,  C_s = ths_Np1 + ths_Nm1,
//! S_c = ths_Np1 - ths_Nm1,  S_s = thc_Nm1 - thc_Np1.
//! ```
//!
//! The servo strokes follow from the small-angle swashplate kinematics (eqs. 3.1-3.2)
//! `s = P [theta0, theta1c, theta1s]'` with
//!
//! ```text
//!     | K_cz   r cos phi   r sin phi |   (F)
//! P = | K_cz  -r sin phi   r cos phi |   (L)
//!     | K_cz  -r cos phi  -r sin phi |   (A)
//! ```
//!
//! applied harmonic by harmonic (the N/rev cosine amplitudes of the strokes come from the cosine
//! amplitudes of `theta0, theta1c, theta1s`, likewise the sines). The printed eqs. 3.5-3.6 of the
//! thesis mix these steps up; the matrix here is `S = (P kron I_2) M`, with `M` the 6x6 matrix of
//! eq. 3.4 above. `det P = 2 K_cz r^2` and `det M = 4`, so `S` is invertible whenever
//! `K_cz != 0` and `r != 0`.
//!
//! # Units
//! `K_cz` is taken in m/rad: it maps the collective pitch (rad) to the common stroke of the
//! three servos (m), the same unit as the cyclic columns `r cos phi` (swashplate radius in m per
//! rad of tilt). As in eq. 3.2 the swashplate tilt is identified with the cyclic blade pitch
//! (unit cyclic gearing); the rotor model supplies `K_cz`, `r` and `phi_pl` from its geometry.
//! The thesis quotes `K_cz = 1.13` and `phi_pl = 31.2 deg` without a unit for `K_cz`.

pub use crate::rotor::SwashplateKinematics;
use nalgebra::{DVector, Matrix6, Vector6};
use std::f64::consts::PI;

/// Errors of the conversion.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConversionError {
    /// A kinematic parameter is not finite or makes the conversion singular.
    #[error("swashplate kinematics: {field} = {value} must be finite and != 0 (the conversion is singular otherwise)")]
    Singular {
        /// Field name.
        field: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A bad argument of the command generator.
    #[error("servo command: {field} = {value} {limit}")]
    Command {
        /// Argument name.
        field: &'static str,
        /// Offending value.
        value: f64,
        /// The limit violated.
        limit: &'static str,
    },
}

/// Check that the conversion of `k` is defined and invertible: `K_cz` and `r` finite and
/// nonzero (`det P = 2 K_cz r^2`), `phi_pl` finite.
pub fn validate(k: &SwashplateKinematics) -> Result<(), ConversionError> {
    for (field, value) in [
        ("k_cz_m_per_rad", k.k_cz_m_per_rad),
        ("radius_m", k.radius_m),
        ("phi_pl_rad", k.phi_pl_rad),
    ] {
        let ok = value.is_finite() && (field == "phi_pl_rad" || value != 0.0);
        if !ok {
            return Err(ConversionError::Singular { field, value });
        }
    }
    Ok(())
}

/// Eq. 3.4: fixed-frame N/rev amplitudes `[A_c, A_s, C_c, C_s, S_c, S_s]` of
/// `theta0, theta1c, theta1s` (rad) from the HHC inputs `u` (rad, docs/architecture.md order).
pub fn fixed_frame_matrix() -> Matrix6<f64> {
    Matrix6::from_row_slice(&[
        1.0, 0.0, 0.0, 0.0, 0.0, 0.0, // A_c = thc_N
        0.0, 1.0, 0.0, 0.0, 0.0, 0.0, // A_s = ths_N
        0.0, 0.0, 1.0, 0.0, 1.0, 0.0, // C_c = thc_Np1 + thc_Nm1
        0.0, 0.0, 0.0, 1.0, 0.0, 1.0, // C_s = ths_Np1 + ths_Nm1
        0.0, 0.0, 0.0, 1.0, 0.0, -1.0, // S_c = ths_Np1 - ths_Nm1
        0.0, 0.0, -1.0, 0.0, 1.0, 0.0, // S_s = thc_Nm1 - thc_Np1
    ])
}

/// The HHC conversion: `s = S u`, servo-stroke harmonics `[F_c, F_s, L_c, L_s, A_c, A_s]` (m)
/// from the HHC inputs `u` (rad), and its inverse.
#[derive(Debug, Clone, PartialEq)]
pub struct HhcConversion {
    /// The kinematics it was built from.
    pub kinematics: SwashplateKinematics,
    /// `S` (m/rad), 6x6.
    pub to_servo: Matrix6<f64>,
    /// `S^-1` (rad/m), 6x6.
    pub to_hhc: Matrix6<f64>,
}

impl HhcConversion {
    /// Build `S = (P kron I_2) M` and its inverse.
    pub fn new(kinematics: SwashplateKinematics) -> Result<Self, ConversionError> {
        validate(&kinematics)?;
        let p = kinematics.matrix();
        let mut pk = Matrix6::zeros();
        for i in 0..3 {
            for j in 0..3 {
                pk[(2 * i, 2 * j)] = p[(i, j)];
                pk[(2 * i + 1, 2 * j + 1)] = p[(i, j)];
            }
        }
        let to_servo = pk * fixed_frame_matrix();
        let to_hhc = to_servo.try_inverse().ok_or(ConversionError::Singular {
            field: "k_cz_m_per_rad",
            value: kinematics.k_cz_m_per_rad,
        })?;
        Ok(Self {
            kinematics,
            to_servo,
            to_hhc,
        })
    }

    /// Servo-stroke harmonics (m) of the HHC inputs `u` (rad).
    pub fn servo_harmonics(&self, u: &[f64; 6]) -> [f64; 6] {
        (self.to_servo * Vector6::from_column_slice(u)).into()
    }

    /// HHC inputs (rad) of the servo-stroke harmonics `s` (m).
    pub fn hhc_inputs(&self, s: &[f64; 6]) -> [f64; 6] {
        (self.to_hhc * Vector6::from_column_slice(s)).into()
    }
}

/// Time-domain servo command: `s(t) = s_trim + ramp(t) (c cos N psi + s sin N psi)`,
/// `psi = Omega t + psi0`, per servo F, L, A.
///
/// The ramp is the smooth half-cosine `ramp = (1 - cos(pi t / t_ramp)) / 2` for
/// `0 <= t < t_ramp` and 1 after (0 before `t = 0`): the HHC amplitude grows without a jump in
/// stroke rate, then is held. `t_ramp = 0` gives a step.
#[derive(Debug, Clone, PartialEq)]
pub struct ServoCommand {
    /// Trim strokes `[F, L, A]` (m).
    pub trim_m: [f64; 3],
    /// N/rev harmonics `[F_c, F_s, L_c, L_s, A_c, A_s]` (m).
    pub harmonics_m: [f64; 6],
    /// Blade count N.
    pub blades: usize,
    /// Rotor speed Omega (rad/s).
    pub omega_rad_s: f64,
    /// Blade-1 azimuth at `t = 0` (rad).
    pub psi0_rad: f64,
    /// Ramp-on time (s), >= 0.
    pub ramp_s: f64,
}

impl ServoCommand {
    /// Command that applies the HHC inputs `u` (rad) through `conv` on top of the trim strokes.
    pub fn from_hhc(
        conv: &HhcConversion,
        u: &[f64; 6],
        trim_m: [f64; 3],
        blades: usize,
        omega_rad_s: f64,
        psi0_rad: f64,
        ramp_s: f64,
    ) -> Result<Self, ConversionError> {
        let cmd = Self {
            trim_m,
            harmonics_m: conv.servo_harmonics(u),
            blades,
            omega_rad_s,
            psi0_rad,
            ramp_s,
        };
        cmd.validate()?;
        Ok(cmd)
    }

    /// Check the arguments.
    pub fn validate(&self) -> Result<(), ConversionError> {
        let bad = |field, value, limit| {
            Err(ConversionError::Command {
                field,
                value,
                limit,
            })
        };
        if self.blades < 2 {
            return bad("blades", self.blades as f64, "must be >= 2");
        }
        if !(self.omega_rad_s.is_finite() && self.omega_rad_s > 0.0) {
            return bad("omega_rad_s", self.omega_rad_s, "must be finite and > 0");
        }
        if !(self.ramp_s.is_finite() && self.ramp_s >= 0.0) {
            return bad("ramp_s", self.ramp_s, "must be finite and >= 0");
        }
        if !self.psi0_rad.is_finite() {
            return bad("psi0_rad", self.psi0_rad, "must be finite");
        }
        for v in self.trim_m.iter().chain(&self.harmonics_m) {
            if !v.is_finite() {
                return bad("trim_m/harmonics_m", *v, "must be finite");
            }
        }
        Ok(())
    }

    /// Ramp factor in [0, 1] at time `t_s` (s).
    pub fn ramp(&self, t_s: f64) -> f64 {
        if t_s < 0.0 {
            0.0
        } else if t_s >= self.ramp_s {
            1.0
        } else {
            0.5 * (1.0 - (PI * t_s / self.ramp_s).cos())
        }
    }

    /// Servo strokes `[F, L, A]` (m) at time `t_s` (s).
    pub fn strokes(&self, t_s: f64) -> [f64; 3] {
        let psi = self.omega_rad_s * t_s + self.psi0_rad;
        let (sn, cn) = (self.blades as f64 * psi).sin_cos();
        let g = self.ramp(t_s);
        let h = &self.harmonics_m;
        std::array::from_fn(|i| self.trim_m[i] + g * (h[2 * i] * cn + h[2 * i + 1] * sn))
    }
}

/// Blade pitch (rad) of each of the `blades` blades for the fixed-frame swashplate angles
/// `[theta0, theta1c, theta1s]` (rad) at blade-1 azimuth `psi_rad`: `theta_k = theta0 +
/// theta1c cos psi_k + theta1s sin psi_k`, `psi_k = psi + 2 pi (k-1)/N`.
pub fn blade_pitch(fixed: &[f64; 3], psi_rad: f64, blades: usize) -> DVector<f64> {
    DVector::from_fn(blades, |k, _| {
        let pk = psi_rad + 2.0 * PI * k as f64 / blades as f64;
        fixed[0] + fixed[1] * pk.cos() + fixed[2] * pk.sin()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The thesis's UH-60A values (`K_cz = 1.13` read as m/rad, `phi_pl = 31.2 deg`) with a
    /// servo radius of 0.35 m.
    fn thesis() -> SwashplateKinematics {
        SwashplateKinematics {
            k_cz_m_per_rad: 1.13,
            radius_m: 0.35,
            phi_pl_rad: 31.2_f64.to_radians(),
        }
    }

    fn conv() -> HhcConversion {
        HhcConversion::new(thesis()).unwrap()
    }

    /// `S S^-1 = I` and `u -> s -> u` to rounding; `det P = 2 K_cz r^2` (derivation above).
    #[test]
    fn round_trip_and_determinant() {
        let c = conv();
        let k = c.kinematics;
        let det = k.matrix().determinant();
        let want = 2.0 * k.k_cz_m_per_rad * k.radius_m.powi(2);
        assert!((det - want).abs() < 1e-14 * want, "{det} vs {want}");
        let u = [0.01, -0.02, 0.005, 0.015, -0.007, 0.003];
        let back = c.hhc_inputs(&c.servo_harmonics(&u));
        for i in 0..6 {
            assert!(
                (back[i] - u[i]).abs() < 1e-15,
                "{i}: {} vs {}",
                back[i],
                u[i]
            );
        }
        let e = (c.to_servo * c.to_hhc - Matrix6::identity()).norm();
        assert!(e < 1e-13, "{e}");
    }

    #[test]
    fn zero_radius_is_a_typed_error() {
        let mut k = thesis();
        k.radius_m = 0.0;
        let e = HhcConversion::new(k).unwrap_err().to_string();
        assert!(e.contains("radius_m") && e.contains('0'), "{e}");
    }

    /// The strokes of the generated command, turned back into blade pitch through the
    /// swashplate kinematics (`P^-1`, then `theta_k = theta0 + theta1c cos psi_k + theta1s sin
    /// psi_k`), carry on every blade exactly the rotating-frame harmonics of eq. 3.3 in that
    /// blade's own azimuth: a discrete Fourier transform over one revolution of each blade's
    /// pitch recovers each of the six amplitudes, one input at a time and all at once, and
    /// nothing at other harmonics. For N = 4 and N = 5.
    #[test]
    fn blade_pitch_carries_eq_3_3_on_every_blade() {
        for blades in [4usize, 5] {
            let c = conv();
            let pinv = c.kinematics.matrix().try_inverse().unwrap();
            let mut cases: Vec<[f64; 6]> = (0..6)
                .map(|j| std::array::from_fn(|i| if i == j { 0.01 } else { 0.0 }))
                .collect();
            cases.push([0.01, -0.02, 0.005, 0.015, -0.007, 0.003]);
            for u in cases {
                let omega = 27.0;
                let cmd =
                    ServoCommand::from_hhc(&c, &u, [0.1, 0.11, 0.12], blades, omega, 0.3, 0.0)
                        .unwrap();
                let nsamp = 720;
                let nb = blades as f64;
                // Fourier sums over one revolution of each blade's own azimuth psi_k.
                let mut four = vec![[0.0f64; 2 * 8]; blades];
                for q in 0..nsamp {
                    let psi = 2.0 * PI * q as f64 / nsamp as f64;
                    // Ten revolutions after t = 0, so the ramp is long done.
                    let t = (psi + 20.0 * PI - cmd.psi0_rad) / omega;
                    let st = cmd.strokes(t);
                    let d = nalgebra::Vector3::new(
                        st[0] - cmd.trim_m[0],
                        st[1] - cmd.trim_m[1],
                        st[2] - cmd.trim_m[2],
                    );
                    let f = pinv * d;
                    let th = blade_pitch(&[f[0], f[1], f[2]], psi, blades);
                    for k in 0..blades {
                        let pk = psi + 2.0 * PI * k as f64 / nb;
                        for h in 0..8 {
                            let (s, co) = (h as f64 * pk).sin_cos();
                            four[k][2 * h] += th[k] * co * 2.0 / nsamp as f64;
                            four[k][2 * h + 1] += th[k] * s * 2.0 / nsamp as f64;
                        }
                    }
                }
                for (k, fk) in four.iter().enumerate() {
                    for h in 0..8 {
                        let want = if h == blades {
                            [u[0], u[1]]
                        } else if h == blades + 1 {
                            [u[2], u[3]]
                        } else if h == blades - 1 {
                            [u[4], u[5]]
                        } else {
                            [0.0, 0.0]
                        };
                        for (ci, w) in want.iter().enumerate() {
                            let got = fk[2 * h + ci];
                            assert!(
                                (got - w).abs() < 1e-14,
                                "N={blades} blade {} harmonic {h} {}: {got} vs {w}",
                                k + 1,
                                ["cos", "sin"][ci]
                            );
                        }
                    }
                }
            }
        }
    }

    /// The ramp rises smoothly from 0 to 1 over `ramp_s` and holds; before it the strokes are
    /// the trim.
    #[test]
    fn ramp_is_held_after_ramp_time() {
        let c = conv();
        let cmd =
            ServoCommand::from_hhc(&c, &[0.01; 6], [0.1, 0.2, 0.3], 4, 27.0, 0.0, 0.5).unwrap();
        assert_eq!(cmd.ramp(-1.0), 0.0);
        assert!((cmd.ramp(0.25) - 0.5).abs() < 1e-15);
        assert_eq!(cmd.ramp(0.5), 1.0);
        assert_eq!(cmd.ramp(3.0), 1.0);
        assert_eq!(cmd.strokes(0.0), [0.1, 0.2, 0.3]);
        let bad = ServoCommand::from_hhc(&c, &[0.0; 6], [0.0; 3], 4, 27.0, 0.0, -1.0);
        assert!(bad.unwrap_err().to_string().contains("ramp_s"));
    }
}
