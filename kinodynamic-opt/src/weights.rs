//! Cost weights of the centroidal problem, plain data normalized by the robot's mass and
//! length, with defaults tuned on Solo12.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use centroidal_dynamics::validate::check_range;

use crate::KinoError;
use crate::problem::G;
use crate::solo12;

/// The weights of the cost `Σ_t φ_t` of eq. (2a), normalized by the robot's mass `m` and its
/// length `L` ([`MotionDescription::length_scale`](crate::MotionDescription::length_scale),
/// the leg length of its reach limits), so that one set of weights means the same for any
/// robot.
///
/// Every term is a weighted square, summed over the steps `t = 1..N` of the grid (not
/// multiplied by `dt`); vector weights act per world axis. Rates are finite differences
/// divided by `dt`. With `h_ref` the reference momentum (zero on the first dynamics pass, the
/// momentum the kinematics achieved on every consensus pass) and `x_ref` the CoM the
/// kinematics achieved, in SI units:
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
/// `t`), so touchdown and lift-off load and unload the foot smoothly.
///
/// # Normalization
/// Each field weighs its quantity divided by the robot's scale for it, `w = ŵ / s²`
/// ([`CostWeights::to_si`]):
///
/// | quantity | scale `s` | unit of `ŵ` |
/// |---|---|---|
/// | CoM `x`, CoP `z` | 1 | m⁻² |
/// | linear momentum `l` | `m` | (m/s)⁻² |
/// | angular momentum `k` | `m L` | (m/s)⁻² |
/// | force `F`, linear momentum rate `l̇` | `m g` | 1 |
/// | yaw torque `τ`, angular momentum rate `k̇` | `m g L` | 1 |
///
/// Momenta are then velocities and forces and torques fractions of the weight (and of the
/// weight's moment at the leg's length), so a heavier robot doing the same motion pays the
/// same cost; with weights in SI, the momentum and force terms of a 16 kg robot would weigh
/// 40 times more against its CoM terms than those of a 2.5 kg one.
///
/// The defaults are tuned on Solo12 (2.5 kg, [`solo12::LENGTH_SCALE`] 0.26 m) on the 0.01 s
/// grid, walking and jumping, as SI weights; each default here is that SI weight times its
/// scale² at Solo12 ([`solo12::MASS`], [`solo12::LENGTH_SCALE`]), so Solo12 gets exactly the
/// tuned SI weights. The final terms follow momentumopt's Solo12 configuration; the momentum
/// terms are stronger than momentumopt's, since the first pass must already keep the angular
/// momentum small (a point-foot robot that leans over the edge of its support polygon can only
/// do so by building angular momentum, which the kinematics cannot follow); the consensus
/// weights make the dynamics follow what the kinematics achieves, which is what brings the two
/// into agreement.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CostWeights {
    /// Final CoM `ŵ_com_final` (m⁻²). Default `[1000, 1000, 10000]`.
    pub com_final: Vector3<f64>,
    /// Final linear momentum `ŵ_lf`, on `l / m` ((m/s)⁻²). Default Solo12's SI
    /// `[10, 10, 100]` (kg·m/s)⁻² times `m²`: about `[62.5, 62.5, 625]`.
    pub linear_momentum_final: Vector3<f64>,
    /// Final angular momentum `ŵ_kf`, on `k / (m L)` ((m/s)⁻²). Default Solo12's SI
    /// `[100, 100, 100]` (kg·m²/s)⁻² times `(m L)²`: about 42.25 each.
    pub angular_momentum_final: Vector3<f64>,
    /// Running linear momentum `ŵ_l`, on `l / m` ((m/s)⁻²). Default Solo12's SI 0.1 times
    /// `m²`: about 0.625 each.
    pub linear_momentum: Vector3<f64>,
    /// Running angular momentum `ŵ_k`, on `k / (m L)` ((m/s)⁻²). Default Solo12's SI 100 times
    /// `(m L)²`: about 42.25 each.
    pub angular_momentum: Vector3<f64>,
    /// Linear momentum rate `ŵ_l̇`, on the net force `l̇ / (m g)`. Default Solo12's SI
    /// 1e-3 N⁻² times `(m g)²`: about 0.60 each (momentumopt's 0.005 N⁻² slows the
    /// interior-point solves by half for little change).
    pub linear_momentum_rate: Vector3<f64>,
    /// Angular momentum rate `ŵ_k̇`, on `k̇ / (m g L)`. Default Solo12's SI 1 (N·m)⁻² times
    /// `(m g L)²`: about 40.7 each.
    pub angular_momentum_rate: Vector3<f64>,
    /// Contact force regularization `ŵ_F`, on `F / (m g)`, towards an equal share of the
    /// weight. Default Solo12's SI 1e-4 N⁻² times `(m g)²`: about 0.060. It makes the force
    /// distribution unique (the one closest to equal shares among those with the same wrench).
    pub force: f64,
    /// Contact force change per step `ŵ_Ḟ`, on `F / (m g)` (world axes). Default zero: the
    /// term couples every force with the next step's, which triples the fill of the solver's
    /// factorization.
    pub force_rate: Vector3<f64>,
    /// Centre of pressure `ŵ_z` (m⁻²), used only for contacts with a non-degenerate CoP box.
    /// Default 1.
    pub cop: f64,
    /// Yaw torque `ŵ_τ`, on `τ / (m g L)`, used only when the torque limit is positive.
    /// Default Solo12's SI 1 (N·m)⁻² times `(m g L)²`: about 40.7.
    pub yaw_torque: f64,
    /// Consensus: CoM towards the kinematics' CoM `ŵ_x,track` (m⁻²). Default
    /// `[1e3, 1e3, 1e3]`: the kinematics follows the dynamics' CoM closely anyway, and a strong
    /// pull towards targets that move from one iteration to the next slows the convergence of
    /// the cross products.
    pub com_tracking: Vector3<f64>,
    /// Consensus: linear momentum towards the kinematics' `ŵ_l,track`, on `l / m`
    /// ((m/s)⁻²). Default Solo12's SI 10 times `m²`: about 62.5 each.
    pub linear_momentum_tracking: Vector3<f64>,
    /// Consensus: angular momentum towards the kinematics' `ŵ_k,track`, on `k / (m L)`
    /// ((m/s)⁻²). Default Solo12's SI 1e4 times `(m L)²`: about 4225 each. The angular
    /// momentum of the legs' motion is the kinematics' to decide, so the dynamics follows it
    /// closely.
    pub angular_momentum_tracking: Vector3<f64>,
}

/// The squared scales of the normalization (see [`CostWeights`]) of a robot of mass `m` and
/// length `L`.
#[derive(Clone, Copy, Debug)]
struct Scales {
    /// `m²`.
    linear_momentum: f64,
    /// `(m L)²`.
    angular_momentum: f64,
    /// `(m g)²`.
    force: f64,
    /// `(m g L)²`.
    torque: f64,
}

impl Scales {
    fn of(mass: f64, length: f64) -> Self {
        let square = |s: f64| s * s;
        Self {
            linear_momentum: square(mass),
            angular_momentum: square(mass * length),
            force: square(mass * G),
            torque: square(mass * G * length),
        }
    }
}

impl Default for CostWeights {
    fn default() -> Self {
        let solo12_si = Self {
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
        };
        solo12_si.multiplied(Scales::of(solo12::MASS, solo12::LENGTH_SCALE))
    }
}

impl CostWeights {
    /// These weights in SI units for a robot of mass `mass` (kg) and length `length` (m): each
    /// divided by its scale² (see [`CostWeights`]), the weights of eq. (2a) as the optimizer
    /// uses them. For Solo12 ([`solo12::MASS`], [`solo12::LENGTH_SCALE`]) the defaults give
    /// its tuned SI weights.
    ///
    /// ```
    /// use kinodynamic_opt::{CostWeights, solo12};
    ///
    /// let si = CostWeights::default().to_si(solo12::MASS, solo12::LENGTH_SCALE);
    /// assert!((si.linear_momentum.x - 0.1).abs() < 1e-15);
    /// assert!((si.angular_momentum_tracking.x - 1e4).abs() < 1e-10);
    /// // A robot 16 times heavier pays 16² times less per kg·m/s: the same per m/s.
    /// let heavy = CostWeights::default().to_si(16.0 * solo12::MASS, solo12::LENGTH_SCALE);
    /// assert!((heavy.linear_momentum.x * 256.0 - 0.1).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn to_si(&self, mass: f64, length: f64) -> Self {
        let s = Scales::of(mass, length);
        Self {
            com_final: self.com_final,
            linear_momentum_final: self.linear_momentum_final / s.linear_momentum,
            angular_momentum_final: self.angular_momentum_final / s.angular_momentum,
            linear_momentum: self.linear_momentum / s.linear_momentum,
            angular_momentum: self.angular_momentum / s.angular_momentum,
            linear_momentum_rate: self.linear_momentum_rate / s.force,
            angular_momentum_rate: self.angular_momentum_rate / s.torque,
            force: self.force / s.force,
            force_rate: self.force_rate / s.force,
            cop: self.cop,
            yaw_torque: self.yaw_torque / s.torque,
            com_tracking: self.com_tracking,
            linear_momentum_tracking: self.linear_momentum_tracking / s.linear_momentum,
            angular_momentum_tracking: self.angular_momentum_tracking / s.angular_momentum,
        }
    }

    /// Every weight multiplied by the factor of its quantity in `s` (the inverse of
    /// [`Self::to_si`]).
    fn multiplied(&self, s: Scales) -> Self {
        Self {
            com_final: self.com_final,
            linear_momentum_final: self.linear_momentum_final * s.linear_momentum,
            angular_momentum_final: self.angular_momentum_final * s.angular_momentum,
            linear_momentum: self.linear_momentum * s.linear_momentum,
            angular_momentum: self.angular_momentum * s.angular_momentum,
            linear_momentum_rate: self.linear_momentum_rate * s.force,
            angular_momentum_rate: self.angular_momentum_rate * s.torque,
            force: self.force * s.force,
            force_rate: self.force_rate * s.force,
            cop: self.cop,
            yaw_torque: self.yaw_torque * s.torque,
            com_tracking: self.com_tracking,
            linear_momentum_tracking: self.linear_momentum_tracking * s.linear_momentum,
            angular_momentum_tracking: self.angular_momentum_tracking * s.angular_momentum,
        }
    }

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
