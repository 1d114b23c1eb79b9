//! Hot paths allocate nothing after construction: single-sample inference of the paper's
//! network (also when the workspace has to repack the weights after a parameter change) and
//! the learned planner's step (features + MLP + the frame transforms; the dummy
//! kinematics step allocates nothing either). Proven with a counting global allocator; this
//! file is its own test binary so no other test's allocations interfere.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
// test/bench code

// A counting global allocator needs `unsafe impl GlobalAlloc`; test binary only.
#![allow(unsafe_code)]

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use centroidal_net::{FeatureEncoder, FeatureLayout, LearnedPlanner};
use common::*;
use nalgebra::Isometry3;

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Only allocations of the thread under test count (the harness's other threads may
    /// allocate at any time).
    static ON: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn note() {
    if ON.try_with(|c| c.get()).unwrap_or(false) {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn count<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let before = ALLOCS.load(Ordering::SeqCst);
    ON.with(|c| c.set(true));
    let r = f();
    ON.with(|c| c.set(false));
    (r, ALLOCS.load(Ordering::SeqCst) - before)
}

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
    println!("0 allocations in 100 inferences, {steps} planner steps, reset + predict");
}
