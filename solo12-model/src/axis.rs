//! Joint axes: a coordinate axis known at compile time ([`CoordinateAxis`]), so that the kernels
//! of a revolute joint about `x`, `y` or `z` are branch-free, or a general unit axis.

use nalgebra::Vector3;

/// The axis of a one-degree-of-freedom joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Axis {
    X,
    Y,
    Z,
    General(Vector3<f64>),
}

impl Axis {
    pub(crate) fn new(axis: &Vector3<f64>) -> Self {
        if *axis == Vector3::x() {
            Axis::X
        } else if *axis == Vector3::y() {
            Axis::Y
        } else if *axis == Vector3::z() {
            Axis::Z
        } else {
            Axis::General(*axis)
        }
    }
}

/// A coordinate axis known at compile time.
pub(crate) trait CoordinateAxis {
    /// Its index (x 0, y 1, z 2).
    const INDEX: usize;
    /// The two other indices `(p, q)` in rotation order (`e_p × e_q = e_A`).
    const PLANE: (usize, usize) = ((Self::INDEX + 1) % 3, (Self::INDEX + 2) % 3);
}

/// The x axis.
pub(crate) struct AxisX;
/// The y axis.
pub(crate) struct AxisY;
/// The z axis.
pub(crate) struct AxisZ;

impl CoordinateAxis for AxisX {
    const INDEX: usize = 0;
}
impl CoordinateAxis for AxisY {
    const INDEX: usize = 1;
}
impl CoordinateAxis for AxisZ {
    const INDEX: usize = 2;
}
