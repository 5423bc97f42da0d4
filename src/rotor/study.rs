//! The rotor studies behind `hhc rotor trim` and `hhc rotor run` (and the sweep kinds `trim`
//! and `rotor-run`): build the coupled rotor for a flight condition, trim it with the autopilot
//! from a cold start, march with commanded servo strokes, and write the results.
//!
//! Cold start: the collective from blade-element momentum theory for the thrust target,
//! `theta_75 = 6 C_T / (sigma a) + (3/2) lambda` with `lambda = sqrt(C_T / 2)` in hover and
//! Glauert's inflow in forward flight (Johnson, *Rotorcraft Aeromechanics*, eq. 5.x), `a = 5.73`
//! per rad, no cyclic; the servo strokes from the swashplate kinematics.

use super::aeroelastic::{AeroelasticError, AeroelasticOptions, AeroelasticRotor};
use super::harmonics::revolution_harmonics;
use super::run::{Revolution, StepRecord, CN_STATIONS, MOMENT_STATIONS};
use super::trim::{trim, TrimError, TrimOptions, TrimPlant, TrimRecord, TrimResult, TrimTargets};
use crate::aero::inflow::glauert_inflow;
use crate::io::write_atomic;
use crate::model::condition::Condition;
use crate::model::rotor::{Flight, RotorModel};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::path::Path;

/// The flight state of a condition for a rotor.
pub fn flight_of(m: &RotorModel, c: &Condition) -> Flight {
    Flight {
        speed_m_s: c.speed(m.tip_speed_m_s()),
        shaft_angle_deg: c.shaft_angle_deg,
        climb_rate_m_s: c.climb_rate_m_s,
    }
}

/// Trim targets of a condition for a rotor.
pub fn targets_of(m: &RotorModel, c: &Condition) -> TrimTargets {
    let area = PI * m.radius_m * m.radius_m;
    TrimTargets {
        thrust_n: c.thrust_target(
            m.atmosphere.density_kg_m3,
            area,
            m.tip_speed_m_s(),
            m.solidity(),
        ),
        mx_nm: c.target.mx_nm,
        my_nm: c.target.my_nm,
        radius_m: m.radius_m,
    }
}

/// Cold-start servo strokes (m) for the thrust target (module docs).
pub fn cold_start_servo(m: &RotorModel, c: &Condition) -> Result<[f64; 3], AeroelasticError> {
    let kin = super::SwashplateKinematics::from_model(m)?;
    let t = targets_of(m, c);
    let vt = m.tip_speed_m_s();
    let area = PI * m.radius_m * m.radius_m;
    let ct = t.thrust_n / (m.atmosphere.density_kg_m3 * area * vt * vt);
    let f = flight_of(m, c);
    let v = f.freestream_h();
    let mu = v[0].hypot(v[1]) / vt;
    let lambda = glauert_inflow(ct, mu, -v[2] / vt)?;
    let theta75 = 6.0 * ct / (m.solidity() * 5.73) + 1.5 * lambda;
    let (_, twist75, _, _) = m.section_at(0.75);
    Ok(kin.servo_strokes([theta75 - twist75, 0.0, 0.0]))
}

/// A trimmed rotor: the coupled model in its trimmed state, the autopilot's result and the
/// revolution after trim.
pub struct Trimmed {
    /// The model, marched to the end of `revolution`.
    pub rotor: AeroelasticRotor,
    /// Autopilot result.
    pub trim: TrimResult,
    /// One revolution at the trimmed strokes after convergence.
    pub revolution: Revolution,
    /// Trim targets.
    pub targets: TrimTargets,
}

/// Errors of a rotor study.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The coupled model failed.
    #[error(transparent)]
    Model(#[from] AeroelasticError),
    /// The trim failed.
    #[error(transparent)]
    Trim(#[from] TrimError<AeroelasticError>),
    /// An output written during the march failed.
    #[error("cannot write {0}")]
    Output(String),
}

/// Revolutions marched at the cold-start strokes before the autopilot starts (counted in the
/// trim's revolutions).
pub const SETTLE_REVS: usize = 3;

/// The autopilot options for a trim allowed `max_revs` revolutions in all (the
/// [`SETTLE_REVS`] settling revolutions included); `max_revs` must be in
/// `SETTLE_REVS + 5..=400`.
pub fn trim_options(max_revs: usize) -> Result<TrimOptions, crate::error::InputError> {
    let first = SETTLE_REVS + 5;
    if !(first..=400).contains(&max_revs) {
        return Err(crate::error::InputError(format!(
            "max_revs = {max_revs} must be in {first}..=400 (the first {SETTLE_REVS} settle at the cold-start strokes)"
        )));
    }
    Ok(TrimOptions {
        max_revs: max_revs - SETTLE_REVS,
        ..Default::default()
    })
}

/// Build the coupled rotor for `c` and trim it from a cold start.
pub fn trim_rotor(
    m: &RotorModel,
    c: &Condition,
    aopts: AeroelasticOptions,
    topts: TrimOptions,
    progress: &mut dyn FnMut(&TrimRecord),
) -> Result<Trimmed, StudyError> {
    let u0 = cold_start_servo(m, c)?;
    let mut rotor = AeroelasticRotor::new(m, &flight_of(m, c), u0, aopts)?;
    let targets = targets_of(m, c);
    // the loads ramp on over the first revolution; let the inflow and the lag motion settle
    // before the autopilot measures anything
    rotor.advance(&u0, SETTLE_REVS)?;
    let mut result = trim(&mut rotor, u0, targets, topts, progress)?;
    result.revs += SETTLE_REVS;
    let u = result.u_m;
    let revolution = rotor.revolution(&mut |_| u)?;
    Ok(Trimmed {
        rotor,
        trim: result,
        revolution,
        targets,
    })
}

/// The restart file `trim.toml`: what `hhc rotor run --from DIR` needs to rebuild the trimmed
/// rotor (the model and condition it names, the step and the trimmed strokes; the run settles
/// the structure again at those strokes).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrimState {
    /// Rotor model (embedded name or file path).
    pub model: String,
    /// Flight condition (embedded name or file path).
    pub condition: String,
    /// Azimuth step (deg).
    pub dpsi_deg: f64,
    /// Trimmed servo strokes F, L, A (m).
    pub servo_m: [f64; 3],
    /// Equivalent theta0, theta1c, theta1s (deg).
    pub controls_deg: [f64; 3],
    /// Revolutions the trim took.
    pub revs: usize,
}

fn csv(dir: &Path, name: &str, header: &str, rows: &[Vec<f64>]) -> anyhow::Result<()> {
    write_atomic(dir.join(name), |w| {
        writeln!(w, "{header}")?;
        for r in rows {
            let cells: Vec<String> = r.iter().map(|v| format!("{v:.9e}")).collect();
            writeln!(w, "{}", cells.join(","))?;
        }
        Ok(())
    })
}

/// Write `hub_loads.csv`, `hub_harmonics.csv` and `blade_loads.csv` of a revolution (the plots
/// are `crate::report::rotor`'s).
pub fn write_revolution(dir: &Path, rev: &Revolution, blades: usize) -> anyhow::Result<()> {
    let hub: Vec<Vec<f64>> = rev
        .steps
        .iter()
        .map(|s| {
            let mut v = vec![s.psi_deg];
            v.extend(s.hub);
            v
        })
        .collect();
    csv(
        dir,
        "hub_loads.csv",
        "psi_deg,fx_n,fy_n,fz_n,mx_nm,my_nm,mz_nm",
        &hub,
    )?;
    let names = ["fx", "fy", "fz", "mx", "my", "mz"];
    let n_max = (3 * blades).min(rev.steps.len() / 2 - 1);
    write_atomic(dir.join("hub_harmonics.csv"), |w| {
        writeln!(w, "component,harmonic,cos,sin,amplitude")?;
        for (c, name) in names.iter().enumerate() {
            for (n, a, b) in rev.hub_harmonics(c, n_max) {
                writeln!(w, "{name},{n},{a:.9e},{b:.9e},{:.9e}", a.hypot(b))?;
            }
        }
        Ok(())
    })?;
    let header = blade_header();
    let rows: Vec<Vec<f64>> = rev.steps.iter().map(blade_row).collect();
    csv(dir, "blade_loads.csv", &header, &rows)?;
    write_airloads(dir, rev)
}

/// Harmonics kept out of the airloads' high-pass part (`airloads.csv`'s `m2cn_hp`): 0..=10/rev,
/// the BVI practice of the HART II and UH-60A airloads comparisons.
pub const AIRLOADS_LOW_HARMONICS: usize = 10;

/// `airloads.csv` (`psi_deg,r_over_r,m2cn,m2cn_hp`, blade 1, every step and aerodynamic station;
/// `m2cn_hp` the part above 10/rev) of the revolution `rev`.
fn write_airloads(dir: &Path, rev: &Revolution) -> anyhow::Result<()> {
    let (r, v, hp) = rev.airloads(AIRLOADS_LOW_HARMONICS);
    let mut rows = Vec::with_capacity(v.len() * r.len());
    for (k, s) in rev.steps.iter().enumerate() {
        for (j, x) in r.iter().enumerate() {
            rows.push(vec![s.psi_deg, *x, v[k][j], hp[k][j]]);
        }
    }
    csv(dir, "airloads.csv", "psi_deg,r_over_r,m2cn,m2cn_hp", &rows)?;
    write_miss_distance(dir, rev)
}

/// `miss_distance.csv` (`psi_deg,blade,miss_over_c,r_over_r,wake_age_deg,vortex_blade`, blades
/// and vortices 1-based) of a revolution on the free wake: each blade's closest tip vortex at
/// every step (blade 1's azimuth). Nothing without the free wake.
fn write_miss_distance(dir: &Path, rev: &Revolution) -> anyhow::Result<()> {
    if rev.steps.iter().all(|s| s.tip_vortex_miss.is_empty()) {
        return Ok(());
    }
    let mut rows = Vec::new();
    for s in &rev.steps {
        for (b, m) in s.tip_vortex_miss.iter().enumerate() {
            rows.push(vec![
                s.psi_deg,
                (b + 1) as f64,
                m[0],
                m[1],
                m[2],
                m[3] + 1.0,
            ]);
        }
    }
    csv(
        dir,
        "miss_distance.csv",
        "psi_deg,blade,miss_over_c,r_over_r,wake_age_deg,vortex_blade",
        &rows,
    )
}

fn blade_header() -> String {
    let mut h = vec!["psi_deg".to_string()];
    for x in CN_STATIONS {
        h.push(format!("m2cn_{:03}", (x * 1000.0).round() as usize));
    }
    for x in MOMENT_STATIONS {
        let tag = format!("{:03}", (x * 1000.0).round() as usize);
        h.push(format!("flap_moment_nm_{tag}"));
        h.push(format!("lag_moment_nm_{tag}"));
        h.push(format!("torsion_moment_nm_{tag}"));
    }
    h.extend(
        [
            "pitch_link_n",
            "damper_n",
            "damper_stroke_m",
            "pitch_deg",
            "flap_deg",
            "lag_deg",
        ]
        .map(String::from),
    );
    h.join(",")
}

fn blade_row(s: &StepRecord) -> Vec<f64> {
    let mut v = vec![s.psi_deg];
    v.extend(s.m2cn);
    v.extend(s.moments_nm);
    v.push(s.pitch_link_n.first().copied().unwrap_or(0.0));
    v.extend(s.damper1);
    v.extend(s.blade1_pitch_flap_lag_rad.map(f64::to_degrees));
    v
}

impl TrimState {
    /// The restart state of the trim `t` of rotor `model` in condition `condition` (names or
    /// paths as `hhc rotor run --from` will read them).
    pub fn of(model: &str, condition: &str, dpsi_deg: f64, t: &Trimmed) -> Self {
        let kin = &t.rotor.rotor.kinematics;
        Self {
            model: model.to_string(),
            condition: condition.to_string(),
            dpsi_deg,
            servo_m: t.trim.u_m,
            controls_deg: kin.controls(t.trim.u_m).map(f64::to_degrees),
            revs: t.trim.revs,
        }
    }
}

impl TrimState {
    /// The model and condition to read: a relative name is taken from the trim's folder `dir`
    /// when a file of that name is there (a sweep's `trim` stage writes `rotor.toml` next to
    /// `trim.toml`), else as written (an embedded name, or a path from the current folder).
    pub fn resolved(&self, dir: &Path) -> (String, String) {
        let at = |name: &str| {
            let p = Path::new(name);
            if p.is_relative() && dir.join(p).is_file() {
                dir.join(p).display().to_string()
            } else {
                name.to_string()
            }
        };
        (at(&self.model), at(&self.condition))
    }
}

/// Write a trim's `controls.csv`, `trim_history.csv` and its restart state `trim.toml`.
pub fn write_trim(dir: &Path, t: &Trimmed, state: &TrimState) -> anyhow::Result<()> {
    let text = toml::to_string(state)?;
    write_atomic(dir.join("trim.toml"), |w| {
        w.write_all(text.as_bytes())?;
        Ok(())
    })?;
    let kin = &t.rotor.rotor.kinematics;
    let c = kin.controls(t.trim.u_m).map(f64::to_degrees);
    let u = t.trim.u_m;
    csv(
        dir,
        "controls.csv",
        "servo_f_m,servo_l_m,servo_a_m,theta0_deg,theta1c_deg,theta1s_deg",
        &[vec![u[0], u[1], u[2], c[0], c[1], c[2]]],
    )?;
    write_atomic(dir.join("trim_history.csv"), |w| {
        writeln!(
            w,
            "rev,phase,servo_f_m,servo_l_m,servo_a_m,thrust_n,mx_nm,my_nm,err_thrust_rel,err_mx_rel_tr,err_my_rel_tr"
        )?;
        for r in &t.trim.history {
            writeln!(
                w,
                "{},{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.6e},{:.6e},{:.6e}",
                r.rev,
                r.phase.label(),
                r.u_m[0],
                r.u_m[1],
                r.u_m[2],
                r.y[0],
                r.y[1],
                r.y[2],
                r.error[0],
                r.error[1],
                r.error[2]
            )?;
        }
        Ok(())
    })
}

/// Harmonic amplitude sqrt(c^2 + s^2) of hub component `c` at harmonic `n` of a revolution.
pub fn hub_amplitude(rev: &Revolution, c: usize, n: usize) -> f64 {
    let f: Vec<f64> = rev.steps.iter().map(|s| s.hub[c]).collect();
    let psi0 = rev.steps.first().map_or(0.0, |s| s.psi_deg.to_radians());
    let h = revolution_harmonics(&f, psi0, n);
    h[n].1.hypot(h[n].2)
}
