//! Chen's g-method (`--method g`): at g = 0 its first-order expansion of Q is exact, so its
//! flutter point is the k-method's (the same equation at a neutral root) to 1e-4; away from
//! g = 0 its damping differs from p-k's by a fraction of g that vanishes with g (Chen 2000
//! compares the two: equal flutter points, p-k's damping not consistent away from zero). The
//! samples' flutter roots near their flutter points show it.
use std::process::Command;

fn report(args: &[&str]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_flutterlab")).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn at_zero_damping_the_g_method_is_the_k_method() {
    for data in ["www/data/goland.json", "www/data/bah-plane.json", "www/data/typical-section.json"] {
        let g = report(&["analyze", data, "--method", "g", "--json"]);
        let k = report(&["analyze", data, "--method", "k", "--json"]);
        let (fg, fk) = (&g["flutter_point"], &k["flutter_point"]);
        for q in ["velocity", "frequency"] {
            let (a, b) = (fg[q].as_f64().unwrap(), fk[q].as_f64().unwrap());
            assert!((a / b - 1.0).abs() < 1e-4, "{data} {q}: g-method {a}, k-method {b}");
        }
        assert_eq!(g["method"], "g");
        // with structural damping as complex stiffness too
        let g = report(&["analyze", data, "--method", "g", "--damping", "0.02", "--kdamp", "-1", "--to", "auto", "--json"]);
        let k = report(&["analyze", data, "--method", "k", "--damping", "0.02", "--kdamp", "-1", "--to", "auto", "--json"]);
        let (a, b) = (g["flutter_point"]["velocity"].as_f64().unwrap(), k["flutter_point"]["velocity"].as_f64().unwrap());
        assert!((a / b - 1.0).abs() < 1e-4, "{data} damped: g-method {a}, k-method {b}");
    }
}

#[test]
fn away_from_zero_its_damping_departs_from_p_k_by_a_fraction_of_g() {
    for data in ["www/data/goland.json", "www/data/bah-plane.json", "www/data/typical-section.json"] {
        let g = report(&["analyze", data, "--method", "g", "--json", "--roots"]);
        let p = report(&["analyze", data, "--method", "pk", "--json", "--roots"]);
        let (rg, rp) = (&g["roots"][g["flutter_point"]["branch"].as_u64().unwrap() as usize], &p["roots"][p["flutter_point"]["branch"].as_u64().unwrap() as usize]);
        let at = |r: &serde_json::Value, v: f64| r["points"].as_array().unwrap().iter().find(|x| (x["velocity"].as_f64().unwrap() - v).abs() <= 1e-9 * v).and_then(|x| x["g"].as_f64());
        let mut compared = 0;
        for x in rp["points"].as_array().unwrap() {
            let (v, gp) = (x["velocity"].as_f64().unwrap(), x["g"].as_f64());
            let (Some(gp), Some(gg)) = (gp, at(rg, v)) else { continue };
            if gp.abs() < 0.1 {
                assert!((gg - gp).abs() <= 0.15 * gp.abs() + 2e-4, "{data} V = {v}: g-method {gg}, p-k {gp}");
                compared += 1;
            }
        }
        assert!(compared >= 3, "{data}: {compared} points compared");
    }
}
