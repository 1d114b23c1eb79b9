//! The reusable workspace of the algorithms: every buffer they need, allocated once per model.

use nalgebra::{DMatrix, DVector, Matrix3xX, Matrix6xX, Vector3, Vector6};

use crate::error::ModelError;
use crate::inertia::{ArticulatedInertia, OriginInertia};
use crate::joint::LocalFrame;
use crate::lane_inertia::{Artic2, Origin2};
use crate::lanes::{F2, Frc2, Mot2, Placement2};
use crate::model::Model;
use crate::spatial::{Force, Motion, Placement};

/// Workspace and results of the algorithms for one [`Model`].
///
/// Build it once with [`Data::new`]; after that no algorithm of this crate allocates. Results are
/// read through the accessors; each documents the algorithm that fills it.
#[derive(Clone, Debug)]
pub struct Data {
    nv: usize,
    joints: usize,
    pairs: usize,
    /// World placement of each joint frame.
    pub(crate) omi: Vec<Placement>,
    /// Placement of each joint frame in its parent's, in its cheapest form (RNEA).
    pub(crate) local_frames: Vec<LocalFrame>,
    /// Spatial velocity, acceleration and force of each body in its own joint frame (RNEA).
    pub(crate) v_local: Vec<Motion>,
    pub(crate) a_local: Vec<Motion>,
    pub(crate) f_local: Vec<Force>,
    /// Velocity-product acceleration `c_i = v_i ×m (S_i q̇_i)` of each joint, own frame (ABA).
    pub(crate) c_local: Vec<Motion>,
    /// Composite inertia of each subtree about its joint frame's origin (CRBA, CCRBA).
    pub(crate) ic: Vec<OriginInertia>,
    /// Articulated inertia and bias force of each subtree, own frame (ABA).
    pub(crate) ia: Vec<ArticulatedInertia>,
    pub(crate) pa: Vec<Force>,
    /// Per pair of the model's schedule: `(sin, cos)` of its joint angles, and its joints'
    /// velocities, accelerations and forces (RNEA), in two lanes.
    pub(crate) pair_sc: Vec<(F2, F2)>,
    pub(crate) pair_v: Vec<Mot2>,
    pub(crate) pair_a: Vec<Mot2>,
    pub(crate) pair_f: Vec<Frc2>,
    /// Per pair, its joints' world placements.
    pub(crate) pair_omi: Vec<Placement2>,
    /// Per pair, its joints' composite inertias (CRBA).
    pub(crate) pair_ic: Vec<Origin2>,
    /// Per pair, ABA's velocity products, articulated inertias and bias forces, `U`, `D⁻¹`, `u`.
    pub(crate) pair_c: Vec<Mot2>,
    pub(crate) pair_ia: Vec<Artic2>,
    pub(crate) pair_pa: Vec<Frc2>,
    pub(crate) pair_u: Vec<Frc2>,
    pub(crate) pair_dinv: Vec<F2>,
    pub(crate) pair_bias: Vec<F2>,
    /// ABA's `U_i = I^A_i S_i`, `D_i⁻¹` and `u_i = τ_i − S_iᵀ p^A_i` of each 1-DoF joint.
    pub(crate) aba_u: Vec<Force>,
    pub(crate) aba_dinv: Vec<f64>,
    pub(crate) aba_bias: Vec<f64>,
    /// World-frame joint motion subspaces, one column per velocity coordinate.
    pub(crate) j: Matrix6xX<f64>,
    /// Joint-space mass matrix (full, symmetric).
    pub(crate) m: DMatrix<f64>,
    /// Joint torques (RNEA and its variants).
    pub(crate) tau: DVector<f64>,
    /// Joint accelerations (ABA).
    pub(crate) ddq: DVector<f64>,
    /// Centroidal momentum matrix.
    pub(crate) ag: Matrix6xX<f64>,
    /// Centroidal momentum `[l; k]`.
    pub(crate) hg: Vector6<f64>,
    /// Centroidal drift `(dA_g/dt) v`.
    pub(crate) dag_v: Vector6<f64>,
    /// Centre of mass.
    pub(crate) com: Vector3<f64>,
    /// Centre-of-mass Jacobian.
    pub(crate) jcom: Matrix3xX<f64>,
    /// Mass of the subtree of each joint.
    pub(crate) subtree_mass: Vec<f64>,
    /// Mass-weighted centre of mass (`Σ m c`) of the subtree of each joint, world frame.
    pub(crate) subtree_mc: Vec<Vector3<f64>>,
}

impl Data {
    /// Allocates a workspace for `model`.
    pub fn new(model: &Model) -> Self {
        let n = model.joints.len();
        let nv = model.nv;
        let pairs = model.schedule.pairs.len();
        Self {
            nv,
            joints: n,
            pairs,
            omi: vec![Placement::identity(); n],
            local_frames: vec![LocalFrame::default(); n],
            v_local: vec![Motion::zero(); n],
            a_local: vec![Motion::zero(); n],
            f_local: vec![Force::zero(); n],
            c_local: vec![Motion::zero(); n],
            ic: vec![OriginInertia::default(); n],
            ia: vec![ArticulatedInertia::default(); n],
            pa: vec![Force::zero(); n],
            pair_sc: vec![Default::default(); pairs],
            pair_v: vec![Mot2::default(); pairs],
            pair_a: vec![Mot2::default(); pairs],
            pair_f: vec![Frc2::default(); pairs],
            pair_omi: vec![Placement2::default(); pairs],
            pair_ic: vec![Origin2::default(); pairs],
            pair_c: vec![Mot2::default(); pairs],
            pair_ia: vec![Artic2::default(); pairs],
            pair_pa: vec![Frc2::default(); pairs],
            pair_u: vec![Frc2::default(); pairs],
            pair_dinv: vec![F2::default(); pairs],
            pair_bias: vec![F2::default(); pairs],
            aba_u: vec![Force::zero(); n],
            aba_dinv: vec![0.0; n],
            aba_bias: vec![0.0; n],
            j: Matrix6xX::zeros(nv),
            m: DMatrix::zeros(nv, nv),
            tau: DVector::zeros(nv),
            ddq: DVector::zeros(nv),
            ag: Matrix6xX::zeros(nv),
            hg: Vector6::zeros(),
            dag_v: Vector6::zeros(),
            com: Vector3::zeros(),
            jcom: Matrix3xX::zeros(nv),
            subtree_mass: vec![0.0; n],
            subtree_mc: vec![Vector3::zeros(); n],
        }
    }

    /// World placement of each joint frame, filled by [`crate::forward_kinematics`],
    /// [`crate::compute_all_terms`], [`crate::center_of_mass`], [`crate::jacobian_center_of_mass`]
    /// and [`crate::ccrba()`] (the local-frame algorithms `crba`, `rnea` and `aba` do not compute
    /// it).
    pub fn joint_placements(&self) -> &[Placement] {
        &self.omi
    }

    /// The world-frame joint Jacobian: column `k` is the motion of the world-fixed frame
    /// coinciding with the world frame induced by unit velocity `v_k` (filled by
    /// [`crate::forward_kinematics`], [`crate::compute_all_terms`],
    /// [`crate::jacobian_center_of_mass`] and [`crate::ccrba()`]).
    pub fn joint_jacobians(&self) -> &Matrix6xX<f64> {
        &self.j
    }

    /// The joint-space mass matrix `M(q)`, full and symmetric (filled by [`crate::crba()`] and
    /// [`crate::compute_all_terms`]).
    pub fn mass_matrix(&self) -> &DMatrix<f64> {
        &self.m
    }

    /// Generalized forces from the last inverse-dynamics call ([`crate::rnea()`],
    /// [`crate::nonlinear_effects`], [`crate::generalized_gravity`], and the nonlinear effects of
    /// [`crate::compute_all_terms`]).
    pub fn tau(&self) -> &DVector<f64> {
        &self.tau
    }

    /// Generalized accelerations from the last [`crate::aba()`] call.
    pub fn ddq(&self) -> &DVector<f64> {
        &self.ddq
    }

    /// The centroidal momentum matrix `A_g` (filled by [`crate::ccrba()`]).
    pub fn centroidal_map(&self) -> &Matrix6xX<f64> {
        &self.ag
    }

    /// The centroidal momentum `h_g = A_g v = [l; k]` (filled by [`crate::ccrba()`]).
    pub fn centroidal_momentum(&self) -> &Vector6<f64> {
        &self.hg
    }

    /// The centroidal drift `(dA_g/dt) v` (filled by [`crate::centroidal_drift`]).
    pub fn centroidal_drift(&self) -> &Vector6<f64> {
        &self.dag_v
    }

    /// The centre of mass in the world frame (filled by [`crate::center_of_mass`],
    /// [`crate::jacobian_center_of_mass`], [`crate::ccrba()`], [`crate::centroidal_drift`] and
    /// [`crate::centroidal_momentum_rate`]).
    pub fn com(&self) -> &Vector3<f64> {
        &self.com
    }

    /// The centre-of-mass Jacobian, world axes (filled by [`crate::jacobian_center_of_mass`]).
    pub fn com_jacobian(&self) -> &Matrix3xX<f64> {
        &self.jcom
    }

    /// Checks that this workspace was built for `model`.
    pub(crate) fn check(&self, model: &Model) -> Result<(), ModelError> {
        if self.nv != model.nv
            || self.joints != model.joints.len()
            || self.pairs != model.schedule.pairs.len()
        {
            return Err(ModelError::DataModelMismatch);
        }
        Ok(())
    }
}
