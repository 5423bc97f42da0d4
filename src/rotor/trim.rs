//! Trim autopilot: adjusts the three servo strokes during the time march until the rotor's trim
//! targets hold (thrust and hub roll and pitch moments, averaged over a revolution).
//!
//! # Method
//! The trim equations are `g(u) = y(u) - y* = 0` for the controls `u` (servo strokes F, L, A in m)
//! and the revolution-mean targets `y` (thrust N, hub rolling moment N m, hub pitching moment N m).
//! As DYMORE's autopilot does, the Jacobian `J = dy/du` is measured on the running simulation by
//! perturbing one servo at a time (hold `u + delta e_j` for `settle_revs` revolutions, then
//! measure one revolution; the base is measured before and after the sweep and its drift,
//! linear in time, is taken out of the columns), and the controls are updated once per measured revolution by a damped
//! Newton step `u <- u - a J^-1 (y - y*)`, limited to `max_step_m` per servo. Between
//! perturbation sweeps `J` follows Broyden's rank-one update; it is measured again when the
//! normalized error has not fallen by `stall_factor` over `stall_updates` updates. The march stops
//! when, over one revolution, `|T - T*| <= thrust_tol T*` and `|M - M*| <= moment_tol T* R` for
//! both moments (defaults 0.5 % and 1 %, issue #15), and fails with [`TrimError`] after
//! `max_revs` revolutions or when the error becomes non-finite.
//!
//! The autopilot knows nothing of rotors beyond this: a [`TrimPlant`] advances the simulation
//! with given controls and reports the revolution-mean targets.

use nalgebra::{Matrix3, Vector3};

/// A simulation the autopilot can drive.
pub trait TrimPlant {
    /// The error type of the simulation.
    type Error: std::error::Error + Send + Sync + 'static;
    /// March `revs` revolutions with the servo strokes `u_m` (m, F/L/A) held (a ramp from the
    /// previous strokes within the first step is the plant's choice); return the targets
    /// `[thrust N, mx N m, my N m]` averaged over the last revolution.
    fn advance(&mut self, u_m: &[f64; 3], revs: usize) -> Result<[f64; 3], Self::Error>;
}

/// Trim targets and the scales of their tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimTargets {
    /// Thrust T* along the shaft (N), > 0.
    pub thrust_n: f64,
    /// Hub rolling moment M_x* (N m).
    pub mx_nm: f64,
    /// Hub pitching moment M_y* (N m).
    pub my_nm: f64,
    /// Rotor radius R (m): moments are judged against T* R.
    pub radius_m: f64,
}

/// Autopilot settings (defaults in brackets).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimOptions {
    /// Servo perturbation for the Jacobian (m) [3 mm, about 0.5 deg of blade pitch on the
    /// UH-60A: large against the revolution-to-revolution scatter, small against the trim].
    pub perturbation_m: f64,
    /// Revolutions to hold a new control before measuring one revolution [1].
    pub settle_revs: usize,
    /// Newton relaxation a in (0, 1] [0.8].
    pub relaxation: f64,
    /// Largest servo change per update (m) [20 mm].
    pub max_step_m: f64,
    /// Relative thrust tolerance [0.005].
    pub thrust_tol: f64,
    /// Moment tolerance as a fraction of T* R [0.01].
    pub moment_tol: f64,
    /// Revolutions allowed in all (perturbations included) [40].
    pub max_revs: usize,
    /// Re-measure J when the error has not fallen by this factor ... [0.5]
    pub stall_factor: f64,
    /// ... over this many updates [3].
    pub stall_updates: usize,
}

impl Default for TrimOptions {
    fn default() -> Self {
        Self {
            perturbation_m: 3e-3,
            settle_revs: 1,
            relaxation: 0.8,
            max_step_m: 0.02,
            thrust_tol: 0.005,
            moment_tol: 0.01,
            max_revs: 40,
            stall_factor: 0.5,
            stall_updates: 3,
        }
    }
}

impl TrimOptions {
    /// Check the settings (names the field and its limit).
    pub fn validate(&self) -> Result<(), String> {
        let pos = [
            ("perturbation_m", self.perturbation_m),
            ("max_step_m", self.max_step_m),
            ("thrust_tol", self.thrust_tol),
            ("moment_tol", self.moment_tol),
        ];
        if let Some((n, v)) = pos.iter().find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
            return Err(format!("trim option {n} = {v} must be finite and > 0"));
        }
        if !(self.relaxation > 0.0 && self.relaxation <= 1.0) {
            return Err(format!(
                "trim option relaxation = {} must be in (0, 1]",
                self.relaxation
            ));
        }
        if !(self.stall_factor > 0.0 && self.stall_factor < 1.0) {
            return Err(format!(
                "trim option stall_factor = {} must be in (0, 1)",
                self.stall_factor
            ));
        }
        if self.max_revs < 5 || self.settle_revs > 10 || self.stall_updates == 0 {
            return Err(format!(
                "trim options max_revs = {} (>= 5), settle_revs = {} (<= 10), stall_updates = {} (>= 1) out of range",
                self.max_revs, self.settle_revs, self.stall_updates
            ));
        }
        Ok(())
    }
}

/// What happened in one measured revolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimRecord {
    /// Revolutions marched so far (this one included).
    pub rev: usize,
    /// Servo strokes held over the revolution (m).
    pub u_m: [f64; 3],
    /// Measured targets `[T N, M_x N m, M_y N m]`.
    pub y: [f64; 3],
    /// Errors normalized by their tolerances' scales: `(T - T*)/T*`, `(M - M*)/(T* R)`.
    pub error: [f64; 3],
    /// What the revolution was for.
    pub phase: TrimPhase,
}

impl TrimRecord {
    /// One line for a progress display: the revolution, its purpose and the normalized errors.
    pub fn describe(&self) -> String {
        format!(
            "trim rev {} ({}): thrust error {:+.2e}, moment errors {:+.2e} {:+.2e}",
            self.rev,
            self.phase.label(),
            self.error[0],
            self.error[1],
            self.error[2]
        )
    }
}

/// Purpose of a measured revolution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrimPhase {
    /// A Newton update (or the first revolution).
    Update,
    /// Jacobian column j (servo j perturbed).
    Perturb(usize),
}

impl TrimPhase {
    /// Short label for CSV output.
    pub fn label(&self) -> String {
        match self {
            TrimPhase::Update => "update".into(),
            TrimPhase::Perturb(j) => format!("perturb_{}", ["F", "L", "A"][*j]),
        }
    }
}

/// Result of a converged trim.
#[derive(Debug, Clone, PartialEq)]
pub struct TrimResult {
    /// Trimmed servo strokes (m).
    pub u_m: [f64; 3],
    /// Targets measured over the last revolution.
    pub y: [f64; 3],
    /// Last Jacobian dy/du (rows T, M_x, M_y; columns F, L, A; N/m, N m/m).
    pub jacobian: [[f64; 3]; 3],
    /// Every measured revolution.
    pub history: Vec<TrimRecord>,
    /// Revolutions marched.
    pub revs: usize,
}

/// Why a trim failed.
#[derive(Debug, thiserror::Error)]
pub enum TrimError<E: std::error::Error + 'static> {
    /// The simulation failed.
    #[error("trim: the simulation failed at revolution {rev}: {source}")]
    Plant {
        /// Revolution being marched.
        rev: usize,
        /// The simulation's error.
        #[source]
        source: E,
    },
    /// Not converged within the revolution budget.
    #[error("trim did not converge in {revs} revolutions: last errors thrust {:.3e} (tol {thrust_tol}), mx {:.3e}, my {:.3e} (tol {moment_tol} T*R)", last[0], last[1], last[2])]
    NotConverged {
        /// Revolutions marched.
        revs: usize,
        /// Last normalized errors.
        last: [f64; 3],
        /// Thrust tolerance.
        thrust_tol: f64,
        /// Moment tolerance.
        moment_tol: f64,
        /// History.
        history: Vec<TrimRecord>,
    },
    /// The measured Jacobian cannot be inverted (a servo has no authority, or two act alike).
    #[error("trim: the measured Jacobian dy/du is singular (reciprocal condition {rcond:.2e}): {jacobian:?}")]
    SingularJacobian {
        /// Reciprocal condition number estimate (smallest / largest singular value).
        rcond: f64,
        /// The Jacobian rows.
        jacobian: [[f64; 3]; 3],
    },
    /// A target became NaN or infinite.
    #[error("trim: non-finite targets {y:?} at revolution {rev} (the simulation diverged)")]
    NonFinite {
        /// Revolution.
        rev: usize,
        /// Measured targets.
        y: [f64; 3],
    },
    /// Invalid targets or options.
    #[error("trim: {0}")]
    Invalid(String),
}

fn normalized(y: &[f64; 3], t: &TrimTargets) -> [f64; 3] {
    let m = t.thrust_n * t.radius_m;
    [
        (y[0] - t.thrust_n) / t.thrust_n,
        (y[1] - t.mx_nm) / m,
        (y[2] - t.my_nm) / m,
    ]
}

fn rows(j: &Matrix3<f64>) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|r| [j[(r, 0)], j[(r, 1)], j[(r, 2)]])
}

fn converged(e: &[f64; 3], o: &TrimOptions) -> bool {
    e[0].abs() <= o.thrust_tol && e[1].abs() <= o.moment_tol && e[2].abs() <= o.moment_tol
}

/// Scalar error measure: each component over its tolerance, max norm.
fn merit(e: &[f64; 3], o: &TrimOptions) -> f64 {
    (e[0] / o.thrust_tol)
        .abs()
        .max((e[1] / o.moment_tol).abs())
        .max((e[2] / o.moment_tol).abs())
}

struct Run<'a, P: TrimPlant> {
    plant: &'a mut P,
    targets: TrimTargets,
    opts: TrimOptions,
    revs: usize,
    history: Vec<TrimRecord>,
    progress: &'a mut dyn FnMut(&TrimRecord),
}

/// A perturbation Jacobian dy/du and the base outputs it was measured about.
type JacobianAndBase = (Matrix3<f64>, [f64; 3]);

impl<P: TrimPlant> Run<'_, P> {
    fn measure(&mut self, u: &[f64; 3], phase: TrimPhase) -> Result<[f64; 3], TrimError<P::Error>> {
        let n = self.opts.settle_revs + 1;
        let y = self
            .plant
            .advance(u, n)
            .map_err(|source| TrimError::Plant {
                rev: self.revs + 1,
                source,
            })?;
        self.revs += n;
        if y.iter().any(|v| !v.is_finite()) {
            return Err(TrimError::NonFinite { rev: self.revs, y });
        }
        let rec = TrimRecord {
            rev: self.revs,
            u_m: *u,
            y,
            error: normalized(&y, &self.targets),
            phase,
        };
        (self.progress)(&rec);
        self.history.push(rec);
        Ok(y)
    }

    /// Measure J column by column from `u` (base targets `y0` just measured there); the base is
    /// measured again after the sweep and the base drift between the two (a slowly settling
    /// simulation) is taken out of each column, linearly in time. Returns J and the new base.
    fn jacobian(
        &mut self,
        u: &[f64; 3],
        y0: &[f64; 3],
    ) -> Result<JacobianAndBase, TrimError<P::Error>> {
        let d = self.opts.perturbation_m;
        let mut ys = [[0.0; 3]; 3];
        for (c, y) in ys.iter_mut().enumerate() {
            let mut up = *u;
            up[c] += d;
            *y = self.measure(&up, TrimPhase::Perturb(c))?;
        }
        let y4 = self.measure(u, TrimPhase::Update)?;
        let mut j = Matrix3::zeros();
        for (c, y) in ys.iter().enumerate() {
            let w = (c + 1) as f64 / 4.0;
            for r in 0..3 {
                let base = y0[r] + w * (y4[r] - y0[r]);
                j[(r, c)] = (y[r] - base) / d;
            }
        }
        Ok((j, y4))
    }
}

/// Trim `plant` from the servo strokes `u0_m` to `targets`; `progress` sees every measured
/// revolution.
pub fn trim<P: TrimPlant>(
    plant: &mut P,
    u0_m: [f64; 3],
    targets: TrimTargets,
    opts: TrimOptions,
    progress: &mut dyn FnMut(&TrimRecord),
) -> Result<TrimResult, TrimError<P::Error>> {
    opts.validate().map_err(TrimError::Invalid)?;
    let positive = |v: f64| v.is_finite() && v > 0.0;
    if !positive(targets.thrust_n)
        || !positive(targets.radius_m)
        || !targets.mx_nm.is_finite()
        || !targets.my_nm.is_finite()
    {
        return Err(TrimError::Invalid(format!(
            "targets need T* > 0, R > 0 and finite moments: {targets:?}"
        )));
    }
    let mut run = Run {
        plant,
        targets,
        opts,
        revs: 0,
        history: Vec::new(),
        progress,
    };
    let scale = Vector3::new(
        targets.thrust_n,
        targets.thrust_n * targets.radius_m,
        targets.thrust_n * targets.radius_m,
    );
    let mut u = u0_m;
    let y = run.measure(&u, TrimPhase::Update)?;
    let (mut jac, mut y) = run.jacobian(&u, &y)?;
    let mut recent: Vec<f64> = vec![merit(&normalized(&y, &targets), &opts)];
    loop {
        let e = normalized(&y, &targets);
        if converged(&e, &opts) {
            return Ok(TrimResult {
                u_m: u,
                y,
                jacobian: rows(&jac),
                history: run.history,
                revs: run.revs,
            });
        }
        if run.revs + opts.settle_revs + 1 > opts.max_revs {
            return Err(TrimError::NotConverged {
                revs: run.revs,
                last: e,
                thrust_tol: opts.thrust_tol,
                moment_tol: opts.moment_tol,
                history: run.history,
            });
        }
        // Newton step on the scaled system (rows divided by their scales).
        let js = Matrix3::from_fn(|r, c| jac[(r, c)] / scale[r]);
        let svd = js.svd(false, false);
        let (smax, smin) = (svd.singular_values.max(), svd.singular_values.min());
        let rcond = if smax > 0.0 { smin / smax } else { 0.0 };
        if rcond.is_nan() || rcond <= 1e-10 {
            return Err(TrimError::SingularJacobian {
                rcond,
                jacobian: rows(&jac),
            });
        }
        let g = Vector3::from(e);
        let du = js.lu().solve(&g).ok_or(TrimError::SingularJacobian {
            rcond,
            jacobian: rows(&jac),
        })? * (-opts.relaxation);
        let big = du.amax();
        let du = if big > opts.max_step_m {
            du * (opts.max_step_m / big)
        } else {
            du
        };
        let u_new = [u[0] + du[0], u[1] + du[1], u[2] + du[2]];
        let y_new = run.measure(&u_new, TrimPhase::Update)?;
        // Broyden's update of the unscaled Jacobian.
        let dy = Vector3::from(y_new) - Vector3::from(y);
        let dd = du.dot(&du);
        if dd > 0.0 {
            jac += (dy - jac * du) * du.transpose() / dd;
        }
        u = u_new;
        y = y_new;
        recent.push(merit(&normalized(&y, &targets), &opts));
        let k = opts.stall_updates;
        if recent.len() > k
            && recent[recent.len() - 1] > opts.stall_factor * recent[recent.len() - 1 - k]
        {
            if converged(&normalized(&y, &targets), &opts) {
                continue;
            }
            if run.revs + 4 * (opts.settle_revs + 1) > opts.max_revs {
                continue; // no budget left for a new Jacobian: keep Broyden's
            }
            (jac, y) = run.jacobian(&u, &y)?;
            recent.clear();
            recent.push(merit(&normalized(&y, &targets), &opts));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A quasi-static rotor-like plant: targets follow a nonlinear function of the controls with
    /// a first-order lag of `tau_revs` revolutions.
    #[derive(Clone)]
    struct LagPlant {
        y: Vector3<f64>,
        tau_revs: f64,
        calls: usize,
    }

    #[derive(Debug, thiserror::Error)]
    #[error("plant failure")]
    struct Never;

    fn steady(u: &[f64; 3]) -> Vector3<f64> {
        // thrust grows with collective (all servos up), moments with the servo differences;
        // mild nonlinearity and cross-coupling like a real rotor.
        let coll = (u[0] + u[1] + u[2]) / 3.0;
        let t = 2.0e6 * coll + 4.0e7 * coll * coll + 3.0e4;
        let mx = 4.0e5 * (u[1] - u[0]) + 2.0e5 * (u[2] - u[0]) + 0.02 * t;
        let my = 3.0e5 * (u[2] - u[1]) - 1.0e5 * (u[0] - u[1]) - 0.01 * t;
        Vector3::new(t, mx, my)
    }

    impl TrimPlant for LagPlant {
        type Error = Never;
        fn advance(&mut self, u: &[f64; 3], revs: usize) -> Result<[f64; 3], Never> {
            self.calls += 1;
            let target = steady(u);
            let f = (-(revs as f64) / self.tau_revs).exp();
            self.y = target + (self.y - target) * f;
            Ok([self.y[0], self.y[1], self.y[2]])
        }
    }

    fn targets() -> TrimTargets {
        TrimTargets {
            thrust_n: 78_000.0,
            mx_nm: 0.0,
            my_nm: 0.0,
            radius_m: 8.18,
        }
    }

    #[test]
    fn trims_a_lagged_nonlinear_plant_within_forty_revolutions() {
        let mut p = LagPlant {
            y: Vector3::zeros(),
            tau_revs: 0.4,
            calls: 0,
        };
        let mut seen = 0;
        let r = trim(
            &mut p,
            [0.0; 3],
            targets(),
            TrimOptions::default(),
            &mut |_| seen += 1,
        )
        .unwrap();
        assert!(r.revs <= 40, "{} revolutions", r.revs);
        assert_eq!(seen, r.history.len());
        let y = steady(&r.u_m);
        assert!((y[0] - 78_000.0).abs() <= 0.006 * 78_000.0, "{y}");
        assert!(y[1].abs() <= 0.011 * 78_000.0 * 8.18 && y[2].abs() <= 0.011 * 78_000.0 * 8.18);
    }

    /// A linear plant whose targets drift linearly in time (a slowly settling simulation): the
    /// perturbation Jacobian takes the drift out and recovers A exactly.
    #[test]
    fn perturbation_jacobian_removes_a_linear_drift() {
        struct Drifting {
            revs: usize,
        }
        impl TrimPlant for Drifting {
            type Error = Never;
            fn advance(&mut self, u: &[f64; 3], revs: usize) -> Result<[f64; 3], Never> {
                self.revs += revs;
                let a = Matrix3::new(
                    3.0e5, 2.0e5, 1.0e5, -4.0e4, 5.0e4, 1.0e4, 2.0e4, -3.0e4, 6.0e4,
                );
                let y = a * Vector3::from(*u) + Vector3::new(500.0, -20.0, 35.0) * self.revs as f64;
                Ok([y[0], y[1], y[2]])
            }
        }
        let mut p = Drifting { revs: 0 };
        let mut progress = |_: &TrimRecord| {};
        let mut run = Run {
            plant: &mut p,
            targets: targets(),
            opts: TrimOptions::default(),
            revs: 0,
            history: Vec::new(),
            progress: &mut progress,
        };
        let u = [0.01, 0.02, -0.01];
        let y0 = run.measure(&u, TrimPhase::Update).unwrap();
        let (j, _) = run.jacobian(&u, &y0).unwrap();
        let a = Matrix3::new(
            3.0e5, 2.0e5, 1.0e5, -4.0e4, 5.0e4, 1.0e4, 2.0e4, -3.0e4, 6.0e4,
        );
        assert!((j - a).amax() < 1e-6 * a.amax(), "{j} vs {a}");
    }

    #[test]
    fn a_servo_without_authority_is_a_singular_jacobian_error() {
        #[derive(Clone)]
        struct Dead;
        impl TrimPlant for Dead {
            type Error = Never;
            fn advance(&mut self, u: &[f64; 3], _: usize) -> Result<[f64; 3], Never> {
                Ok([1.0e5 * u[0] + 1.0e4, 1.0e5 * u[1], 0.0])
            }
        }
        let e = trim(
            &mut Dead,
            [0.0; 3],
            targets(),
            TrimOptions::default(),
            &mut |_| {},
        )
        .unwrap_err();
        assert!(matches!(e, TrimError::SingularJacobian { .. }), "{e}");
    }

    #[test]
    fn an_unreachable_target_reports_not_converged_with_history() {
        #[derive(Clone)]
        struct Saturated;
        impl TrimPlant for Saturated {
            type Error = Never;
            fn advance(&mut self, u: &[f64; 3], _: usize) -> Result<[f64; 3], Never> {
                // thrust saturates at 50 kN: 78 kN cannot be reached
                let c = u[0] + u[1] + u[2];
                Ok([
                    5.0e4 * c.tanh(),
                    1.0e5 * (u[1] - u[0]),
                    1.0e5 * (u[2] - u[1]),
                ])
            }
        }
        let e = trim(
            &mut Saturated,
            [0.0; 3],
            targets(),
            TrimOptions::default(),
            &mut |_| {},
        )
        .unwrap_err();
        match e {
            TrimError::NotConverged { revs, history, .. } => {
                assert!(revs <= 40 && !history.is_empty());
            }
            TrimError::SingularJacobian { .. } => {} // tanh flattens: also a correct diagnosis
            other => panic!("unexpected {other}"),
        }
    }

    #[test]
    fn nan_targets_stop_the_trim() {
        struct Nan;
        impl TrimPlant for Nan {
            type Error = Never;
            fn advance(&mut self, _: &[f64; 3], _: usize) -> Result<[f64; 3], Never> {
                Ok([f64::NAN, 0.0, 0.0])
            }
        }
        let e = trim(
            &mut Nan,
            [0.0; 3],
            targets(),
            TrimOptions::default(),
            &mut |_| {},
        )
        .unwrap_err();
        assert!(matches!(e, TrimError::NonFinite { rev: 2, .. }), "{e}");
    }

    #[test]
    fn bad_options_are_refused() {
        let o = TrimOptions {
            relaxation: 1.5,
            ..Default::default()
        };
        assert!(o.validate().unwrap_err().contains("relaxation"));
    }
}
