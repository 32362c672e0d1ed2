//! Fits: exact interpolation through three points, Padé n_L = 0 against the real-coefficient
//! parabola, and the window rules.
mod common;
use common::*;
use flutterlab::fit::{self, NonPadeOptions};
use flutterlab::flutter::{self, Method, Windows};
use num_complex::Complex64 as C64;

#[test]
fn three_tabular_points_are_interpolated_exactly() {
    let model = bah_model();
    let block = &model.aero[1];
    let n = model.n();
    // windows holding exactly three tabular k: 0.05, 0.1, 0.2 for every row
    let opts = NonPadeOptions { windows: vec![(0.05, 0.2); n], real_coefficients: false, zero_c0: vec![] };
    let f = fit::nonpade(&model, block, &opts).unwrap();
    for (&k, q) in block.k.iter().zip(&block.q) {
        if (0.05..=0.2).contains(&k) {
            let e = (f.eval(k) - q).norm() / q.norm();
            assert!(e < 1e-10, "k = {k}: relative error {e:e}");
        }
    }
    assert!(f.points.iter().all(|&p| p == 3));
}

#[test]
fn parabola_with_complex_coefficients_is_recovered() {
    // a table made from a known complex parabola is fitted back to its coefficients
    let mut model = flutterlab::examples::typical_section();
    let c = [C64::new(1.5, -0.3), C64::new(-0.2, 0.7), C64::new(0.05, 0.11)];
    for blk in model.aero.iter_mut() {
        for (q, &k) in blk.q.iter_mut().zip(&blk.k) {
            let ik = C64::new(0.0, k);
            q.fill(c[0] + c[1] * ik + c[2] * ik * ik);
        }
    }
    let opts = NonPadeOptions { windows: vec![(0.1, 1.0); 2], real_coefficients: false, zero_c0: vec![] };
    let f = fit::nonpade(&model, &model.aero[0], &opts).unwrap();
    assert!((f.c0[(1, 0)] - c[0]).norm() < 1e-10);
    assert!((f.c1[(0, 1)] - c[1]).norm() < 1e-10);
    assert!((f.c2[(1, 1)] - c[2]).norm() < 1e-10);
}

#[test]
fn pade_without_lags_equals_real_parabola_over_all_k() {
    // The Padé fit weights each k by 1 / |Q(k)|; on a table whose matrices all have unit norm
    // the weights are uniform, and n_L = 0 must equal the (unweighted) real-coefficient
    // parabola over all k, computed by the separate non-Padé code path.
    let mut model = bah_model();
    for blk in model.aero.iter_mut() {
        for q in blk.q.iter_mut() {
            let nrm = q.norm();
            *q /= C64::new(nrm, 0.0);
        }
    }
    let block = &model.aero[1];
    let opts = NonPadeOptions { windows: flutter::full_windows(&model, block), real_coefficients: true, zero_c0: vec![] };
    let real = fit::nonpade(&model, block, &opts).unwrap();
    let pade = fit::pade(&model, block, 0, None, None).unwrap();
    assert_eq!(pade.a.len(), 3);
    for k in [0.001, 0.1, 0.5, 2.0, 10.0] {
        let d = (real.eval(k) - pade.eval(k)).norm() / real.eval(k).norm();
        assert!(d < 1e-9, "k = {k}: {d:e}");
    }
}

#[test]
fn pade_without_lags_and_real_parabola_give_the_same_flutter_point_with_equal_weights() {
    let mut model = bah_model();
    for blk in model.aero.iter_mut() {
        let norms: Vec<f64> = blk.q.iter().map(|q| q.norm()).collect();
        // table whose norms are all equal to their mean: the Padé weights are then uniform
        let mean = norms.iter().sum::<f64>() / norms.len() as f64;
        for (q, nrm) in blk.q.iter_mut().zip(norms) {
            *q *= C64::new(mean / nrm, 0.0);
        }
    }
    let mut s = settings(&model, Method::pade(0), Windows::Full);
    s.mach = Some(0.2);
    // the same tabular k for both fits: Padé over the whole table, like the full windows
    let k = &model.aero[1].k;
    s.pade_range = Some((k[0], k[k.len() - 1]));
    // the identity holds for the plain least-squares fit (no exact point)
    s.pade_exact = false;
    let an_p = flutter::analyze(&model, &s).unwrap();
    s.method = Method::NonPadeReal;
    let an_r = flutter::analyze(&model, &s).unwrap();
    assert_eq!(an_p.order, an_r.order);
    assert_eq!(an_p.flutter.len(), an_r.flutter.len());
    for (a, b) in an_p.flutter.iter().zip(&an_r.flutter) {
        assert!(rel(a.velocity, b.velocity) < 1e-8, "{} vs {}", a.velocity, b.velocity);
        assert!(rel(a.frequency, b.frequency) < 1e-8);
    }
}

#[test]
fn too_few_points_in_a_window_names_the_mode() {
    let model = bah_model();
    let block = &model.aero[1];
    let mut w = flutter::full_windows(&model, block);
    w[3] = (0.05, 0.1);
    let e = fit::nonpade(&model, block, &NonPadeOptions { windows: w, real_coefficients: false, zero_c0: vec![] }).unwrap_err();
    let msg = e.to_string();
    // (row 3 is mode 4, as Nastran numbers it and the message says)
    assert!(msg.contains("fit of mode 4 ") && msg.contains("(row 3)") && msg.contains("holds 2 tabular k"), "{msg}");
}

#[test]
fn auto_windows_follow_the_seed_rule() {
    let model = bah_model();
    let block = &model.aero[1];
    // at V = 394: elastic frequencies 15.42 .. 355.4 rad/s, b = 2
    let w = flutter::seed_windows(&model, block, 394.0);
    // first elastic mode (row 2) spans rows 2..6 (15.42 to 91.15 rad/s): k 0.0783 .. 0.4627
    assert_eq!(w[2], (0.05, 0.5));
    // rigid rows take the lowest elastic window
    assert_eq!(w[0], w[2]);
    assert_eq!(w[1], w[2]);
    // last elastic mode (row 9) spans the top five: 91.15 .. 355.4 rad/s: k 0.4627 .. 1.804
    assert_eq!(w[9], (0.2, 2.0));
    for wi in &w {
        assert!(fit::count_in_window(&block.k, *wi) >= 3);
    }
}
