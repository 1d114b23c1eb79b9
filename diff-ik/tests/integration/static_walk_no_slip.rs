//! Invariant: stance feet do not slide. Over a 14 s static walk (one foot swinging at a time in
//! the order FL, HR, FR, HL, the CoM shifting over the support triangle before each swing),
//! every planted foot stays within 0.5 mm of its planned contact and of where it touched down,
//! and the CoM follows its reference.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop
)]

use crate::common;

use centroidal_dynamics::TrajectoryKinematics;
use nalgebra::Vector3;

#[test]
fn planted_feet_drift_at_most_half_a_millimetre() {
    let mut ik = common::solo_ik();
    let walk = common::static_walk(&mut ik, 14.0, 0.05);
    let q0 = common::standing(&ik);
    let v0 = vec![0.0; ik.nv()];
    let motion = ik.track(&walk.reference, &walk.plan, &q0, &v0).unwrap();
    let wb = &motion.whole_body;
    assert_eq!(wb.len(), walk.reference.len());
    let mut max_planned = 0.0_f64;
    let mut max_drift = 0.0_f64;
    let mut max_com = 0.0_f64;
    let mut touchdown: [Option<Vector3<f64>>; 4] = [None; 4];
    let mut feet = [Vector3::zeros(); 4];
    let mut swings = 0;
    for i in 0..wb.len() {
        let t = wb.grid().time(i);
        let q = wb.q(i).unwrap();
        assert!(q.iter().chain(wb.v(i).unwrap()).all(|x| x.is_finite()));
        ik.foot_positions(q, &mut feet).unwrap();
        for f in 0..4 {
            if let Some(phase) = walk.plan.active_phase(f, t) {
                let e = (feet[f] - phase.position()).norm();
                if e > 3e-4 {
                    eprintln!(
                        "t {t:.2} foot {f} err {e:.3e} since td {:.2}",
                        t - phase.start()
                    );
                }
                max_planned = max_planned.max(e);
                let p0 = *touchdown[f].get_or_insert(feet[f]);
                max_drift = max_drift.max((feet[f] - p0).norm());
            } else {
                if touchdown[f].is_some() {
                    swings += 1;
                }
                touchdown[f] = None;
            }
        }
        max_com = max_com.max((motion.achieved[i].com - walk.reference.states()[i].com).norm());
    }
    println!(
        "static walk 14 s, {} samples, status {:?}: max planted-foot error to plan {:.3e} m, \
         max drift since touchdown {:.3e} m, max CoM error {:.3e} m",
        wb.len(),
        motion.status,
        max_planned,
        max_drift,
        max_com
    );
    assert!(swings > 0);
    assert!(
        max_planned <= 5e-4,
        "planted foot off its contact by {max_planned} m"
    );
    assert!(max_drift <= 5e-4, "planted foot drifted {max_drift} m");
    assert!(max_com <= 2e-3, "CoM error {max_com} m");
}
