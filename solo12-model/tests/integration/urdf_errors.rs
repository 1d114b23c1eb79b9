//! Broken URDF descriptions are rejected with a distinct, typed error each, and no input text
//! makes the loader panic.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use proptest::prelude::*;
use solo12_model::{BaseKind, ModelError, model_from_file, model_from_str, solo12};

const INERTIAL: &str = r#"<inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.0"/>
  <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;

fn link(name: &str) -> String {
    format!(r#"<link name="{name}">{INERTIAL}</link>"#)
}

fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>
  <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
    )
}

fn robot(body: &str) -> String {
    format!(r#"<?xml version="1.0"?><robot name="broken">{body}</robot>"#)
}

fn two_link(kind: &str) -> String {
    robot(&format!(
        "{}{}{}",
        link("a"),
        link("b"),
        joint("j", kind, "a", "b")
    ))
}

fn load(text: &str) -> Result<solo12_model::Model, ModelError> {
    model_from_str(text, BaseKind::Floating)
}

#[test]
fn a_valid_two_link_robot_loads() {
    let model = load(&two_link("revolute")).expect("valid");
    assert_eq!((model.nq(), model.nv()), (8, 7));
}

#[test]
fn truncated_xml() {
    let text = &solo12::URDF[..solo12::URDF.len() / 2];
    assert!(matches!(load(text), Err(ModelError::Xml { .. })));
}

#[test]
fn missing_link() {
    let text = robot(&format!(
        "{}{}",
        link("a"),
        joint("j", "revolute", "a", "ghost")
    ));
    assert!(matches!(load(&text), Err(ModelError::MissingLink { link, .. }) if link == "ghost"));
}

#[test]
fn joint_cycle() {
    let text = robot(&format!(
        "{}{}{}{}",
        link("a"),
        link("b"),
        joint("ab", "revolute", "a", "b"),
        joint("ba", "revolute", "b", "a")
    ));
    assert!(matches!(load(&text), Err(ModelError::JointCycle { .. })));
}

#[test]
fn cycle_below_a_root() {
    let text = robot(&format!(
        "{}{}{}{}{}{}",
        link("root"),
        link("b"),
        link("c"),
        joint("rb", "fixed", "root", "root_b_unused"),
        joint("bc", "revolute", "b", "c"),
        joint("cb", "revolute", "c", "b")
    ));
    // The first problem found is the missing link of `rb`.
    assert!(matches!(load(&text), Err(ModelError::MissingLink { .. })));
    let text = robot(&format!(
        "{}{}{}{}{}",
        link("root"),
        link("b"),
        link("c"),
        joint("bc", "revolute", "b", "c"),
        joint("cb", "revolute", "c", "b")
    ));
    assert!(matches!(load(&text), Err(ModelError::JointCycle { .. })));
}

#[test]
fn two_roots() {
    let text = robot(&format!("{}{}", link("a"), link("b")));
    assert!(matches!(load(&text), Err(ModelError::MultipleRoots { roots }) if roots.len() == 2));
}

#[test]
fn nan_origin() {
    let text = two_link("revolute").replace(r#"xyz="0 0 0.1""#, r#"xyz="0 NaN 0.1""#);
    assert!(matches!(
        load(&text),
        Err(ModelError::NonFiniteValue {
            element: "joint",
            field: "origin",
            ..
        })
    ));
}

#[test]
fn negative_mass() {
    let text =
        two_link("revolute").replacen(r#"<mass value="1.0"/>"#, r#"<mass value="-1.0"/>"#, 1);
    assert!(matches!(load(&text), Err(ModelError::NegativeMass { mass, .. }) if mass == -1.0));
}

#[test]
fn non_positive_definite_inertia() {
    let text = two_link("revolute").replacen(r#"ixx="0.01""#, r#"ixx="-0.01""#, 1);
    assert!(matches!(
        load(&text),
        Err(ModelError::InvalidInertia { .. })
    ));
}

#[test]
fn inertia_violating_the_triangle_inequality() {
    let text = two_link("revolute").replacen(r#"izz="0.01""#, r#"izz="0.05""#, 1);
    assert!(matches!(
        load(&text),
        Err(ModelError::InvalidInertia { .. })
    ));
}

#[test]
fn unknown_joint_type() {
    assert!(matches!(
        load(&two_link("hinge")),
        Err(ModelError::UnknownJointType { .. })
    ));
}

#[test]
fn unsupported_joint_type() {
    assert!(matches!(
        load(&two_link("planar")),
        Err(ModelError::UnsupportedJointType { kind, .. }) if kind == "planar"
    ));
}

#[test]
fn zero_axis() {
    let text = two_link("revolute").replace(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="0 0 0"/>"#);
    assert!(matches!(load(&text), Err(ModelError::ZeroAxis { joint }) if joint == "j"));
}

#[test]
fn duplicate_link() {
    let text = robot(&format!("{}{}", link("a"), link("a")));
    assert!(matches!(load(&text), Err(ModelError::DuplicateLink { name }) if name == "a"));
}

#[test]
fn duplicate_joint() {
    let text = robot(&format!(
        "{}{}{}{}{}",
        link("a"),
        link("b"),
        link("c"),
        joint("j", "revolute", "a", "b"),
        joint("j", "revolute", "a", "c")
    ));
    assert!(matches!(
        load(&text),
        Err(ModelError::DuplicateJoint { .. })
    ));
}

#[test]
fn link_with_two_parents() {
    let text = robot(&format!(
        "{}{}{}{}{}",
        link("a"),
        link("b"),
        link("c"),
        joint("ac", "revolute", "a", "c"),
        joint("bc", "revolute", "b", "c")
    ));
    assert!(matches!(load(&text), Err(ModelError::MultipleParents { link, .. }) if link == "c"));
}

#[test]
fn joint_connecting_a_link_to_itself() {
    let text = robot(&format!(
        "{}{}",
        link("a"),
        joint("j", "revolute", "a", "a")
    ));
    assert!(matches!(load(&text), Err(ModelError::SelfLoop { .. })));
}

#[test]
fn inverted_limits() {
    let text = two_link("revolute").replace(r#"lower="-1" upper="1""#, r#"lower="1" upper="-1""#);
    assert!(matches!(load(&text), Err(ModelError::InvalidLimits { .. })));
}

#[test]
fn no_links() {
    assert!(matches!(load(&robot("")), Err(ModelError::NoLinks)));
}

#[test]
fn massless_floating_robot() {
    let text = two_link("revolute").replace(r#"<mass value="1.0"/>"#, r#"<mass value="0"/>"#);
    assert!(matches!(
        load(&text),
        Err(ModelError::NonPositiveTotalMass { .. })
    ));
    // A fixed-base robot may be massless (a kinematic chain).
    assert!(model_from_str(&text, BaseKind::Fixed).is_ok());
}

#[test]
fn missing_file() {
    assert!(matches!(
        model_from_file("no/such/robot.urdf", BaseKind::Floating),
        Err(ModelError::Io { .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn arbitrary_text_never_panics(text in ".{0,400}") {
        let _ = load(&text);
    }

    #[test]
    fn corrupted_solo12_never_panics(cut in 0usize..solo12::URDF.len(), replace in 0usize..solo12::URDF.len(), with in any::<char>()) {
        let mut text: String = solo12::URDF.chars().take(replace).collect();
        text.push(with);
        text.extend(solo12::URDF.chars().skip(replace + 1));
        let _ = load(&text);
        let truncated: String = solo12::URDF.chars().take(cut).collect();
        let _ = load(&truncated);
    }
}
