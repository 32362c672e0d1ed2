//! `analyze --format f06`: Nastran's FLUTTER SUMMARY tables. Their header lines equal MSC
//! Nastran's own in the BAH run's f06 byte for byte, every row has Nastran's columns, and
//! pyNastran's flutter reader (when python3 has pyNastran; skipped with a message otherwise)
//! reads back every root's velocity, damping and frequency as the JSON report gives them.
mod common;

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_flutterlab");

fn run(args: &[&str]) -> std::process::Output {
    Command::new(BIN).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

fn f06(args: &[&str]) -> String {
    let out = run(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn the_tables_have_nastrans_lines_and_columns() {
    let ours = f06(&["analyze", "www/data/bah-plane.json", "--mach", "0.2", "--method", "pk", "--format", "f06"]);
    let nastran = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/bah_plane/bah_plane_qhh.f06")).unwrap();
    // the lines a reader keys on, as MSC Nastran wrote them for subcase 2 (Mach 0.2, RHOREF)
    for want in [
        "0                                                       FLUTTER  SUMMARY",
        "       POINT =    4     MACH NUMBER =  0.2000     DENSITY RATIO =  1.0000E+00     METHOD = PK  ",
        "       KFREQ            1./KFREQ         VELOCITY            DAMPING         FREQUENCY            COMPLEX   EIGENVALUE",
    ] {
        assert!(nastran.lines().any(|l| l.trim_end() == want.trim_end()), "not in Nastran's f06: {want}");
        assert!(ours.lines().any(|l| l.trim_end() == want.trim_end()), "not in ours: {want}");
    }
    // every data row: F14.4, E20.7, 5E18.7 (124 columns), each field where Nastran puts it
    let rows: Vec<&str> = ours.lines().filter(|l| l.len() == 124 && l[14..].contains('E')).collect();
    assert!(rows.len() >= 50, "{} rows", rows.len());
    for l in &rows {
        let cuts = [0, 14, 34, 52, 70, 88, 106, 124];
        for w in cuts.windows(2) {
            let f = &l[w[0]..w[1]];
            assert!(f.starts_with(' ') && f.trim().parse::<f64>().is_ok(), "field {:?} of {l:?}", f);
        }
        // Im p = 2 pi f, and the damping g = 2 Re p / Im p where the root oscillates
        let x: Vec<f64> = cuts.windows(2).map(|w| l[w[0]..w[1]].trim().parse().unwrap()).collect();
        if x[4] > 0.0 {
            assert!((x[6] / (2.0 * std::f64::consts::PI * x[4]) - 1.0).abs() < 1e-6, "{l}");
            assert!((x[3] - 2.0 * x[5] / x[6]).abs() < 1e-6 * (1.0 + x[3].abs()), "{l}");
        }
    }
    // refused where it would not be the PK table
    let out = run(&["analyze", "www/data/bah-plane.json", "--format", "f06", "--json"]);
    assert_eq!(out.status.code(), Some(2));
    let out = run(&["analyze", "www/data/bah-plane.json", "--format", "f06", "--sweep", "dynamic-pressure", "--velocity", "300"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("velocity sweep"));
}

#[test]
fn pynastran_reads_our_f06() {
    let has = Command::new("python3").args(["-c", "import pyNastran"]).output().map(|o| o.status.success()).unwrap_or(false);
    if !has {
        eprintln!("pynastran_reads_our_f06: skipped, python3 has no pyNastran (pip install pyNastran to run it)");
        return;
    }
    let dir = common::TempDir::new("f06");
    for (data, method) in [("www/data/bah-plane.json", "pk"), ("www/data/goland.json", "nonpade"), ("www/data/goland.json", "k")] {
        let text = f06(&["analyze", data, "--method", method, "--format", "f06"]);
        let path = dir.join("run.f06");
        std::fs::write(&path, &text).unwrap();
        let out = Command::new("python3").arg(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/pynastran/read_f06.py")).arg(&path).output().unwrap();
        assert!(out.status.success(), "{data} {method}: {}", String::from_utf8_lossy(&out.stderr));
        let read: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let report: serde_json::Value = serde_json::from_slice(&run(&["analyze", data, "--method", method, "--json", "--roots"]).stdout).unwrap();
        let roots = report["roots"].as_array().unwrap();
        let mut seen = 0;
        for sub in read.as_array().unwrap() {
            assert_eq!(sub["method"], if method == "k" { "KE" } else { "PK" });
            for m in sub["modes"].as_array().unwrap() {
                let point = m["mode"].as_u64().unwrap() as usize;
                let ours = &roots[point - 1]["points"];
                let v = m["velocity"].as_array().unwrap();
                assert_eq!(v.len(), ours.as_array().unwrap().len(), "{data} {method} root {point}");
                for (j, p) in ours.as_array().unwrap().iter().enumerate() {
                    let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b.abs().max(1e-12);
                    assert!(close(v[j].as_f64().unwrap(), p["velocity"].as_f64().unwrap()), "{data} {method} root {point} [{j}]");
                    if let Some(g) = p["g"].as_f64() {
                        assert!((m["damping"][j].as_f64().unwrap() - g).abs() <= 1e-6 * g.abs().max(1e-6), "{data} {method} root {point} [{j}]: {} {g}", m["damping"][j]);
                        assert!(close(m["frequency"][j].as_f64().unwrap(), p["frequency"].as_f64().unwrap() / (2.0 * std::f64::consts::PI)));
                    }
                }
                seen += 1;
            }
        }
        assert_eq!(seen, roots.len(), "{data} {method}: every root read");
    }
}

#[test]
fn the_pynastran_csv_has_its_exporters_columns_and_our_roots() {
    let out = run(&["analyze", "www/data/goland.json", "--method", "pk", "--format", "csv-pynastran"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let report: serde_json::Value = serde_json::from_slice(&run(&["analyze", "www/data/goland.json", "--method", "pk", "--json", "--roots"]).stdout).unwrap();
    let roots = report["roots"].as_array().unwrap();
    let lines: Vec<&str> = text.lines().collect();
    // pyNastran's export_to_csv: "# subcase = 1", the five unit lines, the header
    assert_eq!(lines[0], "# subcase = 1");
    assert_eq!(&lines[1..6], &["# velocity = ft/s", "# density = slug/ft^3", "# altitude = ft", "# dynamic_pressure = lbf/ft^2", "# eas = ft/s"]);
    let head: Vec<&str> = lines[6].split(',').collect();
    let n = roots.len();
    assert_eq!(head.len(), 1 + 7 * n);
    assert_eq!(head[0], "# ipoint");
    for (q, name) in ["kfreq", "1/kfreq", "velocity", "damping", "freq", "eigr", "eigi"].iter().enumerate() {
        for i in 0..n {
            assert_eq!(head[1 + q * n + i], format!("{name}_imode={i}"));
        }
    }
    let rows: Vec<Vec<f64>> = lines[7..].iter().map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), report["sweep"]["points"].as_u64().unwrap() as usize);
    for (i, r) in roots.iter().enumerate() {
        for (j, p) in r["points"].as_array().unwrap().iter().enumerate() {
            let row = &rows[j];
            assert_eq!(row[0], (j + 1) as f64);
            assert_eq!(row[1 + 2 * n + i], p["velocity"].as_f64().unwrap());
            if let Some(g) = p["g"].as_f64() {
                assert!((row[1 + 3 * n + i] - g).abs() <= 1e-12 * g.abs().max(1e-9));
                assert!((row[1 + 6 * n + i] / p["im"].as_f64().unwrap() - 1.0).abs() < 1e-14);
            }
        }
    }
}
