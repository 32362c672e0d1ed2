//! Every sample in www/data/ equals a fresh generation from its recipe in www/data/samples.json
//! (the recipes `npm run samples` runs), and each sample's own sweep covers its flutter point.
mod common;
use common::TempDir;
use flutterlab::flutter::{self, Settings};
use flutterlab::Model;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn manifest() -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(format!("{ROOT}/www/data/samples.json")).unwrap()).unwrap()
}

#[test]
fn checked_in_samples_equal_a_fresh_generation() {
    let m = manifest();
    let dir = TempDir::new("samples");
    std::env::set_current_dir(ROOT).unwrap();
    for s in m["samples"].as_array().unwrap() {
        let file = s["file"].as_str().unwrap();
        let out = dir.join(file);
        let mut args: Vec<String> = s["args"].as_array().unwrap().iter().map(|a| a.as_str().unwrap().to_string()).collect();
        args.extend(["-o".to_string(), out.to_string_lossy().into_owned()]);
        flutterlab::cli::run(&args).unwrap_or_else(|e| panic!("{file}: {e}"));
        let fresh = std::fs::read_to_string(&out).unwrap();
        let shipped = std::fs::read_to_string(format!("{ROOT}/www/data/{file}")).unwrap_or_else(|e| panic!("www/data/{file}: {e}; run `npm run samples`"));
        assert!(fresh == shipped, "www/data/{file} differs from a fresh generation; run `npm run samples`");
    }
}

#[test]
fn every_sample_has_a_description_and_a_sweep_that_covers_its_flutter_point() {
    let m = manifest();
    let list = m["samples"].as_array().unwrap();
    assert!(list.iter().any(|s| s["file"] == m["default"]));
    for s in list {
        let file = s["file"].as_str().unwrap();
        let text = std::fs::read_to_string(format!("{ROOT}/www/data/{file}")).unwrap();
        let model = Model::from_json_str(&text, Some(file)).unwrap();
        assert!(model.description.len() > 40, "{file}: no description");
        assert!(model.sweep.is_some(), "{file}: no sweep");
        let an = flutter::analyze(&model, &Settings::defaults(&model)).unwrap();
        let f = an.flutter_point().unwrap_or_else(|| panic!("{file}: no flutter in its own sweep"));
        let sw = model.sweep.as_ref().unwrap();
        assert!(f.velocity > sw.from && f.velocity < sw.to, "{file}: flutter {} outside the sweep", f.velocity);
        // no root is unstable before the sweep starts (its flutter would be hidden below it)
        assert!(flutterlab::report::unstable_at_start(&an, &model).is_empty(), "{file}: a root is unstable at the sweep start");
    }
    let bah = std::fs::read_to_string(format!("{ROOT}/www/data/bah-plane.json")).unwrap();
    assert!(bah.contains("BSD-3-Clause") && bah.contains("Steven Doyle"), "the BAH sample must carry its license notice");
}
