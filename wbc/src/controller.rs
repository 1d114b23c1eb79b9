//! The whole-body controller of the paper's §II-C: centroidal PD (eq. 3) → force allocation
//! (eq. 4) → leg impedance (eq. 5), from the measured state and a [`TrackingReference`].
//!
//! One tick, all on world axes, every kinematic quantity computed from the measured `(q, v)` of
//! this tick before it is used (mim_control reads foot positions before its forward kinematics
//! and so runs one tick stale):
//!
//! 1. One CCRBA pass gives everything kinematic: the CoM `x` and the centroidal momentum
//!    `[l; k] = A_g(q) v`; the joint gravity torques `g(q) = −A_g,linᵀ g` (the linear rows of
//!    `A_g` are `m J_com`, and `g(q) = ∂(−m gᵀ x)/∂q`: no RNEA pass needed; used if
//!    [`WbcSettings::gravity_compensation`]); from its joint placements and world joint
//!    Jacobian, the foot positions `p_i`, the foot Jacobians `J_i` (`LocalWorldAligned`, on the
//!    foot's supporting columns only), the foot velocities `ṗ_i = J_i v`, the contact points
//!    `c_i = p_i − ρ e_z` (ρ the contact offset) and their material-point Jacobians
//!    `J_c,i = J_i − [−ρ e_z]× J_ω,i`.
//! 2. Eq. (3): `W = W_ref + [Kc∘(x_ref − x) + Dc∘(l_ref − l); Kb∘log(R_ref Rᵀ) + Db∘(k_ref − k)]`.
//! 3. Eq. (4): [`ForceAllocation`] of `W` to the feet the reference has in contact, moment arms
//!    `c_i − x`.
//! 4. Eq. (5), per leg: `τ = J_c,iᵀ(−F_i) + J_iᵀ(K∘(p_ref,i − p_i) + D∘(ṗ_ref,i − ṗ_i)) + g(q)`
//!    on the actuated columns, `F_i` being the force of the ground on the robot (so the leg
//!    pushes `−F_i` on the ground); swing legs use the swing gains and `F_i = 0`, stance legs
//!    the stance gains and the allocated force.
//! 5. Clamp each torque to the model's effort limit; report what was clamped.
//!
//! Non-finite measurements or references do not reach the computation: the command is then the
//! safe joint damping `τ = −d q̇` (zero where `q̇` is not finite), with a status saying why.
//! Finite values so large that a step overflows `f64` (a reference CoM of 1e308 m times the
//! gain, a foot 1e300 m from its reference) give the same safe command with
//! [`ControlStatus::NonFiniteResult`]: the desired wrench is checked before the allocation,
//! and every number of the command after step 5, so no tick returns NaN or infinity.

use centroidal_dynamics::validate::check_dimension;
use centroidal_dynamics::{CentroidalState, TorqueClamp, TrackingReference, Wrench};
use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector6};
use solo12_model::{
    BaseKind, Data, FrameId, JointKind, Model, Placement, Robot, ccrba, forward_kinematics, neutral,
};

use crate::allocation::{AllocationStatus, ForceAllocation};
use crate::error::WbcError;
use crate::settings::WbcSettings;
use crate::so3::orientation_error;

/// The largest number of feet a controller takes.
pub const MAX_FEET: usize = 8;

/// The outcome of a tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub enum ControlStatus {
    /// Torques from eq. (3)–(5). The allocation's own outcome (exact, relaxed with slack, no
    /// contact) is in [`Command::allocation`], clamping in [`Command::clamp`].
    Ok,
    /// The allocation failed in both stages: the stance forces are the safe fallback of
    /// [`AllocationStatus::Failed`], the impedance and gravity terms are applied as usual.
    AllocationFailed,
    /// `q` or `v` contains NaN or infinity, or the base quaternion is (nearly) zero: the
    /// command is the safe joint damping.
    NonFiniteMeasurement,
    /// The reference contains NaN or infinity: the command is the safe joint damping.
    NonFiniteReference,
    /// The measurement and the reference are finite, but the desired wrench of eq. (3) or a
    /// number of the command overflows `f64` (values too large to compute with): the command
    /// is the safe joint damping.
    NonFiniteResult,
}

/// The output of a tick: joint torques and everything the controller computed on the way.
///
/// On the safe path (a non-finite measurement or reference, or a result that overflows) the
/// torques are the safe joint damping, forces and wrenches are zero, and the measured fields
/// (`com`, errors, `feet`) keep the values of the last valid tick. Every number of a command
/// is finite.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Command {
    /// Joint torques (N·m), actuated joints in `v` order (`v[6..]`), within the effort limits.
    pub torques: Vec<f64>,
    /// The outcome.
    pub status: ControlStatus,
    /// The allocation's outcome ([`AllocationStatus::Skipped`] on the safe path).
    pub allocation: AllocationStatus,
    /// Clamping of `torques`.
    pub clamp: TorqueClamp,
    /// Desired centroidal wrench `W` of eq. (3) (world axes, about the measured CoM, gravity
    /// excluded).
    pub desired_wrench: Wrench,
    /// Slack `η = W − G F` of eq. (4) (zero when the allocation is exact).
    pub slack: Wrench,
    /// Allocated ground forces on the feet (world, N), one per foot, zero in swing.
    pub forces: Vec<Vector3<f64>>,
    /// Measured CoM (world, m).
    pub com: Vector3<f64>,
    /// CoM error `x_ref − x` (world, m).
    pub com_error: Vector3<f64>,
    /// Base orientation error `log(R_ref Rᵀ)` (world, rad); its norm is the angle.
    pub orientation_error: Vector3<f64>,
    /// Measured foot positions (world, m), one per foot.
    pub feet: Vec<Vector3<f64>>,
}

impl Command {
    /// The command before the first tick: zero torques and forces for `na` joints and `nf` feet.
    fn zeroed(na: usize, nf: usize) -> Self {
        Self {
            torques: vec![0.0; na],
            status: ControlStatus::Ok,
            allocation: AllocationStatus::NoContact,
            clamp: TorqueClamp::default(),
            desired_wrench: Wrench::zero(),
            slack: Wrench::zero(),
            forces: vec![Vector3::zeros(); nf],
            com: Vector3::zeros(),
            com_error: Vector3::zeros(),
            orientation_error: Vector3::zeros(),
            feet: vec![Vector3::zeros(); nf],
        }
    }

    /// Whether every number of the command is finite.
    fn is_finite(&self) -> bool {
        let v3 = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
        self.torques.iter().all(|x| x.is_finite())
            && self.desired_wrench.is_finite()
            && self.slack.is_finite()
            && self.forces.iter().all(v3)
            && v3(&self.com)
            && v3(&self.com_error)
            && v3(&self.orientation_error)
            && self.feet.iter().all(v3)
    }
}

/// The measured fields of the last command whose every number is finite (the last valid tick),
/// restored into the command when a tick's result overflows.
#[derive(Clone, Debug)]
struct LastValid {
    com: Vector3<f64>,
    com_error: Vector3<f64>,
    orientation_error: Vector3<f64>,
    feet: Vec<Vector3<f64>>,
}

impl LastValid {
    fn of(c: &Command) -> Self {
        Self {
            com: c.com,
            com_error: c.com_error,
            orientation_error: c.orientation_error,
            feet: c.feet.clone(),
        }
    }

    fn save(&mut self, c: &Command) {
        self.com = c.com;
        self.com_error = c.com_error;
        self.orientation_error = c.orientation_error;
        self.feet.copy_from_slice(&c.feet);
    }

    fn restore(&self, c: &mut Command) {
        c.com = self.com;
        c.com_error = self.com_error;
        c.orientation_error = self.orientation_error;
        c.feet.copy_from_slice(&self.feet);
    }
}

/// The whole-body controller: an immutable description (model, feet, settings, limits) and
/// the workspace of a tick, allocated once (see the [module docs](self)).
#[derive(Clone, Debug)]
pub struct WholeBodyController {
    model: Model,
    feet: Vec<FrameId>,
    foot_names: Vec<String>,
    settings: WbcSettings,
    gains: CentroidalStiffness,
    limits: Vec<f64>,
    mass: f64,
    data: Data,
    /// Per foot: its joint, its placement in that joint's frame, the velocity columns of the
    /// joints that move it (root first).
    foot_joint: Vec<usize>,
    foot_placement: Vec<Placement>,
    support: Vec<Vec<usize>>,
    /// Per foot and supporting column: the linear (`LocalWorldAligned`) and angular rows of
    /// the foot Jacobian.
    jac_linear: Vec<Vec<Vector3<f64>>>,
    jac_angular: Vec<Vec<Vector3<f64>>>,
    allocation: ForceAllocation,
    levers: Vec<Vector3<f64>>,
    contact: Vec<bool>,
    velocities: Vec<Vector3<f64>>,
    gravity: Vec<f64>,
    command: Command,
    last_valid: LastValid,
}

impl WholeBodyController {
    /// A controller for `model` (floating base) with feet `feet` (1 to [`MAX_FEET`] frames),
    /// its nominal configuration the model's neutral one (joints at zero): [`with_nominal`]
    /// at [`neutral`].
    ///
    /// # Errors
    /// As [`with_nominal`].
    ///
    /// [`with_nominal`]: Self::with_nominal
    pub fn new(model: Model, feet: &[FrameId], settings: WbcSettings) -> Result<Self, WbcError> {
        let q = neutral(&model);
        Self::with_nominal(model, feet, &q, settings)
    }

    /// A controller for `model` (floating base) with feet `feet` (1 to [`MAX_FEET`] frames)
    /// whose gains of eq. (3) are resolved at the nominal configuration `nominal` (the robot's
    /// standing pose): `Kc = m ω_c²` with the total mass `m`, and a
    /// [`BaseStiffness::NaturalFrequency`](crate::BaseStiffness::NaturalFrequency) `ω_b` as
    /// `Kb = diag(I_G) ∘ ω_b²`, `I_G` the composite rotational inertia about the CoM at
    /// `nominal` (joints locked, base axes).
    ///
    /// # Errors
    /// [`WbcError::FixedBase`], [`WbcError::OutOfRange`] (foot count, settings),
    /// [`WbcError::FootFixedToWorld`], [`WbcError::DimensionMismatch`] (`nominal`),
    /// [`WbcError::Model`] (unknown frame, non-finite `nominal`).
    pub fn with_nominal(
        model: Model,
        feet: &[FrameId],
        nominal: &[f64],
        settings: WbcSettings,
    ) -> Result<Self, WbcError> {
        settings.validate()?;
        let floating = model.base() == BaseKind::Floating
            && model
                .joints()
                .first()
                .is_some_and(|j| j.kind == JointKind::FreeFlyer);
        if !floating {
            return Err(WbcError::FixedBase);
        }
        crate::allocation::check_foot_count(feet.len())?;
        let FootChains {
            names: foot_names,
            joints: foot_joint,
            placements: foot_placement,
            support,
        } = foot_chains(&model, feet)?;
        let mut data = Data::new(&model);
        let inertia = composite_rotational_inertia(&model, &mut data, nominal)?;
        let mass = model.total_mass();
        let gains = CentroidalStiffness::resolve(&settings, mass, &inertia);
        let nv = model.nv();
        let nf = feet.len();
        let command = Command::zeroed(nv - 6, nf);
        let jac_linear = support
            .iter()
            .map(|c| vec![Vector3::zeros(); c.len()])
            .collect();
        let jac_angular = support
            .iter()
            .map(|c| vec![Vector3::zeros(); c.len()])
            .collect();
        Ok(Self {
            allocation: ForceAllocation::new(nf, settings.allocation)?,
            foot_joint,
            foot_placement,
            support,
            jac_linear,
            jac_angular,
            levers: vec![Vector3::zeros(); nf],
            contact: vec![false; nf],
            velocities: vec![Vector3::zeros(); nf],
            gravity: vec![0.0; nv],
            limits: model.effort_limit().as_slice()[6..].to_vec(),
            model,
            feet: feet.to_vec(),
            foot_names,
            settings,
            gains,
            mass,
            data,
            last_valid: LastValid::of(&command),
            command,
        })
    }

    /// The controller of `robot` with `settings` (e.g. [`WbcSettings::for_robot`]): its model,
    /// its feet in [`Robot::feet`] order, its standing pose as the nominal configuration.
    ///
    /// # Errors
    /// As [`with_nominal`](Self::with_nominal).
    pub fn for_robot(robot: &Robot, settings: WbcSettings) -> Result<Self, WbcError> {
        let standing = robot.standing.as_slice();
        Self::with_nominal(robot.model.clone(), &robot.feet, standing, settings)
    }

    /// Solo12 ([`Robot::solo12`]: real torque limits of 2.7 N·m) with its feet in
    /// `FL, FR, HL, HR` order, the settings of [`WbcSettings::solo12`] and its standing pose as
    /// the nominal configuration.
    ///
    /// # Errors
    /// As [`with_nominal`](Self::with_nominal).
    pub fn solo12() -> Result<Self, WbcError> {
        let robot = Robot::solo12()?;
        Self::for_robot(&robot, WbcSettings::for_robot(&robot))
    }

    /// The stiffness `Kc` (N/m, per world axis) of eq. (3), resolved at construction.
    #[must_use]
    pub fn com_stiffness(&self) -> &Vector3<f64> {
        &self.gains.kc
    }

    /// The stiffness `Kb` (N·m/rad, per world axis) of eq. (3), resolved at construction.
    #[must_use]
    pub fn base_stiffness(&self) -> &Vector3<f64> {
        &self.gains.kb
    }

    /// The model.
    #[must_use]
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The foot frames, in the controller's foot order (the order of
    /// [`TrackingReference::feet`] it expects).
    #[must_use]
    pub fn feet(&self) -> &[FrameId] {
        &self.feet
    }

    /// The foot frames' names, in the controller's foot order.
    #[must_use]
    pub fn foot_names(&self) -> &[String] {
        &self.foot_names
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &WbcSettings {
        &self.settings
    }

    /// The robot's total mass (kg).
    #[must_use]
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// The torque limit of each actuated joint (N·m).
    #[must_use]
    pub fn torque_limits(&self) -> &[f64] {
        &self.limits
    }

    /// The command of the last tick.
    #[must_use]
    pub fn command(&self) -> &Command {
        &self.command
    }

    /// The allocation of the last tick, for inspection (its QP, forces, slack).
    #[must_use]
    pub fn allocation(&self) -> &ForceAllocation {
        &self.allocation
    }

    /// A reference that holds configuration `q` at rest with every foot in contact: the CoM and
    /// foot positions of `q`, zero momenta and velocities, the base orientation of `q`, and the
    /// wrench that carries the weight, `(0, 0, m g_z)`. Allocates the reference's foot list.
    ///
    /// # Errors
    /// [`WbcError::DimensionMismatch`], [`WbcError::Model`] (non-finite or degenerate `q`).
    pub fn hold_reference(&mut self, q: &[f64]) -> Result<TrackingReference, WbcError> {
        check_dimension("q", self.model.nq(), q.len())?;
        let com = solo12_model::center_of_mass(&self.model, &mut self.data, q)?;
        let kin = forward_kinematics(&self.model, &mut self.data, q)?;
        let mut feet = Vec::with_capacity(self.feet.len());
        for &f in &self.feet {
            feet.push(centroidal_dynamics::FootReference {
                position: kin.frame_placement(f)?.translation,
                velocity: Vector3::zeros(),
                in_contact: true,
            });
        }
        let weight = -self.mass * self.model.gravity();
        Ok(TrackingReference {
            time: 0.0,
            com,
            linear_momentum: Vector3::zeros(),
            angular_momentum: Vector3::zeros(),
            base_orientation: base_orientation(q),
            wrench: Wrench {
                force: weight,
                moment: Vector3::zeros(),
            },
            feet,
        })
    }

    /// One control tick from the measured `q`, `v` (the workspace's conventions) and the
    /// reference sample (feet in the controller's foot order). Allocates nothing.
    ///
    /// # Errors
    /// [`WbcError::DimensionMismatch`] if `q`, `v` or `reference.feet` have the wrong size
    /// (the command is then unchanged); [`WbcError::Model`] if a kinematic pass overflows
    /// (a base position beyond the model's range). Non-finite values, and finite ones whose
    /// wrench or torques overflow, are not errors: they give a status
    /// ([`ControlStatus::NonFiniteMeasurement`], [`ControlStatus::NonFiniteReference`],
    /// [`ControlStatus::NonFiniteResult`]) and the safe command.
    pub fn tick(
        &mut self,
        q: &[f64],
        v: &[f64],
        reference: &TrackingReference,
    ) -> Result<&Command, WbcError> {
        check_dimension("q", self.model.nq(), q.len())?;
        check_dimension("v", self.model.nv(), v.len())?;
        check_dimension("reference feet", self.feet.len(), reference.feet.len())?;
        let quat_norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(q.iter().chain(v).all(|x| x.is_finite()) && quat_norm > 1e-6) {
            self.safe_command(v, ControlStatus::NonFiniteMeasurement);
            return Ok(&self.command);
        }
        if !reference_is_finite(reference) {
            self.safe_command(v, ControlStatus::NonFiniteReference);
            return Ok(&self.command);
        }
        self.compute(q, v, reference)?;
        Ok(&self.command)
    }

    /// The safe command: joint damping, zero where a joint rate is not finite.
    fn safe_command(&mut self, v: &[f64], status: ControlStatus) {
        let d = self.settings.safe_damping;
        for ((t, &qd), &limit) in self
            .command
            .torques
            .iter_mut()
            .zip(&v[6..])
            .zip(&self.limits)
        {
            *t = if qd.is_finite() {
                (-d * qd).clamp(-limit, limit)
            } else {
                0.0
            };
        }
        let c = &mut self.command;
        c.status = status;
        c.allocation = AllocationStatus::Skipped;
        c.clamp = TorqueClamp::default();
        c.forces.fill(Vector3::zeros());
        c.desired_wrench = Wrench::zero();
        c.slack = Wrench::zero();
    }

    /// The safe command for a finite measurement and reference whose result overflows, with
    /// the measured fields of the last valid tick.
    fn overflowed(&mut self, v: &[f64]) {
        self.safe_command(v, ControlStatus::NonFiniteResult);
        self.last_valid.restore(&mut self.command);
    }

    /// Steps 1–5 of the [module docs](self) at a finite `(q, v)` and reference; the safe
    /// command if the desired wrench or any number of the command is not finite.
    fn compute(
        &mut self,
        q: &[f64],
        v: &[f64],
        reference: &TrackingReference,
    ) -> Result<(), WbcError> {
        let measured = self.measure(q, v, reference)?;
        let pd = centroidal_pd(&self.gains, reference, &measured, &base_orientation(q));
        if !pd.wrench.is_finite() {
            self.overflowed(v);
            return Ok(());
        }
        let (f, m) = (&pd.wrench.force, &pd.wrench.moment);
        let wrench = Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z);
        let allocation = self
            .allocation
            .solve(&wrench, &self.levers, &self.contact)?;
        self.leg_torques(reference);
        self.command.clamp = TorqueClamp::apply(&mut self.command.torques, &self.limits);
        self.record(allocation, &measured, &pd);
        if self.command.is_finite() {
            self.last_valid.save(&self.command);
        } else {
            self.overflowed(v);
        }
        Ok(())
    }

    /// Step 1: one CCRBA pass at `(q, v)` gives the measured centroidal state, the gravity
    /// torques and, per foot, its position, Jacobian rows, velocity, moment arm and contact flag.
    fn measure(
        &mut self,
        q: &[f64],
        v: &[f64],
        reference: &TrackingReference,
    ) -> Result<CentroidalState, WbcError> {
        ccrba(&self.model, &mut self.data, q, v)?;
        let h = *self.data.centroidal_momentum();
        let measured = CentroidalState {
            com: *self.data.com(),
            linear_momentum: Vector3::new(h[0], h[1], h[2]),
            angular_momentum: Vector3::new(h[3], h[4], h[5]),
        };
        if self.settings.gravity_compensation {
            self.gravity_torques();
        }
        self.foot_kinematics(v, &measured.com, reference);
        Ok(measured)
    }

    /// `g(q) = −A_g,linᵀ g` from the last CCRBA pass: `A_g`'s linear rows are `m J_com`.
    fn gravity_torques(&mut self) {
        let gravity = self.model.gravity();
        let ag = self.data.centroidal_map().as_slice();
        for (c, g) in self.gravity.iter_mut().enumerate() {
            let col = &ag[6 * c..6 * c + 3];
            *g = -(gravity.x * col[0] + gravity.y * col[1] + gravity.z * col[2]);
        }
    }

    /// Per foot, from the last CCRBA pass's joint placements and world joint Jacobian: its
    /// position `p_i`, its `LocalWorldAligned` Jacobian rows on its supporting columns
    /// (`(v_O + ω × p, ω)` per world column), its velocity `J_i v`, the moment arm `c_i − x` of
    /// its contact point, and whether the reference has it in contact.
    fn foot_kinematics(&mut self, v: &[f64], com: &Vector3<f64>, reference: &TrackingReference) {
        let placements = self.data.joint_placements();
        let columns = self.data.joint_jacobians().as_slice();
        let offset = Vector3::new(0.0, 0.0, -self.settings.contact_offset);
        for i in 0..self.feet.len() {
            let p = placements[self.foot_joint[i]]
                .compose(&self.foot_placement[i])
                .translation;
            let mut vel = Vector3::zeros();
            for (n, &c) in self.support[i].iter().enumerate() {
                let col = &columns[6 * c..6 * c + 6];
                let w = Vector3::new(col[3], col[4], col[5]);
                let lin = Vector3::new(col[0], col[1], col[2]) + w.cross(&p);
                vel += lin * v[c];
                self.jac_linear[i][n] = lin;
                self.jac_angular[i][n] = w;
            }
            self.command.feet[i] = p;
            self.velocities[i] = vel;
            self.levers[i] = p + offset - com;
            self.contact[i] = reference.feet[i].in_contact;
        }
    }

    /// Step 4, eq. (5) on the actuated columns, into the command's torques:
    /// `τ = g(q) + Σ_i J_c,iᵀ(−F_i) + J_iᵀ(K∘(p_ref,i − p_i) + D∘(ṗ_ref,i − ṗ_i))`, with the
    /// stance gains and the allocated force for a foot in contact, the swing gains and `F_i = 0`
    /// otherwise.
    fn leg_torques(&mut self, reference: &TrackingReference) {
        let s = &self.settings;
        let c = &mut self.command;
        if s.gravity_compensation {
            c.torques.copy_from_slice(&self.gravity[6..]);
        } else {
            c.torques.fill(0.0);
        }
        let rho = s.contact_offset;
        for i in 0..self.feet.len() {
            let gains = if self.contact[i] { &s.stance } else { &s.swing };
            let r = &reference.feet[i];
            let impedance = gains.stiffness.component_mul(&(r.position - c.feet[i]))
                + gains
                    .damping
                    .component_mul(&(r.velocity - self.velocities[i]));
            let push = -self.allocation.forces()[i];
            for (n, &col) in self.support[i].iter().enumerate() {
                if col < 6 {
                    continue;
                }
                let (lin, w) = (&self.jac_linear[i][n], &self.jac_angular[i][n]);
                // Material point of the contact: J_lin − [d]× J_ω with d = (0, 0, −ρ).
                let jc = Vector3::new(lin.x - rho * w.y, lin.y + rho * w.x, lin.z);
                c.torques[col - 6] += jc.dot(&push) + lin.dot(&impedance);
            }
        }
    }

    /// Writes the tick's outcome, wrenches, forces and errors into the command (its torques and
    /// clamp are already written).
    fn record(
        &mut self,
        allocation: AllocationStatus,
        measured: &CentroidalState,
        pd: &CentroidalPd,
    ) {
        let c = &mut self.command;
        c.status = if matches!(allocation, AllocationStatus::Failed(_)) {
            ControlStatus::AllocationFailed
        } else {
            ControlStatus::Ok
        };
        c.allocation = allocation;
        c.desired_wrench = pd.wrench;
        c.slack = Wrench::from_vector(self.allocation.slack());
        c.forces.copy_from_slice(self.allocation.forces());
        c.com = measured.com;
        c.com_error = pd.com_error;
        c.orientation_error = pd.orientation_error;
    }
}

/// The gains of eq. (3) with the stiffnesses in N/m and N·m/rad (resolved from the settings
/// with the robot's mass and inertia), the dampings in 1/s.
#[derive(Clone, Copy, Debug)]
struct CentroidalStiffness {
    kc: Vector3<f64>,
    dc: Vector3<f64>,
    kb: Vector3<f64>,
    db: Vector3<f64>,
}

impl CentroidalStiffness {
    /// `Kc = m ω_c²`, `Kb` from [`BaseStiffness::resolve`](crate::BaseStiffness::resolve)
    /// with the diagonal `inertia` of the composite rotational inertia.
    fn resolve(settings: &WbcSettings, mass: f64, inertia: &Vector3<f64>) -> Self {
        let c = &settings.centroidal;
        Self {
            kc: c.com_frequency.component_mul(&c.com_frequency) * mass,
            dc: c.dc,
            kb: c.kb.resolve(inertia),
            db: c.db,
        }
    }
}

/// The diagonal of the composite rotational inertia `I_G` about the CoM (all joints locked,
/// kg·m², base axes) at the joint positions of `q`: the angular block of the centroidal
/// momentum matrix on the base's angular velocity columns, with the base orientation set to
/// the identity so base and world axes coincide.
fn composite_rotational_inertia(
    model: &Model,
    data: &mut Data,
    q: &[f64],
) -> Result<Vector3<f64>, WbcError> {
    check_dimension("nominal configuration", model.nq(), q.len())?;
    let mut level = q.to_vec();
    level[3..7].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
    let v = vec![0.0; model.nv()];
    ccrba(model, data, &level, &v)?;
    let ag = data.centroidal_map();
    Ok(Vector3::new(ag[(3, 3)], ag[(4, 4)], ag[(5, 5)]))
}

/// The desired wrench of eq. (3) and the errors it acts on.
struct CentroidalPd {
    /// `W` (world axes, about the measured CoM, gravity excluded).
    wrench: Wrench,
    /// `x_ref − x` (world, m).
    com_error: Vector3<f64>,
    /// `log(R_ref Rᵀ)` (world, rad).
    orientation_error: Vector3<f64>,
}

/// Step 2, eq. (3): `W = W_ref + [Kc∘(x_ref − x) + Dc∘(l_ref − l); Kb∘log(R_ref Rᵀ) +
/// Db∘(k_ref − k)]` from the measured centroidal state and base orientation `rotation`.
fn centroidal_pd(
    gains: &CentroidalStiffness,
    reference: &TrackingReference,
    measured: &CentroidalState,
    rotation: &UnitQuaternion<f64>,
) -> CentroidalPd {
    let com_error = reference.com - measured.com;
    let orientation_error = orientation_error(&reference.base_orientation, rotation);
    let force = reference.wrench.force
        + gains.kc.component_mul(&com_error)
        + gains
            .dc
            .component_mul(&(reference.linear_momentum - measured.linear_momentum));
    let moment = reference.wrench.moment
        + gains.kb.component_mul(&orientation_error)
        + gains
            .db
            .component_mul(&(reference.angular_momentum - measured.angular_momentum));
    CentroidalPd {
        wrench: Wrench { force, moment },
        com_error,
        orientation_error,
    }
}

/// Per foot: its frame's name, its joint, its placement in that joint's frame, and the velocity
/// columns of the joints that move it (root first).
struct FootChains {
    names: Vec<String>,
    joints: Vec<usize>,
    placements: Vec<Placement>,
    support: Vec<Vec<usize>>,
}

/// The [`FootChains`] of `feet` in `model`.
fn foot_chains(model: &Model, feet: &[FrameId]) -> Result<FootChains, WbcError> {
    let mut foot_names = Vec::with_capacity(feet.len());
    let mut foot_joint = Vec::with_capacity(feet.len());
    let mut foot_placement = Vec::with_capacity(feet.len());
    let mut support = Vec::with_capacity(feet.len());
    for &f in feet {
        let frame = model.frame(f)?;
        let Some(joint) = frame.joint else {
            return Err(WbcError::FootFixedToWorld {
                name: frame.name.clone(),
            });
        };
        foot_names.push(frame.name.clone());
        foot_joint.push(joint);
        foot_placement.push(frame.placement);
        let mut columns = Vec::new();
        let mut next = Some(joint);
        while let Some(j) = next {
            let jt = &model.joints()[j];
            columns.extend((jt.idx_v..jt.idx_v + jt.kind.nv()).rev());
            next = jt.parent;
        }
        columns.reverse();
        support.push(columns);
    }
    Ok(FootChains {
        names: foot_names,
        joints: foot_joint,
        placements: foot_placement,
        support,
    })
}

/// The base orientation of `q` (world from base), normalised.
pub(crate) fn base_orientation(q: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]))
}

/// Whether every value of a reference is finite (without allocating).
fn reference_is_finite(r: &TrackingReference) -> bool {
    let v3 = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
    r.time.is_finite()
        && v3(&r.com)
        && v3(&r.linear_momentum)
        && v3(&r.angular_momentum)
        && r.base_orientation.coords.iter().all(|x| x.is_finite())
        && r.wrench.is_finite()
        && r.feet.iter().all(|f| v3(&f.position) && v3(&f.velocity))
}
