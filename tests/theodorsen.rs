//! Theodorsen's function and the typical section: p-k, the k-method, the non-Padé fit and a
//! direct zero-damping solve with the analytic C(k).
mod common;
use common::*;
use flutterlab::examples::{theodorsen, TypicalSection};
use flutterlab::flutter::{self, Method, Windows};
use num_complex::Complex64 as C64;

#[test]
fn theodorsen_function_matches_tabulated_values() {
    let cases = [
        (0.05, C64::new(0.909009, -0.130644)),
        (0.1, C64::new(0.831924, -0.172302)),
        (0.2, C64::new(0.727580, -0.188624)),
        (0.5, C64::new(0.597936, -0.150710)),
        (1.0, C64::new(0.539435, -0.100273)),
    ];
    for (k, c) in cases {
        let z = theodorsen(k);
        assert!((z.re - c.re).abs() < 5e-7 && (z.im - c.im).abs() < 5e-7, "C({k}) = {z}, expected {c}");
    }
    assert_eq!(theodorsen(0.0), C64::new(1.0, 0.0));
    // large k: C -> 1/2
    assert!((theodorsen(200.0) - C64::new(0.5, 0.0)).norm() < 2e-3);
}

#[test]
fn pk_and_k_method_agree_and_match_the_exact_solve() {
    let ts = TypicalSection::default();
    let model = ts.model().unwrap();
    let (vpk, wpk) = flutter_v(&model, &settings(&model, Method::PK, Windows::Full));
    let (vk, wk) = flutter_v(&model, &settings(&model, Method::K, Windows::Full));
    assert!(rel(vpk, vk) < 1e-4, "p-k {vpk} vs k {vk}");
    assert!(rel(wpk, wk) < 1e-4, "p-k {wpk} vs k {wk}");
    let (ue, we, _) = ts.exact_flutter().unwrap();
    // the table is dense enough (k step 0.02) for p-k on it to lie within 0.1% of exact
    assert!(rel(vpk, ue) < 1e-3, "p-k {vpk} vs exact {ue}");
    assert!(rel(wpk, we) < 1e-3, "p-k {wpk} vs exact {we}");
    // Hodges & Pierce: U_F ~ 2.18 b w_theta, w_F ~ 0.65 w_theta
    assert!((ue / (ts.b * ts.omega_theta) - 2.18).abs() < 0.01, "U_F / b w = {}", ue / (ts.b * ts.omega_theta));
    assert!((we / ts.omega_theta - 0.65).abs() < 0.01, "w_F / w = {}", we / ts.omega_theta);
}

#[test]
fn nonpade_over_a_tight_window_lands_within_0_05_percent() {
    let ts = TypicalSection::default();
    let model = ts.model().unwrap();
    let (vpk, wpk) = flutter_v(&model, &settings(&model, Method::PK, Windows::Full));
    // tight window around the flutter reduced frequency k_F ~ 0.297
    let w = vec![(0.26, 0.34); 2];
    let (v, f) = flutter_v(&model, &settings(&model, Method::NonPade, Windows::Given(w)));
    assert!(rel(v, vpk) < 5e-4, "non-Padé {v} vs p-k {vpk}");
    assert!(rel(f, wpk) < 5e-4, "non-Padé {f} vs p-k {wpk}");
    // the seed's point: fitting over all k is worse than the tight window
    let (vfull, _) = flutter_v(&model, &settings(&model, Method::NonPade, Windows::Full));
    assert!(rel(vfull, vpk) > 5.0 * rel(v, vpk));
}

#[test]
fn dynamic_pressure_sweep_finds_the_same_flutter_point() {
    let ts = TypicalSection::default();
    let model = ts.model().unwrap();
    let (vpk, _) = flutter_v(&model, &settings(&model, Method::PK, Windows::Full));
    let qf = 0.5 * ts.density * vpk * vpk;
    // at V = V_F the density at flutter must be the model's density
    for method in [Method::PK, Method::K] {
        let mut s = settings(&model, method, Windows::Full);
        s.sweep = flutter::Sweep { kind: flutterlab::model::SweepKind::DynamicPressure, from: 0.0, to: 2.0 * qf, points: 40, density: ts.density, velocity: vpk, altitude: None };
        let an = flutter::analyze(&model, &s).unwrap();
        let f = an.flutter_point().expect("flutter");
        assert!(rel(f.dynamic_pressure, qf) < 2e-4, "{method:?}: q_F {} vs {qf}", f.dynamic_pressure);
        assert!(rel(f.density, ts.density) < 2e-4);
    }
}

#[test]
fn flutter_speed_scales_with_mass_ratio_like_the_exact_solve() {
    // a teacher's check: heavier sections flutter faster; p-k follows the exact answer
    for mu in [10.0, 40.0] {
        let ts = TypicalSection { mu, ..Default::default() };
        let model = ts.model().unwrap();
        let (vpk, _) = flutter_v(&model, &settings(&model, Method::PK, Windows::Full));
        let (ue, _, _) = ts.exact_flutter().unwrap();
        assert!(rel(vpk, ue) < 1e-3, "mu = {mu}: p-k {vpk} vs exact {ue}");
    }
}

#[test]
fn pk_divergence_matches_the_static_formula() {
    // static: [K - q Re Q(0)] singular; for the typical section Q_hh(0) = Q_th(0) = 0, so
    // q_div = K_tt / Q_tt(0) = K_tt / (4 pi b^2 (a + 1/2))
    let ts = TypicalSection::default();
    let model = ts.model().unwrap();
    let q0 = ts.q(0.0);
    assert!(q0[(0, 0)].norm() < 1e-15 && q0[(1, 0)].norm() < 1e-15);
    let qdiv = model.stiffness[(1, 1)] / q0[(1, 1)].re;
    let vdiv = (2.0 * qdiv / ts.density).sqrt();
    let mut s = settings(&model, Method::PK, Windows::Full);
    s.sweep.to = 1.5 * vdiv;
    let an = flutter::analyze(&model, &s).unwrap();
    let d = an.divergence.first().expect("a divergence point");
    assert!(rel(d.velocity, vdiv) < 1e-6, "V_div {} vs {vdiv}", d.velocity);
    assert!(rel(d.dynamic_pressure, qdiv) < 1e-6);
}

#[test]
fn k_method_reports_the_static_divergence_too() {
    let ts = TypicalSection::default();
    let model = ts.model().unwrap();
    let vdiv = (2.0 * model.stiffness[(1, 1)] / ts.q(0.0)[(1, 1)].re / ts.density).sqrt();
    let mut s = settings(&model, Method::K, Windows::Full);
    s.sweep.to = 450.0;
    let b = flutter::analyze(&model, &s).unwrap();
    assert_eq!(b.divergence.len(), 1);
    assert!(rel(b.divergence[0].velocity, vdiv) < 1e-6);
}

/// A light section stiff in pitch (mu = 6.9, sigma = 1.24) flutters at k_F of about 2.4, above
/// the default table's last k = 2, where every method would extrapolate: the generator's table
/// reaches 1.25 k_F ([`TypicalSection::cover_flutter_k`]), and on it p-k lands on the analytic
/// zero-damping solve and the non-Padé method with automatic windows on p-k. A section whose
/// flutter k lies inside the table keeps its table.
#[test]
fn a_light_section_gets_a_table_past_its_flutter_k() {
    let mut ts = TypicalSection { a: -0.2, x_theta: 0.26, mu: 6.9, r2: 0.23, sigma: 1.24, ..TypicalSection::default() };
    let (ue, we, kf) = ts.exact_flutter().unwrap();
    assert!(kf > 2.2, "k_F = {kf}");
    ts.cover_flutter_k();
    let last = *ts.k.last().unwrap();
    assert!(last >= 1.25 * kf && last < 1.25 * kf + 0.02 + 1e-9, "the table ends at k = {last}, k_F = {kf}");
    let model = ts.model().unwrap();
    let (vpk, wpk) = flutter_v(&model, &settings(&model, Method::PK, Windows::Full));
    assert!(rel(vpk, ue) < 1e-3, "p-k {vpk} vs exact {ue}");
    assert!(rel(wpk, we) < 1e-3, "p-k {wpk} vs exact {we}");
    let (v, w) = flutter_v(&model, &settings(&model, Method::NonPade, Windows::Auto));
    assert!(rel(v, vpk) < 5e-3 && rel(w, wpk) < 5e-3, "non-Padé {v}, {w} vs p-k {vpk}, {wpk}");
    let mut d = TypicalSection::default();
    d.cover_flutter_k();
    assert_eq!(d.k, TypicalSection::default().k);
}

/// A dynamic-pressure sweep from zero, as the page's sweep of that kind starts: at q_D = 0 every
/// undamped root has g = 0 to round-off, which is no recovery when the air then damps it, and
/// p-k's refinement of a crossing next to q_D = 0 must close (on this section, one of a random
/// study's, in no file of the repository: next to zero a bracket closed to |x| tol alone never
/// closes, see `numeric::brent`). The point
/// (V, rho) of the velocity sweep's flutter lies on the dynamic-pressure sweep at that V: both
/// sweeps must find it, p-k and non-Padé over full windows (one fit for both sweeps).
#[test]
fn a_dynamic_pressure_sweep_from_zero_finds_the_velocity_sweeps_flutter_point() {
    let ts = TypicalSection { a: -0.305, x_theta: 0.248, mu: 57.42, r2: 0.392, sigma: 0.87, ..Default::default() };
    let model = ts.model().unwrap();
    let rho = ts.density;
    for method in [Method::PK, Method::NonPade] {
        let by_v = settings(&model, method, Windows::Full);
        let (vf, _) = flutter_v(&model, &by_v);
        let mut by_q = by_v.clone();
        by_q.sweep.kind = flutterlab::model::SweepKind::DynamicPressure;
        by_q.sweep.velocity = vf;
        by_q.sweep.from = 0.0;
        by_q.sweep.to = rho * vf * vf;
        by_q.sweep.points = 60;
        let an = flutter::analyze(&model, &by_q).unwrap_or_else(|e| panic!("{method:?}: {e}"));
        assert!(an.flutter.iter().all(|f| f.dynamic_pressure > 1e-6 * by_q.sweep.to), "{method:?}: a crossing at q_D = 0: {:?}", an.flutter.iter().map(|f| f.dynamic_pressure).collect::<Vec<_>>());
        let f = an.flutter_point().unwrap();
        assert!(rel(f.density, rho) < 1e-6, "{method:?}: flutter density {} on the dynamic-pressure sweep at V = {vf}, {rho} on the velocity sweep", f.density);
    }
}
