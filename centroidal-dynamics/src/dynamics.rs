//! The discrete centroidal dynamics of the paper's eq. (2b)–(2d), semi-implicit Euler.
//!
//! With mass `m` (kg), step `Δ` (s), gravity `g = (0, 0, -9.81)` (m/s²) and, for every
//! effector `e` in contact at step `t`, a force `F_{e,t}` (world, N), a CoP `z_{e,t}` (contact
//! frame x, y; m) and a yaw torque `τ_{e,t}` (N·m about the contact normal):
//!
//! ```text
//! l_t = l_{t-1} + m g Δ + Σ_e F_{e,t} Δ                      (2b, linear momentum)
//! x_t = x_{t-1} + (Δ / m) l_t                                (2b, CoM)
//! k_t = k_{t-1} + Σ_e κ_{e,t} Δ                              (2b, angular momentum)
//! κ_{e,t} = (p_e - x_t) × F_{e,t} + γ_{e,t}                   (2c)
//! γ_{e,t} = (R_e[:, x,y] z_{e,t}) × F_{e,t} + R_e[:, z] τ_{e,t}   (2d)
//! ```
//!
//! The update is semi-implicit: the new linear momentum `l_t` moves the CoM, and the moment
//! arms are taken from the new CoM `x_t`. `p_e` is the contact position and `R_e` the contact
//! orientation of the active phase (world); `κ` is the moment of the contact about the CoM.
//! The sum runs over the effectors in contact at `t_t` only.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::{
    CentroidalError, CentroidalState, CentroidalTrajectory, ContactForce, ContactForces,
    ContactPhase, ContactPlan, GRAVITY, TimeGrid, Wrench, check,
};

/// A contact force applied at a placed contact: the inputs of one term of the sums of
/// eq. (2b)–(2d). (Deserialization checks finiteness and the unit norm of the orientation.)
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "AppliedForceData")]
pub struct AppliedForce {
    /// Contact position `p_e` (world, m).
    pub position: Vector3<f64>,
    /// Contact orientation `R_e` (world from contact frame; z is the surface normal).
    pub orientation: nalgebra::UnitQuaternion<f64>,
    /// Force (world), CoP (contact frame) and yaw torque.
    pub contact: ContactForce,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AppliedForceData {
    position: Vector3<f64>,
    orientation: nalgebra::Quaternion<f64>,
    contact: ContactForce,
}

impl TryFrom<AppliedForceData> for AppliedForce {
    type Error = CentroidalError;
    fn try_from(d: AppliedForceData) -> Result<Self, Self::Error> {
        check::finite3(&d.position, || "applied force, position".to_owned())?;
        if !d.contact.is_finite() {
            return Err(CentroidalError::NonFinite {
                what: "applied force, contact".to_owned(),
                index: 0,
            });
        }
        Ok(Self {
            position: d.position,
            orientation: check::unit_quaternion(d.orientation, || {
                "applied force, orientation".to_owned()
            })?,
            contact: d.contact,
        })
    }
}

impl AppliedForce {
    /// The contact `contact` applied at the placement of `phase`.
    #[must_use]
    pub fn at(phase: &ContactPhase, contact: ContactForce) -> Self {
        Self {
            position: phase.position(),
            orientation: phase.orientation(),
            contact,
        }
    }

    /// The world point where the force acts: `p_e + R_e[:, x,y] z` (m).
    #[must_use]
    pub fn point(&self) -> Vector3<f64> {
        let z = self.contact.cop;
        self.position + self.orientation * Vector3::new(z.x, z.y, 0.0)
    }

    /// The contact's wrench about `com` (world): `[F; κ]` with
    /// `κ = (p_e - com) × F + (R_e[:, x,y] z) × F + R_e[:, z] τ` (eq. 2c–2d).
    #[must_use]
    pub fn wrench_about(&self, com: &Vector3<f64>) -> Wrench {
        let f = self.contact.force;
        let normal = self.orientation * Vector3::z();
        Wrench {
            force: f,
            moment: (self.point() - com).cross(&f) + normal * self.contact.torque,
        }
    }
}

/// The centroidal wrench of a set of contacts about `com`, gravity excluded:
/// `W = Σ_e [F_e; κ_e]` (world axes).
pub fn contact_wrench(
    com: &Vector3<f64>,
    contacts: impl IntoIterator<Item = AppliedForce>,
) -> Wrench {
    contacts
        .into_iter()
        .fold(Wrench::zero(), |w, c| w + c.wrench_about(com))
}

/// The centroidal model of a robot: its total mass. Gravity is [`GRAVITY`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "CentroidalModelData")]
pub struct CentroidalModel {
    mass: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CentroidalModelData {
    mass: f64,
}

impl TryFrom<CentroidalModelData> for CentroidalModel {
    type Error = CentroidalError;
    fn try_from(d: CentroidalModelData) -> Result<Self, Self::Error> {
        Self::new(d.mass)
    }
}

impl CentroidalModel {
    /// A model of total mass `mass` (kg, finite and positive): the robot model's.
    ///
    /// # Errors
    /// [`CentroidalError::NonFinite`], [`CentroidalError::OutOfRange`] for `mass <= 0`.
    pub fn new(mass: f64) -> Result<Self, CentroidalError> {
        check::positive(mass, || "mass".to_owned())?;
        Ok(Self { mass })
    }

    /// Total mass `m` (kg).
    #[must_use]
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Gravity force `m g` (world, N).
    #[must_use]
    pub fn weight(&self) -> Vector3<f64> {
        GRAVITY * self.mass
    }

    /// One step of eq. (2b)–(2d): the state at `t` from the state `prev` at `t - dt` and the
    /// contacts in force during the step. Allocates nothing.
    ///
    /// # Errors
    /// [`CentroidalError::OutOfRange`] for `dt <= 0`, or [`CentroidalError::NonFinite`] (for a
    /// non-finite `dt`, or if the new state is not finite because an input was not).
    pub fn step(
        &self,
        prev: &CentroidalState,
        dt: f64,
        contacts: impl IntoIterator<Item = AppliedForce>,
    ) -> Result<CentroidalState, CentroidalError> {
        check::time_step(dt)?;
        // One pass: Σκ = Σ[(c_e × F_e) + n_e τ_e] - x_t × ΣF_e, c_e the point of application.
        let mut sum_f = Vector3::zeros();
        let mut sum_m = Vector3::zeros();
        for c in contacts {
            let f = c.contact.force;
            sum_f += f;
            sum_m += c.point().cross(&f) + (c.orientation * Vector3::z()) * c.contact.torque;
        }
        let linear_momentum = prev.linear_momentum + (self.weight() + sum_f) * dt;
        let com = prev.com + linear_momentum * (dt / self.mass);
        let angular_momentum = prev.angular_momentum + (sum_m - com.cross(&sum_f)) * dt;
        let next = CentroidalState {
            com,
            linear_momentum,
            angular_momentum,
        };
        if next.is_finite() {
            Ok(next)
        } else {
            Err(CentroidalError::NonFinite {
                what: "centroidal step result".to_owned(),
                index: 0,
            })
        }
    }

    /// Integrates eq. (2b)–(2d) from `initial` (the state at `grid.t0()`) with the contacts of
    /// `forces` applied at their active phases of `plan`: sample `i >= 1` is
    /// `step(sample i-1, dt, forces of row i)`. The result has `forces.len()` samples, the
    /// forces attached, and the wrench of each row about its sample's CoM.
    ///
    /// A force given for an effector that is not in contact at `t_i` has no contact position
    /// and is left out of the dynamics (the residual checker reports it as a swing force).
    ///
    /// # Errors
    /// [`CentroidalError::Empty`] if `forces` has no row, [`CentroidalError::UnknownName`]
    /// if a force column is not in `plan`, [`CentroidalError::NonFinite`].
    pub fn rollout(
        &self,
        initial: &CentroidalState,
        grid: &TimeGrid,
        plan: &ContactPlan,
        forces: ContactForces,
    ) -> Result<CentroidalTrajectory, CentroidalError> {
        if forces.is_empty() {
            return Err(CentroidalError::Empty {
                what: "contact forces".to_owned(),
            });
        }
        let columns = plan_columns(plan, &forces)?;
        let mut states = Vec::with_capacity(forces.len());
        let mut wrenches = Vec::with_capacity(forces.len());
        let mut state = *initial;
        for i in 0..forces.len() {
            let t = grid.time(i);
            let applied = || applied_forces(plan, &forces, &columns, i, t);
            if i > 0 {
                state = self.step(&state, grid.dt(), applied())?;
            }
            wrenches.push(contact_wrench(&state.com, applied()));
            states.push(state);
        }
        CentroidalTrajectory::new(grid.t0(), grid.dt(), states, wrenches, Some(forces))
    }

    /// The wrench that moves the momenta from state `a` to state `b` in `dt` under the
    /// semi-implicit dynamics of eq. (2b)–(2c):
    /// `W = [(l_b − l_a)/dt − m g ; (k_b − k_a)/dt]` (world axes, about the CoM).
    #[must_use]
    pub fn wrench_between(&self, a: &CentroidalState, b: &CentroidalState, dt: f64) -> Wrench {
        Wrench {
            force: (b.linear_momentum - a.linear_momentum) / dt - self.weight(),
            moment: (b.angular_momentum - a.angular_momentum) / dt,
        }
    }

    /// The trajectory through `states` (sample `i` at `grid.time(i)`) with the wrenches that
    /// eq. (2b)–(2c) need to move between consecutive samples:
    ///
    /// `W_i = [(l_i − l_{i−1})/Δ − m g ; (k_i − k_{i−1})/Δ]` for `i ≥ 1`, and `W_0 = W_1`
    /// (a single sample gets the wrench that holds it, `[−m g; 0]`).
    ///
    /// This makes a reference dynamically consistent in its momenta: a controller that
    /// applies `W_{i+1}` over `[t_i, t_{i+1}]` reproduces `l` and `k` exactly. The CoM is
    /// left as given (for a trajectory from the dynamics, `x_i − x_{i−1} = Δ l_i / m`).
    ///
    /// # Errors
    /// [`CentroidalError::Empty`] for no state, [`CentroidalError::NonFinite`] for a non-finite
    /// state.
    pub fn through_states(
        &self,
        grid: &TimeGrid,
        states: Vec<CentroidalState>,
    ) -> Result<CentroidalTrajectory, CentroidalError> {
        let dt = grid.dt();
        let hold = Wrench {
            force: -self.weight(),
            moment: Vector3::zeros(),
        };
        let mut wrenches: Vec<Wrench> = (0..states.len())
            .map(|i| match i.checked_sub(1) {
                None => hold,
                Some(j) => self.wrench_between(&states[j], &states[i], dt),
            })
            .collect();
        if wrenches.len() > 1 {
            wrenches[0] = wrenches[1];
        }
        CentroidalTrajectory::new(grid.t0(), dt, states, wrenches, None)
    }
}

/// For each force column, the index of its effector in `plan`.
pub(crate) fn plan_columns(
    plan: &ContactPlan,
    forces: &ContactForces,
) -> Result<Vec<usize>, CentroidalError> {
    forces
        .effectors()
        .iter()
        .map(|name| plan.effector_index(name))
        .collect()
}

/// The contacts of row `i` applied at the phases active at `t`.
pub(crate) fn applied_forces<'a>(
    plan: &'a ContactPlan,
    forces: &'a ContactForces,
    columns: &'a [usize],
    i: usize,
    t: f64,
) -> impl Iterator<Item = AppliedForce> + 'a {
    columns.iter().enumerate().filter_map(move |(j, &e)| {
        let c = forces.get(i, j)?;
        let phase = plan.active_phase(e, t)?;
        Some(AppliedForce::at(phase, *c))
    })
}
