//! Modal structural damping (TABDMP1 with KDAMP): with one g as complex stiffness, p-k's
//! flutter point equals the k-method's (the same equation at a neutral root) and lies above the
//! undamped one; viscous damping equals the data's own damping matrix B_ii = g_i omega_i M_ii
//! written by hand, for every method; the data format and a deck's SDAMP / TABDMP1 / PARAM
//! KDAMP carry it; and what would not take effect is refused.
mod common;

use common::TempDir;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_flutterlab");

fn run(args: &[&str]) -> std::process::Output {
    Command::new(BIN).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

fn point(args: &[&str]) -> (f64, f64) {
    let out = run(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let f = &v["flutter_point"];
    (f["velocity"].as_f64().unwrap_or_else(|| panic!("{args:?}: no flutter point")), f["frequency"].as_f64().unwrap())
}


#[test]
fn complex_stiffness_gives_the_k_methods_point_above_the_undamped_one() {
    for (data, mach) in [("www/data/goland.json", "0"), ("www/data/bah-plane.json", "0.2")] {
        for g in ["0.01", "0.03"] {
            let pk = point(&["analyze", data, "--mach", mach, "--method", "pk", "--damping", g, "--kdamp", "-1", "--to", "auto", "--json"]);
            let k = point(&["analyze", data, "--mach", mach, "--method", "k", "--damping", g, "--kdamp", "-1", "--to", "auto", "--json"]);
            let bare = point(&["analyze", data, "--mach", mach, "--method", "pk", "--to", "auto", "--json"]);
            assert!((pk.0 / k.0 - 1.0).abs() < 5e-3, "{data} g {g}: p-k {pk:?}, k {k:?}");
            assert!((pk.1 / k.1 - 1.0).abs() < 5e-3, "{data} g {g}: p-k {pk:?}, k {k:?}");
            assert!(pk.0 > bare.0, "{data} g {g}: {pk:?} not above {bare:?}");
            // the non-Padé quadratic carries it too, close to p-k
            let np = point(&["analyze", data, "--mach", mach, "--method", "nonpade", "--damping", g, "--kdamp", "-1", "--to", "auto", "--json"]);
            assert!((np.0 / pk.0 - 1.0).abs() < 5e-3, "{data} g {g}: non-Padé {np:?}, p-k {pk:?}");
        }
    }
}

#[test]
fn viscous_damping_is_the_damping_matrix_written_by_hand() {
    let dir = TempDir::new("damping-viscous");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/www/data/goland.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    // a TABDMP1 in CRIT: zeta = 0.005 at 0 Hz rising to 0.02 at 40 Hz
    let (f0, z0, f1, z1) = (0.0, 0.005, 40.0, 0.02);
    let n = v["mass"].as_array().unwrap().len();
    let mut b = vec![vec![0.0; n]; n];
    for i in 0..n {
        let m = v["mass"][i][i].as_f64().unwrap();
        let w = (v["stiffness"][i][i].as_f64().unwrap() / m).sqrt();
        let fz = z0 + (z1 - z0) * (w / (2.0 * std::f64::consts::PI) - f0) / (f1 - f0);
        b[i][i] = 2.0 * fz * w * m;
    }
    v["damping"] = serde_json::json!(b);
    let hand = dir.join("hand.json");
    std::fs::write(&hand, v.to_string()).unwrap();
    let table = format!("{f0}:{z0},{f1}:{z1}");
    for m in ["pk", "k", "nonpade", "pade:2", "ms"] {
        let a = point(&["analyze", "www/data/goland.json", "--method", m, "--damping-table", &table, "--damping-type", "crit", "--json"]);
        let h = point(&["analyze", hand.to_str().unwrap(), "--method", m, "--json"]);
        assert!((a.0 / h.0 - 1.0).abs() < 1e-9 && (a.1 / h.1 - 1.0).abs() < 1e-9, "{m}: {a:?} {h:?}");
    }
    // the data format stores it: the same point from the data's own structural_damping
    v["damping"] = serde_json::Value::Null;
    v["structural_damping"] = serde_json::json!({"type": "CRIT", "f": [f0, f1], "value": [z0, z1], "kdamp": 1});
    let own = dir.join("own.json");
    std::fs::write(&own, v.to_string()).unwrap();
    let o = point(&["analyze", own.to_str().unwrap(), "--method", "pk", "--json"]);
    let h = point(&["analyze", hand.to_str().unwrap(), "--method", "pk", "--json"]);
    assert!((o.0 / h.0 - 1.0).abs() < 1e-9, "{o:?} {h:?}");
    // and --damping 0 takes it off
    let off = point(&["analyze", own.to_str().unwrap(), "--method", "pk", "--damping", "0", "--json"]);
    let bare = point(&["analyze", "www/data/goland.json", "--method", "pk", "--json"]);
    assert!((off.0 / bare.0 - 1.0).abs() < 1e-12);
}

#[test]
fn a_decks_sdamp_tabdmp1_and_kdamp_are_applied() {
    let dir = TempDir::new("damping-deck");
    let bdf = dir.join("w.bdf");
    let out = run(&["generate", "wing", "--elements", "10", "--nspan", "8", "--nchord", "4", "--modes", "4", "-o", dir.join("w.json").to_str().unwrap(), "--bdf", bdf.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let deck = std::fs::read_to_string(&bdf).unwrap();
    assert!(deck.contains("CEND\n") && deck.contains("ENDDATA"));
    let damped = deck.replace("CEND\n", "CEND\nSDAMP = 7\n").replace("ENDDATA", "PARAM,KDAMP,-1\nTABDMP1,7,CRIT,,,,,,,+T\n+T,0.,0.01,100.,0.02,ENDT\nENDDATA");
    let d = dir.join("d.bdf");
    std::fs::write(&d, &damped).unwrap();
    let dj = dir.join("d.json");
    let out = run(&["import", "nastran", "--bdf", d.to_str().unwrap(), "-o", dj.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&dj).unwrap()).unwrap();
    assert_eq!(v["structural_damping"], serde_json::json!({"type": "CRIT", "f": [0.0, 100.0], "value": [0.01, 0.02], "kdamp": -1}));
    // the same point as the undamped deck's data with the table on the command line
    let a = point(&["analyze", dj.to_str().unwrap(), "--method", "pk", "--to", "auto", "--json"]);
    let b = point(&["analyze", dir.join("w.json").to_str().unwrap(), "--method", "pk", "--damping-table", "0:0.01,100:0.02", "--damping-type", "crit", "--kdamp", "-1", "--to", "auto", "--json"]);
    assert!((a.0 / b.0 - 1.0).abs() < 1e-9, "{a:?} {b:?}");
    // bad tables: one line naming the card
    for (bad, says) in [
        (damped.replace("TABDMP1,7,CRIT", "TABDMP1,7,ZETA"), "TABDMP1 7: field 3 (TYPE) \"ZETA\""),
        (damped.replace(",ENDT\n", ",\n"), "no ENDT"),
        (damped.replace("SDAMP = 7", "SDAMP = 8"), "no TABDMP1 8"),
        (damped.replace("+T,0.,0.01", "+T,0.,1.5"), "percentage"),
    ] {
        std::fs::write(&d, &bad).unwrap();
        let out = run(&["import", "nastran", "--bdf", d.to_str().unwrap(), "-o", dj.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{says}");
        let e = String::from_utf8_lossy(&out.stderr);
        assert_eq!(e.trim().lines().count(), 1, "{e}");
        assert!(e.contains("d.bdf") && e.contains(says), "{says}: {e}");
    }
}

#[test]
fn damping_options_that_would_not_take_effect_are_refused() {
    for (args, says) in [
        (&["analyze", "www/data/goland.json", "--method", "pade:2", "--damping", "0.02", "--kdamp", "-1"][..], "no time-domain form"),
        (&["analyze", "www/data/goland.json", "--kdamp", "-1"][..], "the data has none"),
        (&["analyze", "www/data/goland.json", "--damping", "0.02", "--damping-table", "0:0.02"][..], "give one"),
        (&["analyze", "www/data/goland.json", "--damping-type", "crit"][..], "--damping-table"),
        (&["analyze", "www/data/goland.json", "--damping", "3"][..], "percentage"),
        (&["analyze", "www/data/goland.json", "--damping-table", "0:0.01,x"][..], "pair [1]"),
        (&["analyze", "www/data/goland.json", "--damping", "0.02", "--kdamp", "2"][..], "--kdamp \"2\""),
    ] {
        let out = run(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let e = String::from_utf8_lossy(&out.stderr);
        assert_eq!(e.trim().lines().count(), 1, "{e}");
        assert!(e.contains(says), "{args:?}: {e}");
    }
}
