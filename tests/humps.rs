//! Humps (`"humps"` in the report): a root whose damping rises to within the margin of zero and
//! falls back. The detector is run on a real analysis (Goland, p-k) whose flutter root's damping
//! is replaced by a parabola g(V) = g_p - c (V - V_p)^2 with its peak between sweep points, where
//! the parabola through the highest point and its neighbours is exact: the hump's V and g are
//! the parabola's peak to round-off. Curves that cross zero, stay below the margin, or only
//! wiggle give none; the command line's --hump-margin takes effect.
use flutterlab::flutter::{self, Method};
use flutterlab::report::humps;
use num_complex::Complex64 as C64;

fn goland_pk() -> (flutterlab::Model, flutter::Analysis) {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/www/data/goland.json")).unwrap();
    let model = flutterlab::Model::from_json_str(&text, None).unwrap();
    let mut s = flutter::Settings::defaults(&model);
    s.method = Method::PK;
    let an = flutter::analyze(&model, &s).unwrap();
    (model, an)
}

/// The branch's damping set to g(V) at each of its sweep points (its frequencies kept).
fn with_damping(an: &mut flutter::Analysis, b: usize, g: impl Fn(f64) -> f64) {
    for j in 0..an.branches[b].roots.len() {
        let v = an.param_of(b, j);
        let w = an.branches[b].roots[j].p.im;
        an.branches[b].roots[j].p = C64::new(0.5 * g(v) * w, w);
    }
}

#[test]
fn a_parabolic_hump_is_found_at_its_peak() {
    let (model, mut an) = goland_pk();
    // every root well damped and flat first: no humps
    for b in 0..an.branches.len() {
        with_damping(&mut an, b, |_| -0.2);
    }
    assert!(humps(&an, &model).is_empty());
    let b = an.flutter_point().map(|f| f.branch).unwrap_or(0);
    let (v0, v1) = (an.sweep.from, an.sweep.to);
    let vp = v0 + 0.437 * (v1 - v0);
    let (gp, c) = (-0.012, 0.5 / ((v1 - v0) * (v1 - v0)));
    with_damping(&mut an, b, |v| gp - c * (v - vp) * (v - vp));
    let h = humps(&an, &model);
    assert_eq!(h.len(), 1, "{h:?}");
    assert_eq!(h[0].branch, b);
    assert!((h[0].velocity - vp).abs() < 1e-9 * vp, "{} {vp}", h[0].velocity);
    assert!((h[0].g - gp).abs() < 1e-12, "{} {gp}", h[0].g);
    assert!((h[0].dynamic_pressure - 0.5 * an.sweep.density * vp * vp).abs() < 1e-9 * h[0].dynamic_pressure);
    // outside the margin (0.03 by default): none; a wider margin lists it
    with_damping(&mut an, b, |v| -0.05 - c * (v - vp) * (v - vp));
    assert!(humps(&an, &model).is_empty());
    an.hump_margin = 0.1;
    assert_eq!(humps(&an, &model).len(), 1);
    an.hump_margin = 0.03;
    // a curve that crosses zero is flutter, not a hump
    with_damping(&mut an, b, |v| 0.01 - c * (v - vp) * (v - vp));
    assert!(humps(&an, &model).is_empty());
    // wiggles smaller than a tenth of the margin: none
    with_damping(&mut an, b, |v| -0.01 + 0.001 * (v / (v1 - v0) * 40.0).sin());
    assert!(humps(&an, &model).is_empty());
}

#[test]
fn the_report_lists_humps_with_its_margin() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flutterlab")).args(["analyze", "www/data/goland.json", "--method", "pk", "--hump-margin", "0.05", "--json"]).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["hump_margin"], 0.05);
    assert!(v["humps"].is_array());
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flutterlab")).args(["analyze", "www/data/goland.json", "--hump-margin", "3"]).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--hump-margin 3"));
}
