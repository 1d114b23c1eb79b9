//! Loads a robot from its URDF and computes its dynamics at the SRDF's standing pose: forward
//! kinematics (the feet), the mass matrix (CRBA), inverse dynamics (RNEA), forward dynamics
//! (ABA), the centre of mass and the centroidal momentum matrix (CCRBA).
//!
//! Run with `cargo run -p solo12-model --example dynamics`.

use solo12_model::srdf::group_state_configuration;
use solo12_model::{
    BaseKind, Data, ModelError, aba, ccrba, center_of_mass, crba, forward_kinematics,
    model_from_str, rnea, solo12,
};

fn main() -> Result<(), ModelError> {
    // Any URDF loads the same way (`model_from_file` reads one from disk); this is Solo12's.
    let model = model_from_str(solo12::URDF, BaseKind::Floating)?;
    let mut data = Data::new(&model);
    let q = group_state_configuration(&model, solo12::SRDF, "standing")?;
    let v: Vec<f64> = (0..model.nv()).map(|k| 0.1 * (k as f64).sin()).collect();
    println!(
        "{}: nq = {}, nv = {}, mass = {:.6} kg",
        model.name(),
        model.nq(),
        model.nv(),
        model.total_mass()
    );

    let kin = forward_kinematics(&model, &mut data, &q)?;
    for name in solo12::FOOT_FRAMES {
        let p = kin.frame_placement(model.frame_id(name)?)?.translation;
        println!("{name} at ({:+.4}, {:+.4}, {:+.4}) m", p.x, p.y, p.z);
    }

    let m = crba(&model, &mut data, &q)?;
    println!(
        "M(q): {}×{}, M[0, 0] = {:.6} kg (the mass)",
        m.nrows(),
        m.ncols(),
        m[(0, 0)]
    );

    // The generalized forces of this motion at zero acceleration: C(q, v) v + g(q).
    let zero = vec![0.0; model.nv()];
    let tau = rnea(&model, &mut data, &q, &v, &zero)?.clone();
    let knees: Vec<String> = [8, 11, 14, 17]
        .iter()
        .map(|&k| format!("{:+.4}", tau[k]))
        .collect();
    println!(
        "RNEA knee torques at zero acceleration: {} N·m",
        knees.join(" ")
    );

    // ABA inverts RNEA: those forces give back zero acceleration.
    let a = aba(&model, &mut data, &q, &v, tau.as_slice())?;
    println!("ABA with those forces: |a| = {:.1e}", a.norm());

    let c = center_of_mass(&model, &mut data, &q)?;
    println!("CoM at ({:+.4}, {:+.4}, {:+.4}) m", c.x, c.y, c.z);

    let ag = ccrba(&model, &mut data, &q, &v)?;
    println!("A_g(q): {}×{}", ag.nrows(), ag.ncols());
    let h = data.centroidal_momentum();
    println!(
        "h_g = A_g v: l = ({:+.4}, {:+.4}, {:+.4}) kg·m/s, k = ({:+.4}, {:+.4}, {:+.4}) kg·m²/s",
        h[0], h[1], h[2], h[3], h[4], h[5]
    );
    Ok(())
}
