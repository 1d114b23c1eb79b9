//! Invariant: the realized centroidal trajectory of a whole-body plan is the plan's own
//! centroidal motion, and dynamically consistent. For a static walk made by the plan stepper:
//! its states are `c(q_i)`, `A_g(q_i) v_i` of every sample (the states the steps started
//! from, bit for bit, whether recorded by a `RecordingStepper` or computed afresh), and its
//! wrenches move the momenta exactly by eq. (2b) with the model's mass.

use crate::common;

use centroidal_dynamics::{CentroidalTarget, GRAVITY, KinematicsStep};
use diff_ik::{IkError, PlanStepper, RecordingStepper};

#[test]
fn realized_states_are_the_plans_and_its_wrenches_move_them() {
    let mut ik = common::solo_ik();
    let walk = common::static_walk(&mut ik, 3.0, 0.05);
    let q0 = common::standing(&ik);
    let v0 = vec![0.0; ik.nv()];
    let n = walk.reference.len();

    // A planner's loop: one step per sample, each from the last.
    let stepper = PlanStepper::new(ik.clone(), walk.plan.clone(), &q0, 0.0).unwrap();
    let mut recorder = RecordingStepper::new(stepper, n);
    let (mut q, mut v) = (q0.clone(), v0.clone());
    let (mut qs, mut vs) = (q0.clone(), v0.clone());
    for (i, st) in walk.reference.states().iter().enumerate().skip(1) {
        let target = CentroidalTarget {
            time: walk.reference.time(i),
            com: st.com,
            linear_momentum: st.linear_momentum,
            angular_momentum: st.angular_momentum,
        };
        recorder.step(&target, &mut q, &mut v).unwrap();
        qs.extend_from_slice(&q);
        vs.extend_from_slice(&v);
    }
    assert_eq!(recorder.starts().len(), n - 1);
    let plan = centroidal_dynamics::WholeBodyTrajectory::from_flat(
        0.0,
        common::DT,
        ik.nq(),
        ik.nv(),
        qs,
        vs,
    )
    .unwrap();
    let recorded = recorder.realized_centroidal(&plan).unwrap();
    assert!(recorder.starts().is_empty(), "the record is cleared");
    let computed = ik.realized_centroidal(&plan).unwrap();
    assert_eq!(recorded, computed);

    let mass = ik.model().total_mass();
    for i in 0..n {
        let state = ik
            .centroidal_state(plan.q(i).unwrap(), plan.v(i).unwrap())
            .unwrap();
        assert_eq!(computed.states()[i], state, "sample {i}");
    }
    let (states, wrenches) = (computed.states(), computed.wrenches());
    let mut max_residual = 0.0_f64;
    for i in 1..n {
        let dl = states[i].linear_momentum - states[i - 1].linear_momentum;
        let dk = states[i].angular_momentum - states[i - 1].angular_momentum;
        let force = (wrenches[i].force + GRAVITY * mass) * common::DT;
        let moment = wrenches[i].moment * common::DT;
        max_residual = max_residual
            .max((force - dl).norm())
            .max((moment - dk).norm());
    }
    println!("{n} samples: max momentum residual of the wrenches {max_residual:.2e}");
    assert!(max_residual < 1e-12, "{max_residual}");
}

#[test]
fn a_plan_of_another_robot_is_rejected() {
    let mut ik = common::solo_ik();
    let plan = centroidal_dynamics::WholeBodyTrajectory::from_flat(
        0.0,
        0.01,
        7,
        6,
        vec![0.0; 7],
        vec![0.0; 6],
    )
    .unwrap();
    assert!(matches!(
        ik.realized_centroidal(&plan),
        Err(IkError::DimensionMismatch {
            expected: 19,
            actual: 7,
            ..
        })
    ));
}
