//! Q interpolated in Mach between the data's blocks (`analyze --mach M`, the page's sweep):
//! against tables made by hand that are linear in Mach (where linear interpolation is exact),
//! with blocks on other k grids whose Q is linear in k (where the cubic spline is exact too),
//! the report naming the interpolation, and a Mach outside the blocks refused.
use flutterlab::flutter::{self, Method, Settings};
use flutterlab::Model;
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_flutterlab");

fn bah() -> Model {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/www/data/bah-plane.json")).unwrap();
    Model::from_json_str(&text, None).unwrap()
}

fn max_diff(a: &DMatrix<C64>, b: &DMatrix<C64>) -> f64 {
    (a - b).iter().map(|z| z.norm()).fold(0.0, f64::max) / b.iter().map(|z| z.norm()).fold(1e-300, f64::max)
}

#[test]
fn a_table_linear_in_mach_is_interpolated_exactly_and_analysed_as_the_hand_made_block() {
    let base = bah();
    let (qa, qb) = (base.aero[0].q.clone(), base.aero[1].q.clone());
    let (ma, mb) = (base.aero[0].mach, base.aero[1].mach);
    let k = base.aero[0].k.clone();
    // Q(M) linear in M through the two blocks; the data keeps M = ma and M = 2 mb - ma
    let at = |m: f64| -> Vec<DMatrix<C64>> {
        let t = (m - ma) / (mb - ma);
        qa.iter().zip(&qb).map(|(a, b)| a * C64::from(1.0 - t) + b * C64::from(t)).collect()
    };
    let m_hi = 2.0 * mb - ma;
    let mut data = base.clone();
    if let Some(sw) = data.sweep.as_mut() {
        sw.mach = None;
    }
    data.aero = vec![flutterlab::model::AeroBlock::new(ma, k.clone(), at(ma)), flutterlab::model::AeroBlock::new(m_hi, k.clone(), at(m_hi))];
    let m = 0.3 * (m_hi - ma) + ma;
    let mut interp = data.clone();
    assert_eq!(interp.insert_mach(m).unwrap(), Some((ma, m_hi)));
    let b = interp.block_index(Some(m)).unwrap();
    assert_eq!(interp.aero[b].k, k);
    let want = at(m);
    for (j, q) in interp.aero[b].q.iter().enumerate() {
        assert!(max_diff(q, &want[j]) < 1e-13, "k[{j}]");
    }
    // the writer leaves the made block out
    assert_eq!(Model::from_json_str(&interp.to_json_string(), None).unwrap().aero.len(), 2);
    // the same p-k flutter point as the block made by hand
    let mut hand = data.clone();
    hand.aero.push(flutterlab::model::AeroBlock::new(m, k.clone(), want));
    let mut s = Settings::defaults(&hand);
    s.method = Method::PK;
    s.mach = Some(m);
    let fa = flutter::analyze(&hand, &s).unwrap().flutter_point().cloned().unwrap();
    let fb = flutter::analyze(&interp, &s).unwrap().flutter_point().cloned().unwrap();
    assert!((fa.velocity - fb.velocity).abs() < 1e-9 * fa.velocity, "{} {}", fa.velocity, fb.velocity);
    // at a data block nothing is made
    let mut same = data.clone();
    assert_eq!(same.insert_mach(m_hi).unwrap(), None);
    assert_eq!(same.aero.len(), 2);
    // outside the blocks: refused, naming the range
    let e = data.clone().insert_mach(m_hi + 0.1).unwrap_err().to_string();
    assert!(e.contains("outside the data's Mach numbers") && e.contains("never extrapolated"), "{e}");
}

#[test]
fn blocks_on_other_k_grids_are_read_at_each_others_k() {
    // Q = A + k B at Mach 0 on one grid and C + k D at Mach 1 on another: linear in k, so each
    // table's natural cubic spline reads the other's k exactly
    let n = 2;
    let mat = |s: f64| DMatrix::from_fn(n, n, |i, j| C64::new(s + i as f64 - 0.3 * j as f64, 0.1 * s * (1 + i + j) as f64));
    let (a, b, c, d) = (mat(1.0), mat(-2.0), mat(0.5), mat(3.0));
    let ka = vec![0.0, 0.1, 0.3, 0.5, 0.9];
    let kb = vec![0.05, 0.2, 0.4, 0.7, 1.2];
    let mut m = bah();
    m.modes.truncate(n);
    m.mass = DMatrix::identity(n, n);
    m.stiffness = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 4.0]));
    m.damping = DMatrix::zeros(n, n);
    m.control = None;
    let ta: Vec<DMatrix<C64>> = ka.iter().map(|&k| &a + &b * C64::from(k)).collect();
    let tb: Vec<DMatrix<C64>> = kb.iter().map(|&k| &c + &d * C64::from(k)).collect();
    m.aero = vec![flutterlab::model::AeroBlock::new(0.0, ka, ta), flutterlab::model::AeroBlock::new(1.0, kb, tb)];
    assert_eq!(m.insert_mach(0.25).unwrap(), Some((0.0, 1.0)));
    let blk = &m.aero[m.block_index(Some(0.25)).unwrap()];
    // every k of both grids inside the shared range [0.05, 0.9]
    assert_eq!(blk.k, vec![0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.7, 0.9]);
    for (j, &k) in blk.k.iter().enumerate() {
        let want = (&a + &b * C64::from(k)) * C64::from(0.75) + (&c + &d * C64::from(k)) * C64::from(0.25);
        assert!(max_diff(&blk.q[j], &want) < 1e-12, "k = {k}");
    }
}

#[test]
fn the_command_line_names_the_interpolation() {
    let out = Command::new(BIN).args(["analyze", "www/data/bah-plane.json", "--mach", "0.1", "--method", "pk", "--json"]).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["mach"], 0.1);
    assert_eq!(v["mach_interpolation"]["between"], serde_json::json!([0.0, 0.2]));
    // between the two blocks' flutter speeds (BAH's change from Mach 0 to 0.2 is small and
    // monotone)
    let at = |m: &str| -> f64 {
        let o = Command::new(BIN).args(["analyze", "www/data/bah-plane.json", "--mach", m, "--method", "pk", "--json"]).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap();
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert!(v["mach_interpolation"].is_null());
        v["flutter_point"]["velocity"].as_f64().unwrap()
    };
    let (v0, v2, v1) = (at("0"), at("0.2"), v["flutter_point"]["velocity"].as_f64().unwrap());
    assert!(v1 > v0.min(v2) && v1 < v0.max(v2), "{v0} {v1} {v2}");
    let out = Command::new(BIN).args(["analyze", "www/data/bah-plane.json", "--mach", "0.5"]).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(e.contains("www/data/bah-plane.json") && e.contains("Mach 0.5"), "{e}");
}
