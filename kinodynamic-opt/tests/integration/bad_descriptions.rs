//! Bad motion descriptions get typed errors before any solve; an infeasible problem returns the
//! solver's status and the best iterate, never a panic or a plan that claims success.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::gait::solo12;
use centroidal_dynamics::{
    CentroidalError, ContactPhase, ContactPlan, CopBox, EffectorContacts, ReachLimit,
};
use kinodynamic_opt::{
    ConsensusStatus, DynamicsOptimizer, DynamicsStatus, KinoError, KinodynamicOptimizer,
    MotionDescription, ViaPoint,
};
use nalgebra::Vector3;

fn standing() -> MotionDescription {
    common::at_rest(common::four_feet(10.0), 1.0, 0.2094)
}

fn rejected(d: &MotionDescription) -> KinoError {
    DynamicsOptimizer::new(d).expect_err("the description must be rejected")
}

#[test]
fn overlapping_phases_are_a_typed_error_in_both_formats() {
    let d = standing();
    let json = d.to_json().unwrap();
    // Make FL_FOOT's phase overlap a second one.
    let mut value: serde_json::Value = serde_json::from_str(&json).unwrap();
    let phases = value["contact_plan"]["effectors"][0]["phases"]
        .as_array_mut()
        .unwrap();
    let mut second = phases[0].clone();
    second["start"] = serde_json::json!(0.5);
    phases.push(second);
    let bad = value.to_string();
    let overlap = |e: KinoError| {
        matches!(
            e,
            KinoError::Centroidal(CentroidalError::OverlappingPhases { ref effector, .. })
                if effector == "FL_FOOT"
        )
    };
    assert!(overlap(MotionDescription::from_json(&bad).unwrap_err()));
    let toml_text = toml::to_string(&value).unwrap();
    assert!(overlap(
        MotionDescription::from_toml(&toml_text).unwrap_err()
    ));
    // The valid description reads back in both formats.
    assert_eq!(MotionDescription::from_json(&json).unwrap(), d);
    assert_eq!(
        MotionDescription::from_toml(&d.to_toml().unwrap()).unwrap(),
        d
    );
}

#[test]
fn footholds_out_of_reach() {
    // Two feet in contact together, 1.5 m apart: no CoM reaches both.
    let feet = solo12::footholds();
    let plan = ContactPlan::new(
        feet.names()
            .iter()
            .zip(feet.positions())
            .map(|(n, p)| {
                let p = if n == "FL_FOOT" {
                    p + Vector3::new(1.5, 0.0, 0.0)
                } else {
                    *p
                };
                EffectorContacts::new(
                    n.clone(),
                    vec![ContactPhase::flat(0.0, 10.0, p, 0.8).unwrap()],
                )
                .unwrap()
            })
            .collect(),
    )
    .unwrap();
    let d = common::at_rest(plan, 1.0, 0.2094);
    assert!(matches!(
        rejected(&d),
        KinoError::FootholdOutOfReach { ref effector, .. } if effector == "FL_FOOT"
    ));
    // The initial CoM 0.5 m above its feet.
    let mut d = standing();
    d.initial_state.com.z = 0.7;
    assert!(matches!(rejected(&d), KinoError::FootholdOutOfReach { time, .. } if time == 0.0));
}

#[test]
fn non_finite_values() {
    let mut d = standing();
    d.mass = f64::NAN;
    assert!(matches!(rejected(&d), KinoError::NonFinite { .. }));
    let mut d = standing();
    d.initial_state.linear_momentum.y = f64::INFINITY;
    assert!(matches!(
        rejected(&d),
        KinoError::NonFinite { ref what, index: 1 } if what == "initial state, linear momentum"
    ));
    let mut d = standing();
    d.com_goal.x = f64::NAN;
    assert!(matches!(rejected(&d), KinoError::NonFinite { .. }));
    let mut d = standing();
    d.weights.force = f64::NAN;
    assert!(matches!(rejected(&d), KinoError::NonFinite { .. }));
    let mut d = standing();
    d.via_points.push(ViaPoint {
        time: 0.5,
        com: Vector3::new(0.0, f64::NAN, 0.2),
        weight: Vector3::repeat(1.0),
    });
    assert!(matches!(rejected(&d), KinoError::NonFinite { .. }));
    let mut d = standing();
    d.settings.dynamics_tolerance = f64::NAN;
    assert!(matches!(
        rejected(&d),
        KinoError::NonFinite { ref what, .. } if what == "dynamics_tolerance"
    ));
}

#[test]
fn time_step_and_horizon() {
    for dt in [0.0, -0.01] {
        let mut d = standing();
        d.dt = dt;
        assert!(
            matches!(rejected(&d), KinoError::OutOfRange { ref what, value, .. } if what == "time step" && value == dt),
            "{dt}"
        );
    }
    let mut d = standing();
    d.horizon = 1.005;
    assert!(matches!(
        rejected(&d),
        KinoError::HorizonNotWholeSteps { .. }
    ));
    let mut d = standing();
    d.horizon = 0.0;
    assert!(matches!(
        rejected(&d),
        KinoError::HorizonNotWholeSteps { .. }
    ));
    // Within 1e-6 of a step is a whole number of steps (0.3 / 0.1 is 2.9999…).
    let mut d = standing();
    d.dt = 0.1;
    d.horizon = 0.1 + 0.2;
    assert_eq!(DynamicsOptimizer::new(&d).unwrap().steps(), 3);
}

/// A horizon of hours or a time step of nanoseconds is reported before the problem is laid out
/// (a description of 1e9 steps would otherwise allocate gigabytes), naming the limit.
#[test]
fn problems_above_the_size_limits_are_rejected_before_allocating() {
    use kinodynamic_opt::{MAX_EFFECTOR_STEPS, MAX_MATRIX_ENTRIES, MAX_STEPS};
    let too_many_steps = |d: &MotionDescription, steps: usize| {
        matches!(
            rejected(d),
            KinoError::ProblemTooLarge { ref what, size, limit }
                if what == "number of steps (horizon / dt)" && size == steps && limit == MAX_STEPS
        )
    };
    let mut d = standing();
    d.horizon = 1e4;
    assert!(too_many_steps(&d, 1_000_000));
    let mut d = standing();
    d.dt = 1e-8;
    assert!(too_many_steps(&d, 100_000_000));
    let mut d = standing();
    d.horizon = 1e300;
    assert!(too_many_steps(&d, usize::MAX));
    // One step more than the limit.
    let mut d = standing();
    d.dt = 1e-4;
    d.horizon = (MAX_STEPS + 1) as f64 * 1e-4;
    assert!(too_many_steps(&d, MAX_STEPS + 1));
    // Many effectors over a long horizon: 4 feet and 200 more over 10 s at 1 kHz, within the
    // step limit, above the effector-step limit.
    let feet = common::four_feet(1e3);
    let mut effectors = feet.effectors().to_vec();
    for k in 0..200 {
        let phase = ContactPhase::flat(0.0, 0.01, Vector3::new(k as f64, 5.0, 0.0), 0.8).unwrap();
        effectors.push(EffectorContacts::new(format!("E{k}"), vec![phase]).unwrap());
    }
    let mut d = common::at_rest(ContactPlan::new(effectors).unwrap(), 10.0, 0.2094);
    d.dt = 1e-3;
    assert!(matches!(
        rejected(&d),
        KinoError::ProblemTooLarge { ref what, size, limit }
            if what.starts_with("number of effector-steps") && size == 204 * 10_001
                && limit == MAX_EFFECTOR_STEPS
    ));
    // Seven effectors, all in contact for 400 s, each with a free CoP and a yaw torque: within
    // the step and effector-step limits, but about 20 million matrix entries.
    let mut effectors = common::four_feet(1e3).effectors().to_vec();
    for k in 0..3 {
        let p = Vector3::new(0.1 * k as f64, 0.0, 0.0);
        let phase = ContactPhase::flat(0.0, 1e3, p, 0.8).unwrap();
        effectors.push(EffectorContacts::new(format!("E{k}"), vec![phase]).unwrap());
    }
    let mut d = common::at_rest(ContactPlan::new(effectors).unwrap(), 400.0, 0.2094);
    d.cop_box = Some(CopBox::centered(nalgebra::Vector2::new(0.01, 0.01)).unwrap());
    d.yaw_torque_limit = 0.1;
    assert!(matches!(
        rejected(&d),
        KinoError::ProblemTooLarge { ref what, size, limit }
            if what == "number of matrix entries" && size > MAX_MATRIX_ENTRIES
                && limit == MAX_MATRIX_ENTRIES
    ));
}

/// An iteration count of `2^63` (a fuzzed description) is an
/// `OutOfRange` at set-up, not a reservation of `2^63` reports in the first solve.
#[test]
fn iteration_counts_above_the_limit_are_rejected_at_set_up() {
    use kinodynamic_opt::{LocalOptimumSettings, MAX_ITERATIONS};
    let json = standing().to_json().unwrap();
    let sca = "\"max_sca_iterations\":6";
    assert!(json.contains(sca), "{json}");
    let json = json.replace(sca, "\"max_sca_iterations\":9223372036854775808");
    let d = MotionDescription::from_json(&json).unwrap();
    assert_eq!(d.settings.max_sca_iterations, 1 << 63);
    assert!(matches!(
        rejected(&d),
        KinoError::OutOfRange { ref what, value, ref valid }
            if what == "max_sca_iterations" && value == 2f64.powi(63) && valid.contains("10000")
    ));
    type SetCount = fn(&mut MotionDescription, usize);
    let counts: [(&str, SetCount); 5] = [
        ("max_sca_iterations", |d, n| {
            d.settings.max_sca_iterations = n
        }),
        ("max_consensus_iterations", |d, n| {
            d.settings.max_consensus_iterations = n;
        }),
        ("max_conic_iterations", |d, n| {
            d.settings.max_conic_iterations = u32::try_from(n).unwrap();
        }),
        ("local_optimum.max_iterations", |d, n| {
            let local = d
                .settings
                .local_optimum
                .get_or_insert_with(LocalOptimumSettings::default);
            local.max_iterations = n;
        }),
        ("local_optimum.max_rejections", |d, n| {
            let local = d
                .settings
                .local_optimum
                .get_or_insert_with(LocalOptimumSettings::default);
            local.max_rejections = n;
        }),
    ];
    for (name, set) in counts {
        let mut d = standing();
        set(&mut d, MAX_ITERATIONS);
        assert!(
            DynamicsOptimizer::new(&d).is_ok(),
            "{name} = MAX_ITERATIONS"
        );
        set(&mut d, MAX_ITERATIONS + 1);
        assert!(
            matches!(rejected(&d), KinoError::OutOfRange { ref what, .. } if what == name),
            "{name} = MAX_ITERATIONS + 1"
        );
    }
}

#[test]
fn negative_weights_and_other_values() {
    let mut d = standing();
    d.yaw_inertia = -0.1;
    assert!(matches!(
        rejected(&d),
        KinoError::OutOfRange { ref what, .. } if what == "yaw inertia"
    ));
    let mut d = standing();
    d.weights.angular_momentum.y = -1.0;
    assert!(matches!(
        rejected(&d),
        KinoError::OutOfRange { ref what, value, ref valid }
            if what == "cost weight `angular_momentum.y`" && value == -1.0 && valid == ">= 0"
    ));
    let mut d = standing();
    d.via_points.push(ViaPoint {
        time: 0.5,
        com: Vector3::new(0.0, 0.0, 0.2),
        weight: Vector3::new(1.0, -2.0, 1.0),
    });
    assert!(matches!(
        rejected(&d),
        KinoError::OutOfRange { ref what, .. } if what == "cost weight `via point 0, weight.y`"
    ));
    let mut d = standing();
    d.via_points.push(ViaPoint {
        time: 3.0,
        com: Vector3::new(0.0, 0.0, 0.2),
        weight: Vector3::repeat(1.0),
    });
    assert!(matches!(
        rejected(&d),
        KinoError::OutOfRange { ref what, value: 3.0, .. } if what == "via point 0, time"
    ));
    let mut d = standing();
    d.mass = -2.5;
    assert!(matches!(
        rejected(&d),
        KinoError::OutOfRange { ref what, .. } if what == "mass"
    ));
    let mut d = standing();
    d.friction = Some(0.0);
    assert!(matches!(
        rejected(&d),
        KinoError::OutOfRange { ref what, .. } if what == "friction override"
    ));
    let mut d = standing();
    d.yaw_torque_limit = -1.0;
    assert!(matches!(
        rejected(&d),
        KinoError::OutOfRange { ref what, .. } if what == "yaw torque limit"
    ));
    let mut d = standing();
    d.reach
        .push(ReachLimit::new("TAIL", 0.3, Vector3::zeros()).unwrap());
    assert!(matches!(rejected(&d), KinoError::UnknownName { ref name, .. } if name == "TAIL"));
    let mut d = standing();
    let again = d.reach[0].clone();
    d.reach.push(again);
    assert!(matches!(
        rejected(&d),
        KinoError::DuplicateName { ref name, .. } if name == "FL_FOOT"
    ));
    let mut d = standing();
    d.contact_plan = ContactPlan::new(Vec::new()).unwrap();
    assert!(matches!(rejected(&d), KinoError::NoEffector));
    let mut d = standing();
    d.settings.trust_region_growth = 1.0;
    assert!(matches!(
        rejected(&d),
        KinoError::OutOfRange { ref what, ref valid, .. }
            if what == "trust_region_growth" && valid == "> 1"
    ));
}

/// The robot slides sideways at 3 m/s: friction (μ = 0.8) brakes it at no more than 7.85 m/s²,
/// so the CoM leaves the feet's reach, which no pre-check of the description detects.
fn sliding() -> MotionDescription {
    let mut d = standing();
    d.initial_state.linear_momentum.y = 3.0 * d.mass;
    d
}

#[test]
fn an_infeasible_problem_reports_the_status_and_the_best_iterate() {
    let d = sliding();
    let mut opt = DynamicsOptimizer::new(&d).unwrap();
    let s = opt.solve().unwrap();
    println!(
        "sliding: {:?}; subproblems {:?}; reach violation of the returned iterate {:.3} m",
        s.status,
        s.subproblems
            .iter()
            .map(|p| (p.status, p.conic_iterations))
            .collect::<Vec<_>>(),
        s.residual.reach.value
    );
    let DynamicsStatus::SubproblemFailed { status, .. } = s.status else {
        panic!("an infeasible problem must not converge: {:?}", s.status);
    };
    assert!(!status.is_solved(), "{status:?}");
    // The best iterate is returned, and its residuals say what is wrong with it.
    assert_eq!(s.trajectory.len(), opt.steps() + 1);
    assert!(s.residual.reach.value > 0.01);
}

/// Solo12 standing still, then three feet on footholds whose hip balls meet pairwise but not
/// all together (their centres on a triangle of circumradius 0.289 m, beyond the 0.26 m legs):
/// no CoM reaches the three, which no pre-check of the description detects.
fn spread_footholds(d: &MotionDescription) -> ContactPlan {
    let r = 0.5 / 3f64.sqrt();
    let spread = [
        ("FL_FOOT", Vector3::new(r, 0.0, 0.0)),
        ("FR_FOOT", Vector3::new(-r / 2.0, -0.25, 0.0)),
        ("HL_FOOT", Vector3::new(-r / 2.0, 0.25, 0.0)),
    ];
    let origin = d.initial_state.com;
    ContactPlan::new(
        d.contact_plan
            .effectors()
            .iter()
            .zip(&d.reach)
            .map(|(e, reach)| {
                let p = e.phases()[0].position();
                let mut phases = vec![ContactPhase::flat(0.0, 0.5, p, 0.8).unwrap()];
                if let Some((_, c)) = spread.iter().find(|(n, _)| *n == e.name()) {
                    let q = Vector3::new(origin.x, origin.y, p.z) + c + reach.offset();
                    phases.push(ContactPhase::flat(0.5, 10.0, q, 0.8).unwrap());
                }
                EffectorContacts::new(e.name(), phases).unwrap()
            })
            .collect(),
    )
    .unwrap()
}

#[test]
fn an_infeasible_problem_fails_the_consensus_without_a_silent_plan() {
    let gait = common::walk(&[0.0]);
    let mut s = common::setup(&gait);
    let mut d = s.description.clone();
    d.contact_plan = spread_footholds(&d);
    d.via_points.clear();
    d.horizon = 1.0;
    d.com_goal = d.initial_state.com;
    // No CoM goal (that goal would be out of reach, a pre-check's error): only the reach
    // cones of the spread stance cannot hold.
    d.weights.com_final = Vector3::zeros();
    let mut opt = KinodynamicOptimizer::new(&d).unwrap();
    let plan = opt.optimize(&mut s.ik, &s.q0, &s.v0).unwrap();
    println!(
        "spread footholds: {:?} after {} subproblem(s)",
        plan.status,
        plan.iterations.len()
    );
    let ConsensusStatus::DynamicsFailed(DynamicsStatus::SubproblemFailed { status, .. }) =
        plan.status
    else {
        panic!("an infeasible problem must not converge: {:?}", plan.status);
    };
    assert!(!status.is_solved(), "{status:?}");
    // Still a complete pair: the best iterate and its kinematics.
    assert_eq!(plan.whole_body.len(), plan.centroidal.len());
    assert_eq!(plan.centroidal.len(), 101);
}

#[test]
fn kinematics_inputs_are_checked() {
    let gait = common::walk(&[0.0]);
    let mut s = common::setup(&gait);
    let mut opt = KinodynamicOptimizer::new(&s.description).unwrap();
    let short = &s.q0[..10];
    assert!(matches!(
        opt.optimize(&mut s.ik, short, &s.v0),
        Err(KinoError::DimensionMismatch {
            expected: 19,
            actual: 10,
            ..
        })
    ));
    let mut q = s.q0.clone();
    q[0] = f64::NAN;
    assert!(matches!(
        opt.optimize(&mut s.ik, &q, &s.v0),
        Err(KinoError::NonFinite { index: 0, .. })
    ));
    // A configuration 2 cm off the plan's start: its feet are off the first contacts.
    let mut q = s.q0.clone();
    q[0] += 0.02;
    assert!(matches!(
        opt.optimize(&mut s.ik, &q, &s.v0),
        Err(KinoError::InitialFeetOffContacts { ref effector, distance })
            if effector == "FL_FOOT" && (distance - 0.02).abs() < 1e-3
    ));
    // The feet on their contacts, the base moving: the initial momentum is off.
    let mut v = s.v0.clone();
    v[0] += 0.5;
    assert!(matches!(
        opt.optimize(&mut s.ik, &s.q0, &v),
        Err(KinoError::InitialStateMismatch { .. })
    ));
}

/// `text` with its first line that starts with `key = ` replaced by `key = "text"`, and that
/// line's number (from 1).
fn with_text_value(text: &str, key: &str) -> (String, usize) {
    let prefix = format!("{key} = ");
    let line = text
        .lines()
        .position(|l| l.trim_start().starts_with(&prefix))
        .unwrap();
    let bad: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == line {
                format!("{key} = \"text\"")
            } else {
                l.to_owned()
            }
        })
        .collect();
    (bad.join("\n"), line + 1)
}

#[test]
fn a_toml_parse_error_names_the_toml_line() {
    let text = standing().to_toml().unwrap();
    // A top-level field and a field inside the contact plan, each of the wrong type.
    for key in ["mass", "friction"] {
        let (bad, line) = with_text_value(&text, key);
        let e = MotionDescription::from_toml(&bad).unwrap_err();
        let KinoError::Parse { format, message } = &e else {
            panic!("{key}: {e:?}")
        };
        assert_eq!(*format, "TOML");
        assert!(
            message.contains(&format!("line {line}")),
            "{key} on line {line}: {message}"
        );
    }
}

#[test]
fn a_description_file_without_a_mass_is_rejected_until_the_mass_is_set() {
    let d = standing();
    let text = d.to_toml().unwrap();
    let without: Vec<&str> = text.lines().filter(|l| !l.starts_with("mass = ")).collect();
    let mut read = MotionDescription::from_toml(&without.join("\n")).unwrap();
    assert!(matches!(
        rejected(&read),
        KinoError::OutOfRange { ref what, value, .. } if what == "mass" && value == 0.0
    ));
    read.mass = common::solo12_mass();
    assert_eq!(read, d);
}
