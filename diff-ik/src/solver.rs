//! The weighted damped least-squares step: tasks, normal equations, factorization, step,
//! integration on the manifold.
//!
//! See the crate documentation for the tasks' equations. One [`DiffIk::step`]:
//! 1. checks the sizes and finiteness of every input (an error leaves `q`, `v` untouched);
//! 2. linearizes at `q_i` ([`DiffIk::linearize`]): `A_g(q_i)`, `c(q_i)`, the foot positions
//!    `p_f(q_i)` and their linear Jacobians, from one CCRBA pass;
//! 3. computes the desired task velocities `ẋ_i`, with feedback on the errors at `t_i`, each
//!    bounded ([`DiffIk::task_velocities`]);
//! 4. solves the damped normal equations `(Σ_i w_i J_iᵀ J_i + λ I) v = Σ_i w_i J_iᵀ ẋ_i` by a
//!    Cholesky factorization ([`DiffIk::normal_equations`], [`DiffIk::solve_damped`]); if `v`
//!    leaves the velocity bounds, `λ` grows ×10 up to `max_damping`, and past it `v` is scaled
//!    down to the bounds;
//! 5. integrates on the configuration manifold: `q_{i+1} = integrate(q_i, v dt)`,
//!    `v_{i+1} = v`.
//!
//! The dense storage of the Jacobians and of the normal equations, and the SIMD kernels that
//! assemble them, are in `crate::layout`.

use centroidal_dynamics::gait::GroundPose;
use centroidal_dynamics::validate::{check_dimension, check_finite};
use centroidal_dynamics::{CentroidalState, CentroidalTarget, GRAVITY, KinematicsStatus};
use nalgebra::{Matrix3, Matrix3xX, Matrix6xX, Quaternion, UnitQuaternion, Vector3};
use solo12_model::{BaseKind, Data, FrameId, JointKind, Model, Placement, Solo12, integrate};

use crate::checks::check_quaternion;
use crate::error::IkError;
use crate::layout::{NormalEquations, TaskRows};
use crate::settings::IkSettings;
use crate::targets::{StepReport, StepTargets};

/// Differential inverse kinematics of a floating-base robot: a workspace built once, and a
/// [`step`](Self::step) that allocates nothing.
#[derive(Clone, Debug)]
pub struct DiffIk {
    pub(crate) model: Model,
    pub(crate) data: Data,
    pub(crate) settings: IkSettings,
    pub(crate) feet: Vec<FrameId>,
    foot_names: Vec<String>,
    /// Per foot, the sorted velocity columns that move it.
    pub(crate) foot_support: Vec<Vec<usize>>,
    /// Per foot, its parent joint and its placement in that joint's frame.
    pub(crate) foot_frames: Vec<(usize, Placement)>,
    /// Per actuated joint, `(idx_q, idx_v)`.
    pub(crate) joint_columns: Vec<(usize, usize)>,
    posture: Vec<f64>,
    pub(crate) mass: f64,
    /// The length `L` that normalizes the angular-momentum task ([`DiffIk::length_scale`]).
    length_scale: f64,
    /// The SI weights of the momentum rows, `w_linear_momentum / m²` (×3) and
    /// `w_angular_momentum / (m L)²` (×3).
    momentum_weights: [f64; 6],
    pub(crate) nq: usize,
    pub(crate) nv: usize,
    // Workspace of the linearization.
    /// `A_g` and the feet's Jacobians as matrices, for [`DiffIk::linearize`] only (copied
    /// from `rows` when it is called).
    pub(crate) ag: Matrix6xX<f64>,
    pub(crate) foot_jac: Vec<Matrix3xX<f64>>,
    pub(crate) com: Vector3<f64>,
    pub(crate) rotation: Matrix3<f64>,
    pub(crate) foot_pos: Vec<Vector3<f64>>,
    /// The task Jacobians by rows, as the normal equations are assembled from them.
    pub(crate) rows: TaskRows,
    /// The centroidal state at the linearization point, and that point: a step from the
    /// configuration just linearized (for [`DiffIk::ballistic_target`]) reuses it.
    pub(crate) start: CentroidalState,
    pub(crate) linearized: bool,
    pub(crate) linearized_q: Vec<f64>,
    pub(crate) linearized_v: Vec<f64>,
    // Workspace of the solve.
    /// Per foot, the desired velocity and the weight of its task.
    foot_tasks: Vec<(Vector3<f64>, f64)>,
    equations: NormalEquations,
    sol: Vec<f64>,
    v_dt: Vec<f64>,
    q_next: Vec<f64>,
    /// The configuration a step starts from, kept for its end-point iterations.
    q_start: Vec<f64>,
    /// The last end-point iteration's `(q, v)`, restored if the next one fails.
    kept: (Vec<f64>, Vec<f64>),
}

/// The Euclidean norm `‖x‖ = s ‖x / s‖` with `s = max_i |x_i|`: finite for every finite `x`
/// (the squares of `x_i` overflow above about 1e154, those of `x_i / s` never).
pub(crate) fn scaled_norm(x: &Vector3<f64>) -> f64 {
    let s = x.amax();
    if s == 0.0 || !s.is_finite() {
        return s;
    }
    s * (x / s).norm()
}

/// Scales `x` down to norm `max` if longer; returns whether it did.
fn clamp_norm(x: &mut Vector3<f64>, max: f64) -> bool {
    let n = scaled_norm(x);
    if n > max {
        *x *= max / n;
        true
    } else {
        false
    }
}

/// The base rotation of a checked configuration (quaternion normalized).
pub(crate) fn base_rotation(q: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]))
}

/// The smallest length scale (m) of [`DiffIk::length_scale`]: a posture whose CoM is at (or
/// below) its feet still normalizes by a positive length.
pub const MIN_LENGTH_SCALE: f64 = 0.01;

/// The SI weights of the momentum rows (see [`IkSettings::w_linear_momentum`]): the
/// normalized weights divided by `m²` and `(m L)²`.
fn momentum_weights(s: &IkSettings, mass: f64, length: f64) -> [f64; 6] {
    let linear = s.w_linear_momentum * (1.0 / (mass * mass));
    let angular = s.w_angular_momentum * (1.0 / ((mass * length) * (mass * length)));
    [linear, linear, linear, angular, angular, angular]
}

/// Checks that `model` has a free-flyer root joint at the start of `q` and `v`.
fn check_floating_base(model: &Model) -> Result<(), IkError> {
    let root = model.joints().first().ok_or(IkError::FixedBase)?;
    if model.base() != BaseKind::Floating
        || root.kind != JointKind::FreeFlyer
        || root.idx_q != 0
        || root.idx_v != 0
    {
        return Err(IkError::FixedBase);
    }
    Ok(())
}

/// The feet of a solver: per foot frame, its name, its parent joint and placement in that
/// joint's frame, and the sorted velocity columns of the joints from the root to it.
struct Feet {
    names: Vec<String>,
    frames: Vec<(usize, Placement)>,
    support: Vec<Vec<usize>>,
}

impl Feet {
    fn new(model: &Model, feet: &[FrameId]) -> Result<Self, IkError> {
        if feet.is_empty() {
            return Err(IkError::NoFeet);
        }
        let mut out = Self {
            names: Vec::with_capacity(feet.len()),
            frames: Vec::with_capacity(feet.len()),
            support: Vec::with_capacity(feet.len()),
        };
        for &f in feet {
            let frame = model.frame(f)?;
            let joint = frame.joint.ok_or_else(|| IkError::FootFixedToWorld {
                name: frame.name.clone(),
            })?;
            out.names.push(frame.name.clone());
            out.frames.push((joint, frame.placement));
            let mut cols = Vec::new();
            let mut joint = frame.joint;
            while let Some(i) = joint {
                let j = &model.joints()[i];
                cols.extend(j.idx_v..j.idx_v + j.kind.nv());
                joint = j.parent;
            }
            cols.sort_unstable();
            out.support.push(cols);
        }
        Ok(out)
    }
}

/// The desired velocities of the tasks a step does not keep in the workspace, and what their
/// feedback found (the feet's are in `DiffIk::foot_tasks`).
struct TaskVelocities {
    /// `h_des = [l_des; k_des]` (world axes, about the CoM).
    momentum: [f64; 6],
    /// `J_Rᵀ ω_des = Rᵀ ω_des`: the desired base angular velocity in the base frame.
    base_rate: Vector3<f64>,
    /// `‖x_ref(t_i) − c(q_i)‖` (m).
    com_error: f64,
    /// `‖log(R_ref(t_i) R(q_i)ᵀ)‖` (rad).
    orientation_error: f64,
    /// `max_f ‖p_f,ref(t_i) − p_f(q_i)‖` (m).
    max_foot_error: f64,
    /// Whether a feedback term or a foot velocity was bounded.
    clamped: bool,
}

/// The accepted solution of the damped normal equations.
struct Solution {
    /// The damping `λ` it was found with.
    damping: f64,
    /// Whether it was scaled into the velocity bounds.
    clamped: bool,
}

impl DiffIk {
    /// A solver for `model` (floating base) tracking the foot frames `feet` (in this order),
    /// regularized towards the joint positions of `default_posture` (an nq configuration; its
    /// base part is ignored).
    ///
    /// # Errors
    /// [`IkError::OutOfRange`] for a bad setting, [`IkError::FixedBase`], [`IkError::NoFeet`],
    /// [`IkError::Model`] for an unknown frame, [`IkError::FootFixedToWorld`],
    /// [`IkError::DimensionMismatch`] / [`IkError::NonFinite`] /
    /// [`IkError::DegenerateQuaternion`] for a bad posture.
    pub fn new(
        model: Model,
        feet: &[FrameId],
        default_posture: &[f64],
        settings: IkSettings,
    ) -> Result<Self, IkError> {
        settings.validate()?;
        check_floating_base(&model)?;
        let found = Feet::new(&model, feet)?;
        let (nq, nv, n_feet) = (model.nq(), model.nv(), feet.len());
        check_dimension("default posture", nq, default_posture.len())?;
        check_quaternion("default posture", default_posture)?;
        let joint_columns = model
            .joints()
            .iter()
            .filter(|j| j.kind != JointKind::FreeFlyer)
            .map(|j| (j.idx_q, j.idx_v))
            .collect();
        let mut ik = Self {
            data: Data::new(&model),
            mass: model.total_mass(),
            length_scale: 1.0,
            momentum_weights: [0.0; 6],
            settings,
            feet: feet.to_vec(),
            foot_names: found.names,
            foot_support: found.support,
            foot_frames: found.frames,
            joint_columns,
            posture: default_posture.to_vec(),
            nq,
            nv,
            ag: Matrix6xX::zeros(nv),
            foot_jac: vec![Matrix3xX::zeros(nv); n_feet],
            com: Vector3::zeros(),
            rotation: Matrix3::identity(),
            foot_pos: vec![Vector3::zeros(); n_feet],
            rows: TaskRows::new(nv, n_feet),
            start: CentroidalState {
                com: Vector3::zeros(),
                linear_momentum: Vector3::zeros(),
                angular_momentum: Vector3::zeros(),
            },
            linearized: false,
            linearized_q: vec![0.0; nq],
            linearized_v: vec![0.0; nv],
            foot_tasks: vec![(Vector3::zeros(), 0.0); n_feet],
            equations: NormalEquations::new(nv),
            sol: vec![0.0; nv],
            v_dt: vec![0.0; nv],
            q_next: vec![0.0; nq],
            q_start: vec![0.0; nq],
            kept: (vec![0.0; nq], vec![0.0; nv]),
            model,
        };
        ik.length_scale = ik.standing_height(default_posture)?;
        ik.momentum_weights = momentum_weights(&ik.settings, ik.mass, ik.length_scale);
        Ok(ik)
    }

    /// The height of the CoM above the lowest foot frame at `posture` (m), at least
    /// [`MIN_LENGTH_SCALE`].
    fn standing_height(&mut self, posture: &[f64]) -> Result<f64, IkError> {
        let zero = vec![0.0; self.nv];
        let com = self.centroidal_state(posture, &zero)?.com;
        let mut feet = vec![Vector3::zeros(); self.feet.len()];
        self.foot_positions(posture, &mut feet)?;
        let lowest = feet.iter().map(|f| f.z).fold(f64::INFINITY, f64::min);
        let height = com.z - lowest;
        Ok(if height.is_finite() {
            height.max(MIN_LENGTH_SCALE)
        } else {
            MIN_LENGTH_SCALE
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

    /// The robot's length `L` (m) that normalizes the angular-momentum task (see
    /// [`IkSettings::w_angular_momentum`]): the height of the CoM above the lowest foot frame
    /// at the default posture given to [`DiffIk::new`] (for Solo12 standing,
    /// [`solo12::LENGTH_SCALE`](crate::solo12::LENGTH_SCALE)), at least [`MIN_LENGTH_SCALE`].
    #[must_use]
    pub fn length_scale(&self) -> f64 {
        self.length_scale
    }

    /// The weights of the momentum rows in SI units, `[(kg·m/s)⁻² ×3, (kg·m²/s)⁻² ×3]`: the
    /// settings' normalized weights divided by `m²` and `(m L)²`.
    #[must_use]
    pub fn momentum_weights(&self) -> [f64; 6] {
        self.momentum_weights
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
        check_dimension("default posture", self.nq, posture.len())?;
        check_quaternion("default posture", posture)?;
        self.posture.copy_from_slice(posture);
        Ok(())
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

    /// The robot at rest in its default posture, lowered so that its lowest foot frame is
    /// `clearance` above the ground plane `z = 0` (for ball feet, the ball radius: the balls
    /// then touch the ground), at the posture's horizontal position and heading (the world
    /// origin for an SRDF standing pose). Returns `(q, v)` with `v = 0`. Allocates; for
    /// setting up. [`DiffIk::at_rest_on_ground_at`] stands it at any ground pose.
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

    /// The robot at rest in its default posture standing on the ground at `pose` (a gait's
    /// start pose, [`GaitPlan::start_pose`](centroidal_dynamics::GaitPlan::start_pose)): the
    /// configuration of [`DiffIk::at_rest_on_ground`] moved by the pose, its base position
    /// mapped by `R_z(yaw) p + position` and its base orientation turned by `R_z(yaw)`, so its
    /// lowest foot frame is `clearance` above the ground plane `z = pose.position.z` and its
    /// feet stand where a plan of the same footholds starting at `pose` puts them. Returns
    /// `(q, v)` with `v = 0`. Allocates; for setting up.
    ///
    /// ```
    /// use centroidal_dynamics::gait::{GroundPose, StaticWalk, WalkSettings, solo12};
    /// use diff_ik::{DiffIk, IkSettings, PlanStepper};
    ///
    /// let pose = GroundPose::new(1.3, -0.7, 2.1);
    /// let gait = StaticWalk::new(WalkSettings::default(), solo12::footholds())?.plan(&pose, &[0.0])?;
    /// let radius = solo12::FOOT_RADIUS;
    /// let mut ik = DiffIk::solo12(IkSettings::momentum_first(radius, gait.swing_height()))?;
    /// let (q0, _v0) = ik.at_rest_on_ground_at(&gait.start_pose(), radius)?;
    /// // The feet are on the plan's first contacts: the stepper accepts the start.
    /// let stepper = PlanStepper::new(ik, gait.contacts().clone(), &q0, gait.grid().t0())?;
    /// # let _ = stepper;
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// As [`DiffIk::at_rest_on_ground`], and [`IkError::NonFinite`] for a non-finite pose.
    pub fn at_rest_on_ground_at(
        &mut self,
        pose: &GroundPose,
        clearance: f64,
    ) -> Result<(Vec<f64>, Vec<f64>), IkError> {
        check_finite("ground pose position", pose.position.as_slice())?;
        check_finite("ground pose yaw", &[pose.yaw])?;
        let (mut q, v) = self.at_rest_on_ground(clearance)?;
        let base = pose.to_world(&Vector3::new(q[0], q[1], q[2]));
        let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), pose.yaw);
        let rotation = turn * base_rotation(&q);
        let c = rotation.quaternion().coords;
        q[..7].copy_from_slice(&[base.x, base.y, base.z, c.x, c.y, c.z, c.w]);
        Ok((q, v))
    }

    /// Advances `q`, `v` by one step `dt` towards `targets` (at `t_{i+1}`). Allocates nothing.
    ///
    /// On error, `q` and `v` are untouched. On success they are finite: `q` is the integrated
    /// configuration, `v` the (possibly damped and bounded) velocity of the step, and the
    /// report's errors are finite distances.
    ///
    /// # Errors
    /// [`IkError::DimensionMismatch`], [`IkError::NonFinite`], [`IkError::DegenerateQuaternion`];
    /// [`IkError::OutOfRange`] for a target CoM or foot position, or the displacement of a
    /// target linear momentum (`dt l / m`) or foot velocity (`dt v`) over the step, beyond
    /// [`solo12_model::limits::MAX_POSITION`], the world range the model computes in.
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
        let centroidal = if ballistic {
            self.ballistic_continuation(targets.centroidal.time)
        } else {
            targets.centroidal
        };
        let tasks = self.task_velocities(&centroidal, targets, q);
        let mut solution = self.solve_damped(&tasks, q);
        self.q_start.copy_from_slice(q);
        let stayed = self.integrate_step(q, v)?;
        if self.settings.end_point_iterations > 0 && !stayed {
            solution = self.end_point_iterations(&tasks, solution, q, v);
        }
        let s = &self.settings;
        let clamped = tasks.clamped || solution.clamped || stayed;
        let damped = clamped
            || solution.damping > s.damping
            || tasks.max_foot_error > s.tracking_tolerance
            || tasks.com_error > s.tracking_tolerance;
        Ok(StepReport {
            status: if damped {
                KinematicsStatus::Damped
            } else {
                KinematicsStatus::Tracked
            },
            damping: solution.damping,
            clamped,
            max_foot_error: tasks.max_foot_error,
            com_error: tasks.com_error,
            orientation_error: tasks.orientation_error,
            start: self.start,
        })
    }

    /// The desired velocity of each task over the step, a feedforward term plus proportional
    /// feedback on the error at `t_i` (the reference at `t_i` is recovered from the target at
    /// `t_{i+1}` and its feedforward), bounded in norm; the feet's are written into
    /// `foot_tasks` with their weights.
    ///
    /// - centroidal: `l_des = l_ref + m K_com (x_ref − dt l_ref/m − c(q))`, `k_des = k_ref`;
    /// - base orientation: `ω_des = ω_ref + K_R log(R_ref(t_i) R(q)ᵀ)`,
    ///   `R_ref(t_i) = exp(−ω_ref dt) R_ref`;
    /// - foot `f`: `ẋ_f = v_f + K_foot (p_f,ref − dt v_f − p_f(q))`.
    fn task_velocities(
        &mut self,
        c: &CentroidalTarget,
        targets: &StepTargets<'_>,
        q: &[f64],
    ) -> TaskVelocities {
        let s = self.settings;
        let (dt, m) = (s.dt, self.mass);
        let e_com = c.com - c.linear_momentum * (dt / m) - self.com;
        let mut fb_com = e_com * s.k_com;
        let mut clamped = clamp_norm(&mut fb_com, s.max_com_feedback_speed);
        let l_des = c.linear_momentum + fb_com * m;
        let k_des = c.angular_momentum;

        let r_prev = UnitQuaternion::from_scaled_axis(-targets.base_angular_velocity * dt)
            * targets.base_orientation;
        let e_rot = (r_prev * base_rotation(q).inverse()).scaled_axis();
        let mut fb_rot = e_rot * s.k_orientation;
        clamped |= clamp_norm(&mut fb_rot, s.max_orientation_rate);
        let w_des = targets.base_angular_velocity + fb_rot;

        let mut max_foot_error = 0.0_f64;
        for (k, foot) in targets.feet.iter().enumerate() {
            let e = foot.position - foot.velocity * dt - self.foot_pos[k];
            max_foot_error = max_foot_error.max(scaled_norm(&e));
            let mut des = foot.velocity + e * s.k_foot;
            clamped |= clamp_norm(&mut des, s.max_foot_speed);
            let w = if foot.in_contact {
                s.w_stance
            } else {
                s.w_swing
            };
            self.foot_tasks[k] = (des, w);
        }
        TaskVelocities {
            momentum: [l_des.x, l_des.y, l_des.z, k_des.x, k_des.y, k_des.z],
            base_rate: self.rotation.transpose() * w_des,
            com_error: scaled_norm(&e_com),
            orientation_error: e_rot.norm(),
            max_foot_error,
            clamped,
        }
    }

    /// Writes the normal equations `(H + λI) v = g` of the damped weighted least-squares
    /// problem `min_v Σ_i w_i ‖J_i v − ẋ_i‖² + λ ‖v‖²`, but for the damping `λ` (the solve adds
    /// it, see [`DiffIk::solve_damped`]):
    /// ```text
    /// H = Σ_i w_i J_iᵀ J_i,   g = Σ_i w_i J_iᵀ ẋ_i
    /// ```
    /// with the tasks' terms `A_gᵀ W A_g` (momentum), `w_f J_fᵀ J_f` (each foot), `w_R I` on
    /// the base angular block (`J_R = [0 R 0]`, so `J_Rᵀ J_R = I` and `J_Rᵀ ω = Rᵀ ω`) and
    /// `w_q I` on the joints (posture, `q̇_j = K_q (q_default − q)`).
    fn normal_equations(&mut self, tasks: &TaskVelocities, q: &[f64]) {
        let s = &self.settings;
        let eq = &mut self.equations;
        eq.set_momentum_task(&self.rows, self.momentum_weights, tasks.momentum);
        for (k, (support, (desired, w))) in
            self.foot_support.iter().zip(&self.foot_tasks).enumerate()
        {
            eq.add_foot_task(&self.rows, k, support, *w, desired);
        }
        for i in 0..3 {
            eq.add_diagonal(3 + i, s.w_orientation, s.w_orientation * tasks.base_rate[i]);
        }
        for &(iq, iv) in &self.joint_columns {
            let rhs = s.w_posture * s.k_posture * (self.posture[iq] - q[iq]);
            eq.add_diagonal(iv, s.w_posture, rhs);
        }
    }

    /// Solves the damped normal equations into `sol`, the damping `λ` grown from `damping`
    /// ×10 (at least to 1e-4) up to `max_damping` until the solution is within the velocity
    /// bounds; at `max_damping`, the solution is scaled into them (zero if the equations
    /// cannot be factored). The equations are assembled once: each `λ` factors them anew.
    fn solve_damped(&mut self, tasks: &TaskVelocities, q: &[f64]) -> Solution {
        let s = self.settings;
        let mut damping = s.damping;
        self.normal_equations(tasks, q);
        loop {
            let solved = self.equations.factor_and_solve(damping, &mut self.sol);
            if solved && self.within_bounds() {
                return Solution {
                    damping,
                    clamped: false,
                };
            }
            if damping >= s.max_damping {
                if !solved {
                    self.sol.fill(0.0);
                }
                self.scale_into_bounds();
                return Solution {
                    damping,
                    clamped: true,
                };
            }
            damping = (damping * 10.0).max(1e-4).min(s.max_damping);
        }
    }

    /// Whether `sol` is finite and within the base speed, base rate and joint rate bounds.
    fn within_bounds(&self) -> bool {
        let (s, x) = (&self.settings, &self.sol);
        if x.iter().any(|a| !a.is_finite()) {
            return false;
        }
        let lin = scaled_norm(&Vector3::new(x[0], x[1], x[2]));
        let ang = scaled_norm(&Vector3::new(x[3], x[4], x[5]));
        lin <= s.max_base_speed
            && ang <= s.max_base_rate
            && x[6..].iter().all(|a| a.abs() <= s.max_joint_rate)
    }

    /// Scales `sol` into the velocity bounds (zero if not finite).
    fn scale_into_bounds(&mut self) {
        let s = self.settings;
        if self.sol.iter().any(|a| !a.is_finite()) {
            self.sol.fill(0.0);
            return;
        }
        let x = &self.sol;
        let lin = scaled_norm(&Vector3::new(x[0], x[1], x[2]));
        let ang = scaled_norm(&Vector3::new(x[3], x[4], x[5]));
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

    /// The implicit step's fixed-point iterations (see [`IkSettings::end_point_iterations`]):
    /// from the end `(q, v)` of the step from `q_start`, the tasks' Jacobians at `q`, the
    /// step solved again with them and integrated from `q_start`, as many times as set. The
    /// tasks' desired velocities stay those of the step's start, and so does the centroidal
    /// state it reports. An iteration that fails (unreachable with the finite configuration
    /// of a step: a guard) keeps the last step that did not.
    fn end_point_iterations(
        &mut self,
        tasks: &TaskVelocities,
        mut solution: Solution,
        q: &mut [f64],
        v: &mut [f64],
    ) -> Solution {
        let start = self.start;
        let q_start = std::mem::take(&mut self.q_start);
        let (mut q_kept, mut v_kept) = std::mem::take(&mut self.kept);
        for _ in 0..self.settings.end_point_iterations {
            q_kept.copy_from_slice(q);
            v_kept.copy_from_slice(v);
            if self.linearize_into(q, v).is_err() {
                break;
            }
            let next = self.solve_damped(tasks, &q_start);
            q.copy_from_slice(&q_start);
            if let Ok(false) = self.integrate_step(q, v) {
                solution = next;
            } else {
                q.copy_from_slice(&q_kept);
                v.copy_from_slice(&v_kept);
                break;
            }
        }
        self.q_start = q_start;
        self.kept = (q_kept, v_kept);
        self.start = start;
        // The workspace holds the Jacobians of an intermediate configuration.
        self.linearized = false;
        solution
    }

    /// Integrates the solution on the configuration manifold, `q ← integrate(q, v dt)` and
    /// `v ← sol`. Returns whether it had to stay in place instead (a non-finite result,
    /// unreachable with finite, bounded input: a guard).
    fn integrate_step(&mut self, q: &mut [f64], v: &mut [f64]) -> Result<bool, IkError> {
        let dt = self.settings.dt;
        for (o, a) in self.v_dt.iter_mut().zip(&self.sol) {
            *o = a * dt;
        }
        integrate(&self.model, q, &self.v_dt, &mut self.q_next)?;
        let stayed = self.q_next.iter().any(|a| !a.is_finite());
        if stayed {
            self.q_next.copy_from_slice(q);
            self.sol.fill(0.0);
        }
        q.copy_from_slice(&self.q_next);
        v.copy_from_slice(&self.sol);
        Ok(stayed)
    }
}
