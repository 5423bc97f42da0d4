//! The rotor on a fuselage super-element (`[fuselage]` of the rotor file,
//! [`crate::model::parts::Fuselage`]).
//!
//! # Model
//! The reduced airframe (M, K of `hhc cms reduce`, the multibody super-element of
//! [`crate::structure::superelement`], read by the same [`crate::io::mtx::read_reduced_folder`]
//! as the multibody TOML's `[[superelement]]`) is tied to one multibody node per boundary node,
//! all at the shaft base `shaft_base_m` (frame H; the reduced model's axes must be frame H's).
//! The boundary node `rotor_node` is the **shaft base**: the shaft drive joint (a revolute joint
//! from the shaft base to the hub, prescribed relative angle `Omega t`), the servo actuators'
//! universal joints and the stationary scissors' arm are attached to it instead of the ground,
//! at their own points (offsets from the shaft base in its body frame: a rigid transmission deck
//! and a rigid shaft from the base to the hub). The other boundary nodes are free (loaded by
//! nothing but the super-element). Everything else of [`super::build`] is unchanged, and
//! without `[fuselage]` the model is node for node the grounded one.
//!
//! # The start
//! Steady-spin statics spins every node, which the non-rotating super-element does not
//! ([`crate::structure::statics`] refuses it). `FuselageHandles::held` therefore solves the
//! steady spin with the fuselage **held at its reference**: the super-element is taken out, its
//! tied nodes are put back at their reference and clamped to the ground, the statics solved,
//! the clamps removed and the super-element (modal coordinates zero) put back; the march then
//! starts from that state with the fuselage free. This is the exact steady state of the
//! mounted rotor when the held base carries no load, and it does in the start's conditions (in
//! vacuo, no gravity): all the rotor's attachments are on the one base node, so the clamp's
//! reaction is the net external load on the rotor, the rate of change of its momentum and
//! angular momentum, which is zero for a symmetric rotor in steady spin (with collective; with
//! cyclic the rotor is symmetric only to the order of the pitch differences, see the measured
//! [`FuselageHandles::start_base_load`]). The aerodynamic loads then ramp on over the first
//! revolution with the fuselage free.
//!
//! # Hub loads
//! The drive joint is now a relative joint; its reaction on the hub (global axes) is turned
//! into the shaft base's frame (frame H moving with the airframe) by
//! [`super::build::RotorStructure::hub_loads`]: the loads on the hub in the shaft axes.

use super::error::RotorError;
use crate::error::InputError;
use crate::model::parts::Fuselage;
use crate::structure::superelement::SuperElement;
use crate::structure::{NodeId, System, V6};
use nalgebra::{Matrix3, Vector3};

/// The fuselage's parts in the rotor's [`System`].
#[derive(Debug, Clone)]
pub struct FuselageHandles {
    /// The shaft base: the multibody node tied to boundary node `rotor_node`.
    pub base_node: NodeId,
    /// The multibody node of every boundary node, in the boundary order (`base_node` among
    /// them).
    pub tie_nodes: Vec<NodeId>,
    /// Index of the super-element in [`System::superelements`].
    pub superelement: usize,
    /// Load `[fx, fy, fz (N), mx, my, mz (N m)]` (global, moment about the shaft base) that
    /// the clamps held the fuselage with in the last steady solve (`held`): the load
    /// the released fuselage starts out of balance with (zero for a symmetric rotor).
    pub start_base_load: [f64; 6],
}

fn input(f: &Fuselage, e: impl std::fmt::Display) -> RotorError {
    RotorError::Input(InputError(format!(
        "rotor model: fuselage.dir ({}): {e}",
        f.dir
    )))
}

/// Add the fuselage of `f`: its tie nodes at the shaft base and the super-element.
pub(super) fn add_fuselage(sys: &mut System, f: &Fuselage) -> Result<FuselageHandles, RotorError> {
    let (m, k) = f.read().map_err(RotorError::Input)?;
    let p = Vector3::from(f.shaft_base_m);
    let tie_nodes: Vec<NodeId> = (0..f.boundary_nodes)
        .map(|_| sys.add_node(p, Matrix3::identity()))
        .collect();
    let ties: Vec<(NodeId, [f64; 3])> = tie_nodes.iter().map(|&n| (n, f.shaft_base_m)).collect();
    let se = SuperElement::from_matrices(m, k, &ties, &f.damping_ratio).map_err(|e| input(f, e))?;
    let superelement = sys.add_superelement(se).map_err(|e| input(f, e))?;
    Ok(FuselageHandles {
        base_node: tie_nodes[f.rotor_node - 1],
        tie_nodes,
        superelement,
        start_base_load: [0.0; 6],
    })
}

impl FuselageHandles {
    /// Run `solve` (a static solve) on `sys` with the fuselage held at its reference: the
    /// super-element out (its modal coordinates and rates zeroed), the tie nodes at their
    /// reference and clamped to the ground; afterwards the clamps are removed and the
    /// super-element restored (module docs). Records [`Self::start_base_load`].
    pub(super) fn held<T>(
        &mut self,
        sys: &mut System,
        solve: impl FnOnce(&mut System) -> Result<T, RotorError>,
    ) -> Result<T, RotorError> {
        for &n in &self.tie_nodes {
            let nd = sys.node_mut(n);
            nd.x = nd.x0;
            nd.q = nd.q0;
            nd.v = V6::zeros();
            nd.vd = V6::zeros();
            nd.a = V6::zeros();
        }
        let mut ses = std::mem::take(&mut sys.superelements);
        for s in &mut ses {
            for v in [&mut s.eta, &mut s.eta_d, &mut s.eta_dd, &mut s.eta_a] {
                v.fill(0.0);
            }
        }
        let (nj, nl) = (sys.joints.len(), sys.state.lambda.len());
        let mut res = Ok(());
        let mut clamps = Vec::with_capacity(self.tie_nodes.len());
        for &n in &self.tie_nodes {
            match sys.clamp_to_ground(n) {
                Ok(j) => clamps.push(j),
                Err(e) => {
                    res = Err(RotorError::from(e));
                    break;
                }
            }
        }
        let out = res.and_then(|_| solve(sys));
        if out.is_ok() {
            let (f, m) = sys.joint_reaction(clamps[self.tie_index()]);
            // the clamp's reaction on the base, minus: the load the rotor puts on the base
            self.start_base_load = [-f.x, -f.y, -f.z, -m.x, -m.y, -m.z];
        }
        sys.joints.truncate(nj);
        sys.state.lambda.truncate(nl);
        sys.superelements = ses;
        out
    }

    fn tie_index(&self) -> usize {
        self.tie_nodes
            .iter()
            .position(|&n| n == self.base_node)
            .expect("the base is a tie node")
    }

    /// Force and moment (global axes) in the shaft base's axes.
    pub fn to_base_axes(
        &self,
        sys: &System,
        f: Vector3<f64>,
        m: Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let rt = sys.node(self.base_node).r().transpose();
        (rt * f, rt * m)
    }

    /// Displacement (m) and rotation vector (rad) of the shaft base from its reference, global
    /// axes: the fuselage's motion at the rotor.
    pub fn base_motion(&self, sys: &System) -> ([f64; 3], [f64; 3]) {
        let n = sys.node(self.base_node);
        let u = n.x - n.x0;
        let th = crate::structure::rotation::log_quat(&(n.q * n.q0.inverse()));
        ([u.x, u.y, u.z], [th.x, th.y, th.z])
    }
}
