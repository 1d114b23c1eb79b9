//! Settings of the solver: gains, weights, damping and bounds, plain `Copy` data.

use centroidal_dynamics::validate::{check_finite, check_positive, check_range};

use crate::error::IkError;
use crate::solo12;

/// Gains, weights, damping and bounds of [`DiffIk`](crate::DiffIk).
///
/// Weights multiply squared task residuals (`Σ w_i ‖J_i v − ẋ_i‖²`). The momentum tasks' are
/// normalized by the robot's mass `m` and length `L` ([`DiffIk::length_scale`](crate::DiffIk::length_scale)):
/// they weigh the linear momentum divided by `m` and the angular momentum divided by `m L`,
/// both velocities (m/s), so that they mean the same for any robot against the feet's (m/s),
/// the base orientation's and the posture's (rad/s); in SI units they are `w / m²` and
/// `w / (m L)²` ([`DiffIk::momentum_weights`](crate::DiffIk::momentum_weights)). The
/// defaults are tuned on Solo12 as SI weights and normalized with Solo12's `m` and `L`
/// ([`solo12`](crate::solo12)), so that Solo12 gets exactly the tuned SI weights. Gains are proportional feedback gains (1/s) on position-level
/// errors. Validated once by [`DiffIk::new`](crate::DiffIk::new): every value finite, weights and
/// gains `>= 0`, `dt > 0`, `damping > 0`, bounds `> 0`, `gain·dt <= 1`.
///
/// Compared with momentumopt's Solo12 IK (w_lin_mom 1000, w_ang_mom 1, w_endeff_contact 30,
/// w_endeff_tracking 1, p_com 3, p_endeff 3, w_joint_reg 0.05, 1e-6 damping), the stance feet
/// are weighted far higher: a weighted least-squares solution lets every task leak into the
/// others, and a sliding stance foot is worse than a CoM a little off its reference (the
/// network's predictions are never exactly consistent with the contacts). Feedback gains are
/// higher too, so that discretisation errors of the first-order step stay well below a
/// millimetre.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IkSettings {
    /// Planning time step `dt` (s). Default 0.01 (100 Hz, the workspace's planning grid).
    pub dt: f64,
    /// Weight of the linear momentum rows of the centroidal task, on `l / m` ((m/s)⁻²).
    /// Default Solo12's SI 100 (kg·m/s)⁻² times its `m²`: about 625. Trade-off: higher
    /// tracks the CoM tighter, and pushes harder on the feet when the reference is
    /// inconsistent with the contacts.
    pub w_linear_momentum: f64,
    /// Weight of the angular momentum rows of the centroidal task, on `k / (m L)` ((m/s)⁻²).
    /// Default Solo12's SI 10 (kg·m²/s)⁻² times its `(m L)²`: about 2.34.
    pub w_angular_momentum: f64,
    /// Weight of the base orientation task. Default 1 (a stabilizer, below the momentum task).
    pub w_orientation: f64,
    /// Weight of a foot in stance. Default 1e4 (dominant: stance feet must not slide).
    pub w_stance: f64,
    /// Weight of a foot in swing. Default 100.
    pub w_swing: f64,
    /// Weight of the posture regularization (joints only). Default 1e-3: small, it only
    /// resolves the redundancy left by the other tasks and keeps singular legs well-posed.
    pub w_posture: f64,
    /// CoM feedback gain `K_com` (1/s). Default 20.
    pub k_com: f64,
    /// Foot position feedback gain `K_foot` (1/s). Default 60 (`K dt = 0.6`): the first-order
    /// step leaves a second-order error per step (curvature of `p_f(q)` along the motion); the
    /// feedback removes the fraction `K dt` of it per step, so a high gain keeps planted feet
    /// within a fraction of a millimetre while the base moves fast.
    pub k_foot: f64,
    /// Base orientation feedback gain `K_R` (1/s). Default 10.
    pub k_orientation: f64,
    /// Posture feedback gain `K_q` (1/s). Default 1.
    pub k_posture: f64,
    /// Base Tikhonov damping `λ₀` added to the normal equations. Default 1e-6 (momentumopt's).
    pub damping: f64,
    /// Largest adaptive damping `λ` tried when the solution exceeds the velocity bounds.
    /// Default 10. Beyond it, the velocity is scaled down to the bounds.
    pub max_damping: f64,
    /// Bound on the norm of a foot's desired velocity (m/s). Default 2.
    pub max_foot_speed: f64,
    /// Bound on the norm of the CoM feedback velocity `K_com·e_com` (m/s). Default 0.5.
    pub max_com_feedback_speed: f64,
    /// Bound on the norm of the orientation feedback rate `K_R·e_R` (rad/s). Default 2.
    pub max_orientation_rate: f64,
    /// Bound on each joint rate (rad/s). Default 25 (Solo12's motors run ~30 rad/s at the joint).
    pub max_joint_rate: f64,
    /// Bound on the norm of the base linear velocity (m/s). Default 3.
    pub max_base_speed: f64,
    /// Bound on the norm of the base angular velocity (rad/s). Default 10.
    pub max_base_rate: f64,
    /// Stance-foot and CoM position error (m) beyond which a step reports `Damped`. Default 5e-3.
    pub tracking_tolerance: f64,
    /// In flight, follow the centroidal dynamics instead of the centroidal target. Default
    /// false. With no foot in contact over a step, no contact wrench can change the momenta,
    /// so eq. (2) fixes the next centroidal state: `l_{i+1} = l_i + m g dt`, `k_{i+1} = k_i`,
    /// `x_{i+1} = x_i + dt l_{i+1} / m`, from the state `(x_i, l_i, k_i)` the step starts at.
    /// [`PlanStepper`](crate::PlanStepper) then steers towards that instead of the target it is
    /// given; the legs still follow their swing references. For targets that are not
    /// dynamically consistent in flight (a network's predictions), this keeps the plan's
    /// flight ballistic, as the robot's will be.
    pub ballistic_flight: bool,
    /// Swing apex height (m) of plan-driven swing trajectories, above the higher of lift-off
    /// and touchdown. Default 0.05 (Solo12 static walk).
    pub swing_apex_height: f64,
    /// Offset (world, m) added to the plan's contact positions to get the foot frame targets
    /// (e.g. `+FOOT_RADIUS` in z if the plan gives ground points). Default 0.
    pub contact_height_offset: f64,
    /// Fixed-point iterations of the implicit (end-point) step. Default 0: the explicit step,
    /// whose velocity `v` meets the tasks with their Jacobians at the configuration `q_i` the
    /// step starts from, so the momentum it achieves where it ends, `A_g(q_{i+1}) v`, is off
    /// the target by `(A_g(q_{i+1}) − A_g(q_i)) v`: much when legs swing fast. Each iteration
    /// solves the step again with the Jacobians at the configuration the last solution
    /// reaches, `q_{i+1} = q_i ⊕ v dt` (backward Euler on the task Jacobians), at the cost of
    /// one more linearization and solve.
    #[serde(default)]
    pub end_point_iterations: usize,
}

impl Default for IkSettings {
    fn default() -> Self {
        Self {
            dt: 0.01,
            w_linear_momentum: 100.0 / solo12::INVERSE_LINEAR_MOMENTUM_SCALE,
            w_angular_momentum: 10.0 / solo12::INVERSE_ANGULAR_MOMENTUM_SCALE,
            w_orientation: 1.0,
            w_stance: 1e4,
            w_swing: 100.0,
            w_posture: 1e-3,
            k_com: 20.0,
            k_foot: 60.0,
            k_orientation: 10.0,
            k_posture: 1.0,
            damping: 1e-6,
            max_damping: 10.0,
            max_foot_speed: 2.0,
            max_com_feedback_speed: 0.5,
            max_orientation_rate: 2.0,
            max_joint_rate: 25.0,
            max_base_speed: 3.0,
            max_base_rate: 10.0,
            tracking_tolerance: 5e-3,
            ballistic_flight: false,
            swing_apex_height: 0.05,
            contact_height_offset: 0.0,
            end_point_iterations: 0,
        }
    }
}

impl IkSettings {
    /// The settings for the kinematic half of a kino-dynamic consensus: the momentum tasks
    /// weighted above the base orientation (Solo12's SI linear 1e3 (kg·m/s)⁻² and angular
    /// 1e4 (kg·m²/s)⁻², normalized as the defaults: about 6250 and 2337; orientation 0.3), so that
    /// the legs' angular momentum shows in the kinematics as the centroidal dynamics needs it
    /// (constant in flight); feet targeted `contact_height_offset` above the plan's contact
    /// positions (the ball radius for ground points), swing apex `swing_apex_height`; the
    /// other fields at their defaults.
    #[must_use]
    pub fn momentum_first(contact_height_offset: f64, swing_apex_height: f64) -> Self {
        Self {
            w_linear_momentum: 1e3 / solo12::INVERSE_LINEAR_MOMENTUM_SCALE,
            w_angular_momentum: 1e4 / solo12::INVERSE_ANGULAR_MOMENTUM_SCALE,
            w_orientation: 0.3,
            contact_height_offset,
            swing_apex_height,
            ..Self::default()
        }
    }

    /// The CoM feedback gain `K_com` (1/s) of [`IkSettings::learned_planner`].
    ///
    /// A centroidal network predicts each step's CoM and momenta separately, and its CoM
    /// predictions jump by up to a few millimetres from one step to the next, more than its
    /// momenta account for. At the default 20 /s the IK turns each jump into a CoM
    /// acceleration of the plan of up to 13 m/s² in a static walk of Solo12 (an optimizer's
    /// plans stay near 1 m/s²), which a whole-body controller cannot follow. At 5 /s the IK
    /// steers by the predicted momenta and corrects the CoM over about 0.2 s. (Among 2, 3.5, 5,
    /// 10 and 20 /s, 5 gives the smallest tracking error of the learned plans in simulation on
    /// held-out seeds.)
    pub const LEARNED_PLANNER_K_COM: f64 = 5.0;

    /// The settings of the learned planner's kinematics step (a
    /// [`PlanStepper`](crate::PlanStepper) driven by a centroidal network's predictions):
    /// [`IkSettings::momentum_first`] with the CoM gain
    /// [`LEARNED_PLANNER_K_COM`](Self::LEARNED_PLANNER_K_COM) and
    /// [`ballistic_flight`](Self::ballistic_flight).
    ///
    /// - The low CoM gain lets the IK follow the predicted momenta rather than the CoM
    ///   predictions' step-to-step jumps (see the constant's doc).
    /// - With ballistic flight, a step with no foot in contact follows the centroidal dynamics
    ///   from the state it starts at, not the network's prediction: with no contact wrench
    ///   there is nothing to learn, and the plan's flight is then exactly the robot's.
    ///
    /// `contact_height_offset` and `swing_apex_height` as in [`IkSettings::momentum_first`].
    ///
    /// ```
    /// use centroidal_dynamics::gait::solo12;
    /// use diff_ik::{DiffIk, IkSettings};
    ///
    /// let settings = IkSettings::learned_planner(solo12::FOOT_RADIUS, 0.05);
    /// assert_eq!(settings.k_com, IkSettings::LEARNED_PLANNER_K_COM);
    /// assert!(settings.ballistic_flight);
    /// let ik = DiffIk::solo12(settings)?;
    /// # let _ = ik;
    /// # Ok::<(), diff_ik::IkError>(())
    /// ```
    #[must_use]
    pub fn learned_planner(contact_height_offset: f64, swing_apex_height: f64) -> Self {
        Self {
            k_com: Self::LEARNED_PLANNER_K_COM,
            ballistic_flight: true,
            ..Self::momentum_first(contact_height_offset, swing_apex_height)
        }
    }

    /// Checks every field (see the type's doc).
    ///
    /// # Errors
    /// [`IkError::OutOfRange`] (or [`IkError::NonFinite`]) naming the first bad field.
    pub fn validate(&self) -> Result<(), IkError> {
        check_finite("contact_height_offset", &[self.contact_height_offset])?;
        for (name, value) in [
            ("w_linear_momentum", self.w_linear_momentum),
            ("w_angular_momentum", self.w_angular_momentum),
            ("w_orientation", self.w_orientation),
            ("w_stance", self.w_stance),
            ("w_swing", self.w_swing),
            ("w_posture", self.w_posture),
            ("k_com", self.k_com),
            ("k_foot", self.k_foot),
            ("k_orientation", self.k_orientation),
            ("k_posture", self.k_posture),
            ("swing_apex_height", self.swing_apex_height),
        ] {
            check_range(name, value, 0.0, f64::INFINITY)?;
        }
        for (name, value) in [
            ("dt", self.dt),
            ("damping", self.damping),
            ("max_damping", self.max_damping),
            ("max_foot_speed", self.max_foot_speed),
            ("max_com_feedback_speed", self.max_com_feedback_speed),
            ("max_orientation_rate", self.max_orientation_rate),
            ("max_joint_rate", self.max_joint_rate),
            ("max_base_speed", self.max_base_speed),
            ("max_base_rate", self.max_base_rate),
            ("tracking_tolerance", self.tracking_tolerance),
        ] {
            check_positive(name, value)?;
        }
        check_range("max_damping", self.max_damping, self.damping, f64::INFINITY)?;
        // Feedback of gain K over a step dt removes the fraction K·dt of an error: beyond 1 it
        // overshoots.
        for (name, gain) in [
            ("k_com", self.k_com),
            ("k_foot", self.k_foot),
            ("k_orientation", self.k_orientation),
            ("k_posture", self.k_posture),
        ] {
            check_range(name, gain, 0.0, 1.0 / self.dt)?;
        }
        Ok(())
    }
}
