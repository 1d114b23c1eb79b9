//! Hot paths allocate nothing after construction: single-sample inference of the paper's
//! network (also when the workspace has to repack the weights after a parameter change) and
//! the learned planner's step (features + MLP + the frame transforms; the dummy
//! kinematics step allocates nothing either), also used online (a measured state observed and
//! set each step, moved footholds re-read). Proven with the counting global allocator of
//! `test-support`, which counts the allocations made on the test's thread.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use centroidal_net::{FeatureEncoder, FeatureLayout, LearnedPlanner};
use common::*;
use nalgebra::{Isometry3, Vector3};
use test_support::{CountingAllocator, count_allocations as count};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn inference_and_planner_steps_do_not_allocate() {
    // Single-sample inference.
    let net = untrained_net::<f32>(1);
    let mut ws = net.workspace();
    let x: Vec<f64> = (0..net.input_dim())
        .map(|i| (i as f64 * 0.37).sin())
        .collect();
    let mut y = [0.0; 15];
    net.predict(&mut ws, &x, &mut y).unwrap();
    let (r, n) = count(|| {
        for _ in 0..100 {
            net.predict(&mut ws, &x, &mut y)?;
        }
        Ok::<_, centroidal_net::NetError>(())
    });
    r.unwrap();
    assert_eq!(n, 0, "single-sample inference allocated {n} times");

    // Inference right after the parameters change: the workspace repacks its weights in place.
    let mut mlp = net.mlp().clone();
    let mut mws = mlp.workspace();
    let xf: Vec<f32> = x.iter().map(|&v| v as f32).collect();
    let mut yf = [0.0f32; 15];
    mlp.params_mut()[0] += 1.0;
    let (r, n) = count(|| mlp.forward_one(&mut mws, &xf, &mut yf));
    r.unwrap();
    assert_eq!(
        n, 0,
        "inference after a parameter change allocated {n} times"
    );

    // Planner steps.
    let world = Isometry3::identity();
    let (plan, patterns) = walk(&world);
    let steps = 250;
    let enc =
        FeatureEncoder::new(FeatureLayout::solo12(), &plan, &patterns, 0.0, 0.01, steps).unwrap();
    let mut planner = LearnedPlanner::new(net, enc).unwrap();
    let (q0, v0, s0) = initial_state(&world);
    let mut kin = DummyKinematics { dt: 0.01 };
    planner.reset(&q0, &v0, &s0).unwrap();
    let (r, n) = count(|| {
        for _ in 0..steps {
            planner.step(&mut kin)?;
        }
        Ok::<_, centroidal_net::NetError>(())
    });
    r.unwrap();
    assert_eq!(n, 0, "{steps} planner steps allocated {n} times");
    let (r, n) = count(|| {
        planner
            .reset(&q0, &v0, &s0)
            .and_then(|_| planner.predict().map(|p| p[0]))
    });
    r.unwrap();
    assert_eq!(n, 0, "reset + predict allocated {n} times");

    // A clone plans without allocating too (a cloned buffer keeps its room).
    let mut cloned = planner.clone();
    cloned.reset(&q0, &v0, &s0).unwrap();
    let (r, n) = count(|| {
        for _ in 0..steps {
            cloned.step(&mut kin)?;
        }
        Ok::<_, centroidal_net::NetError>(())
    });
    r.unwrap();
    assert_eq!(
        n, 0,
        "{steps} steps of a cloned planner allocated {n} times"
    );

    // Online: every step observes a measured state and starts the kinematics from it; every
    // 20 steps an upcoming foothold moves and the planner re-reads it.
    let mut moved = plan.clone();
    let (mut q, mut v) = (q0.clone(), v0.clone());
    planner.reset(&q0, &v0, &s0).unwrap();
    let (r, n) = count(|| {
        for i in 0..steps {
            let (pq, pv) = planner.state();
            q.copy_from_slice(pq);
            v.copy_from_slice(pv);
            q[0] += 1e-4;
            v[6] -= 1e-3;
            planner.observe(&q, &v)?;
            planner.set_state(&q, &v)?;
            if i % 20 == 0 {
                let e = (i / 20) % moved.len();
                let contacts = moved.effector(e).unwrap();
                let t = planner.encoder().time(i);
                let k = contacts
                    .next_contact(t)
                    .map_or(contacts.phases().len() - 1, |c| c.phase);
                let p = contacts.phases()[k].position();
                moved
                    .move_contact(e, k, p + Vector3::new(0.01, -0.005, 0.0))
                    .unwrap();
                planner.update_contacts(&moved, e)?;
            }
            planner.step(&mut kin)?;
        }
        Ok::<_, centroidal_net::NetError>(())
    });
    r.unwrap();
    assert_eq!(n, 0, "{steps} online planner steps allocated {n} times");
    println!(
        "0 allocations in 100 inferences, {steps} planner steps, reset + predict, and {steps} \
         online steps (observe, set_state, update_contacts every 20 steps, step)"
    );
}
