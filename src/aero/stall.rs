//! ONERA-EDLIN dynamic stall (Petot 1989, "Differential equation modeling of dynamic stall",
//! La Recherche Aérospatiale 1989-5; state-space form after Peters, "Toward a unified lift model
//! for use in rotor blade stability analyses", JAHS 30(3), 1985, and the EDLIN formulation of
//! Peters & co-workers), with the static table as input and 8 states per section.
//!
//! Nondimensional time tau = V t / b (b = c/2), ( )' = d/dtau. For each coefficient C:
//! ```text
//! lift:    C_l = s a' + k_v th'' + G1 + G2
//!          L_e = a_l (alpha - alpha_0) + sig th'        (quasi-steady circulatory lift)
//!          x_i' = b_i (L_e - x_i),  i = 1, 2
//!          G1 = (1 - A_1 - A_2) L_e + A_1 x_1 + A_2 x_2
//! all C:   G2'' + a G2' + r G2 = -(r dC + e dC')          (dC = attached - static)
//! drag:    C_d = C_d,att(alpha) + G2d
//! moment:  C_m = C_m,att(alpha) + s_m alpha' + sig_m th' + k_vm th'' + G2m   (quarter chord)
//! ```
//! with a_l the table's lift slope and alpha_0 its zero-lift angle at the current Mach number,
//! sig = a_l (1/2 - a_h) (the 3/4-chord downwash of pitch about a_h semichords aft of mid
//! chord), s = pi, k_v = -pi a_h (Theodorsen's non-circulatory lift), s_m = sig_m = -pi/4,
//! k_vm = -3 pi/16 (quarter-chord moment of pitch about the quarter chord).
//!
//! **Circulatory lag.** The two lag states give the deficiency function
//! C(ik) = 1 - A_1 ik/(ik + b_1) - A_2 ik/(ik + b_2), the EDLIN form's extra lag states. The
//! default is R. T. Jones' two-pole approximation of Wagner's indicial function
//! (A = 0.165, 0.335; b = 0.0455, 0.3; Jones, NACA Report 681, 1940; Leishman, *Principles of
//! Helicopter Aerodynamics* eq. 8.166), which puts the pitching lift within 1.7 % and 0.7 deg of
//! Theodorsen's for k = 0.05..0.2 (`tests/aero_stall.rs`). ONERA's original single lag, (lam + i w k)/(lam + i k) with lam = 0.17,
//! w = 0.53, is the special case A_1 = 1 - w, b_1 = lam, A_2 = 0; it is 6 % too large in
//! amplitude and 1.7 deg too lagged at k = 0.1 (`aero::verify`), which is why it was replaced.
//!
//! **Stall.** a = a0 + a2 dCl^2, r = (r0 + r2 dCl^2)^2, e = e2 dCl^2, per airfoil from
//! `data/airfoils/onera.csv` ([`OneraConstants::for_airfoil`]; NACA 0012: McAlister, Lambert &
//! Petot, NASA TP-2399, 1984, as quoted in Petot 1989 and Peters' EDLIN papers; the report
//! itself was not at hand, so these are the commonly quoted values). Attached values C_att are
//! the static table held at its stall angles (where c_l leaves the linear fit by more than
//! 0.02). Past |alpha| = 45 deg the ODE inputs are held at +-45 deg and the output is the static
//! coefficient plus the dynamic increment at 45 deg. The reduced rates alpha', th', th'' are
//! limited to +-0.2.
//!
//! Time stepping: classical RK4 in tau with the inputs held over the step.

use super::airfoil::{wrap_pi, AirfoilTable, Coeffs};
use super::AeroError;
use std::f64::consts::PI;
use std::sync::Arc;

/// ONERA constants of one airfoil.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneraConstants {
    /// Weights A_1, A_2 of the circulatory lag (deficiency function, module docs).
    pub lag_weights: [f64; 2],
    /// Poles b_1, b_2 of the circulatory lag (per unit reduced time tau = V t / b), > 0.
    pub lag_poles: [f64; 2],
    /// Non-circulatory alpha' coefficient of lift.
    pub s_l: f64,
    /// Moment alpha' coefficient (quarter chord).
    pub s_m: f64,
    /// Moment pitch-rate coefficient.
    pub sig_m: f64,
    /// Moment pitch-acceleration coefficient.
    pub kv_m: f64,
    /// Stall damping a = a0 + a2 dCl^2.
    pub a0: f64,
    /// See `a0`.
    pub a2: f64,
    /// Stall stiffness r = (r0 + r2 dCl^2)^2.
    pub r0: f64,
    /// See `r0`.
    pub r2: f64,
    /// Stall rate term e = e2 dCl^2.
    pub e2: f64,
    /// Whether the stall (second-order) branch is on; off leaves unsteady attached flow only.
    pub stall: bool,
}

/// The table of ONERA constants by airfoil name (`data/airfoils/onera.csv`, sources there).
const ONERA_CSV: &str = include_str!("../../data/airfoils/onera.csv");

/// One row of `data/airfoils/onera.csv`.
#[derive(Debug, serde::Deserialize)]
struct OneraRow {
    airfoil: String,
    lag_a1: f64,
    lag_b1: f64,
    lag_a2: f64,
    lag_b2: f64,
    s_l: f64,
    s_m: f64,
    sig_m: f64,
    kv_m: f64,
    a0: f64,
    a2: f64,
    r0: f64,
    r2: f64,
    e2: f64,
}

impl OneraConstants {
    /// NACA 0012 set (NASA TP-2399 as quoted by Petot 1989) with R. T. Jones' two-pole lag.
    pub fn naca0012() -> Self {
        Self::for_airfoil("NACA0012").expect("data/airfoils/onera.csv has a NACA0012 row")
    }

    /// The constants of `airfoil` (case-insensitive) from `data/airfoils/onera.csv`; an airfoil
    /// without a row of its own (a C81 file, a test table) gets the row `DEFAULT` (the NACA 0012
    /// constants, stated there). A malformed table is an input error naming the row and field.
    pub fn for_airfoil(airfoil: &str) -> Result<Self, AeroError> {
        let rows = onera_rows()?;
        let row = rows
            .iter()
            .find(|r| r.airfoil.eq_ignore_ascii_case(airfoil))
            .or_else(|| rows.iter().find(|r| r.airfoil == "DEFAULT"))
            .ok_or_else(|| {
                AeroError::Input(format!(
                    "data/airfoils/onera.csv: no row for airfoil '{airfoil}' and no DEFAULT row"
                ))
            })?;
        Ok(Self {
            lag_weights: [row.lag_a1, row.lag_a2],
            lag_poles: [row.lag_b1, row.lag_b2],
            s_l: row.s_l,
            s_m: row.s_m,
            sig_m: row.sig_m,
            kv_m: row.kv_m,
            a0: row.a0,
            a2: row.a2,
            r0: row.r0,
            r2: row.r2,
            e2: row.e2,
            stall: true,
        })
    }

    /// The model's circulatory deficiency function C(ik) = 1 - sum A_i ik/(ik + b_i) at reduced
    /// frequency k, as (Re, Im) (compare [`theodorsen`]).
    pub fn deficiency(&self, k: f64) -> (f64, f64) {
        let (mut re, mut im) = (1.0, 0.0);
        for (a, b) in self.lag_weights.iter().zip(&self.lag_poles) {
            // ik/(ik + b) = (k^2 + i k b)/(b^2 + k^2)
            let d = b * b + k * k;
            re -= a * k * k / d;
            im -= a * k * b / d;
        }
        (re, im)
    }

    fn validate(&self, row: &str) -> Result<(), AeroError> {
        let [a1, a2] = self.lag_weights;
        let ok_w = a1.is_finite() && a2.is_finite() && a1 >= 0.0 && a2 >= 0.0 && a1 + a2 <= 1.0;
        let ok_p = self.lag_poles.iter().all(|b| b.is_finite() && *b > 0.0);
        if !(ok_w && ok_p) {
            return Err(AeroError::Input(format!(
                "data/airfoils/onera.csv: airfoil {row}: lag weights {:?} must be >= 0 with sum <= 1 and poles {:?} > 0",
                self.lag_weights, self.lag_poles
            )));
        }
        Ok(())
    }
}

fn onera_rows() -> Result<Vec<OneraRow>, AeroError> {
    let mut rd = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(ONERA_CSV.as_bytes());
    let mut rows = Vec::new();
    for (i, r) in rd.deserialize::<OneraRow>().enumerate() {
        let r = r.map_err(|e| {
            AeroError::Input(format!("data/airfoils/onera.csv: record {}: {e}", i + 1))
        })?;
        rows.push(r);
    }
    Ok(rows)
}

#[derive(Debug, Clone, Copy)]
struct MachFit {
    mach: f64,
    slope: f64,
    alpha0: f64,
    stall_neg: f64,
    stall_pos: f64,
}

/// Parameters: constants, the static table and its linear fits on the table's Mach grid.
#[derive(Debug, Clone)]
pub struct OneraParams {
    /// Constants.
    pub k: OneraConstants,
    /// Static table.
    pub table: Arc<AirfoilTable>,
    fits: Vec<MachFit>,
}

impl OneraParams {
    /// Fit the table's attached lift at each of its Mach numbers.
    pub fn new(k: OneraConstants, table: Arc<AirfoilTable>) -> Result<Self, AeroError> {
        k.validate(&table.name)?;
        let mut fits = Vec::new();
        for &m in &table.cl.mach {
            let (slope, alpha0) = table.linear_fit(m)?;
            let dev = |a: f64| -> Result<f64, AeroError> {
                Ok((slope * (a - alpha0) - table.coeffs(a, m)?.cl).abs())
            };
            let step = 0.1f64.to_radians();
            let mut sp = alpha0;
            while sp < alpha0 + 40f64.to_radians() && dev(sp)? < 0.02 {
                sp += step;
            }
            let mut sn = alpha0;
            while sn > alpha0 - 40f64.to_radians() && dev(sn)? < 0.02 {
                sn -= step;
            }
            fits.push(MachFit {
                mach: m,
                slope,
                alpha0,
                stall_neg: sn,
                stall_pos: sp,
            });
        }
        Ok(Self { k, table, fits })
    }

    fn fit(&self, mach: f64) -> MachFit {
        let f = &self.fits;
        let k = f.partition_point(|x| x.mach <= mach);
        if k == 0 {
            return f[0];
        }
        if k == f.len() {
            return f[f.len() - 1];
        }
        let (a, b) = (f[k - 1], f[k]);
        let t = (mach - a.mach) / (b.mach - a.mach);
        let l = |x: f64, y: f64| x + t * (y - x);
        MachFit {
            mach,
            slope: l(a.slope, b.slope),
            alpha0: l(a.alpha0, b.alpha0),
            stall_neg: l(a.stall_neg, b.stall_neg),
            stall_pos: l(a.stall_pos, b.stall_pos),
        }
    }

    /// Lift slope (1/rad), zero-lift angle (rad) and the stall angles (rad) at `mach`.
    pub fn linear(&self, mach: f64) -> (f64, f64, f64, f64) {
        let f = self.fit(mach);
        (f.slope, f.alpha0, f.stall_neg, f.stall_pos)
    }
}

/// Section input at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneraInput {
    /// Angle of attack at the reference point (rad).
    pub alpha_rad: f64,
    /// Its rate (rad/s).
    pub alpha_dot_rad_s: f64,
    /// Pitch rate of the section about its span axis (rad/s, nose up).
    pub pitch_rate_rad_s: f64,
    /// Pitch acceleration (rad/s^2).
    pub pitch_acc_rad_s2: f64,
    /// In-plane speed (m/s), > 0.
    pub speed_m_s: f64,
    /// Mach number.
    pub mach: f64,
    /// Chord (m).
    pub chord_m: f64,
    /// Pitch axis behind the leading edge / chord.
    pub x_ref_over_c: f64,
}

/// Number of states per section.
pub const N_STATES: usize = 8;

/// States: the two circulatory lag states, then (G2, G2') for lift, drag, moment.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OneraState {
    /// [x1, x2, G2l, G2l', G2d, G2d', G2m, G2m'] (x_i: lagged circulatory lift, G2: stall
    /// increments of c_l, c_d, c_m and their tau-rates).
    pub x: [f64; N_STATES],
}

struct Drive {
    lin: f64,
    dcl: f64,
    dcd: f64,
    dcm: f64,
    ddcl: f64,
    ddcd: f64,
    ddcm: f64,
    thp: f64,
    sig: f64,
}

/// The part of the drive the output needs: the attached lift, the rates and the attached-flow
/// drag and moment (one table lookup).
struct OutDrive {
    fit: MachFit,
    /// The angle of attack wrapped to (-pi, pi] and clamped to +-45 deg (rad).
    a: f64,
    ac: f64,
    lin: f64,
    att: Coeffs,
    ap: f64,
    thp: f64,
    thpp: f64,
    sig: f64,
}

fn out_drive(p: &OneraParams, u: &OneraInput) -> Result<OutDrive, AeroError> {
    if !(u.speed_m_s.is_finite() && u.speed_m_s > 0.0) {
        return Err(AeroError::Input(format!(
            "ONERA: section speed {} m/s must be > 0",
            u.speed_m_s
        )));
    }
    for (n, v) in [
        ("alpha_rad", u.alpha_rad),
        ("alpha_dot_rad_s", u.alpha_dot_rad_s),
        ("pitch_rate_rad_s", u.pitch_rate_rad_s),
        ("pitch_acc_rad_s2", u.pitch_acc_rad_s2),
    ] {
        if !v.is_finite() {
            return Err(AeroError::Input(format!("ONERA: {n} = {v} is not finite")));
        }
    }
    let f = p.fit(u.mach);
    let b = 0.5 * u.chord_m;
    let tb = b / u.speed_m_s;
    let a = wrap_pi(u.alpha_rad);
    let lim = 45f64.to_radians();
    let ac = a.clamp(-lim, lim);
    // Reduced rates limited to +-0.2 (measured dynamic-stall tests reach ~0.05): keeps the
    // states bounded where V -> 0 makes b/V large.
    let ap = if a.abs() < lim {
        (u.alpha_dot_rad_s * tb).clamp(-0.2, 0.2)
    } else {
        0.0
    };
    let a_h = 2.0 * u.x_ref_over_c - 1.0;
    Ok(OutDrive {
        fit: f,
        a,
        ac,
        lin: f.slope * (ac - f.alpha0),
        att: p.table.coeffs(ac.clamp(f.stall_neg, f.stall_pos), u.mach)?,
        ap,
        thp: (u.pitch_rate_rad_s * tb).clamp(-0.2, 0.2),
        thpp: (u.pitch_acc_rad_s2 * tb * tb).clamp(-0.2, 0.2),
        sig: f.slope * (0.5 - a_h),
    })
}

/// The whole drive of the state equations: [`out_drive`] plus the stall deflections from the
/// linear lift and the attached drag and moment, and their rates (central differences of 0.1
/// deg).
fn drive(p: &OneraParams, u: &OneraInput) -> Result<Drive, AeroError> {
    let o = out_drive(p, u)?;
    let f = o.fit;
    let t = &p.table;
    let at = |x: f64| t.coeffs(x, u.mach);
    let att = |x: f64| at(x.clamp(f.stall_neg, f.stall_pos));
    // deflections at x with the attached-flow coefficients c at x
    let defl_with = |x: f64, c: Coeffs| -> Result<(f64, f64, f64), AeroError> {
        let s = at(x)?;
        Ok((f.slope * (x - f.alpha0) - s.cl, c.cd - s.cd, c.cm - s.cm))
    };
    let defl = |x: f64| defl_with(x, att(x)?);
    let ac = o.ac;
    let ap = o.ap;
    // at ac the attached-flow coefficients are the output's (looked up once)
    let (dcl, dcd, dcm) = defl_with(ac, o.att)?;
    let h = 0.1f64.to_radians();
    let (l1, d1, m1) = defl(ac + h)?;
    let (l0, d0, m0) = defl(ac - h)?;
    Ok(Drive {
        lin: o.lin,
        dcl,
        dcd,
        dcm,
        ddcl: (l1 - l0) / (2.0 * h) * ap,
        ddcd: (d1 - d0) / (2.0 * h) * ap,
        ddcm: (m1 - m0) / (2.0 * h) * ap,
        thp: o.thp,
        sig: o.sig,
    })
}

fn rhs(p: &OneraParams, d: &Drive, x: &[f64; N_STATES]) -> [f64; N_STATES] {
    let k = &p.k;
    let mut dx = [0.0; N_STATES];
    let le = d.lin + d.sig * d.thp;
    for i in 0..2 {
        dx[i] = k.lag_poles[i] * (le - x[i]);
    }
    if k.stall {
        let q = d.dcl * d.dcl;
        let a = k.a0 + k.a2 * q;
        let r = (k.r0 + k.r2 * q).powi(2);
        let e = k.e2 * q;
        for (i, (dc, ddc)) in [(d.dcl, d.ddcl), (d.dcd, d.ddcd), (d.dcm, d.ddcm)]
            .into_iter()
            .enumerate()
        {
            let j = 2 + 2 * i;
            dx[j] = x[j + 1];
            dx[j + 1] = -a * x[j + 1] - r * x[j] - (r * dc + e * ddc);
        }
    }
    dx
}

/// Steady state for a constant input (states at rest) and its output.
pub fn init(p: &OneraParams, u: &OneraInput) -> Result<(OneraState, Coeffs), AeroError> {
    let d = drive(p, u)?;
    let mut s = OneraState::default();
    s.x[0] = d.lin + d.sig * d.thp;
    s.x[1] = s.x[0];
    if p.k.stall {
        s.x[2] = -d.dcl;
        s.x[4] = -d.dcd;
        s.x[6] = -d.dcm;
    }
    let out = calc_output(p, u, &s)?;
    Ok((s, out))
}

/// Advance the states by `dt_s` (RK4 in tau with the input held).
pub fn update_states(
    p: &OneraParams,
    dt_s: f64,
    u: &OneraInput,
    s: &mut OneraState,
) -> Result<(), AeroError> {
    let d = drive(p, u)?;
    let h = dt_s * u.speed_m_s / (0.5 * u.chord_m);
    let x0 = s.x;
    let add = |a: &[f64; N_STATES], b: &[f64; N_STATES], f: f64| {
        let mut o = *a;
        for i in 0..N_STATES {
            o[i] += f * b[i];
        }
        o
    };
    let k1 = rhs(p, &d, &x0);
    let k2 = rhs(p, &d, &add(&x0, &k1, 0.5 * h));
    let k3 = rhs(p, &d, &add(&x0, &k2, 0.5 * h));
    let k4 = rhs(p, &d, &add(&x0, &k3, h));
    for i in 0..N_STATES {
        s.x[i] = x0[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    if s.x.iter().any(|v| !v.is_finite()) {
        return Err(AeroError::Numerical(format!(
            "ONERA states became non-finite (step {dt_s} s, input {u:?})"
        )));
    }
    Ok(())
}

/// Coefficients from the states (c_m about the quarter chord).
pub fn calc_output(p: &OneraParams, u: &OneraInput, s: &OneraState) -> Result<Coeffs, AeroError> {
    let d = out_drive(p, u)?;
    let k = &p.k;
    let a_h = 2.0 * u.x_ref_over_c - 1.0;
    let nc_l = k.s_l * d.ap - PI * a_h * d.thpp;
    let [a1, a2] = k.lag_weights;
    let g1 = (1.0 - a1 - a2) * (d.lin + d.sig * d.thp) + a1 * s.x[0] + a2 * s.x[1];
    let cl = nc_l + g1 + s.x[2];
    let cd = d.att.cd + s.x[4];
    let cm = d.att.cm + k.s_m * d.ap + k.sig_m * d.thp + k.kv_m * d.thpp + s.x[6];
    // Past +-45 deg: static value plus the dynamic increment at the clamp.
    let (cl, cd, cm) = if wrap_pi(u.alpha_rad).abs() > 45f64.to_radians() {
        let (static_c, static_clamped) =
            (p.table.coeffs(d.a, u.mach)?, p.table.coeffs(d.ac, u.mach)?);
        (
            static_c.cl + (cl - static_clamped.cl),
            static_c.cd + (cd - static_clamped.cd),
            static_c.cm + (cm - static_clamped.cm),
        )
    } else {
        (cl, cd, cm)
    };
    Ok(Coeffs { cl, cd, cm })
}

/// Theodorsen's function C(k) = H1(k) / (H1(k) + i H0(k)) (H = Hankel functions of the second
/// kind) as (Re, Im), k = omega b / V > 0; Bessel functions by their power series (k <= 5).
pub fn theodorsen(k: f64) -> (f64, f64) {
    let (j0, j1, y0, y1) = bessel01(k);
    // H_n = J_n - i Y_n; C = H1 / (H1 + i H0) = (J1 - iY1) / ((J1 + Y0) + i (J0 - Y1)).
    let (nr, ni) = (j1, -y1);
    let (dr, di) = (j1 + y0, j0 - y1);
    let den = dr * dr + di * di;
    ((nr * dr + ni * di) / den, (ni * dr - nr * di) / den)
}

/// J0, J1, Y0, Y1 by power series (Abramowitz & Stegun 9.1.10, 9.1.11), accurate for x <= 5.
pub fn bessel01(x: f64) -> (f64, f64, f64, f64) {
    let g = 0.577_215_664_901_532_9;
    let h = 0.5 * x;
    let (mut j0, mut j1, mut s0, mut s1) = (0.0, 0.0, 0.0, 0.0);
    let mut fk = 1.0; // k!
    let mut hk = 0.0; // harmonic number H_k
    for k in 0..40 {
        if k > 0 {
            fk *= k as f64;
            hk += 1.0 / k as f64;
        }
        let fk1 = fk * (k + 1) as f64;
        let sgn = if k % 2 == 0 { 1.0 } else { -1.0 };
        let t0 = sgn * h.powi(2 * k) / (fk * fk);
        let t1 = sgn * h.powi(2 * k + 1) / (fk * fk1);
        j0 += t0;
        j1 += t1;
        if k > 0 {
            s0 -= t0 * hk;
        }
        // psi(k+1) + psi(k+2) = 2 H_k + 1/(k+1) - 2 gamma
        s1 += t1 * (2.0 * hk + 1.0 / (k + 1) as f64 - 2.0 * g);
    }
    let ln = (h).ln();
    let y0 = 2.0 / PI * ((ln + g) * j0 + s0);
    let y1 = -2.0 / (PI * x) + 2.0 / PI * ln * j1 - s1 / PI;
    (j0, j1, y0, y1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bessel_and_theodorsen_values() {
        // A&S table 9.1: J0(1) = 0.7651976866, J1(1) = 0.4400505857, Y0(1) = 0.0882569642,
        // Y1(1) = -0.7812128213.
        let (j0, j1, y0, y1) = bessel01(1.0);
        for (a, b) in [
            (j0, 0.7651976866),
            (j1, 0.4400505857),
            (y0, 0.0882569642),
            (y1, -0.7812128213),
        ] {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
        // Theodorsen C(0.1) = 0.8319 - 0.1723 i (Bisplinghoff, Ashley & Halfman table 5-1).
        let (f, g) = theodorsen(0.1);
        assert!(
            (f - 0.8319).abs() < 2e-4 && (g + 0.1723).abs() < 2e-4,
            "{f} {g}"
        );
        let (f, g) = theodorsen(1.0);
        assert!(
            (f - 0.5394).abs() < 2e-4 && (g + 0.1003).abs() < 2e-4,
            "{f} {g}"
        );
    }
}

/// One sample of a pitch oscillation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopPoint {
    /// Time (s).
    pub t_s: f64,
    /// Angle of attack (deg).
    pub alpha_deg: f64,
    /// Coefficients.
    pub c: Coeffs,
}

/// Pitch oscillation alpha = mean + amp sin(omega t) about the quarter chord at reduced
/// frequency k = omega b / V (b = c/2), Mach `mach` (V = max(M, 0.01) * 340.294 m/s, c = 1 m),
/// `cycles` cycles of `steps_per_cycle` steps, started from the steady state at the mean angle.
#[allow(clippy::too_many_arguments)]
pub fn oscillate(
    p: &OneraParams,
    mach: f64,
    alpha_mean_deg: f64,
    alpha_amp_deg: f64,
    k: f64,
    cycles: usize,
    steps_per_cycle: usize,
) -> Result<Vec<LoopPoint>, AeroError> {
    if !(k.is_finite() && k > 0.0 && k <= 2.0) {
        return Err(AeroError::Input(format!(
            "reduced frequency {k} must be in (0, 2]"
        )));
    }
    if !(mach.is_finite() && (0.0..1.0).contains(&mach)) {
        return Err(AeroError::Input(format!(
            "Mach number {mach} must be in [0, 1)"
        )));
    }
    for (n, v) in [
        ("alpha_mean_deg", alpha_mean_deg),
        ("alpha_amp_deg", alpha_amp_deg),
    ] {
        if !(v.is_finite() && v.abs() <= 90.0) {
            return Err(AeroError::Input(format!("{n} = {v} must be within +-90")));
        }
    }
    if cycles == 0 || cycles > 1000 || steps_per_cycle < 16 {
        return Err(AeroError::Input(format!(
            "cycles {cycles} must be in 1..=1000 and steps per cycle {steps_per_cycle} >= 16"
        )));
    }
    let chord = 1.0;
    let v = mach.max(0.01) * 340.294;
    let om = k * v / (0.5 * chord);
    let dt = 2.0 * PI / om / steps_per_cycle as f64;
    let (am, aa) = (alpha_mean_deg.to_radians(), alpha_amp_deg.to_radians());
    let input = |t: f64| {
        let a = am + aa * (om * t).sin();
        let ad = aa * om * (om * t).cos();
        let add = -aa * om * om * (om * t).sin();
        OneraInput {
            alpha_rad: a,
            alpha_dot_rad_s: ad,
            pitch_rate_rad_s: ad,
            pitch_acc_rad_s2: add,
            speed_m_s: v,
            mach,
            chord_m: chord,
            x_ref_over_c: 0.25,
        }
    };
    let u0 = OneraInput {
        alpha_dot_rad_s: 0.0,
        pitch_rate_rad_s: 0.0,
        pitch_acc_rad_s2: 0.0,
        ..input(0.0)
    };
    let (mut s, _) = init(p, &u0)?;
    let mut out = Vec::with_capacity(cycles * steps_per_cycle + 1);
    for n in 0..=cycles * steps_per_cycle {
        let t = n as f64 * dt;
        let u = input(t);
        let c = calc_output(p, &u, &s)?;
        out.push(LoopPoint {
            t_s: t,
            alpha_deg: u.alpha_rad.to_degrees(),
            c,
        });
        // Midpoint input over the step (second-order in time).
        update_states(p, dt, &input(t + 0.5 * dt), &mut s)?;
    }
    Ok(out)
}

/// First-harmonic amplitude and phase (rad) of `y` over its last `n` samples at one cycle.
pub fn first_harmonic(y: &[f64], n: usize) -> (f64, f64) {
    let s = &y[y.len() - n..];
    let (mut a, mut b) = (0.0, 0.0);
    for (i, v) in s.iter().enumerate() {
        let ph = 2.0 * PI * i as f64 / n as f64;
        a += v * ph.sin();
        b += v * ph.cos();
    }
    let (a, b) = (2.0 * a / n as f64, 2.0 * b / n as f64);
    // y ~ A sin(ph + phase) = A (sin ph cos phase + cos ph sin phase)
    (a.hypot(b), b.atan2(a))
}
