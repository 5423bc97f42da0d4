//! Structural parts of a rotor (optional tables of the rotor file, `docs/rotor.md`): elastic
//! blades, hinges, lag damper, pitch horn and pitch link, swashplate, servo actuators and shaft.
//!
//! A rotor file without `[blade_structure]` is a rigid-blade aerodynamic description only (the
//! files of `hhc aero rotor` and `hhc wake`); with it, [`crate::rotor::build`] builds the
//! multibody model from these parts. Every default is documented with its unit and its reason;
//! geometry the public UH-60A sources do not give (pitch horn, swashplate and servo radii, link
//! lengths) is an assumption stated in `docs/rotor.md`.
//!
//! Positions of blade-fixed points are given in the blade's rotating frame at zero pitch, flap and
//! lag: `radial` along the blade from the rotor centre (m), `chordwise` towards the leading edge
//! (m), `vertical` up along the shaft (m).

use crate::error::InputError;
use serde::Deserialize;

/// Pounds-force per foot in newtons per metre (4.4482216152605 N / 0.3048 m).
pub const LBF_PER_FT_TO_N_PER_M: f64 = 4.448_221_615_260_5 / 0.3048;

/// The embedded blade tables `[blade_structure] sections` may name: Yeo's UH-60A properties with
/// their c.g. offsets (`data/uh60a_blade_yeo.csv`) and Davis's (`data/uh60a_blade_sections.csv`);
/// `crate::structure::BladeTable` loads them.
pub const BLADE_TABLES: [&str; 2] = ["uh60a", "uh60a-davis"];

/// Elastic blade (`[blade_structure]`).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct BladeStructure {
    /// Sectional table: `"uh60a"`, the embedded `data/uh60a_blade_yeo.csv` (Yeo's properties:
    /// mass, flap and lag EI, GJ, torsional inertia and chordwise c.g. offset by radius from the
    /// rotor centre; the elastic axis on the feathering axis at the quarter chord), or
    /// `"uh60a-davis"`, `data/uh60a_blade_sections.csv` (Davis, NASA CR-166155, no offsets).
    pub sections: String,
    /// Axial stiffness EA (N), not in the table: 1e9 N, an assumed value stiff enough that the
    /// axial modes sit far above the range of interest (above 60/rev).
    pub ea_n: f64,
    /// Transverse shear stiffness GA (N, both directions), not in the table: 1e8 N, assumed
    /// (shear deformation of a slender blade is negligible).
    pub ga_n: f64,
    /// Factor on the table's EI and GJ (1: as published; large values give the rigid-blade
    /// limit used in the tests).
    pub stiffness_scale: f64,
    /// Beam elements per blade (8: enough for the first three flap modes within a fraction of a
    /// percent with order 4).
    pub elements: usize,
    /// Element order p (p + 1 nodes per element), 2..=8.
    pub order: usize,
    /// Stiffness-proportional structural damping (s) on every strain component (BeamDyn's mu);
    /// 0: none.
    pub damping_s: f64,
}

impl Default for BladeStructure {
    fn default() -> Self {
        Self {
            sections: "uh60a".into(),
            ea_n: 1.0e9,
            ga_n: 1.0e8,
            stiffness_scale: 1.0,
            elements: 8,
            order: 4,
            damping_s: 0.0,
        }
    }
}

/// Flap, lag and feathering hinges (`[hinges]`), in the order hub -> flap -> lag -> feathering.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Hinges {
    /// Flap hinge radius (m); default the rotor's `hinge_offset_m`.
    pub flap_offset_m: Option<f64>,
    /// Lag hinge radius (m), at or outboard of the flap hinge; default coincident with it. The
    /// feathering hinge and the elastic blade's root sit at the lag hinge.
    pub lag_offset_m: Option<f64>,
    /// Torsional spring on the feathering hinge (N m/rad, >= 0): the elastomeric bearing's
    /// stiffness (the thesis's separate torsional-spring revolute joint acts in parallel with the
    /// hinge, which is the same as a spring on it). Default 0: the pitch link alone holds the
    /// pitch.
    pub feathering_spring_n_m_per_rad: f64,
    /// Flap hinge spring (N m/rad, >= 0), default 0 (articulated).
    pub flap_spring_n_m_per_rad: f64,
    /// Lag hinge spring (N m/rad, >= 0), default 0 (the damper's spring, if any, is in
    /// `[lag_damper]`).
    pub lag_spring_n_m_per_rad: f64,
    /// Viscous damping on the flap hinge (N m s/rad, >= 0), default 0 (the air damps flapping;
    /// a value stands in for it in vacuo).
    pub flap_damping_n_m_s_per_rad: f64,
    /// Viscous damping on the lag hinge (N m s/rad, >= 0) in parallel with the lag damper,
    /// default 0.
    pub lag_damping_n_m_s_per_rad: f64,
}

/// Lag damper between hub and blade (`[lag_damper]`): an axial spring-damper whose force is
/// `k (l - l0) + D(ldot)`, `D` the force-velocity table (tension positive, m/s -> N).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct LagDamper {
    /// Force-velocity law: `"uh60a"` (the embedded `data/uh60a_lag_damper.csv`) or a CSV file
    /// with columns `v_m_s,f_n` (extension rate, force; velocities increasing).
    pub table: String,
    /// Hub attachment `[radial, chordwise, vertical]` (m), in the blade's rotating frame;
    /// default `[0.20, 0.30, 0]`: assumed (inboard of the hinge, ahead of the blade axis).
    pub hub_point_m: [f64; 3],
    /// Blade attachment `[radial, chordwise, vertical]` (m) on the blade cuff; default
    /// `[0.70, 0.20, 0]`: assumed, giving a lever arm of 0.26 m about the lag hinge.
    pub blade_point_m: [f64; 3],
    /// Axial spring of the damper (N/m, >= 0), default 0 (GenHel's 15060 ft lb/rad lag spring
    /// is left out, as in the nu_zeta = 0.268/rev reference).
    pub stiffness_n_per_m: f64,
}

impl Default for LagDamper {
    fn default() -> Self {
        Self {
            table: "uh60a".into(),
            hub_point_m: [0.20, 0.30, 0.0],
            blade_point_m: [0.70, 0.20, 0.0],
            stiffness_n_per_m: 0.0,
        }
    }
}

/// Pitch horn and pitch link (`[pitch_link]`): an axial spring of stiffness K_pl between the
/// horn tip on the blade root and the rotating swashplate (spherical joints at both ends: a
/// two-force member). The link is vertical at zero controls.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct PitchLink {
    /// Axial stiffness K_pl (lbf/ft, > 0), the unit of the thesis's Fig. 2.4; default 225,000
    /// lbf/ft (the value the thesis selected).
    pub stiffness_lb_per_ft: f64,
    /// Pitch horn arm (m, > 0): chordwise distance from the feathering axis to the link's upper
    /// end, towards the leading edge. Default 0.3444 m (assumed: the collective gain
    /// K_cz = horn arm; the thesis's K_cz = 1.13 read as ft/rad).
    pub horn_m: f64,
    /// Radius of the horn tip (m); default the flap hinge radius, so that the horn tip lies on
    /// the flap hinge axis (delta_3 = 0, as GenHel gives).
    pub horn_radius_m: Option<f64>,
    /// Link length (m, > 0); default 0.5 m (assumed). The rotating swashplate sits this far
    /// below the hub plane.
    pub length_m: f64,
}

impl Default for PitchLink {
    fn default() -> Self {
        Self {
            stiffness_lb_per_ft: 225_000.0,
            horn_m: 0.3444,
            horn_radius_m: None,
            length_m: 0.5,
        }
    }
}

impl PitchLink {
    /// K_pl in N/m.
    pub fn stiffness_n_per_m(&self) -> f64 {
        self.stiffness_lb_per_ft * LBF_PER_FT_TO_N_PER_M
    }
}

/// Rotating and non-rotating swashplate and the scissors (`[swashplate]`).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Swashplate {
    /// Rotating swashplate mass (kg), default 30 (assumed).
    pub rotating_mass_kg: f64,
    /// Non-rotating swashplate mass (kg), default 40 (assumed).
    pub nonrotating_mass_kg: f64,
    /// Radius of gyration of both plates (m), default 0.25 (assumed; inertia m k^2 about the
    /// plate's diameters and 2 m k^2 about the shaft).
    pub gyration_radius_m: f64,
    /// Radius of the scissors' attachment on the rotating plate (m), default 0.25 (assumed); the
    /// scissors (hub arm and link, rigid) holds the plate's azimuth, not its height or tilt.
    pub scissors_radius_m: f64,
}

impl Default for Swashplate {
    fn default() -> Self {
        Self {
            rotating_mass_kg: 30.0,
            nonrotating_mass_kg: 40.0,
            gyration_radius_m: 0.25,
            scissors_radius_m: 0.25,
        }
    }
}

/// The three servo actuators under the non-rotating swashplate (`[servos]`), order F, L, A at
/// 90 deg steps, each a leg on a universal joint to the ground with a prismatic joint of
/// prescribed stroke and a spherical joint at the plate.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Servos {
    /// Phase phi_pl (deg, within +-180) of the servo -> pitch relation (thesis eq. 3.1-3.2):
    /// servo F sits at azimuth phi_pl + the pitch link's lead angle, L 90 deg and A 180 deg
    /// after it. Default 31.2 deg (thesis).
    pub phi_pl_deg: f64,
    /// Radius of the servo attachments on the non-rotating swashplate (m), default 0.35
    /// (assumed).
    pub radius_m: f64,
    /// Servo leg length (m) from its base to the plate, default 0.4 (assumed).
    pub length_m: f64,
}

impl Default for Servos {
    fn default() -> Self {
        Self {
            phi_pl_deg: 31.2,
            radius_m: 0.35,
            length_m: 0.4,
        }
    }
}

/// Shaft and hub (`[shaft]`): the hub turns at the rotor's `omega_rad_s` about the shaft
/// (frame H's z axis); shaft tilt is the aerodynamics' free stream.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Shaft {
    /// Hub mass (kg), default 250 (assumed; it does not enter the hub loads' harmonics).
    pub hub_mass_kg: f64,
    /// Hub principal inertias `[about x, about y, about z]` (kg m^2), default [20, 20, 40].
    pub hub_inertia_kg_m2: [f64; 3],
}

impl Default for Shaft {
    fn default() -> Self {
        Self {
            hub_mass_kg: 250.0,
            hub_inertia_kg_m2: [20.0, 20.0, 40.0],
        }
    }
}

/// The fuselage under the rotor (`[fuselage]`): a reduced linear model of the airframe (a
/// modal super-element, DYMORE's "modal super element", as written by `hhc cms reduce`) on
/// which the shaft and the whole non-rotating control system stand. Absent: all of them are
/// on the ground.
///
/// The reduction's first `6 * boundary_nodes` coordinates are its boundary nodes' `u_x, u_y,
/// u_z, theta_x, theta_y, theta_z` (m, rad; node by node, frame H axes: x aft, y starboard, z
/// up the shaft), the rest modal coordinates (the multibody `[[superelement]]` convention,
/// `docs/multibody.md`). Boundary node `rotor_node` carries the rotor: the shaft drive joint,
/// the servo actuators' bases and the stationary scissors are all attached to it (assumed: they
/// sit on one rigid transmission deck at that node); the other boundary nodes are free.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Fuselage {
    /// Folder with `M.mtx` and `K.mtx` (`hhc cms reduce --out`); a relative path is taken from
    /// the rotor file's folder ([`super::rotor::RotorModel::resolve_paths`]).
    pub dir: String,
    /// Number of boundary nodes of the reduction (its first `6 x boundary_nodes` coordinates),
    /// default 1.
    #[serde(default = "one")]
    pub boundary_nodes: usize,
    /// Which boundary node (1-based, in the reduction's boundary order) carries the rotor,
    /// default 1.
    #[serde(default = "one")]
    pub rotor_node: usize,
    /// Position of that node, the shaft base, in frame H (m): where the reduced model's node
    /// sits relative to the hub centre (required; e.g. the transmission deck below the servos).
    pub shaft_base_m: [f64; 3],
    /// Modal damping ratio of the clamped-interface modes: one value for all or one per mode
    /// (default: undamped).
    #[serde(default)]
    pub damping_ratio: Vec<f64>,
}

fn one() -> usize {
    1
}

impl Fuselage {
    /// Check the keys (not the folder: [`Fuselage::read`]).
    pub fn validate(&self) -> Result<(), InputError> {
        if self.dir.is_empty() {
            return bad("fuselage.dir", "must name the reduced-model folder".into());
        }
        if self.boundary_nodes == 0 {
            return bad("fuselage.boundary_nodes", "must be at least 1".into());
        }
        if !(1..=self.boundary_nodes).contains(&self.rotor_node) {
            return bad(
                "fuselage.rotor_node",
                format!(
                    "{} is out of range: the reduction has {} boundary node(s) (fuselage.boundary_nodes), numbered from 1",
                    self.rotor_node, self.boundary_nodes
                ),
            );
        }
        if self.shaft_base_m.iter().any(|v| !v.is_finite()) {
            return bad(
                "fuselage.shaft_base_m",
                format!("{:?} must be finite", self.shaft_base_m),
            );
        }
        if let Some(z) = self
            .damping_ratio
            .iter()
            .find(|z| !(z.is_finite() && **z >= 0.0))
        {
            return bad(
                "fuselage.damping_ratio",
                format!("{z} must be finite and >= 0"),
            );
        }
        Ok(())
    }

    /// Read the reduced model `(M, K)` of [`Fuselage::dir`] and check it against the keys:
    /// `6 x boundary_nodes` boundary coordinates fit, and `damping_ratio` has 1 value or one per
    /// modal coordinate. Errors name the key.
    pub fn read(&self) -> Result<(nalgebra::DMatrix<f64>, nalgebra::DMatrix<f64>), InputError> {
        self.validate()?;
        let (m, k) = crate::io::mtx::read_reduced_folder(std::path::Path::new(&self.dir))
            .map_err(|e| InputError(format!("rotor model: fuselage.dir: {}", e.0)))?;
        let n = m.nrows();
        let nb = 6 * self.boundary_nodes;
        if nb > n {
            return bad(
                "fuselage.boundary_nodes",
                format!(
                    "{} boundary nodes need {nb} coordinates; the reduced model in {} has {n}",
                    self.boundary_nodes, self.dir
                ),
            );
        }
        let nm = n - nb;
        let nz = self.damping_ratio.len();
        if nz > 1 && nz != nm {
            return bad(
                "fuselage.damping_ratio",
                format!("{nz} values given for {nm} modal coordinates (give 1 or {nm})"),
            );
        }
        Ok((m, k))
    }
}

/// All structural parts, validated together against the rotor geometry.
#[derive(Debug, Clone, Copy)]
pub struct Parts<'a> {
    /// Blade.
    pub blade: &'a BladeStructure,
    /// Hinges.
    pub hinges: &'a Hinges,
    /// Lag damper (optional).
    pub damper: Option<&'a LagDamper>,
    /// Pitch link.
    pub pitch_link: &'a PitchLink,
    /// Swashplate.
    pub swashplate: &'a Swashplate,
    /// Servos.
    pub servos: &'a Servos,
    /// Shaft.
    pub shaft: &'a Shaft,
    /// Fuselage under the shaft (optional).
    pub fuselage: Option<&'a Fuselage>,
}

fn bad<T>(field: &str, msg: String) -> Result<T, InputError> {
    Err(InputError(format!("rotor model: {field}: {msg}")))
}

fn positive(field: &str, v: f64) -> Result<(), InputError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        bad(field, format!("{v} must be > 0"))
    }
}

fn non_negative(field: &str, v: f64) -> Result<(), InputError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        bad(
            field,
            format!("{v} must be >= 0 (a negative stiffness is unstable)"),
        )
    }
}

impl Parts<'_> {
    /// Check every part; `radius_m`, `root_cutout_m` and `hinge_offset_m` are the rotor's.
    /// Errors name the table and key, the value and the limit.
    pub fn validate(
        &self,
        radius_m: f64,
        root_cutout_m: f64,
        hinge_offset_m: f64,
    ) -> Result<(), InputError> {
        let b = self.blade;
        if !BLADE_TABLES.contains(&b.sections.as_str()) {
            return bad(
                "blade_structure.sections",
                format!(
                    "'{}' is not a known table ({})",
                    b.sections,
                    BLADE_TABLES.join(", ")
                ),
            );
        }
        positive("blade_structure.ea_n", b.ea_n)?;
        positive("blade_structure.ga_n", b.ga_n)?;
        positive("blade_structure.stiffness_scale", b.stiffness_scale)?;
        non_negative("blade_structure.damping_s", b.damping_s)?;
        if !(1..=64).contains(&b.elements) {
            return bad(
                "blade_structure.elements",
                format!("{} must be in 1..=64", b.elements),
            );
        }
        if !(2..=8).contains(&b.order) {
            return bad(
                "blade_structure.order",
                format!("{} must be in 2..=8", b.order),
            );
        }
        let (ef, el) = self.hinge_offsets(hinge_offset_m);
        for (name, e) in [("hinges.flap_offset_m", ef), ("hinges.lag_offset_m", el)] {
            if !(e.is_finite() && e > 0.0 && e < root_cutout_m.min(radius_m)) {
                return bad(
                    name,
                    format!(
                        "{e} m is outside the blade: it must be in (0, root_cutout_m = {root_cutout_m}) m"
                    ),
                );
            }
        }
        if el < ef {
            return bad(
                "hinges.lag_offset_m",
                format!("{el} m must not be inboard of the flap hinge ({ef} m)"),
            );
        }
        let h = self.hinges;
        non_negative(
            "hinges.feathering_spring_n_m_per_rad",
            h.feathering_spring_n_m_per_rad,
        )?;
        non_negative("hinges.flap_spring_n_m_per_rad", h.flap_spring_n_m_per_rad)?;
        non_negative("hinges.lag_spring_n_m_per_rad", h.lag_spring_n_m_per_rad)?;
        non_negative(
            "hinges.flap_damping_n_m_s_per_rad",
            h.flap_damping_n_m_s_per_rad,
        )?;
        non_negative(
            "hinges.lag_damping_n_m_s_per_rad",
            h.lag_damping_n_m_s_per_rad,
        )?;
        if let Some(d) = self.damper {
            non_negative("lag_damper.stiffness_n_per_m", d.stiffness_n_per_m)?;
            if d.table.is_empty() {
                return bad(
                    "lag_damper.table",
                    "must name \"uh60a\" or a CSV file".into(),
                );
            }
            for (name, p) in [
                ("lag_damper.hub_point_m", d.hub_point_m),
                ("lag_damper.blade_point_m", d.blade_point_m),
            ] {
                if p.iter().any(|v| !v.is_finite() || v.abs() > radius_m) {
                    return bad(name, format!("{p:?} must be finite and within the radius"));
                }
            }
            if d.hub_point_m[0] >= ef {
                return bad(
                    "lag_damper.hub_point_m",
                    format!(
                        "radial {} m must be inboard of the flap hinge ({ef} m): the hub end is on the hub",
                        d.hub_point_m[0]
                    ),
                );
            }
            if d.blade_point_m[0] <= el {
                return bad(
                    "lag_damper.blade_point_m",
                    format!(
                        "radial {} m must be outboard of the lag hinge ({el} m)",
                        d.blade_point_m[0]
                    ),
                );
            }
            let dl: f64 = (0..3)
                .map(|i| (d.blade_point_m[i] - d.hub_point_m[i]).powi(2))
                .sum::<f64>()
                .sqrt();
            if dl < 1e-3 {
                return bad("lag_damper", format!("the two ends are {dl} m apart"));
            }
        }
        let pl = self.pitch_link;
        positive("pitch_link.stiffness_lb_per_ft", pl.stiffness_lb_per_ft)?;
        positive("pitch_link.horn_m", pl.horn_m)?;
        positive("pitch_link.length_m", pl.length_m)?;
        let rh = self.horn_radius(hinge_offset_m);
        if !(rh.is_finite() && rh > 0.0 && rh < root_cutout_m) {
            return bad(
                "pitch_link.horn_radius_m",
                format!("{rh} m must be in (0, root_cutout_m = {root_cutout_m}) m"),
            );
        }
        let s = self.swashplate;
        positive("swashplate.rotating_mass_kg", s.rotating_mass_kg)?;
        positive("swashplate.nonrotating_mass_kg", s.nonrotating_mass_kg)?;
        positive("swashplate.gyration_radius_m", s.gyration_radius_m)?;
        positive("swashplate.scissors_radius_m", s.scissors_radius_m)?;
        let sv = self.servos;
        if !(sv.phi_pl_deg.is_finite() && sv.phi_pl_deg.abs() <= 180.0) {
            return bad(
                "servos.phi_pl_deg",
                format!(
                    "{} is out of range: it must be within +-180 deg",
                    sv.phi_pl_deg
                ),
            );
        }
        positive("servos.radius_m", sv.radius_m)?;
        positive("servos.length_m", sv.length_m)?;
        let sh = self.shaft;
        positive("shaft.hub_mass_kg", sh.hub_mass_kg)?;
        for (k, v) in sh.hub_inertia_kg_m2.iter().enumerate() {
            positive(&format!("shaft.hub_inertia_kg_m2[{k}]"), *v)?;
        }
        if let Some(f) = self.fuselage {
            f.validate()?;
        }
        Ok(())
    }

    /// Flap and lag hinge radii (m).
    pub fn hinge_offsets(&self, hinge_offset_m: f64) -> (f64, f64) {
        let ef = self.hinges.flap_offset_m.unwrap_or(hinge_offset_m);
        (ef, self.hinges.lag_offset_m.unwrap_or(ef))
    }

    /// Radius of the pitch horn tip (m).
    pub fn horn_radius(&self, hinge_offset_m: f64) -> f64 {
        self.pitch_link
            .horn_radius_m
            .unwrap_or(self.hinge_offsets(hinge_offset_m).0)
    }
}
