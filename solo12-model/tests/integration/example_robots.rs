//! Every robot of example-robot-data 5.0.0 that the loader supports (the list and the skipped
//! ones are in `tests/fixtures/robots/README.md`) loads from its vendored URDF with the base
//! example-robot-data uses, reports the warnings its inertias call for, and agrees with
//! Pinocchio 4.0.0 at random states: the mass matrix (CRBA), RNEA, ABA (where no moving body is
//! massless) and the centroidal momentum matrix `A_g`, to 1e-9 relative to the largest entry
//! of each quantity (1e-8 for ABA), the tolerances of the Solo12 fixture test. The fixtures are
//! written by `tools/pinocchio/make_robot_fixtures.py`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use solo12_model::{
    BaseKind, Data, Model, ModelError, ModelWarning, aba, ccrba, crba, model_from_file,
    model_from_str, rnea,
};

#[derive(Deserialize)]
struct Sample {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
    mass_matrix_upper: Vec<f64>,
    rnea: Vec<f64>,
    aba: Option<Vec<f64>>,
    centroidal_map: Vec<f64>,
}

#[derive(Deserialize)]
struct Warnings {
    link_inertia_not_physical: Vec<String>,
    body_inertia_within_tolerance: Vec<String>,
    massless_body: Vec<String>,
}

#[derive(Deserialize)]
struct Fixture {
    robot: String,
    urdf: String,
    base: String,
    nq: usize,
    nv: usize,
    total_mass: f64,
    joint_names: Vec<String>,
    expected_warnings: Warnings,
    samples: Vec<Sample>,
}

/// The robots the loader's inertia rule is about (a check of each link's inertia alone, or a
/// parser that reads visual elements, refuses them), and robots loaded with no warning.
const REQUIRED: [&str; 10] = [
    "anymal", "anymal_c", "hyq", "go1", "b1", "pr2", "tiago", "icub", "solo12", "go2",
];

fn robots_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/robots")
}

fn fixtures() -> Vec<(PathBuf, Fixture)> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(robots_dir())
        .expect("fixtures directory")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    dirs.into_iter()
        .map(|dir| {
            let text = std::fs::read_to_string(dir.join("pinocchio.json")).expect("fixture");
            let fixture: Fixture = serde_json::from_str(&text).expect("fixture parses");
            (dir, fixture)
        })
        .collect()
}

fn base(fixture: &Fixture) -> BaseKind {
    match fixture.base.as_str() {
        "floating" => BaseKind::Floating,
        "fixed" => BaseKind::Fixed,
        other => panic!("base {other}"),
    }
}

/// `max |ours − theirs| / max |theirs|` (the absolute error where `theirs` is zero).
fn relative_error(what: &str, ours: &[f64], theirs: &[f64]) -> f64 {
    assert_eq!(ours.len(), theirs.len(), "{what}: size");
    let scale = theirs.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let err = ours
        .iter()
        .zip(theirs)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    if scale > 0.0 { err / scale } else { err }
}

/// The three kinds of warnings of a model, as the fixture lists them.
fn warnings_by_kind(model: &Model) -> [BTreeSet<String>; 3] {
    let mut kinds: [BTreeSet<String>; 3] = Default::default();
    for w in model.warnings() {
        match w {
            ModelWarning::LinkInertiaNotPhysical { link, .. } => kinds[0].insert(link.clone()),
            ModelWarning::BodyInertiaWithinTolerance { joint, .. } => {
                kinds[1].insert(joint.clone())
            }
            ModelWarning::MasslessBody { joint, .. } => kinds[2].insert(joint.clone()),
            other => panic!("unexpected kind of warning {other}"),
        };
    }
    kinds
}

/// The largest relative errors of one robot over its samples: M, RNEA, ABA, A_g.
fn compare(model: &Model, fixture: &Fixture) -> [f64; 4] {
    let nv = model.nv();
    let mut data = Data::new(model);
    let mut worst = [0.0_f64; 4];
    for s in &fixture.samples {
        let m = crba(model, &mut data, &s.q).expect("crba");
        let upper: Vec<f64> = (0..nv)
            .flat_map(|i| (i..nv).map(move |j| (i, j)))
            .map(|(i, j)| m[(i, j)])
            .collect();
        worst[0] = worst[0].max(relative_error("M", &upper, &s.mass_matrix_upper));
        let tau = rnea(model, &mut data, &s.q, &s.v, &s.a).expect("rnea");
        worst[1] = worst[1].max(relative_error("rnea", tau.as_slice(), &s.rnea));
        if let Some(expected) = &s.aba {
            let ddq = aba(model, &mut data, &s.q, &s.v, &s.tau).expect("aba");
            worst[2] = worst[2].max(relative_error("aba", ddq.as_slice(), expected));
        }
        let ag = ccrba(model, &mut data, &s.q, &s.v).expect("ccrba");
        let rows: Vec<f64> = (0..6)
            .flat_map(|i| (0..nv).map(move |j| (i, j)))
            .map(|(i, j)| ag[(i, j)])
            .collect();
        worst[3] = worst[3].max(relative_error("A_g", &rows, &s.centroidal_map));
    }
    worst
}

#[test]
fn every_vendored_robot_matches_pinocchio() {
    let fixtures = fixtures();
    let names: BTreeSet<&str> = fixtures.iter().map(|(_, f)| f.robot.as_str()).collect();
    for required in REQUIRED {
        assert!(names.contains(required), "{required} is vendored");
    }
    println!("robot | base | nq | nv | warnings | M | RNEA | ABA | A_g");
    for (dir, fixture) in &fixtures {
        let name = &fixture.robot;
        let model = model_from_file(dir.join(&fixture.urdf), base(fixture))
            .unwrap_or_else(|e| panic!("{name} loads: {e}"));
        assert_eq!((model.nq(), model.nv()), (fixture.nq, fixture.nv), "{name}");
        let joints: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
        assert_eq!(joints, fixture.joint_names, "{name}: joint order");
        let mass_error = (model.total_mass() - fixture.total_mass).abs() / fixture.total_mass;
        assert!(mass_error < 1e-12, "{name}: total mass {mass_error:e}");
        let expected = &fixture.expected_warnings;
        let expected = [
            &expected.link_inertia_not_physical,
            &expected.body_inertia_within_tolerance,
            &expected.massless_body,
        ]
        .map(|list| list.iter().cloned().collect::<BTreeSet<String>>());
        assert_eq!(warnings_by_kind(&model), expected, "{name}: warnings");
        let worst = compare(&model, fixture);
        let has_aba = fixture.samples.iter().all(|s| s.aba.is_some());
        println!(
            "{name} | {} | {} | {} | {} | {:.1e} | {:.1e} | {} | {:.1e}",
            fixture.base,
            model.nq(),
            model.nv(),
            model.warnings().len(),
            worst[0],
            worst[1],
            if has_aba {
                format!("{:.1e}", worst[2])
            } else {
                "-".to_owned()
            },
            worst[3]
        );
        for (what, err, tol) in [
            ("M", worst[0], 1e-9),
            ("RNEA", worst[1], 1e-9),
            ("ABA", worst[2], 1e-8),
            ("A_g", worst[3], 1e-9),
        ] {
            assert!(
                err <= tol,
                "{name}: {what} relative error {err:e} > {tol:e}"
            );
        }
    }
}

fn vendored(robot: &str, file: &str) -> String {
    std::fs::read_to_string(robots_dir().join(robot).join(file)).expect("vendored URDF")
}

fn link_warnings(model: &Model) -> Vec<(&str, Option<&str>)> {
    model
        .warnings()
        .iter()
        .filter_map(|w| match w {
            ModelWarning::LinkInertiaNotPhysical {
                link, merged_into, ..
            } => Some((link.as_str(), merged_into.as_deref())),
            _ => None,
        })
        .collect()
}

/// The questionable inertias of the robots the rule is about, each named with the body that
/// makes it harmless.
#[test]
fn the_warnings_name_the_link_and_the_body_that_merges_it() {
    let anymal = model_from_str(&vendored("anymal", "anymal.urdf"), BaseKind::Floating).unwrap();
    assert_eq!(link_warnings(&anymal), [("base", Some("root_joint"))]);
    let pr2 = model_from_str(&vendored("pr2", "pr2.urdf"), BaseKind::Floating).unwrap();
    let pr2_links: BTreeSet<&str> = link_warnings(&pr2).iter().map(|(l, _)| *l).collect();
    assert_eq!(
        pr2_links,
        BTreeSet::from(["sensor_mount_link", "double_stereo_link"])
    );
    let tiago = model_from_str(&vendored("tiago", "tiago.urdf"), BaseKind::Fixed).unwrap();
    for (link, merged_into) in link_warnings(&tiago) {
        assert!(link.starts_with("base_antenna_"), "{link}");
        // Tiago's base is fixed: its antennas are fixed to the world.
        assert_eq!(merged_into, None);
    }
    for w in anymal.warnings().iter().chain(pr2.warnings()) {
        println!("{w}");
    }
}

/// iCub's visual materials hold `<texture/>` elements without a file name, which the URDF
/// parser refuses; the loader never reads them.
#[test]
fn icub_loads_past_its_textures() {
    let text = vendored("icub", "icub.urdf");
    assert!(text.contains("<texture"));
    let model = model_from_str(&text, BaseKind::Floating).expect("iCub loads");
    assert_eq!(model.nv(), 38);
}

/// A fixed link whose inertia makes its body truly non-physical is an error naming the moving
/// body, not a warning.
#[test]
fn a_truly_non_physical_merged_body_is_a_typed_error() {
    let text = vendored("anymal_c", "anymal.urdf");
    let hatch = r#"<inertia ixx="0.00063283" ixy="0.0" ixz="3.45e-07" iyy="0.00110971" iyz="0.0" izz="0.00171883"/>"#;
    assert!(text.contains(hatch));
    let broken = text.replacen(
        hatch,
        r#"<inertia ixx="-5.0" ixy="0.0" ixz="0.0" iyy="0.001" iyz="0.0" izz="0.001"/>"#,
        1,
    );
    let e = model_from_str(&broken, BaseKind::Floating).unwrap_err();
    assert!(
        matches!(&e, ModelError::InvalidInertia { link, eigenvalues } if link == "base" && eigenvalues[0] < -4.0),
        "{e:?}"
    );
    println!("{e}");
}
