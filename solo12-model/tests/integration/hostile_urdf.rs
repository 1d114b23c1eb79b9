//! Hostile URDF texts: every one is refused with a typed error naming what is wrong (or loads
//! with a documented result), and none aborts the process. The limits are those of
//! `solo12_model::limits`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use solo12_model::limits::{MAX_JOINTS, MAX_NV, MAX_URDF_BYTES, MAX_XML_DEPTH};
use solo12_model::{
    BaseKind, Data, Model, ModelError, ReferenceFrame, forward_kinematics, model_from_file,
    model_from_str, neutral,
};

const INERTIAL: &str = r#"<inertial><mass value="1.0"/>
  <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;
const LIMIT: &str = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;

fn link(name: &str, inside: &str) -> String {
    format!(r#"<link name="{name}">{inside}</link>"#)
}

fn joint(name: &str, kind: &str, parent: &str, child: &str, inside: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>{inside}</joint>"#
    )
}

fn robot(body: &str) -> String {
    format!(r#"<?xml version="1.0"?><robot name="hostile">{body}</robot>"#)
}

fn load(text: &str) -> Result<Model, ModelError> {
    model_from_str(text, BaseKind::Floating)
}

/// `a` and `b` linked by joint `j` of `kind`, with `inside` the joint's extra elements.
fn two_links(kind: &str, inside: &str) -> String {
    robot(&format!(
        "{}{}{}",
        link("a", INERTIAL),
        link("b", INERTIAL),
        joint("j", kind, "a", "b", inside)
    ))
}

/// A chain of `n` revolute joints about x (the URDF's default axis), each link `<link
/// name="lK"/>` (no inertia but the first's) with `origin` the joints' extra elements.
fn chain(n: usize, origin: &str) -> String {
    let mut body = link("l0", INERTIAL);
    for k in 1..=n {
        body.push_str(&format!(
            r#"<link name="l{k}"/><joint name="j{k}" type="revolute"><parent link="l{}"/><child link="l{k}"/>{origin}<limit effort="1" velocity="1"/></joint>"#,
            k - 1
        ));
    }
    robot(&body)
}

fn is_out_of_range(e: &ModelError, about: &str, limit: usize) -> bool {
    matches!(e, ModelError::OutOfRange { what, valid, .. }
        if what.contains(about) && *valid == format!("<= {limit}"))
}

/// 15 000 nested elements (225 KB) inside a link: the recursive conversion of the parser would
/// overflow the stack; the scan refuses the text at depth `MAX_XML_DEPTH + 1`.
#[test]
fn deep_nesting_is_refused_before_parsing() {
    let n = 15_000;
    let nested = format!("{}{}", "<group>".repeat(n), "</group>".repeat(n));
    let text = robot(&link("a", &format!("{INERTIAL}{nested}")));
    assert!(text.len() > 220_000);
    let e = load(&text).unwrap_err();
    assert!(
        is_out_of_range(&e, "XML nesting depth", MAX_XML_DEPTH),
        "{e}"
    );
    let ModelError::OutOfRange { value, .. } = e else {
        unreachable!()
    };
    assert_eq!(value, (MAX_XML_DEPTH + 1) as f64);
}

/// Nesting at the limit itself is accepted: the parser handles that depth.
#[test]
fn nesting_at_the_limit_loads() {
    // `<robot>` (1) and `<link>` (2) hold the groups at depths 3..=MAX_XML_DEPTH.
    let n = MAX_XML_DEPTH - 2;
    let nested = format!("{}{}", "<group>".repeat(n), "</group>".repeat(n));
    let text = robot(&link("a", &format!("{INERTIAL}{nested}")));
    assert_eq!(load(&text).unwrap().nv(), 6);
}

#[test]
fn text_above_the_size_limit_is_refused() {
    let base = two_links("revolute", LIMIT);
    let text = format!("{base}{}", " ".repeat(MAX_URDF_BYTES + 1 - base.len()));
    let e = load(&text).unwrap_err();
    assert!(is_out_of_range(&e, "URDF text size", MAX_URDF_BYTES), "{e}");
    // At the limit the same text loads.
    assert_eq!(load(&text[..MAX_URDF_BYTES]).unwrap().nv(), 7);
}

#[test]
fn file_above_the_size_limit_is_refused_without_reading_it_whole() {
    let base = two_links("revolute", LIMIT);
    let path = std::env::temp_dir().join(format!("solo12-model-big-{}.urdf", std::process::id()));
    std::fs::write(&path, format!("{base}{}", " ".repeat(MAX_URDF_BYTES))).unwrap();
    let result = model_from_file(&path, BaseKind::Floating);
    std::fs::remove_file(&path).unwrap();
    let e = result.unwrap_err();
    assert!(is_out_of_range(&e, "URDF file size", MAX_URDF_BYTES), "{e}");
}

/// A 20 000-link chain (3.3 MB here) is refused at its joint `MAX_JOINTS + 1`, by the scan.
#[test]
fn a_twenty_thousand_link_chain_is_refused() {
    let text = chain(20_000, r#"<origin xyz="0 0 0.01"/>"#);
    let e = load(&text).unwrap_err();
    assert!(
        is_out_of_range(&e, "number of moving URDF joints", MAX_JOINTS),
        "{e}"
    );
}

/// 100 000 joints (14 MB, under the size limit): `Data::new` on it would need an 80 GB mass
/// matrix; the loader refuses the model first.
#[test]
fn a_hundred_thousand_joints_are_refused() {
    let text = chain(100_000, "");
    assert!(text.len() < MAX_URDF_BYTES);
    let e = model_from_str(&text, BaseKind::Fixed).unwrap_err();
    assert!(
        is_out_of_range(&e, "number of moving URDF joints", MAX_JOINTS),
        "{e}"
    );
}

/// The largest chain within the limits loads (fixed base: nv = `MAX_NV`), its `Data` holds the
/// largest mass matrix allowed, and the tip's Jacobian has one column per joint of the chain
/// (the support walked through the parent indices). With the free-flyer the same chain has one
/// moving joint too many.
#[test]
fn the_longest_chain_within_the_limits_loads() {
    let text = chain(MAX_JOINTS, r#"<origin xyz="0 0 0.01"/>"#);
    let model = model_from_str(&text, BaseKind::Fixed).unwrap();
    assert_eq!(model.nv(), MAX_NV);
    let mut data = Data::new(&model);
    assert_eq!(data.mass_matrix().len(), MAX_NV * MAX_NV);
    let q = neutral(&model);
    let kin = forward_kinematics(&model, &mut data, &q).unwrap();
    let tip = model.frame_id(&format!("l{MAX_JOINTS}")).unwrap();
    let mut jac = nalgebra::Matrix6xX::zeros(model.nv());
    kin.frame_jacobian(tip, ReferenceFrame::LocalWorldAligned, &mut jac)
        .unwrap();
    // Every joint rotates about x: ω = e_x in each column; joint k (from 0) sits at height
    // 0.01 (k + 1) and the tip at 0.01 n, so v = ω × (p_tip − p_k) = (0, −0.01 (n − k − 1), 0).
    for k in 0..MAX_NV {
        let expected = -0.01 * (MAX_NV - k - 1) as f64;
        assert!((jac[(1, k)] - expected).abs() < 1e-9, "column {k}");
        assert_eq!(jac[(3, k)], 1.0);
    }
    let e = load(&text).unwrap_err();
    assert!(
        is_out_of_range(&e, "number of moving joints", MAX_JOINTS),
        "{e}"
    );
}

/// Two links of 1e308 kg each: the total mass overflows at the second, which the error names.
#[test]
fn a_total_mass_that_overflows_names_the_link() {
    let heavy = r#"<inertial><mass value="1e308"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#;
    for kind in ["revolute", "fixed"] {
        let text = robot(&format!(
            "{}{}{}",
            link("a", heavy),
            link("b", heavy),
            joint("j", kind, "a", "b", LIMIT)
        ));
        let e = load(&text).unwrap_err();
        assert!(
            matches!(&e, ModelError::Overflow { link, quantity: "total mass" } if link == "b"),
            "{kind}: {e}"
        );
    }
}

/// A link fixed to its parent 1e300 m away with 1e300 kg: the merged body's inertia overflows.
#[test]
fn a_merged_body_inertia_that_overflows_names_the_link() {
    let heavy = r#"<inertial><mass value="1e300"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#;
    let far = r#"<joint name="j" type="fixed"><parent link="a"/><child link="b"/><origin xyz="1e300 0 0"/></joint>"#;
    let text = robot(&format!("{}{}{far}", link("a", INERTIAL), link("b", heavy)));
    let e = load(&text).unwrap_err();
    assert!(
        matches!(&e, ModelError::Overflow { link, quantity: "body inertia" } if link == "b"),
        "{e}"
    );
}

/// Fixed joints whose origins add up beyond `f64` (massless links): the placement of the last
/// link overflows.
#[test]
fn a_placement_that_overflows_names_the_link() {
    let far = |name: &str, parent: &str, child: &str| {
        format!(
            r#"<joint name="{name}" type="fixed"><parent link="{parent}"/><child link="{child}"/><origin xyz="1.5e308 0 0"/></joint>"#
        )
    };
    let text = robot(&format!(
        "{}{}{}{}{}",
        link("a", INERTIAL),
        link("b", ""),
        link("c", ""),
        far("ab", "a", "b"),
        far("bc", "b", "c")
    ));
    let e = load(&text).unwrap_err();
    assert!(
        matches!(&e, ModelError::Overflow { link, quantity: "placement" } if link == "c"),
        "{e}"
    );
}

#[test]
fn a_mimic_joint_is_refused() {
    let text = robot(&format!(
        "{}{}{}{}{}",
        link("a", INERTIAL),
        link("b", INERTIAL),
        link("c", INERTIAL),
        joint("j1", "revolute", "a", "b", LIMIT),
        joint(
            "j2",
            "revolute",
            "b",
            "c",
            &format!(r#"{LIMIT}<mimic joint="j1" multiplier="2" offset="0"/>"#)
        )
    ));
    let e = load(&text).unwrap_err();
    assert!(
        matches!(&e, ModelError::UnsupportedMimic { joint, mimicked } if joint == "j2" && mimicked == "j1"),
        "{e}"
    );
}

#[test]
fn a_mimic_of_a_missing_joint_is_refused() {
    let text = two_links("revolute", &format!(r#"{LIMIT}<mimic joint="ghost"/>"#));
    let e = load(&text).unwrap_err();
    assert!(
        matches!(&e, ModelError::MissingMimickedJoint { joint, mimicked } if joint == "j" && mimicked == "ghost"),
        "{e}"
    );
}

/// The URDF requires `<limit>` for revolute and prismatic joints; without it the parser would
/// give the range `[0, 0]`.
#[test]
fn revolute_and_prismatic_joints_need_a_limit() {
    for kind in ["revolute", "prismatic"] {
        let e = load(&two_links(kind, "")).unwrap_err();
        assert!(
            matches!(&e, ModelError::MissingLimit { joint, kind: k } if joint == "j" && *k == kind),
            "{kind}: {e}"
        );
        // A `<limit>` elsewhere (a link's, or a transmission's) does not count.
        let text = robot(&format!(
            "{}{}{}",
            link("a", &format!("{INERTIAL}{LIMIT}")),
            link("b", INERTIAL),
            joint("j", kind, "a", "b", "")
        ));
        assert!(matches!(load(&text), Err(ModelError::MissingLimit { .. })));
        let model = load(&two_links(kind, LIMIT)).unwrap();
        assert_eq!(model.lower_position_limit()[7], -1.0);
        assert_eq!(model.upper_position_limit()[7], 1.0);
    }
}

/// A continuous joint needs no `<limit>`: it is unbounded.
#[test]
fn a_continuous_joint_is_unbounded() {
    let model = load(&two_links("continuous", "")).unwrap();
    assert_eq!(model.lower_position_limit()[7], f64::NEG_INFINITY);
    assert_eq!(model.upper_position_limit()[7], f64::INFINITY);
}

#[test]
fn a_second_robot_is_refused() {
    let one = two_links("revolute", LIMIT);
    let text = format!(
        "{one}{}",
        robot(&link("other", INERTIAL)).replace(r#"<?xml version="1.0"?>"#, "")
    );
    let e = load(&text).unwrap_err();
    assert!(matches!(e, ModelError::MultipleRobots { count: 2 }), "{e}");
    // A `<robot>` nested inside the robot counts as well.
    let nested = robot(&format!(
        "{}{}",
        link("a", INERTIAL),
        r#"<robot name="inner"/>"#
    ));
    assert!(matches!(
        load(&nested),
        Err(ModelError::MultipleRobots { count: 2 })
    ));
}
