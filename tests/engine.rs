//! The sweep engine's continuation against the full eigensolve at every sweep point: the BAH
//! plane (two Mach blocks, three densities), a 12-mode Goland wing and a typical section, along
//! the sweep and over random perturbations of the windows (the live page's drag, continued from
//! the previous frame).
mod common;
use common::*;
use flutterlab::examples::goland::Goland;
use flutterlab::fit::{self, NonPadeOptions, Window};
use flutterlab::flutter::{self, Engine, Root, Structure, System};
use flutterlab::Model;

/// Every root of `full` has one in `cont` within 1e-9 of its size, one to one, with its
/// eigenvector (a drag's frame by the rank-one form: [`same_roots_rank_one`]).
fn same_roots(full: &[Vec<Root>], cont: &[Vec<Root>], scale: f64, what: &str) {
    same_roots_with(full, cont, scale, what, 0)
}

/// [`same_roots`] for a frame whose points the rank-one form continued: their eigenvectors are
/// the base frame's but at the first point (the roots are exact, the vectors at least
/// CONTINUE_MAC-correlated).
fn same_roots_rank_one(full: &[Vec<Root>], cont: &[Vec<Root>], scale: f64, what: &str) {
    same_roots_with(full, cont, scale, what, 1)
}

fn same_roots_with(full: &[Vec<Root>], cont: &[Vec<Root>], scale: f64, what: &str, exact_vectors_to: usize) {
    assert_eq!(full.len(), cont.len());
    for (j, (a, b)) in full.iter().zip(cont).enumerate() {
        assert_eq!(a.len(), b.len(), "{what}: point {j}: {} roots in full, {} continued", a.len(), b.len());
        let mut used = vec![false; b.len()];
        for r in a {
            let (i, d) = b.iter().enumerate().filter(|(i, _)| !used[*i]).map(|(i, q)| (i, (q.p - r.p).norm())).min_by(|x, y| x.1.partial_cmp(&y.1).unwrap()).unwrap();
            used[i] = true;
            assert!(d <= 1e-9 * (r.p.norm() + 1e-6 * scale), "{what}: point {j}: root {} continued as {} (|dp| = {d:e})", r.p, b[i].p);
            let least = if exact_vectors_to == 0 || j < exact_vectors_to { 1.0 - 1e-9 } else { flutter::CONTINUE_MAC };
            assert!(flutter::mac(&r.x, &b[i].x) > least, "{what}: point {j}: eigenvector of {} (MAC {})", r.p, flutter::mac(&r.x, &b[i].x));
        }
    }
}

fn fit_for(model: &Model, block: usize, w: &[Window]) -> System {
    let opts = NonPadeOptions { windows: w.to_vec(), real_coefficients: false, zero_c0: vec![] };
    System::NonPade { fit: fit::nonpade(model, &model.aero[block], &opts).unwrap() }
}

fn check_model(model: &Model, mach: f64, density: Option<f64>, what: &str, perturb: usize) {
    let mut s = settings(model, flutter::Method::NonPade, flutter::Windows::Auto);
    s.mach = Some(mach);
    if let Some(r) = density {
        s.sweep.density = r;
    }
    s.sweep.points = 50;
    let bi = model.block_index(s.mach).unwrap();
    let block = &model.aero[bi];
    let st = Structure::new(model);
    let params = s.sweep.values();
    let mut w = flutter::analyze(model, &s).unwrap().windows;
    let mut full = Engine::new();
    full.full_only = true;
    let mut eng = Engine::new();
    let sys = fit_for(model, bi, &w);
    let a = full.sweep(&st, &sys, &s.sweep, &params).unwrap();
    let b = eng.sweep(&st, &sys, &s.sweep, &params).unwrap();
    same_roots(&a, &b, st.omega_scale, what);
    println!("{what}: along the sweep {:?}", eng.stats);
    assert!(eng.stats.continued > params.len() / 2, "{what}: continuation hardly used: {:?}", eng.stats);
    // the drag: one row's window moves to random tabular k, the engine continues from its
    // previous frame
    let ks = &block.k;
    let mut seed = 0x853c49e6748fea9bu64;
    let mut rnd = |m: usize| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % m as u64) as usize
    };
    let mut frames = 0;
    for _ in 0..perturb {
        let row = rnd(model.n());
        let lo = rnd(ks.len() - 2);
        let hi = (lo + 2 + rnd(ks.len() - lo - 2)).min(ks.len() - 1);
        w[row] = (ks[lo], ks[hi]);
        let sys = fit_for(model, bi, &w);
        let a = full.sweep(&st, &sys, &s.sweep, &params).unwrap();
        let b = eng.sweep(&st, &sys, &s.sweep, &params).unwrap();
        let check = if eng.stats.rank_one > 0 { same_roots_rank_one } else { same_roots };
        check(&a, &b, st.omega_scale, &format!("{what}, row {row} window {:?}", w[row]));
        frames += eng.stats.from_frame;
        println!("{what}: drag {:?}", eng.stats);
    }
    if perturb > 0 {
        assert!(frames > 0, "{what}: no point was continued from the previous frame");
        // the mouse's walk on the page: k_max of one row across every tabular k, down to just
        // above its k_min and back up, one tabular k a frame (wide windows move the roots below
        // the real axis far between frames, where the lists lose the frame's order)
        let row = rnd(model.n());
        let lo = w[row].0;
        let up: Vec<f64> = ks.iter().copied().filter(|&k| k > lo).skip(1).collect();
        let mut rank_one = 0;
        for &hi in up.iter().rev().chain(up.iter()) {
            w[row].1 = hi;
            let sys = fit_for(model, bi, &w);
            let a = full.sweep(&st, &sys, &s.sweep, &params).unwrap();
            let b = eng.sweep(&st, &sys, &s.sweep, &params).unwrap();
            let check = if eng.stats.rank_one > 0 { same_roots_rank_one } else { same_roots };
            check(&a, &b, st.omega_scale, &format!("{what}, walk of row {row}, window {:?}", w[row]));
            rank_one += eng.stats.rank_one;
        }
        // (a walk of one row after its first step is a rank-one change of the frame before)
        assert!(rank_one > 0, "{what}: the walk never used the rank-one form");
    }
}

#[test]
fn bah_continuation_equals_the_full_solve() {
    let m = bah_model();
    check_model(&m, 0.2, None, "BAH M0.2", 25);
    check_model(&m, 0.0, Some(0.5), "BAH M0 rho 0.5", 10);
    check_model(&m, 0.2, Some(0.3), "BAH M0.2 rho 0.3", 10);
}

#[test]
fn goland_and_typical_section_continuation_equals_the_full_solve() {
    let g = Goland { modes: 12, elements: 24, ..Default::default() }.model().unwrap();
    check_model(&g, g.aero[0].mach, None, "Goland 12 modes", 10);
    let t = flutterlab::examples::typical::typical_section();
    check_model(&t, t.aero[0].mach, None, "typical section", 10);
    // more reported roots than a rank-one frame's audit checks by Newton (engine::AUDIT_ROOTS)
    let g = Goland { modes: 24, elements: 48, ..Default::default() }.model().unwrap();
    check_model(&g, g.aero[0].mach, None, "Goland 24 modes", 4);
}

/// A small window move continues nearly every point from the previous frame.
#[test]
fn a_small_drag_continues_from_the_previous_frame() {
    let m = bah_model();
    let mut s = settings(&m, flutter::Method::NonPade, flutter::Windows::Auto);
    s.mach = Some(0.2);
    s.sweep.points = 50;
    let bi = m.block_index(s.mach).unwrap();
    let st = Structure::new(&m);
    let params = s.sweep.values();
    let mut w = flutter::analyze(&m, &s).unwrap().windows;
    let mut eng = Engine::new();
    eng.sweep(&st, &fit_for(&m, bi, &w), &s.sweep, &params).unwrap();
    w[2].1 *= 1.02;
    let sys = fit_for(&m, bi, &w);
    let b = eng.sweep(&st, &sys, &s.sweep, &params).unwrap();
    let mut full = Engine::new();
    full.full_only = true;
    same_roots(&full.sweep(&st, &sys, &s.sweep, &params).unwrap(), &b, st.omega_scale, "BAH small drag");
    assert!(eng.stats.from_frame >= params.len() * 3 / 4, "{:?}", eng.stats);
}

/// The sweep's segments give the same roots on one thread as on several (each starts with its
/// own full solve), bit for bit, on a model large enough to use threads.
#[test]
fn threads_do_not_change_the_roots() {
    let g = Goland { modes: flutter::PARALLEL_MIN_ROWS, elements: 32, ..Default::default() }.model().unwrap();
    let mut s = settings(&g, flutter::Method::NonPade, flutter::Windows::Full);
    s.sweep.points = 50;
    let bi = g.block_index(s.mach).unwrap();
    let w = flutter::full_windows(&g, &g.aero[bi]);
    let sys = fit_for(&g, bi, &w);
    let st = Structure::new(&g);
    let params = s.sweep.values();
    let run = |t: usize| {
        let mut e = Engine::new();
        e.threads = t;
        e.sweep(&st, &sys, &s.sweep, &params).unwrap()
    };
    let (one, two) = (run(1), run(2));
    for (a, b) in one.iter().zip(&two) {
        assert_eq!(a.iter().map(|r| r.p).collect::<Vec<_>>(), b.iter().map(|r| r.p).collect::<Vec<_>>());
    }
}

/// The drag's continuation on models and conditions the other checks do not use: HA145B (the
/// workplace's shared data, when present), a Goland wing of another stiffness and mass at a
/// lower density, typical sections with the elastic axis and the mass ratio moved, a flap
/// section.
#[test]
fn other_models_continuation_equals_the_full_solve() {
    if let Some(m) = common::ha145b("other_models_continuation_equals_the_full_solve") {
        check_model(&m, m.aero[0].mach, Some(1.1468e-7), "HA145B", 10);
    }
    let g = Goland { modes: 8, elements: 24, ei: 1.4e7, gj: 1.2e6, mass: 0.9, ..Default::default() }.model().unwrap();
    check_model(&g, g.aero[0].mach, Some(0.0015), "Goland 8 modes, other stiffness, rho 0.0015", 10);
    // (a = 0.1, mu = 60: a root rises from 10 rad/s below the real axis to Re p = +41 within
    // one segment; an engine that carried only a band of 0.1 omega_scale below the axis would
    // find it 7 points late)
    for (a, mu, x, sigma) in [(-0.4, 10.0, 0.2, 0.4), (0.1, 60.0, 0.05, 0.4), (0.3, 40.0, 0.1, 0.8), (-0.1, 100.0, 0.02, 0.2), (0.2, 5.0, 0.3, 0.6)] {
        let t = flutterlab::examples::typical::TypicalSection { a, mu, x_theta: x, sigma, ..Default::default() }.model().unwrap();
        check_model(&t, t.aero[0].mach, None, &format!("typical section a {a} mu {mu} x_theta {x} sigma {sigma}"), 10);
    }
    let f = flutterlab::examples::typical::TypicalSection { flap: Some(Default::default()), ..Default::default() }.model().unwrap();
    check_model(&f, f.aero[0].mach, None, "typical section with a flap", 10);
}
