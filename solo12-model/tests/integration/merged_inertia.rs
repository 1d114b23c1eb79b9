//! Inertias are checked where they matter: on each moving body after the links fixed to it are
//! merged. What is questionable but accepted is a [`ModelWarning`]; a body that is not
//! physical is a typed error naming it. Visual, collision and material elements never block
//! loading.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::{Matrix3, Vector3};
use solo12_model::{
    BaseKind, Data, Model, ModelError, ModelWarning, aba, crba, model_from_str, neutral,
};

/// An `<inertial>` with mass `m` at `xyz` and the tensor entries `ixx iyy izz ixy ixz iyz`.
fn inertial(m: f64, xyz: &str, i: [f64; 6]) -> String {
    format!(
        r#"<inertial><origin xyz="{xyz}"/><mass value="{m}"/><inertia ixx="{}" iyy="{}" izz="{}" ixy="{}" ixz="{}" iyz="{}"/></inertial>"#,
        i[0], i[1], i[2], i[3], i[4], i[5]
    )
}

const SOLID: [f64; 6] = [0.01, 0.01, 0.01, 0.0, 0.0, 0.0];
/// The dummy inertia of ANYmal B, HyQ, Go1 and B1: 1e-6 in every entry (rank 1).
const DUMMY: [f64; 6] = [1e-6; 6];
/// Principal moments (1, 1, 2.5) e-3: the triangle inequality fails by 5e-4.
const TRIANGLE_BROKEN: [f64; 6] = [0.001, 0.001, 0.0025, 0.0, 0.0, 0.0];

fn link(name: &str, inside: &str) -> String {
    format!(r#"<link name="{name}">{inside}</link>"#)
}

fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
    )
}

fn robot(parts: &[String]) -> String {
    format!(r#"<robot name="merge">{}</robot>"#, parts.concat())
}

fn load(text: &str, base: BaseKind) -> Result<Model, ModelError> {
    model_from_str(text, base)
}

/// A base with `base` inertia, a fixed child `trunk` with `trunk` inertia, and a leg.
fn base_and_trunk(base: &str, trunk: &str) -> String {
    robot(&[
        link("base", base),
        link("trunk", trunk),
        link("leg", &inertial(1.0, "0 0 -0.1", SOLID)),
        joint("base_to_trunk", "fixed", "base", "trunk"),
        joint("hip", "revolute", "trunk", "leg"),
    ])
}

#[test]
fn a_dummy_base_inertia_merged_with_a_real_one_loads_with_a_warning() {
    let text = base_and_trunk(
        &inertial(1e-6, "0 0 0", DUMMY),
        &inertial(5.0, "0.01 0 0", [0.1, 0.2, 0.25, 0.0, 0.0, 0.0]),
    );
    let model = load(&text, BaseKind::Floating).expect("the merged base is physical");
    let [warning] = model.warnings() else {
        panic!("one warning expected: {:?}", model.warnings());
    };
    let ModelWarning::LinkInertiaNotPhysical {
        link,
        mass,
        principal_moments,
        merged_into,
    } = warning
    else {
        panic!("{warning:?}");
    };
    assert_eq!((link.as_str(), *mass), ("base", 1e-6));
    assert!((principal_moments[2] - 3e-6).abs() < 1e-18);
    assert_eq!(merged_into.as_deref(), Some("root_joint"));
    let text = warning.to_string();
    assert!(
        text.contains("link `base`") && text.contains("root_joint"),
        "{text}"
    );
    // The merged base is the sum of both links: nothing is dropped or replaced.
    let body = &model.joints()[0].inertia;
    assert!((body.mass - (5.0 + 1e-6)).abs() < 1e-15);
}

#[test]
fn a_fixed_link_that_breaks_the_triangle_inequality_is_a_warning() {
    let text = base_and_trunk(
        &inertial(2.0, "0 0 0", SOLID),
        &inertial(0.05, "0.1 0 0", TRIANGLE_BROKEN),
    );
    let model = load(&text, BaseKind::Floating).expect("loads");
    assert!(matches!(
        model.warnings(),
        [ModelWarning::LinkInertiaNotPhysical { link, merged_into: Some(j), .. }]
            if link == "trunk" && j == "root_joint"
    ));
}

#[test]
fn a_moving_body_that_is_not_physical_is_an_error_naming_it() {
    // The leg alone, without a link fixed to it that could make it physical.
    let text = robot(&[
        link("base", &inertial(2.0, "0 0 0", SOLID)),
        link("leg", &inertial(1.0, "0 0 -0.1", TRIANGLE_BROKEN)),
        joint("hip", "revolute", "base", "leg"),
    ]);
    let e = load(&text, BaseKind::Floating).unwrap_err();
    let ModelError::InvalidInertia { link, eigenvalues } = &e else {
        panic!("{e:?}");
    };
    assert_eq!(link, "leg");
    assert!((eigenvalues[2] - 0.0025).abs() < 1e-15);
    assert!(e.to_string().contains("`leg`"), "{e}");
}

#[test]
fn the_error_names_the_moving_body_when_a_fixed_link_makes_it_non_physical() {
    // A fixed `foot` with a strongly negative principal moment, merged into the moving `leg`.
    let text = robot(&[
        link("base", &inertial(2.0, "0 0 0", SOLID)),
        link("leg", &inertial(1.0, "0 0 -0.1", SOLID)),
        link(
            "foot",
            &inertial(0.1, "0 0 0", [-0.5, 0.01, 0.01, 0.0, 0.0, 0.0]),
        ),
        joint("hip", "revolute", "base", "leg"),
        joint("leg_to_foot", "fixed", "leg", "foot"),
    ]);
    let e = load(&text, BaseKind::Floating).unwrap_err();
    assert!(
        matches!(&e, ModelError::InvalidInertia { link, .. } if link == "leg"),
        "{e:?}"
    );
}

#[test]
fn a_body_within_the_tolerance_is_a_warning() {
    // λ = (−1e-6, 1, 1): negative by 1e-6 of the largest moment, above rounding, below 1e-3.
    let text = robot(&[
        link(
            "base",
            &inertial(2.0, "0 0 0", [1.0, 1.0, -1e-6, 0.0, 0.0, 0.0]),
        ),
        link("leg", &inertial(1.0, "0 0 -0.1", SOLID)),
        joint("hip", "revolute", "base", "leg"),
    ]);
    let model = load(&text, BaseKind::Floating).expect("within tolerance");
    let [
        ModelWarning::BodyInertiaWithinTolerance {
            joint,
            body,
            violation,
            ..
        },
    ] = model.warnings()
    else {
        panic!("{:?}", model.warnings());
    };
    assert_eq!((joint.as_str(), body.as_str()), ("root_joint", "base"));
    assert!((violation - 1e-6).abs() < 1e-15);
}

#[test]
fn rounding_is_not_a_warning() {
    let text = robot(&[
        link(
            "base",
            &inertial(2.0, "0 0 0", [1.0, 1.0, -1e-13, 0.0, 0.0, 0.0]),
        ),
        link(
            "leg",
            &inertial(1.0, "0 0 -0.1", [0.5, 0.5, 1.0, 0.0, 0.0, 0.0]),
        ),
        joint("hip", "revolute", "base", "leg"),
    ]);
    assert!(
        load(&text, BaseKind::Floating)
            .unwrap()
            .warnings()
            .is_empty()
    );
}

#[test]
fn a_massless_moving_body_is_a_warning_and_forward_dynamics_still_works_below_it() {
    // An empty `hip_x` link between two revolute joints (a universal hip built of two joints).
    let text = robot(&[
        link("base", &inertial(2.0, "0 0 0", SOLID)),
        link("hip_x", ""),
        link("leg", &inertial(1.0, "0 0 -0.1", SOLID)),
        joint("hip_x_joint", "revolute", "base", "hip_x"),
        joint("hip_y_joint", "revolute", "hip_x", "leg")
            .replace(r#"axis xyz="0 1 0""#, r#"axis xyz="1 0 0""#),
    ]);
    let model = load(&text, BaseKind::Floating).expect("loads");
    assert!(matches!(
        model.warnings(),
        [ModelWarning::MasslessBody { joint, body }] if joint == "hip_x_joint" && body == "hip_x"
    ));
    let mut data = Data::new(&model);
    let q = neutral(&model);
    let zeros = vec![0.0; model.nv()];
    aba(&model, &mut data, &q, &zeros, &zeros).expect("the leg gives the hip inertia");
    crba(&model, &mut data, &q).expect("crba");
}

#[test]
fn a_massless_body_keeps_its_rotational_inertia() {
    let text = robot(&[
        link("base", &inertial(2.0, "0 0 0", SOLID)),
        link(
            "wheel",
            &inertial(0.0, "0.3 0 0", [0.02, 0.02, 0.01, 0.0, 0.0, 0.0]),
        ),
        joint("axle", "continuous", "base", "wheel"),
    ]);
    let model = load(&text, BaseKind::Floating).expect("loads");
    let wheel = &model.joints()[1].inertia;
    assert_eq!(wheel.mass, 0.0);
    assert_eq!(wheel.rotational[(1, 1)], 0.02);
}

#[test]
fn a_negative_fixed_mass_is_a_warning_and_a_negative_body_mass_an_error() {
    let with_trunk =
        |m: f64| base_and_trunk(&inertial(2.0, "0 0 0", SOLID), &inertial(m, "0 0 0", SOLID));
    let model = load(&with_trunk(-0.5), BaseKind::Floating).expect("the merged base weighs 1.5 kg");
    assert!(matches!(
        model.warnings(),
        [ModelWarning::LinkInertiaNotPhysical { link, mass, .. }] if link == "trunk" && *mass == -0.5
    ));
    assert!((model.joints()[0].inertia.mass - 1.5).abs() < 1e-15);
    let e = load(&with_trunk(-3.0), BaseKind::Floating).unwrap_err();
    assert!(
        matches!(&e, ModelError::NegativeMass { link, mass } if link == "base" && *mass == -1.0),
        "{e:?}"
    );
}

#[test]
fn a_link_fixed_to_the_world_is_only_a_warning() {
    let text = base_and_trunk(
        &inertial(1.0, "0 0 0", TRIANGLE_BROKEN),
        &inertial(1.0, "0 0 0", SOLID),
    );
    let model = load(&text, BaseKind::Fixed).expect("the world body does not move");
    assert!(matches!(
        model.warnings(),
        [ModelWarning::LinkInertiaNotPhysical { link, merged_into: None, .. }] if link == "base"
    ));
    assert!(
        model.warnings()[0]
            .to_string()
            .contains("fixed to the world")
    );
}

#[test]
fn the_merged_inertia_is_the_parallel_axis_sum() {
    // Two point masses of 1 kg at ±0.5 on x, the second on a fixed link: the body's inertia
    // about its centre is diag(0, 0.5, 0.5) (the warnings name the point masses' own inertia,
    // which is physical: no warning).
    let text = robot(&[
        link("a", &inertial(1.0, "0.5 0 0", [0.0; 6])),
        link("b", &inertial(1.0, "0 0 0", [0.0; 6])),
        r#"<joint name="ab" type="fixed"><parent link="a"/><child link="b"/><origin xyz="-0.5 0 0"/></joint>"#.to_owned(),
    ]);
    let model = load(&text, BaseKind::Floating).unwrap();
    assert!(model.warnings().is_empty());
    let body = &model.joints()[0].inertia;
    assert_eq!(body.mass, 2.0);
    assert!(body.lever.norm() < 1e-15);
    let expected = Matrix3::from_diagonal(&Vector3::new(0.0, 0.5, 0.5));
    assert!((body.rotational - expected).norm() < 1e-15);
}

#[test]
fn visual_collision_and_material_elements_never_block_loading() {
    let plain = robot(&[
        link("base", &inertial(2.0, "0 0 0", SOLID)),
        link("leg", &inertial(1.0, "0 0 -0.1", SOLID)),
        joint("hip", "revolute", "base", "leg"),
    ]);
    // What the URDF parser refuses inside them: a texture without a file name (iCub), an unknown
    // geometry, a mesh without a file name, a material without a name.
    let decorated = plain
        .replace(
            r#"<link name="base">"#,
            r#"<link name="base"><visual><geometry><mesh/></geometry><material name="m"><texture/></material></visual>
               <collision><geometry><teapot/></geometry></collision>"#,
        )
        .replace(
            r#"<link name="leg">"#,
            r#"<link name="leg"><visual/><collision/>"#,
        )
        .replace(
            r#"<robot name="merge">"#,
            r#"<robot name="merge"><material><texture/></material><material name="x"/>"#,
        );
    assert!(decorated.contains("<texture/>"));
    let model = load(&decorated, BaseKind::Floating).expect("decorations are skipped");
    assert_eq!(model, load(&plain, BaseKind::Floating).unwrap());
}

#[test]
fn the_nesting_limit_holds_inside_skipped_elements() {
    let deep = "<a>".repeat(200) + &"</a>".repeat(200);
    let text = robot(&[link(
        "base",
        &format!("{}<visual>{deep}</visual>", inertial(2.0, "0 0 0", SOLID)),
    )]);
    let e = load(&text, BaseKind::Floating).unwrap_err();
    assert!(
        matches!(&e, ModelError::OutOfRange { what, .. } if what.starts_with("XML nesting depth")),
        "{e:?}"
    );
}
