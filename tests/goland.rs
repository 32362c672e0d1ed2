//! The Goland wing generator: beam-model convergence, the uncoupled analytic frequencies, the
//! published strip-theory flutter point, unit systems, and the flap and gust columns.
mod common;
use common::*;
use flutterlab::examples::goland::{Goland, FLAP_HINGE, FLAP_START};
use flutterlab::examples::typical::sears;
use flutterlab::flutter::{Method, Windows};
use flutterlab::model::Units;
use std::f64::consts::PI;

fn freqs(elements: usize) -> Vec<f64> {
    Goland { elements, modes: 4, ..Default::default() }.beam_modes().unwrap().omega
}

#[test]
fn beam_frequencies_converge_with_the_number_of_elements() {
    let f: Vec<Vec<f64>> = [5, 10, 20, 40, 80].iter().map(|&n| freqs(n)).collect();
    for m in 0..2 {
        let d: Vec<f64> = f.windows(2).map(|w| (w[1][m] - w[0][m]).abs()).collect();
        // linear torsion elements converge like h^2 (ratio ~4 per halving), Hermite bending faster
        for w in d.windows(2) {
            assert!(w[1] < w[0] / 3.0, "mode {m}: differences {d:?} do not shrink like h^2");
        }
        assert!(d[3] / f[4][m] < 1e-4, "mode {m}: 40 -> 80 elements still moves {}", d[3]);
    }
    // Goland's coupled frequencies: first bending 48-50 rad/s, first torsion 95-97 rad/s
    assert!(f[4][0] > 48.0 && f[4][0] < 50.0, "bending {}", f[4][0]);
    assert!(f[4][1] > 95.0 && f[4][1] < 97.0, "torsion {}", f[4][1]);
}

#[test]
fn uncoupled_beam_gives_the_analytic_cantilever_frequencies() {
    // centre of gravity on the elastic axis: bending (1.8751)^2 sqrt(EI / m L^4), torsion
    // (2n - 1) pi / 2 sqrt(GJ / I L^2)
    let g = Goland { cg: 0.33, modes: 4, elements: 40, ..Default::default() };
    let w = g.beam_modes().unwrap().omega;
    let l = g.span;
    let b1 = 1.875_104_068_711_961f64.powi(2) * (g.ei / (g.mass * l.powi(4))).sqrt();
    let b2 = 4.694_091_132_974_175f64.powi(2) * (g.ei / (g.mass * l.powi(4))).sqrt();
    let t1 = PI / 2.0 * (g.gj / (g.inertia * l * l)).sqrt();
    // Hermite bending elements are exact to ~1e-7 here
    assert!(rel(w[0], b1) < 1e-6, "bending 1: {} vs {b1}", w[0]);
    assert!(rel(w[3], b2) < 1e-5, "bending 2: {} vs {b2}", w[3]);
    // linear torsion elements overestimate by the known (beta h)^2 / 24, beta = (2n - 1) pi / 2L
    let h = l / g.elements as f64;
    for (n, got) in [(1.0, w[1]), (2.0, w[2])] {
        let want = (2.0 * n - 1.0) * t1;
        let beta = (2.0 * n - 1.0) * PI / (2.0 * l);
        let err = got / want - 1.0;
        let theory = (beta * h).powi(2) / 24.0;
        assert!(err > 0.0 && (err - theory).abs() < 0.02 * theory, "torsion {n}: {got} vs {want}, error {err:e} vs O(h^2) {theory:e}");
    }
}

#[test]
fn pk_flutter_matches_the_published_strip_theory_result() {
    let model = Goland::default().model().unwrap();
    assert_eq!(model.n(), 10);
    let (v, w) = flutter_v(&model, &settings(&model, Method::PK, Windows::Full));
    // Goland wing, strip theory, sea level: about 450 ft/s at about 70 rad/s
    assert!(rel(v, 450.0) < 0.015, "V_F {v} ft/s");
    assert!(rel(w, 70.0) < 0.015, "omega_F {w} rad/s");
    // the k-method agrees (same table, same zero-damping condition)
    let (vk, wk) = flutter_v(&model, &settings(&model, Method::K, Windows::Full));
    assert!(rel(vk, v) < 2e-3 && rel(wk, w) < 2e-3, "k-method {vk}, {wk}");
}

#[test]
fn si_and_us_give_the_same_physical_flutter_point() {
    let us = Goland::default().model().unwrap();
    let si = Goland { units: Units::SI, ..Default::default() }.model().unwrap();
    let (vu, wu) = flutter_v(&us, &settings(&us, Method::PK, Windows::Full));
    let (vs, ws) = flutter_v(&si, &settings(&si, Method::PK, Windows::Full));
    assert!(rel(vs, vu * 0.3048) < 1e-6, "SI {vs} m/s vs US {vu} ft/s");
    assert!(rel(ws, wu) < 1e-6);
    assert!(rel(si.density.unwrap(), 1.2256) < 1e-3);
}

#[test]
fn control_and_gust_columns_follow_thin_airfoil_and_sears_at_k_zero() {
    let g = Goland { control_surface: true, gust: true, ..Default::default() };
    let model = g.model().unwrap();
    assert_eq!((model.n(), model.ncols()), (10, 12));
    assert_eq!(model.control_columns(), vec![10]);
    assert_eq!(model.gust_columns(), vec![11]);
    let bm = g.beam_modes().unwrap();
    let b = g.chord / 2.0;
    let a = 2.0 * g.ea - 1.0;
    let q0 = &model.aero[0].q[0];
    assert_eq!(model.aero[0].k[0], 0.0);
    // Independent route: trapezoidal span integrals of the nodal mode shapes (vs the code's
    // Gauss quadrature of the element interpolation), with thin-airfoil section forces.
    let n_el = g.elements;
    let le = g.span / n_el as f64;
    let node = |m: usize, n: usize, c: usize| if n == 0 { 0.0 } else { bm.shapes[(3 * (n - 1) + c, m)] };
    let trap = |m: usize, c: usize, from: usize| (from..n_el).map(|e| 0.5 * le * (node(m, e, c) + node(m, e + 1, c))).sum::<f64>();
    let th = (-(2.0 * FLAP_HINGE - 1.0)).acos();
    let cl = 2.0 * (PI - th + th.sin());
    let cm4 = -0.5 * th.sin() * (1.0 - th.cos());
    let start = (FLAP_START * n_el as f64).round() as usize;
    for m in 0..2 {
        // per unit span and unit deflection: L = q_D 2b Cl, M_ea = q_D 4b^2 Cm_c/4 + (a + 1/2) b L
        let (ih, it) = (trap(m, 0, start), trap(m, 2, start));
        let lift = 2.0 * b * cl;
        let mom = 4.0 * b * b * cm4 + (a + 0.5) * b * lift;
        let want = -lift * ih + mom * it;
        let got = q0[(m, 10)];
        assert!(got.im.abs() < 1e-12 && rel(got.re, want) < 2e-3, "mode {m}: flap column {got} vs {want}");
        // gust: a steady gust angle is a uniform angle of attack, Cl = 2 pi
        let (ih, it) = (trap(m, 0, 0), trap(m, 2, 0));
        let lift = 2.0 * b * 2.0 * PI;
        let want = -lift * ih + (a + 0.5) * b * lift * it;
        let got = q0[(m, 11)];
        assert!(got.im.abs() < 1e-12 && rel(got.re, want) < 2e-3, "mode {m}: gust column {got} vs {want}");
    }
    // the gust column's k dependence is Sears' function: Q_g(k) / Q_g(0) = S(k)
    for (ik, &k) in model.aero[0].k.iter().enumerate().step_by(10) {
        let r = model.aero[0].q[ik][(0, 11)] / q0[(0, 11)];
        assert!((r - sears(k)).norm() < 1e-12, "k = {k}: {r} vs S = {}", sears(k));
    }
    // control and gust columns do not change the open-loop flutter point
    let plain = Goland::default().model().unwrap();
    let (v1, _) = flutter_v(&model, &settings(&model, Method::PK, Windows::Full));
    let (v0, _) = flutter_v(&plain, &settings(&plain, Method::PK, Windows::Full));
    assert!(rel(v1, v0) < 1e-12);
}
