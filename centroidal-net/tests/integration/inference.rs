//! Single-sample inference runs on weights the workspace keeps packed (8-row panels, or
//! column panels for layers of a multiple of eight vectors of outputs, aligned for the SIMD
//! width). It gives the same bits as the row-major kernel `Scalar::dense` applied layer by
//! layer, for shapes that exercise every block size (8, 4, 1 rows), the column form (the
//! 128- and 64-wide layers) and every vector tail; and it stays right when the parameters change under a workspace (the
//! workspace repacks), in cloned workspaces, and with a workspace of another network.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test/bench code

use centroidal_net::{Activation, LayerSpec, Mlp, MlpConfig, NetError, Scalar};
use faer::traits::pulp::Arch;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn act<T: Scalar>(a: Activation, z: T) -> T {
    match a {
        Activation::Relu => {
            if z > T::zero_() {
                z
            } else {
                T::zero_()
            }
        }
        Activation::Softsign => z / (T::one_() + z.abs_()),
        Activation::Tanh => z.tanh_(),
        _ => z,
    }
}

/// The row-major kernel, layer by layer.
fn reference<T: Scalar>(mlp: &Mlp<T>, x: &[T]) -> Vec<T> {
    let arch = Arch::new();
    let mut a = x.to_vec();
    for (i, o) in mlp.offsets().iter().enumerate() {
        let mut z = vec![T::zero_(); o.fan_out];
        T::dense(
            arch,
            mlp.weight(i).unwrap(),
            mlp.bias(i).unwrap(),
            &a,
            &mut z,
        )
        .unwrap();
        a = z.into_iter().map(|z| act(o.activation, z)).collect();
    }
    a
}

fn bits<T: Scalar>(v: &[T]) -> Vec<u64> {
    v.iter().map(|x| x.to_f64().to_bits()).collect()
}

fn config(input_dim: usize, widths: &[usize]) -> MlpConfig {
    let acts = [
        Activation::Softsign,
        Activation::Relu,
        Activation::Tanh,
        Activation::Softsign,
    ];
    let mut layers: Vec<LayerSpec> = widths
        .iter()
        .zip(acts.iter().cycle())
        .map(|(&width, &activation)| LayerSpec { width, activation })
        .collect();
    if let Some(last) = layers.last_mut() {
        last.activation = Activation::Linear;
    }
    MlpConfig { input_dim, layers }
}

fn check_shapes<T: Scalar>() {
    let shapes: [(usize, &[usize]); 7] = [
        (1977, &[32, 128, 128, 15]),
        (1, &[1]),
        (7, &[3, 5]),
        (8, &[4, 8, 9]),
        (9, &[12, 13, 1]),
        (33, &[17, 31, 7]),
        (130, &[20, 64, 2]),
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for (seed, (d, widths)) in shapes.into_iter().enumerate() {
        let mlp = Mlp::<T>::new(&config(d, widths), seed as u64).unwrap();
        let mut ws = mlp.workspace();
        let mut y = vec![T::zero_(); mlp.output_dim()];
        for _ in 0..3 {
            let x: Vec<T> = (0..d)
                .map(|_| T::from_f64(rng.random_range(-3.0..3.0)))
                .collect();
            mlp.forward_one(&mut ws, &x, &mut y).unwrap();
            assert_eq!(bits(&y), bits(&reference(&mlp, &x)), "shape {d} {widths:?}");
        }
    }
}

#[test]
fn packed_kernel_gives_the_row_major_bits_f32() {
    check_shapes::<f32>();
}

#[test]
fn packed_kernel_gives_the_row_major_bits_f64() {
    check_shapes::<f64>();
}

#[test]
fn workspace_follows_parameter_changes_and_clones() {
    let cfg = config(45, &[19, 6]);
    let mut mlp = Mlp::<f32>::new(&cfg, 1).unwrap();
    let x: Vec<f32> = (0..45).map(|i| (i as f32 * 0.3).sin()).collect();
    let mut ws = mlp.workspace();
    let mut y = vec![0.0f32; 6];
    mlp.forward_one(&mut ws, &x, &mut y).unwrap();
    let before = y.clone();
    // Change the weights under the workspace: the next inference sees the new ones.
    for p in mlp.params_mut().iter_mut() {
        *p *= 0.5;
    }
    mlp.forward_one(&mut ws, &x, &mut y).unwrap();
    assert_ne!(y, before);
    assert_eq!(bits(&y), bits(&reference(&mlp, &x)));
    // A cloned workspace (its buffer lives elsewhere) and a cloned network.
    let mut ws2 = ws.clone();
    let mlp2 = mlp.clone();
    let mut y2 = vec![0.0f32; 6];
    mlp2.forward_one(&mut ws2, &x, &mut y2).unwrap();
    assert_eq!(bits(&y2), bits(&y));
    // The same workspace with another network of the same shape, and back.
    let other = Mlp::<f32>::new(&cfg, 2).unwrap();
    other.forward_one(&mut ws, &x, &mut y2).unwrap();
    assert_eq!(bits(&y2), bits(&reference(&other, &x)));
    mlp.forward_one(&mut ws, &x, &mut y2).unwrap();
    assert_eq!(bits(&y2), bits(&y));
    // A workspace of a network with other layer sizes is refused, not misused.
    let wider = Mlp::<f32>::new(&config(45, &[19, 25, 6]), 3).unwrap();
    let mut small = mlp.workspace();
    assert!(matches!(
        wider.forward_one(&mut small, &x, &mut y),
        Err(NetError::Incompatible { .. })
    ));
}
