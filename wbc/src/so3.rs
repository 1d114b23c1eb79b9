//! The logarithmic map of SO(3): the orientation error `q_ref ⊟ q` of eq. (3).
//!
//! `q_ref ⊟ q = log(R_ref Rᵀ)`, the rotation vector (axis × angle, world axes) that turns the
//! measured orientation `R` into the reference `R_ref`: `R_ref = exp([e]×) R`. It equals
//! `R log(Rᵀ R_ref)`, the same error expressed through the body frame. Its norm is the angle
//! between the two orientations, in `[0, π]` — the paper's base orientation tracking error.

use nalgebra::{UnitQuaternion, Vector3};

/// `log(R_ref Rᵀ)` of two unit quaternions (world axes, rad): the rotation vector of
/// `q_ref q⁻¹`, taken on the shorter arc (`w >= 0`), so its norm is at most π.
#[must_use]
pub fn orientation_error(
    reference: &UnitQuaternion<f64>,
    measured: &UnitQuaternion<f64>,
) -> Vector3<f64> {
    let dq = reference * measured.inverse();
    quaternion_log(&dq)
}

/// The rotation vector `θ a` of a unit quaternion `(cos θ/2, a sin θ/2)`, with `θ ∈ [0, π]`.
///
/// Uses `θ = 2 atan2(‖v‖, |w|)`, accurate at every angle (no `acos` near 1); for small angles
/// the factor `θ / ‖v‖` tends to 2 smoothly.
#[must_use]
pub fn quaternion_log(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let w = q.w;
    let v = Vector3::new(q.i, q.j, q.k);
    let (w, v) = if w < 0.0 { (-w, -v) } else { (w, v) };
    let s = v.norm();
    if s < 1e-8 {
        // θ/s = 2/w (1 − s²/(3w²) + …): the first two terms are exact to double precision here.
        return v * (2.0 / w) * (1.0 - s * s / (3.0 * w * w));
    }
    let theta = 2.0 * s.atan2(w);
    v * (theta / s)
}

/// The tilt of a base orientation: the angle (rad) between its z axis and the world's z axis.
#[must_use]
pub fn tilt(orientation: &UnitQuaternion<f64>) -> f64 {
    let z = orientation * Vector3::z();
    z.z.clamp(-1.0, 1.0).acos()
}
