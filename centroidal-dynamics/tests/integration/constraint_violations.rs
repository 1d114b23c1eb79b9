//! Invariant: each constraint of the centroidal problem — friction cone `‖f_xy‖ <= μ f_z` and
//! unilaterality `f_z >= 0` in the contact's own frame, the CoP box, no force on a foot in
//! swing, and the reach `‖p_e - (x + o_e)‖ <= L_e` — is detected by a trajectory that violates
//! it and no other (dynamically consistent: built by rollout), at the step where it happens.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::nalgebra::{UnitQuaternion, Vector2, Vector3};
use centroidal_dynamics::{
    ContactForce, ContactPhase, ContactPlan, DynamicsResidual, EffectorContacts, HeadingKnot,
    HeadingProfile, ReachLimit, Worst,
};
use common::{MASS, MU};

const STEP: usize = 3;

/// Static-stance rows, with foot `j` at step `STEP` replaced by `c`.
fn rows_with(j: usize, c: Option<ContactForce>) -> Vec<Vec<Option<ContactForce>>> {
    let mut rows = common::static_rows(6);
    rows[STEP][j] = c;
    rows
}

/// Asserts that exactly the named violation is non-zero, at `STEP`, with the given value.
fn only(r: &DynamicsResidual, name: &str, value: f64) {
    assert!(r.max_dynamics() <= 1e-12, "{r:?}");
    let all: [(&str, Worst); 5] = [
        ("friction", r.friction),
        ("unilaterality", r.unilaterality),
        ("cop", r.cop),
        ("swing_force", r.swing_force),
        ("reach", r.reach),
    ];
    for (n, w) in all {
        if n == name {
            assert!(
                (w.value - value).abs() < 1e-12,
                "{n}: {w:?}, expected {value}"
            );
            assert_eq!(w.step, Some(STEP), "{n}");
        } else {
            assert_eq!(w, Worst::default(), "{n} should be satisfied: {r:?}");
        }
    }
}

fn quarter() -> f64 {
    MASS * 9.81 / 4.0
}

#[test]
fn friction_cone() {
    let plan = common::stance_plan(10.0);
    let c = ContactForce::from_force(Vector3::new(0.6 * quarter(), 0.8 * quarter(), quarter()));
    let traj = common::rollout(&plan, rows_with(1, Some(c)));
    let r = common::model().residual(&traj, &plan, &[]).unwrap();
    only(&r, "friction", quarter() - MU * quarter());
}

#[test]
fn friction_cone_is_in_the_contact_frame() {
    // On a slope tilted 0.6 rad about x, a force along the slope normal has a large world-
    // horizontal part but no tangential part: it is inside the cone. A vertical force of the
    // same size has tangential part F sin 0.6 and normal part F cos 0.6.
    let tilt = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.6);
    let phase = |p| {
        ContactPhase::new(0.0, 10.0, p, tilt, MU, centroidal_dynamics::CopBox::point()).unwrap()
    };
    let plan = ContactPlan::new(
        (0..4)
            .map(|j| EffectorContacts::new(common::FEET[j], vec![phase(common::foot(j))]).unwrap())
            .collect(),
    )
    .unwrap();
    let along_normal = ContactForce::from_force(tilt * Vector3::new(0.0, 0.0, 5.0));
    let rows = vec![vec![Some(along_normal); 4]; 6];
    let traj = common::rollout(&plan, rows);
    let r = common::model().residual(&traj, &plan, &[]).unwrap();
    assert_eq!(r.max_violation(), 0.0, "{r:?}");

    let vertical = ContactForce::from_force(Vector3::new(0.0, 0.0, 5.0));
    let mut rows = vec![vec![Some(along_normal); 4]; 6];
    rows[STEP][0] = Some(vertical);
    let traj = common::rollout(&plan, rows);
    let r = common::model().residual(&traj, &plan, &[]).unwrap();
    only(
        &r,
        "friction",
        5.0 * 0.6_f64.sin() - MU * 5.0 * 0.6_f64.cos(),
    );
}

#[test]
fn unilaterality() {
    let plan = common::stance_plan(10.0);
    let c = ContactForce::from_force(Vector3::new(0.0, 0.0, -1.0));
    let traj = common::rollout(&plan, rows_with(2, Some(c)));
    let r = common::model().residual(&traj, &plan, &[]).unwrap();
    only(&r, "unilaterality", 1.0);
}

#[test]
fn cop_box() {
    // Point feet: any CoP away from the contact position violates the (zero) box.
    let plan = common::stance_plan(10.0);
    let c = ContactForce {
        force: Vector3::new(0.0, 0.0, quarter()),
        cop: Vector2::new(0.004, -0.01),
        torque: 0.0,
    };
    let traj = common::rollout(&plan, rows_with(3, Some(c)));
    let r = common::model().residual(&traj, &plan, &[]).unwrap();
    only(&r, "cop", 0.01);
}

#[test]
fn swing_force() {
    // FL_FOOT lifts off at 0.025 s; step 3 (t = 0.03 s) is in swing.
    let plan = common::stance_plan_with_fl_end(10.0, 0.025);
    assert!(plan.is_in_contact(0, 0.02) && !plan.is_in_contact(0, 0.03));
    let mut rows = rows_with(
        0,
        Some(ContactForce::from_force(Vector3::new(0.0, 3.0, 4.0))),
    );
    for row in rows.iter_mut().skip(STEP + 1) {
        row[0] = None;
    }
    let traj = common::rollout(&plan, rows);
    let r = common::model().residual(&traj, &plan, &[]).unwrap();
    only(&r, "swing_force", 5.0);
}

#[test]
fn reach() {
    let plan = common::stance_plan(10.0);
    // Every foot is ‖(±0.2, ±0.15, -0.25)‖ from the CoM; from a hip at (±0.2, ±0.15, 0)
    // relative to the CoM, it is 0.25 away.
    let d = (0.2_f64.powi(2) + 0.15_f64.powi(2) + 0.25_f64.powi(2)).sqrt();
    let ok: Vec<ReachLimit> = (0..4)
        .map(|j| ReachLimit::new(common::FEET[j], d + 1e-9, Vector3::zeros()).unwrap())
        .collect();
    let limit = 0.25 + 1e-9;
    let hips: Vec<ReachLimit> = (0..4)
        .map(|j| ReachLimit::new(common::FEET[j], limit, common::foot(j)).unwrap())
        .collect();
    let static_traj = common::rollout(&plan, common::static_rows(6));
    let model = common::model();
    assert_eq!(
        model
            .residual(&static_traj, &plan, &ok)
            .unwrap()
            .max_violation(),
        0.0
    );
    assert_eq!(
        model
            .residual(&static_traj, &plan, &hips)
            .unwrap()
            .max_violation(),
        0.0
    );

    // An upward push at the last step (STEP) lifts the CoM there only, so the feet end up
    // beyond the reach of the hips.
    let mut rows = common::static_rows(STEP + 1);
    rows[STEP][1] = Some(ContactForce::from_force(Vector3::new(
        0.0,
        0.0,
        quarter() + 10.0,
    )));
    let traj = common::rollout(&plan, rows);
    let com = traj.states()[STEP].com;
    assert!(com.z > common::COM.z);
    let r = model.residual(&traj, &plan, &hips).unwrap();
    let to_hip = |j: usize| (common::foot(j) - (com + common::foot(j))).norm();
    let expected = (0..4).map(|j| to_hip(j) - limit).fold(0.0, f64::max);
    assert!(expected > 1e-4);
    only(&r, "reach", expected);
}

#[test]
fn reach_offsets_turn_with_the_heading() {
    let plan = common::stance_plan(10.0);
    let limit = 0.25 + 1e-9;
    let hips: Vec<ReachLimit> = (0..4)
        .map(|j| ReachLimit::new(common::FEET[j], limit, common::foot(j)).unwrap())
        .collect();
    let traj = common::rollout(&plan, common::static_rows(6));
    let model = common::model();
    let straight = model.residual(&traj, &plan, &hips).unwrap();
    let constant = HeadingProfile::constant(0.4).unwrap();
    assert_eq!(
        model
            .residual_with_heading(&traj, &plan, &hips, Some(&constant))
            .unwrap(),
        straight
    );
    // Turning about the CoM, the hips leave the feet they stood above.
    let end = traj.time(traj.len() - 1);
    let knots = vec![
        HeadingKnot {
            time: 0.0,
            yaw: 0.0,
        },
        HeadingKnot {
            time: end,
            yaw: 0.3,
        },
    ];
    let turning = HeadingProfile::new(knots).unwrap();
    let r = model
        .residual_with_heading(&traj, &plan, &hips, Some(&turning))
        .unwrap();
    let mut expected: f64 = 0.0;
    for (i, s) in traj.states().iter().enumerate() {
        for j in 0..4 {
            let hip = s.com + turning.turn_vector(traj.time(i), &common::foot(j));
            let foot = plan.active_phase(j, traj.time(i)).unwrap().position();
            expected = expected.max((foot - hip).norm() - limit);
        }
    }
    assert!(expected > 1e-3);
    assert!((r.reach.value - expected).abs() < 1e-12, "{r:?}");
    assert_eq!(
        r.reach.step,
        Some(traj.len() - 1),
        "the hips turn furthest at the end"
    );
    assert_eq!(r.max_violation(), r.reach.value);
}
