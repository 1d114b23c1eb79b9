//! Solver settings: the sequential convex approximation, the conic solver and the consensus
//! loop. Plain `Copy` data with documented defaults, validated once before any solve.

use serde::{Deserialize, Serialize};

use crate::KinoError;

/// Settings of the dynamics optimizer and of the kino-dynamic consensus.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SolverSettings {
    /// Largest number of convex subproblems per dynamics pass. Default 12. Each linearizes the
    /// cross products around the previous iterate; a pass usually stops after 2–4.
    pub max_sca_iterations: usize,
    /// Tolerance on the exact dynamics residual (SI, max-norm over steps and components of the
    /// CoM (m), linear momentum (kg·m/s) and angular momentum (kg·m²/s) updates, the cross
    /// products evaluated exactly). A pass stops as soon as its iterate meets it. Default 1e-7.
    pub dynamics_tolerance: f64,
    /// Proximal weight `ρ₀` of the first subproblem of a pass (m⁻², on `Σ_t ‖x_t − x̄_t‖²`, the
    /// soft trust region around the linearization point `x̄`). Default 10.
    /// Trade-off: larger keeps each step closer to the linearization point (a smaller
    /// linearization error) and slows the progress of the first subproblems.
    pub trust_region_weight: f64,
    /// Factor `β > 1` by which the proximal weight grows from one subproblem to the next of the
    /// same pass: `ρ_j = ρ₀ βʲ`. Default 10.
    pub trust_region_growth: f64,
    /// Proximal weight of the first subproblem of a consensus pass, whose linearization point is
    /// the previous pass's solution, already close. Default 1e3.
    pub consensus_trust_region_weight: f64,
    /// Interior-point iteration limit of one conic solve. Default 100.
    pub max_conic_iterations: u32,
    /// Conic solver feasibility tolerance (relative). Default 1e-9, tighter than Clarabel's 1e-8,
    /// so that the linear dynamics rows hold well below `dynamics_tolerance`.
    pub conic_feasibility_tolerance: f64,
    /// Conic solver duality-gap tolerance (absolute and relative). Default 1e-8.
    pub conic_gap_tolerance: f64,
    /// Largest number of dynamics passes that track the kinematics (after the first pass).
    /// Default 8.
    pub max_consensus_iterations: usize,
    /// Consensus tolerance on the CoM, `max_t ‖x_dyn,t − com(q_kin,t)‖` (m). Default 1e-3.
    pub consensus_com_tolerance: f64,
    /// Consensus tolerance on the linear momentum, `max_t ‖l_dyn,t − (A_g v)_lin‖` (kg·m/s).
    /// Default 1e-2 (4 mm/s of CoM velocity for Solo12).
    pub consensus_linear_momentum_tolerance: f64,
    /// Consensus tolerance on the angular momentum, `max_t ‖k_dyn,t − (A_g v)_ang‖` (kg·m²/s).
    /// Default 1e-2.
    pub consensus_angular_momentum_tolerance: f64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            max_sca_iterations: 12,
            dynamics_tolerance: 1e-7,
            trust_region_weight: 10.0,
            trust_region_growth: 10.0,
            consensus_trust_region_weight: 1e3,
            max_conic_iterations: 100,
            conic_feasibility_tolerance: 1e-9,
            conic_gap_tolerance: 1e-8,
            max_consensus_iterations: 8,
            consensus_com_tolerance: 1e-3,
            consensus_linear_momentum_tolerance: 1e-2,
            consensus_angular_momentum_tolerance: 1e-2,
        }
    }
}

impl SolverSettings {
    /// Checks every field.
    ///
    /// # Errors
    /// [`KinoError::InvalidSetting`] naming the first bad field.
    pub fn validate(&self) -> Result<(), KinoError> {
        let bad = |name, value, requirement| {
            Err(KinoError::InvalidSetting {
                name,
                value,
                requirement,
            })
        };
        if self.max_sca_iterations == 0 {
            return bad("max_sca_iterations", 0.0, ">= 1");
        }
        if self.max_conic_iterations == 0 {
            return bad("max_conic_iterations", 0.0, ">= 1");
        }
        let positive = [
            ("dynamics_tolerance", self.dynamics_tolerance),
            ("conic_feasibility_tolerance", self.conic_feasibility_tolerance),
            ("conic_gap_tolerance", self.conic_gap_tolerance),
            ("consensus_com_tolerance", self.consensus_com_tolerance),
            (
                "consensus_linear_momentum_tolerance",
                self.consensus_linear_momentum_tolerance,
            ),
            (
                "consensus_angular_momentum_tolerance",
                self.consensus_angular_momentum_tolerance,
            ),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return bad(name, value, "finite and > 0");
            }
        }
        for (name, value) in [
            ("trust_region_weight", self.trust_region_weight),
            (
                "consensus_trust_region_weight",
                self.consensus_trust_region_weight,
            ),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return bad(name, value, "finite and >= 0");
            }
        }
        if !(self.trust_region_growth.is_finite() && self.trust_region_growth > 1.0) {
            return bad("trust_region_growth", self.trust_region_growth, "finite and > 1");
        }
        Ok(())
    }
}
