//! The plant folder: an identified LTI model between the 6 HHC inputs and the 6 N/rev hub-load
//! harmonics, as `hhc identify` writes it and `hhc design` / `hhc control` read it.
//!
//! ```text
//! DIR/plant.toml        metadata (this module's [`PlantMeta`])
//! DIR/full/{a,b,c,d}.mtx     the full identified model (Matrix Market, dense)
//! DIR/reduced/{a,b,c,d}.mtx  the balanced-reduced model used for design
//! DIR/quasi_static_gain.mtx  optional: the measured quasi-static gain T (6 x 6, N or N m per
//!                            rad), the experiment's last-revolution responses over the step
//!                            amplitudes; the T-matrix controller starts from it
//! ```
//!
//! Both models share the time base of `plant.toml`: continuous when `dt_s = 0`, discrete with
//! sample time `dt_s` (s) otherwise. Inputs in rad, outputs in N and N m, docs/architecture.md
//! order. The baseline `y0` is the uncontrolled N/rev harmonic vector of the trimmed rotor (the
//! disturbance the controller cancels); `y_max` and `u_max_rad` are the normalizations of the
//! LQG weights (thesis eqs. 3.10-3.11).

use crate::control::StateSpace;
use crate::error::InputError;
use crate::io::mtx::{read_mtx, write_dense};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// `plant.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantMeta {
    /// Sample time of the models (s); 0 for continuous-time models.
    pub dt_s: f64,
    /// Rotor speed the plant was identified at (rad/s); fixes the N/rev frequency.
    pub omega_rad_s: f64,
    /// Number of blades N.
    pub blades: usize,
    /// Uncontrolled N/rev harmonics `y0` (N, N m), docs/architecture.md output order.
    pub baseline_y: [f64; 6],
    /// Output normalization of Q (eq. 3.10): the largest |y_i| seen in identification (N, N m).
    pub y_max: [f64; 6],
    /// Input normalization of R (eq. 3.11): the step amplitude or largest |u_i| used (rad).
    pub u_max_rad: [f64; 6],
    /// Free-text provenance (model, condition, method).
    #[serde(default)]
    pub source: String,
}

/// File name of the optional measured quasi-static gain in a plant folder.
pub const QUASI_STATIC_FILE: &str = "quasi_static_gain.mtx";

/// A plant folder in memory.
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    /// Metadata.
    pub meta: PlantMeta,
    /// Full identified model.
    pub full: StateSpace,
    /// Reduced model (used for the LQG design and the GA).
    pub reduced: StateSpace,
    /// Measured quasi-static gain `T` (6 x 6; `StepData::quasi_static_gain`), when the
    /// identification data gave one.
    pub quasi_static: Option<DMatrix<f64>>,
}

fn dt_of(meta: &PlantMeta) -> Option<f64> {
    (meta.dt_s > 0.0).then_some(meta.dt_s)
}

impl PlantMeta {
    /// Check the values (finite, positive where required).
    pub fn validate(&self, label: &str) -> Result<(), InputError> {
        let bad = |f: &str, m: String| Err(InputError(format!("{label}: {f}: {m}")));
        if !(self.dt_s.is_finite() && self.dt_s >= 0.0) {
            return bad("dt_s", format!("{} must be finite and >= 0", self.dt_s));
        }
        if !(self.omega_rad_s.is_finite() && self.omega_rad_s > 0.0) {
            return bad("omega_rad_s", format!("{} must be > 0", self.omega_rad_s));
        }
        if self.blades < 2 {
            return bad("blades", format!("{} must be >= 2", self.blades));
        }
        for (f, v) in [("baseline_y", &self.baseline_y)] {
            if v.iter().any(|x| !x.is_finite()) {
                return bad(f, "entries must be finite".into());
            }
        }
        for (f, v) in [("y_max", &self.y_max), ("u_max_rad", &self.u_max_rad)] {
            if v.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
                return bad(f, format!("entries must be finite and > 0, got {v:?}"));
            }
        }
        Ok(())
    }
}

fn read_model(dir: &Path, dt: Option<f64>) -> Result<StateSpace, InputError> {
    let mut m: Vec<DMatrix<f64>> = Vec::with_capacity(4);
    for name in ["a", "b", "c", "d"] {
        let p = dir.join(format!("{name}.mtx"));
        if !p.is_file() {
            return Err(InputError(format!(
                "{}: missing (a plant folder needs a.mtx, b.mtx, c.mtx, d.mtx)",
                p.display()
            )));
        }
        m.push(read_mtx(&p)?.to_dense());
    }
    let d = m.pop().unwrap_or_default();
    let c = m.pop().unwrap_or_default();
    let b = m.pop().unwrap_or_default();
    let a = m.pop().unwrap_or_default();
    let sys = StateSpace::new(a, b, c, d, dt)
        .map_err(|e| InputError(format!("{}: {e}", dir.display())))?;
    if sys.ninputs() != 6 || sys.noutputs() != 6 {
        return Err(InputError(format!(
            "{}: the model has {} inputs and {} outputs; an HHC plant has 6 and 6",
            dir.display(),
            sys.ninputs(),
            sys.noutputs()
        )));
    }
    Ok(sys)
}

impl Plant {
    /// The sample time of the design (s): the reduced model's, or one rotor revolution when it
    /// has none (the N/rev harmonics are measured once per revolution).
    pub fn sample_time_s(&self) -> f64 {
        self.reduced
            .dt
            .unwrap_or(2.0 * std::f64::consts::PI / self.meta.omega_rad_s)
    }

    /// Read a plant folder (errors name the file and the problem).
    pub fn read(dir: &Path) -> Result<Self, InputError> {
        let meta_path = dir.join("plant.toml");
        if !meta_path.is_file() {
            return Err(InputError(format!(
                "{}: missing (is {} a plant folder written by `hhc identify`?)",
                meta_path.display(),
                dir.display()
            )));
        }
        let meta: PlantMeta = crate::model::read_toml(&meta_path)?;
        meta.validate(&meta_path.display().to_string())?;
        let dt = dt_of(&meta);
        let full = read_model(&dir.join("full"), dt)?;
        let reduced = read_model(&dir.join("reduced"), dt)?;
        let qs_path = dir.join(QUASI_STATIC_FILE);
        let quasi_static = if qs_path.is_file() {
            let t = read_mtx(&qs_path)?.to_dense();
            if t.nrows() != 6 || t.ncols() != 6 || t.iter().any(|v| !v.is_finite()) {
                return Err(InputError(format!(
                    "{}: a {} x {} matrix (or non-finite entries); the quasi-static gain is 6 x 6 and finite",
                    qs_path.display(),
                    t.nrows(),
                    t.ncols()
                )));
            }
            Some(t)
        } else {
            None
        };
        Ok(Self {
            meta,
            full,
            reduced,
            quasi_static,
        })
    }

    /// Write the folder (each file written atomically).
    pub fn write(&self, dir: &Path) -> anyhow::Result<()> {
        for (sub, sys) in [("full", &self.full), ("reduced", &self.reduced)] {
            let d = dir.join(sub);
            std::fs::create_dir_all(&d)?;
            for (name, m) in [("a", &sys.a), ("b", &sys.b), ("c", &sys.c), ("d", &sys.d)] {
                write_dense(
                    &d.join(format!("{name}.mtx")),
                    m,
                    &format!("hhc plant {sub} {name}"),
                )?;
            }
        }
        if let Some(t) = &self.quasi_static {
            write_dense(
                &dir.join(QUASI_STATIC_FILE),
                t,
                "hhc plant quasi-static gain T (N or N m per rad): last-revolution step responses / amplitude",
            )?;
        }
        let text = toml::to_string(&self.meta)?;
        crate::io::write_atomic(dir.join("plant.toml"), |w| {
            w.write_all(text.as_bytes())?;
            Ok(())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn meta() -> PlantMeta {
        PlantMeta {
            dt_s: 0.0,
            omega_rad_s: 27.0,
            blades: 4,
            baseline_y: [1.0, -2.0, 3.0, 4.0, 5.0, 6.0],
            y_max: [1.0; 6],
            u_max_rad: [0.01; 6],
            source: "test".into(),
        }
    }

    #[test]
    fn plant_folder_round_trip_is_exact() {
        let sys = crate::control::verify::random_stable(3, 6, 6, 7);
        let plant = Plant {
            meta: meta(),
            full: sys.clone(),
            reduced: sys,
            quasi_static: Some(DMatrix::from_fn(6, 6, |i, j| {
                (i as f64 + 1.0) * 1e4 - j as f64 * 1.5e-3
            })),
        };
        let dir = std::env::temp_dir().join(format!("hhc_plant_rt_{}", std::process::id()));
        plant.write(&dir).unwrap();
        let back = Plant::read(&dir).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!(back, plant);
    }

    #[test]
    fn missing_matrix_names_the_file() {
        let sys = crate::control::verify::random_stable(2, 6, 6, 3);
        let plant = Plant {
            meta: meta(),
            full: sys.clone(),
            reduced: sys,
            quasi_static: None,
        };
        let dir = std::env::temp_dir().join(format!("hhc_plant_miss_{}", std::process::id()));
        plant.write(&dir).unwrap();
        std::fs::remove_file(dir.join("reduced").join("c.mtx")).unwrap();
        let err = Plant::read(&dir).unwrap_err().to_string();
        let _ = std::fs::remove_dir_all(&dir);
        assert!(err.contains("c.mtx") && err.contains("missing"), "{err}");
    }
}
