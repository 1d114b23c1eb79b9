//! The learned planner's evaluation of the network is `CentroidalNet::predict`, restructured.
//!
//! Invariant: at every step of a rollout, the planner's prediction equals `predict` applied to
//! the features `FeatureEncoder::encode` writes for that step from the recorded history, to
//! the rounding of the network's type. Checked on random networks (widths, depths,
//! activations, standardisations), random layouts (joints, effectors), random contact plans
//! and motion patterns, and random histories (a kinematics step that moves the robot at
//! random), all drawn from a seeded ChaCha8 stream; and on encoders updated with moved
//! footholds (`FeatureEncoder::update_contacts`), whose runs of equal samples are found again.
//!
//! Tolerance, relative to each output's spread `σ_out`: `predict` rounds every standardised
//! input to `T` and sums the first layer's 300–2000 products in `T`; the planner sums the
//! window's part in `f64` from prefix sums and rounds it to `T` once. The two first-layer
//! pre-activations therefore differ by a few units of `T`'s rounding of `Σ_j |W_j x̂_j|`
//! (`√n · ε` for random signs), which the following layers (gains near one) carry to the
//! output: at most 5e-7 in `f32` and 7e-15 in `f64` over these cases. The bounds, 1e-5 in
//! `f32` and 1e-12 in `f64`, sit above that with margin; a wrong weight, column or run boundary shifts
//! the output by about `|W_j x̂_j| / σ_out`, orders of magnitude more.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code

use centroidal_dynamics::{
    CentroidalState, CentroidalTarget, ContactPhase, ContactPlan, EffectorContacts,
    KinematicsStatus, KinematicsStep, MotionPattern, MotionPatterns, PatternFrame,
};
use centroidal_net::{
    Activation, CentroidalNet, FeatureEncoder, FeatureLayout, LayerSpec, LearnedPlanner, Mlp,
    MlpConfig, Scalar, Standardization,
};
use nalgebra::{UnitQuaternion, Vector3};
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::Never;

/// Planning steps per rollout: 2 s at 100 Hz, through every pattern of [`random_patterns`].
const STEPS: usize = 200;

/// A network for `layout` with 1–3 hidden layers of random widths and activations, a linear
/// 15-wide output, and random input and output standardisations.
fn random_net<T: Scalar>(rng: &mut ChaCha8Rng, layout: &FeatureLayout) -> CentroidalNet<T> {
    let acts = [Activation::Softsign, Activation::Relu, Activation::Tanh];
    let mut layers: Vec<LayerSpec> = (0..rng.random_range(1..=3))
        .map(|_| LayerSpec {
            width: [5, 16, 32, 40, 128][rng.random_range(0..5)],
            activation: acts[rng.random_range(0..3)],
        })
        .collect();
    layers.push(LayerSpec {
        width: 15,
        activation: Activation::Linear,
    });
    let d = layout.width();
    let config = MlpConfig {
        input_dim: d,
        layers,
    };
    let mlp = Mlp::<T>::new(&config, rng.random()).unwrap();
    let input = Standardization {
        mean: (0..d).map(|_| rng.random_range(-0.3..0.3)).collect(),
        std: (0..d).map(|_| rng.random_range(0.2..2.0)).collect(),
    };
    let output = Standardization {
        mean: (0..15).map(|_| rng.random_range(-1.0..1.0)).collect(),
        std: (0..15).map(|_| rng.random_range(0.01..2.0)).collect(),
    };
    CentroidalNet::new(mlp, input, output).unwrap()
}

/// Per effector, alternating stances and swings of random lengths at random footholds, from
/// 0 s to past the horizon (some effectors end in a swing that never lands).
fn random_plan(rng: &mut ChaCha8Rng, n_effectors: usize) -> ContactPlan {
    let effectors = (0..n_effectors)
        .map(|e| {
            let mut phases = Vec::new();
            let mut start = 0.0;
            let mut p = Vector3::new(
                rng.random_range(-0.3..0.3),
                rng.random_range(-0.3..0.3),
                0.0,
            );
            while start < 3.5 {
                let end = start + rng.random_range(0.05..0.6);
                phases.push(ContactPhase::flat(start, end, p, 0.7).unwrap());
                start = end + rng.random_range(0.02..0.3);
                p += Vector3::new(
                    rng.random_range(-0.1..0.2),
                    rng.random_range(-0.1..0.1),
                    0.0,
                );
            }
            EffectorContacts::new(format!("foot{e}"), phases).unwrap()
        })
        .collect();
    ContactPlan::new(effectors).unwrap()
}

/// Two to four motion patterns with random frames, the last one flagged, with gaps between
/// some of them.
fn random_patterns(rng: &mut ChaCha8Rng) -> MotionPatterns {
    let n = rng.random_range(2..=4);
    let length = 2.2 / n as f64;
    let patterns = (0..n)
        .map(|k| {
            let origin = Vector3::new(
                rng.random_range(-2.0..2.0),
                rng.random_range(-2.0..2.0),
                0.0,
            );
            let frame = PatternFrame::from_yaw(origin, rng.random_range(-3.0..3.0)).unwrap();
            let start = k as f64 * length;
            let end = start + length - rng.random_range(0.0..0.05);
            MotionPattern::new(start, end, frame, k + 1 == n).unwrap()
        })
        .collect();
    MotionPatterns::new(patterns).unwrap()
}

/// A kinematics step that ignores its target and moves the robot at random: the history the
/// planner encodes is random.
struct RandomKinematics {
    rng: ChaCha8Rng,
    nq: usize,
    nv: usize,
}

impl KinematicsStep for RandomKinematics {
    type Error = Never;
    fn nq(&self) -> usize {
        self.nq
    }
    fn nv(&self) -> usize {
        self.nv
    }
    fn step(
        &mut self,
        _target: &CentroidalTarget,
        q: &mut [f64],
        v: &mut [f64],
    ) -> Result<KinematicsStatus, Never> {
        let rng = &mut self.rng;
        let (base, rest) = q.split_at_mut(7);
        for x in base[..3].iter_mut().chain(rest) {
            *x += rng.random_range(-0.05..0.05);
        }
        let turn = UnitQuaternion::from_euler_angles(
            rng.random_range(-0.2..0.2),
            rng.random_range(-0.2..0.2),
            rng.random_range(-0.4..0.4),
        );
        let r = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]))
            * turn;
        q[3..7].copy_from_slice(&[r.i, r.j, r.k, r.w]);
        v.iter_mut().for_each(|x| *x = rng.random_range(-1.0..1.0));
        Ok(KinematicsStatus::Tracked)
    }
}

/// A random standing state of `layout`'s robot.
fn random_state(rng: &mut ChaCha8Rng, layout: &FeatureLayout) -> (Vec<f64>, Vec<f64>) {
    let mut q: Vec<f64> = (0..layout.nq)
        .map(|_| rng.random_range(-1.0..1.0))
        .collect();
    let r = UnitQuaternion::from_euler_angles(
        rng.random_range(-0.3..0.3),
        rng.random_range(-0.3..0.3),
        rng.random_range(-3.0..3.0),
    );
    q[3..7].copy_from_slice(&[r.i, r.j, r.k, r.w]);
    let v = (0..layout.nv)
        .map(|_| rng.random_range(-1.0..1.0))
        .collect();
    (q, v)
}

/// `moves` random footholds of `plan` moved (a random phase of a random effector by up to
/// 0.15 m, or onto the foothold before it), each followed by the update of `encoder` from a
/// random step.
fn move_footholds(
    rng: &mut ChaCha8Rng,
    plan: &mut ContactPlan,
    encoder: &mut FeatureEncoder,
    moves: usize,
) {
    for _ in 0..moves {
        let e = rng.random_range(0..plan.len());
        let phases = plan.effector(e).unwrap().phases();
        let k = rng.random_range(0..phases.len());
        let to = if k > 0 && rng.random_bool(0.25) {
            phases[k - 1].position()
        } else {
            phases[k].position()
                + Vector3::new(
                    rng.random_range(-0.15..0.15),
                    rng.random_range(-0.15..0.15),
                    rng.random_range(-0.03..0.03),
                )
        };
        plan.move_contact(e, k, to).unwrap();
        encoder
            .update_contacts(plan, e, rng.random_range(0..=STEPS))
            .unwrap();
    }
}

/// The worst difference, over one random rollout, between the planner's predictions and
/// `predict` on the encoded features, relative to each output's spread; the encoder is
/// updated with `moves` moved footholds before the planner is built on it.
fn worst_difference<T: Scalar>(rng: &mut ChaCha8Rng, moves: usize) -> f64 {
    let joints = [0, 3, 12][rng.random_range(0..3)];
    let layout = FeatureLayout::new(7 + joints, 6 + joints, rng.random_range(1..=4)).unwrap();
    let net = random_net::<T>(rng, &layout);
    let mut plan = random_plan(rng, layout.n_effectors);
    let patterns = random_patterns(rng);
    let mut encoder = FeatureEncoder::new(layout, &plan, &patterns, 0.0, 0.01, STEPS).unwrap();
    move_footholds(rng, &mut plan, &mut encoder, moves);
    let mut planner = LearnedPlanner::new(net.clone(), encoder.clone()).unwrap();
    let (q0, v0) = random_state(rng, &layout);
    let mut kin = RandomKinematics {
        rng: ChaCha8Rng::seed_from_u64(rng.next_u64()),
        nq: layout.nq,
        nv: layout.nv,
    };
    let start = CentroidalState::at_rest(Vector3::new(q0[0], q0[1], q0[2]));
    let out = planner.plan(&q0, &v0, &start, &mut kin).unwrap();
    let wb = &out.whole_body;
    let (mut ws, mut x, mut y) = (net.workspace(), vec![0.0; layout.width()], [0.0; 15]);
    let mut worst = 0.0_f64;
    for (i, p) in out.local_predictions.iter().enumerate() {
        let history = |s: usize| {
            let k = (i + s).saturating_sub(9);
            (wb.q(k).unwrap(), wb.v(k).unwrap())
        };
        encoder.encode(i, history, &mut x).unwrap();
        net.predict(&mut ws, &x, &mut y).unwrap();
        for ((a, b), s) in y.iter().zip(p).zip(&net.output_norm().std) {
            worst = worst.max((a - b).abs() / s);
        }
    }
    worst
}

fn planner_evaluation_equals_predict<T: Scalar>(seed: u64, moves: usize, tolerance: f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for case in 0..6 {
        let worst = worst_difference::<T>(&mut rng, moves);
        println!("case {case}: worst difference {worst:.2e} of the output's spread");
        assert!(worst <= tolerance, "case {case}: {worst:e} > {tolerance:e}");
    }
}

#[test]
fn planner_evaluation_equals_predict_f32() {
    planner_evaluation_equals_predict::<f32>(17, 0, 1e-5);
}

#[test]
fn planner_evaluation_equals_predict_f64() {
    planner_evaluation_equals_predict::<f64>(18, 0, 1e-12);
}

/// The runs an encoder finds again after moved footholds describe its updated table: the
/// planner on the updated encoder still evaluates `predict` on its features.
#[test]
fn planner_evaluation_equals_predict_after_moved_footholds_f32() {
    planner_evaluation_equals_predict::<f32>(19, 8, 1e-5);
}

#[test]
fn planner_evaluation_equals_predict_after_moved_footholds_f64() {
    planner_evaluation_equals_predict::<f64>(20, 8, 1e-12);
}
