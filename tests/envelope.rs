//! `flutterlab envelope`: the matched point at each altitude (the flight Mach V_F / a equal to
//! the Mach of the aerodynamics, interpolated between two blocks), against `analyze` at that
//! Mach and altitude (a second route to the same flutter point), the tabulated ISA values, the
//! dive-speed margin worked by hand, the data whose Mach cannot be matched, and the options
//! refused.
mod common;

use common::TempDir;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_flutterlab");

fn run(args: &[&str]) -> std::process::Output {
    Command::new(BIN).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = run(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The Goland wing (SI) by the doublet lattice at Mach 0 and 0.7, one data set with two blocks.
fn two_mach_wing(dir: &std::path::Path) -> String {
    let mut blocks = vec![];
    let mut base = serde_json::Value::Null;
    for m in ["0", "0.7"] {
        let p = dir.join(format!("w{m}.json"));
        let out = run(&["generate", "wing", "--units", "SI", "--mach", m, "-o", p.to_str().unwrap()]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
        blocks.push(v["aero"][0].clone());
        base = v;
    }
    base["aero"] = serde_json::Value::Array(blocks);
    let p = dir.join("wing-2mach.json");
    std::fs::write(&p, base.to_string()).unwrap();
    p.to_str().unwrap().to_string()
}


#[test]
fn matched_points_are_analyze_at_their_mach_and_altitude() {
    let dir = TempDir::new("envelope-matched");
    let data = two_mach_wing(&dir);
    // ISA (ICAO table; below 2 km its geometric and geopotential altitudes differ by under 1 m, a
    // few 1e-5 of density): 1000 m 1.1117 kg/m^3, 336.43 m/s; 2000 m 1.0065 kg/m^3, 332.53 m/s
    let table = [(0.0, 1.2250, 340.294), (1000.0, 1.1117, 336.43), (2000.0, 1.0065, 332.53)];
    let (vd, md) = (100.0, 0.45);
    let v = json(&["envelope", &data, "--altitudes", "0,1000,2000", "--method", "pk", "--vd", "100", "--md", "0.45", "--json"]);
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    for (p, &(h, rho, a)) in points.iter().zip(&table) {
        let num = |k: &str| p[k].as_f64().unwrap_or_else(|| panic!("{k} in {p}"));
        assert_eq!(num("altitude"), h);
        assert!((num("density") / rho - 1.0).abs() < 1e-4, "{p}");
        assert!((num("speed_of_sound") / a - 1.0).abs() < 2e-5, "{p}");
        assert_eq!(p["matched"], true, "{}", p["matching"]);
        let (mach, vf) = (num("mach"), num("velocity"));
        assert!((vf / num("speed_of_sound") - mach).abs() <= 1e-4, "{p}");
        assert!(mach > 0.0 && mach < 0.7);
        assert_eq!(p["mach_interpolation"]["between"], serde_json::json!([0.0, 0.7]));
        // the same flutter point from analyze at that Mach and altitude
        let an = json(&["analyze", &data, "--method", "pk", "--mach", &format!("{mach}"), "--altitude", &format!("{h}"), "--to", "auto", "--json"]);
        let f = &an["flutter_point"];
        assert!((f["velocity"].as_f64().unwrap() / vf - 1.0).abs() < 1e-5, "{} {vf}", f["velocity"]);
        assert!((f["flight_mach"].as_f64().unwrap() - mach).abs() <= 1.1e-4);
        // EAS, and the margin by hand: 1.15 x the lower of V_D (EAS, as TAS here) and M_D a
        assert!((num("eas") / (vf * (rho / 1.2250f64).sqrt()) - 1.0).abs() < 1e-4);
        let dive = (vd * (1.2250f64 / rho).sqrt()).min(md * a);
        assert!((num("dive_speed") / dive - 1.0).abs() < 1e-4, "{p}");
        assert!((num("required") / (1.15 * dive) - 1.0).abs() < 1e-4);
        assert_eq!(p["margin_ok"], serde_json::json!(vf >= 1.15 * dive));
    }
    // the flutter speed rises with altitude in TAS, while its Mach does too
    let m: Vec<f64> = points.iter().map(|p| p["mach"].as_f64().unwrap()).collect();
    assert!(m[0] < m[1] && m[1] < m[2], "{m:?}");
    // a V_D above the flutter speed: margin_ok false
    let low = json(&["envelope", &data, "--altitudes", "0", "--method", "pk", "--vd", "200", "--json"]);
    assert_eq!(low["points"][0]["margin_ok"], false);
    // JSONL: a line per altitude, each naming its file
    let out = run(&["envelope", &data, &data, "--altitudes", "0:2000:1000", "--method", "pk", "--jsonl"]);
    assert!(out.status.success());
    let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout).lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 6);
    assert!(lines.iter().all(|l| l["file"] == data.as_str()));
    assert_eq!(lines[1]["velocity"], points[1]["velocity"]);
}

#[test]
fn a_mach_the_data_cannot_match_is_marked_not_extrapolated() {
    // BAH's blocks are at Mach 0 and 0.2; its flutter speed at sea level is Mach 1.16
    let v = json(&["envelope", "www/data/bah-plane.json", "--altitudes", "0", "--method", "pk", "--json"]);
    let p = &v["points"][0];
    assert_eq!(p["matched"], false);
    assert_eq!(p["mach"], 0.2);
    assert!(p["matching"].as_str().unwrap().contains("beyond the data"), "{p}");
    // the point there is analyze's at Mach 0.2 and sea level
    let an = json(&["analyze", "www/data/bah-plane.json", "--method", "pk", "--mach", "0.2", "--altitude", "0", "--to", "auto", "--json"]);
    assert!((an["flutter_point"]["velocity"].as_f64().unwrap() / p["velocity"].as_f64().unwrap() - 1.0).abs() < 1e-5);
    // one block: at its Mach, said so
    let g = json(&["envelope", "www/data/goland.json", "--altitudes", "0", "--method", "pk", "--json"]);
    assert!(g["points"][0]["matching"].as_str().unwrap().contains("one Mach block"), "{}", g["points"][0]);
}

#[test]
fn options_that_would_not_take_effect_are_refused() {
    for (args, says) in [
        (&["envelope", "www/data/goland.json", "--altitudes", "0", "--mach", "0"][..], "--mach does not apply"),
        (&["envelope", "www/data/goland.json", "--altitudes", "0", "--density", "0.002"][..], "--density does not apply"),
        (&["envelope", "www/data/goland.json", "--altitudes", "0", "--margin", "0.2"][..], "--margin"),
        (&["envelope", "www/data/goland.json"][..], "--altitudes"),
        (&["envelope", "www/data/goland.json", "--altitudes", "0,x"][..], "\"x\" is not a number"),
        (&["envelope", "www/data/goland.json", "--altitudes", "0,90000"][..], "90000 ft"),
        (&["envelope", "www/data/goland.json", "--altitudes", "0", "--sweep", "dynamic-pressure"][..], "dynamic-pressure"),
        (&["envelope", "www/data/goland.json", "--altitudes", "0", "--vd", "-3"][..], "--vd -3"),
    ] {
        let out = run(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", String::from_utf8_lossy(&out.stdout));
        let e = String::from_utf8_lossy(&out.stderr);
        assert_eq!(e.trim().lines().count(), 1, "{e}");
        assert!(e.contains(says), "{args:?}: {e}");
    }
}
