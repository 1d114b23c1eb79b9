//! The schedule against the trust-region steps to a local optimum, on the same motions: a
//! Solo12 static walk of 10 cycles and a sequence of 10 jumps (directions drawn with a fixed
//! seed), each optimized with the dynamics alone and with the kino-dynamic consensus
//! (diff-ik), once with `local_optimum` off (the default) and once on (its defaults).
//!
//! `cargo run --release -p kinodynamic-opt --example local_optimum [repeats]`
//!
//! For each run it prints the status, the objective (and, in the consensus, its consensus
//! terms), the relative gap `(J_default − J_local) / J_default`, the subproblems and conic
//! solves, the trust-region steps (tried, accepted, how they ended) and the median wall time
//! over `repeats` runs (default 3).

use std::error::Error;
use std::time::Instant;

use centroidal_dynamics::GaitPlan;
use centroidal_dynamics::gait::{
    GroundPose, Jump, JumpSettings, StaticWalk, WalkSettings, solo12 as gait_solo12,
};
use diff_ik::{DiffIk, IkSettings};
use kinodynamic_opt::{
    DynamicsOptimizer, KinodynamicOptimizer, LocalOptimumReport, LocalOptimumSettings,
    MotionDescription, solo12,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn directions(seed: u64, n: usize) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI))
        .collect()
}

/// One row of the comparison.
struct Row {
    status: String,
    objective: f64,
    subproblems: usize,
    conic_solves: usize,
    report: Option<LocalOptimumReport>,
    seconds: f64,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn dynamics(d: &MotionDescription, repeats: usize) -> Result<Row, Box<dyn Error>> {
    let mut times = Vec::with_capacity(repeats);
    let mut last = None;
    for _ in 0..repeats {
        let t = Instant::now();
        let s = DynamicsOptimizer::new(d)?.solve()?;
        times.push(t.elapsed().as_secs_f64());
        last = Some(s);
    }
    let s = last.ok_or("no run")?;
    Ok(Row {
        status: format!("{:?}", s.status),
        objective: s.objective,
        subproblems: s.subproblems.len(),
        conic_solves: s.conic_solves,
        report: s.local_optimum,
        seconds: median(times),
    })
}

fn kinodynamic(
    d: &MotionDescription,
    ik: &mut DiffIk,
    q0: &[f64],
    v0: &[f64],
    repeats: usize,
) -> Result<Row, Box<dyn Error>> {
    let mut times = Vec::with_capacity(repeats);
    let mut last = None;
    for _ in 0..repeats {
        let t = Instant::now();
        let plan = KinodynamicOptimizer::new(d)?.optimize(ik, q0, v0)?;
        times.push(t.elapsed().as_secs_f64());
        last = Some(plan);
    }
    let p = last.ok_or("no run")?;
    Ok(Row {
        status: format!("{:?}", p.status),
        objective: p.objective,
        subproblems: p.iterations.len(),
        conic_solves: p.conic_solves,
        report: p.local_optimum,
        seconds: median(times),
    })
}

fn print(label: &str, row: &Row, default: f64) {
    let gap = (default - row.objective) / default;
    let steps = row.report.map_or("-".to_owned(), |r| {
        format!("{} tried, {} accepted, {:?}", r.steps, r.accepted, r.stop)
    });
    println!(
        "  {label:<22} {:<10} J {:.9e}  gap {gap:+.3e}  subproblems {:>2}  conic solves {:>2}  steps: {steps}  time {:.3} s",
        row.status, row.objective, row.subproblems, row.conic_solves, row.seconds
    );
}

fn compare(name: &str, gait: &GaitPlan, repeats: usize) -> Result<(), Box<dyn Error>> {
    let settings = IkSettings::momentum_first(gait_solo12::FOOT_RADIUS, gait.swing_height());
    let mut ik = DiffIk::solo12(settings)?;
    let (q0, v0) = ik.at_rest_on_ground(gait_solo12::FOOT_RADIUS)?;
    let com = ik.centroidal_state(&q0, &v0)?.com;
    let mut d = MotionDescription::from_gait(
        gait,
        ik.model().total_mass(),
        solo12::reach_limits(0.0)?,
        com - gait.com_start(),
    );
    println!("{name} ({} steps):", (d.horizon / d.dt).round());
    let base = dynamics(&d, repeats)?;
    let kino = kinodynamic(&d, &mut ik, &q0, &v0, repeats)?;
    d.settings.local_optimum = Some(LocalOptimumSettings::default());
    let local = dynamics(&d, repeats)?;
    let kino_local = kinodynamic(&d, &mut ik, &q0, &v0, repeats)?;
    print("dynamics, default", &base, base.objective);
    print("dynamics, local opt.", &local, base.objective);
    print("kino-dynamic, default", &kino, kino.objective);
    print("kino-dynamic, local", &kino_local, kino.objective);
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    let repeats = match std::env::args().nth(1) {
        Some(a) => a.parse()?,
        None => 3,
    };
    let walk = StaticWalk::new(WalkSettings::default(), gait_solo12::footholds())?
        .plan(&GroundPose::origin(), &directions(7, 10))?;
    compare("static walk, 10 cycles", &walk, repeats)?;
    let jumps = Jump::new(JumpSettings::default(), gait_solo12::footholds())?
        .plan(&GroundPose::origin(), &directions(11, 10))?;
    compare("10 jumps", &jumps, repeats)?;
    Ok(())
}
