//! The BAH plane (MSC Nastran SOL 145): import, and p-k against the f06 flutter summary.
mod common;
use common::*;
use flutterlab::flutter::{self, Method, Windows};
use flutterlab::model::{ModeKind, SweepKind};
use num_complex::Complex64 as C64;

#[test]
fn import_reads_structure_aero_and_sweep() {
    let m = bah_model();
    assert_eq!(m.n(), 10);
    assert_eq!(m.reference_length, 2.0);
    assert_eq!(m.density, Some(1.225));
    assert_eq!(m.modes.iter().filter(|x| x.kind == ModeKind::Rigid).count(), 2);
    assert_eq!(m.aero.len(), 2);
    assert_eq!(m.aero[1].mach, 0.2);
    assert_eq!(m.aero[1].k, vec![0.001, 0.05, 0.1, 0.2, 0.5, 1.0, 1.2, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 10.0]);
    // generalized stiffness of mode 3 after augmentation: 2.377467E+02; mode 10: 1.262809E+05
    assert_eq!(m.stiffness[(2, 2)], 237.7467);
    assert_eq!(m.stiffness[(9, 9)], 126280.9);
    // first matrix of the op4 is Mach 0.0, k = 0.001; its (1,1) entry
    assert_eq!(m.aero[0].q[0][(0, 0)].re, -7.207785778e-4);
    // the 9th matrix of the file is Mach 0.2, k = 0.001 (card 1 Mach 0.2 follows card 1 Mach 0.0)
    assert_eq!(m.aero[1].k[0], 0.001);
    let s = m.sweep.as_ref().unwrap();
    assert_eq!((s.kind, s.from, s.to, s.mach, s.density), (SweepKind::Velocity, 30.0, 450.0, Some(0.2), Some(1.225)));
}

#[test]
fn pk_reproduces_the_nastran_flutter_summary() {
    let m = bah_model();
    let mut s = settings(&m, Method::PK, Windows::Full);
    s.mach = Some(0.2);
    let an = flutter::analyze(&m, &s).unwrap();
    let f = an.flutter_point().unwrap();
    let hz = f.frequency / (2.0 * std::f64::consts::PI);
    assert!(rel(f.velocity, 394.03) < 3e-3, "V = {}", f.velocity);
    assert!(rel(hz, 3.178) < 3e-3, "f = {hz}");
    assert_eq!(f.kind, flutter::CrossingKind::Onset);
    assert!((f.k - 0.101).abs() < 1e-3);
    // the two air-free modes (5 and 10, 1-based) never flutter
    // (8.7026 Hz and 56.557 Hz: the air does not load them)
    for x in &an.flutter {
        let fx = x.frequency / (2.0 * std::f64::consts::PI);
        assert!((fx - 8.7026).abs() > 1e-3 && (fx - 56.557).abs() > 1e-3, "unloaded mode reported at {fx} Hz");
    }
    // the k-method is exact at g = 0 and must agree with p-k on the same interpolated table
    s.method = Method::K;
    let fk = flutter::analyze(&m, &s).unwrap().flutter_point().unwrap().clone();
    assert!(rel(fk.velocity, f.velocity) < 1e-4, "k {} vs p-k {}", fk.velocity, f.velocity);
}

#[test]
fn pk_damping_at_the_f06_velocities() {
    // f06 rows either side of the crossing: V = 392.069 (g = -0.00149) and V = 406.552
    // (g = +0.00952); p-k with the default cubic spline gives them within 3e-4
    let m = bah_model();
    let mut s = settings(&m, Method::PK, Windows::Full);
    s.mach = Some(0.2);
    s.sweep.from = 392.069;
    s.sweep.to = 406.552;
    s.sweep.points = 2;
    let an = flutter::analyze(&m, &s).unwrap();
    let f = an.flutter_point().unwrap();
    let br = &an.branches[f.branch];
    let g0 = flutter::damping(br.roots[0].p);
    let g1 = flutter::damping(br.roots[1].p);
    assert!((g0 - -0.00149).abs() < 3e-4, "g(392.069) = {g0}");
    assert!((g1 - 0.00952).abs() < 3e-4, "g(406.552) = {g1}");
}

#[test]
fn pade_roots_satisfy_the_transfer_function_form() {
    // every state-space root p of the Padé system makes P(p) = M p^2 + B p + K - q_D Q(pb/V)
    // singular: check the smallest singular value relative to the matrix size. A root at a
    // lag's pole p = -beta V / b (a lag state that no mode excites) is a root of the state
    // space where the transfer form has a pole, not a zero: it is counted apart.
    let m = bah_model();
    let block = &m.aero[1];
    let st = flutter::Structure::new(&m);
    let fitp = flutterlab::fit::pade(&m, block, 4, None, None).unwrap();
    let c = flutter::Condition { velocity: 300.0, density: 1.225 };
    let poles: Vec<f64> = fitp.betas.iter().map(|b| -b * c.velocity / st.reference_length).collect();
    let sys = flutter::System::Pade { fit: fitp };
    let roots = sys.roots(&st, &c, None).unwrap();
    assert_eq!(sys.order(m.n()), 60);
    assert!(roots.len() >= 10);
    let (mut checked, mut at_poles) = (0, 0);
    for r in roots.iter().filter(|r| r.p.norm() > 1e-6 && r.p.norm() < 400.0) {
        if poles.iter().any(|&q| (r.p - q).norm() <= 1e-9 * q.abs()) {
            at_poles += 1;
            continue;
        }
        let p = sys.transfer(&st, &c, r.p);
        let ratio = common::singular_ratio(&p);
        assert!(ratio < 1e-9, "p = {}: sigma_min / sigma_max = {ratio:e}", r.p);
        checked += 1;
    }
    assert!(checked >= 10 && at_poles <= poles.len() * m.n(), "{checked} roots checked, {at_poles} at the lag poles");
}

#[test]
fn nonpade_roots_satisfy_the_quadratic() {
    let m = bah_model();
    let block = &m.aero[1];
    let st = flutter::Structure::new(&m);
    let w = flutter::seed_windows(&m, block, 394.0);
    let fit = flutterlab::fit::nonpade(&m, block, &flutterlab::fit::NonPadeOptions { windows: w, real_coefficients: false, zero_c0: vec![] }).unwrap();
    let c = flutter::Condition { velocity: 394.0, density: 1.225 };
    let q = flutter::System::nonpade_quadratic(&st, &fit, &c);
    for e in q.eigenpairs().unwrap() {
        assert!(q.backward_error(e.p, &e.x) < 1e-10);
    }
}

#[test]
fn every_pk_root_is_a_converged_root_of_its_own_pk_equation() {
    // p-k follows each root by Newton steps (the full eigenproblem only as a fallback): every
    // root it reports, at every velocity, must solve the p-k equation at its own k = Im p b / V,
    // `[M p^2 + (B - rho V b Q^I(k) / (2k)) p + K - q_D Q^R(k)] x = 0`, built here from the
    // interpolated table independently of the library's p-k code
    let m = bah_model();
    let mut s = settings(&m, flutterlab::flutter::Method::PK, flutterlab::flutter::Windows::Full);
    s.mach = Some(0.2);
    let an = flutterlab::flutter::analyze(&m, &s).unwrap();
    let block = &m.aero[1];
    let interp = flutterlab::interp::Interpolant::new(&block.k, &block.q, s.spline);
    let n = m.n();
    let mut checked = 0;
    for (b, br) in an.branches.iter().enumerate() {
        for (j, r) in br.roots.iter().enumerate() {
            let v = an.param_of(b, j);
            let k = r.p.im * m.reference_length / v;
            if k < block.k[1] {
                continue; // below the table's first positive k the library holds Q^I / k (documented)
            }
            let q = interp.eval(k);
            let (rho, bref) = (s.sweep.density, m.reference_length);
            let p = r.p;
            let mat = nalgebra::DMatrix::from_fn(n, n, |a, c| {
                let z = q[(a, c)];
                let mm = C64::new(m.mass[(a, c)], 0.0);
                let bb = C64::new(m.damping[(a, c)] - 0.5 * rho * v * bref * z.im / k, 0.0);
                let kk = C64::new(m.stiffness[(a, c)] - 0.5 * rho * v * v * z.re, 0.0);
                mm * p * p + bb * p + kk
            });
            let ratio = common::singular_ratio(&mat);
            assert!(ratio <= 1e-8, "branch {b} at V = {v}: p = {p}, sigma_min / sigma_max = {ratio:e}");
            checked += 1;
        }
    }
    assert!(checked >= 400, "{checked} roots checked");
}
