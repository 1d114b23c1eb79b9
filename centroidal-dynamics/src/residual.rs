//! The residual checker: how far a centroidal trajectory and its contact forces are from
//! satisfying the dynamics (2b)–(2d) and the constraints (2e)–(2f) of the paper.
//!
//! For steps `i >= 1` (dynamics) and `i >= 0` (constraints), with `t_i = t0 + i·dt` and the
//! contacts of effectors in contact at `t_i` applied at their active phases:
//!
//! ```text
//! com              = max_i ‖x_i - x_{i-1} - (Δ/m) l_i‖_∞                      (m)
//! linear_momentum  = max_i ‖l_i - l_{i-1} - m g Δ - Σ_e F_{e,i} Δ‖_∞           (kg·m/s)
//! angular_momentum = max_i ‖k_i - k_{i-1} - Σ_e κ_{e,i}(x_i) Δ‖_∞              (kg·m²/s)
//! wrench           = max_i ‖W_i - Σ_e [F_{e,i}; κ_{e,i}(x_i)]‖_∞               (N, N·m)
//! ```
//!
//! and, with `f = R_eᵀ F` the force in the contact's own frame:
//!
//! ```text
//! friction      = max max(0, ‖f_xy‖ - μ max(f_z, 0))       (N; cone ‖f_xy‖ <= μ f_z, eq. 2e)
//! unilaterality = max max(0, -f_z)                          (N; f_z >= 0)
//! cop           = max distance of z outside its box, ∞-norm (m; eq. 2d's CoP bounds)
//! swing_force   = max max(‖F‖, |τ|) over effectors NOT in contact that carry a force
//! reach         = max max(0, ‖p_e - (x_i + o_e)‖ - L_e)     (m; eq. 2f with a hip offset)
//! ```
//!
//! The reach limit follows momentumopt: `o_e` is a constant offset of the effector's hip
//! relative to the CoM on world axes (zero gives the paper's `‖p_e - x‖ <= L_max`). It is
//! checked for effectors in contact only (a swing foot has no planned position here).
//! Every magnitude is 0 when its condition holds, and records the step where it is largest.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::dynamics::{applied_forces, contact_wrench, plan_columns};
use crate::{
    CentroidalError, CentroidalModel, CentroidalTrajectory, ContactPlan, HeadingProfile, check,
};

/// A per-effector reach limit: `‖p_e - (x + offset)‖ <= max_length`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ReachLimitData")]
pub struct ReachLimit {
    effector: String,
    max_length: f64,
    offset: Vector3<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ReachLimitData {
    effector: String,
    max_length: f64,
    offset: Vector3<f64>,
}

impl TryFrom<ReachLimitData> for ReachLimit {
    type Error = CentroidalError;
    fn try_from(d: ReachLimitData) -> Result<Self, Self::Error> {
        Self::new(d.effector, d.max_length, d.offset)
    }
}

impl ReachLimit {
    /// The limit of effector `effector`: maximum distance `max_length` (m, positive) between
    /// the contact position and the hip point `x + offset` (`offset` on world axes, m: for
    /// instance the leg's hip joint relative to the CoM).
    ///
    /// # Errors
    /// [`CentroidalError::NonFinite`], [`CentroidalError::OutOfRange`].
    pub fn new(
        effector: impl Into<String>,
        max_length: f64,
        offset: Vector3<f64>,
    ) -> Result<Self, CentroidalError> {
        let effector = effector.into();
        check::positive(max_length, || format!("reach limit of {effector}"))?;
        check::finite3(&offset, || format!("reach offset of {effector}"))?;
        Ok(Self {
            effector,
            max_length,
            offset,
        })
    }

    /// The effector's name.
    #[must_use]
    pub fn effector(&self) -> &str {
        &self.effector
    }

    /// Maximum length `L_e` (m).
    #[must_use]
    pub fn max_length(&self) -> f64 {
        self.max_length
    }

    /// Hip offset `o_e` relative to the CoM (world axes, m).
    #[must_use]
    pub fn offset(&self) -> Vector3<f64> {
        self.offset
    }
}

/// The largest value of one residual or violation, and the step where it occurs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Worst {
    /// The magnitude (0 when the condition holds everywhere).
    pub value: f64,
    /// The step index of the largest magnitude, `None` if it is 0 everywhere.
    pub step: Option<usize>,
}

impl Worst {
    fn record(&mut self, value: f64, step: usize) {
        // A NaN is recorded (once), so it cannot hide behind a finite maximum.
        if value > self.value || (value.is_nan() && !self.value.is_nan()) {
            self.value = value;
            self.step = Some(step);
        }
    }
}

/// The dynamics residuals and constraint violations of a trajectory (see the
/// [module docs](self) for each definition and unit).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DynamicsResidual {
    /// CoM update residual (m).
    pub com: Worst,
    /// Linear momentum update residual (kg·m/s).
    pub linear_momentum: Worst,
    /// Angular momentum update residual (kg·m²/s).
    pub angular_momentum: Worst,
    /// Mismatch of the stored wrench with the contact forces (N and N·m).
    pub wrench: Worst,
    /// Friction cone violation (N).
    pub friction: Worst,
    /// Negative normal force (N).
    pub unilaterality: Worst,
    /// CoP outside its box (m).
    pub cop: Worst,
    /// Force or torque on an effector not in contact (N or N·m).
    pub swing_force: Worst,
    /// Reach limit violation (m).
    pub reach: Worst,
}

impl DynamicsResidual {
    /// The largest of the dynamics residuals (`com`, `linear_momentum`, `angular_momentum`,
    /// `wrench`), mixed units.
    #[must_use]
    pub fn max_dynamics(&self) -> f64 {
        [
            self.com,
            self.linear_momentum,
            self.angular_momentum,
            self.wrench,
        ]
        .iter()
        .fold(0.0, |m, w| m.max(w.value))
    }

    /// The largest of the constraint violations, mixed units.
    #[must_use]
    pub fn max_violation(&self) -> f64 {
        [
            self.friction,
            self.unilaterality,
            self.cop,
            self.swing_force,
            self.reach,
        ]
        .iter()
        .fold(0.0, |m, w| m.max(w.value))
    }
}

impl CentroidalModel {
    /// The residuals of `trajectory` (with its contact forces) under the contact plan `plan` and
    /// the reach limits `reach` (one per effector at most; effectors without one are not
    /// checked for reach).
    ///
    /// # Errors
    /// [`CentroidalError::MissingContactForces`] if the trajectory has no forces;
    /// [`CentroidalError::UnknownName`] if a force column or a reach limit names an
    /// effector that `plan` does not have.
    pub fn residual(
        &self,
        trajectory: &CentroidalTrajectory,
        plan: &ContactPlan,
        reach: &[ReachLimit],
    ) -> Result<DynamicsResidual, CentroidalError> {
        self.residual_with_heading(trajectory, plan, reach, None)
    }

    /// [`CentroidalModel::residual`] of a motion that turns with `heading`: at `t` each reach
    /// limit's hip offset `o_e` (world axes, at the heading's start) is turned by
    /// `R_z(ψ(t) − ψ(t_0))` ([`HeadingProfile::turn_vector`]); `None` is
    /// [`CentroidalModel::residual`].
    ///
    /// # Errors
    /// As [`CentroidalModel::residual`].
    pub fn residual_with_heading(
        &self,
        trajectory: &CentroidalTrajectory,
        plan: &ContactPlan,
        reach: &[ReachLimit],
        heading: Option<&HeadingProfile>,
    ) -> Result<DynamicsResidual, CentroidalError> {
        let forces = trajectory
            .forces()
            .ok_or(CentroidalError::MissingContactForces)?;
        let columns = plan_columns(plan, forces)?;
        let reach_index = reach
            .iter()
            .map(|r| plan.effector_index(&r.effector).map(|e| (e, r)))
            .collect::<Result<Vec<_>, _>>()?;
        let m = self.mass();
        let dt = trajectory.dt();
        let states = trajectory.states();
        let mut r = DynamicsResidual::default();

        for (i, (s, w)) in states.iter().zip(trajectory.wrenches()).enumerate() {
            let t = trajectory.time(i);
            let applied = || applied_forces(plan, forces, &columns, i, t);
            let sum = contact_wrench(&s.com, applied());
            r.wrench.record((w.to_vector() - sum.to_vector()).amax(), i);
            if let Some(prev) = i.checked_sub(1).and_then(|p| states.get(p)) {
                let rx = s.com - prev.com - s.linear_momentum * (dt / m);
                let rl =
                    s.linear_momentum - prev.linear_momentum - (self.weight() + sum.force) * dt;
                let rk = s.angular_momentum - prev.angular_momentum - sum.moment * dt;
                r.com.record(rx.amax(), i);
                r.linear_momentum.record(rl.amax(), i);
                r.angular_momentum.record(rk.amax(), i);
            }
            for (j, &e) in columns.iter().enumerate() {
                let Some(c) = forces.get(i, j) else { continue };
                match plan.active_phase(e, t) {
                    None => r.swing_force.record(c.force.norm().max(c.torque.abs()), i),
                    Some(phase) => {
                        let f = phase.orientation().inverse_transform_vector(&c.force);
                        let tangential = f.xy().norm();
                        r.friction
                            .record((tangential - phase.friction() * f.z.max(0.0)).max(0.0), i);
                        r.unilaterality.record((-f.z).max(0.0), i);
                        r.cop.record(phase.cop_box().violation(&c.cop), i);
                    }
                }
            }
            for (e, limit) in &reach_index {
                if let Some(phase) = plan.active_phase(*e, t) {
                    let offset = heading.map_or(limit.offset, |h| h.turn_vector(t, &limit.offset));
                    let d = (phase.position() - (s.com + offset)).norm();
                    r.reach.record((d - limit.max_length).max(0.0), i);
                }
            }
        }
        Ok(r)
    }
}
