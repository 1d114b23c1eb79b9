//! Hostile input: every malformed file, out-of-range value and overflowing network gives a
//! typed error, never an abort, a NaN returned as `Ok`, or a silent reinterpretation; and the
//! weights file of a network is a function of the network alone.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test/bench code

use std::collections::HashMap;

use centroidal_net::{
    CentroidalNet, Dataset, FeatureEncoder, FeatureLayout, LearnedPlanner, MAX_NPY_HEADER_BYTES,
    MAX_NPY_HEADER_NESTING, MAX_PARAMS, MAX_WEIGHTS_FILE_BYTES, Mlp, MlpConfig, NetError,
    Standardization, TrainConfig, parse_npy, train,
};
use nalgebra::Isometry3;
use safetensors::tensor::{SafeTensors, TensorView};

use crate::common::{DummyKinematics, initial_state, untrained_net, walk};

/// The paper's network for Solo12 (1977 inputs), as a weights file of about 377 KB.
fn paper_file() -> Vec<u8> {
    untrained_net::<f32>(3).to_safetensors_bytes().unwrap()
}

/// `bytes` with the metadata entry `architecture` replaced (tensors unchanged).
fn with_architecture(bytes: &[u8], architecture: &str) -> Vec<u8> {
    let (_, header) = SafeTensors::read_metadata(bytes).unwrap();
    let mut meta: HashMap<String, String> = header.metadata().clone().unwrap();
    meta.insert("architecture".into(), architecture.into());
    let st = SafeTensors::deserialize(bytes).unwrap();
    let views: Vec<(String, TensorView)> = st.tensors();
    safetensors::tensor::serialize(views, Some(meta)).unwrap()
}

fn paper_architecture(input_dim: u64) -> String {
    format!(
        r#"{{"input_dim":{input_dim},"layers":[{{"width":32,"activation":"softsign"}},{{"width":128,"activation":"softsign"}},{{"width":128,"activation":"relu"}},{{"width":15,"activation":"linear"}}]}}"#
    )
}

#[test]
fn weights_declaring_more_than_their_tensors_are_rejected_before_allocating() {
    let good = paper_file();
    println!("paper network weights file: {} bytes", good.len());
    assert!((370_000..390_000).contains(&good.len()));
    let load = |b: &[u8]| CentroidalNet::<f32>::from_safetensors_bytes(b);
    assert!(load(&good).is_ok());

    // input_dim 1e12: 3.2e13 parameters, over MAX_PARAMS (a reader that believed it would
    // reserve 128 TB).
    let err = load(&with_architecture(
        &good,
        &paper_architecture(1_000_000_000_000),
    ))
    .unwrap_err();
    println!("input_dim 1e12: {err}");
    assert!(
        matches!(&err, NetError::InvalidMetadata { key: "architecture", reason } if reason.contains("MAX_PARAMS")),
        "{err:?}"
    );
    // input_dim 100 000: 3.2 M parameters, within MAX_PARAMS but 12.8 MB, more than the file.
    let err = load(&with_architecture(&good, &paper_architecture(100_000))).unwrap_err();
    println!("input_dim 1e5: {err}");
    assert!(
        matches!(&err, NetError::InvalidMetadata { key: "architecture", reason } if reason.contains("more than the file's")),
        "{err:?}"
    );
    // input_dim 1978: fits the file's size, but not the first layer's shape.
    let err = load(&with_architecture(&good, &paper_architecture(1978))).unwrap_err();
    println!("input_dim 1978: {err}");
    assert!(
        matches!(&err, NetError::ShapeMismatch { name, found, expected }
            if name == "layers.0.weight" && found == &[32, 1977] && expected == &[32, 1978]),
        "{err:?}"
    );
    // The same limit for a network built in memory.
    let huge = MlpConfig::paper(1_000_000_000_000);
    assert!(huge.num_params() > MAX_PARAMS);
    assert!(matches!(
        Mlp::<f32>::new(&huge, 0),
        Err(NetError::OutOfRange { .. })
    ));
    // A parameter count that overflows usize saturates instead of wrapping.
    let mut overflowing = MlpConfig::paper(usize::MAX / 2);
    overflowing.layers[0].width = usize::MAX / 2;
    assert_eq!(overflowing.num_params(), usize::MAX);
    assert!(matches!(
        overflowing.validate(),
        Err(NetError::OutOfRange { .. })
    ));
}

#[test]
fn weights_files_over_the_size_limit_are_rejected_unread() {
    let dir = std::env::temp_dir().join(format!("cn-hostile-big-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("big.safetensors");
    // A sparse file: its length is over the limit, its blocks are never written.
    let file = std::fs::File::create(&path).unwrap();
    file.set_len(MAX_WEIGHTS_FILE_BYTES + 1).unwrap();
    drop(file);
    let err = CentroidalNet::<f32>::load(&path).unwrap_err();
    println!("{err}");
    assert!(
        matches!(&err, NetError::OutOfRange { value, .. } if *value == (MAX_WEIGHTS_FILE_BYTES + 1) as f64),
        "{err:?}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// The paper's network for Solo12 with every weight and bias ±1e30: finite, but its products
/// overflow `f32` (the ReLU layer's outputs reach ~1e32, times 1e30 in the last layer).
fn overflowing_net() -> CentroidalNet<f32> {
    let d = FeatureLayout::solo12().width();
    let config = MlpConfig::paper(d);
    let params: Vec<f32> = (0..config.num_params())
        .map(|i| if i % 3 == 0 { -1e30 } else { 1e30 })
        .collect();
    let mlp = Mlp::from_params(&config, params).unwrap();
    CentroidalNet::new(
        mlp,
        Standardization::identity(d),
        Standardization::identity(15),
    )
    .unwrap()
}

fn is_network_output(e: &NetError) -> bool {
    matches!(e, NetError::NonFinite { what, .. } if what == "network output")
}

#[test]
fn finite_weights_whose_products_overflow_give_an_error_naming_the_output() {
    let net = overflowing_net();
    let x: Vec<f64> = (0..net.input_dim())
        .map(|i| (i as f64 * 0.37).sin())
        .collect();
    let mut ws = net.workspace();
    let mut y = [0.0; 15];
    let err = net.predict(&mut ws, &x, &mut y).unwrap_err();
    println!("predict: {err}");
    assert!(is_network_output(&err), "{err:?}");
    let err = net
        .predict_batch(&[x.clone(), x.clone()].concat(), 2)
        .unwrap_err();
    assert!(is_network_output(&err), "{err:?}");
    let xf: Vec<f32> = x.iter().map(|&v| v as f32).collect();
    let mut mws = net.mlp().workspace();
    let mut yf = [0.0f32; 15];
    let err = net.mlp().forward_one(&mut mws, &xf, &mut yf).unwrap_err();
    assert!(is_network_output(&err), "{err:?}");
    let err = net.mlp().forward_batch(&xf, 1).unwrap_err();
    assert!(is_network_output(&err), "{err:?}");

    // The learned planner stops at its first step with the network's error, before the
    // kinematics step sees a target.
    let world = Isometry3::identity();
    let (plan, patterns) = walk(&world);
    let enc =
        FeatureEncoder::new(FeatureLayout::solo12(), &plan, &patterns, 0.0, 0.01, 20).unwrap();
    let mut planner = LearnedPlanner::new(net, enc).unwrap();
    let (q0, v0, s0) = initial_state(&world);
    planner.reset(&q0, &v0, &s0).unwrap();
    let err = planner.step(&mut DummyKinematics { dt: 0.01 }).unwrap_err();
    println!("planner step: {err}");
    assert!(is_network_output(&err), "{err:?}");
    assert_eq!(planner.steps_taken(), 0);
}

fn small_training() -> (Dataset, MlpConfig, TrainConfig) {
    let data = Dataset::synthetic(300, 20, 15, 2, 1).unwrap();
    let config = TrainConfig {
        epochs: 2,
        batch_size: 64,
        noise: None,
        show_progress: false,
        ..TrainConfig::default()
    };
    (data, MlpConfig::paper(20), config)
}

#[test]
fn training_with_no_epochs_or_diverging_gives_typed_errors() {
    let (data, arch, config) = small_training();
    assert!(train::<f32>(&data, &arch, &config).is_ok());
    let err = train::<f32>(
        &data,
        &arch,
        &TrainConfig {
            epochs: 0,
            ..config.clone()
        },
    )
    .unwrap_err();
    println!("epochs 0: {err}");
    assert!(
        matches!(&err, NetError::OutOfRange { what, .. } if what == "epochs"),
        "{err:?}"
    );
    // A learning rate of 1e30: after the first update the outputs overflow f32.
    let err = train::<f32>(
        &data,
        &arch,
        &TrainConfig {
            learning_rate: 1e30,
            ..config
        },
    )
    .unwrap_err();
    println!("learning rate 1e30: {err}");
    assert!(
        matches!(&err, NetError::Diverged { what, epoch: 1, value } if what == "training loss" && !value.is_finite()),
        "{err:?}"
    );
}

#[test]
fn dataset_values_that_overflow_f32_are_rejected_by_push() {
    let mut data = Dataset::new(4, 2).unwrap();
    let err = data.push(&[0.0, 1.0, 2.0, 1e39], &[0.0, 0.0]).unwrap_err();
    println!("{err}");
    assert!(
        matches!(&err, NetError::OutOfRange { what, value, .. } if what.starts_with("input[3]") && *value == 1e39),
        "{err:?}"
    );
    let err = data.push(&[0.0; 4], &[-4e38, 0.0]).unwrap_err();
    assert!(
        matches!(&err, NetError::OutOfRange { what, .. } if what.starts_with("target[0]")),
        "{err:?}"
    );
    assert!(data.is_empty(), "a rejected sample is not stored");
    // The largest f32 is accepted, and the file written with it reads back.
    data.push(
        &[f64::from(f32::MAX), -f64::from(f32::MAX), 1e-50, 0.0],
        &[1.0, 2.0],
    )
    .unwrap();
    let dir = std::env::temp_dir().join(format!("cn-hostile-data-{}", std::process::id()));
    data.save_npy(&dir).unwrap();
    assert_eq!(Dataset::load_npy(&dir).unwrap(), data);
    std::fs::remove_dir_all(&dir).ok();
}

/// A `.npy` file of version `version` (1 or 2) with header `dict` and `data` bytes, the header
/// padded with spaces and a newline to a multiple of 64 bytes as numpy pads it.
fn npy(version: u8, dict: &str, data: &[u8]) -> Vec<u8> {
    let prefix = if version == 1 { 10 } else { 12 };
    let mut header = dict.to_string();
    while !(prefix + header.len() + 1).is_multiple_of(64) {
        header.push(' ');
    }
    header.push('\n');
    let mut out = b"\x93NUMPY".to_vec();
    out.extend([version, 0]);
    if version == 1 {
        out.extend((header.len() as u16).to_le_bytes());
    } else {
        out.extend((header.len() as u32).to_le_bytes());
    }
    out.extend(header.as_bytes());
    out.extend(data);
    out
}

fn dict(shape: &str) -> String {
    format!("{{'descr': '<f4', 'fortran_order': False, 'shape': {shape}, }}")
}

#[test]
fn npy_headers_are_checked_against_the_file_before_reading() {
    let values: Vec<u8> = [1.0f32, 2.0, 3.0, 4.0, 5.0, 6.0]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    // Well-formed files of versions 1 and 2 read.
    for version in [1, 2] {
        let (r, c, d) = parse_npy(&npy(version, &dict("(2, 3)"), &values), "good").unwrap();
        assert_eq!((r, c, d), (2, 3, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]));
    }
    let (r, c, d) = parse_npy(&npy(1, &dict("(0, 3)"), &[]), "empty").unwrap();
    assert_eq!((r, c, d.len()), (0, 3, 0));

    let case = |dict: &str, data: &[u8]| {
        let e = parse_npy(&npy(1, dict, data), "hostile").unwrap_err();
        println!("{:.80}: {e}", dict);
        e
    };
    // (2^33, 2^33): 2^66 elements, whose product wraps to 0 in u64.
    let e = case(&dict("(8589934592, 8589934592)"), &[]);
    assert!(matches!(e, NetError::Corrupt { .. }), "{e:?}");
    // A shape announcing more data than the file holds.
    let e = case(&dict("(2147483648, 4)"), &values);
    assert!(matches!(e, NetError::Truncated { .. }), "{e:?}");
    // Less data than the file holds.
    let e = case(&dict("(1, 3)"), &values);
    assert!(matches!(e, NetError::Corrupt { .. }), "{e:?}");
    // Axes that are not integers in [0, 2^64).
    for shape in [
        "(-1, 6)",
        "(18446744073709551616, 1)",
        "(2.0, 3)",
        "'(2, 3)'",
    ] {
        let e = case(&dict(shape), &values);
        assert!(matches!(e, NetError::Corrupt { .. }), "{e:?}");
    }
    // Not 2-D.
    let e = case(&dict("(1, 2, 3)"), &values);
    assert!(matches!(e, NetError::ShapeMismatch { ref found, .. } if found == &[1, 2, 3]));
    // Another dtype, Fortran order, a missing key, not a dict.
    let e = case(
        "{'descr': '>f4', 'fortran_order': False, 'shape': (2, 3), }",
        &values,
    );
    assert!(matches!(e, NetError::DtypeMismatch { ref found, .. } if found == ">f4"));
    let e = case(
        "{'descr': '<f4', 'fortran_order': True, 'shape': (2, 3), }",
        &values,
    );
    assert!(matches!(e, NetError::Corrupt { .. }), "{e:?}");
    let e = case("{'descr': '<f4', 'shape': (2, 3), }", &values);
    assert!(matches!(e, NetError::Corrupt { .. }), "{e:?}");
    let e = case("[1, 2, 3]", &values);
    assert!(matches!(e, NetError::Corrupt { .. }), "{e:?}");
    // A repeated key takes its last value, as in Python: here a shape that overflows.
    let e = case(
        "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), 'shape': (8589934592, 8589934592)}",
        &values,
    );
    assert!(matches!(e, NetError::Corrupt { .. }), "{e:?}");

    // A header length over the limit, announced by a 12-byte file (version 2, u32 length).
    let mut long = b"\x93NUMPY\x02\x00".to_vec();
    long.extend(u32::MAX.to_le_bytes());
    let e = parse_npy(&long, "long header").unwrap_err();
    assert!(
        matches!(e, NetError::Corrupt { ref reason } if reason.contains(&MAX_NPY_HEADER_BYTES.to_string())),
        "{e:?}"
    );
    // Deeply nested brackets: an error, not a stack overflow.
    let nested = format!("{}{}", "(".repeat(4000), ")".repeat(4000));
    let e = case(&nested, &[]);
    assert!(matches!(e, NetError::Corrupt { .. }), "{e:?}");
    // Cuts in the preamble.
    for cut in [0, 3, 7, 9] {
        let e = parse_npy(&npy(1, &dict("(2, 3)"), &values)[..cut], "cut").unwrap_err();
        assert!(
            matches!(e, NetError::Truncated { .. }),
            "cut at {cut}: {e:?}"
        );
    }
    let mut v9 = npy(1, &dict("(2, 3)"), &values);
    v9[6] = 9;
    assert!(matches!(
        parse_npy(&v9, "v9"),
        Err(NetError::Corrupt { .. })
    ));
}

#[test]
fn equal_networks_give_identical_weights_files() {
    let net = untrained_net::<f32>(7);
    let first = net.to_safetensors_bytes().unwrap();
    for _ in 0..8 {
        assert_eq!(net.to_safetensors_bytes().unwrap(), first);
    }
    assert_eq!(net.clone().to_safetensors_bytes().unwrap(), first);
    // The metadata keys appear in sorted order in the header.
    let n = u64::from_le_bytes(first[..8].try_into().unwrap()) as usize;
    let header = std::str::from_utf8(&first[8..8 + n]).unwrap();
    let keys = [
        "\"activations\":",
        "\"architecture\":",
        "\"dtype\":\"F32\"",
        "\"feature_layout_version\":",
        "\"format\":",
        "\"format_version\":",
    ];
    let at: Vec<usize> = keys.iter().map(|k| header.find(k).unwrap()).collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "{header}");
    assert!(
        header.starts_with("{\"__metadata__\":{\"activations\""),
        "{header}"
    );
    // The safetensors crate reads it and the network comes back.
    assert!(SafeTensors::deserialize(&first).is_ok());
    assert_eq!(
        CentroidalNet::<f32>::from_safetensors_bytes(&first).unwrap(),
        net
    );

    // Two trainings with one seed give the same file.
    let (data, arch, config) = small_training();
    let a = train::<f32>(&data, &arch, &config).unwrap();
    let b = train::<f32>(&data, &arch, &config).unwrap();
    assert_eq!(
        a.net.to_safetensors_bytes().unwrap(),
        b.net.to_safetensors_bytes().unwrap()
    );
}

/// Brackets nested deeper than `MAX_NPY_HEADER_NESTING` are a `Corrupt` error found by a scan
/// of the header, before the literal parser (which backtracks at every open bracket) sees it:
/// 100 unclosed `[` after `'descr':` (a fuzzed file) fail at once.
#[test]
fn npy_headers_nested_deeper_than_the_limit_fail_before_parsing() {
    let values: Vec<u8> = [1.0f32, 2.0].iter().flat_map(|v| v.to_le_bytes()).collect();
    let too_deep = |e: &NetError| {
        matches!(e, NetError::Corrupt { reason }
            if reason.contains(&format!("more than {MAX_NPY_HEADER_NESTING} deep")))
    };
    let start = std::time::Instant::now();
    let fuzzed = format!("{{'descr':{}", "[".repeat(100));
    let e = parse_npy(&npy(1, &fuzzed, &values), "nested").unwrap_err();
    assert!(too_deep(&e), "{e:?}");
    for open in ["(", "[", "{"] {
        let deep = format!(
            "{{'descr': '<f4', 'shape': {}",
            open.repeat(MAX_NPY_HEADER_NESTING)
        );
        let e = parse_npy(&npy(1, &deep, &values), "deep").unwrap_err();
        assert!(too_deep(&e), "{open}: {e:?}");
    }
    // Brackets inside a string count too.
    let quoted = "{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2), 'x': '[[[['}";
    assert!(too_deep(
        &parse_npy(&npy(1, quoted, &values), "quoted").unwrap_err()
    ));
    assert!(start.elapsed().as_secs_f64() < 5.0, "{:?}", start.elapsed());
    // At the limit the header is parsed: a structured dtype of plain fields is a dtype
    // mismatch, and a plain header with a nested 1-tuple value still reads.
    let structured = "{'descr': [('a', '<f4')], 'fortran_order': False, 'shape': (1, 2), }";
    let e = parse_npy(&npy(1, structured, &values), "structured").unwrap_err();
    assert!(matches!(e, NetError::DtypeMismatch { .. }), "{e:?}");
    let at_limit = "{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2), 'x': ((1,),)}";
    let (r, c, d) = parse_npy(&npy(1, at_limit, &values), "at limit").unwrap();
    assert_eq!((r, c, d), (1, 2, vec![1.0, 2.0]));
}

#[test]
fn the_paper_shape_with_other_widths_keeps_its_activations_and_refuses_a_zero_width() {
    use centroidal_net::Activation;
    assert_eq!(
        MlpConfig::paper_with_widths(1977, MlpConfig::PAPER_WIDTHS),
        MlpConfig::paper(1977)
    );
    // The paper's network for Solo12 has 85 967 parameters.
    assert_eq!(MlpConfig::paper(1977).num_params(), 85_967);
    let wide = MlpConfig::paper_with_widths(1977, [128, 256, 64]);
    let shape: Vec<(usize, Activation)> = wide
        .layers
        .iter()
        .map(|l| (l.width, l.activation))
        .collect();
    assert_eq!(
        shape,
        [
            (128, Activation::Softsign),
            (256, Activation::Softsign),
            (64, Activation::Relu),
            (15, Activation::Linear)
        ]
    );
    let n = 1977 * 128 + 128 + 128 * 256 + 256 + 256 * 64 + 64 + 64 * 15 + 15;
    assert_eq!(wide.num_params(), n);
    assert!(Mlp::<f32>::new(&wide, 0).is_ok());
    let err = MlpConfig::paper_with_widths(1977, [32, 0, 128])
        .validate()
        .unwrap_err();
    println!("zero width: {err}");
    assert!(matches!(err, NetError::InvalidSetting { .. }), "{err:?}");
}
