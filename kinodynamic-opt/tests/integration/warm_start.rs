//! Invariant: a warm start linearizes the first subproblem around a given plan. Warm-started
//! with its own plan, a jump sequence converges again near that plan, at no higher objective;
//! the consensus from the same start with the same warm start is the same plan (a warm start is
//! kept for every run); a warm start off the problem's grid, of another length, without
//! forces or with other effectors is refused with a typed error, and the optimizer is left as
//! it was.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::{CentroidalTrajectory, ContactForces};
use kinodynamic_opt::{ConsensusStatus, KinoError, KinodynamicOptimizer};

fn largest_com_gap(a: &CentroidalTrajectory, b: &CentroidalTrajectory) -> f64 {
    a.states()
        .iter()
        .zip(b.states())
        .map(|(x, y)| (x.com - y.com).norm())
        .fold(0.0, f64::max)
}

#[test]
fn a_plan_warm_started_with_itself_converges_near_it() {
    let gait = common::jump(&common::directions(5, 3));
    let mut s = common::setup(&gait);
    let mut opt = KinodynamicOptimizer::new(&s.description).unwrap();
    let cold = opt.optimize(&mut s.ik, &s.q0, &s.v0).unwrap();
    assert_eq!(cold.status, ConsensusStatus::Converged);
    opt.warm_start(&cold.centroidal).unwrap();
    let warm = opt.optimize(&mut s.ik, &s.q0, &s.v0).unwrap();
    assert_eq!(warm.status, ConsensusStatus::Converged);
    common::check_plan("warm", &warm, &s.description.settings);
    let gap = largest_com_gap(&cold.centroidal, &warm.centroidal);
    assert!(gap < 0.01, "CoM moves {gap} m from the plan it starts at");
    assert!(
        warm.objective <= cold.objective * (1.0 + 1e-6),
        "{} > {}",
        warm.objective,
        cold.objective
    );
    let again = opt.optimize(&mut s.ik, &s.q0, &s.v0).unwrap();
    assert_eq!(again.centroidal, warm.centroidal);
}

#[test]
fn a_warm_start_that_does_not_fit_is_refused() {
    let gait = common::walk(&common::directions(2, 2));
    let mut s = common::setup(&gait);
    let mut opt = KinodynamicOptimizer::new(&s.description).unwrap();
    let plan = opt.optimize(&mut s.ik, &s.q0, &s.v0).unwrap().centroidal;
    let rebuilt = |t0: f64, skip: usize, forces: Option<ContactForces>| {
        CentroidalTrajectory::new(
            t0,
            plan.dt(),
            plan.states()[skip..].to_vec(),
            plan.wrenches()[skip..].to_vec(),
            forces,
        )
        .unwrap()
    };
    let forces = plan.forces().unwrap();
    let later = rebuilt(plan.t0() + plan.dt(), 0, Some(forces.clone()));
    assert!(matches!(
        opt.warm_start(&later),
        Err(KinoError::OutOfRange { .. })
    ));
    let rows = forces.samples()[1..].to_vec();
    let shorter = rebuilt(
        plan.t0(),
        1,
        Some(ContactForces::new(forces.effectors().to_vec(), rows).unwrap()),
    );
    assert!(matches!(
        opt.warm_start(&shorter),
        Err(KinoError::DimensionMismatch { .. })
    ));
    let bare = rebuilt(plan.t0(), 0, None);
    assert!(matches!(
        opt.warm_start(&bare),
        Err(KinoError::DimensionMismatch { .. })
    ));
    let mut names = forces.effectors().to_vec();
    names.swap(0, 1);
    let swapped = rebuilt(
        plan.t0(),
        0,
        Some(ContactForces::new(names, forces.samples().to_vec()).unwrap()),
    );
    assert!(matches!(
        opt.warm_start(&swapped),
        Err(KinoError::UnknownName { .. })
    ));
    // Refused warm starts leave the optimizer cold: the same plan again.
    let again = opt.optimize(&mut s.ik, &s.q0, &s.v0).unwrap().centroidal;
    assert_eq!(again, plan);
}
