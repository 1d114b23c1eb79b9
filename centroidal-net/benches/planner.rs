//! The learned planner's own per-step cost: features (10-step history, 101-sample contact
//! window, flag, all moved into the pattern frame) + MLP + moving the prediction back to
//! world axes, without the kinematics step; and a full step with a trivial kinematics step.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test/bench code

use std::hint::black_box;

use centroidal_dynamics::{
    CentroidalState, CentroidalTarget, ContactPhase, ContactPlan, EffectorContacts,
    KinematicsStatus, KinematicsStep, MotionPattern, MotionPatterns, PatternFrame,
};
use centroidal_net::{
    CentroidalNet, FeatureEncoder, FeatureLayout, LearnedPlanner, Mlp, MlpConfig, Standardization,
};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;

struct Hold;
#[derive(Debug)]
struct Never;
impl std::fmt::Display for Never {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("never")
    }
}
impl std::error::Error for Never {}
impl KinematicsStep for Hold {
    type Error = Never;
    fn nq(&self) -> usize {
        19
    }
    fn nv(&self) -> usize {
        18
    }
    fn step(
        &mut self,
        t: &CentroidalTarget,
        q: &mut [f64],
        _v: &mut [f64],
    ) -> Result<KinematicsStatus, Never> {
        q[..3].copy_from_slice(t.com.as_slice());
        Ok(KinematicsStatus::Tracked)
    }
}

/// A planner, its start state `(q, v)` and centroidal state, and its contact plan.
type Setup = (
    LearnedPlanner,
    Vec<f64>,
    Vec<f64>,
    CentroidalState,
    ContactPlan,
);

/// A planner of `steps` steps on a two-phase plan per foot, its start state, and the plan.
fn setup(steps: usize) -> Option<Setup> {
    let l = FeatureLayout::solo12();
    let feet = [(0.2, 0.15), (0.2, -0.15), (-0.2, 0.15), (-0.2, -0.15)];
    let effs = feet
        .iter()
        .enumerate()
        .map(|(e, &(x, y))| {
            let lift = 0.3 + 0.2 * e as f64;
            let p = Vector3::new(x, y, 0.0);
            let phases = vec![
                ContactPhase::flat(0.0, lift, p, 0.7).ok()?,
                ContactPhase::flat(lift + 0.15, 100.0, p + Vector3::new(0.05, 0.0, 0.0), 0.7)
                    .ok()?,
            ];
            EffectorContacts::new(format!("foot{e}"), phases).ok()
        })
        .collect::<Option<Vec<_>>>()?;
    let plan = ContactPlan::new(effs).ok()?;
    let frame = PatternFrame::from_yaw(Vector3::new(0.3, -0.2, 0.0), 0.4).ok()?;
    let patterns =
        MotionPatterns::new(vec![MotionPattern::new(0.0, 100.0, frame, true).ok()?]).ok()?;
    let enc = FeatureEncoder::new(l, &plan, &patterns, 0.0, 0.01, steps).ok()?;
    let mlp = Mlp::<f32>::new(&MlpConfig::paper(l.width()), 0).ok()?;
    let mut onorm = Standardization::identity(15);
    onorm.mean[2] = 0.235;
    onorm.std.iter_mut().for_each(|s| *s = 0.01);
    let net = CentroidalNet::new(mlp, Standardization::identity(l.width()), onorm).ok()?;
    let planner = LearnedPlanner::new(net, enc).ok()?;
    let mut q = vec![0.0; 19];
    q[2] = 0.235;
    q[6] = 1.0;
    let v = vec![0.0; 18];
    Some((
        planner,
        q,
        v,
        CentroidalState::at_rest(Vector3::new(0.0, 0.0, 0.235)),
        plan,
    ))
}

fn benches(c: &mut Criterion) {
    let Some((mut planner, q, v, s, _)) = setup(20_000) else {
        return;
    };
    if planner.reset(&q, &v, &s).is_err() {
        return;
    }
    let mut kin = Hold;
    // Move into the interesting part of the plan (feet lifting).
    for _ in 0..40 {
        let _ = planner.step(&mut kin);
    }
    c.bench_function("planner_step_features_and_mlp", |b| {
        b.iter(|| black_box(planner.predict().map(|p| p[0])))
    });
    c.bench_function("planner_step_with_trivial_kinematics", |b| {
        b.iter_batched_ref(
            || {
                let mut p = planner.clone();
                let _ = p.reset(&q, &v, &s);
                p
            },
            |p| {
                for _ in 0..100 {
                    let _ = black_box(p.step(&mut kin));
                }
            },
            criterion::BatchSize::LargeInput,
        )
    });
}

/// Online use on a 4 s horizon: the cost of moving an effector's upcoming foothold
/// (`update_contacts`, which rewrites the rows of the moved phase and patches the feature
/// cache), and of the prediction after it, against the incremental prediction. The benches
/// alternate between the plan and one with effector 0's next foothold 2 cm further, so every
/// update moves a foothold.
fn online_benches(c: &mut Criterion) {
    let Some((mut planner, q, v, s, plan)) = setup(400) else {
        return;
    };
    if planner.reset(&q, &v, &s).is_err() {
        return;
    }
    let mut kin = Hold;
    for _ in 0..40 {
        let _ = planner.step(&mut kin);
    }
    let Some(moved) = moved_next_foothold(&plan, planner.encoder().time(40)) else {
        return;
    };
    let plans = [&moved, &plan];
    c.bench_function("planner_online_predict_incremental", |b| {
        b.iter(|| black_box(planner.predict().map(|p| p[0])))
    });
    let mut k = 0;
    c.bench_function("planner_online_update_contacts", |b| {
        b.iter(|| {
            k += 1;
            black_box(planner.update_contacts(plans[k % 2], 0))
        })
    });
    c.bench_function("planner_online_update_contacts_then_predict", |b| {
        b.iter(|| {
            k += 1;
            let _ = black_box(planner.update_contacts(plans[k % 2], 0));
            black_box(planner.predict().map(|p| p[0]))
        })
    });
}

/// `plan` with effector 0's next foothold after `t` (the one after the stance it may stand
/// on) moved 2 cm along x.
fn moved_next_foothold(plan: &ContactPlan, t: f64) -> Option<ContactPlan> {
    let next = plan.effector(0)?.next_contact(t)?;
    let phase = next.phase + usize::from(next.time_until == 0.0);
    let position = plan.effector(0)?.phases().get(phase)?.position();
    let mut moved = plan.clone();
    moved
        .move_contact(0, phase, position + Vector3::new(0.02, 0.0, 0.0))
        .ok()?;
    Some(moved)
}

criterion_group!(name = group; config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(3)); targets = benches, online_benches);
criterion_main!(group);
