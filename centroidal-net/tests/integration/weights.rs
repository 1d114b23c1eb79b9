//! Weights files: round trip, the Python-written fixture, and typed errors for truncated,
//! corrupt and mismatched files. Datasets: `.npy` round trip and typed errors.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test/bench code

use std::collections::HashMap;

use centroidal_net::{
    CentroidalNet, Dataset, FEATURE_LAYOUT_VERSION, Mlp, MlpConfig, NetError, Standardization,
    parse_npy,
};
use safetensors::tensor::{Dtype, SafeTensors, TensorView};

fn fixture(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

fn small_net() -> CentroidalNet {
    let mlp = Mlp::<f32>::new(&MlpConfig::paper(11), 5).unwrap();
    let inorm = Standardization {
        mean: (0..11).map(|i| i as f64 * 0.1).collect(),
        std: (0..11).map(|i| 1.0 + i as f64 * 0.05).collect(),
    };
    let onorm = Standardization {
        mean: (0..15).map(|i| -(i as f64)).collect(),
        std: vec![2.0; 15],
    };
    CentroidalNet::new(mlp, inorm, onorm).unwrap()
}

fn read_f64_npy(path: &std::path::Path) -> (Vec<u64>, Vec<f64>) {
    let bytes = std::fs::read(path).unwrap();
    let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
    let shape = npy.shape().to_vec();
    (shape, npy.into_vec::<f64>().unwrap())
}

#[test]
fn weights_round_trip_bit_for_bit() {
    let net = small_net();
    let dir = std::env::temp_dir().join(format!("cn-weights-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("w.safetensors");
    net.save(&path).unwrap();
    let back = CentroidalNet::<f32>::load(&path).unwrap();
    assert_eq!(net, back);
    assert_eq!(back.feature_layout_version(), FEATURE_LAYOUT_VERSION);
    // Metadata and tensor names as documented.
    let bytes = std::fs::read(&path).unwrap();
    let (_, meta) = SafeTensors::read_metadata(&bytes).unwrap();
    let m = meta.metadata().clone().unwrap();
    assert_eq!(m["format"], "centroidal-net");
    assert_eq!(m["activations"], "softsign,softsign,relu,linear");
    let st = SafeTensors::deserialize(&bytes).unwrap();
    assert_eq!(st.tensor("layers.0.weight").unwrap().shape(), &[32, 11]);
    assert_eq!(st.tensor("layers.3.bias").unwrap().shape(), &[15]);
    assert_eq!(st.tensor("input_std").unwrap().dtype(), Dtype::F64);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn python_written_weights_give_numpy_outputs_to_1e6() {
    let net = CentroidalNet::<f32>::load(fixture("python_weights.safetensors")).unwrap();
    let (xs, x) = read_f64_npy(&fixture("python_inputs.npy"));
    let (ys, y) = read_f64_npy(&fixture("python_outputs.npy"));
    let (n, d) = (xs[0] as usize, xs[1] as usize);
    assert_eq!(d, net.input_dim());
    assert_eq!(ys, vec![n as u64, 15]);
    let mut ws = net.workspace();
    let mut out = [0.0; 15];
    let mut worst: f64 = 0.0;
    for i in 0..n {
        net.predict(&mut ws, &x[i * d..(i + 1) * d], &mut out)
            .unwrap();
        for (a, b) in out.iter().zip(&y[i * 15..(i + 1) * 15]) {
            worst = worst.max((a - b).abs());
        }
    }
    let batch = net.predict_batch(&x, n).unwrap();
    for (a, b) in batch.iter().zip(&y) {
        worst = worst.max((a - b).abs());
    }
    println!("python fixture: worst |Rust − numpy| = {worst:.2e} over {n} samples");
    assert!(worst <= 1e-6, "worst error {worst}");
}

/// Rewrites a valid file with one tensor replaced and/or metadata edited.
fn rewrite(
    bytes: &[u8],
    edit_meta: impl Fn(&mut HashMap<String, String>),
    replace: Option<(&str, Dtype, Vec<usize>, Vec<u8>)>,
) -> Vec<u8> {
    let (_, meta) = SafeTensors::read_metadata(bytes).unwrap();
    let mut m = meta.metadata().clone().unwrap();
    edit_meta(&mut m);
    let st = SafeTensors::deserialize(bytes).unwrap();
    let mut views: Vec<(String, TensorView)> = Vec::new();
    for (name, view) in st.tensors() {
        match &replace {
            Some((r, dtype, shape, data)) if *r == name => {
                views.push((name, TensorView::new(*dtype, shape.clone(), data).unwrap()))
            }
            _ => views.push((name, view)),
        }
    }
    safetensors::tensor::serialize(views, Some(m)).unwrap()
}

#[test]
fn bad_weights_files_give_typed_errors() {
    let good = small_net().to_safetensors_bytes().unwrap();
    let load = |b: &[u8]| CentroidalNet::<f32>::from_safetensors_bytes(b);
    assert!(load(&good).is_ok());

    // Truncated: inside the length prefix, inside the header, inside the data.
    for cut in [3usize, 20, good.len() - 10] {
        match load(&good[..cut]) {
            Err(NetError::Truncated { .. }) | Err(NetError::Corrupt { .. }) => {}
            other => panic!("cut at {cut}: {other:?}"),
        }
    }
    assert!(matches!(load(&good[..5]), Err(NetError::Truncated { .. })));
    // Corrupt header JSON.
    let mut bad = good.clone();
    bad[8] = b'#';
    assert!(matches!(load(&bad), Err(NetError::Corrupt { .. })));
    // Not a safetensors file at all.
    assert!(matches!(
        load(b"hello world, this is not safetensors"),
        Err(NetError::Truncated { .. }) | Err(NetError::Corrupt { .. })
    ));

    // Wrong feature version.
    let v = rewrite(
        &good,
        |m| {
            m.insert("feature_layout_version".into(), "999".into());
        },
        None,
    );
    assert!(matches!(
        load(&v),
        Err(NetError::FeatureVersionMismatch { found: 999, .. })
    ));
    assert!(CentroidalNet::<f32>::from_safetensors_bytes_any_version(&v).is_ok());
    // Missing metadata.
    let v = rewrite(
        &good,
        |m| {
            m.remove("architecture");
        },
        None,
    );
    assert!(matches!(
        load(&v),
        Err(NetError::MissingMetadata {
            key: "architecture"
        })
    ));
    // Activations disagreeing with the architecture.
    let v = rewrite(
        &good,
        |m| {
            m.insert("activations".into(), "relu,relu,relu,linear".into());
        },
        None,
    );
    assert!(matches!(
        load(&v),
        Err(NetError::InvalidMetadata {
            key: "activations",
            ..
        })
    ));
    // Wrong shape.
    let v = rewrite(
        &good,
        |_| {},
        Some((
            "layers.1.weight",
            Dtype::F32,
            vec![32, 128],
            vec![0u8; 32 * 128 * 4],
        )),
    );
    assert!(
        matches!(load(&v), Err(NetError::ShapeMismatch { ref name, .. }) if name == "layers.1.weight")
    );
    // Wrong dtype of a tensor.
    let v = rewrite(
        &good,
        |_| {},
        Some(("layers.3.bias", Dtype::F64, vec![15], vec![0u8; 15 * 8])),
    );
    assert!(
        matches!(load(&v), Err(NetError::DtypeMismatch { ref name, .. }) if name == "layers.3.bias")
    );
    // Loading an f32 file as an f64 network.
    assert!(matches!(
        CentroidalNet::<f64>::from_safetensors_bytes(&good),
        Err(NetError::DtypeMismatch { .. })
    ));
    // NaN in a tensor.
    let v = rewrite(
        &good,
        |_| {},
        Some((
            "layers.3.bias",
            Dtype::F32,
            vec![15],
            f32::NAN.to_le_bytes().repeat(15),
        )),
    );
    assert!(matches!(load(&v), Err(NetError::NonFinite { .. })));
    // Missing tensor: architecture claims a fifth layer.
    let v = rewrite(
        &good,
        |m| {
            m.insert(
                "architecture".into(),
                r#"{"input_dim":11,"layers":[{"width":32,"activation":"softsign"},{"width":128,"activation":"softsign"},{"width":128,"activation":"relu"},{"width":15,"activation":"linear"},{"width":15,"activation":"linear"}]}"#.into(),
            );
            m.insert(
                "activations".into(),
                "softsign,softsign,relu,linear,linear".into(),
            );
        },
        None,
    );
    assert!(
        matches!(load(&v), Err(NetError::MissingTensor { ref name }) if name == "layers.4.weight")
    );
}

#[test]
fn datasets_round_trip_through_npy_and_bad_files_give_typed_errors() {
    let data = Dataset::synthetic(37, 9, 15, 3, 1).unwrap();
    let dir = std::env::temp_dir().join(format!("cn-data-{}", std::process::id()));
    data.save_npy(&dir).unwrap();
    let back = Dataset::load_npy(&dir).unwrap();
    assert_eq!(data, back);

    let bytes = std::fs::read(dir.join("inputs.npy")).unwrap();
    assert!(matches!(
        parse_npy(&bytes[..bytes.len() - 7], "cut"),
        Err(NetError::Truncated { .. })
    ));
    assert!(parse_npy(&bytes[..30], "cut header").is_err());
    assert!(matches!(
        parse_npy(b"definitely not npy", "junk"),
        Err(NetError::Corrupt { .. }) | Err(NetError::Truncated { .. })
    ));
    let f64_file = std::fs::read(fixture("python_inputs.npy")).unwrap();
    assert!(matches!(
        parse_npy(&f64_file, "f64"),
        Err(NetError::DtypeMismatch { .. })
    ));
    // Mismatched row counts between inputs and targets.
    let other = Dataset::synthetic(5, 9, 15, 3, 1).unwrap();
    let dir2 = dir.join("other");
    other.save_npy(&dir2).unwrap();
    std::fs::copy(dir2.join("targets.npy"), dir.join("targets.npy")).unwrap();
    assert!(matches!(
        Dataset::load_npy(&dir),
        Err(NetError::DimensionMismatch { actual: 5, .. })
    ));
    std::fs::remove_dir_all(&dir).ok();
}
