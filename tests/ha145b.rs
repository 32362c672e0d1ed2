//! MSC Nastran example HA145B (BAH jet-transport wing), read from the workplace's shared data
//! (GPL-3.0: read by checks, never copied into the repository). Quoted elsewhere: p-k flutter
//! near V = 12,710 in/s at 3.09 Hz; divergence 19,812 in/s (MSC guide, 1651 ft/s).
use flutterlab::flutter::{self, Method, Settings, Windows};
use std::collections::HashMap;

#[test]
fn ha145b_pk_flutter_and_divergence() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/nastran/ha145b/ha145b.op4");
    let Ok(text) = std::fs::read_to_string(path) else {
        eprintln!("skipped: {path} is not present (it is only beside the repository in the workplace)");
        return;
    };
    let mut files = HashMap::new();
    files.insert("ha145b.op4".to_string(), text);
    let ks = [1e-6, 0.001, 0.05, 0.1, 0.2, 0.5, 1.0];
    let opts = flutterlab::nastran::ImportOptions { refc: Some(131.232), rhoref: Some(1.1468e-7), mach_k: Some(ks.iter().map(|&k| (0.0, k)).collect()), units: Some(flutterlab::model::Units::US), ..Default::default() };
    let model = flutterlab::nastran::import(None, "ha145b.op4", None, &files, &opts).unwrap();
    assert_eq!(model.n(), 10);
    let mut s = Settings::defaults(&model);
    s.method = Method::PK;
    s.windows = Windows::Full;
    s.sweep.from = 5000.0;
    s.sweep.to = 25000.0;
    s.sweep.points = 41;
    s.sweep.density = 1.1468e-7;
    let an = flutter::analyze(&model, &s).unwrap();
    let f = an.flutter_point().unwrap();
    assert!((f.velocity - 12710.0).abs() / 12710.0 < 3e-3, "V_F = {}", f.velocity);
    assert!((f.frequency / (2.0 * std::f64::consts::PI) - 3.09).abs() < 0.01);
    let d = an.divergence.first().expect("divergence");
    assert!((d.velocity - 19812.0).abs() / 19812.0 < 5e-3, "V_D = {}", d.velocity);
}
