//! `--altitude H`: the sweep's density by the ISA 1976 standard atmosphere (m for SI data, ft
//! for US), against the tabulated ICAO values (geopotential altitude: sea level 1.2250 kg/m^3
//! and 340.294 m/s, 11,000 m 0.36392 kg/m^3 and 295.070 m/s), the same flutter point as
//! `--density` at that density, the report's flight Mach and EAS, and the options refused.
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_flutterlab");

fn run(args: &[&str]) -> std::process::Output {
    Command::new(BIN).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

fn report(args: &[&str]) -> serde_json::Value {
    let out = run(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn altitude_gives_the_tabulated_density_and_the_same_flutter_point() {
    // BAH (SI) at 11,000 m
    let v = report(&["analyze", "www/data/bah-plane.json", "--mach", "0.2", "--altitude", "11000", "--to", "1500", "--json"]);
    let air = &v["atmosphere"];
    assert!(rel(air["density"].as_f64().unwrap(), 0.36392) < 2e-5, "{air}");
    assert!(rel(air["speed_of_sound"].as_f64().unwrap(), 295.070) < 2e-6, "{air}");
    assert_eq!(v["sweep"]["density"], air["density"]);
    let f = &v["flutter_point"];
    let (vel, rho) = (f["velocity"].as_f64().unwrap(), air["density"].as_f64().unwrap());
    assert!(rel(f["flight_mach"].as_f64().unwrap(), vel / 295.070) < 2e-6);
    assert!(rel(f["eas"].as_f64().unwrap(), vel * (0.36392f64 / 1.2250).sqrt()) < 5e-5);
    // the same point as --density at that density
    let d = report(&["analyze", "www/data/bah-plane.json", "--mach", "0.2", "--density", &format!("{rho}"), "--to", "1500", "--json"]);
    assert_eq!(d["flutter_point"]["velocity"], f["velocity"]);
    assert!(d["atmosphere"].is_null());
    // Goland (US, feet) at the tropopause, 36,089.24 ft: the same air in slug/ft^3 and ft/s
    let g = report(&["analyze", "www/data/goland.json", "--method", "pk", "--altitude", &format!("{}", 11000.0 / 0.3048), "--json"]);
    let air = &g["atmosphere"];
    assert_eq!(air["altitude_unit"], "ft");
    assert!(rel(air["density"].as_f64().unwrap(), 0.36392 / 515.378818) < 2e-5, "{air}");
    assert!(rel(air["speed_of_sound"].as_f64().unwrap(), 295.070 / 0.3048) < 2e-6, "{air}");
    // at sea level the EAS is the true airspeed
    let s = report(&["analyze", "www/data/goland.json", "--method", "pk", "--altitude", "0", "--json"]);
    let f = &s["flutter_point"];
    assert!(rel(f["eas"].as_f64().unwrap(), f["velocity"].as_f64().unwrap()) < 1e-12);
    // and in knots (NIST SP 811: 1 kn = 0.514444 m/s, 1 ft/s = 0.592484 kn)
    assert!(rel(f["ktas"].as_f64().unwrap(), f["velocity"].as_f64().unwrap() * 0.592484) < 1e-6);
    assert!(rel(f["keas"].as_f64().unwrap(), f["ktas"].as_f64().unwrap()) < 1e-12);
    assert!(v["flutter_point"].get("ktas").is_none(), "SI data: no knots");
    assert!(rel(s["atmosphere"]["density"].as_f64().unwrap(), 1.2250 / 515.378818) < 5e-5);
}

#[test]
fn altitude_refused_where_it_would_not_take_effect() {
    for (args, says) in [
        (&["analyze", "www/data/goland.json", "--altitude", "70000"][..], "--altitude 70000 ft"),
        (&["analyze", "www/data/bah-plane.json", "--mach", "0.2", "--altitude", "-5"][..], "--altitude -5 m"),
        (&["analyze", "www/data/goland.json", "--altitude", "1000", "--density", "0.002"][..], "give one"),
        (&["analyze", "www/data/goland.json", "--altitude", "1000", "--sweep", "dynamic-pressure", "--velocity", "500"][..], "dynamic-pressure sweep"),
    ] {
        let out = run(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let e = String::from_utf8_lossy(&out.stderr);
        assert_eq!(e.trim().lines().count(), 1, "{e}");
        assert!(e.contains(says), "{args:?}: {e}");
    }
}

#[test]
fn speed_unit_gives_the_readable_tables_speeds_in_knots() {
    // Goland (US, ft/s) at 20,000 ft: the summary's V in kt equals the JSON's ktas (1 kt =
    // 1852/3600 m/s, 1 ft = 0.3048 m)
    let v = report(&["analyze", "www/data/goland.json", "--method", "pk", "--altitude", "20000", "--json"]);
    let ktas = v["flutter_point"]["ktas"].as_f64().unwrap();
    assert!(rel(ktas, v["flutter_point"]["velocity"].as_f64().unwrap() * 0.3048 * 3600.0 / 1852.0) < 1e-12);
    let out = run(&["analyze", "www/data/goland.json", "--method", "pk", "--altitude", "20000", "--speed-unit", "kt", "--summary"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().find(|l| l.trim_start().starts_with("onset")).unwrap();
    let shown: f64 = line.split("V = ").nth(1).unwrap().split_whitespace().next().unwrap().parse().unwrap();
    assert!(line.contains(" kt "), "{line}");
    assert!(rel(shown, ktas) < 1e-5, "{shown} {ktas}");
    // the JSON keeps the data's units: refused there
    let out = run(&["analyze", "www/data/goland.json", "--speed-unit", "kt", "--json"]);
    assert_eq!(out.status.code(), Some(2));
    let out = run(&["analyze", "www/data/goland.json", "--speed-unit", "mph"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("--speed-unit \"mph\""));
}
