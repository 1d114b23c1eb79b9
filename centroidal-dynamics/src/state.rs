//! The centroidal state and the wrench: plain data on world axes.

use nalgebra::{Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// Gravity acceleration `g` on world axes (m/s²): `(0, 0, -9.81)`.
pub const GRAVITY: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// The centroidal state `(x, l, k)` of a robot at one instant.
///
/// All three vectors are on world axes (or on the axes of a motion pattern's local frame after
/// [`PatternFrame::state_to_local`](crate::PatternFrame::state_to_local)).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CentroidalState {
    /// Centre of mass position `x` (m).
    pub com: Vector3<f64>,
    /// Linear momentum `l = m ẋ` (kg·m/s).
    pub linear_momentum: Vector3<f64>,
    /// Angular momentum `k` about the centre of mass (kg·m²/s).
    pub angular_momentum: Vector3<f64>,
}

impl CentroidalState {
    /// A state at rest: CoM at `com`, zero momenta.
    #[must_use]
    pub fn at_rest(com: Vector3<f64>) -> Self {
        Self {
            com,
            linear_momentum: Vector3::zeros(),
            angular_momentum: Vector3::zeros(),
        }
    }

    /// The centroidal momentum `h = [l; k]` (linear first).
    #[must_use]
    pub fn momentum(&self) -> Vector6<f64> {
        Vector6::new(
            self.linear_momentum.x,
            self.linear_momentum.y,
            self.linear_momentum.z,
            self.angular_momentum.x,
            self.angular_momentum.y,
            self.angular_momentum.z,
        )
    }

    /// CoM velocity `ẋ = l / m` (m/s) for mass `m` (kg).
    #[must_use]
    pub fn com_velocity(&self, mass: f64) -> Vector3<f64> {
        self.linear_momentum / mass
    }

    /// Whether every component is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.com.iter().all(|v| v.is_finite())
            && self.linear_momentum.iter().all(|v| v.is_finite())
            && self.angular_momentum.iter().all(|v| v.is_finite())
    }
}

/// A wrench `W = [f; τ]`: a force and a moment, linear part first like every spatial vector of
/// this workspace.
///
/// The reference point and the axes depend on the use; in this crate a *centroidal wrench* is
/// the sum of the contact wrenches about the centre of mass on world axes, gravity excluded:
/// `W = [Σ_e F_e; Σ_e κ_e]`, so that `l̇ = m g + f` and `k̇ = τ` (see [`crate::dynamics`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Wrench {
    /// Force `f` (N).
    pub force: Vector3<f64>,
    /// Moment `τ` about the reference point (N·m).
    pub moment: Vector3<f64>,
}

impl Wrench {
    /// The zero wrench.
    #[must_use]
    pub fn zero() -> Self {
        Self {
            force: Vector3::zeros(),
            moment: Vector3::zeros(),
        }
    }

    /// The wrench as a 6-vector `[f; τ]`.
    #[must_use]
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.force.x,
            self.force.y,
            self.force.z,
            self.moment.x,
            self.moment.y,
            self.moment.z,
        )
    }

    /// The wrench of a 6-vector `[f; τ]`.
    #[must_use]
    pub fn from_vector(w: &Vector6<f64>) -> Self {
        Self {
            force: Vector3::new(w[0], w[1], w[2]),
            moment: Vector3::new(w[3], w[4], w[5]),
        }
    }

    /// Whether every component is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.force.iter().all(|v| v.is_finite()) && self.moment.iter().all(|v| v.is_finite())
    }
}

impl std::ops::Add for Wrench {
    type Output = Self;
    fn add(self, rhs: Self) -> Self {
        Self {
            force: self.force + rhs.force,
            moment: self.moment + rhs.moment,
        }
    }
}

impl std::ops::AddAssign for Wrench {
    fn add_assign(&mut self, rhs: Self) {
        self.force += rhs.force;
        self.moment += rhs.moment;
    }
}
