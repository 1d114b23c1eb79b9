//! The centroidal state a step reports having started from is `c(q_i)`, `A_g(q_i) v_i` of its
//! input, bit for bit; so the achieved states of a tracked motion, made from those reports, are
//! the centroidal states of its whole-body samples.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::TrajectoryKinematics;

#[test]
fn achieved_states_are_the_whole_body_samples_centroidal_states() {
    let mut ik = common::solo_ik();
    let walk = common::static_walk(&mut ik, 2.0, 0.05);
    let q0 = common::standing(&ik);
    let v0 = vec![0.0; ik.nv()];
    let motion = ik.track(&walk.reference, &walk.plan, &q0, &v0).unwrap();
    let wb = &motion.whole_body;
    assert_eq!(motion.achieved.len(), wb.len());
    assert_eq!(wb.len(), walk.reference.len());
    for i in 0..wb.len() {
        let state = ik
            .centroidal_state(wb.q(i).unwrap(), wb.v(i).unwrap())
            .unwrap();
        assert_eq!(motion.achieved[i], state, "sample {i}");
    }
}
