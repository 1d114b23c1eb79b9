#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! The report folder: a run's files appear at `--out` only together with their manifest, an
//! earlier report is replaced whole, a folder that is not a report is refused, and an
//! uncommitted run leaves nothing.

use std::fs;
use std::path::{Path, PathBuf};

use experiments::ExperimentError;
use experiments::report_folder::{MANIFEST, ReportFolder, verify};

fn root(name: &str) -> PathBuf {
    let root =
        std::env::temp_dir().join(format!("experiments-folder-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&root);
    fs::create_dir_all(&root).unwrap();
    root
}

fn write_run(out: &Path, files: &[(&str, &str)]) -> Result<(), ExperimentError> {
    let folder = ReportFolder::stage(out, false)?;
    for (name, text) in files {
        let path = folder.path().join(name);
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        fs::write(path, text).unwrap();
    }
    folder.commit(serde_json::json!({ "seed": 0 })).map(|_| ())
}

fn hidden_leftovers(root: &Path) -> Vec<String> {
    fs::read_dir(root)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect()
}

#[test]
fn a_committed_run_replaces_the_earlier_report_whole() {
    let root = root("replace");
    let out = root.join("report");
    write_run(&out, &[("a.txt", "first"), ("sub/b.txt", "first b")]).unwrap();
    let first = verify(&out).unwrap();
    assert_eq!(first.files.len(), 2);
    assert_eq!(first.files[0].path, "a.txt");
    assert_eq!(first.files[1].path, "sub/b.txt");
    write_run(&out, &[("c.txt", "second")]).unwrap();
    let second = verify(&out).unwrap();
    assert_ne!(first.id, second.id);
    assert!(
        !out.join("a.txt").exists(),
        "a stale file of the earlier run stayed"
    );
    assert_eq!(fs::read_to_string(out.join("c.txt")).unwrap(), "second");
    assert!(
        hidden_leftovers(&root).is_empty(),
        "{:?}",
        hidden_leftovers(&root)
    );
    fs::remove_dir_all(&root).unwrap();
}

#[test]
fn a_folder_that_is_not_a_report_is_refused_unless_replaced() {
    let root = root("refuse");
    let out = root.join("mine");
    fs::create_dir_all(&out).unwrap();
    fs::write(out.join("notes.txt"), "keep me").unwrap();
    let err = ReportFolder::stage(&out, false).unwrap_err();
    assert!(
        matches!(err, ExperimentError::InvalidOption { name: "out", .. }),
        "{err}"
    );
    assert_eq!(
        fs::read_to_string(out.join("notes.txt")).unwrap(),
        "keep me"
    );
    let folder = ReportFolder::stage(&out, true).unwrap();
    fs::write(folder.path().join("r.txt"), "run").unwrap();
    folder.commit(serde_json::json!({})).unwrap();
    assert!(verify(&out).is_ok());
    fs::remove_dir_all(&root).unwrap();
}

#[test]
fn an_uncommitted_run_leaves_the_earlier_report_and_nothing_else() {
    let root = root("drop");
    let out = root.join("report");
    write_run(&out, &[("a.txt", "first")]).unwrap();
    let before = verify(&out).unwrap();
    {
        let folder = ReportFolder::stage(&out, false).unwrap();
        fs::write(folder.path().join("half.txt"), "half").unwrap();
    }
    assert_eq!(verify(&out).unwrap(), before);
    assert!(hidden_leftovers(&root).is_empty());
    fs::remove_dir_all(&root).unwrap();
}

#[test]
fn a_tampered_report_does_not_verify() {
    let root = root("tamper");
    let out = root.join("report");
    write_run(&out, &[("a.txt", "first"), ("b.txt", "bee")]).unwrap();
    fs::write(out.join("a.txt"), "truncated?").unwrap();
    assert!(verify(&out).is_err());
    fs::write(out.join("a.txt"), "first").unwrap();
    fs::write(out.join("stray.txt"), "from elsewhere").unwrap();
    assert!(verify(&out).is_err());
    fs::remove_file(out.join("stray.txt")).unwrap();
    fs::remove_file(out.join("b.txt")).unwrap();
    assert!(verify(&out).is_err());
    fs::remove_file(out.join(MANIFEST)).unwrap();
    assert!(verify(&out).is_err());
    fs::remove_dir_all(&root).unwrap();
}

#[test]
fn an_unwritable_parent_is_a_typed_error() {
    let err = ReportFolder::stage(Path::new("/proc/experiments-report"), false).unwrap_err();
    assert!(matches!(err, ExperimentError::Io { .. }), "{err}");
}
