//! The reusable workspace of the algorithms: every buffer they need, allocated once per model.

use nalgebra::{DMatrix, DVector, Matrix3xX, Matrix6xX, Vector3, Vector6};

use crate::error::ModelError;
use crate::inertia::{ArticulatedInertia, OriginInertia};
use crate::lane::F2;
use crate::model::Model;
use crate::plan::Plan;
use crate::spatial::Placement;
use crate::vector::{Frc, Mot, Pose, SinCos};

/// Workspace and results of the algorithms for one [`Model`].
///
/// Build it once with [`Data::new`]; after that no algorithm of this crate allocates. Results are
/// read through the accessors; each documents the algorithm that fills it.
#[derive(Clone, Debug)]
pub struct Data {
    nq: usize,
    nv: usize,
    /// The order in which the passes visit the joints, one or two at a time.
    pub(crate) plan: Plan,
    /// World placement of each joint frame.
    pub(crate) omi: Vec<Placement>,
    /// Per work item of the plan (two lanes; a lone joint's value in both): `(sin, cos)` of a
    /// coordinate-axis joint's angle, or the local placement `λMi(q)` of any other joint (of a
    /// root free-flyer, its world placement).
    pub(crate) sin_cos: Vec<SinCos>,
    pub(crate) local: Vec<Pose<f64>>,
    /// Per item, its world placement `oMi`.
    pub(crate) world: Vec<Pose<F2>>,
    /// Per item, spatial velocity, acceleration and force of each body in its own joint frame
    /// (RNEA, ABA).
    pub(crate) v: Vec<Mot<F2>>,
    pub(crate) a: Vec<Mot<F2>>,
    pub(crate) f: Vec<Frc<F2>>,
    /// Per item, the velocity-product acceleration `c_i = v_i ×m (S_i q̇_i)`, own frame (ABA).
    pub(crate) c: Vec<Mot<F2>>,
    /// Per item, the composite inertia of each subtree about its joint frame's origin (CRBA,
    /// CCRBA).
    pub(crate) ic: Vec<OriginInertia<F2>>,
    /// Per item, ABA's articulated inertia and bias force of each subtree (own frame),
    /// `U_i = I^A_i S_i`, `D_i⁻¹` and `u_i = τ_i − S_iᵀ p^A_i`.
    pub(crate) ia: Vec<ArticulatedInertia<F2>>,
    pub(crate) pa: Vec<Frc<F2>>,
    pub(crate) u: Vec<Frc<F2>>,
    pub(crate) dinv: Vec<F2>,
    pub(crate) bias: Vec<F2>,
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
    /// Allocates a workspace for `model`, and plans the order of its passes. Its largest buffer
    /// is the nv × nv mass matrix, at most [`crate::limits::MAX_NV`]² entries (128 MiB).
    pub fn new(model: &Model) -> Self {
        Self::planned(model, Plan::new(model))
    }

    /// Allocates a workspace for `model` that runs its passes in the order of `plan`.
    pub(crate) fn planned(model: &Model, plan: Plan) -> Self {
        let n = model.joints.len();
        let nv = model.nv;
        let items = plan.items.len();
        Self {
            nq: model.nq,
            nv,
            plan,
            omi: vec![Placement::identity(); n],
            sin_cos: vec![SinCos::default(); items],
            local: vec![Pose::from(&Placement::identity()); items],
            world: vec![Pose::default(); items],
            v: vec![Mot::default(); items],
            a: vec![Mot::default(); items],
            f: vec![Frc::default(); items],
            c: vec![Mot::default(); items],
            ic: vec![OriginInertia::default(); items],
            ia: vec![ArticulatedInertia::default(); items],
            pa: vec![Frc::default(); items],
            u: vec![Frc::default(); items],
            dinv: vec![F2::default(); items],
            bias: vec![F2::default(); items],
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

    /// Runs `pass` with the plan beside the workspace it fills.
    #[inline(always)]
    pub(crate) fn with_plan<R>(&mut self, pass: impl FnOnce(&Plan, &mut Data) -> R) -> R {
        let plan = std::mem::take(&mut self.plan);
        let result = pass(&plan, self);
        self.plan = plan;
        result
    }

    /// Checks that this workspace was built for `model`.
    pub(crate) fn check(&self, model: &Model) -> Result<(), ModelError> {
        if self.nq != model.nq || self.nv != model.nv || self.omi.len() != model.joints.len() {
            return Err(ModelError::DataModelMismatch);
        }
        Ok(())
    }
}
