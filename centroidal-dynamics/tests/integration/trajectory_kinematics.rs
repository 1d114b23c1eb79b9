//! Invariant: the `TrajectoryKinematics` seam can be implemented by a solver outside this crate
//! and used generically by a consensus loop: the result lies on the reference's grid and has
//! one achieved centroidal state per sample.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::{
    CentroidalError, CentroidalTrajectory, ContactPlan, KinematicsStatus, TrackedMotion,
    TrajectoryKinematics, WholeBodyTrajectory,
};

/// A stand-in solver: holds the initial posture and reports the reference as achieved.
struct Frozen;

impl TrajectoryKinematics for Frozen {
    type Error = CentroidalError;
    fn nq(&self) -> usize {
        19
    }
    fn nv(&self) -> usize {
        18
    }
    fn track(
        &mut self,
        reference: &CentroidalTrajectory,
        _contacts: &ContactPlan,
        q0: &[f64],
        v0: &[f64],
    ) -> Result<TrackedMotion, CentroidalError> {
        let n = reference.len();
        let whole_body = WholeBodyTrajectory::new(
            reference.t0(),
            reference.dt(),
            self.nq(),
            self.nv(),
            vec![q0.to_vec(); n],
            vec![v0.to_vec(); n],
        )?;
        Ok(TrackedMotion {
            whole_body,
            achieved: reference.states().to_vec(),
            status: KinematicsStatus::Tracked,
        })
    }
}

fn consensus<K: TrajectoryKinematics>(
    k: &mut K,
    reference: &CentroidalTrajectory,
    plan: &ContactPlan,
) -> Result<TrackedMotion, K::Error> {
    let mut q0 = vec![0.0; k.nq()];
    q0[6] = 1.0;
    let v0 = vec![0.0; k.nv()];
    k.track(reference, plan, &q0, &v0)
}

#[test]
fn tracked_motion_is_on_the_reference_grid() {
    let reference = common::static_trajectory(7);
    let out = consensus(&mut Frozen, &reference, &common::stance_plan(1.0)).unwrap();
    assert_eq!(out.whole_body.len(), reference.len());
    assert_eq!(out.whole_body.grid(), reference.grid());
    assert_eq!(out.achieved.len(), reference.len());
    assert_eq!(out.whole_body.q(0).unwrap()[6], 1.0);
    // A wrong-sized initial state is the solver's typed error, not a panic.
    let r = Frozen.track(&reference, &common::stance_plan(1.0), &[0.0; 3], &[0.0; 18]);
    assert!(matches!(r, Err(CentroidalError::DimensionMismatch { .. })));
}
