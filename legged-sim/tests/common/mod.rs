//! Helpers shared by the behaviour tests.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use legged_sim::solo12_model::{Data, Model, Solo12, ccrba, center_of_mass, crba};
use legged_sim::{RustSettings, RustSim, Simulator, StepStatus};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Joint PD gains holding the standing pose (N·m/rad, N·m·s/rad).
pub const KP: f64 = 5.0;
/// Derivative gain.
pub const KD: f64 = 0.1;

/// Applies joint PD towards the standing pose `q_ref` and steps once.
pub fn pd_step(sim: &mut dyn Simulator, q_ref: &[f64]) -> StepStatus {
    let mut tau = [0.0; 12];
    {
        let (q, v) = (sim.q(), sim.v());
        for j in 0..12 {
            tau[j] = KP * (q_ref[7 + j] - q[7 + j]) - KD * v[6 + j];
        }
    }
    sim.set_joint_torques(&tau).unwrap();
    sim.step()
}

/// Solo12 in the default backend with `settings`, at the standing pose, at rest.
pub fn solo(settings: RustSettings) -> (RustSim, Solo12) {
    (RustSim::solo12(settings).unwrap(), Solo12::new().unwrap())
}

/// Centroidal momentum [l; k] about the CoM, world axes.
pub fn momentum(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> [f64; 6] {
    ccrba(model, data, q, v).unwrap();
    let h = data.centroidal_momentum();
    [h[0], h[1], h[2], h[3], h[4], h[5]]
}

/// Total mechanical energy ½ vᵀ M v + m g z_com (J).
pub fn energy(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> f64 {
    let m = crba(model, data, q).unwrap().clone();
    let vv = legged_sim::nalgebra::DVector::from_column_slice(v);
    let kinetic = 0.5 * vv.dot(&(&m * &vv));
    let c = center_of_mass(model, data, q).unwrap();
    kinetic - model.total_mass() * model.gravity().dot(&c)
}

/// Horizontal velocity of the material point of each foot sphere touching the ground (its lowest
/// point): `v_centre + ω × (−r e_z)`. Zero when the foot sticks, whether or not it rolls.
pub fn slip_velocities(solo: &Solo12, data: &mut Data, q: &[f64], v: &[f64]) -> [f64; 4] {
    use legged_sim::solo12_model::{ReferenceFrame, forward_kinematics};
    let mut j = legged_sim::nalgebra::Matrix6xX::zeros(18);
    let vv = legged_sim::nalgebra::DVector::from_column_slice(v);
    let kin = forward_kinematics(&solo.model, data, q).unwrap();
    let mut out = [0.0; 4];
    for (o, f) in out.iter_mut().zip(solo.feet) {
        kin.frame_jacobian(f, ReferenceFrame::LocalWorldAligned, &mut j)
            .unwrap();
        let t = &j * &vv;
        let r = legged_sim::solo12_model::solo12::FOOT_RADIUS;
        let (x, y) = (t[0] - r * t[4], t[1] + r * t[3]);
        *o = x.hypot(y);
    }
    out
}

/// A random state: standing joints ± 0.5 rad, random orientation-free velocities, base 10 m up.
pub fn random_state(seed: u64, q_standing: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut q = q_standing.to_vec();
    q[2] = 10.0;
    let (a, b, c): (f64, f64, f64) = (
        rng.random_range(-0.3..0.3),
        rng.random_range(-0.3..0.3),
        rng.random_range(-0.3..0.3),
    );
    let quat =
        legged_sim::solo12_model::rpy_to_quaternion(&legged_sim::nalgebra::Vector3::new(a, b, c))
            .unwrap();
    q[3..7].copy_from_slice(&quat);
    for x in &mut q[7..] {
        *x += rng.random_range(-0.5..0.5);
    }
    let mut v = vec![0.0; 18];
    for x in &mut v[0..3] {
        *x = rng.random_range(-0.5..0.5);
    }
    for x in &mut v[3..6] {
        *x = rng.random_range(-1.0..1.0);
    }
    for x in &mut v[6..] {
        *x = rng.random_range(-2.0..2.0);
    }
    (q, v)
}

/// Settles `sim` (built with friction `mu`) under the standing PD for 1.5 s, pushes the base
/// sideways with `ratio × μ m g` for 0.3 s; returns the largest slip distance of a foot (the
/// integral of the horizontal speed of its material contact point: rolling is not slip) and the
/// largest cone violation ‖F_t‖ − μ F_n over the push.
pub fn push_sideways(sim: &mut dyn Simulator, solo: &Solo12, mu: f64, ratio: f64) -> (f64, f64) {
    let q_ref = solo.standing.as_slice();
    for _ in 0..1500 {
        pd_step(sim, q_ref);
    }
    let mut data = Data::new(&solo.model);
    let mut slip = [0.0; 4];
    let force = ratio * mu * solo.model.total_mass() * 9.81;
    sim.apply_base_wrench(&legged_sim::BaseWrench::force(
        legged_sim::nalgebra::Vector3::new(0.0, force, 0.0),
        0.3,
    ))
    .unwrap();
    let (mut moved, mut violation): (f64, f64) = (0.0, f64::NEG_INFINITY);
    for _ in 0..300 {
        assert_eq!(pd_step(sim, q_ref), StepStatus::Ok);
        let speeds = slip_velocities(solo, &mut data, sim.q(), sim.v());
        for (s, v) in slip.iter_mut().zip(speeds) {
            *s += v * sim.period();
            moved = moved.max(*s);
        }
        for c in sim.contacts() {
            violation = violation.max(c.force.xy().norm() - mu * c.force.z);
        }
    }
    (moved, violation)
}

/// Solo12 kneeling: legs folded (HFE ±0.6 rad, KFE ∓2.2 rad) so that the knees are lower than
/// the feet, the base level and high enough that the lowest foot ball just touches the ground.
/// The knees (the `*_LOWER_LEG` frames) are then 1 cm into the ground and the base near 0.14 m,
/// above the 0.10 m of a base-height fall rule.
pub fn kneeling(solo: &Solo12) -> Vec<f64> {
    use legged_sim::solo12_model::{forward_kinematics, solo12::FOOT_RADIUS};
    let mut q = solo.standing.as_slice().to_vec();
    for leg in 0..4 {
        let side = if leg < 2 { 1.0 } else { -1.0 };
        q[7 + 3 * leg + 1] = side * 0.6;
        q[7 + 3 * leg + 2] = -side * 2.2;
    }
    let mut data = Data::new(&solo.model);
    let kin = forward_kinematics(&solo.model, &mut data, &q).unwrap();
    let lowest = solo
        .feet
        .iter()
        .map(|&f| kin.frame_placement(f).unwrap().translation.z)
        .fold(f64::INFINITY, f64::min);
    q[2] -= lowest - FOOT_RADIUS;
    q
}
