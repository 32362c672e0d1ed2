//! The typical section's trailing-edge flap (Theodorsen's T-functions) and Sears' gust function,
//! checked against limits they must meet by independent routes: thin-airfoil theory at k = 0,
//! the kinematics of a full-chord flap, and the exact zero-damping solve of the 3-DOF section.
mod common;
use common::*;
use flutterlab::examples::typical::{sears, Flap};
use flutterlab::examples::{theodorsen, TypicalSection};
use flutterlab::flutter::{Method, Windows};
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

fn section(c: f64) -> TypicalSection {
    TypicalSection { flap: Some(Flap { c, ..Flap::default() }), ..Default::default() }
}

#[test]
fn steady_flap_lift_and_moment_equal_thin_airfoil_theory() {
    // Thin-airfoil theory in Glauert's angle: hinge at x/c = (1 - cos th)/2, i.e. c = -cos th.
    // dCl/dbeta = 2 (pi - th + sin th); dCm_c/4 / dbeta = -sin th (1 - cos th) / 2.
    for c in [-0.5, 0.0, 0.4, 0.6, 0.9] {
        for a in [-0.4, -0.2, 0.1] {
            let ts = TypicalSection { a, ..section(c) };
            let q = ts.q_full(0.0);
            let th = (-c).acos();
            let b2 = ts.b * ts.b;
            // row 0 is b P / q_D with P positive down: lift L = -P, Cl = L / (q_D 2b)
            let cl = -q[(0, 2)].re / (2.0 * b2);
            let cl_thin = 2.0 * (PI - th + th.sin());
            assert!((cl - cl_thin).abs() < 1e-12 * cl_thin, "c = {c}: Cl_beta {cl} vs {cl_thin}");
            // moment about the quarter chord, (a + 1/2) b ahead of the axis: M_c/4 = M_a + (a + 1/2) b P
            let cm = (q[(1, 2)].re + (a + 0.5) * q[(0, 2)].re) / (4.0 * b2);
            let cm_thin = -0.5 * th.sin() * (1.0 - th.cos());
            assert!((cm - cm_thin).abs() < 1e-12, "c = {c}, a = {a}: Cm_beta {cm} vs {cm_thin}");
            assert!(q[(0, 2)].im.abs() < 1e-15 && q[(1, 2)].im.abs() < 1e-15);
        }
    }
}

#[test]
fn a_full_chord_flap_is_a_pitch_about_the_leading_edge() {
    // c = -1: beta rotates the whole chord about x = -b, which is pitch theta = beta plus a
    // plunge h/b = (a + 1) beta; its hinge moment is the pitching moment about x = -b,
    // M_a + (a + 1) b P. This ties every T-function entry to Theodorsen's 2-DOF terms.
    for a in [-0.4, -0.2, 0.3] {
        let ts = TypicalSection { a, ..section(-1.0) };
        for k in [0.0, 0.05, 0.3, 1.0, 2.5] {
            let q = ts.q_full(k);
            for r in 0..2 {
                let want = q[(r, 1)] + (a + 1.0) * q[(r, 0)];
                assert!((q[(r, 2)] - want).norm() < 1e-12 * (1.0 + want.norm()), "a = {a}, k = {k}, column Q[{r}][beta] {} vs {want}", q[(r, 2)]);
            }
            for col in 0..3 {
                let want = q[(1, col)] + (a + 1.0) * q[(0, col)];
                assert!((q[(2, col)] - want).norm() < 1e-12 * (1.0 + want.norm()), "a = {a}, k = {k}, row Q[beta][{col}] {} vs {want}", q[(2, col)]);
            }
        }
    }
}

#[test]
fn a_vanishing_flap_leaves_the_two_dof_forces() {
    // the 2 x 2 block never depends on the flap; the flap column vanishes like the square root
    // of the flap chord (thin airfoil: Cl_beta ~ 4 sqrt(2 eps) for a flap of eps semichords)
    let two = TypicalSection::default();
    let (e1, e2) = (1e-10, 1e-12);
    for k in [0.0, 0.2, 1.0] {
        let q1 = section(1.0 - e1).q_full(k);
        let q3 = section(1.0 - e2).q_full(k);
        let q2 = two.q(k);
        for i in 0..2 {
            for j in 0..2 {
                assert!((q3[(i, j)] - q2[(i, j)]).norm() < 1e-12);
            }
            let ratio = q1[(i, 2)].norm() / q3[(i, 2)].norm();
            assert!((ratio - 10.0).abs() < 0.01, "k = {k}, row {i}: flap column ratio {ratio}, expected sqrt(100)");
        }
    }
}

#[test]
fn three_dof_pk_matches_the_exact_zero_damping_solve() {
    // the classic 3-DOF case with a flap mode below the pitch mode
    for wb in [300.0, 150.0] {
        let ts = TypicalSection { flap: Some(Flap { omega_beta: wb, ..Flap::default() }), ..Default::default() };
        let model = ts.model().unwrap();
        assert_eq!(model.n(), 3);
        let (vpk, wpk) = flutter_v(&model, &settings(&model, Method::PK, Windows::Full));
        let (ue, we, _) = ts.exact_flutter().unwrap();
        assert!(rel(vpk, ue) < 1e-3, "omega_beta {wb}: p-k {vpk} vs exact {ue}");
        assert!(rel(wpk, we) < 1e-3, "omega_beta {wb}: p-k {wpk} vs exact {we}");
    }
}

#[test]
fn the_flap_as_control_column_keeps_the_two_dof_flutter() {
    let mut ts = section(0.2);
    ts.flap.as_mut().unwrap().as_control = true;
    let model = ts.model().unwrap();
    assert_eq!((model.n(), model.ncols()), (2, 3));
    assert_eq!(model.control_columns(), vec![2]);
    let (v, _) = flutter_v(&model, &settings(&model, Method::PK, Windows::Full));
    let (ue, _, _) = TypicalSection::default().exact_flutter().unwrap();
    assert!(rel(v, ue) < 1e-3, "open loop with a control column: {v} vs {ue}");
}

#[test]
fn sears_function_matches_its_hankel_form() {
    // Independent route: S(k) = 2 / (pi k [H0(k) - i H1(k)]) with H_n = J_n - i Y_n.
    for k in [0.01, 0.1, 0.5, 1.0, 3.0] {
        let h0 = C64::new(libm::j0(k), -libm::y0(k));
        let h1 = C64::new(libm::j1(k), -libm::y1(k));
        let s = C64::new(2.0, 0.0) / (PI * k * (h0 - C64::new(0.0, 1.0) * h1));
        assert!((sears(k) - s).norm() < 1e-12, "S({k}) = {} vs {s}", sears(k));
    }
    assert_eq!(sears(0.0), C64::new(1.0, 0.0));
    // at k = 0 both Sears and Theodorsen are 1: a steady gust is a steady angle of attack
    assert_eq!(theodorsen(0.0), sears(0.0));
}
