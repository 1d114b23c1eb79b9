//! Runs one algorithm on Solo12 at a random state a given number of times, for instruction
//! counts that do not depend on the machine's load. The count per call is the difference of two
//! runs divided by the difference of their repetitions:
//!
//! ```text
//! cargo bench -p solo12-model --bench callgrind --no-run
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null <binary> rnea 1000
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null <binary> rnea 3000
//! ```
//!
//! `<binary>` is the path `cargo bench --no-run` prints for `benches/callgrind.rs`. The
//! algorithms: `rnea`, `crba`, `aba`, `ccrba`, `drift`, `fk`, `fk_and_four_foot_jacobians`,
//! `com`, `jacobian_com`. Run without arguments (as `cargo bench` does), it runs each once.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::hint::black_box;

use nalgebra::Matrix6xX;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use solo12_model::{
    Data, ModelError, ReferenceFrame, Solo12, aba, ccrba, center_of_mass, centroidal_drift, crba,
    forward_kinematics, jacobian_center_of_mass, random_configuration, rnea,
};

const ALGORITHMS: [&str; 9] = [
    "rnea",
    "crba",
    "aba",
    "ccrba",
    "drift",
    "fk",
    "fk_and_four_foot_jacobians",
    "com",
    "jacobian_com",
];

fn main() -> Result<(), ModelError> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (names, repetitions): (Vec<&str>, usize) = match args.as_slice() {
        [name, n] if ALGORITHMS.contains(&name.as_str()) => {
            (vec![name.as_str()], n.parse().unwrap())
        }
        _ => (ALGORITHMS.to_vec(), 1),
    };
    let solo = Solo12::new()?;
    let model = &solo.model;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let q = random_configuration(model, &mut rng);
    let v: Vec<f64> = (0..model.nv())
        .map(|i| ((i * 37 % 11) as f64 - 5.0) * 0.2)
        .collect();
    let a: Vec<f64> = (0..model.nv())
        .map(|i| ((i * 53 % 7) as f64 - 3.0) * 0.5)
        .collect();
    let mut data = Data::new(model);
    let mut jac = Matrix6xX::zeros(model.nv());
    let mut sum = 0.0;
    for name in names {
        for _ in 0..repetitions {
            let (q, v, a) = (black_box(&q), black_box(&v), black_box(&a));
            sum += match name {
                "rnea" => rnea(model, &mut data, q, v, a)?[6],
                "crba" => crba(model, &mut data, q)?[(0, 0)],
                "aba" => aba(model, &mut data, q, v, a)?[6],
                "ccrba" => ccrba(model, &mut data, q, v)?[(0, 0)],
                "drift" => centroidal_drift(model, &mut data, q, v)?[0],
                "fk" => forward_kinematics(model, &mut data, q)?
                    .joint_placement(3)
                    .map_or(0.0, |p| p.translation.x),
                "fk_and_four_foot_jacobians" => {
                    let kin = forward_kinematics(model, &mut data, q)?;
                    for &foot in &solo.feet {
                        kin.frame_jacobian(foot, ReferenceFrame::LocalWorldAligned, &mut jac)?;
                    }
                    jac[(0, 0)]
                }
                "com" => center_of_mass(model, &mut data, q)?[0],
                _ => jacobian_center_of_mass(model, &mut data, q)?[(0, 0)],
            };
        }
    }
    println!("{sum}");
    Ok(())
}
