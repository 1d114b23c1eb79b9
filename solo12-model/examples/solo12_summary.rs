//! Loads the built-in Solo12 and prints its main quantities at the SRDF standing pose: mass, CoM,
//! foot positions, the diagonal of the mass matrix, the centroidal momentum matrix's rank-defining
//! block, and the gravity torques a standing controller must supply.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use solo12_model::{Data, Solo12, ccrba, crba, forward_kinematics, generalized_gravity, solo12};

fn main() -> Result<(), solo12_model::ModelError> {
    let solo = Solo12::new()?;
    let model = &solo.model;
    let q = solo.standing.as_slice();
    let v = vec![0.0; model.nv()];
    let mut data = Data::new(model);

    println!(
        "{}: nq = {}, nv = {}, mass = {:.8} kg",
        model.name(),
        model.nq(),
        model.nv(),
        model.total_mass()
    );
    let kin = forward_kinematics(model, &mut data, q)?;
    for (name, &foot) in solo12::FOOT_FRAMES.iter().zip(&solo.feet) {
        let p = kin.frame_placement(foot)?.translation;
        println!("{name:8} at ({:+.5}, {:+.5}, {:+.5}) m", p.x, p.y, p.z);
    }
    ccrba(model, &mut data, q, &v)?;
    let c = data.com();
    println!("CoM      at ({:+.5}, {:+.5}, {:+.5}) m", c.x, c.y, c.z);
    let ag = data.centroidal_map();
    println!(
        "A_g linear block diagonal (= mass): {:.6} {:.6} {:.6}",
        ag[(0, 0)],
        ag[(1, 1)],
        ag[(2, 2)]
    );
    let m = crba(model, &mut data, q)?;
    let diag: Vec<String> = (6..model.nv())
        .map(|k| format!("{:.2e}", m[(k, k)]))
        .collect();
    println!("joint inertias (M diagonal): {}", diag.join(" "));
    let g = generalized_gravity(model, &mut data, q)?;
    let g: Vec<String> = g.iter().skip(6).map(|x| format!("{x:+.3}")).collect();
    println!("gravity torques (N·m): {}", g.join(" "));
    Ok(())
}
