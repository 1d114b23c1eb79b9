//! Shared test scaffolding: a static-walk-like contact plan with three motion patterns, a
//! deterministic dummy kinematics step, and an untrained network with gentle output scaling.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test/bench code
#![allow(dead_code)]

use centroidal_dynamics::{
    CentroidalState, CentroidalTarget, ContactPhase, ContactPlan, EffectorContacts,
    KinematicsStatus, KinematicsStep, MotionPattern, MotionPatterns, PatternFrame,
};
use centroidal_net::{CentroidalNet, FeatureLayout, Mlp, MlpConfig, Scalar, Standardization};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

pub const MASS: f64 = 2.5;

/// Four feet around the origin; pattern k (k = 0, 1, 2) lasts 1 s and steps each foot in turn
/// by 0.05 m along the pattern's x axis; every pattern frame sits 0.05 m further along x.
/// Everything is placed in the world by `world` (a rigid transform).
pub fn walk(world: &Isometry3<f64>) -> (ContactPlan, MotionPatterns) {
    let feet = [
        Vector3::new(0.2, 0.15, 0.0),
        Vector3::new(0.2, -0.15, 0.0),
        Vector3::new(-0.2, 0.15, 0.0),
        Vector3::new(-0.2, -0.15, 0.0),
    ];
    let names = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"];
    let order = [0usize, 3, 1, 2];
    let mut effs = Vec::new();
    for (e, p0) in feet.iter().enumerate() {
        let slot = order.iter().position(|&o| o == e).unwrap();
        let mut phases = Vec::new();
        let mut start = 0.0;
        let mut p = *p0;
        for k in 0..3 {
            let lift = k as f64 + 0.2 + 0.2 * slot as f64;
            let pw = world.transform_point(&p.into()).coords;
            phases.push(ContactPhase::flat(start, lift, pw, 0.7).unwrap());
            start = lift + 0.15;
            p.x += 0.05;
        }
        let pw = world.transform_point(&p.into()).coords;
        phases.push(ContactPhase::flat(start, 4.0, pw, 0.7).unwrap());
        effs.push(EffectorContacts::new(names[e], phases).unwrap());
    }
    let plan = ContactPlan::new(effs).unwrap();
    let patterns = (0..3)
        .map(|k| {
            let local = Isometry3::from_parts(
                Translation3::new(0.05 * k as f64, 0.0, 0.0),
                UnitQuaternion::identity(),
            );
            let f = world * local;
            let frame = PatternFrame::new(f.translation.vector, f.rotation).unwrap();
            MotionPattern::new(k as f64, k as f64 + 1.0, frame, k == 2).unwrap()
        })
        .collect();
    (plan, MotionPatterns::new(patterns).unwrap())
}

/// Solo12-like standing state placed in the world by `world`.
pub fn initial_state(world: &Isometry3<f64>) -> (Vec<f64>, Vec<f64>, CentroidalState) {
    let layout = FeatureLayout::solo12();
    let mut q = vec![0.0; layout.nq];
    let p = world.transform_point(&Vector3::new(0.0, 0.0, 0.235).into());
    let r = world.rotation * UnitQuaternion::from_euler_angles(0.01, -0.02, 0.1);
    q[..3].copy_from_slice(p.coords.as_slice());
    q[3] = r.i;
    q[4] = r.j;
    q[5] = r.k;
    q[6] = r.w;
    let legs = [
        0.1, 0.8, -1.6, -0.1, 0.8, -1.6, 0.1, -0.8, 1.6, -0.1, -0.8, 1.6,
    ];
    q[7..].copy_from_slice(&legs);
    let mut v = vec![0.0; layout.nv];
    v[0] = 0.05;
    v[5] = 0.1;
    let s = CentroidalState {
        com: p.coords,
        linear_momentum: world.rotation * Vector3::new(MASS * 0.05, 0.0, 0.0),
        angular_momentum: Vector3::zeros(),
    };
    (q, v, s)
}

/// A deterministic stand-in for differential IK that commutes with rigid transforms of the
/// world: the base goes to the target CoM, its base-frame linear velocity is `Rᵀ l / m`, its
/// base-frame angular velocity `Rᵀ k / I` (I = 0.05) integrated as `R ← R exp(ω dt)`; the
/// joints move with their rates scaled by the momentum's size.
pub struct DummyKinematics {
    pub dt: f64,
}

#[derive(Debug)]
pub struct Never;
impl std::fmt::Display for Never {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "never")
    }
}
impl std::error::Error for Never {}

impl KinematicsStep for DummyKinematics {
    type Error = Never;
    fn nq(&self) -> usize {
        19
    }
    fn nv(&self) -> usize {
        18
    }
    fn step(
        &mut self,
        target: &CentroidalTarget,
        q: &mut [f64],
        v: &mut [f64],
    ) -> Result<KinematicsStatus, Never> {
        let r = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]));
        let vb = r.inverse_transform_vector(&(target.linear_momentum / MASS));
        let wb = r.inverse_transform_vector(&(target.angular_momentum / 0.05));
        let r1 = r * UnitQuaternion::from_scaled_axis(wb * self.dt);
        q[..3].copy_from_slice(target.com.as_slice());
        q[3] = r1.i;
        q[4] = r1.j;
        q[5] = r1.k;
        q[6] = r1.w;
        v[..3].copy_from_slice(vb.as_slice());
        v[3..6].copy_from_slice(wb.as_slice());
        let s = target.linear_momentum.norm();
        for j in 0..12 {
            v[6 + j] = 0.1 * s * ((j as f64) - 5.5) / 5.5;
            q[7 + j] += v[6 + j] * self.dt;
        }
        Ok(KinematicsStatus::Tracked)
    }
}

/// An untrained paper-architecture network for the Solo12 layout whose outputs, in the local
/// frame, stay near a standing robot drifting slowly forward: CoM ≈ (x, 0, 0.235) + small,
/// small momenta and wrench.
pub fn untrained_net<T: Scalar>(seed: u64) -> CentroidalNet<T> {
    let d = FeatureLayout::solo12().width();
    let mlp = Mlp::<T>::new(&MlpConfig::paper(d), seed).unwrap();
    let mut inorm = Standardization::identity(d);
    inorm.std.iter_mut().for_each(|s| *s = 0.5);
    // Nonzero means, so that the planner's folding of the window's standardisation into the
    // first layer is exercised.
    for (j, m) in inorm.mean.iter_mut().enumerate() {
        *m = 0.02 * (j % 7) as f64 - 0.05;
    }
    let mut out_mean = vec![0.0; 15];
    out_mean[0] = 0.02;
    out_mean[2] = 0.235;
    out_mean[3] = 0.1;
    out_mean[11] = 24.5;
    let out_std = vec![
        0.01, 0.01, 0.005, 0.02, 0.02, 0.02, 0.005, 0.005, 0.005, 0.5, 0.5, 0.5, 0.05, 0.05, 0.05,
    ];
    CentroidalNet::new(
        mlp,
        inorm,
        Standardization {
            mean: out_mean,
            std: out_std,
        },
    )
    .unwrap()
}
