//! After construction, a control tick allocates nothing, whatever the allocation does (exact,
//! relaxed, no contact, failed) and on the safe path (non-finite measurement or reference, a
//! result that overflows); nor does sampling the reference or recording the metrics within
//! their reserved capacity, nor a whole run of the tracking loop (`PlanTracker::run`: sampler,
//! controller, simulator), nor the online loop's reference (`SegmentSampler::set_segment` every
//! planning step, `sample` and a tick every control step). A counting global allocator counts
//! the allocations made on the test's thread.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use legged_sim::{RustSettings, RustSim};
use legged_wbc::{
    AllocationStatus, ControlStatus, PlanSampler, PlanTracker, SegmentSampler, TrackingMetrics,
};
use solo12_model::Solo12;
use test_support::{CountingAllocator, count_allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn tick_sampler_and_metrics_do_not_allocate() {
    let solo = Solo12::new().unwrap();
    let q0 = common::standing_on_ground(&solo);
    let plan = common::plans::static_walk(&q0, 3.0, 0.05);
    let mut wbc = common::controller();
    let sampler =
        PlanSampler::for_controller(&wbc, &plan.centroidal, &plan.whole_body, &plan.contacts)
            .unwrap();
    let mut reference = sampler.empty_reference();
    let mut metrics = TrackingMetrics::with_series(1000);
    let mut v = vec![0.0; 18];
    for (k, x) in v.iter_mut().enumerate() {
        *x = 0.01 * k as f64 - 0.05;
    }
    let mut bad = v.clone();
    bad[7] = f64::NAN;
    let mut seen = Vec::with_capacity(8);

    let ((), allocations) = count_allocations(|| {
        for k in 0..300 {
            let t = 0.01 * k as f64;
            sampler.sample(t, &mut reference).unwrap();
            match k % 5 {
                // A pull on the robot: infeasible, relaxed allocation.
                1 => reference.wrench.force.z = -5.0,
                // Flight: no foot in contact.
                2 => reference.feet.iter_mut().for_each(|f| f.in_contact = false),
                // A non-finite reference wrench reaches the safe path.
                3 => reference.wrench.moment.x = f64::NAN,
                // A finite CoM target whose feedback overflows: the safe path too.
                4 => reference.com.x = -f64::MAX,
                _ => {}
            }
            let command = wbc.tick(&q0, &v, &reference).unwrap();
            metrics.push_command(t, command);
            let outcome = (command.status, command.allocation);
            if !seen.contains(&outcome) && seen.len() < seen.capacity() {
                seen.push(outcome);
            }
            let command = wbc.tick(&q0, &bad, &reference).unwrap();
            assert_eq!(command.status, ControlStatus::NonFiniteMeasurement);
        }
    });
    println!("outcomes exercised: {seen:?}");
    assert_eq!(allocations, 0, "{allocations} allocations in 600 ticks");
    for needed in [
        (ControlStatus::Ok, AllocationStatus::Exact),
        (ControlStatus::Ok, AllocationStatus::Relaxed),
        (ControlStatus::Ok, AllocationStatus::NoContact),
    ] {
        assert!(seen.contains(&needed), "{needed:?} not exercised");
    }
    for needed in [
        ControlStatus::NonFiniteReference,
        ControlStatus::NonFiniteResult,
    ] {
        assert!(
            seen.iter().any(|s| s.0 == needed),
            "{needed:?} not exercised"
        );
    }
    assert!(metrics.summary().ticks > 0);

    // The tracking loop, built outside the counted region.
    let mut tracker =
        PlanTracker::new(&wbc, &plan.centroidal, &plan.whole_body, &plan.contacts).unwrap();
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
    let mut observed = 0;
    let (outcome, allocations) =
        count_allocations(|| tracker.run(&mut sim, &mut wbc, |_| observed += 1).unwrap());
    assert_eq!(
        allocations, 0,
        "{allocations} allocations in the tracking loop"
    );
    assert_eq!(observed, outcome.ticks);
    assert!(outcome.ticks >= 2900, "{outcome:?}");
    assert!(!outcome.fell(), "{outcome:?}");
}

#[test]
fn segment_sampler_and_tick_do_not_allocate() {
    let solo = Solo12::new().unwrap();
    let q0 = common::standing_on_ground(&solo);
    let plan = common::plans::static_walk(&q0, 3.0, 0.05);
    let mut wbc = common::controller();
    let dt = plan.centroidal.dt();
    let mut segment = SegmentSampler::new(&wbc, &plan.contacts, dt).unwrap();
    let mut reference = segment.empty_reference();
    let v = vec![0.0; 18];
    let (states, wrenches) = (plan.centroidal.states(), plan.centroidal.wrenches());
    let mut ticks = 0;

    let ((), allocations) = count_allocations(|| {
        for i in 0..plan.centroidal.len() - 1 {
            let (q_a, q_b) = (
                plan.whole_body.q(i).unwrap(),
                plan.whole_body.q(i + 1).unwrap(),
            );
            let t_a = plan.centroidal.time(i);
            segment
                .set_segment(t_a, q_a, &states[i], q_b, &states[i + 1], &wrenches[i + 1])
                .unwrap();
            // The 1 kHz ticks of the 10 ms step, measured at the plan's own configuration.
            for k in 0..10 {
                segment
                    .sample(t_a + k as f64 * dt / 10.0, &mut reference)
                    .unwrap();
                let command = wbc.tick(q_a, &v, &reference).unwrap();
                assert_eq!(command.status, ControlStatus::Ok);
                ticks += 1;
            }
        }
    });
    assert_eq!(
        allocations, 0,
        "{allocations} allocations in {ticks} segment ticks"
    );
    assert_eq!(ticks, 10 * (plan.centroidal.len() - 1));
}
