#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
mod common;
use legged_sim::{RustSettings, RustSim, Simulator};
use solo12_model::Solo12;

#[test]
fn scratch_standing() {
    let solo = Solo12::new().unwrap();
    let q0 = common::standing_on_ground(&solo);
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
    sim.set_state(&q0, &[0.0; 18]).unwrap();
    let mut wbc = common::controller();
    let reference = wbc.hold_reference(&q0).unwrap();
    let mut r = reference.clone();
    let run = common::run(&mut sim, &mut wbc, |_, _| {}, &mut r, 10.0);
    common::print_run("standing", "rust", &run);
    let s = run.metrics.samples();
    for k in [0, 10, 100, 1000, 5000, 9999] { println!("{:?}", s[k]); }
    println!("weight err {}", run.max_weight_error);
    println!("{:?}", wbc.command());
}

#[test]
fn scratch_walk() {
    let solo = Solo12::new().unwrap();
    let q0 = common::standing_on_ground(&solo);
    let t = std::time::Instant::now();
    let plan = common::plans::static_walk(&q0, 14.0, 0.05);
    println!("plan {:?}", t.elapsed());
    let mut wbc = common::controller();
    let sampler = wbc::PlanSampler::for_controller(&wbc, &plan.centroidal, &plan.whole_body, &plan.contacts).unwrap();
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
    sim.set_state(&q0, &[0.0; 18]).unwrap();
    let t = std::time::Instant::now();
    let run = common::run_plan(&mut sim, &mut wbc, &sampler, plan.duration);
    println!("run {:?}", t.elapsed());
    common::print_run("walk", "rust", &run);
    let s = run.metrics.samples();
    let mut worst = s[0];
    for x in s { if x.com_error > worst.com_error { worst = *x; } }
    println!("worst {:?}", worst);
}

#[test]
fn scratch_jump() {
    let solo = Solo12::new().unwrap();
    let q0 = common::standing_on_ground(&solo);
    let (n, d, fl): (usize, f64, f64) = (std::env::var("JN").map(|x| x.parse().unwrap()).unwrap_or(3), std::env::var("JD").map(|x| x.parse().unwrap()).unwrap_or(0.05), std::env::var("JF").map(|x| x.parse().unwrap()).unwrap_or(0.12));
    let plan = common::plans::jumps(&q0, n, d, fl);
    let mut wbc = common::controller();
    let sampler = wbc::PlanSampler::for_controller(&wbc, &plan.centroidal, &plan.whole_body, &plan.contacts).unwrap();
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
    sim.set_state(&q0, &[0.0; 18]).unwrap();
    let run = common::run_plan(&mut sim, &mut wbc, &sampler, plan.duration);
    common::print_run("jump", "rust", &run);
    let s = run.metrics.samples();

    let max_fz = plan.centroidal.wrenches().iter().map(|w| w.force.z).fold(0.0, f64::max);
    println!("max planned Fz {max_fz}");
}

#[test]
fn scratch_jump_detail() {
    let solo = Solo12::new().unwrap();
    let q0 = common::standing_on_ground(&solo);
    let plan = common::plans::jumps(&q0, 1, 0.1, 0.2);
    let mut wbc = common::controller();
    let sampler = wbc::PlanSampler::for_controller(&wbc, &plan.centroidal, &plan.whole_body, &plan.contacts).unwrap();
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
    sim.set_state(&q0, &[0.0; 18]).unwrap();
    let mut r = sampler.empty_reference();
    for _ in 0..1600 {
        let t = sim.time();
        sampler.sample(t, &mut r).unwrap();
        let c = wbc.tick(sim.q(), sim.v(), &r).unwrap();
        if (0.75..0.85).contains(&t) || (0.98..1.08).contains(&t) {
            let simc: Vec<bool> = sim.contacts().iter().map(|c| c.in_contact).collect();
            println!("t {t:.3} plan {:?} sim {:?} alloc {:?} Wz {:.2} slack {:.2} {:.2} com_err {:.4} {:.4}", r.feet.iter().map(|f| f.in_contact).collect::<Vec<_>>(), simc, c.allocation, c.desired_wrench.force.z, c.slack.force.norm(), c.slack.moment.norm(), c.com_error.x, c.com_error.z);
        }
        sim.set_joint_torques(&c.torques.clone()).unwrap();
        sim.step();
    }
}
