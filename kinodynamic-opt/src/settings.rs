//! Solver settings: the sequential convex approximation, the conic solver and the consensus
//! loop. Plain `Copy` data with documented defaults, validated once before any solve.

use serde::{Deserialize, Serialize};

use centroidal_dynamics::validate::{check_finite, check_positive, check_range};

use crate::KinoError;
use crate::limits::MAX_ITERATIONS;
use crate::local_optimum::LocalOptimumSettings;
use crate::solo12;

/// Settings of the dynamics optimizer and of the kino-dynamic consensus.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SolverSettings {
    /// Largest number of convex subproblems of a dynamics pass ([`crate::optimize_dynamics`],
    /// [`DynamicsOptimizer::solve`](crate::DynamicsOptimizer::solve) and `solve_tracking`;
    /// the kino-dynamic loop is capped by `max_consensus_iterations`). Default 6; a pass usually
    /// stops after 2 (one from the initial guess, one with the CoM held). With 1 only the
    /// coarse subproblem runs, which never ends a pass: the status is `MaxIterations`, the
    /// way to obtain a result that is not converged on purpose.
    pub max_sca_iterations: usize,
    /// Tolerance on the exact dynamics residual (SI, max-norm over the steps and components of
    /// the CoM (m), linear momentum (kg·m/s) and angular momentum (kg·m²/s) updates, the cross
    /// products evaluated exactly). Default 5e-7: half of the 1e-6 a plan must meet, with one
    /// subproblem fewer than 1e-7 would take on most motions (each costs a third of a run).
    pub dynamics_tolerance: f64,
    /// Proximal weight `ρ₀` of the first subproblem (m⁻², on `Σ_t ‖x_t − x̄_t‖²`, the soft
    /// trust region around the linearization point `x̄`, here the initial guess). Default 100:
    /// free enough to shift the CoM over the support polygons, firm enough that a jump's
    /// push-off does not stretch the legs to their limit in a subproblem whose angular
    /// dynamics is only linearized around the guess.
    pub trust_region_weight: f64,
    /// Proximal weight of every subproblem linearized around a solved iterate (m⁻²). Default
    /// 1e9: the CoM is then held at the previous iterate (to ~1e-9 m), where the cross products
    /// `(p_e − x̄) × F` are linear in the forces, so the subproblem's angular dynamics is exact
    /// and one such subproblem ends a pass. It re-optimizes the forces, CoPs, torques and
    /// momenta; it cannot move the CoM.
    pub frozen_trust_region_weight: f64,
    /// Proximal weight of a consensus subproblem when the CoM or the linear momentum is not yet
    /// in consensus, so that the CoM must follow the kinematics (m⁻²). Default 3e3, then ×β
    /// with every such subproblem. Trade-off: larger keeps the step (and the linearization
    /// error) smaller, but follows the kinematics more slowly.
    pub warm_trust_region_weight: f64,
    /// Factor `β > 1` by which the warm proximal weight grows. Default 10.
    pub trust_region_growth: f64,
    /// Interior-point iteration limit of one conic solve. Default 100.
    pub max_conic_iterations: u32,
    /// Conic feasibility tolerance of the subproblems (relative). Default 1e-8 (Clarabel's),
    /// which keeps the linear dynamics rows far below `dynamics_tolerance`.
    pub conic_feasibility_tolerance: f64,
    /// Conic duality-gap tolerance (absolute and relative). Default 1e-7.
    pub conic_gap_tolerance: f64,
    /// Feasibility tolerance of the first subproblem from the initial guess, whose solution
    /// is only a linearization point. Default 1e-6.
    pub coarse_feasibility_tolerance: f64,
    /// Gap tolerance of that first subproblem. Default 1e-5 (about two interior-point
    /// iterations fewer).
    pub coarse_gap_tolerance: f64,
    /// Largest number of subproblems (each followed by a kinematics pass) of the kino-dynamic
    /// loop, before the trust-region steps of `local_optimum`. Default 8; the loop usually
    /// stops after 2. With 1 only the coarse subproblem runs, which is never in consensus: the
    /// plan's status is `MaxIterations`.
    pub max_consensus_iterations: usize,
    /// Consensus tolerance on the CoM, `max_t ‖x_dyn,t − com(q_kin,t)‖` (m). Default 1e-3.
    pub consensus_com_tolerance: f64,
    /// Consensus tolerance on the linear momentum, `max_t ‖l_dyn,t − (A_g v)_lin‖` (kg·m/s).
    /// Default Solo12's 5e-2 (2 cm/s of CoM velocity); [`SolverSettings::for_robot`] scales it
    /// with the mass ([`CONSENSUS_VELOCITY_TOLERANCE`] × `m`). A first-order kinematics step
    /// solves its velocity at `q_t` and the momentum is measured at `q_{t+1}`: during a jump's
    /// push-off (1 m/s) that alone makes the momenta differ by about 1%, 3e-2 kg·m/s for
    /// Solo12, whatever the dynamics does.
    pub consensus_linear_momentum_tolerance: f64,
    /// Consensus tolerance on the angular momentum, `max_t ‖k_dyn,t − (A_g v)_ang‖`
    /// (kg·m²/s). Default Solo12's 1e-2; [`SolverSettings::for_robot`] scales it with the mass
    /// and the length squared ([`CONSENSUS_ANGULAR_RATE_TOLERANCE`] × `m L²`: angular momentum
    /// is an inertia, which grows as `m L²`, times a rate). In flight the
    /// dynamics' angular momentum is constant, so the kinematics' must be too: its
    /// angular-momentum task must dominate its base-orientation task.
    pub consensus_angular_momentum_tolerance: f64,
    /// Trust-region steps from the schedule's iterate until the objective stops decreasing
    /// (see [`crate::local_optimum`]); `None` (the default, and what a description without the
    /// field gets) keeps the schedule alone. In TOML, an empty `[settings.local_optimum]`
    /// table turns them on with their defaults. Trade-off: each step costs two subproblems
    /// (and, in the consensus, a kinematics pass) for a lower objective.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub local_optimum: Option<LocalOptimumSettings>,
}

/// The consensus tolerance on the linear momentum per kilogram (m/s, a CoM velocity) of
/// [`SolverSettings::for_robot`]: Solo12's 5e-2 kg·m/s divided by its mass
/// ([`solo12::MASS`]), 2 cm/s.
pub const CONSENSUS_VELOCITY_TOLERANCE: f64 = 5e-2 / solo12::MASS;

/// The consensus tolerance on the angular momentum per `m L²` (rad/s; `L` the description's
/// [`length_scale`](crate::MotionDescription::length_scale)) of [`SolverSettings::for_robot`]:
/// Solo12's 1e-2 kg·m²/s divided by its `m L²` ([`solo12::MASS`], [`solo12::LENGTH_SCALE`]),
/// about 0.06 rad/s. A robot of another size moving at the same rates then meets the same
/// tolerance: its angular momenta grow with its inertia, as `m L²` (a tolerance that grows
/// as `m L` stops the consensus of Go2's 10-jump motions with the angular-momentum residual
/// just above it).
pub const CONSENSUS_ANGULAR_RATE_TOLERANCE: f64 =
    1e-2 / (solo12::MASS * solo12::LENGTH_SCALE * solo12::LENGTH_SCALE);

impl Default for SolverSettings {
    /// The settings of [`SolverSettings::for_robot`] for Solo12 ([`solo12::MASS`],
    /// [`solo12::LENGTH_SCALE`]): every default as documented on its field.
    fn default() -> Self {
        Self::for_robot(solo12::MASS, solo12::LENGTH_SCALE)
    }
}

impl SolverSettings {
    /// The default settings for a robot of mass `mass` (kg) and length `length` (m, a
    /// description's [`length_scale`](crate::MotionDescription::length_scale)): the consensus
    /// momentum tolerances [`CONSENSUS_VELOCITY_TOLERANCE`] × `m` and
    /// [`CONSENSUS_ANGULAR_RATE_TOLERANCE`] × `m L²`, the same CoM velocities and rates for any
    /// robot; every other field as documented (the trust-region weights act on the CoM, in
    /// m⁻², and the dynamics tolerance is the accuracy of the SI dynamics residual every plan
    /// is checked at). [`MotionDescription::from_gait`](crate::MotionDescription::from_gait)
    /// uses it.
    ///
    /// ```
    /// use kinodynamic_opt::{SolverSettings, solo12};
    ///
    /// let solo = SolverSettings::for_robot(solo12::MASS, solo12::LENGTH_SCALE);
    /// assert_eq!(solo, SolverSettings::default());
    /// let heavy = SolverSettings::for_robot(16.0, 0.34);
    /// assert!((heavy.consensus_linear_momentum_tolerance - 16.0 * 0.05 / solo12::MASS).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn for_robot(mass: f64, length: f64) -> Self {
        Self {
            consensus_linear_momentum_tolerance: CONSENSUS_VELOCITY_TOLERANCE * mass,
            consensus_angular_momentum_tolerance: CONSENSUS_ANGULAR_RATE_TOLERANCE
                * (mass * length * length),
            ..Self::base()
        }
    }

    /// Every field but the two consensus momentum tolerances (zero here).
    fn base() -> Self {
        Self {
            max_sca_iterations: 6,
            dynamics_tolerance: 5e-7,
            trust_region_weight: 100.0,
            frozen_trust_region_weight: 1e9,
            warm_trust_region_weight: 3e3,
            trust_region_growth: 10.0,
            max_conic_iterations: 100,
            conic_feasibility_tolerance: 1e-8,
            conic_gap_tolerance: 1e-7,
            coarse_feasibility_tolerance: 1e-6,
            coarse_gap_tolerance: 1e-5,
            max_consensus_iterations: 8,
            consensus_com_tolerance: 1e-3,
            consensus_linear_momentum_tolerance: 0.0,
            consensus_angular_momentum_tolerance: 0.0,
            local_optimum: None,
        }
    }

    /// Checks every field: the iteration counts in `[1, MAX_ITERATIONS]`
    /// ([`MAX_ITERATIONS`](crate::MAX_ITERATIONS)), the tolerances positive, the weights
    /// non-negative, the growth above 1.
    ///
    /// # Errors
    /// [`KinoError::OutOfRange`] or [`KinoError::NonFinite`] naming the first bad field.
    pub fn validate(&self) -> Result<(), KinoError> {
        for (name, value) in [
            ("max_sca_iterations", self.max_sca_iterations),
            ("max_consensus_iterations", self.max_consensus_iterations),
            ("max_conic_iterations", self.max_conic_iterations as usize),
        ] {
            check_range(name, value as f64, 1.0, MAX_ITERATIONS as f64)?;
        }
        for (name, value) in [
            ("dynamics_tolerance", self.dynamics_tolerance),
            (
                "conic_feasibility_tolerance",
                self.conic_feasibility_tolerance,
            ),
            ("conic_gap_tolerance", self.conic_gap_tolerance),
            (
                "coarse_feasibility_tolerance",
                self.coarse_feasibility_tolerance,
            ),
            ("coarse_gap_tolerance", self.coarse_gap_tolerance),
            ("consensus_com_tolerance", self.consensus_com_tolerance),
            (
                "consensus_linear_momentum_tolerance",
                self.consensus_linear_momentum_tolerance,
            ),
            (
                "consensus_angular_momentum_tolerance",
                self.consensus_angular_momentum_tolerance,
            ),
        ] {
            check_positive(name, value)?;
        }
        for (name, value) in [
            ("trust_region_weight", self.trust_region_weight),
            ("warm_trust_region_weight", self.warm_trust_region_weight),
            (
                "frozen_trust_region_weight",
                self.frozen_trust_region_weight,
            ),
        ] {
            check_range(name, value, 0.0, f64::INFINITY)?;
        }
        if let Some(local) = &self.local_optimum {
            local.validate()?;
        }
        let growth = self.trust_region_growth;
        check_finite("trust_region_growth", &[growth])?;
        if growth <= 1.0 {
            return Err(KinoError::OutOfRange {
                what: "trust_region_growth".to_owned(),
                value: growth,
                valid: "> 1".to_owned(),
            });
        }
        Ok(())
    }
}
