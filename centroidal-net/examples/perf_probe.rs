//! Temporary timing probe (removed before commit).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use std::hint::black_box;
use std::time::Instant;

use centroidal_dynamics::{
    CentroidalState, CentroidalTarget, ContactPhase, ContactPlan, EffectorContacts,
    KinematicsStatus, KinematicsStep, MotionPattern, MotionPatterns, PatternFrame,
};
use centroidal_net::{
    CentroidalNet, Dataset, FeatureEncoder, FeatureLayout, LearnedPlanner, Mlp, MlpConfig,
    Standardization, TrainConfig, train,
};
use nalgebra::Vector3;

struct Hold;
#[derive(Debug)]
struct Never;
impl std::fmt::Display for Never {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("never")
    }
}
impl std::error::Error for Never {}
impl KinematicsStep for Hold {
    type Error = Never;
    fn nq(&self) -> usize {
        19
    }
    fn nv(&self) -> usize {
        18
    }
    fn step(
        &mut self,
        t: &CentroidalTarget,
        q: &mut [f64],
        _v: &mut [f64],
    ) -> Result<KinematicsStatus, Never> {
        q[..3].copy_from_slice(t.com.as_slice());
        Ok(KinematicsStatus::Tracked)
    }
}

fn setup() -> Option<(LearnedPlanner, Vec<f64>, Vec<f64>, CentroidalState)> {
    let l = FeatureLayout::solo12();
    let feet = [(0.2, 0.15), (0.2, -0.15), (-0.2, 0.15), (-0.2, -0.15)];
    let effs = feet
        .iter()
        .enumerate()
        .map(|(e, &(x, y))| {
            let lift = 0.3 + 0.2 * e as f64;
            let p = Vector3::new(x, y, 0.0);
            let phases = vec![
                ContactPhase::flat(0.0, lift, p, 0.7).ok()?,
                ContactPhase::flat(lift + 0.15, 100.0, p + Vector3::new(0.05, 0.0, 0.0), 0.7)
                    .ok()?,
            ];
            EffectorContacts::new(format!("foot{e}"), phases).ok()
        })
        .collect::<Option<Vec<_>>>()?;
    let plan = ContactPlan::new(effs).ok()?;
    let frame = PatternFrame::from_yaw(Vector3::new(0.3, -0.2, 0.0), 0.4).ok()?;
    let patterns =
        MotionPatterns::new(vec![MotionPattern::new(0.0, 100.0, frame, true).ok()?]).ok()?;
    let steps = 20_000;
    let enc = FeatureEncoder::new(l, &plan, &patterns, 0.0, 0.01, steps).ok()?;
    let mlp = Mlp::<f32>::new(&MlpConfig::paper(l.width()), 0).ok()?;
    let mut onorm = Standardization::identity(15);
    onorm.mean[2] = 0.235;
    onorm.std.iter_mut().for_each(|s| *s = 0.01);
    let net = CentroidalNet::new(mlp, Standardization::identity(l.width()), onorm).ok()?;
    let planner = LearnedPlanner::new(net, enc).ok()?;
    let mut q = vec![0.0; 19];
    q[2] = 0.235;
    q[6] = 1.0;
    let v = vec![0.0; 18];
    Some((
        planner,
        q,
        v,
        CentroidalState::at_rest(Vector3::new(0.0, 0.0, 0.235)),
    ))
}

use faer::traits::pulp::{Simd, WithSimd};
struct Packed<'a> {
    w: &'a [f32],
    x: &'a [f32],
    y: &'a mut [f32],
    stride: usize,
    packed: bool,
}
impl WithSimd for Packed<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let (xs, _) = S::as_simd_f32s(self.x);
        let m = xs.len();
        let out = self.y.len();
        for p in 0..out / 8 {
            let mut acc = [simd.splat_f32s(0.0); 8];
            if self.packed {
                let (pw, _) =
                    S::as_simd_f32s(&self.w[p * 8 * self.stride..(p + 1) * 8 * self.stride]);
                for (i, &v) in xs.iter().enumerate() {
                    let c = &pw[i * 8..i * 8 + 8];
                    for k in 0..8 {
                        acc[k] = simd.mul_add_e_f32s(c[k], v, acc[k]);
                    }
                }
            } else {
                let rows: [&[S::f32s]; 8] = std::array::from_fn(|k| {
                    let r = p * 8 + k;
                    &S::as_simd_f32s(&self.w[r * self.stride..(r + 1) * self.stride]).0[..m]
                });
                for (i, &v) in xs.iter().enumerate() {
                    for k in 0..8 {
                        acc[k] = simd.mul_add_e_f32s(rows[k][i], v, acc[k]);
                    }
                }
            }
            for k in 0..8 {
                self.y[p * 8 + k] = simd.reduce_sum_f32s(acc[k]);
            }
        }
    }
}

struct Stream<'a> {
    w: &'a [f32],
}
impl WithSimd for Stream<'_> {
    type Output = f32;
    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> f32 {
        let (ws, _) = S::as_simd_f32s(self.w);
        let mut acc = [simd.splat_f32s(0.0); 8];
        for c in ws.chunks_exact(8) {
            for k in 0..8 {
                acc[k] = simd.add_f32s(acc[k], c[k]);
            }
        }
        acc.iter().map(|&a| simd.reduce_sum_f32s(a)).sum()
    }
}

fn min_time(reps: usize, inner: usize, mut f: impl FnMut()) -> f64 {
    let reps = std::env::var("REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(reps);
    let mut best = f64::INFINITY;
    for _ in 0..reps {
        let t = Instant::now();
        for _ in 0..inner {
            f();
        }
        best = best.min(t.elapsed().as_secs_f64() / inner as f64);
    }
    best
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map(String::as_str).unwrap_or("mlp");
    let iters: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let d = FeatureLayout::solo12().width();
    match mode {
        "mlp" => {
            let mlp = Mlp::<f32>::new(&MlpConfig::paper(d), 0).unwrap();
            let x: Vec<f32> = (0..d).map(|i| ((i as f32) * 0.37).sin()).collect();
            let mut y = vec![0.0f32; 15];
            let mut ws = mlp.workspace();
            let t = min_time(50, iters, || {
                mlp.forward_one(&mut ws, black_box(&x), &mut y).unwrap();
                black_box(&y);
            });
            println!("mlp forward_one: {:.3} us  y0 {}", t * 1e6, y[0]);
        }
        "dense" => {
            let n: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(d);
            let out: usize = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(32);
            let w: Vec<f32> = (0..n * out).map(|i| ((i as f32) * 0.01).sin()).collect();
            let b = vec![0.1f32; out];
            let x: Vec<f32> = (0..n).map(|i| ((i as f32) * 0.37).sin()).collect();
            let mut y = vec![0.0f32; out];
            let arch = faer::traits::pulp::Arch::new();
            let t = min_time(50, iters, || {
                <f32 as centroidal_net::Scalar>::dense(arch, &w, &b, black_box(&x), &mut y)
                    .unwrap();
                black_box(&y);
            });
            println!(
                "dense {out}x{n}: {:.3} us = {:.1} B/cycle at 2.1 GHz",
                t * 1e6,
                (n * out * 4) as f64 / (t * 2.1e9)
            );
        }
        "packed" => {
            let n: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(d);
            let out: usize = 32;
            let stride = n.div_ceil(16) * 16;
            let mut wv: Vec<f32> = (0..stride * out + 16)
                .map(|i| ((i as f32) * 0.01).sin())
                .collect();
            let off = (64 - (wv.as_ptr() as usize % 64)) % 64 / 4;
            let mut xv: Vec<f32> = (0..stride + 16)
                .map(|i| ((i as f32) * 0.37).sin())
                .collect();
            let xoff = (64 - (xv.as_ptr() as usize % 64)) % 64 / 4;
            let mut y = vec![0.0f32; out];
            let arch = faer::traits::pulp::Arch::new();
            let w = &mut wv[off..off + stride * out];
            let x = &mut xv[xoff..xoff + stride];
            for packed in [false, true] {
                let t = min_time(50, iters, || {
                    arch.dispatch(Packed {
                        w,
                        x: black_box(x),
                        y: &mut y,
                        stride,
                        packed,
                    });
                    black_box(&y);
                });
                println!(
                    "aligned stride {stride} packed {packed}: {:.3} us = {:.1} B/cycle at 2.1 GHz",
                    t * 1e6,
                    (stride * out * 4) as f64 / (t * 2.1e9)
                );
            }
            // misaligned base
            let w = &mut wv[off + 1..off + 1 + stride * out];
            let t = min_time(50, iters, || {
                arch.dispatch(Packed {
                    w,
                    x: black_box(x),
                    y: &mut y,
                    stride,
                    packed: false,
                });
                black_box(&y);
            });
            println!("misaligned base stride {stride}: {:.3} us", t * 1e6);
        }
        "stream" => {
            let kb: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(343);
            let w: Vec<f32> = (0..kb * 256).map(|i| ((i as f32) * 0.01).sin()).collect();
            let arch = faer::traits::pulp::Arch::new();
            let mut r = 0.0;
            let t = min_time(50, iters, || {
                let wr: &[f32] = black_box(&w[..]);
                r += black_box(arch.dispatch(Stream { w: wr }));
            });
            println!(
                "stream {kb} kB: {:.3} us = {:.1} B/ns",
                t * 1e6,
                (kb * 1024) as f64 / (t * 1e9)
            );
        }
        "rng" => {
            use rand::{Rng, RngExt, SeedableRng};
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
            let mut buf = vec![0u32; 1 << 18];
            let t = min_time(20, iters, || {
                rng.fill(&mut buf[..]);
                black_box(&buf);
            });
            println!("chacha8 fill u32: {:.3} ns/u32", t * 1e9 / buf.len() as f64);
            let mut fb = vec![0f64; 1 << 16];
            let t = min_time(20, iters / 10 + 1, || {
                for f in fb.iter_mut() {
                    *f = rng.sample(rand_distr::StandardNormal);
                }
                black_box(&fb);
            });
            println!(
                "StandardNormal f64: {:.3} ns/sample",
                t * 1e9 / fb.len() as f64
            );
            let t = min_time(20, iters / 10 + 1, || {
                for f in fb.iter_mut() {
                    *f = f64::from(rng.next_u32());
                }
                black_box(&fb);
            });
            println!("next_u32: {:.3} ns/sample", t * 1e9 / fb.len() as f64);
        }
        "gather" => {
            use rand::{SeedableRng, seq::SliceRandom};
            let n = 20_000;
            let data: Vec<f32> = (0..n * d).map(|i| (i % 1000) as f32).collect();
            let mut order: Vec<usize> = (0..n).collect();
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
            let m = vec![0.5f32; d];
            let iv = vec![2.0f32; d];
            let mut xb = vec![0.0f32; 256 * d];
            for mode in 0..3 {
                let t = min_time(5, 1, || {
                    order.shuffle(&mut rng);
                    for rows in order.chunks(256) {
                        match mode {
                            0 => {
                                for (j, &r) in rows.iter().enumerate() {
                                    for (((x, &s), &m), &iv) in xb[j * d..(j + 1) * d]
                                        .iter_mut()
                                        .zip(&data[r * d..(r + 1) * d])
                                        .zip(&m)
                                        .zip(&iv)
                                    {
                                        *x = (s - m) * iv;
                                    }
                                }
                            }
                            1 => {
                                for (xs, rs) in xb.chunks_exact_mut(4 * d).zip(rows.chunks_exact(4))
                                {
                                    let (x01, x23) = xs.split_at_mut(2 * d);
                                    let (x0, x1) = x01.split_at_mut(d);
                                    let (x2, x3) = x23.split_at_mut(d);
                                    let s0 = &data[rs[0] * d..(rs[0] + 1) * d];
                                    let s1 = &data[rs[1] * d..(rs[1] + 1) * d];
                                    let s2 = &data[rs[2] * d..(rs[2] + 1) * d];
                                    let s3 = &data[rs[3] * d..(rs[3] + 1) * d];
                                    for i in 0..d {
                                        x0[i] = (s0[i] - m[i]) * iv[i];
                                        x1[i] = (s1[i] - m[i]) * iv[i];
                                        x2[i] = (s2[i] - m[i]) * iv[i];
                                        x3[i] = (s3[i] - m[i]) * iv[i];
                                    }
                                }
                            }
                            _ => {
                                // touch the next row's lines first, then standardize the current row
                                let mut acc = 0.0f32;
                                for (j, &r) in rows.iter().enumerate() {
                                    if let Some(&nr) = rows.get(j + 1) {
                                        for c in (0..d).step_by(16) {
                                            acc += data[nr * d + c];
                                        }
                                    }
                                    for (((x, &s), &m), &iv) in xb[j * d..(j + 1) * d]
                                        .iter_mut()
                                        .zip(&data[r * d..(r + 1) * d])
                                        .zip(&m)
                                        .zip(&iv)
                                    {
                                        *x = (s - m) * iv;
                                    }
                                }
                                black_box(acc);
                            }
                        }
                        black_box(&xb);
                    }
                });
                println!(
                    "gather mode {mode}: {:.2} ms per epoch of {n} rows = {:.2} GB/s",
                    t * 1e3,
                    (n * d * 4) as f64 / t / 1e9
                );
            }
        }
        "gemm" => {
            use faer::linalg::matmul::matmul;
            use faer::{Accum, MatMut, MatRef, Par};
            let nb = 256;
            let shapes: [(&str, usize, usize, usize, bool, bool); 8] = [
                // name, m, n, k, lhs transposed view, rhs transposed view
                ("fwd1 Z=W1 X", 32, nb, d, true, false),
                ("bwd1 dW1t=X dZt", d, 32, nb, false, true),
                ("fwd2", 128, nb, 32, true, false),
                ("bwd2 dW", 32, 128, nb, false, true),
                ("bwd2 dA", 32, nb, 128, false, false),
                ("fwd3", 128, nb, 128, true, false),
                ("bwd3 dW", 128, 128, nb, false, true),
                ("bwd3 dA", 128, nb, 128, false, false),
            ];
            for (name, m, n, k, lt, rt) in shapes {
                let a: Vec<f32> = (0..m * k).map(|i| ((i % 97) as f32) * 0.01).collect();
                let b: Vec<f32> = (0..k * n).map(|i| ((i % 89) as f32) * 0.01).collect();
                let mut c = vec![0.0f32; m * n];
                let t = min_time(20, iters, || {
                    let lhs = if lt {
                        MatRef::from_column_major_slice(&a, k, m).transpose()
                    } else {
                        MatRef::from_column_major_slice(&a, m, k)
                    };
                    let rhs = if rt {
                        MatRef::from_column_major_slice(&b, n, k).transpose()
                    } else {
                        MatRef::from_column_major_slice(&b, k, n)
                    };
                    matmul(
                        MatMut::from_column_major_slice_mut(&mut c, m, n),
                        Accum::Replace,
                        lhs,
                        rhs,
                        1.0f32,
                        Par::Seq,
                    );
                    black_box(&c);
                });
                println!(
                    "{name:18} {m}x{n}x{k}: {:.1} us, {:.1} GFLOP/s",
                    t * 1e6,
                    2.0 * (m * n * k) as f64 / t / 1e9
                );
            }
        }
        "train" => {
            let n: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(20_000);
            let data = Dataset::synthetic(n, d, 15, 4, 1).unwrap();
            let cfg = TrainConfig {
                show_progress: false,
                epochs: iters,
                ..TrainConfig::default()
            };
            let t = Instant::now();
            let o = train::<f32>(&data, &MlpConfig::paper(d), &cfg).unwrap();
            let el = t.elapsed();
            let bits: u64 = o
                .net
                .mlp()
                .params()
                .iter()
                .fold(0u64, |h, p| h.rotate_left(5) ^ u64::from(p.to_bits()));
            println!(
                "train {iters} epochs x {n}: {el:.3?}, final val {:?}, hash {bits:016x}",
                o.history.last().map(|e| e.validation)
            );
        }
        "planner" => {
            let (mut planner, q, v, s) = setup().unwrap();
            planner.reset(&q, &v, &s).unwrap();
            let mut kin = Hold;
            for _ in 0..40 {
                planner.step(&mut kin).unwrap();
            }
            let t = min_time(50, iters, || {
                black_box(planner.predict().map(|p| p[0]).unwrap());
            });
            let p = *planner.predict().unwrap();
            println!("planner predict: {:.3} us  p {:?}", t * 1e6, &p[..3]);
        }
        "net" => {
            let net = Mlp::<f32>::new(&MlpConfig::paper(d), 0).unwrap();
            let net = CentroidalNet::new(
                net,
                Standardization::identity(d),
                Standardization::identity(15),
            )
            .unwrap();
            let mut ws = net.workspace();
            let x: Vec<f64> = (0..d).map(|i| ((i as f64) * 0.37).sin()).collect();
            let mut y = [0.0; 15];
            let t = min_time(50, iters, || {
                net.predict(&mut ws, black_box(&x), &mut y).unwrap();
                black_box(&y);
            });
            println!("net predict: {:.3} us", t * 1e6);
        }
        "encode" => {
            let (planner, q, v, _) = setup().unwrap();
            let mut f = vec![0.0; d];
            let enc = planner.encoder().clone();
            let t = min_time(50, iters, || {
                enc.encode(40, |_| (&q[..], &v[..]), black_box(&mut f))
                    .unwrap();
            });
            println!("encode: {:.3} us", t * 1e6);
        }
        "steps" => {
            let (planner, q, v, s) = setup().unwrap();
            let mut kin = Hold;
            let mut tot = 0.0;
            let t = min_time(5, 1, || {
                let mut p = planner.clone();
                p.reset(&q, &v, &s).unwrap();
                for _ in 0..iters {
                    p.step(&mut kin).unwrap();
                }
                tot += p.state().0[0];
            });
            println!("{iters} steps: {:.3} us/step", t * 1e6 / iters as f64);
        }
        _ => panic!("mode"),
    }
}
