//! Criterion benchmarks: the non-Padé fit; the complex Schur eigenvalues of random matrices of
//! order 20, 40, 80, 160 (the sizes of the SciPy comparison, `scripts/bench_scipy.py`) and of
//! quadratics; the 50-point BAH non-Padé sweep (the seed's windows at V_ref = 394 m/s); the
//! live drag through the session; p-k on BAH; a 40-mode Goland wing with full windows; p-k on
//! 20 near-repeated modes; the default method against p-k on every sample and the 40-mode wing.
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use flutterlab::eigen::Quadratic;
use flutterlab::fit::{self, NonPadeOptions};
use flutterlab::flutter::{self, Method, Settings, Structure, System, Windows};
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;
use std::collections::HashMap;
use std::hint::black_box;

fn bah() -> flutterlab::Model {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/bah_plane");
    let mut files = HashMap::new();
    for f in ["bah_plane_qhh.bdf", "bah_plane_qhh.op4", "bah_plane_qhh.f06", "aero_bah.inc", "structure_bah.inc", "interface_bah.inc"] {
        files.insert(f.to_string(), std::fs::read_to_string(format!("{dir}/{f}")).unwrap());
    }
    flutterlab::nastran::import(Some("bah_plane_qhh.bdf"), "bah_plane_qhh.op4", Some("bah_plane_qhh.f06"), &files, &Default::default()).unwrap()
}

fn quad(n: usize) -> Quadratic {
    let mut s = 0x2545F4914F6CDD1Du64;
    let mut r = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut m = DMatrix::from_fn(n, n, |_, _| C64::new(0.02 * r(), 0.02 * r()));
    let mut k = DMatrix::from_fn(n, n, |_, _| C64::new(20.0 * r(), 20.0 * r()));
    for i in 0..n {
        m[(i, i)] += C64::new(1.0, 0.0);
        let w = 10.0 + 300.0 * i as f64 / n as f64;
        k[(i, i)] += C64::new(w * w, 0.0);
    }
    let b = DMatrix::from_fn(n, n, |_, _| C64::new(r(), r()));
    Quadratic { m, b, k }
}

fn random_complex(n: usize) -> DMatrix<C64> {
    let mut s = 0x9E3779B97F4A7C15u64 ^ n as u64;
    let mut r = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    DMatrix::from_fn(n, n, |_, _| C64::new(r(), r()))
}

/// Ten copies of the typical section with frequencies 1e-3 apart and aerodynamic coupling 1e-3
/// between copies: 20 near-repeated modes, the hard case of p-k's root following.
fn near_repeated() -> flutterlab::Model {
    let t = flutterlab::examples::typical::typical_section();
    let c = 10;
    let n = 2 * c;
    let mut m = t.clone();
    m.name = "near-repeated-20".into();
    m.modes = (0..c).flat_map(|i| t.modes.iter().map(move |md| { let mut md = md.clone(); md.name = format!("{} {i}", md.name); md })).collect();
    m.mass = DMatrix::zeros(n, n);
    m.stiffness = DMatrix::zeros(n, n);
    m.damping = DMatrix::zeros(n, n);
    for i in 0..c {
        let sc = (1.0 + 1e-3 * i as f64).powi(2);
        for a in 0..2 {
            for b in 0..2 {
                m.mass[(2 * i + a, 2 * i + b)] = t.mass[(a, b)];
                m.stiffness[(2 * i + a, 2 * i + b)] = t.stiffness[(a, b)] * sc;
            }
        }
    }
    for (blk, tb) in m.aero.iter_mut().zip(&t.aero) {
        blk.q = tb.q.iter().map(|q| DMatrix::from_fn(n, n, |r, s| q[(r % 2, s % 2)] * if r / 2 == s / 2 { 1.0 } else { 1e-3 })).collect();
    }
    m
}

fn benches(c: &mut Criterion) {
    let model = bah();
    let block = &model.aero[1];
    let w = flutter::seed_windows(&model, block, 394.0);
    let opts = NonPadeOptions { windows: w.clone(), real_coefficients: false, zero_c0: vec![] };
    c.bench_function("fit/nonpade_bah_10_rows", |b| b.iter(|| fit::nonpade(black_box(&model), block, &opts).unwrap()));
    let mut f = fit::nonpade(&model, block, &opts).unwrap();
    c.bench_function("fit/nonpade_refit_one_row", |b| b.iter(|| f.refit_row(&model, block, 3, (0.05, 0.5)).unwrap()));
    let mut g = c.benchmark_group("eigen/schur_eigenvalues");
    for n in [20usize, 40, 80, 160] {
        let a = random_complex(n);
        if n >= 80 {
            g.sample_size(20);
        }
        g.bench_with_input(BenchmarkId::from_parameter(n), &a, |b, a| b.iter(|| flutterlab::eigen::schur::eigenvalues(a.clone()).unwrap()));
    }
    g.finish();
    let mut g = c.benchmark_group("eigen/quadratic_eigenvalues");
    for n in [10usize, 20, 40] {
        let q = quad(n);
        g.bench_with_input(BenchmarkId::from_parameter(n), &q, |b, q| b.iter(|| q.eigenvalues().unwrap()));
    }
    g.finish();
    let mut g = c.benchmark_group("eigen/quadratic_eigenpairs");
    for n in [10usize, 20, 40] {
        let q = quad(n);
        g.bench_with_input(BenchmarkId::from_parameter(n), &q, |b, q| b.iter(|| q.eigenpairs().unwrap()));
    }
    g.finish();
    let mut s = Settings::defaults(&model);
    s.mach = Some(0.2);
    s.method = Method::NonPade;
    s.windows = Windows::Given(w.clone());
    s.sweep.points = 50;
    let st = Structure::new(&model);
    let sys = System::NonPade { fit: fit::nonpade(&model, block, &opts).unwrap() };
    let mut g = c.benchmark_group("sweep");
    g.sample_size(20);
    g.bench_function("bah_nonpade_50_points_with_refinement", |b| b.iter(|| flutter::run_sweep(&model, block, &st, &sys, &s, w.clone(), 1).unwrap()));
    let mut spk = s.clone();
    spk.method = Method::PK;
    g.sample_size(10);
    g.bench_function("bah_pk_50_points_with_refinement", |b| b.iter(|| flutter::analyze(&model, &spk).unwrap()));
    // a 40-mode Goland wing (80 beam elements), full windows, 50 points (segments on every core)
    let gl = flutterlab::examples::goland::Goland { modes: 40, elements: 80, ..Default::default() }.model().unwrap();
    let mut sg = Settings::defaults(&gl);
    sg.windows = Windows::Full;
    sg.sweep.points = 50;
    g.bench_function("goland_40_modes_full_windows_50_points", |b| b.iter(|| flutter::analyze(&gl, &sg).unwrap()));
    let nr = near_repeated();
    let mut snr = Settings::defaults(&nr);
    snr.method = Method::PK;
    g.bench_function("pk_near_repeated_20_modes", |b| b.iter(|| flutter::analyze(&nr, &snr).unwrap()));
    g.finish();
    // the default against p-k, as `flutterlab analyze DATA.json` and `--method pk` run them: each
    // sample of the page and the 40-mode Goland wing (the 100-mode models are timed whole process
    // by scripts/bench.mjs: one p-k analysis there takes seconds)
    let mut g = c.benchmark_group("default_vs_pk");
    g.sample_size(10);
    let mut cases: Vec<(String, flutterlab::Model)> = ["bah-plane", "goland", "typical-section", "typical-section-3dof", "typical-section-flap"]
        .iter()
        .map(|name| {
            let file = format!("{}/www/data/{name}.json", env!("CARGO_MANIFEST_DIR"));
            (name.to_string(), flutterlab::Model::from_json_str(&std::fs::read_to_string(&file).unwrap(), Some(&file)).unwrap())
        })
        .collect();
    cases.push(("goland-40-modes".into(), gl.clone()));
    for (name, m) in &cases {
        let sd = Settings::defaults(m);
        let mut sp = sd.clone();
        sp.method = Method::PK;
        g.bench_function(BenchmarkId::new(name.as_str(), "default"), |b| b.iter(|| flutter::analyze(m, &sd).unwrap()));
        g.bench_function(BenchmarkId::new(name.as_str(), "pk"), |b| b.iter(|| flutter::analyze(m, &sp).unwrap()));
    }
    g.finish();
    // the live drag without the page: the session moves the flutter mode's k_max between two
    // tabular k and analyzes (refit of the row, the sweep continued from the previous frame,
    // tracking, crossings, divergence)
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/www/data/bah-plane.json")).unwrap();
    let mut ses = flutterlab::session::Session::new(flutterlab::Model::from_json_str(&text, Some("bah-plane.json")).unwrap()).unwrap();
    let row = ses.analyze().unwrap().flutter_point().map(|f| f.mode).unwrap_or(2);
    let lo = ses.windows[row].0;
    let mut i = 0usize;
    let mut g = c.benchmark_group("session");
    g.bench_function("bah_drag_one_window_50_points", |b| {
        b.iter(|| {
            i += 1;
            ses.set_window(row, (lo, if i % 2 == 0 { 0.5 } else { 1.0 })).unwrap();
            ses.analyze().unwrap()
        })
    });
    // a mouse drag as the page sends it: k_max walks across the tabular k one per frame, up to
    // k = 7 and back
    let k = ses.model.aero[ses.block_index().unwrap()].k.clone();
    let walk: Vec<f64> = (3..12).chain((3..12).rev()).map(|h| k[h.min(k.len() - 1)]).collect();
    g.bench_function("bah_mouse_drag_walk_50_points", |b| {
        b.iter(|| {
            i += 1;
            ses.set_window(row, (lo, walk[i % walk.len()])).unwrap();
            ses.analyze().unwrap()
        })
    });
    g.finish();
}

criterion_group!(core, benches);
criterion_main!(core);
