//! The tasks' Jacobians at one configuration: one CCRBA pass gives `A_g(q)`, `c(q)`, and
//! from its joint placements and world joint Jacobian the feet's positions and linear
//! Jacobians.

use centroidal_dynamics::CentroidalState;
use centroidal_dynamics::validate::check_dimension;
use nalgebra::{DMatrix, Matrix3, Matrix3xX, Matrix6xX, Vector3};
use solo12_model::{ccrba, forward_kinematics};

use crate::error::IkError;
use crate::solver::{DiffIk, base_rotation};

/// The task Jacobians at one configuration, as the solver uses them (see [`DiffIk::linearize`]).
#[derive(Clone, Copy, Debug)]
pub struct Linearization<'a> {
    /// Centroidal momentum matrix `A_g(q)` (6×nv; rows `l` then `k`, world axes, about the CoM).
    pub momentum: &'a Matrix6xX<f64>,
    /// Centre of mass `c(q)` (world, m).
    pub com: Vector3<f64>,
    /// Base rotation `R(q)` (world from base).
    pub base_rotation: Matrix3<f64>,
    /// Foot frame positions `p_f(q)` (world, m), in foot order.
    pub foot_positions: &'a [Vector3<f64>],
    /// Foot frame linear Jacobians (3×nv, world axes: `ṗ_f = J_f v`, the linear rows of the
    /// `LocalWorldAligned` frame Jacobian).
    pub foot_jacobians: &'a [Matrix3xX<f64>],
    nv: usize,
    joint_columns: &'a [(usize, usize)],
}

impl Linearization<'_> {
    /// The base orientation task's Jacobian `J_R = [0₃ R 0]` (3×nv): world angular velocity of
    /// the base. Allocates (a diagnostic; the step uses `J_Rᵀ J_R = I` directly).
    #[must_use]
    pub fn orientation_jacobian(&self) -> Matrix3xX<f64> {
        let mut j = Matrix3xX::zeros(self.nv);
        j.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&self.base_rotation);
        j
    }

    /// The posture task's Jacobian (joints×nv): the selection of the joint rates. Allocates.
    #[must_use]
    pub fn posture_jacobian(&self) -> DMatrix<f64> {
        let mut j = DMatrix::zeros(self.joint_columns.len(), self.nv);
        for (r, &(_, iv)) in self.joint_columns.iter().enumerate() {
            j[(r, iv)] = 1.0;
        }
        j
    }
}

impl DiffIk {
    /// Fills the workspace at `q` (a checked state): `A_g`, CoM, base rotation, and from the
    /// same placement pass the foot positions `p_f = oM_i · iM_f` and linear Jacobians: for
    /// each velocity column `k` moving the foot, with `(v_O, ω)` the world joint Jacobian
    /// column (velocity of the point at the world origin, angular velocity),
    /// `J_f[:, k] = v_O + ω × p_f`. A state just linearized is not linearized again.
    pub(crate) fn linearize_into(&mut self, q: &[f64], v: &[f64]) -> Result<(), IkError> {
        if self.linearized && self.linearized_q[..] == *q && self.linearized_v[..] == *v {
            return Ok(());
        }
        // Unset while the workspace is rewritten: an error below leaves it unset.
        self.linearized = false;
        let ag = ccrba(&self.model, &mut self.data, q, v)?;
        self.rows.set_momentum(ag);
        self.com = *self.data.com();
        let placements = self.data.joint_placements();
        let columns = self.data.joint_jacobians();
        for (k, (joint, placement)) in self.foot_frames.iter().enumerate() {
            let p = placements[*joint].compose(placement).translation;
            self.foot_pos[k] = p;
            for &c in &self.foot_support[k] {
                let col = columns.column(c);
                let lin = Vector3::new(col[0], col[1], col[2])
                    + Vector3::new(col[3], col[4], col[5]).cross(&p);
                self.rows.set_foot_column(k, c, &lin);
            }
        }
        self.rotation = base_rotation(q).to_rotation_matrix().into_inner();
        self.start = self.last_centroidal_state();
        self.linearized_q.copy_from_slice(q);
        self.linearized_v.copy_from_slice(v);
        self.linearized = true;
        Ok(())
    }

    /// The task Jacobians at `q` (`v` only enters the momentum the CCRBA also computes).
    ///
    /// # Errors
    /// [`IkError::DimensionMismatch`], [`IkError::NonFinite`], [`IkError::DegenerateQuaternion`].
    pub fn linearize(&mut self, q: &[f64], v: &[f64]) -> Result<Linearization<'_>, IkError> {
        self.check_state(q, v)?;
        self.linearize_into(q, v)?;
        // The step reads the Jacobians by rows; the matrices are filled for this view only.
        self.rows.momentum_into(&mut self.ag);
        for (k, jac) in self.foot_jac.iter_mut().enumerate() {
            self.rows.foot_into(k, jac);
        }
        Ok(Linearization {
            momentum: &self.ag,
            com: self.com,
            base_rotation: self.rotation,
            foot_positions: &self.foot_pos,
            foot_jacobians: &self.foot_jac,
            nv: self.nv,
            joint_columns: &self.joint_columns,
        })
    }

    /// The centroidal state of `(q, v)`: `c(q)` and `A_g(q) v` (world axes, about the CoM).
    /// Allocates nothing.
    ///
    /// # Errors
    /// As [`DiffIk::linearize`].
    pub fn centroidal_state(&mut self, q: &[f64], v: &[f64]) -> Result<CentroidalState, IkError> {
        self.check_state(q, v)?;
        ccrba(&self.model, &mut self.data, q, v)?;
        Ok(self.last_centroidal_state())
    }

    /// The composite yaw inertia at `q` (kg·m²): the vertical angular momentum about the CoM
    /// of the whole robot turning rigidly at 1 rad/s about world z (base angular velocity
    /// `R(q)ᵀ e_z` in the base frame, joints still), `e_zᵀ A_g(q) v`. A turning motion's base
    /// at yaw rate `ψ̇` carries about `I_z ψ̇` of it. Allocates.
    ///
    /// # Errors
    /// As [`DiffIk::linearize`].
    pub fn yaw_inertia(&mut self, q: &[f64]) -> Result<f64, IkError> {
        let mut v = vec![0.0; self.nv];
        check_dimension("configuration q", self.nq, q.len())?;
        let local_z = base_rotation(q).inverse() * Vector3::z();
        v[3..6].copy_from_slice(local_z.as_slice());
        Ok(self.centroidal_state(q, &v)?.angular_momentum.z)
    }

    /// `c(q)` and `A_g(q) v` of the last CCRBA, read from the workspace.
    pub(crate) fn last_centroidal_state(&self) -> CentroidalState {
        let h = self.data.centroidal_momentum();
        CentroidalState {
            com: *self.data.com(),
            linear_momentum: Vector3::new(h[0], h[1], h[2]),
            angular_momentum: Vector3::new(h[3], h[4], h[5]),
        }
    }

    /// Writes the foot frame positions at `q` (world, m) into `out` (one per foot).
    ///
    /// # Errors
    /// As [`DiffIk::linearize`], and [`IkError::DimensionMismatch`] for `out`.
    pub fn foot_positions(&mut self, q: &[f64], out: &mut [Vector3<f64>]) -> Result<(), IkError> {
        self.check_configuration(q)?;
        check_dimension("foot positions", self.feet.len(), out.len())?;
        let kin = forward_kinematics(&self.model, &mut self.data, q)?;
        for (o, &f) in out.iter_mut().zip(&self.feet) {
            *o = kin.frame_placement(f)?.translation;
        }
        Ok(())
    }
}
