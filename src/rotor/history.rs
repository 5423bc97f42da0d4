//! Time histories of the coupled rotor under commanded servo strokes (`hhc rotor run` and the
//! sweep kind `rotor-run`): settle at the starting strokes, then march revolution after
//! revolution with the strokes `u0 + du(t)`, `du` a time table interpolated linearly between its
//! rows and held after the last (the HHC chain's inputs are such tables).

use super::aeroelastic::{AeroelasticOptions, AeroelasticRotor};
use super::run::Revolution;
use super::study::{flight_of, StudyError};
use crate::error::InputError;
use crate::io::write_atomic;
use crate::model::condition::Condition;
use crate::model::rotor::RotorModel;
use std::path::Path;

/// Largest servo increment a command table may ask for (m).
pub const MAX_INCREMENT_M: f64 = 0.1;

/// A servo command: rows `(t_s, [du_f, du_l, du_a] m)`, `t_s` increasing, added to the starting
/// strokes.
#[derive(Debug, Clone, PartialEq)]
pub struct ServoTable {
    rows: Vec<(f64, [f64; 3])>,
}

impl ServoTable {
    /// A table from rows (at least one, `t_s` strictly increasing, finite increments within
    /// [`MAX_INCREMENT_M`]); `label` names the source in errors.
    pub fn new(rows: Vec<(f64, [f64; 3])>, label: &str) -> Result<Self, InputError> {
        if rows.is_empty() || rows.windows(2).any(|w| w[1].0 <= w[0].0) {
            return Err(InputError(format!(
                "{label}: needs at least one row, t_s increasing"
            )));
        }
        if let Some(r) = rows.iter().find(|r| {
            !r.0.is_finite()
                || r.1
                    .iter()
                    .any(|v| !v.is_finite() || v.abs() > MAX_INCREMENT_M)
        }) {
            return Err(InputError(format!(
                "{label}: servo increment {:?} m at t = {} s: must be finite and within {MAX_INCREMENT_M} m",
                r.1, r.0
            )));
        }
        Ok(Self { rows })
    }

    /// Read a CSV `t_s,servo_f_m,servo_l_m,servo_a_m` (increments, m).
    pub fn read(p: &Path) -> Result<Self, InputError> {
        let t = crate::io::read_csv_numeric(p, &["t_s", "servo_f_m", "servo_l_m", "servo_a_m"])?;
        let rows = (0..t.rows())
            .map(|i| {
                (
                    t.columns[0][i],
                    [t.columns[1][i], t.columns[2][i], t.columns[3][i]],
                )
            })
            .collect();
        Self::new(rows, &p.display().to_string())
    }

    /// The increment at time `t` (s since the start of the recorded march).
    pub fn at(&self, t: f64) -> [f64; 3] {
        let rows = &self.rows;
        let n = rows.len();
        if t <= rows[0].0 {
            return rows[0].1;
        }
        if t >= rows[n - 1].0 {
            return rows[n - 1].1;
        }
        let k = rows.partition_point(|r| r.0 <= t) - 1;
        let f = (t - rows[k].0) / (rows[k + 1].0 - rows[k].0);
        [0, 1, 2].map(|j| rows[k].1[j] + f * (rows[k + 1].1[j] - rows[k].1[j]))
    }
}

/// Progress of a run: `(phase, revolution, of, mean thrust N)` after each revolution, the
/// phase `"settle"` (no thrust) or `"run"`.
pub type Progress<'a> = dyn FnMut(&str, usize, usize, Option<f64>) + 'a;

/// What a run asks for.
#[derive(Debug, Clone)]
pub struct RunSpec<'a> {
    /// Starting (trimmed or cold-start) servo strokes (m).
    pub u0_m: [f64; 3],
    /// Azimuth step (deg).
    pub dpsi_deg: f64,
    /// Revolutions marched at `u0_m` before recording (after one revolution that ramps the
    /// cyclic on from the collective alone).
    pub settle_revs: usize,
    /// Revolutions recorded.
    pub revs: usize,
    /// Servo increments over the recorded march (none: held at `u0_m`).
    pub command: Option<&'a ServoTable>,
    /// Where a free wake's Biot-Savart sums run.
    pub backend: crate::compute::Backend,
    /// With the free wake: write its geometry after every recorded revolution as
    /// `wake_rev_NNN.vtp` (ParaView; `aero::wake::output::write_vtp`) into this folder.
    pub wake_vtp: Option<&'a std::path::Path>,
}

impl RunSpec<'_> {
    /// Check the step and the revolution counts (revs in 1..=400, settle_revs <= 100).
    pub fn validate(&self) -> Result<(), InputError> {
        AeroelasticOptions {
            dpsi_deg: self.dpsi_deg,
            ..Default::default()
        }
        .validate()?;
        if !(1..=400).contains(&self.revs) || self.settle_revs > 100 {
            return Err(InputError(format!(
                "revs = {} must be in 1..=400 and settle_revs = {} at most 100",
                self.revs, self.settle_revs
            )));
        }
        Ok(())
    }
}

/// A recorded run.
#[derive(Debug, Clone)]
pub struct RunHistory {
    /// Every recorded step.
    pub steps: Revolution,
    /// Time of the first recorded step's start (s, the model's clock).
    pub t_start_s: f64,
    /// Steps per revolution.
    pub steps_per_rev: usize,
}

/// The coupled rotor `m` in condition `c` started at the strokes `u0` (m): built at their
/// collective alone, the cyclic ramped on over one revolution (half cosine). Started cold with
/// the trimmed cyclic (2 deg at c8513) the first step's Newton iterations diverge.
pub fn start_at_strokes(
    m: &RotorModel,
    c: &Condition,
    u0: [f64; 3],
    aopts: AeroelasticOptions,
) -> Result<AeroelasticRotor, StudyError> {
    let kin = super::SwashplateKinematics::from_model(m)
        .map_err(super::aeroelastic::AeroelasticError::from)?;
    let [theta0, _, _] = kin.controls(u0);
    let u_start = kin.servo_strokes([theta0, 0.0, 0.0]);
    let mut r = AeroelasticRotor::new(m, &flight_of(m, c), u_start, aopts)?;
    let n = r.steps_per_rev();
    r.revolution(&mut |i| {
        let w = 0.5 * (1.0 - (std::f64::consts::PI * (i + 1) as f64 / n as f64).cos());
        [0, 1, 2].map(|j| u_start[j] + w * (u0[j] - u_start[j]))
    })?;
    Ok(r)
}

/// March the rotor `m` in condition `c` as `spec` asks, reporting each revolution to
/// `progress`.
pub fn run_rotor(
    m: &RotorModel,
    c: &Condition,
    spec: &RunSpec,
    progress: &mut Progress<'_>,
) -> Result<RunHistory, StudyError> {
    let u0 = spec.u0_m;
    let aopts = AeroelasticOptions {
        dpsi_deg: spec.dpsi_deg,
        backend: spec.backend,
        ..Default::default()
    };
    let mut r = start_at_strokes(m, c, u0, aopts)?;
    progress("ramp", 1, 1, None);
    for k in 0..spec.settle_revs {
        r.revolution(&mut |_| u0)?;
        progress("settle", k + 1, spec.settle_revs, None);
    }
    let t_start = r.t_s();
    let dt = r.dt_s();
    let mut steps = Vec::new();
    for k in 0..spec.revs {
        let t_rev = r.t_s();
        let rev = r.revolution(&mut |i| {
            let t = t_rev + (i + 1) as f64 * dt - t_start;
            let d = spec.command.map_or([0.0; 3], |c| c.at(t));
            [0, 1, 2].map(|j| u0[j] + d[j])
        })?;
        progress("run", k + 1, spec.revs, Some(rev.mean_hub()[2]));
        steps.extend(rev.steps);
        if let (Some(dir), Some(w)) = (spec.wake_vtp, r.free_wake()) {
            let p = dir.join(format!("wake_rev_{:03}.vtp", k + 1));
            crate::aero::wake::output::write_vtp(w, &p)
                .map_err(|e| StudyError::Output(format!("{}: {e:#}", p.display())))?;
        }
    }
    Ok(RunHistory {
        steps: Revolution { steps },
        t_start_s: t_start,
        steps_per_rev: r.steps_per_rev(),
    })
}

impl RunHistory {
    /// The last recorded revolution.
    pub fn last_revolution(&self) -> Revolution {
        let s = &self.steps.steps;
        Revolution {
            steps: s[s.len().saturating_sub(self.steps_per_rev)..].to_vec(),
        }
    }

    /// Write `history.csv`: time from the start of the recording (s), azimuth, hub loads, servo
    /// strokes and blade 1's pitch, flap and lag angles.
    pub fn write_history(&self, path: &Path) -> anyhow::Result<()> {
        write_atomic(path, |w| {
            writeln!(
                w,
                "t_s,psi_deg,fx_n,fy_n,fz_n,mx_nm,my_nm,mz_nm,servo_f_m,servo_l_m,servo_a_m,pitch1_deg,flap1_deg,lag1_deg"
            )?;
            for s in &self.steps.steps {
                let mut v = vec![s.t_s - self.t_start_s, s.psi_deg];
                v.extend(s.hub);
                v.extend(s.servo_m);
                v.extend(s.blade1_pitch_flap_lag_rad.map(f64::to_degrees));
                let cells: Vec<String> = v.iter().map(|x| format!("{x:.9e}")).collect();
                writeln!(w, "{}", cells.join(","))?;
            }
            Ok(())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Linear between rows, held outside; bad tables are input errors naming the source.
    #[test]
    fn servo_table_interpolates_and_checks() {
        let t = ServoTable::new(
            vec![(0.0, [0.0, 0.0, 0.0]), (1.0, [0.01, -0.02, 0.0])],
            "cmd.csv",
        )
        .unwrap();
        assert_eq!(t.at(-1.0), [0.0; 3]);
        assert_eq!(t.at(2.0), [0.01, -0.02, 0.0]);
        let mid = t.at(0.25);
        assert!((mid[0] - 0.0025).abs() < 1e-15 && (mid[1] + 0.005).abs() < 1e-15);
        let e = ServoTable::new(vec![(1.0, [0.0; 3]), (1.0, [0.0; 3])], "cmd.csv").unwrap_err();
        assert!(
            e.0.contains("cmd.csv") && e.0.contains("increasing"),
            "{}",
            e.0
        );
        let e = ServoTable::new(vec![(0.0, [0.2, 0.0, 0.0])], "cmd.csv").unwrap_err();
        assert!(e.0.contains("0.1 m"), "{}", e.0);
        assert!(ServoTable::new(vec![(0.0, [f64::NAN, 0.0, 0.0])], "c").is_err());
    }
}
