//! The seed corpus, written through the crates' own APIs: Solo12's URDF and SRDF, a walk and
//! a short stance motion in TOML and JSON, small weights files, small npy arrays, and the
//! nominal state of every state target.

use std::fs;
use std::path::Path;

use kinodynamic_opt::MotionDescription;
use solo12_model::Solo12;

use crate::states::encode;
use crate::targets::{InputKind, build, net::small_network, target_names};

/// The static walk of kinodynamic-opt's example (its mass comes from the robot model).
const WALK_TOML: &str = include_str!("../../kinodynamic-opt/examples/walk.toml");

/// A floating-base robot of two links and one revolute joint.
const TWO_LINKS_URDF: &str = r#"<robot name="two_links">
  <link name="base">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="arm">
    <inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/><origin xyz="0 0.1 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-1.5" upper="1.5" effort="2" velocity="10"/>
  </joint>
</robot>
"#;

fn write(dir: &Path, target: &str, name: &str, bytes: &[u8]) -> Result<(), String> {
    let folder = dir.join(target);
    fs::create_dir_all(&folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    let path = folder.join(name);
    fs::write(&path, bytes).map_err(|e| format!("{}: {e}", path.display()))
}

fn text<T, E: std::fmt::Display>(r: Result<T, E>) -> Result<T, String> {
    r.map_err(|e| e.to_string())
}

/// Writes every seed into `corpus/<target>/`.
///
/// # Errors
/// A message naming what could not be built or written.
pub fn write_seed_corpus(corpus: &Path) -> Result<(), String> {
    write(
        corpus,
        "urdf",
        "solo12.urdf",
        solo12_model::solo12::URDF.as_bytes(),
    )?;
    write(corpus, "urdf", "two_links.urdf", TWO_LINKS_URDF.as_bytes())?;
    write(
        corpus,
        "srdf",
        "solo.srdf",
        solo12_model::solo12::SRDF.as_bytes(),
    )?;
    // The licence of Solo12's URDF and SRDF, beside the target folders (not a seed).
    let licence = corpus.join("LICENSE-solo12");
    fs::write(&licence, solo12_model::solo12::LICENSE)
        .map_err(|e| format!("{}: {e}", licence.display()))?;
    write_motions(corpus)?;
    write_weights(corpus)?;
    write_npy(corpus)?;
    for &name in target_names() {
        if let InputKind::State(nominal) = build(name)?.kind() {
            write(corpus, name, "nominal", &encode(&nominal))?;
        }
    }
    Ok(())
}

fn write_motions(corpus: &Path) -> Result<(), String> {
    let solo = text(Solo12::new())?;
    let mut walk = text(MotionDescription::from_toml(WALK_TOML))?;
    walk.mass = solo.model.total_mass();
    let mut short = walk.clone();
    short.horizon = 0.1;
    // The walk's via points lie past the short horizon.
    short.via_points.clear();
    for (name, d) in [("walk", &walk), ("stance-10-steps", &short)] {
        write(
            corpus,
            "motion-toml",
            &format!("{name}.toml"),
            text(d.to_toml())?.as_bytes(),
        )?;
        write(
            corpus,
            "motion-json",
            &format!("{name}.json"),
            text(d.to_json())?.as_bytes(),
        )?;
    }
    Ok(())
}

fn write_weights(corpus: &Path) -> Result<(), String> {
    let f32_net = small_network::<f32>(1)?;
    let f64_net = small_network::<f64>(2)?;
    write(
        corpus,
        "weights",
        "small-f32.safetensors",
        &text(f32_net.to_safetensors_bytes())?,
    )?;
    write(
        corpus,
        "weights",
        "small-f64.safetensors",
        &text(f64_net.to_safetensors_bytes())?,
    )
}

fn write_npy(corpus: &Path) -> Result<(), String> {
    let folder = corpus.join("npy");
    fs::create_dir_all(&folder).map_err(|e| e.to_string())?;
    let data: Vec<f32> = (0..12).map(|i| i as f32 * 0.25 - 1.0).collect();
    text(centroidal_net::write_npy(
        &folder.join("small.npy"),
        &data,
        3,
        4,
    ))?;
    let dataset = text(centroidal_net::Dataset::synthetic(5, 6, 3, 2, 1))?;
    let scratch = std::env::temp_dir().join(format!("fuzz-seed-npy-{}", std::process::id()));
    text(dataset.save_npy(&scratch))?;
    let inputs = text(fs::read(scratch.join(centroidal_net::INPUTS_FILE)))?;
    let _ = fs::remove_dir_all(&scratch);
    write(corpus, "npy", "dataset-inputs.npy", &inputs)
}
