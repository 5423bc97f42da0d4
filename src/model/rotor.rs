//! Isolated-rotor description (TOML): geometry, blade sections, operating state and flight
//! condition. Used by the blade-element aerodynamics (`hhc aero rotor`), the free-vortex wake
//! (`hhc wake ...`) and, later, the full rotor model. Documented in `docs/rotor_model.md`.
//!
//! Frames (docs/architecture.md): hub non-rotating frame H with x aft (downstream), y starboard, z
//! up along the shaft; rotation counter-clockwise seen from above; blade 1 at azimuth psi = 0
//! points aft; blade k sits at psi + 2 pi (k-1)/N. The free stream relative to the hub, in H, is
//! [`Flight::freestream_h`]: in level flight with the shaft tilted forward (alpha_s < 0) the air
//! moves aft and down through the disk.

use crate::error::InputError;
use serde::Deserialize;

pub use super::wake_options::{
    CoreModel, WakeCirculation, WakeEvaluator, WakeFarMotion, WakeInitial, WakeNumerics,
    WakeOptions, WakePhysics, WakePolar, WakeScheme, WakeSelfInduction, WakeVelocity,
};

/// A whole rotor file.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RotorModel {
    /// Free-text name.
    #[serde(default)]
    pub name: String,
    /// Number of blades (>= 1).
    pub blades: usize,
    /// Rotor radius R (m).
    pub radius_m: f64,
    /// Start of the aerodynamic blade (root cut-out), radius from the rotor centre (m).
    pub root_cutout_m: f64,
    /// Flap (and lag) hinge offset from the rotor centre (m); 0 for a hingeless idealization.
    #[serde(default)]
    pub hinge_offset_m: f64,
    /// Rotor speed Omega (rad/s), > 0.
    pub omega_rad_s: f64,
    /// Blade sections along the span, by increasing r/R; properties vary linearly between them.
    pub section: Vec<Section>,
    /// Air.
    #[serde(default)]
    pub atmosphere: Atmosphere,
    /// Blade pitch control.
    #[serde(default)]
    pub control: Control,
    /// Rigid-blade flapping.
    #[serde(default)]
    pub flapping: Flapping,
    /// Flight condition.
    #[serde(default)]
    pub flight: Flight,
    /// Blade-element aerodynamics options (`hhc aero rotor`); see [`AeroOptions`].
    #[serde(default)]
    pub aero: AeroOptions,
    /// Free-vortex wake options (`[wake]`, optional; documented in `docs/wake.md`).
    #[serde(default)]
    pub wake: WakeOptions,
    /// Elastic blade (`[blade_structure]`); present: the rotor can be built as a multibody
    /// structure ([`crate::model::parts`], `docs/rotor.md`).
    #[serde(default)]
    pub blade_structure: Option<super::parts::BladeStructure>,
    /// Hinges (`[hinges]`).
    #[serde(default)]
    pub hinges: super::parts::Hinges,
    /// Lag damper (`[lag_damper]`); absent: none.
    #[serde(default)]
    pub lag_damper: Option<super::parts::LagDamper>,
    /// Pitch horn and pitch link (`[pitch_link]`).
    #[serde(default)]
    pub pitch_link: super::parts::PitchLink,
    /// Swashplate and scissors (`[swashplate]`).
    #[serde(default)]
    pub swashplate: super::parts::Swashplate,
    /// Servo actuators (`[servos]`).
    #[serde(default)]
    pub servos: super::parts::Servos,
    /// Shaft and hub (`[shaft]`).
    #[serde(default)]
    pub shaft: super::parts::Shaft,
    /// Fuselage super-element under the shaft (`[fuselage]`); absent: the shaft and the
    /// non-rotating controls are on the ground.
    #[serde(default)]
    pub fuselage: Option<super::parts::Fuselage>,
}

/// One spanwise station.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Section {
    /// Radial station r/R (0..1).
    pub r_over_r: f64,
    /// Chord (m), > 0.
    pub chord_m: f64,
    /// Built-in twist (deg), added to the control pitch.
    #[serde(default)]
    pub twist_deg: f64,
    /// Airfoil table name (built-in, e.g. "NACA0012", "SC1095", "SC1094R8") or a C81 file path.
    #[serde(default = "default_airfoil")]
    pub airfoil: String,
    /// Chordwise position of the aerodynamic reference (pitch) axis behind the leading edge, as a
    /// fraction of the chord (0.25 = quarter chord).
    #[serde(default = "default_quarter")]
    pub pitch_axis_over_c: f64,
}

fn default_airfoil() -> String {
    "NACA0012".into()
}
fn default_quarter() -> f64 {
    0.25
}

/// Air properties (ISA sea level by default).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Atmosphere {
    /// Density (kg/m^3).
    #[serde(default = "rho0")]
    pub density_kg_m3: f64,
    /// Speed of sound (m/s).
    #[serde(default = "a0")]
    pub speed_of_sound_m_s: f64,
    /// Kinematic viscosity (m^2/s).
    #[serde(default = "nu0")]
    pub kinematic_viscosity_m2_s: f64,
}

fn rho0() -> f64 {
    1.225
}
fn a0() -> f64 {
    340.294
}
fn nu0() -> f64 {
    1.4607e-5
}

impl Default for Atmosphere {
    fn default() -> Self {
        Self {
            density_kg_m3: rho0(),
            speed_of_sound_m_s: a0(),
            kinematic_viscosity_m2_s: nu0(),
        }
    }
}

/// Blade pitch theta(psi) = theta_0 + theta_1c cos psi + theta_1s sin psi (+ built-in twist).
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Control {
    /// Collective theta_0 (deg) at the pitch-axis reference (twist zero point).
    #[serde(default)]
    pub collective_deg: f64,
    /// Lateral cyclic theta_1c (deg).
    #[serde(default)]
    pub cyclic_cos_deg: f64,
    /// Longitudinal cyclic theta_1s (deg).
    #[serde(default)]
    pub cyclic_sin_deg: f64,
}

/// Rigid flapping about the hinge: none, or prescribed beta(psi) = beta_0 + beta_1c cos psi +
/// beta_1s sin psi.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Flapping {
    /// Coning beta_0 (deg).
    #[serde(default)]
    pub beta0_deg: f64,
    /// Longitudinal flapping beta_1c (deg).
    #[serde(default)]
    pub beta1c_deg: f64,
    /// Lateral flapping beta_1s (deg).
    #[serde(default)]
    pub beta1s_deg: f64,
}

/// Flight condition.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Flight {
    /// Flight speed (m/s), >= 0.
    #[serde(default)]
    pub speed_m_s: f64,
    /// Shaft angle of attack alpha_s (deg), positive with the shaft tilted aft (Johnson,
    /// *Rotorcraft Aeromechanics*, sec. 3.1); forward flight has alpha_s < 0.
    #[serde(default)]
    pub shaft_angle_deg: f64,
    /// Climb rate (m/s), positive up (negative in descent).
    #[serde(default)]
    pub climb_rate_m_s: f64,
}

impl Flight {
    /// Free-stream velocity of the air relative to the hub, in frame H (m/s): flight path angle
    /// from the climb rate, then the shaft angle.
    pub fn freestream_h(&self) -> [f64; 3] {
        let gamma = if self.speed_m_s > 0.0 {
            (self.climb_rate_m_s / self.speed_m_s)
                .clamp(-1.0, 1.0)
                .asin()
        } else {
            0.0
        };
        let (v, a) = (self.speed_m_s, self.shaft_angle_deg.to_radians());
        if v == 0.0 {
            return [0.0, 0.0, -self.climb_rate_m_s];
        }
        // Air moves aft (+x) and, in climb, down relative to the rotor; shaft tilt rotates H.
        let (vx_w, vz_w) = (v * gamma.cos(), -v * gamma.sin());
        let (c, s) = (a.cos(), a.sin());
        [vx_w * c - vz_w * s, 0.0, vx_w * s + vz_w * c]
    }
}

impl RotorModel {
    /// Check every field against its limits; errors name the field.
    pub fn validate(&self) -> Result<(), InputError> {
        let bad =
            |field: &str, msg: String| Err(InputError(format!("rotor model: {field}: {msg}")));
        if self.blades == 0 {
            return bad("blades", "must be at least 1".into());
        }
        if !(self.radius_m.is_finite() && self.radius_m > 0.0) {
            return bad("radius_m", format!("{} must be > 0", self.radius_m));
        }
        if !(self.omega_rad_s.is_finite() && self.omega_rad_s > 0.0) {
            return bad("omega_rad_s", format!("{} must be > 0", self.omega_rad_s));
        }
        if !(self.root_cutout_m >= 0.0 && self.root_cutout_m < self.radius_m) {
            return bad(
                "root_cutout_m",
                format!(
                    "{} must be in [0, radius_m = {})",
                    self.root_cutout_m, self.radius_m
                ),
            );
        }
        if !(self.hinge_offset_m >= 0.0 && self.hinge_offset_m <= self.root_cutout_m) {
            return bad(
                "hinge_offset_m",
                format!("{} must be in [0, root_cutout_m]", self.hinge_offset_m),
            );
        }
        if self.section.len() < 2 {
            return bad(
                "section",
                "at least two spanwise sections are needed".into(),
            );
        }
        for (k, s) in self.section.iter().enumerate() {
            let f = |name: &str| format!("section[{k}].{name}");
            if !(0.0..=1.0).contains(&s.r_over_r) {
                return bad(&f("r_over_r"), format!("{} must be in [0, 1]", s.r_over_r));
            }
            if k > 0 && s.r_over_r <= self.section[k - 1].r_over_r {
                return bad(&f("r_over_r"), "stations must increase".into());
            }
            if !(s.chord_m.is_finite() && s.chord_m > 0.0) {
                return bad(&f("chord_m"), format!("{} must be > 0", s.chord_m));
            }
            if !s.twist_deg.is_finite() || s.twist_deg.abs() > 90.0 {
                return bad(
                    &f("twist_deg"),
                    format!("{} must be within +-90", s.twist_deg),
                );
            }
            if !(0.0..=1.0).contains(&s.pitch_axis_over_c) {
                return bad(
                    &f("pitch_axis_over_c"),
                    format!("{} must be in [0, 1]", s.pitch_axis_over_c),
                );
            }
        }
        let first = self.section[0].r_over_r * self.radius_m;
        let last = self.section[self.section.len() - 1].r_over_r;
        if first > self.root_cutout_m + 1e-9 || last < 1.0 - 1e-9 {
            return bad(
                "section",
                format!("stations must cover the blade from the root cut-out (r/R = {:.4}) to the tip (r/R = 1)", self.root_cutout_m / self.radius_m),
            );
        }
        let at = &self.atmosphere;
        for (name, v) in [
            ("atmosphere.density_kg_m3", at.density_kg_m3),
            ("atmosphere.speed_of_sound_m_s", at.speed_of_sound_m_s),
            (
                "atmosphere.kinematic_viscosity_m2_s",
                at.kinematic_viscosity_m2_s,
            ),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, format!("{v} must be > 0"));
            }
        }
        let fl = &self.flight;
        if !(fl.speed_m_s.is_finite() && fl.speed_m_s >= 0.0) {
            return bad("flight.speed_m_s", format!("{} must be >= 0", fl.speed_m_s));
        }
        if fl.speed_m_s > 0.0 && fl.climb_rate_m_s.abs() > fl.speed_m_s {
            return bad(
                "flight.climb_rate_m_s",
                format!(
                    "|{}| must not exceed flight.speed_m_s = {}",
                    fl.climb_rate_m_s, fl.speed_m_s
                ),
            );
        }
        if !fl.shaft_angle_deg.is_finite() || fl.shaft_angle_deg.abs() > 90.0 {
            return bad(
                "flight.shaft_angle_deg",
                format!("{} must be within +-90", fl.shaft_angle_deg),
            );
        }
        self.wake.validate()?;
        if let Some(p) = self.parts() {
            p.validate(self.radius_m, self.root_cutout_m, self.hinge_offset_m)?;
        }
        Ok(())
    }

    /// Section properties at r/R by linear interpolation (chord m, twist rad, pitch axis / c) and
    /// the airfoil of the nearest station at or inboard of r/R.
    pub fn section_at(&self, r_over_r: f64) -> (f64, f64, f64, &str) {
        let s = &self.section;
        let k = s
            .iter()
            .rposition(|x| x.r_over_r <= r_over_r)
            .unwrap_or(0)
            .min(s.len() - 2);
        let (a, b) = (&s[k], &s[k + 1]);
        let t = ((r_over_r - a.r_over_r) / (b.r_over_r - a.r_over_r)).clamp(0.0, 1.0);
        let lerp = |x: f64, y: f64| x + t * (y - x);
        (
            lerp(a.chord_m, b.chord_m),
            lerp(a.twist_deg, b.twist_deg).to_radians(),
            lerp(a.pitch_axis_over_c, b.pitch_axis_over_c),
            &a.airfoil,
        )
    }

    /// Tip speed Omega R (m/s).
    pub fn tip_speed_m_s(&self) -> f64 {
        self.omega_rad_s * self.radius_m
    }

    /// Solidity N c_ref / (pi R) with the thrust-weighted chord 3 int c r^2 dr / R^3 over the
    /// aerodynamic blade.
    pub fn solidity(&self) -> f64 {
        let n = 400;
        let r0 = self.root_cutout_m / self.radius_m;
        let mut acc = 0.0;
        for k in 0..n {
            let x = r0 + (1.0 - r0) * (k as f64 + 0.5) / n as f64;
            acc += self.section_at(x).0 * x * x * (1.0 - r0) / n as f64;
        }
        let c_ref = 3.0 * acc;
        self.blades as f64 * c_ref / (std::f64::consts::PI * self.radius_m)
    }
}

crate::from_str_by_name!(
    ElementSpacing => "aero.spacing",
    InflowModel => "aero.inflow",
);

/// Spacing of the blade elements between the root cut-out r0 and the tip R (`aero.spacing`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ElementSpacing {
    /// Equal widths.
    Uniform,
    /// Finer toward the tip: edges at r = r0 + (R - r0) sin(pi x / 2), x = k / elements.
    Cosine,
}

impl ElementSpacing {
    /// The name in a rotor file.
    pub fn name(self) -> &'static str {
        match self {
            Self::Uniform => "uniform",
            Self::Cosine => "cosine",
        }
    }
}

/// Inflow model of the blade-element rotor (`aero.inflow`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InflowModel {
    /// Glauert momentum (one uniform state).
    Uniform,
    /// Pitt-Peters (uniform + first harmonic).
    PittPeters,
    /// Peters-He with `harmonics` and `highest_power`.
    PetersHe,
    /// The free-vortex wake of `[wake]` (run by `aero::isolated::run` and the wake commands).
    FreeWake,
}

impl InflowModel {
    /// The name in a rotor file.
    pub fn name(self) -> &'static str {
        match self {
            Self::Uniform => "uniform",
            Self::PittPeters => "pitt-peters",
            Self::PetersHe => "peters-he",
            Self::FreeWake => "free-wake",
        }
    }
}

/// `aero.spacing` and `aero.inflow` through their `FromStr`, so that a wrong name is an error
/// naming the field (`aero.inflow 'vortex': unknown variant ...`), from a file or a sweep's override.
mod by_name {
    use serde::{de::Error, Deserialize, Deserializer};

    fn parse<'de, D: Deserializer<'de>, T: std::str::FromStr<Err = crate::error::InputError>>(
        d: D,
    ) -> Result<T, D::Error> {
        String::deserialize(d)?
            .parse()
            .map_err(|e: crate::error::InputError| D::Error::custom(e.0))
    }

    pub(super) fn spacing<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<super::ElementSpacing, D::Error> {
        parse(d)
    }

    pub(super) fn inflow<'de, D: Deserializer<'de>>(d: D) -> Result<super::InflowModel, D::Error> {
        parse(d)
    }
}

impl std::fmt::Display for ElementSpacing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::fmt::Display for InflowModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Options of the blade-element aerodynamics (`[aero]` table, all optional).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct AeroOptions {
    /// Blade elements per blade between the root cut-out and the tip.
    pub elements: usize,
    /// Element spacing: "uniform" or "cosine" (finer toward the tip).
    #[serde(deserialize_with = "by_name::spacing")]
    pub spacing: ElementSpacing,
    /// Inflow model: "uniform" (Glauert momentum), "pitt-peters", "peters-he" or "free-wake"
    /// (the free-vortex wake, run by the wake commands).
    #[serde(deserialize_with = "by_name::inflow")]
    pub inflow: InflowModel,
    /// Peters-He: highest harmonic (<= highest_power).
    pub harmonics: usize,
    /// Peters-He: highest power of r/R in the shape functions (radial index j <= power + 1);
    /// harmonics = highest_power = 4 gives 15 states.
    pub highest_power: usize,
    /// Prandtl tip loss on the lift of each element.
    pub tip_loss: bool,
    /// ONERA-EDLIN dynamic stall (off: quasi-steady table lookup).
    pub dynamic_stall: bool,
    /// Rotor revolutions to time-march (the last one is reported).
    pub revolutions: usize,
    /// Azimuth step (deg).
    pub azimuth_step_deg: f64,
    /// Periodicity tolerance: largest change of C_T between the last two revolutions, relative.
    pub periodic_tolerance: f64,
}

impl Default for AeroOptions {
    fn default() -> Self {
        Self {
            elements: 20,
            spacing: ElementSpacing::Uniform,
            inflow: InflowModel::PetersHe,
            harmonics: 4,
            highest_power: 4,
            tip_loss: false,
            dynamic_stall: false,
            revolutions: 16,
            azimuth_step_deg: 5.0,
            periodic_tolerance: 1e-3,
        }
    }
}

impl AeroOptions {
    /// Check the options; errors name the field and the limit.
    pub fn validate(&self) -> Result<(), InputError> {
        let bad = |f: &str, m: String| Err(InputError(format!("rotor model: aero.{f}: {m}")));
        if !(1..=500).contains(&self.elements) {
            return bad("elements", format!("{} must be in 1..=500", self.elements));
        }
        if !(1..=24).contains(&self.highest_power) {
            return bad(
                "highest_power",
                format!("{} must be in 1..=24", self.highest_power),
            );
        }
        if self.harmonics > self.highest_power {
            return bad(
                "harmonics",
                format!(
                    "{} must not exceed highest_power = {}",
                    self.harmonics, self.highest_power
                ),
            );
        }
        if !(1..=1000).contains(&self.revolutions) {
            return bad(
                "revolutions",
                format!("{} must be in 1..=1000", self.revolutions),
            );
        }
        if !(self.azimuth_step_deg.is_finite()
            && self.azimuth_step_deg >= 0.1
            && self.azimuth_step_deg <= 30.0)
        {
            return bad(
                "azimuth_step_deg",
                format!("{} must be in [0.1, 30]", self.azimuth_step_deg),
            );
        }
        if (360.0 / self.azimuth_step_deg - (360.0 / self.azimuth_step_deg).round()).abs() > 1e-9 {
            return bad(
                "azimuth_step_deg",
                format!("{} must divide 360", self.azimuth_step_deg),
            );
        }
        if !(self.periodic_tolerance.is_finite() && self.periodic_tolerance > 0.0) {
            return bad(
                "periodic_tolerance",
                format!("{} must be > 0", self.periodic_tolerance),
            );
        }
        Ok(())
    }
}

/// The embedded UH-60A rotor file (`data/uh60a.toml`).
pub const UH60A_TOML: &str = include_str!("../../data/uh60a.toml");

impl RotorModel {
    /// The structural parts, when the file has a `[blade_structure]` table.
    pub fn parts(&self) -> Option<super::parts::Parts<'_>> {
        self.blade_structure
            .as_ref()
            .map(|blade| super::parts::Parts {
                blade,
                hinges: &self.hinges,
                damper: self.lag_damper.as_ref(),
                pitch_link: &self.pitch_link,
                swashplate: &self.swashplate,
                servos: &self.servos,
                shaft: &self.shaft,
                fuselage: self.fuselage.as_ref(),
            })
    }

    /// The structural parts, or an input error (naming `label`) when the file has no
    /// `[blade_structure]` table: the studies of the elastic rotor need them.
    pub fn structural_parts(&self, label: &str) -> Result<super::parts::Parts<'_>, InputError> {
        self.parts().ok_or_else(|| {
            InputError(format!(
                "{label}: rotor model: blade_structure: the table is missing (the rotor has no structural description)"
            ))
        })
    }

    /// Paths of the file taken relative to its folder `dir`: the fuselage's reduced-model
    /// folder (`fuselage.dir`), when relative, becomes `dir/fuselage.dir`.
    pub fn resolve_paths(&mut self, dir: &std::path::Path) {
        if let Some(f) = &mut self.fuselage {
            let p = std::path::Path::new(&f.dir);
            if p.is_relative() && !dir.as_os_str().is_empty() {
                f.dir = dir.join(p).display().to_string();
            }
        }
    }

    /// The embedded default `"uh60a"` or a rotor file at `name`, parsed and validated (a
    /// `[fuselage]` folder is read relative to the file and checked).
    pub fn load(name: &str) -> Result<Self, InputError> {
        let m: Self = if name.eq_ignore_ascii_case("uh60a") {
            super::parse_toml(UH60A_TOML, "built-in rotor uh60a (data/uh60a.toml)")?
        } else {
            let path = std::path::Path::new(name);
            let mut m: Self = super::read_toml(path)?;
            m.resolve_paths(path.parent().unwrap_or(std::path::Path::new("")));
            m
        };
        m.validate()
            .map_err(|e| InputError(format!("{name}: {}", e.0)))?;
        if let Some(f) = &m.fuselage {
            f.read()
                .map_err(|e| InputError(format!("{name}: {}", e.0)))?;
        }
        Ok(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = r#"
        blades = 4
        radius_m = 8.0
        root_cutout_m = 1.6
        omega_rad_s = 27.0
        [[section]]
        r_over_r = 0.2
        chord_m = 0.5
        [[section]]
        r_over_r = 1.0
        chord_m = 0.5
        twist_deg = -8.0
    "#;

    #[test]
    fn parses_and_validates() {
        let m: RotorModel = crate::model::parse_toml(TEXT, "t.toml").unwrap();
        m.validate().unwrap();
        let (c, tw, pa, af) = m.section_at(0.6);
        assert_eq!((c, pa, af), (0.5, 0.25, "NACA0012"));
        assert!((tw - (-4f64).to_radians()).abs() < 1e-12);
        // Rectangular blade from 0.2R: thrust-weighted solidity = N c (1 - 0.2^3) / (pi R).
        let expect = 4.0 * 0.5 * (1.0 - 0.008) / (std::f64::consts::PI * 8.0);
        assert!((m.solidity() - expect).abs() < 1e-4 * expect);
    }

    #[test]
    fn errors_name_the_field() {
        let e = crate::model::parse_toml::<RotorModel>(
            &TEXT.replace("blades = 4", "blades = 4\nbogus = 1"),
            "t.toml",
        )
        .unwrap_err();
        assert!(e.0.contains("t.toml") && e.0.contains("bogus"), "{}", e.0);
        let m: RotorModel = crate::model::parse_toml(
            &TEXT.replace("omega_rad_s = 27.0", "omega_rad_s = -1.0"),
            "t",
        )
        .unwrap();
        assert!(m.validate().unwrap_err().0.contains("omega_rad_s"));
        let m: RotorModel = crate::model::parse_toml(
            &TEXT.replace(
                "chord_m = 0.5\n        twist",
                "chord_m = 0.0\n        twist",
            ),
            "t",
        )
        .unwrap();
        assert!(m.validate().unwrap_err().0.contains("section[1].chord_m"));
    }

    /// `aero.inflow` and `aero.spacing` take the file's kebab-case names (also through
    /// `FromStr`, as the sweep's overrides and the command line spell them); a wrong name is a
    /// parse error naming the field and listing the names.
    #[test]
    fn inflow_and_spacing_are_named_choices() {
        let with = |aero: &str| {
            crate::model::parse_toml::<RotorModel>(&format!("{TEXT}\n[aero]\n{aero}\n"), "t.toml")
        };
        let m = with("inflow = \"pitt-peters\"\nspacing = \"cosine\"").unwrap();
        assert_eq!(m.aero.inflow, InflowModel::PittPeters);
        assert_eq!(m.aero.spacing, ElementSpacing::Cosine);
        let d = with("").unwrap().aero;
        assert_eq!(
            (d.inflow, d.spacing),
            (InflowModel::PetersHe, ElementSpacing::Uniform)
        );
        for v in [
            InflowModel::Uniform,
            InflowModel::PittPeters,
            InflowModel::PetersHe,
            InflowModel::FreeWake,
        ] {
            assert_eq!(v.to_string().parse::<InflowModel>().unwrap(), v);
            let m = with(&format!("inflow = \"{v}\"")).unwrap();
            assert_eq!(m.aero.inflow, v);
        }
        for v in [ElementSpacing::Uniform, ElementSpacing::Cosine] {
            assert_eq!(v.to_string().parse::<ElementSpacing>().unwrap(), v);
        }
        for (bad, field) in [
            ("inflow = \"vortex\"", "aero.inflow 'vortex'"),
            ("inflow = \"peters_he\"", "aero.inflow 'peters_he'"),
            ("spacing = \"linear\"", "aero.spacing 'linear'"),
        ] {
            let e = with(bad).unwrap_err().0;
            assert!(
                e.contains("t.toml") && e.contains(field) && e.contains("`uniform`"),
                "{e}"
            );
        }
        let e = "Uniform".parse::<InflowModel>().unwrap_err().0;
        assert!(
            e.contains("aero.inflow 'Uniform'") && e.contains("pitt-peters"),
            "{e}"
        );
    }

    #[test]
    fn freestream_directions() {
        let f = Flight {
            speed_m_s: 50.0,
            shaft_angle_deg: 0.0,
            climb_rate_m_s: 0.0,
        };
        assert_eq!(f.freestream_h(), [50.0, 0.0, 0.0]);
        // Hover climb: air comes down through the disk.
        let f = Flight {
            speed_m_s: 0.0,
            shaft_angle_deg: 0.0,
            climb_rate_m_s: 2.0,
        };
        assert_eq!(f.freestream_h(), [0.0, 0.0, -2.0]);
        // Shaft tilted forward (alpha_s < 0): air passes up through the disk.
        let f = Flight {
            speed_m_s: 50.0,
            shaft_angle_deg: -5.0,
            climb_rate_m_s: 0.0,
        };
        let v = f.freestream_h();
        assert!((v[2] - 50.0 * (-5f64).to_radians().sin()).abs() < 1e-12 && v[2] < 0.0);
        assert!((v[0] - 50.0 * 5f64.to_radians().cos()).abs() < 1e-12);
    }
}

#[cfg(test)]
mod example_tests {
    use super::*;

    /// The shipped UH-60A example parses, validates and has the published solidity 0.0821 within
    /// the root cut-out's effect (the published value uses N c / (pi R) = 0.0820 with the full span).
    #[test]
    fn uh60a_example_is_valid() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("sweeps/examples/uh60a_hover.toml");
        let m: RotorModel = crate::model::read_toml(&path).unwrap();
        m.validate().unwrap();
        let geometric = m.blades as f64 * 0.527 / (std::f64::consts::PI * m.radius_m);
        assert!((geometric - 0.0821).abs() < 2e-4, "{geometric}");
        assert!((m.tip_speed_m_s() - 220.86).abs() < 0.01);
    }
}
