//! Cost weights of the centroidal problem, plain data with documented Solo12 defaults.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use centroidal_dynamics::validate::check_range;

use crate::KinoError;

/// The weights of the cost `Σ_t φ_t` of eq. (2a), in SI units.
///
/// Every term is a weighted square, summed over the steps `t = 1..N` of the grid (not
/// multiplied by `dt`); vector weights act per world axis. Rates are finite differences
/// divided by `dt`, so their weights multiply `1/dt²` times the squared change per step. With
/// `h_ref` the reference momentum (zero on the first dynamics pass, the momentum the
/// kinematics achieved on every consensus pass) and `x_ref` the CoM the kinematics achieved:
///
/// ```text
/// φ = Σ_a w_com_final,a (x_N,a − x_goal,a)² + w_lf ⊙ l_N² + w_kf ⊙ k_N²          (final)
///   + Σ_t [ w_l ⊙ (l_t − l_ref,t)² + w_k ⊙ (k_t − k_ref,t)² ]                    (momentum)
///   + Σ_t [ w_l̇ ⊙ ((l_t − l_{t−1})/dt)² + w_k̇ ⊙ ((k_t − k_{t−1})/dt)² ]          (rates)
///   + Σ_t Σ_e [ w_F ‖F_e,t + m g / n_t‖² + w_Ḟ ⊙ (F_e,t − F_e,t−1)² + w_z ‖z_e,t‖² + w_τ τ_e,t² ]
///   + Σ_via w_via ⊙ (x_t_via − x_via)²                                          (via points)
///   + consensus passes: Σ_t [ w_x,track ⊙ (x_t − x_ref,t)² + w_l,track ⊙ (l_t − l_ref,t)²
///                             + w_k,track ⊙ (k_t − k_ref,t)² ]
/// ```
///
/// `n_t` is the number of contacts at step `t`: the force term pulls each force towards an
/// equal share of the weight (`−m g / n_t`, vertical), not towards zero, so it never pulls the
/// total force away from the weight and standing still is exactly static. `F_e,t−1` is zero
/// when the effector was not in contact at `t − 1` (and `F_e,t` when it is not in contact at
/// `t`), so touchdown and lift-off load and unload the foot smoothly. Units:
/// `x` m, `l` kg·m/s, `k` kg·m²/s, `F` N, `z` m, `τ` N·m.
///
/// The defaults are tuned for Solo12 (2.5 kg) on the 0.01 s grid, walking and jumping: the
/// final terms follow momentumopt's Solo12 configuration; the momentum terms are stronger than
/// momentumopt's, since the first pass must already keep the angular momentum small (a point-foot
/// robot that leans over the edge of its support polygon can only do so by building angular
/// momentum, which the kinematics cannot follow); the consensus weights make the dynamics
/// follow what the kinematics achieves, which is what brings the two into agreement.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CostWeights {
    /// Final CoM `w_com_final` (m⁻²). Default `[1000, 1000, 10000]`.
    pub com_final: Vector3<f64>,
    /// Final linear momentum `w_lf` ((kg·m/s)⁻²). Default `[10, 10, 100]`.
    pub linear_momentum_final: Vector3<f64>,
    /// Final angular momentum `w_kf` ((kg·m²/s)⁻²). Default `[100, 100, 100]`.
    pub angular_momentum_final: Vector3<f64>,
    /// Running linear momentum `w_l` ((kg·m/s)⁻²). Default `[0.1, 0.1, 0.1]`.
    pub linear_momentum: Vector3<f64>,
    /// Running angular momentum `w_k` ((kg·m²/s)⁻²). Default `[100, 100, 100]`.
    pub angular_momentum: Vector3<f64>,
    /// Linear momentum rate `w_l̇` (N⁻²): the net force. Default `[1e-3, 1e-3, 1e-3]`
    /// (momentumopt's 0.005 slows the interior-point solves by half for little change).
    pub linear_momentum_rate: Vector3<f64>,
    /// Angular momentum rate `w_k̇` ((N·m)⁻²). Default `[1, 1, 1]`.
    pub angular_momentum_rate: Vector3<f64>,
    /// Contact force regularization `w_F` (N⁻²), towards an equal share of the weight. Default
    /// 1e-4: it makes the force distribution unique (the one closest to equal shares among
    /// those with the same wrench).
    pub force: f64,
    /// Contact force change per step `w_Ḟ` (N⁻², world axes). Default zero: the term couples
    /// every force with the next step's, which triples the fill of the solver's factorization.
    pub force_rate: Vector3<f64>,
    /// Centre of pressure `w_z` (m⁻²), used only for contacts with a non-degenerate CoP box.
    /// Default 1.
    pub cop: f64,
    /// Yaw torque `w_τ` ((N·m)⁻²), used only when the torque limit is positive. Default 1.
    pub yaw_torque: f64,
    /// Consensus: CoM towards the kinematics' CoM `w_x,track` (m⁻²). Default
    /// `[1e3, 1e3, 1e3]`: the kinematics follows the dynamics' CoM closely anyway, and a strong
    /// pull towards targets that move from one iteration to the next slows the convergence of
    /// the cross products.
    pub com_tracking: Vector3<f64>,
    /// Consensus: linear momentum towards the kinematics' `w_l,track` ((kg·m/s)⁻²). Default
    /// `[10, 10, 10]`.
    pub linear_momentum_tracking: Vector3<f64>,
    /// Consensus: angular momentum towards the kinematics' `w_k,track` ((kg·m²/s)⁻²). Default
    /// `[1e4, 1e4, 1e4]`: the angular momentum of the legs' motion is the kinematics' to
    /// decide, so the dynamics follows it closely.
    pub angular_momentum_tracking: Vector3<f64>,
}

impl Default for CostWeights {
    fn default() -> Self {
        Self {
            com_final: Vector3::new(1000.0, 1000.0, 10000.0),
            linear_momentum_final: Vector3::new(10.0, 10.0, 100.0),
            angular_momentum_final: Vector3::new(100.0, 100.0, 100.0),
            linear_momentum: Vector3::repeat(0.1),
            angular_momentum: Vector3::repeat(100.0),
            linear_momentum_rate: Vector3::repeat(1e-3),
            angular_momentum_rate: Vector3::repeat(1.0),
            force: 1e-4,
            force_rate: Vector3::zeros(),
            cop: 1.0,
            yaw_torque: 1.0,
            com_tracking: Vector3::repeat(1e3),
            linear_momentum_tracking: Vector3::repeat(10.0),
            angular_momentum_tracking: Vector3::repeat(1e4),
        }
    }
}

impl CostWeights {
    /// Checks that every weight is finite and non-negative.
    ///
    /// # Errors
    /// [`KinoError::NonFinite`] or [`KinoError::OutOfRange`] (a negative weight) naming the
    /// first bad weight.
    pub fn validate(&self) -> Result<(), KinoError> {
        let vectors = [
            ("com_final", &self.com_final),
            ("linear_momentum_final", &self.linear_momentum_final),
            ("angular_momentum_final", &self.angular_momentum_final),
            ("linear_momentum", &self.linear_momentum),
            ("angular_momentum", &self.angular_momentum),
            ("linear_momentum_rate", &self.linear_momentum_rate),
            ("angular_momentum_rate", &self.angular_momentum_rate),
            ("force_rate", &self.force_rate),
            ("com_tracking", &self.com_tracking),
            ("linear_momentum_tracking", &self.linear_momentum_tracking),
            ("angular_momentum_tracking", &self.angular_momentum_tracking),
        ];
        for (name, w) in vectors {
            for (axis, &value) in ["x", "y", "z"].iter().zip(w.iter()) {
                check_weight(&format!("{name}.{axis}"), value)?;
            }
        }
        for (name, value) in [
            ("force", self.force),
            ("cop", self.cop),
            ("yaw_torque", self.yaw_torque),
        ] {
            check_weight(name, value)?;
        }
        Ok(())
    }
}

/// A weight must be finite and `>= 0`.
pub(crate) fn check_weight(name: &str, value: f64) -> Result<(), KinoError> {
    if value.is_finite() && value >= 0.0 {
        return Ok(());
    }
    Ok(check_range(
        &format!("cost weight `{name}`"),
        value,
        0.0,
        f64::INFINITY,
    )?)
}
