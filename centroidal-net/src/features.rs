//! The network's input features and targets, exactly as §III-B of the paper, in the current
//! motion pattern's local frame. The layout is versioned by [`FEATURE_LAYOUT_VERSION`].
//!
//! # Input layout (version 1)
//!
//! With `P = nq − 1` position entries per step (`nq` minus one because the base quaternion
//! becomes three angles) and `nv` velocity entries, `S = P + nv` (36 for Solo12):
//!
//! | columns | content |
//! |---|---|
//! | `[s·S, s·S + P)` for `s = 0..10` | generalized positions at step `t − 9 + s` (oldest first, `s = 9` is the current step): base position `x y z`, base roll pitch yaw, joint positions |
//! | `[s·S + P, (s+1)·S)` | generalized velocities at the same step: base linear velocity (base frame), base angular velocity (base frame), joint rates |
//! | `10·S + 4·(w·E + e) + [0, 3)` for `w = 0..101`, `e = 0..E` | contact location of effector `e` at time `t + (w − 50)·dt` (`w = 50` is now) |
//! | `10·S + 4·(w·E + e) + 3` | time until effector `e` next makes contact at that instant, in seconds; 0 while in contact |
//! | `10·S + 404·E` | last-pattern flag: [`LAST_PATTERN_FLAG`] (10) in the last motion pattern, else 0 |
//!
//! Width `10·S + 404·E + 1`: 1977 for Solo12 (`nq = 19`, `nv = 18`, `E = 4`).
//!
//! # Targets (15)
//!
//! `[CoM (3), linear momentum (3), angular momentum about the CoM (3), centroidal force (3),
//! centroidal moment about the CoM (3)]`, for the next planning instant, in the local frame.
//!
//! # "In the local frame"
//!
//! A motion pattern's frame is a rigid transform `T = (R, o)` from local to world
//! coordinates. Points (base position, CoM, contact locations) map as `p_L = Rᵀ (p_W − o)`;
//! free vectors (momenta, force, moment) as `v_L = Rᵀ v_W` (the moment is about the CoM, so a
//! translation of the frame does not change it); the base orientation as `R_L = Rᵀ R_base`,
//! encoded as roll-pitch-yaw (so for a yaw-only pattern frame the local yaw is the world yaw
//! minus the pattern's yaw, wrapped to `(−π, π]`). The base velocities of Pinocchio's `v` are
//! expressed in the base frame and are therefore frame-invariant, as are joint positions,
//! joint rates, and times until contact: they enter unchanged.
//!
//! Roll-pitch-yaw follows Pinocchio's `matrixToRpy`: `R = Rz(yaw) Ry(pitch) Rx(roll)`,
//! `pitch ∈ [−π/2, π/2]`.

use centroidal_dynamics::validate::check_dimension;
use std::ops::Range;

use nalgebra::{Isometry3, Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{NetError, check_finite_f64};

/// Version of the layout above. Weights store it; loading weights of another version fails.
pub const FEATURE_LAYOUT_VERSION: u32 = 1;
/// Number of past planning steps of `(q, v)` in the input (including the current one).
pub const HISTORY_STEPS: usize = 10;
/// Contact samples before the current instant.
pub const WINDOW_BACK: usize = 50;
/// Contact samples after the current instant.
pub const WINDOW_AHEAD: usize = 50;
/// Number of contact samples: `WINDOW_BACK + 1 + WINDOW_AHEAD`.
pub const WINDOW_SAMPLES: usize = WINDOW_BACK + 1 + WINDOW_AHEAD;
/// Entries per effector and contact sample (location and time until contact).
pub const CONTACT_ENTRIES: usize = 4;
/// Value of the last-pattern flag in the last motion pattern.
pub const LAST_PATTERN_FLAG: f64 = 10.0;
/// Number of targets.
pub const OUTPUT_DIM: usize = 15;
/// Planning time step (s): 100 Hz.
pub const PLANNING_DT: f64 = 0.01;

/// Sizes of the feature vector for one robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FeatureLayout {
    /// Generalized positions (with the base quaternion), e.g. 19.
    pub nq: usize,
    /// Generalized velocities, e.g. 18.
    pub nv: usize,
    /// Number of end effectors, e.g. 4.
    pub n_effectors: usize,
}

impl FeatureLayout {
    /// Solo12's layout (a preset): `nq = 19`, `nv = 18`, four feet. Any other robot takes
    /// [`FeatureLayout::new`].
    pub const fn solo12() -> Self {
        FeatureLayout {
            nq: 19,
            nv: 18,
            n_effectors: 4,
        }
    }

    /// A layout for a free-flyer robot; checks `nq ≥ 7`, `nv ≥ 6`, `nq − 7 = nv − 6`, `E ≥ 1`.
    pub fn new(nq: usize, nv: usize, n_effectors: usize) -> Result<Self, NetError> {
        if nq < 7 || nv < 6 || nq - 7 != nv - 6 || n_effectors == 0 {
            return Err(NetError::InvalidSetting {
                what: "feature layout".into(),
                reason: format!(
                    "need a free-flyer robot (nq ≥ 7, nv = nq − 1) and an effector; got nq {nq}, nv {nv}, {n_effectors} effectors"
                ),
            });
        }
        Ok(FeatureLayout {
            nq,
            nv,
            n_effectors,
        })
    }

    /// Position entries per history step, `nq − 1`.
    pub const fn position_dim(&self) -> usize {
        self.nq - 1
    }

    /// Entries per history step, `nq − 1 + nv`.
    pub const fn step_dim(&self) -> usize {
        self.nq - 1 + self.nv
    }

    /// Columns of the position/velocity history (where training noise goes).
    pub const fn history_columns(&self) -> Range<usize> {
        0..HISTORY_STEPS * self.step_dim()
    }

    /// Columns of the contact window.
    pub const fn contact_columns(&self) -> Range<usize> {
        let s = HISTORY_STEPS * self.step_dim();
        s..s + WINDOW_SAMPLES * self.n_effectors * CONTACT_ENTRIES
    }

    /// Column of the last-pattern flag.
    pub const fn flag_column(&self) -> usize {
        self.contact_columns().end
    }

    /// Total input width.
    pub const fn width(&self) -> usize {
        self.flag_column() + 1
    }

    /// First column of contact sample `w` (`0..101`, 50 = now) of effector `e`.
    pub const fn contact_column(&self, w: usize, e: usize) -> usize {
        self.contact_columns().start + CONTACT_ENTRIES * (w * self.n_effectors + e)
    }
}

/// Roll-pitch-yaw of a rotation matrix, `R = Rz(yaw) Ry(pitch) Rx(roll)` (Pinocchio's
/// `matrixToRpy`, including its choice `roll = 0` within 1e-3 rad of gimbal lock).
pub fn matrix_to_rpy(r: &Matrix3<f64>) -> Vector3<f64> {
    let m = (r[(2, 1)] * r[(2, 1)] + r[(2, 2)] * r[(2, 2)]).sqrt();
    let p = (-r[(2, 0)]).atan2(m);
    if (p.abs() - std::f64::consts::FRAC_PI_2).abs() < 1e-3 {
        let y = -(r[(0, 1)]).atan2(r[(1, 1)]);
        Vector3::new(0.0, p, y)
    } else {
        let y = r[(1, 0)].atan2(r[(0, 0)]);
        let rl = r[(2, 1)].atan2(r[(2, 2)]);
        Vector3::new(rl, p, y)
    }
}

/// Rotation matrix of roll-pitch-yaw, `Rz(yaw) Ry(pitch) Rx(roll)`.
pub fn rpy_to_matrix(rpy: &Vector3<f64>) -> Matrix3<f64> {
    *Rotation3::from_euler_angles(rpy.x, rpy.y, rpy.z).matrix()
}

/// The base orientation of `q` (`q[3..7] = qx qy qz qw`), normalised.
pub fn base_rotation(q: &[f64]) -> Result<UnitQuaternion<f64>, NetError> {
    if q.len() < 7 {
        return Err(NetError::DimensionMismatch {
            what: "q (at least the free flyer's 7 entries)".into(),
            expected: 7,
            actual: q.len(),
        });
    }
    let quat = Quaternion::new(q[6], q[3], q[4], q[5]);
    let n = quat.norm();
    check_finite_f64("q (base quaternion q[3..7])", &q[3..7])?;
    if n <= 1e-9 {
        return Err(NetError::OutOfRange {
            what: "norm of the base quaternion q[3..7]".into(),
            value: n,
            valid: "> 1e-9".into(),
        });
    }
    Ok(UnitQuaternion::from_quaternion(quat))
}

/// Writes one history step of the input, `[base position, base rpy, joints, v]` in the local
/// frame `frame` (local → world), into `out` (`layout.step_dim()` entries).
pub fn encode_state(
    layout: &FeatureLayout,
    frame: &Isometry3<f64>,
    q: &[f64],
    v: &[f64],
    out: &mut [f64],
) -> Result<(), NetError> {
    check_dimension("q", layout.nq, q.len())?;
    check_dimension("v", layout.nv, v.len())?;
    check_dimension("state features", layout.step_dim(), out.len())?;
    let rot = base_rotation(q)?;
    let p = frame.inverse_transform_point(&Vector3::new(q[0], q[1], q[2]).into());
    let r_local = frame.rotation.inverse() * rot;
    let rpy = matrix_to_rpy(r_local.to_rotation_matrix().matrix());
    out[0..3].copy_from_slice(p.coords.as_slice());
    out[3..6].copy_from_slice(rpy.as_slice());
    let p_dim = layout.position_dim();
    out[6..p_dim].copy_from_slice(&q[7..]);
    out[p_dim..].copy_from_slice(v);
    Ok(())
}

/// Writes one contact entry (location in the local frame, time until contact) into `out`
/// (4 entries).
pub fn encode_contact(
    frame: &Isometry3<f64>,
    location_world: &Vector3<f64>,
    time_until_contact: f64,
    out: &mut [f64],
) -> Result<(), NetError> {
    check_dimension("contact features", CONTACT_ENTRIES, out.len())?;
    let p = frame.inverse_transform_point(&(*location_world).into());
    out[0..3].copy_from_slice(p.coords.as_slice());
    out[3] = time_until_contact;
    Ok(())
}

/// The 15 centroidal targets of one instant, on world axes.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct CentroidalSample {
    /// Centre of mass (m).
    pub com: Vector3<f64>,
    /// Linear momentum (kg·m/s).
    pub linear_momentum: Vector3<f64>,
    /// Angular momentum about the CoM (kg·m²/s).
    pub angular_momentum: Vector3<f64>,
    /// Centroidal force (N), the force part of the centroidal wrench `W_CoM = [F; M]`, as the
    /// planner that produced the data defines it (only rotated into the local frame here).
    pub force: Vector3<f64>,
    /// Centroidal moment about the CoM (N·m).
    pub moment: Vector3<f64>,
}

impl CentroidalSample {
    /// The 15 targets in the local frame `frame` (local → world).
    pub fn to_local(&self, frame: &Isometry3<f64>) -> [f64; OUTPUT_DIM] {
        let r = frame.rotation;
        let com = frame.inverse_transform_point(&self.com.into()).coords;
        let parts = [
            com,
            r.inverse_transform_vector(&self.linear_momentum),
            r.inverse_transform_vector(&self.angular_momentum),
            r.inverse_transform_vector(&self.force),
            r.inverse_transform_vector(&self.moment),
        ];
        let mut out = [0.0; OUTPUT_DIM];
        for (chunk, p) in out.chunks_exact_mut(3).zip(parts) {
            chunk.copy_from_slice(p.as_slice());
        }
        out
    }

    /// The inverse of [`CentroidalSample::to_local`]: world quantities from 15 local targets.
    pub fn from_local(local: &[f64; OUTPUT_DIM], frame: &Isometry3<f64>) -> Self {
        let v = |i: usize| Vector3::new(local[i], local[i + 1], local[i + 2]);
        let r = frame.rotation;
        CentroidalSample {
            com: frame.transform_point(&v(0).into()).coords,
            linear_momentum: r.transform_vector(&v(3)),
            angular_momentum: r.transform_vector(&v(6)),
            force: r.transform_vector(&v(9)),
            moment: r.transform_vector(&v(12)),
        }
    }
}
