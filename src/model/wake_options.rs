//! Settings of the free-vortex wake solver (`[wake]` of a rotor file), in two groups: the wake's
//! physics ([`WakePhysics`]: lattice, wake length, vortex cores, roll-up, section polar) and the
//! solution's numerics ([`WakeNumerics`]: step, scheme, velocity summation, circulation solve,
//! guards). The file keeps one flat `[wake]` table of both groups' keys (the paths sweeps set,
//! `wake.trailers`) and reads the comparison-only variants (`scheme = "euler"`,
//! `circulation = "explicit"`) from `[wake.experimental]` only (docs/wake.md). Kept apart from the
//! rotor's data (`super::rotor`, which re-exports them). The enums parse from their kebab-case
//! TOML names; `FromStr` (the command line's parser) uses the same names ([`super::parse_name`]).

use crate::error::InputError;
use serde::Deserialize;

crate::from_str_by_name!(
    CoreModel => "core law",
    WakeScheme => "wake scheme",
    WakeVelocity => "wake velocity",
    WakePolar => "wake polar",
    WakeInitial => "wake initial geometry",
    WakeCirculation => "wake circulation",
    WakeFarMotion => "far-wake motion",
    WakeSelfInduction => "wake self-induction",
);

/// Core (regularization) law of a vortex segment. Default: Vatistas n = 2. The Biot-Savart kernels
/// (`crate::compute::biot_savart`) evaluate each law; the input data only names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CoreModel {
    /// Vatistas n = 2: K = h^2 / sqrt(r_c^4 + h^4).
    #[default]
    Vatistas,
    /// Lamb-Oseen: K = 1 - exp(-1.25643 h^2 / r_c^2).
    LambOseen,
    /// Rankine: K = h^2/r_c^2 inside the core, 1 outside.
    Rankine,
    /// No core (singular): K = 1; points on the line get zero.
    None,
}

/// Time-marching scheme of the free-vortex wake.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WakeScheme {
    /// Bhagwat & Leishman's PC2B predictor-corrector (second order in psi and zeta).
    #[default]
    Pc2b,
    /// First-order explicit (Euler along the characteristic), for comparison: experimental, read
    /// from `[wake.experimental]` only.
    Euler,
}

/// How the wake's induced velocities are summed: the word of `[wake] velocity` (and of
/// `--velocity`); with `tree_tolerance` it makes a [`WakeEvaluator`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WakeVelocity {
    /// Direct Biot-Savart sum on the compute backend (f32, GPU or CPU).
    #[default]
    Direct,
    /// Barycentric Lagrange treecode (CPU, f32 SIMD, core-error bound), accuracy `tree_tolerance`.
    Tree,
    /// The treecode without the core-error bound: its far field treats cored segments as singular
    /// (no guarantee on that part of the error; several times faster on marched wakes with thick
    /// Squire cores, docs/wake.md).
    TreeUnbounded,
    /// The treecode without the core-error bound, its error measured every evaluation at 256
    /// sampled targets against the direct sum; where that exceeds `tree_tolerance` the
    /// evaluation is redone with the bound (measured, not guaranteed, between samples).
    TreeChecked,
    /// Direct f64 reference sum (CPU).
    DirectF64,
}

/// Section polar of the free-vortex wake's lifting line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WakePolar {
    /// The aero module's C81 tables of the airfoils named by `[[section]]` (c_l, c_d at alpha
    /// and Mach).
    #[default]
    Table,
    /// Thin-airfoil lift with Prandtl-Glauert and a stall clip (`cl_max`), constant `cd0`.
    Linear,
}

/// Initial condition of the free-vortex wake.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WakeInitial {
    /// Impulsive start: only the blade nodes exist; the wake grows one age per step.
    #[default]
    Impulsive,
    /// A full-length wake on a prescribed hover geometry (Landgrebe's tip-vortex formulas at the
    /// uniform-inflow BEMT C_T) with the bound circulation of a few lifting-line iterations in it
    /// (Bhagwat & Leishman 2001; Leishman, *Principles of Helicopter Aerodynamics*, ch. 10).
    Prescribed,
}

/// How the lifting line's bound circulation is found each step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WakeCirculation {
    /// Newton solve with the blade's own newest wake (bound vortex and the first trailed
    /// segments) implicit, the rest of the wake explicit (Weissinger-type near-wake coupling).
    #[default]
    Implicit,
    /// Blade element with the whole induced inflow of the last evaluation (explicit; unstable
    /// for panels much narrower than the chord unless `relax` is small): experimental, read from
    /// `[wake.experimental]` only.
    Explicit,
}

/// How the far-wake nodes (tip vortex beyond the free wake) move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WakeFarMotion {
    /// Each far-wake node moves with the velocity of its filament's last free node.
    #[default]
    LastNode,
    /// Far-wake nodes move along the shaft only, with the mean axial velocity of the last free
    /// tip-vortex nodes of all blades (a rigid helix: radius and azimuth kept).
    Axial,
    /// Far-wake nodes move along the shaft with momentum theory's far-wake vortex speed: the
    /// free stream plus (0, 0, -v_h), v_h = Omega R sqrt(C_T / 2) from the rotor's current
    /// thrust (the tip vortex bounding an ideal slipstream moves at the mean of the slipstream's
    /// 2 v_h and the outer flow's 0), so the far wake neither piles up under the rotor when the
    /// free wake's end is disordered nor follows one node's fluctuations.
    Momentum,
}

/// Self-induced velocity of the curved tip vortex.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WakeSelfInduction {
    /// What the straight segments give (the kernel's core on each segment's line distance).
    #[default]
    Segments,
    /// Plus the local-induction correction to Kelvin's thin-ring speed at the local curvature
    /// (`aero::wake::curvature`).
    Kelvin,
}

/// How the wake's induced velocities are summed, with the treecodes' accuracy: the data of the
/// `velocity` and `tree_tolerance` keys of `[wake]` (a tolerance only where a treecode uses it).
/// `aero::wake::eval::Evaluator::new` turns it into the evaluator (adding the compute backend of
/// the direct sum).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum WakeEvaluator {
    /// Direct Biot-Savart sum on the compute backend (f32, GPU or CPU).
    #[default]
    Direct,
    /// Direct f64 reference sum (CPU).
    DirectF64,
    /// Barycentric Lagrange treecode with the core-error bound.
    Tree {
        /// Target relative error of the far-field sum.
        tolerance: f64,
    },
    /// The treecode without the core-error bound.
    TreeUnbounded {
        /// Target relative error of the interpolation (the core part is not bounded).
        tolerance: f64,
    },
    /// The unbounded treecode checked at sampled targets, bounded where the check fails.
    TreeChecked {
        /// Target relative error (checked at the samples; the fallback's bound).
        tolerance: f64,
    },
}

impl WakeEvaluator {
    /// `tree_tolerance` when `[wake]` gives none.
    pub const DEFAULT_TREE_TOLERANCE: f64 = 1e-4;

    /// The evaluator `velocity` names, with `tree_tolerance` (default
    /// [`Self::DEFAULT_TREE_TOLERANCE`]) for the treecodes; a tolerance with a direct sum is an
    /// error (it would be ignored).
    pub fn new(velocity: WakeVelocity, tree_tolerance: Option<f64>) -> Result<Self, String> {
        match tree_tolerance {
            Some(t) if !velocity.is_tree() => Err(format!(
                "tree_tolerance = {t} is for the treecodes (velocity = \"tree\", \
                 \"tree-unbounded\" or \"tree-checked\"), not velocity = \"{}\"",
                velocity.name()
            )),
            _ => Ok(Self::of(
                velocity,
                tree_tolerance.unwrap_or(Self::DEFAULT_TREE_TOLERANCE),
            )),
        }
    }

    /// The evaluator `velocity` names; `tolerance` is used by the treecodes only.
    fn of(velocity: WakeVelocity, tolerance: f64) -> Self {
        match velocity {
            WakeVelocity::Direct => WakeEvaluator::Direct,
            WakeVelocity::DirectF64 => WakeEvaluator::DirectF64,
            WakeVelocity::Tree => WakeEvaluator::Tree { tolerance },
            WakeVelocity::TreeUnbounded => WakeEvaluator::TreeUnbounded { tolerance },
            WakeVelocity::TreeChecked => WakeEvaluator::TreeChecked { tolerance },
        }
    }

    /// The `velocity` word of this evaluator.
    pub fn velocity(self) -> WakeVelocity {
        match self {
            WakeEvaluator::Direct => WakeVelocity::Direct,
            WakeEvaluator::DirectF64 => WakeVelocity::DirectF64,
            WakeEvaluator::Tree { .. } => WakeVelocity::Tree,
            WakeEvaluator::TreeUnbounded { .. } => WakeVelocity::TreeUnbounded,
            WakeEvaluator::TreeChecked { .. } => WakeVelocity::TreeChecked,
        }
    }

    /// The treecodes' tolerance (`None` for the direct sums).
    pub fn tree_tolerance(self) -> Option<f64> {
        match self {
            WakeEvaluator::Direct | WakeEvaluator::DirectF64 => None,
            WakeEvaluator::Tree { tolerance }
            | WakeEvaluator::TreeUnbounded { tolerance }
            | WakeEvaluator::TreeChecked { tolerance } => Some(tolerance),
        }
    }

    /// The evaluator `velocity` names, keeping this one's treecode tolerance (the command line's
    /// `--velocity` over a file's `[wake]`).
    pub fn with_velocity(self, velocity: WakeVelocity) -> Self {
        let t = self.tree_tolerance();
        Self::of(velocity, t.unwrap_or(Self::DEFAULT_TREE_TOLERANCE))
    }
}

impl WakeVelocity {
    /// The TOML word.
    pub fn name(self) -> &'static str {
        match self {
            WakeVelocity::Direct => "direct",
            WakeVelocity::Tree => "tree",
            WakeVelocity::TreeUnbounded => "tree-unbounded",
            WakeVelocity::TreeChecked => "tree-checked",
            WakeVelocity::DirectF64 => "direct-f64",
        }
    }

    /// Whether it is one of the treecodes (which take `tree_tolerance`).
    pub fn is_tree(self) -> bool {
        matches!(
            self,
            WakeVelocity::Tree | WakeVelocity::TreeUnbounded | WakeVelocity::TreeChecked
        )
    }
}

/// `[wake]`: free-vortex wake options (all optional), in two groups: what is modelled
/// ([`WakePhysics`]) and how it is solved ([`WakeNumerics`]). The file keeps one flat `[wake]`
/// table of the keys of both groups (`wake.trailers`, `wake.dpsi_deg`: the paths sweeps set), plus
/// `[wake.experimental]` for the variants kept for comparison only (docs/wake.md).
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(try_from = "WakeFile")]
pub struct WakeOptions {
    /// The wake model: lattice, wake length, vortex cores, roll-up, section polar.
    pub physics: WakePhysics,
    /// The solution: step, time scheme, velocity summation, circulation solve, guards.
    pub numerics: WakeNumerics,
}

/// What the free-vortex wake models. Units in the names; ages in revolutions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WakePhysics {
    /// Trailed filaments per blade, root and tip included (>= 2). 2 = tip + root vortex only.
    pub trailers: usize,
    /// Include shed (spanwise) vorticity in the wake lattice (full-span wake).
    pub shed: bool,
    /// Length of the free wake (revolutions, > 0).
    pub revs: f64,
    /// Far-wake extension: the tip vortex and a root vortex of opposite strength, moved as
    /// `far_wake_motion` says (revolutions, >= 0).
    pub far_wake_revs: f64,
    /// Far-wake motion: "last-node" (default), "axial" or "momentum".
    pub far_wake_motion: WakeFarMotion,
    /// Core law of all filaments.
    pub core: CoreModel,
    /// Initial (age 0) core radius of the trailed filaments / local chord.
    pub core_radius_over_c: f64,
    /// Squire's turbulent-viscosity coefficient a1 in delta = 1 + a1 Gamma/nu (Bhagwat &
    /// Leishman 2002: about 2e-4).
    pub squire_a1: f64,
    /// Largest core radius / R: the filament-strain correction (and Squire's growth) stop
    /// there. Where a disordered wake compresses a filament, volume conservation alone inflates
    /// its core without bound (25.6 m was seen on an 8.2 m rotor); a core larger than a fraction
    /// of the rotor radius is no longer a vortex core.
    pub max_core_radius_over_r: f64,
    /// Blade-vortex interaction core / local chord: the elastic rotor's blades see every wake
    /// segment from the roll-up age on with a core radius of at least this times the chord at
    /// its station (0 = the filaments' own cores). A lifting line cannot resolve a vortex within
    /// about a chord of it (the real section averages the vortex's downwash over its chord);
    /// lifting-line codes use an enlarged core there (docs/rotor.md). The wake's own motion
    /// keeps the physical cores. Default 1: at 0.25 and 0.5 the coupled UH-60A's revolution
    /// means at c8513 swing by 8 % and 1.5 %, at 1 by 0.5 % (docs/rotor.md). The rigid-blade
    /// wake (`hhc wake`, `hhc aero rotor`) does not use it.
    pub bvi_core_over_c: f64,
    /// Tip-vortex self-induction: "segments" (default) or "kelvin".
    pub self_induction: WakeSelfInduction,
    /// Wake age (deg) at which the trailed vorticity outboard of the circulation peak rolls up
    /// into the tip vortex; younger ages keep the lifting line's trailed sheet (0 = rolled up at
    /// the blade). Limited to the free-wake length less one step. Default 30 deg: the tip vortex is rolled
    /// up within about 30 deg of wake age (Leishman, *Principles of Helicopter Aerodynamics*,
    /// ch. 10); rolled up at the blade, the concentrated tip vortex sits next to ever narrower
    /// tip panels as the span is refined and the thrust does not converge (docs/wake.md).
    pub rollup_age_deg: f64,
    /// The circulation peak where the roll-up starts is searched among the panels whose
    /// collocation point lies at r/R <= this (default 1: all panels, the global maximum). Below
    /// 1 it excludes a tip spike of the span loading: the tip vortex then collects all the trailed
    /// vorticity outboard of the inboard peak, of both signs, and carries that peak (docs/wake.md).
    pub rollup_peak_max_r_over_r: f64,
    /// Section polar: "table" (airfoil tables of the sections, default) or "linear".
    pub polar: WakePolar,
    /// Linear section polar: stall limit |c_l| <= cl_max.
    pub cl_max: f64,
    /// Linear section polar: profile drag coefficient.
    pub cd0: f64,
    /// Weight w of Peters-He inflow in the lifting line's inflow, `(1 - w) v_wake + w v_PH`
    /// (0 = pure free wake; truncation from `[aero] harmonics`, `highest_power`).
    pub peters_he_blend: f64,
    /// Hover only: keep the wake N_b-fold symmetric (every blade's wake the rotation of blade
    /// 0's) and evaluate the velocity at blade 0's points only (`aero::wake::symmetry`).
    pub blade_symmetry: bool,
}

/// How the free-vortex wake is solved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WakeNumerics {
    /// Azimuth step = wake-age step (deg).
    pub dpsi_deg: f64,
    /// Time-marching scheme (`Euler` only from `[wake.experimental]` in a file).
    pub scheme: WakeScheme,
    /// Induced-velocity summation (`velocity`, `tree_tolerance` in the file).
    pub evaluator: WakeEvaluator,
    /// Bound-circulation solution (`Explicit` only from `[wake.experimental]` in a file).
    pub circulation: WakeCirculation,
    /// Under-relaxation of the bound circulation per step (0 < relax <= 1).
    pub relax: f64,
    /// Initial condition: "impulsive" (default) or "prescribed" (a full-length hover wake).
    pub initial: WakeInitial,
    /// Blow-up guard: largest induced speed at a wake node, as a multiple of the tip speed.
    pub max_induced_over_tip_speed: f64,
}

impl Default for WakePhysics {
    fn default() -> Self {
        Self {
            trailers: 8,
            shed: false,
            revs: 4.0,
            far_wake_revs: 0.0,
            far_wake_motion: WakeFarMotion::LastNode,
            core: CoreModel::Vatistas,
            core_radius_over_c: 0.1,
            squire_a1: 2e-4,
            max_core_radius_over_r: 0.25,
            bvi_core_over_c: 1.0,
            self_induction: WakeSelfInduction::Segments,
            rollup_age_deg: 30.0,
            rollup_peak_max_r_over_r: 1.0,
            polar: WakePolar::Table,
            cl_max: 1.4,
            cd0: 0.008,
            peters_he_blend: 0.0,
            blade_symmetry: false,
        }
    }
}

impl Default for WakeNumerics {
    fn default() -> Self {
        Self {
            dpsi_deg: 10.0,
            scheme: WakeScheme::Pc2b,
            evaluator: WakeEvaluator::Direct,
            circulation: WakeCirculation::Implicit,
            relax: 0.5,
            initial: WakeInitial::Impulsive,
            max_induced_over_tip_speed: 1.0,
        }
    }
}

/// The `[wake]` table as written: flat keys of both groups, `[wake.experimental]` apart.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct WakeFile {
    trailers: Option<usize>,
    shed: Option<bool>,
    revs: Option<f64>,
    far_wake_revs: Option<f64>,
    far_wake_motion: Option<WakeFarMotion>,
    core: Option<CoreModel>,
    core_radius_over_c: Option<f64>,
    squire_a1: Option<f64>,
    max_core_radius_over_r: Option<f64>,
    bvi_core_over_c: Option<f64>,
    self_induction: Option<WakeSelfInduction>,
    rollup_age_deg: Option<f64>,
    rollup_peak_max_r_over_r: Option<f64>,
    polar: Option<WakePolar>,
    cl_max: Option<f64>,
    cd0: Option<f64>,
    peters_he_blend: Option<f64>,
    blade_symmetry: Option<bool>,
    dpsi_deg: Option<f64>,
    scheme: Option<WakeScheme>,
    velocity: Option<WakeVelocity>,
    tree_tolerance: Option<f64>,
    circulation: Option<WakeCirculation>,
    relax: Option<f64>,
    initial: Option<WakeInitial>,
    max_induced_over_tip_speed: Option<f64>,
    experimental: WakeExperimentalFile,
}

/// `[wake.experimental]`: the variants kept for comparison, not for use (docs/wake.md).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct WakeExperimentalFile {
    /// `"euler"`: the first-order explicit scheme.
    scheme: Option<WakeScheme>,
    /// `"explicit"`: the explicit bound-circulation solution.
    circulation: Option<WakeCirculation>,
}

/// A `[wake]` key `name` and its `[wake.experimental]` twin: the stable variants only in
/// `[wake]`, the experimental one (`exp`, TOML word `word`) only in `[wake.experimental]`, not
/// both keys.
fn stable_or_experimental<T: Copy + Default + PartialEq>(
    name: &str,
    key: Option<T>,
    in_exp: Option<T>,
    (exp, word): (T, &str),
) -> Result<T, String> {
    match (key, in_exp) {
        (Some(_), Some(_)) => Err(format!(
            "wake.{name} and wake.experimental.{name} are both given; keep one"
        )),
        (Some(v), None) if v == exp => Err(format!(
            "wake.{name}: \"{word}\" is experimental (kept for comparison); to use it anyway, \
             write {name} = \"{word}\" in [wake.experimental] (docs/wake.md)"
        )),
        (None, Some(v)) if v != exp => Err(format!(
            "wake.experimental.{name}: only \"{word}\" is experimental; write the others in [wake]"
        )),
        (v, e) => Ok(v.or(e).unwrap_or_default()),
    }
}

impl TryFrom<WakeFile> for WakeOptions {
    type Error = String;
    fn try_from(f: WakeFile) -> Result<Self, String> {
        let (p, n) = (WakePhysics::default(), WakeNumerics::default());
        let physics = WakePhysics {
            trailers: f.trailers.unwrap_or(p.trailers),
            shed: f.shed.unwrap_or(p.shed),
            revs: f.revs.unwrap_or(p.revs),
            far_wake_revs: f.far_wake_revs.unwrap_or(p.far_wake_revs),
            far_wake_motion: f.far_wake_motion.unwrap_or(p.far_wake_motion),
            core: f.core.unwrap_or(p.core),
            core_radius_over_c: f.core_radius_over_c.unwrap_or(p.core_radius_over_c),
            squire_a1: f.squire_a1.unwrap_or(p.squire_a1),
            max_core_radius_over_r: f.max_core_radius_over_r.unwrap_or(p.max_core_radius_over_r),
            bvi_core_over_c: f.bvi_core_over_c.unwrap_or(p.bvi_core_over_c),
            self_induction: f.self_induction.unwrap_or(p.self_induction),
            rollup_age_deg: f.rollup_age_deg.unwrap_or(p.rollup_age_deg),
            rollup_peak_max_r_over_r: f
                .rollup_peak_max_r_over_r
                .unwrap_or(p.rollup_peak_max_r_over_r),
            polar: f.polar.unwrap_or(p.polar),
            cl_max: f.cl_max.unwrap_or(p.cl_max),
            cd0: f.cd0.unwrap_or(p.cd0),
            peters_he_blend: f.peters_he_blend.unwrap_or(p.peters_he_blend),
            blade_symmetry: f.blade_symmetry.unwrap_or(p.blade_symmetry),
        };
        let numerics = WakeNumerics {
            dpsi_deg: f.dpsi_deg.unwrap_or(n.dpsi_deg),
            scheme: stable_or_experimental(
                "scheme",
                f.scheme,
                f.experimental.scheme,
                (WakeScheme::Euler, "euler"),
            )?,
            evaluator: WakeEvaluator::new(f.velocity.unwrap_or_default(), f.tree_tolerance)
                .map_err(|e| format!("wake.tree_tolerance: {e}"))?,
            circulation: stable_or_experimental(
                "circulation",
                f.circulation,
                f.experimental.circulation,
                (WakeCirculation::Explicit, "explicit"),
            )?,
            relax: f.relax.unwrap_or(n.relax),
            initial: f.initial.unwrap_or(n.initial),
            max_induced_over_tip_speed: f
                .max_induced_over_tip_speed
                .unwrap_or(n.max_induced_over_tip_speed),
        };
        Ok(WakeOptions { physics, numerics })
    }
}

impl WakeOptions {
    /// Check the options; errors name the field `wake.<name>` and the limit.
    pub fn validate(&self) -> Result<(), InputError> {
        let bad =
            |field: &str, msg: String| Err(InputError(format!("rotor model: wake.{field}: {msg}")));
        if self.physics.trailers < 2 || self.physics.trailers > 200 {
            return bad(
                "trailers",
                format!("{} must be in [2, 200]", self.physics.trailers),
            );
        }
        if !(self.physics.revs.is_finite() && self.physics.revs > 0.0 && self.physics.revs <= 100.0)
        {
            return bad("revs", format!("{} must be in (0, 100]", self.physics.revs));
        }
        if !(self.physics.far_wake_revs.is_finite()
            && (0.0..=100.0).contains(&self.physics.far_wake_revs))
        {
            return bad(
                "far_wake_revs",
                format!("{} must be in [0, 100]", self.physics.far_wake_revs),
            );
        }
        if !(self.numerics.dpsi_deg.is_finite()
            && self.numerics.dpsi_deg >= 0.25
            && self.numerics.dpsi_deg <= 30.0)
        {
            return bad(
                "dpsi_deg",
                format!("{} must be in [0.25, 30]", self.numerics.dpsi_deg),
            );
        }
        if !(self.physics.core_radius_over_c.is_finite()
            && self.physics.core_radius_over_c > 0.0
            && self.physics.core_radius_over_c <= 2.0)
        {
            return bad(
                "core_radius_over_c",
                format!("{} must be in (0, 2]", self.physics.core_radius_over_c),
            );
        }
        if !(self.physics.bvi_core_over_c.is_finite()
            && (0.0..=2.0).contains(&self.physics.bvi_core_over_c))
        {
            return bad(
                "bvi_core_over_c",
                format!("{} must be in [0, 2]", self.physics.bvi_core_over_c),
            );
        }
        if !(self.physics.squire_a1.is_finite() && self.physics.squire_a1 >= 0.0) {
            return bad(
                "squire_a1",
                format!("{} must be >= 0", self.physics.squire_a1),
            );
        }
        if let Some(t) = self.numerics.evaluator.tree_tolerance() {
            if !(t.is_finite() && (1e-8..=0.1).contains(&t)) {
                return bad("tree_tolerance", format!("{t} must be in [1e-8, 0.1]"));
            }
        }
        if !(self.numerics.relax.is_finite()
            && self.numerics.relax > 0.0
            && self.numerics.relax <= 1.0)
        {
            return bad(
                "relax",
                format!("{} must be in (0, 1]", self.numerics.relax),
            );
        }
        if !(self.numerics.max_induced_over_tip_speed.is_finite()
            && self.numerics.max_induced_over_tip_speed > 0.0)
        {
            return bad(
                "max_induced_over_tip_speed",
                format!("{} must be > 0", self.numerics.max_induced_over_tip_speed),
            );
        }
        if !(self.physics.rollup_age_deg.is_finite()
            && (0.0..=3600.0).contains(&self.physics.rollup_age_deg))
        {
            return bad(
                "rollup_age_deg",
                format!("{} must be in [0, 3600]", self.physics.rollup_age_deg),
            );
        }
        if !(self.physics.cl_max.is_finite()
            && self.physics.cl_max > 0.0
            && self.physics.cl_max <= 5.0)
        {
            return bad(
                "cl_max",
                format!("{} must be in (0, 5]", self.physics.cl_max),
            );
        }
        if !(self.physics.cd0.is_finite() && (0.0..=1.0).contains(&self.physics.cd0)) {
            return bad("cd0", format!("{} must be in [0, 1]", self.physics.cd0));
        }
        if !(self.physics.peters_he_blend.is_finite()
            && (0.0..=1.0).contains(&self.physics.peters_he_blend))
        {
            return bad(
                "peters_he_blend",
                format!("{} must be in [0, 1]", self.physics.peters_he_blend),
            );
        }
        if !(self.physics.rollup_peak_max_r_over_r.is_finite()
            && self.physics.rollup_peak_max_r_over_r > 0.0
            && self.physics.rollup_peak_max_r_over_r <= 1.0)
        {
            return bad(
                "rollup_peak_max_r_over_r",
                format!(
                    "{} must be in (0, 1]",
                    self.physics.rollup_peak_max_r_over_r
                ),
            );
        }
        if !(self.physics.max_core_radius_over_r.is_finite()
            && self.physics.max_core_radius_over_r > 0.0
            && self.physics.max_core_radius_over_r <= 10.0)
        {
            return bad(
                "max_core_radius_over_r",
                format!("{} must be in (0, 10]", self.physics.max_core_radius_over_r),
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The command line's words are the file's words: `FromStr` takes the TOML (kebab-case) names,
    /// and an unknown word is an error that names the setting and lists the accepted names.
    #[test]
    fn from_str_takes_the_toml_names() {
        let toml_core: CoreModel = crate::model::parse_toml::<
            std::collections::BTreeMap<String, CoreModel>,
        >("c = \"lamb-oseen\"", "t")
        .unwrap()["c"];
        assert_eq!("lamb-oseen".parse::<CoreModel>().unwrap(), toml_core);
        assert_eq!(toml_core, CoreModel::LambOseen);
        assert_eq!(
            "tree-checked".parse::<WakeVelocity>().unwrap(),
            WakeVelocity::TreeChecked
        );
        assert_eq!(
            "direct-f64".parse::<WakeVelocity>().unwrap(),
            WakeVelocity::DirectF64
        );
        assert_eq!("pc2b".parse::<WakeScheme>().unwrap(), WakeScheme::Pc2b);
        let e = "vortex".parse::<CoreModel>().unwrap_err();
        assert!(
            e.0.contains("core law 'vortex'") && e.0.contains("lamb-oseen"),
            "{}",
            e.0
        );
    }

    fn wake(text: &str) -> Result<WakeOptions, String> {
        crate::model::parse_toml::<std::collections::BTreeMap<String, WakeOptions>>(
            &format!("[wake]\n{text}"),
            "w.toml",
        )
        .map(|m| m["wake"].clone())
        .map_err(|e| e.0)
    }

    /// The flat `[wake]` keys fill both groups; `velocity` and `tree_tolerance` make one evaluator.
    #[test]
    fn flat_keys_fill_physics_and_numerics() {
        let w = wake(
            "trailers = 5\ndpsi_deg = 5.0\ncore = \"rankine\"\nrelax = 0.25\n\
             velocity = \"tree-checked\"\ntree_tolerance = 1e-3\nscheme = \"pc2b\"\n",
        )
        .unwrap();
        assert_eq!(
            (w.physics.trailers, w.physics.core),
            (5, CoreModel::Rankine)
        );
        assert_eq!((w.numerics.dpsi_deg, w.numerics.relax), (5.0, 0.25));
        assert_eq!(
            w.numerics.evaluator,
            WakeEvaluator::TreeChecked { tolerance: 1e-3 }
        );
        assert_eq!(wake("").unwrap(), WakeOptions::default());
        assert_eq!(
            wake("velocity = \"tree\"").unwrap().numerics.evaluator,
            WakeEvaluator::Tree { tolerance: 1e-4 }
        );
        // The command line's --velocity keeps the file's tolerance for a treecode.
        let e = WakeEvaluator::Tree { tolerance: 1e-3 };
        assert_eq!(e.with_velocity(WakeVelocity::Direct), WakeEvaluator::Direct);
        assert_eq!(
            e.with_velocity(WakeVelocity::TreeUnbounded),
            WakeEvaluator::TreeUnbounded { tolerance: 1e-3 }
        );
        assert!(wake("treecode = 1")
            .unwrap_err()
            .contains("unknown field `treecode`"));
    }

    /// The comparison-only variants are read from `[wake.experimental]` only; elsewhere, and a
    /// tolerance without a treecode, are errors naming the field.
    #[test]
    fn experimental_variants_need_their_table() {
        let w =
            wake("[wake.experimental]\nscheme = \"euler\"\ncirculation = \"explicit\"\n").unwrap();
        assert_eq!(w.numerics.scheme, WakeScheme::Euler);
        assert_eq!(w.numerics.circulation, WakeCirculation::Explicit);
        for (text, field) in [
            (
                "scheme = \"euler\"",
                "wake.scheme: \"euler\" is experimental",
            ),
            (
                "circulation = \"explicit\"",
                "wake.circulation: \"explicit\" is experimental",
            ),
            (
                "scheme = \"pc2b\"\n[wake.experimental]\nscheme = \"euler\"",
                "wake.scheme and wake.experimental.scheme",
            ),
            (
                "[wake.experimental]\ncirculation = \"implicit\"",
                "wake.experimental.circulation",
            ),
            ("tree_tolerance = 1e-3", "wake.tree_tolerance"),
            (
                "velocity = \"direct-f64\"\ntree_tolerance = 1e-3",
                "wake.tree_tolerance",
            ),
            (
                "[wake.experimental]\nvelocity = \"tree\"",
                "unknown field `velocity`",
            ),
        ] {
            let e = wake(text).unwrap_err();
            assert!(
                e.starts_with("w.toml: line ") && e.contains(field),
                "{text}: {e}"
            );
        }
        let e = wake("scheme = \"euler\"").unwrap_err();
        assert!(e.contains("[wake.experimental]"), "{e}");
    }
}
