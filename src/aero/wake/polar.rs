//! Section aerodynamics seen by the wake's lifting line: the [`SectionPolar`] trait, the aero
//! module's C81 airfoil tables ([`TablePolar`], the default, `[wake] polar = "table"`) and a
//! linear thin-airfoil polar ([`LinearPolar`], `polar = "linear"`).
//!
//! [`TablePolar`] looks up c_l, c_d (and c_m) by bilinear interpolation in the static table of
//! the airfoil that [`RotorModel::section_at`] names at r/R (built-in NACA0012, SC1095, SC1094R8
//! or a C81 file, resolved like `hhc aero rotor` does), at (alpha, Mach) exactly as
//! [`AirfoilTable::coeffs`] does: alpha wrapped into [-180, 180) deg, so reverse flow (|alpha| >
//! 90 deg) reads the table's reverse-flow rows; Mach clamped to the table's range.

use crate::aero::airfoil::{AirfoilTable, Coeffs};
use crate::aero::blade::SpanAirfoils;
use crate::aero::AeroError;
use crate::model::rotor::RotorModel;

/// Lift and drag coefficients of a blade section.
pub trait SectionPolar: Send + Sync {
    /// Lift coefficient at angle of attack `alpha_rad` and Mach number `mach` for the section at
    /// `r_over_r`.
    fn cl(&self, r_over_r: f64, alpha_rad: f64, mach: f64) -> f64;
    /// Drag coefficient.
    fn cd(&self, r_over_r: f64, alpha_rad: f64, mach: f64) -> f64;
    /// Lift and drag in one call (one table lookup for [`TablePolar`]).
    fn cl_cd(&self, r_over_r: f64, alpha_rad: f64, mach: f64) -> (f64, f64) {
        (
            self.cl(r_over_r, alpha_rad, mach),
            self.cd(r_over_r, alpha_rad, mach),
        )
    }
    /// Quarter-chord pitching-moment coefficient (nose up); 0 unless the polar knows it (thin
    /// symmetric airfoil).
    fn cm(&self, _r_over_r: f64, _alpha_rad: f64, _mach: f64) -> f64 {
        0.0
    }
}

/// The aero module's airfoil tables along the span, by the rotor model's sections.
#[derive(Debug, Clone)]
pub struct TablePolar {
    airfoils: SpanAirfoils,
}

impl TablePolar {
    /// Tables of the airfoils named by `m.section`; `resolve` maps a name to its table (e.g.
    /// [`crate::aero::c81::by_name`]).
    pub fn from_model(
        m: &RotorModel,
        resolve: &dyn Fn(&str) -> Result<AirfoilTable, AeroError>,
    ) -> Result<Self, AeroError> {
        Ok(Self {
            airfoils: SpanAirfoils::from_model(m, resolve)?,
        })
    }

    /// The table at r/R: the airfoil of the nearest station at or inboard of r/R, as
    /// [`RotorModel::section_at`] chooses it.
    pub fn table_at(&self, r_over_r: f64) -> &AirfoilTable {
        self.airfoils.at(r_over_r)
    }

    /// Names of the distinct airfoils.
    pub fn names(&self) -> Vec<&str> {
        self.airfoils
            .tables()
            .iter()
            .map(|(n, _)| n.as_str())
            .collect()
    }

    /// Coefficients at r/R; a non-finite alpha or Mach gives NaN (the wake then stops with a
    /// non-finite-velocity error instead of using garbage).
    pub fn coeffs(&self, r_over_r: f64, alpha_rad: f64, mach: f64) -> Coeffs {
        self.table_at(r_over_r)
            .coeffs(alpha_rad, mach.max(0.0))
            .unwrap_or(Coeffs {
                cl: f64::NAN,
                cd: f64::NAN,
                cm: f64::NAN,
            })
    }
}

impl SectionPolar for TablePolar {
    fn cl(&self, r: f64, alpha_rad: f64, mach: f64) -> f64 {
        self.coeffs(r, alpha_rad, mach).cl
    }
    fn cd(&self, r: f64, alpha_rad: f64, mach: f64) -> f64 {
        self.coeffs(r, alpha_rad, mach).cd
    }
    fn cl_cd(&self, r: f64, alpha_rad: f64, mach: f64) -> (f64, f64) {
        let c = self.coeffs(r, alpha_rad, mach);
        (c.cl, c.cd)
    }
    fn cm(&self, r: f64, alpha_rad: f64, mach: f64) -> f64 {
        self.coeffs(r, alpha_rad, mach).cm
    }
}

/// Thin-airfoil lift with the Prandtl-Glauert factor, clipped at a stall limit:
/// `c_l = clamp(2 pi alpha / sqrt(1 - M^2), -cl_max, cl_max)` (Mach capped at 0.95), constant
/// profile drag `c_d = cd0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearPolar {
    /// Stall limit |c_l| <= cl_max.
    pub cl_max: f64,
    /// Profile drag coefficient.
    pub cd0: f64,
}

impl LinearPolar {
    /// Lift-curve slope (per rad) at Mach `mach`.
    pub fn slope(mach: f64) -> f64 {
        let m = mach.abs().min(0.95);
        2.0 * std::f64::consts::PI / (1.0 - m * m).sqrt()
    }
}

impl SectionPolar for LinearPolar {
    fn cl(&self, _r: f64, alpha_rad: f64, mach: f64) -> f64 {
        (Self::slope(mach) * alpha_rad).clamp(-self.cl_max, self.cl_max)
    }
    fn cd(&self, _r: f64, _alpha_rad: f64, _mach: f64) -> f64 {
        self.cd0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thin_airfoil_and_stall_clip() {
        let p = LinearPolar {
            cl_max: 1.2,
            cd0: 0.01,
        };
        let a = 2f64.to_radians();
        assert!((p.cl(0.5, a, 0.0) - 2.0 * std::f64::consts::PI * a).abs() < 1e-14);
        // Prandtl-Glauert at M = 0.6: factor 1/0.8.
        assert!((p.cl(0.5, a, 0.6) - 2.0 * std::f64::consts::PI * a / 0.8).abs() < 1e-13);
        assert_eq!(p.cl(0.5, 0.5, 0.0), 1.2);
        assert_eq!(p.cl(0.5, -0.5, 0.0), -1.2);
        assert_eq!(p.cd(0.5, 0.1, 0.3), 0.01);
    }

    /// The table polar picks each station's airfoil as `section_at` does and returns the
    /// table's own numbers, reverse flow included (alpha wrapped: 190 deg reads -170 deg).
    #[test]
    fn table_polar_follows_sections_and_tables() {
        let text = r#"
            blades = 2
            radius_m = 5.0
            root_cutout_m = 1.0
            omega_rad_s = 40.0
            [[section]]
            r_over_r = 0.2
            chord_m = 0.4
            airfoil = "SC1095"
            [[section]]
            r_over_r = 0.6
            chord_m = 0.4
            airfoil = "NACA0012"
            [[section]]
            r_over_r = 1.0
            chord_m = 0.4
            airfoil = "NACA0012"
        "#;
        let m: RotorModel = crate::model::parse_toml(text, "t").unwrap();
        let p = TablePolar::from_model(&m, &crate::aero::c81::by_name).unwrap();
        assert_eq!(p.names(), vec!["SC1095", "NACA0012"]);
        let sc = crate::aero::c81::by_name("SC1095").unwrap();
        let n12 = crate::aero::c81::by_name("NACA0012").unwrap();
        let cases = [
            (0.3, &sc, "SC1095"),
            (0.59, &sc, "SC1095"),
            (0.6, &n12, "NACA0012"),
            (0.9, &n12, "NACA0012"),
            (1.0, &n12, "NACA0012"),
        ];
        for (r, t, name) in cases {
            assert_eq!(m.section_at(r).3, name, "r {r}");
            let c = t.coeffs(0.07, 0.5).unwrap();
            assert_eq!(p.cl_cd(r, 0.07, 0.5), (c.cl, c.cd), "r {r}");
            assert_eq!(p.cm(r, 0.07, 0.5), c.cm);
        }
        let rev = n12.coeffs((-170f64).to_radians(), 0.3).unwrap();
        assert_eq!(p.cl(0.8, 190f64.to_radians(), 0.3), rev.cl);
        assert!(p.cl(0.8, f64::NAN, 0.3).is_nan());
        let bad = TablePolar::from_model(
            &crate::model::parse_toml::<RotorModel>(&text.replace("SC1095", "NOPE"), "t").unwrap(),
            &crate::aero::c81::by_name,
        )
        .unwrap_err();
        assert!(bad.to_string().contains("section[0].airfoil"), "{bad}");
    }
}
