//! Spatial algebra: rigid placements (SE(3)), spatial motions and forces, rigid-body inertias.
//!
//! Spatial vectors are stored linear part first, angular part second, as in Pinocchio and in
//! the rest of this workspace. A placement `aMb` maps coordinates in frame `b` to frame `a`:
//! `p_a = R p_b + t`. Motions and forces are expressed at the origin of, and on the axes of, the
//! frame they are given in (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, ch. 2).

use nalgebra::{Matrix3, Matrix6, Quaternion, Rotation3, UnitQuaternion, Vector3, Vector6};

/// Rotation by `angle` about the unit `axis` (Rodrigues' formula).
#[inline]
pub(crate) fn axis_rotation(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    let k = skew(axis);
    Matrix3::identity() + k * s + k * k * (1.0 - c)
}

/// The rotation of the free-flyer's quaternion `(x, y, z, w)`, normalised.
#[inline]
pub(crate) fn quaternion_rotation(q: &[f64]) -> Matrix3<f64> {
    let quat = UnitQuaternion::from_quaternion(Quaternion::new(q[3], q[0], q[1], q[2]));
    quat.to_rotation_matrix().into_inner()
}

/// The skew-symmetric matrix `[a]×` with `[a]× b = a × b`.
#[inline]
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// A rigid placement `aMb` (an element of SE(3)): rotation `R = aRb` and translation `t = a p_b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// Rotation of frame `b` relative to frame `a`.
    pub rotation: Matrix3<f64>,
    /// Origin of frame `b` expressed in frame `a`.
    pub translation: Vector3<f64>,
}

impl Default for Placement {
    fn default() -> Self {
        Self::identity()
    }
}

impl Placement {
    /// The identity placement.
    #[inline]
    pub fn identity() -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// A placement from a rotation and a translation.
    #[inline]
    pub fn new(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// A placement from URDF's `xyz` and `rpy` (`R = Rz(yaw) Ry(pitch) Rx(roll)`).
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Self {
            rotation: *Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).matrix(),
            translation: Vector3::from(xyz),
        }
    }

    /// The rotation as a unit quaternion.
    pub fn quaternion(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_matrix(&self.rotation)
    }

    /// Composition `aMc = aMb * bMc`.
    #[inline]
    pub fn compose(&self, other: &Placement) -> Placement {
        Placement {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    /// The inverse placement `bMa`.
    #[inline]
    pub fn inverse(&self) -> Placement {
        let rt = self.rotation.transpose();
        Placement {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// Maps a point from frame `b` to frame `a`.
    #[inline]
    pub fn act_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p + self.translation
    }

    /// Maps a motion expressed in `b` to `a`: `ω_a = R ω_b`, `v_a = R v_b + t × ω_a`.
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let angular = self.rotation * m.angular;
        Motion {
            linear: self.rotation * m.linear + self.translation.cross(&angular),
            angular,
        }
    }

    /// Maps a motion expressed in `a` to `b` (the inverse action).
    #[inline]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        let rt = self.rotation.transpose();
        Motion {
            linear: rt * (m.linear - self.translation.cross(&m.angular)),
            angular: rt * m.angular,
        }
    }

    /// Maps a force expressed in `b` to `a`: `f_a = R f_b`, `n_a = R n_b + t × f_a`.
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        let linear = self.rotation * f.linear;
        Force {
            linear,
            angular: self.rotation * f.angular + self.translation.cross(&linear),
        }
    }

    /// Maps a force expressed in `a` to `b` (the inverse action).
    #[inline]
    pub fn act_inv_force(&self, f: &Force) -> Force {
        let rt = self.rotation.transpose();
        Force {
            linear: rt * f.linear,
            angular: rt * (f.angular - self.translation.cross(&f.linear)),
        }
    }

    /// The 6×6 motion transform (adjoint) `aXb`, linear rows first.
    pub fn to_motion_matrix(&self) -> Matrix6<f64> {
        let mut x = Matrix6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(skew(&self.translation) * self.rotation));
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotation);
        x
    }
}

/// A spatial motion (twist or spatial acceleration): linear part at the frame origin, angular part.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Motion {
    /// Linear velocity of the point at the frame origin (or its spatial-acceleration counterpart).
    pub linear: Vector3<f64>,
    /// Angular velocity (or acceleration).
    pub angular: Vector3<f64>,
}

impl Motion {
    /// The zero motion.
    #[inline]
    pub fn zero() -> Self {
        Self::default()
    }

    /// A motion from its two parts.
    #[inline]
    pub fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
        Self { linear, angular }
    }

    /// A motion from a 6-vector `[linear; angular]`.
    #[inline]
    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Self {
            linear: v.fixed_rows::<3>(0).into_owned(),
            angular: v.fixed_rows::<3>(3).into_owned(),
        }
    }

    /// The 6-vector `[linear; angular]`.
    #[inline]
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.linear.x,
            self.linear.y,
            self.linear.z,
            self.angular.x,
            self.angular.y,
            self.angular.z,
        )
    }

    /// The motion cross product `self ×m m` (derivative of a motion carried by `self`).
    #[inline]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
            angular: self.angular.cross(&m.angular),
        }
    }

    /// The force cross product `self ×* f` (derivative of a force carried by `self`).
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            linear: self.angular.cross(&f.linear),
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
        }
    }

    /// The linear velocity of the point `p` (same frame) moving with this twist.
    #[inline]
    pub fn velocity_at(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.linear + self.angular.cross(p)
    }
}

impl std::ops::Add for Motion {
    type Output = Motion;
    #[inline]
    fn add(self, o: Motion) -> Motion {
        Motion::new(self.linear + o.linear, self.angular + o.angular)
    }
}

impl std::ops::Mul<f64> for Motion {
    type Output = Motion;
    #[inline]
    fn mul(self, s: f64) -> Motion {
        Motion::new(self.linear * s, self.angular * s)
    }
}

/// A spatial force (wrench or momentum): linear part, angular part (moment about the frame origin).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Force {
    /// Force (or linear momentum).
    pub linear: Vector3<f64>,
    /// Moment (or angular momentum) about the frame origin.
    pub angular: Vector3<f64>,
}

impl Force {
    /// The zero force.
    #[inline]
    pub fn zero() -> Self {
        Self::default()
    }

    /// A force from its two parts.
    #[inline]
    pub fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
        Self { linear, angular }
    }

    /// The 6-vector `[linear; angular]`.
    #[inline]
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.linear.x,
            self.linear.y,
            self.linear.z,
            self.angular.x,
            self.angular.y,
            self.angular.z,
        )
    }

    /// The same force with its moment taken about the point `p` instead of the origin.
    #[inline]
    pub fn moment_about(&self, p: &Vector3<f64>) -> Force {
        Force {
            linear: self.linear,
            angular: self.angular - p.cross(&self.linear),
        }
    }

    /// The power `fᵀ m` this force develops on a motion.
    #[inline]
    pub fn dot(&self, m: &Motion) -> f64 {
        self.linear.dot(&m.linear) + self.angular.dot(&m.angular)
    }
}

impl std::ops::Add for Force {
    type Output = Force;
    #[inline]
    fn add(self, o: Force) -> Force {
        Force::new(self.linear + o.linear, self.angular + o.angular)
    }
}

impl std::ops::AddAssign for Force {
    #[inline]
    fn add_assign(&mut self, o: Force) {
        self.linear += o.linear;
        self.angular += o.angular;
    }
}

impl std::ops::Mul<f64> for Force {
    type Output = Force;
    #[inline]
    fn mul(self, s: f64) -> Force {
        Force::new(self.linear * s, self.angular * s)
    }
}

impl std::ops::Sub for Force {
    type Output = Force;
    #[inline]
    fn sub(self, o: Force) -> Force {
        Force::new(self.linear - o.linear, self.angular - o.angular)
    }
}

/// The inertia of a rigid body: mass, centre of mass `c` and rotational inertia `I_c` about the
/// centre of mass, all expressed in one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the frame (m).
    pub lever: Vector3<f64>,
    /// Rotational inertia about the centre of mass, on the frame's axes (kg·m²).
    pub rotational: Matrix3<f64>,
}

impl Default for Inertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl Inertia {
    /// The inertia of nothing.
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            lever: Vector3::zeros(),
            rotational: Matrix3::zeros(),
        }
    }

    /// An inertia from its mass, centre of mass and rotational inertia about the centre of mass.
    pub fn new(mass: f64, lever: Vector3<f64>, rotational: Matrix3<f64>) -> Self {
        Self {
            mass,
            lever,
            rotational,
        }
    }

    /// The momentum `h = I v` of the body moving with twist `v`:
    /// `h_lin = m (v − c × ω)`, `h_ang = I_c ω + c × h_lin`.
    #[inline]
    pub fn momentum(&self, v: &Motion) -> Force {
        let linear = (v.linear - self.lever.cross(&v.angular)) * self.mass;
        Force {
            linear,
            angular: self.rotational * v.angular + self.lever.cross(&linear),
        }
    }

    /// The same inertia expressed in frame `a`, given `aMb` and the inertia in `b`.
    #[inline]
    pub fn transformed(&self, a_m_b: &Placement) -> Inertia {
        Inertia {
            mass: self.mass,
            lever: a_m_b.act_point(&self.lever),
            rotational: a_m_b.rotation * self.rotational * a_m_b.rotation.transpose(),
        }
    }

    /// The inertia of the union of two bodies expressed in the same frame. Masses of any sign
    /// with a non-zero sum `m = m_a + m_b` combine as `c = (m_a c_a + m_b c_b) / m` and
    /// `I = I_a + I_b + (m_a m_b / m) (|d|² 1 − d dᵀ)`, `d = c_a − c_b` (the parallel-axis
    /// theorem, as Pinocchio's `Inertia::operator+=`); a massless body adds its rotational
    /// inertia only, wherever its centre of mass is. When both masses are zero, or they cancel
    /// exactly (only possible with a negative mass), the rotational inertias add and the centre
    /// of mass is the origin.
    pub fn combined(&self, other: &Inertia) -> Inertia {
        let (a, b) = (self, other);
        let mass = a.mass + b.mass;
        let rotational = a.rotational + b.rotational;
        if a.mass == 0.0 {
            let lever = if mass == 0.0 {
                Vector3::zeros()
            } else {
                b.lever
            };
            return Inertia::new(mass, lever, rotational);
        }
        if b.mass == 0.0 {
            return Inertia::new(mass, a.lever, rotational);
        }
        if mass == 0.0 {
            return Inertia::new(0.0, Vector3::zeros(), rotational);
        }
        let lever = a.lever * (a.mass / mass) + b.lever * (b.mass / mass);
        let d = a.lever - b.lever;
        let parallel_axis = Matrix3::identity() * d.norm_squared() - d * d.transpose();
        Inertia::new(
            mass,
            lever,
            rotational + parallel_axis * (a.mass * (b.mass / mass)),
        )
    }

    /// The 6×6 spatial inertia matrix about the frame origin, linear rows first:
    /// `[[m I, −m [c]×], [m [c]×, I_c − m [c]×[c]×]]`.
    #[inline]
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let mc = skew(&self.lever) * self.mass;
        let mut y = Matrix6::zeros();
        y.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.mass));
        y.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-mc));
        y.fixed_view_mut::<3, 3>(3, 0).copy_from(&mc);
        y.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(self.rotational - mc * skew(&self.lever)));
        y
    }
}

/// Mass and centre of mass of a 6×6 spatial inertia built by [`Inertia::to_matrix`] (or a sum of them).
#[cfg(test)]
#[inline]
pub(crate) fn mass_and_com(y: &Matrix6<f64>) -> (f64, Vector3<f64>) {
    let m = y[(0, 0)];
    if m <= 0.0 {
        return (0.0, Vector3::zeros());
    }
    // Lower-left block is m [c]×.
    (m, Vector3::new(y[(5, 1)], y[(3, 2)], y[(4, 0)]) / m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn sample_placement() -> Placement {
        Placement::from_xyz_rpy([0.3, -0.2, 0.5], [0.4, -0.7, 1.1])
    }

    #[test]
    fn motion_action_matches_its_matrix() {
        let m = sample_placement();
        let v = Motion::new(Vector3::new(0.1, 0.2, -0.3), Vector3::new(-1.0, 0.5, 2.0));
        let by_matrix = m.to_motion_matrix() * v.to_vector();
        assert_relative_eq!(m.act_motion(&v).to_vector(), by_matrix, epsilon = 1e-14);
        let back = m.act_inv_motion(&m.act_motion(&v));
        assert_relative_eq!(back.to_vector(), v.to_vector(), epsilon = 1e-14);
    }

    #[test]
    fn power_is_frame_invariant() {
        let m = sample_placement();
        let v = Motion::new(Vector3::new(0.1, 0.2, -0.3), Vector3::new(-1.0, 0.5, 2.0));
        let f = Force::new(Vector3::new(3.0, -1.0, 0.2), Vector3::new(0.3, 0.1, -0.4));
        assert_relative_eq!(
            f.dot(&v),
            m.act_force(&f).dot(&m.act_motion(&v)),
            epsilon = 1e-13
        );
    }

    #[test]
    fn inertia_matrix_matches_momentum_and_transform() {
        let i = Inertia::new(
            1.3,
            Vector3::new(0.1, -0.05, 0.2),
            Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.002, 0.0, 0.002, 0.04),
        );
        let v = Motion::new(Vector3::new(0.1, 0.2, -0.3), Vector3::new(-1.0, 0.5, 2.0));
        assert_relative_eq!(
            i.momentum(&v).to_vector(),
            i.to_matrix() * v.to_vector(),
            epsilon = 1e-14
        );
        let m = sample_placement();
        let moved = i.transformed(&m);
        assert_relative_eq!(
            moved.momentum(&m.act_motion(&v)).to_vector(),
            m.act_force(&i.momentum(&v)).to_vector(),
            epsilon = 1e-13
        );
        let (mass, com) = mass_and_com(&i.to_matrix());
        assert_relative_eq!(mass, 1.3);
        assert_relative_eq!(com, i.lever, epsilon = 1e-15);
    }

    #[test]
    fn combined_inertia_adds_spatial_matrices() {
        let a = Inertia::new(1.0, Vector3::new(0.1, 0.0, 0.0), Matrix3::identity() * 0.01);
        let b = Inertia::new(
            2.0,
            Vector3::new(0.0, 0.3, -0.1),
            Matrix3::identity() * 0.02,
        );
        assert_relative_eq!(
            a.combined(&b).to_matrix(),
            a.to_matrix() + b.to_matrix(),
            epsilon = 1e-14
        );
    }
}
