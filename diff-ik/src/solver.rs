//! The weighted damped least-squares step: tasks, normal equations, integration on the manifold.
//!
//! See the crate documentation for the tasks' equations. One [`DiffIk::step`]:
//! 1. checks the sizes and finiteness of every input (an error leaves `q`, `v` untouched);
//! 2. one CCRBA pass at `q_i`: `A_g(q_i)`, `c(q_i)`, and from its joint placements and world
//!    joint Jacobian the foot positions `p_f(q_i)` and linear Jacobians (world axes);
//! 3. the desired task velocities, with feedback on the errors at `t_i` and clamped;
//! 4. `H = Σ_i w_i J_iᵀ J_i + λ I`, `g = Σ_i w_i J_iᵀ ẋ_i`, `H v = g` by an in-place Cholesky
//!    (nv×nv, preallocated); if `v` leaves the velocity bounds, `λ` grows ×10 up to
//!    `max_damping`, and past it `v` is scaled down to the bounds;
//! 5. `q_{i+1} = integrate(q_i, v dt)`, `v_{i+1} = v`.

use centroidal_dynamics::{CentroidalState, CentroidalTarget, GRAVITY, KinematicsStatus};
use nalgebra::{DMatrix, Matrix3, Matrix3xX, Matrix6xX, Quaternion, UnitQuaternion, Vector3};
use solo12_model::{
    BaseKind, Data, FrameId, JointKind, Model, Placement, Solo12, ccrba, forward_kinematics,
    integrate,
};

use crate::cholesky;
use crate::error::IkError;
use crate::settings::IkSettings;
use crate::task_blocks::{FootBlocks, MomentumBlock};

/// The target of one foot at the instant `t_{i+1}` a step advances to (world axes).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FootTarget {
    /// Reference position of the foot frame at `t_{i+1}` (m).
    pub position: Vector3<f64>,
    /// Reference velocity over the step, `(p_ref(t_{i+1}) − p_ref(t_i)) / dt` (m/s); zero in
    /// stance. `position − dt·velocity` is the reference at `t_i` the feedback compares with.
    pub velocity: Vector3<f64>,
    /// Whether the foot is in stance (weight `w_stance`) or in swing (`w_swing`).
    pub in_contact: bool,
}

impl FootTarget {
    /// A planted foot at `position`.
    #[must_use]
    pub fn stance(position: Vector3<f64>) -> Self {
        Self {
            position,
            velocity: Vector3::zeros(),
            in_contact: true,
        }
    }

    /// A swinging foot at `position` moving with `velocity`.
    #[must_use]
    pub fn swing(position: Vector3<f64>, velocity: Vector3<f64>) -> Self {
        Self {
            position,
            velocity,
            in_contact: false,
        }
    }
}

/// Every target of one step: the centroidal target, the base orientation and the feet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepTargets<'a> {
    /// CoM, linear and angular momentum at `t_{i+1}` (world axes, about the CoM). The linear
    /// momentum is the semi-implicit one of eq. (2c): `x_{i+1} = x_i + dt l_{i+1} / m`.
    pub centroidal: CentroidalTarget,
    /// Reference base orientation at `t_{i+1}` (world from base).
    pub base_orientation: UnitQuaternion<f64>,
    /// Reference base angular velocity over the step (world axes, rad/s); zero to hold.
    pub base_angular_velocity: Vector3<f64>,
    /// One target per foot, in the solver's foot order.
    pub feet: &'a [FootTarget],
}

/// What one step did.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepReport {
    /// [`KinematicsStatus::Tracked`], or [`KinematicsStatus::Damped`] if a task velocity or the
    /// solution was bounded, the damping had to grow, or an error exceeded
    /// `tracking_tolerance`.
    pub status: KinematicsStatus,
    /// The damping `λ` of the accepted solution.
    pub damping: f64,
    /// Whether a desired task velocity or the solution velocity was clamped.
    pub clamped: bool,
    /// Largest foot position error `‖p_ref(t_i) − p_f(q_i)‖` at the start of the step (m).
    pub max_foot_error: f64,
    /// CoM error `‖x_ref(t_i) − c(q_i)‖` at the start of the step (m).
    pub com_error: f64,
    /// Base orientation error `‖log(R_ref(t_i) R(q_i)ᵀ)‖` at the start of the step (rad).
    pub orientation_error: f64,
    /// The centroidal state the step started from, `c(q_i)` and `A_g(q_i) v_i` (world axes,
    /// about the CoM): what [`DiffIk::centroidal_state`] gives at the step's input, computed
    /// anyway to linearize.
    pub start: CentroidalState,
}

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

/// Differential inverse kinematics of a floating-base robot: a workspace built once, and a
/// [`step`](Self::step) that allocates nothing.
#[derive(Clone, Debug)]
pub struct DiffIk {
    model: Model,
    data: Data,
    settings: IkSettings,
    feet: Vec<FrameId>,
    foot_names: Vec<String>,
    /// Per foot, the sorted velocity columns that move it.
    foot_support: Vec<Vec<usize>>,
    /// Per foot, its parent joint and its placement in that joint's frame.
    foot_frames: Vec<(usize, Placement)>,
    /// Per actuated joint, `(idx_q, idx_v)`.
    joint_columns: Vec<(usize, usize)>,
    posture: Vec<f64>,
    mass: f64,
    nq: usize,
    nv: usize,
    // Workspace.
    /// `A_g` and the feet's Jacobians as matrices, for [`DiffIk::linearize`] only (copied
    /// from `ag_rows` and `foot_rows` when it is called).
    ag: Matrix6xX<f64>,
    foot_jac: Vec<Matrix3xX<f64>>,
    com: Vector3<f64>,
    rotation: Matrix3<f64>,
    foot_pos: Vec<Vector3<f64>>,
    /// The centroidal state at the linearization point, and that point: a step from the
    /// configuration just linearized (for [`DiffIk::ballistic_target`]) reuses it.
    start: CentroidalState,
    linearized: bool,
    linearized_q: Vec<f64>,
    linearized_v: Vec<f64>,
    /// The SIMD instruction set of the dense kernels, detected once.
    arch: pulp::Arch,
    /// `A_g` by rows (6 × nv, stride `cholesky::stride(nv)`, zero padding).
    ag_rows: Vec<f64>,
    /// The feet's Jacobians by rows, three per foot in foot order (same stride, zero outside
    /// each foot's columns).
    foot_rows: Vec<f64>,
    /// The normal equations' matrix with the damping, then its Cholesky factor (by rows of
    /// stride `cholesky::stride(nv)`, lower triangle used), and in row `nv` their right-hand
    /// side `g`, then `L⁻¹ g`.
    h: Vec<f64>,
    /// Per foot, the desired velocity and the weight of its task.
    foot_tasks: Vec<(Vector3<f64>, f64)>,
    /// `1/L_jj` of the factor of `h`.
    inv_diag: Vec<f64>,
    sol: Vec<f64>,
    v_dt: Vec<f64>,
    q_next: Vec<f64>,
}

fn check_finite(what: &'static str, x: &[f64]) -> Result<(), IkError> {
    match x.iter().position(|a| !a.is_finite()) {
        Some(index) => Err(IkError::NonFinite { what, index }),
        None => Ok(()),
    }
}

fn check_len(what: &'static str, expected: usize, actual: usize) -> Result<(), IkError> {
    if expected == actual {
        Ok(())
    } else {
        Err(IkError::DimensionMismatch {
            what,
            expected,
            actual,
        })
    }
}

fn check_quaternion(what: &'static str, x: &[f64]) -> Result<(), IkError> {
    check_finite(what, x)?;
    let norm = x.iter().map(|a| a * a).sum::<f64>().sqrt();
    if norm < 1e-6 {
        return Err(IkError::DegenerateQuaternion { what, norm });
    }
    Ok(())
}

/// Fills `m` from its rows, held in `rows` with the stride `ld`.
fn copy_rows<R: nalgebra::Dim>(
    rows: &[f64],
    ld: usize,
    m: &mut nalgebra::OMatrix<f64, R, nalgebra::Dyn>,
) where
    nalgebra::DefaultAllocator: nalgebra::allocator::Allocator<R, nalgebra::Dyn>,
{
    let n = m.ncols();
    for (r, row) in rows.chunks_exact(ld).take(m.nrows()).enumerate() {
        for (c, &a) in row[..n].iter().enumerate() {
            m[(r, c)] = a;
        }
    }
}

/// Scales `x` down to norm `max` if longer; returns whether it did.
fn clamp_norm(x: &mut Vector3<f64>, max: f64) -> bool {
    let n = x.norm();
    if n > max {
        *x *= max / n;
        true
    } else {
        false
    }
}

/// The base rotation of a checked configuration (quaternion normalized).
fn base_rotation(q: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]))
}

impl DiffIk {
    /// A solver for `model` (floating base) tracking the foot frames `feet` (in this order),
    /// regularized towards the joint positions of `default_posture` (an nq configuration; its
    /// base part is ignored).
    ///
    /// # Errors
    /// [`IkError::InvalidSetting`], [`IkError::FixedBase`], [`IkError::NoFeet`],
    /// [`IkError::Model`] for an unknown frame, [`IkError::FootFixedToWorld`], [`IkError::DimensionMismatch`] /
    /// [`IkError::NonFinite`] / [`IkError::DegenerateQuaternion`] for a bad posture.
    pub fn new(
        model: Model,
        feet: &[FrameId],
        default_posture: &[f64],
        settings: IkSettings,
    ) -> Result<Self, IkError> {
        settings.validate()?;
        let root = model.joints().first().ok_or(IkError::FixedBase)?;
        if model.base() != BaseKind::Floating
            || root.kind != JointKind::FreeFlyer
            || root.idx_q != 0
            || root.idx_v != 0
        {
            return Err(IkError::FixedBase);
        }
        if feet.is_empty() {
            return Err(IkError::NoFeet);
        }
        let (nq, nv) = (model.nq(), model.nv());
        check_len("default posture", nq, default_posture.len())?;
        check_quaternion("default posture", default_posture)?;
        let mut foot_support = Vec::with_capacity(feet.len());
        let mut foot_names = Vec::with_capacity(feet.len());
        let mut foot_frames = Vec::with_capacity(feet.len());
        for &f in feet {
            let frame = model.frame(f)?;
            foot_names.push(frame.name.clone());
            let joint = frame.joint.ok_or_else(|| IkError::FootFixedToWorld {
                name: frame.name.clone(),
            })?;
            foot_frames.push((joint, frame.placement));
            let mut cols = Vec::new();
            let mut joint = frame.joint;
            while let Some(i) = joint {
                let j = &model.joints()[i];
                cols.extend(j.idx_v..j.idx_v + j.kind.nv());
                joint = j.parent;
            }
            cols.sort_unstable();
            foot_support.push(cols);
        }
        let joint_columns = model
            .joints()
            .iter()
            .filter(|j| j.kind != JointKind::FreeFlyer)
            .map(|j| (j.idx_q, j.idx_v))
            .collect();
        let data = Data::new(&model);
        let mass = model.total_mass();
        Ok(Self {
            data,
            settings,
            feet: feet.to_vec(),
            foot_names,
            foot_support,
            foot_frames,
            joint_columns,
            posture: default_posture.to_vec(),
            mass,
            nq,
            nv,
            ag: Matrix6xX::zeros(nv),
            com: Vector3::zeros(),
            rotation: Matrix3::identity(),
            foot_jac: vec![Matrix3xX::zeros(nv); feet.len()],
            foot_pos: vec![Vector3::zeros(); feet.len()],
            start: CentroidalState {
                com: Vector3::zeros(),
                linear_momentum: Vector3::zeros(),
                angular_momentum: Vector3::zeros(),
            },
            linearized: false,
            linearized_q: vec![0.0; nq],
            linearized_v: vec![0.0; nv],
            arch: pulp::Arch::new(),
            ag_rows: vec![0.0; 6 * cholesky::stride(nv)],
            foot_rows: vec![0.0; 3 * feet.len() * cholesky::stride(nv)],
            h: vec![0.0; (nv + 1) * cholesky::stride(nv)],
            foot_tasks: vec![(Vector3::zeros(), 0.0); feet.len()],
            inv_diag: vec![0.0; nv],
            sol: vec![0.0; nv],
            v_dt: vec![0.0; nv],
            q_next: vec![0.0; nq],
            model,
        })
    }

    /// The solver for Solo12: its four feet (`FL_FOOT FR_FOOT HL_FOOT HR_FOOT`) and its SRDF
    /// standing pose as the default posture.
    ///
    /// # Errors
    /// As [`DiffIk::new`] (only for invalid `settings` in practice).
    pub fn solo12(settings: IkSettings) -> Result<Self, IkError> {
        let solo = Solo12::new()?;
        Self::new(solo.model, &solo.feet, solo.standing.as_slice(), settings)
    }

    /// The model.
    #[must_use]
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &IkSettings {
        &self.settings
    }

    /// The foot frames, in the order of [`StepTargets::feet`].
    #[must_use]
    pub fn feet(&self) -> &[FrameId] {
        &self.feet
    }

    /// The foot frames' names, in foot order.
    #[must_use]
    pub fn foot_names(&self) -> &[String] {
        &self.foot_names
    }

    /// Number of generalized positions.
    #[must_use]
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Number of generalized velocities.
    #[must_use]
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// The default posture (an nq configuration; only its joints are used).
    #[must_use]
    pub fn default_posture(&self) -> &[f64] {
        &self.posture
    }

    /// Replaces the default posture.
    ///
    /// # Errors
    /// [`IkError::DimensionMismatch`], [`IkError::NonFinite`], [`IkError::DegenerateQuaternion`].
    pub fn set_default_posture(&mut self, posture: &[f64]) -> Result<(), IkError> {
        check_len("default posture", self.nq, posture.len())?;
        check_quaternion("default posture", posture)?;
        self.posture.copy_from_slice(posture);
        Ok(())
    }

    fn check_state(&self, q: &[f64], v: &[f64]) -> Result<(), IkError> {
        check_len("q", self.nq, q.len())?;
        check_len("v", self.nv, v.len())?;
        check_finite("q", q)?;
        check_quaternion("base quaternion of q", &q[3..7])?;
        check_finite("v", v)
    }

    /// Fills the workspace at `q`: `A_g`, CoM, base rotation, and from the same placement pass
    /// the foot positions `p_f = oM_i · iM_f` and linear Jacobians: for each velocity column `k`
    /// moving the foot, with `(v_O, ω)` the world joint Jacobian column (velocity of the point
    /// at the world origin, angular velocity), `J_f[:, k] = v_O + ω × p_f`.
    fn linearize_into(&mut self, q: &[f64], v: &[f64]) -> Result<(), IkError> {
        if self.linearized && self.linearized_q[..] == *q && self.linearized_v[..] == *v {
            return Ok(());
        }
        // Unset while the workspace is rewritten: an error below leaves it unset.
        self.linearized = false;
        let ag = ccrba(&self.model, &mut self.data, q, v)?;
        let ld = cholesky::stride(self.nv);
        for (b, col) in ag.column_iter().enumerate() {
            for (r, &a) in col.iter().enumerate() {
                self.ag_rows[r * ld + b] = a;
            }
        }
        self.com = *self.data.com();
        let placements = self.data.joint_placements();
        let columns = self.data.joint_jacobians();
        for (k, (joint, placement)) in self.foot_frames.iter().enumerate() {
            let p = placements[*joint].compose(placement).translation;
            self.foot_pos[k] = p;
            let rows = &mut self.foot_rows[3 * k * ld..3 * (k + 1) * ld];
            for &c in &self.foot_support[k] {
                let col = columns.column(c);
                let lin = Vector3::new(col[0], col[1], col[2])
                    + Vector3::new(col[3], col[4], col[5]).cross(&p);
                rows[c] = lin.x;
                rows[ld + c] = lin.y;
                rows[2 * ld + c] = lin.z;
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
        // The step reads the Jacobians by rows; the matrices are laid out for this view only.
        let ld = cholesky::stride(self.nv);
        copy_rows(&self.ag_rows, ld, &mut self.ag);
        for (jac, rows) in self
            .foot_jac
            .iter_mut()
            .zip(self.foot_rows.chunks_exact(3 * ld))
        {
            copy_rows(rows, ld, jac);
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

    /// The centroidal state of `(q, v)`: `c(q)` and `A_g(q) v`. Allocates nothing.
    ///
    /// # Errors
    /// As [`DiffIk::linearize`].
    pub fn centroidal_state(&mut self, q: &[f64], v: &[f64]) -> Result<CentroidalState, IkError> {
        self.check_state(q, v)?;
        ccrba(&self.model, &mut self.data, q, v)?;
        Ok(self.last_centroidal_state())
    }

    /// The state the centroidal dynamics lead to at `time`, one step `dt` after `(q, v)`, with
    /// no contact wrench (a flight phase): eq. (2) with `f = 0`, `τ = 0`,
    /// `l_{i+1} = l_i + m g dt`, `k_{i+1} = k_i`, `x_{i+1} = x_i + dt l_{i+1} / m`, from
    /// `(x_i, l_i, k_i) = (c(q), A_g(q) v)` (world axes, about the CoM). What a ballistic
    /// step of [`PlanStepper`](crate::PlanStepper) steers towards; a step from this `(q, v)`
    /// reuses the linearization it computes.
    ///
    /// # Errors
    /// [`IkError::DimensionMismatch`], [`IkError::NonFinite`], [`IkError::DegenerateQuaternion`].
    pub fn ballistic_target(
        &mut self,
        q: &[f64],
        v: &[f64],
        time: f64,
    ) -> Result<CentroidalTarget, IkError> {
        self.check_state(q, v)?;
        check_finite("target time", &[time])?;
        self.linearize_into(q, v)?;
        Ok(self.ballistic_continuation(time))
    }

    /// [`DiffIk::ballistic_target`] from the linearization point.
    fn ballistic_continuation(&self, time: f64) -> CentroidalTarget {
        let (dt, m) = (self.settings.dt, self.mass);
        let linear_momentum = self.start.linear_momentum + GRAVITY * (m * dt);
        CentroidalTarget {
            time,
            com: self.start.com + linear_momentum * (dt / m),
            linear_momentum,
            angular_momentum: self.start.angular_momentum,
        }
    }

    /// `c(q)` and `A_g(q) v` of the last CCRBA, read from the workspace.
    fn last_centroidal_state(&self) -> CentroidalState {
        let h = self.data.centroidal_momentum();
        CentroidalState {
            com: *self.data.com(),
            linear_momentum: Vector3::new(h[0], h[1], h[2]),
            angular_momentum: Vector3::new(h[3], h[4], h[5]),
        }
    }

    /// The robot at rest in its default posture, lowered so that its lowest foot frame is
    /// `clearance` above the ground plane `z = 0` (for ball feet, the ball radius: the balls
    /// then touch the ground). Returns `(q, v)` with `v = 0`. Allocates; for setting up.
    ///
    /// # Errors
    /// As [`DiffIk::foot_positions`], and [`IkError::NonFinite`] for a non-finite `clearance`.
    pub fn at_rest_on_ground(&mut self, clearance: f64) -> Result<(Vec<f64>, Vec<f64>), IkError> {
        check_finite("ground clearance", &[clearance])?;
        let mut q = self.posture.clone();
        let mut feet = vec![Vector3::zeros(); self.feet.len()];
        self.foot_positions(&q, &mut feet)?;
        let lowest = feet.iter().map(|f| f.z).fold(f64::INFINITY, f64::min);
        if lowest.is_finite() {
            q[2] -= lowest - clearance;
        }
        Ok((q, vec![0.0; self.nv]))
    }

    /// Writes the foot frame positions at `q` (world, m) into `out` (one per foot).
    ///
    /// # Errors
    /// As [`DiffIk::linearize`], and [`IkError::DimensionMismatch`] for `out`.
    pub fn foot_positions(&mut self, q: &[f64], out: &mut [Vector3<f64>]) -> Result<(), IkError> {
        check_len("q", self.nq, q.len())?;
        check_finite("q", q)?;
        check_quaternion("base quaternion of q", &q[3..7])?;
        check_len("foot positions", self.feet.len(), out.len())?;
        let kin = forward_kinematics(&self.model, &mut self.data, q)?;
        for (o, &f) in out.iter_mut().zip(&self.feet) {
            *o = kin.frame_placement(f)?.translation;
        }
        Ok(())
    }

    fn check_targets(&self, t: &StepTargets<'_>) -> Result<(), IkError> {
        let c = &t.centroidal;
        check_finite("centroidal target time", &[c.time])?;
        check_finite("target CoM", c.com.as_slice())?;
        check_finite("target linear momentum", c.linear_momentum.as_slice())?;
        check_finite("target angular momentum", c.angular_momentum.as_slice())?;
        check_quaternion(
            "target base orientation",
            t.base_orientation.as_ref().coords.as_slice(),
        )?;
        check_finite(
            "target base angular velocity",
            t.base_angular_velocity.as_slice(),
        )?;
        check_len("foot targets", self.feet.len(), t.feet.len())?;
        for (k, f) in t.feet.iter().enumerate() {
            if let Some(i) = f.position.iter().position(|a| !a.is_finite()) {
                return Err(IkError::NonFinite {
                    what: "foot target position (index foot·3 + axis)",
                    index: 3 * k + i,
                });
            }
            if let Some(i) = f.velocity.iter().position(|a| !a.is_finite()) {
                return Err(IkError::NonFinite {
                    what: "foot target velocity (index foot·3 + axis)",
                    index: 3 * k + i,
                });
            }
        }
        Ok(())
    }

    fn within_bounds(&self, x: &[f64]) -> bool {
        let s = &self.settings;
        if x.iter().any(|a| !a.is_finite()) {
            return false;
        }
        let lin = Vector3::new(x[0], x[1], x[2]).norm();
        let ang = Vector3::new(x[3], x[4], x[5]).norm();
        lin <= s.max_base_speed
            && ang <= s.max_base_rate
            && x[6..].iter().all(|a| a.abs() <= s.max_joint_rate)
    }

    /// Scales the solution into the velocity bounds (zero if not finite).
    fn scale_into_bounds(&mut self) {
        let s = self.settings;
        if self.sol.iter().any(|a| !a.is_finite()) {
            self.sol.fill(0.0);
            return;
        }
        let x = &self.sol;
        let lin = Vector3::new(x[0], x[1], x[2]).norm();
        let ang = Vector3::new(x[3], x[4], x[5]).norm();
        let joint = x[6..].iter().fold(0.0_f64, |m, a| m.max(a.abs()));
        let mut f = 1.0_f64;
        for (value, bound) in [
            (lin, s.max_base_speed),
            (ang, s.max_base_rate),
            (joint, s.max_joint_rate),
        ] {
            if value > bound {
                f = f.min(bound / value);
            }
        }
        for a in &mut self.sol {
            *a *= f;
        }
    }

    /// Writes the normal equations without the damping, `H = Σ_i w_i J_iᵀ J_i` and
    /// `g = Σ_i w_i J_iᵀ ẋ_i`, into `h` (by rows of stride `cholesky::stride(nv)`: `H`'s lower
    /// triangle, then `g` in row `nv`), from the linearization and the desired task
    /// velocities: the momentum `desired_momentum`, the base angular velocity `w_body` (base
    /// frame), the feet's `foot_tasks`, the posture's at `q`.
    fn assemble(&mut self, desired_momentum: &[f64; 6], w_body: &Vector3<f64>, q: &[f64]) {
        let s = &self.settings;
        let n = self.nv;
        let ld = cholesky::stride(n);
        let (wl, wk) = (s.w_linear_momentum, s.w_angular_momentum);
        let (h, g) = self.h.split_at_mut(n * ld);
        let g = &mut g[..n];
        // The first term: it writes the lower triangle of H and all of g.
        MomentumBlock {
            h,
            g,
            a_rows: &self.ag_rows,
            w: [wl, wl, wl, wk, wk, wk],
            desired: *desired_momentum,
            n,
            ld,
        }
        .write(self.arch);
        FootBlocks {
            h,
            g,
            rows: &self.foot_rows,
            support: &self.foot_support,
            tasks: &self.foot_tasks,
            ld,
        }
        .add(self.arch);
        for i in 0..3 {
            h[(3 + i) * ld + 3 + i] += s.w_orientation;
            g[3 + i] += s.w_orientation * w_body[i];
        }
        // Posture: q̇_j = K_q (q_default − q) on each joint.
        for &(iq, iv) in &self.joint_columns {
            h[iv * ld + iv] += s.w_posture;
            g[iv] += s.w_posture * s.k_posture * (self.posture[iq] - q[iq]);
        }
    }

    /// Advances `q`, `v` by one step `dt` towards `targets` (at `t_{i+1}`). Allocates nothing.
    ///
    /// On error, `q` and `v` are untouched. On success they are finite: `q` is the integrated
    /// configuration, `v` the (possibly damped and bounded) velocity of the step.
    ///
    /// # Errors
    /// [`IkError::DimensionMismatch`], [`IkError::NonFinite`], [`IkError::DegenerateQuaternion`].
    pub fn step(
        &mut self,
        targets: &StepTargets<'_>,
        q: &mut [f64],
        v: &mut [f64],
    ) -> Result<StepReport, IkError> {
        self.step_with(targets, false, q, v)
    }

    /// [`DiffIk::step`] with `targets.centroidal` replaced, if `ballistic`, by the ballistic
    /// continuation of the state the step starts from (see [`IkSettings::ballistic_flight`]).
    pub(crate) fn step_with(
        &mut self,
        targets: &StepTargets<'_>,
        ballistic: bool,
        q: &mut [f64],
        v: &mut [f64],
    ) -> Result<StepReport, IkError> {
        self.check_state(q, v)?;
        self.check_targets(targets)?;
        self.linearize_into(q, v)?;
        let start = self.start;
        let s = self.settings;
        let (n, dt, m) = (self.nv, s.dt, self.mass);
        let mut clamped = false;

        // Centroidal task: l_des = l_ref + m K_com (x_ref − dt l_ref / m − c(q)), k_des = k_ref.
        let c = &if ballistic {
            self.ballistic_continuation(targets.centroidal.time)
        } else {
            targets.centroidal
        };
        let e_com = c.com - c.linear_momentum * (dt / m) - self.com;
        let mut fb_com = e_com * s.k_com;
        clamped |= clamp_norm(&mut fb_com, s.max_com_feedback_speed);
        let l_des = c.linear_momentum + fb_com * m;
        let k_des = c.angular_momentum;

        // Base orientation: ω_des = ω_ref + K_R log(R_ref(t_i) R(q)ᵀ), R_ref(t_i) = exp(−ω dt) R_ref.
        let r = base_rotation(q);
        let r_prev = UnitQuaternion::from_scaled_axis(-targets.base_angular_velocity * dt)
            * targets.base_orientation;
        let e_rot = (r_prev * r.inverse()).scaled_axis();
        let mut fb_rot = e_rot * s.k_orientation;
        clamped |= clamp_norm(&mut fb_rot, s.max_orientation_rate);
        let w_des = targets.base_angular_velocity + fb_rot;

        let mut max_foot_error = 0.0_f64;
        for (k, foot) in targets.feet.iter().enumerate() {
            // ẋ_des = v_ref + K_foot (p_ref − dt v_ref − p_f(q)), bounded in norm.
            let e = foot.position - foot.velocity * dt - self.foot_pos[k];
            max_foot_error = max_foot_error.max(e.norm());
            let mut des = foot.velocity + e * s.k_foot;
            clamped |= clamp_norm(&mut des, s.max_foot_speed);
            let w = if foot.in_contact {
                s.w_stance
            } else {
                s.w_swing
            };
            self.foot_tasks[k] = (des, w);
        }
        // J_R = [0 R 0]: J_Rᵀ J_R = I on the base angular block, J_Rᵀ ω = Rᵀ ω.
        let w_body = self.rotation.transpose() * w_des;
        let desired_momentum = [l_des.x, l_des.y, l_des.z, k_des.x, k_des.y, k_des.z];

        // Damped solve, damping grown until the velocity is within bounds. The factorization
        // overwrites H, so a retry (rare) assembles it again: cheaper over a plan than a copy
        // of H for every factorization.
        let ld = cholesky::stride(n);
        let mut lambda = s.damping;
        loop {
            self.assemble(&desired_momentum, &w_body, q);
            for i in 0..n {
                self.h[i * ld + i] += lambda;
            }
            let ok = cholesky::factor(&mut self.h, n, ld, &mut self.inv_diag);
            if ok {
                self.sol.copy_from_slice(&self.h[n * ld..n * ld + n]);
                cholesky::solve_upper(&self.h, n, ld, &self.inv_diag, &mut self.sol);
            }
            if ok && self.within_bounds(&self.sol) {
                break;
            }
            if lambda >= s.max_damping {
                if !ok {
                    self.sol.fill(0.0);
                }
                self.scale_into_bounds();
                clamped = true;
                break;
            }
            lambda = (lambda * 10.0).max(1e-4).min(s.max_damping);
        }

        for (o, a) in self.v_dt.iter_mut().zip(&self.sol) {
            *o = a * dt;
        }
        integrate(&self.model, q, &self.v_dt, &mut self.q_next)?;
        if self.q_next.iter().any(|a| !a.is_finite()) {
            // Unreachable with finite, bounded input; kept as a guard: stay in place.
            self.q_next.copy_from_slice(q);
            self.sol.fill(0.0);
            clamped = true;
        }
        q.copy_from_slice(&self.q_next);
        v.copy_from_slice(&self.sol);

        let com_error = (c.com - c.linear_momentum * (dt / m) - self.com).norm();
        let orientation_error = e_rot.norm();
        let damped = clamped
            || lambda > s.damping
            || max_foot_error > s.tracking_tolerance
            || com_error > s.tracking_tolerance;
        Ok(StepReport {
            status: if damped {
                KinematicsStatus::Damped
            } else {
                KinematicsStatus::Tracked
            },
            damping: lambda,
            clamped,
            max_foot_error,
            com_error,
            orientation_error,
            start,
        })
    }
}
