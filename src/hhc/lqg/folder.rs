//! The design folder that `hhc design` writes and `hhc control` reads.
//!
//! ```text
//! DIR/design.toml            this module's [`DesignFile`] (weights, sample time, optimum)
//! DIR/weights.toml           the weights alone ([`Weights`]: alpha, beta)
//! DIR/gains/{k_x,k_d,l}.mtx  regulator state and disturbance gains, Kalman predictor gain
//! DIR/compensator/{a,b,c,d}.mtx   the discrete compensator (input y in N, N m; output u in rad)
//! ```

use super::{Compensator, LqgDesign, NoiseOptions, Weights};
use crate::error::InputError;
use crate::io::mtx::{read_mtx, write_dense};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// `design.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignFile {
    /// Compensator sample time (s).
    pub sample_time_s: f64,
    /// The weights of the design.
    pub weights: Weights,
    /// Kalman filter noise model.
    pub noise: NoiseOptions,
    /// Static optimum of the HHC inputs (rad), docs/architecture.md input order.
    pub u_opt_rad: [f64; 6],
    /// Predicted residual harmonics at the optimum (N, N m).
    pub y_opt: [f64; 6],
    /// Exact steady-state fitness of the design (dimensionless).
    pub fitness: f64,
    /// Normalized residual vibration at steady state (dimensionless).
    pub residual: f64,
    /// Largest HHC amplitude at steady state (deg).
    pub max_amp_deg: f64,
    /// The plant folder the design was made for.
    pub plant: String,
    /// Free text: how the weights were found (GA settings, backend).
    #[serde(default)]
    pub source: String,
}

/// Write the folder (each file atomically).
pub fn write_design(dir: &Path, meta: &DesignFile, design: &LqgDesign) -> anyhow::Result<()> {
    let gains = dir.join("gains");
    let comp = dir.join("compensator");
    std::fs::create_dir_all(&gains)?;
    std::fs::create_dir_all(&comp)?;
    for (name, m) in [("k_x", &design.k_x), ("k_d", &design.k_d), ("l", &design.l)] {
        write_dense(
            &gains.join(format!("{name}.mtx")),
            m,
            &format!("hhc design {name}"),
        )?;
    }
    let c = &design.compensator;
    for (name, m) in [("a", &c.a), ("b", &c.b), ("c", &c.c), ("d", &c.d)] {
        write_dense(
            &comp.join(format!("{name}.mtx")),
            m,
            &format!("hhc compensator {name}"),
        )?;
    }
    let w = toml::to_string(&design.weights)?;
    crate::io::write_atomic(dir.join("weights.toml"), |f| {
        f.write_all(w.as_bytes())?;
        Ok(())
    })?;
    let text = toml::to_string(meta)?;
    crate::io::write_atomic(dir.join("design.toml"), |f| {
        f.write_all(text.as_bytes())?;
        Ok(())
    })
}

/// Read a design folder: its metadata and the compensator (state zero).
pub fn read_design(dir: &Path) -> Result<(DesignFile, Compensator), InputError> {
    let path = dir.join("design.toml");
    if !path.is_file() {
        return Err(InputError(format!(
            "{}: missing (is {} a folder written by `hhc design`?)",
            path.display(),
            dir.display()
        )));
    }
    let meta: DesignFile = crate::model::read_toml(&path)?;
    meta.weights.validate(&path.display().to_string())?;
    let mut m = Vec::new();
    for name in ["a", "b", "c", "d"] {
        let p = dir.join("compensator").join(format!("{name}.mtx"));
        if !p.is_file() {
            return Err(InputError(format!("{}: missing", p.display())));
        }
        m.push(read_mtx(&p)?.to_dense());
    }
    let d = m.pop().unwrap_or_default();
    let c = m.pop().unwrap_or_default();
    let b = m.pop().unwrap_or_default();
    let a = m.pop().unwrap_or_default();
    let comp = Compensator::new(a, b, c, d, meta.sample_time_s)
        .map_err(|e| InputError(format!("{}: compensator: {e}", dir.display())))?;
    Ok((meta, comp))
}
