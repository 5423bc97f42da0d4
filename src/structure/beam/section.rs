//! Beam cross-section properties: 6x6 stiffness and mass matrices, and tables along the span.
//!
//! Components are in the section frame (axis 1 along the reference line, 2 and 3 in the section
//! plane; for a rotor blade 2 points to the leading edge (lag) and 3 up (flap)). Strains are
//! `[Gamma_1 (extension), Gamma_2, Gamma_3 (shear), K_1 (twist), K_2, K_3 (bending)]`,
//! resultants `[N_1, N_2, N_3, M_1, M_2, M_3] = C [Gamma; K]`. Bending about axis 2 (`EI_22`) is
//! flap bending of a blade, about axis 3 (`EI_33`) lag bending. The mass matrix per unit length
//! about the reference point is `[[m I, -m xi~], [m xi~, J]]` with `xi` the c.g. offset and `J`
//! the mass moment of inertia per unit length about the reference point (as in BeamDyn).

use crate::structure::rotation::skew;
use crate::structure::StructureError;
use nalgebra::{Matrix3, Matrix6, Vector3};

/// One section: 6x6 stiffness (N, N m^2) and mass per unit length (kg/m, kg m, kg m).
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// Stiffness matrix `C` (section frame).
    pub stiffness: Matrix6<f64>,
    /// Mass matrix per unit length (section frame, about the reference point).
    pub mass: Matrix6<f64>,
}

impl Section {
    /// Uncoupled section: axial `ea` (N), shear `ga2`, `ga3` (N), torsion `gj` (N m^2), bending
    /// `ei2` (flap, N m^2) and `ei3` (lag, N m^2); mass `m` (kg/m), c.g. on the reference line,
    /// section mass moments of inertia `i2`, `i3` (kg m, about axes 2 and 3; `J_11 = i2 + i3`).
    #[allow(clippy::too_many_arguments)]
    pub fn uncoupled(
        ea: f64,
        ga2: f64,
        ga3: f64,
        gj: f64,
        ei2: f64,
        ei3: f64,
        m: f64,
        i2: f64,
        i3: f64,
    ) -> Self {
        let stiffness = Matrix6::from_diagonal(&nalgebra::Vector6::new(ea, ga2, ga3, gj, ei2, ei3));
        Self {
            stiffness,
            mass: Self::mass_matrix(
                m,
                &Vector3::zeros(),
                &Matrix3::from_diagonal(&Vector3::new(i2 + i3, i2, i3)),
            ),
        }
    }

    /// Mass matrix per unit length from `m` (kg/m), c.g. offset `xi` (m, section frame) and the
    /// inertia per unit length about the c.g. `j_cg` (kg m); shifted to the reference point.
    pub fn mass_matrix(m: f64, xi: &Vector3<f64>, j_cg: &Matrix3<f64>) -> Matrix6<f64> {
        let mut out = Matrix6::zeros();
        let s = skew(xi) * m;
        let j = j_cg + (Matrix3::identity() * xi.norm_squared() - xi * xi.transpose()) * m;
        out.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * m));
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s));
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&s);
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&j);
        out
    }

    /// Move the elastic axis: a section whose stiffness `c_ea` is given about a point at `offset`
    /// (m, section frame, in the 2-3 plane: tension/shear centre) is expressed about the
    /// reference line. Uses the rigid-section transformation `C = T^T C_ea T` with
    /// `T = [[I, -offset~], [0, I]]` (strains at the offset point `Gamma + K x offset`).
    pub fn offset_stiffness(c_ea: &Matrix6<f64>, offset: &Vector3<f64>) -> Matrix6<f64> {
        let mut t = Matrix6::identity();
        t.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew(offset)));
        t.transpose() * c_ea * t
    }

    fn check(&self, at: &str) -> Result<(), StructureError> {
        if self
            .stiffness
            .iter()
            .chain(self.mass.iter())
            .any(|v| !v.is_finite())
        {
            return Err(StructureError::Invalid(format!(
                "section at {at}: non-finite entry"
            )));
        }
        for k in 0..6 {
            if self.stiffness[(k, k)] <= 0.0 {
                return Err(StructureError::Invalid(format!(
                    "section at {at}: stiffness diagonal {} is {} (must be > 0)",
                    k + 1,
                    self.stiffness[(k, k)]
                )));
            }
        }
        if self.mass[(0, 0)] < 0.0 {
            return Err(StructureError::Invalid(format!(
                "section at {at}: mass per length {} < 0",
                self.mass[(0, 0)]
            )));
        }
        Ok(())
    }
}

/// `int x3^2 dm / int x2^2 dm` of a UH-60A section, assumed `(t/c)^2` of the SC1095 (9.5 %
/// thick): the mass spread through the thickness against its spread along the chord.
pub const UH60A_THICKNESS_INERTIA_RATIO: f64 = 0.095 * 0.095;

/// How a table varies between its stations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interp {
    /// Linear between stations.
    Linear,
    /// Piecewise constant: station k holds on [s_k, s_k+1).
    Step,
}

/// Sections at span stations `s` (m, increasing; measured in the table's own coordinate).
#[derive(Debug, Clone, PartialEq)]
pub struct SectionTable {
    /// Stations (m).
    pub stations: Vec<f64>,
    /// Sections, one per station.
    pub sections: Vec<Section>,
    /// Interpolation between stations.
    pub interp: Interp,
}

impl SectionTable {
    /// A uniform table.
    pub fn uniform(s: Section) -> Self {
        Self {
            stations: vec![0.0],
            sections: vec![s],
            interp: Interp::Step,
        }
    }

    /// Validate: stations increasing, every section finite with positive stiffness diagonal.
    pub fn new(
        stations: Vec<f64>,
        sections: Vec<Section>,
        interp: Interp,
    ) -> Result<Self, StructureError> {
        if stations.is_empty() || stations.len() != sections.len() {
            return Err(StructureError::Invalid(format!(
                "section table: {} stations and {} sections (need equal, >= 1)",
                stations.len(),
                sections.len()
            )));
        }
        for k in 1..stations.len() {
            if stations[k] <= stations[k - 1] {
                return Err(StructureError::Invalid(format!(
                    "section table: station {} ({}) not above the previous ({})",
                    k,
                    stations[k],
                    stations[k - 1]
                )));
            }
        }
        for (s, sec) in stations.iter().zip(&sections) {
            sec.check(&format!("station {s} m"))?;
        }
        Ok(Self {
            stations,
            sections,
            interp,
        })
    }

    /// Section at span coordinate `s` (m); clamped to the end stations.
    pub fn at(&self, s: f64) -> Section {
        let n = self.stations.len();
        if n == 1 || s <= self.stations[0] {
            return self.sections[0].clone();
        }
        if s >= self.stations[n - 1] {
            return self.sections[n - 1].clone();
        }
        let k = self.stations.partition_point(|&x| x <= s) - 1;
        match self.interp {
            Interp::Step => self.sections[k].clone(),
            Interp::Linear => {
                let f = (s - self.stations[k]) / (self.stations[k + 1] - self.stations[k]);
                let (a, b) = (&self.sections[k], &self.sections[k + 1]);
                Section {
                    stiffness: a.stiffness * (1.0 - f) + b.stiffness * f,
                    mass: a.mass * (1.0 - f) + b.mass * f,
                }
            }
        }
    }

    /// The embedded UH-60A blade, the rotor's default ([`BladeTable::Uh60a`]): Yeo's properties
    /// (`data/uh60a_blade_yeo.csv`) with their chordwise c.g. offsets; see [`Self::embedded`].
    pub fn uh60a(ea: f64, ga: f64) -> Result<Self, StructureError> {
        Self::embedded(BladeTable::Uh60a, ea, ga)
    }

    /// An embedded UH-60A blade table (r in m from the hub centre; mass, flap and lag EI, GJ,
    /// torsional inertia per segment, and where the table has it the chordwise c.g. offset from
    /// the elastic axis), piecewise constant. The elastic axis is the beam's reference line (the
    /// quarter chord, where the aerodynamic loads act): the table's shear and tension centres lie
    /// on it. The sources give no axial, shear or flap/lag section inertia: they are `ea` (N),
    /// `ga` (N), and the torsional (polar) inertia `ip` about the c.g. is split as a thin
    /// section's: `J_33 = ip / (1 + r)` about the flap axis 3 (the chordwise spread of the mass,
    /// `int x2^2 dm`) and `J_22 = r ip / (1 + r)` about the chordwise axis 2 (its spread through
    /// the thickness), `r` = [`UH60A_THICKNESS_INERTIA_RATIO`]. The difference `J_33 - J_22` is
    /// the propeller moment's: the centrifugal twisting moment `-Omega^2 (J_33 - J_22) sin(theta)
    /// cos(theta)` per length that pulls a pitched section towards the rotor plane, stiffens
    /// torsion by about `Omega^2` and is the largest steady part of a real pitch-link load. A c.g.
    /// offset `x_cg` (axis 2, positive toward the leading edge) enters the mass matrix about the
    /// reference line ([`Section::mass_matrix`]): it couples flap bending and torsion. Segments
    /// with zero stiffness (the root fitting, the tip cap) take the nearest positive value of that
    /// column (inboard first).
    pub fn embedded(table: BladeTable, ea: f64, ga: f64) -> Result<Self, StructureError> {
        let (text, label, has_cg) = table.csv();
        let mut cols = vec![
            "r_start_m",
            "r_end_m",
            "mass_kg_per_m",
            "ei_flap_n_m2",
            "ei_lag_n_m2",
            "gj_n_m2",
            "torsional_inertia_kg_m",
        ];
        if has_cg {
            cols.push("cg_offset_m");
        }
        let t = crate::io::read_csv_numeric_from(text.as_bytes(), label, &cols)
            .map_err(|e| StructureError::Invalid(e.0))?;
        let cg = t
            .columns
            .get(7)
            .cloned()
            .unwrap_or_else(|| vec![0.0; t.rows()]);
        let n = t.rows();
        // nearest segment with a positive value (inboard first)
        let nearest_pos = |c: usize, r: usize| {
            (1..n)
                .flat_map(|d| [r.checked_sub(d), Some(r + d)])
                .flatten()
                .filter(|&k| k < n)
                .map(|k| t.columns[c][k])
                .find(|v| *v > 0.0)
                .unwrap_or(1.0)
        };
        let mut st = Vec::with_capacity(n);
        let mut secs = Vec::with_capacity(n);
        let ratio = UH60A_THICKNESS_INERTIA_RATIO;
        for (r, &x_cg) in cg.iter().enumerate() {
            let v = |c: usize| {
                if t.columns[c][r] > 0.0 {
                    t.columns[c][r]
                } else {
                    nearest_pos(c, r)
                }
            };
            let m = t.columns[2][r];
            let ip = t.columns[6][r];
            let (i2, i3) = (ip * ratio / (1.0 + ratio), ip / (1.0 + ratio));
            let sec = Section {
                mass: Section::mass_matrix(
                    m,
                    &Vector3::new(0.0, x_cg, 0.0),
                    &Matrix3::from_diagonal(&Vector3::new(i2 + i3, i2, i3)),
                ),
                ..Section::uncoupled(ea, ga, ga, v(5), v(3), v(4), m, i2, i3)
            };
            st.push(t.columns[0][r]);
            secs.push(sec);
        }
        Self::new(st, secs, Interp::Step)
    }
}

/// The embedded UH-60A blade tables, named as rotor files (`[blade_structure] sections`) and
/// multibody model files (`[[section_table]] builtin`) name them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
pub enum BladeTable {
    /// `"uh60a"`: Yeo's properties as tabulated for DYMORE (TUM, 2017, in the public SONATA
    /// repository), Davis's rows inboard of 0.818 m, with the chordwise c.g. offsets
    /// (`data/uh60a_blade_yeo.csv`). Its fan plot is Bowen-Davies's (docs/rotor.md).
    #[serde(rename = "uh60a")]
    Uh60a,
    /// `"uh60a-davis"`: Davis, NASA CR-166155 (a predesign study; `data/uh60a_blade_sections.csv`),
    /// no offsets. Its outboard flap and lag EI are 1.45 times Yeo's: elastic modes 10-20 % above
    /// the published fan plot.
    #[serde(rename = "uh60a-davis")]
    Uh60aDavis,
}

impl BladeTable {
    /// Every table with its name in rotor files ([`crate::model::parts::BLADE_TABLES`]).
    pub const ALL: [(&'static str, BladeTable); 2] = [
        (crate::model::parts::BLADE_TABLES[0], Self::Uh60a),
        (crate::model::parts::BLADE_TABLES[1], Self::Uh60aDavis),
    ];

    /// The table named `name` in a rotor file.
    pub fn by_name(name: &str) -> Option<Self> {
        Self::ALL.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
    }

    /// The table's text, its file name, and whether it has the `cg_offset_m` column.
    fn csv(self) -> (&'static str, &'static str, bool) {
        match self {
            Self::Uh60a => (
                include_str!("../../../data/uh60a_blade_yeo.csv"),
                "data/uh60a_blade_yeo.csv",
                true,
            ),
            Self::Uh60aDavis => (
                include_str!("../../../data/uh60a_blade_sections.csv"),
                "data/uh60a_blade_sections.csv",
                false,
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uh60a_table_loads_with_the_published_values() {
        let t = SectionTable::embedded(BladeTable::Uh60aDavis, 1e9, 1e8).unwrap();
        assert_eq!(t.stations.len(), 51);
        // segment 0.3855..0.5918: m = 47.92, EI flap 368000, EI lag 371000, GJ 287000
        let s = t.at(0.5);
        assert_eq!(s.mass[(0, 0)], 47.92);
        assert_eq!(s.stiffness[(4, 4)], 368000.0);
        assert_eq!(s.stiffness[(5, 5)], 371000.0);
        assert_eq!(s.stiffness[(3, 3)], 287000.0);
        // tip cap (GJ = 0 in the table) takes its inboard neighbour's value
        let tip = t.at(8.1787);
        assert_eq!(tip.stiffness[(3, 3)], t.at(8.177).stiffness[(3, 3)]);
        assert!(tip.stiffness[(3, 3)] > 0.0);
    }

    #[test]
    fn yeo_table_carries_its_cg_offsets_into_the_mass_matrix() {
        let t = SectionTable::uh60a(1e9, 1e8).unwrap();
        // mid-span segment 2.945..3.109 m (both end stations equal): m 10.27 kg/m, EI 6.37e4 /
        // 2.40e6 N m^2, c.g. 20.9 mm aft of the elastic axis
        let s = t.at(3.0);
        assert!((s.mass[(0, 0)] - 10.27).abs() < 0.01);
        assert!((s.stiffness[(4, 4)] - 6.37e4).abs() < 100.0);
        assert!((s.stiffness[(5, 5)] - 2.40e6).abs() < 1e4);
        // the mass matrix about the reference line, [[m I, -m xi~], [m xi~, J]]: a flap
        // acceleration (axis 3) of a section whose c.g. sits at x_cg on axis 2 carries the
        // torsion moment (x_cg e2) x (m e3) = m x_cg e1
        let x_cg = -0.0208788;
        assert!((s.mass[(3, 2)] - s.mass[(0, 0)] * x_cg).abs() < 1e-3);
        assert!((s.mass - s.mass.transpose()).norm() < 1e-12);
        // the inboard (Davis) rows have no offset
        assert_eq!(t.at(0.5).mass[(3, 2)], 0.0);
    }

    #[test]
    fn offset_stiffness_couples_extension_and_bending() {
        let c = Matrix6::from_diagonal(&nalgebra::Vector6::new(10.0, 5.0, 5.0, 1.0, 2.0, 3.0));
        let o = Vector3::new(0.0, 0.1, 0.0);
        let co = Section::offset_stiffness(&c, &o);
        // extension at the offset point = Gamma_1 - 0.1 K_3: EA coupling -EA*0.1 with K_3
        assert!((co[(0, 5)] + 1.0).abs() < 1e-14);
        assert!((co[(5, 5)] - (3.0 + 10.0 * 0.01)).abs() < 1e-14);
        assert!((co - co.transpose()).norm() < 1e-14);
    }

    #[test]
    fn bad_tables_are_rejected() {
        let s = Section::uncoupled(1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0);
        assert!(
            SectionTable::new(vec![0.0, 0.0], vec![s.clone(), s.clone()], Interp::Linear).is_err()
        );
        let mut bad = s.clone();
        bad.stiffness[(4, 4)] = 0.0;
        assert!(SectionTable::new(vec![0.0], vec![bad], Interp::Linear).is_err());
    }
}
