//! The page's session (what the wasm bindings call) against the command-line path: the cached
//! fit with one-row refits must give the numbers a fresh analysis gives for the same windows.
mod common;
use common::*;
use flutterlab::examples::TypicalSection;
use flutterlab::flutter::{self, Method, Windows};
use flutterlab::session::Session;

#[test]
fn session_matches_fresh_analyses_after_one_row_refits() {
    let model = bah_model();
    let mut s = Session::new(model.clone()).unwrap();
    let auto = flutter::analyze(&model, &flutter::Settings::defaults(&model)).unwrap();
    assert_eq!(s.windows, auto.windows, "the page opens on the command line's automatic windows");
    let a = s.analyze().unwrap();
    let fa = a.flutter_point().unwrap();
    assert!(rel(fa.velocity, auto.flutter_point().unwrap().velocity) < 1e-12);
    // move two rows, one at a time (the drag path), then compare with a fresh fit
    let mode = fa.mode;
    s.set_window(mode, (0.05, 0.2)).unwrap();
    s.set_window(0, (0.001, 0.5)).unwrap();
    let b = s.analyze().unwrap();
    let fresh = flutter::analyze(&model, &s.settings_for(Method::NonPade, Windows::Given(s.windows.clone()))).unwrap();
    let (fb, ff) = (b.flutter_point().unwrap(), fresh.flutter_point().unwrap());
    assert!(rel(fb.velocity, ff.velocity) < 1e-12 && rel(fb.frequency, ff.frequency) < 1e-12);
    assert!(rel(fb.velocity, fa.velocity) > 1e-4, "the window change moved the point");
}

#[test]
fn a_window_with_too_few_points_is_refused_and_changes_nothing() {
    let mut s = Session::new(bah_model()).unwrap();
    let before = s.windows.clone();
    let v0 = s.analyze().unwrap().flutter_point().unwrap().velocity;
    let e = s.set_window(3, (0.05, 0.1)).unwrap_err().to_string();
    println!("{e}");
    assert!(e.contains("mode 4") || e.contains("row 3"), "{e}");
    assert!(e.contains("at least 3"), "{e}");
    assert!(s.set_window(3, (0.5, 0.2)).is_err());
    assert!(s.set_window(99, (0.05, 0.5)).is_err());
    assert_eq!(s.windows, before);
    // the same windows: the same point, to the refinement's tolerance (the second analysis is
    // continued from the first by the sweep engine, so the last digits may differ)
    let v1 = s.analyze().unwrap().flutter_point().unwrap().velocity;
    assert!(rel(v1, v0) <= flutter::REFINE_TOL, "{v1} vs {v0}");
}

#[test]
fn fit_curves_follow_the_analytic_forces_over_a_tight_window() {
    let ts = TypicalSection::default();
    let mut s = Session::new(ts.model().unwrap()).unwrap();
    s.set_window(1, (0.26, 0.34)).unwrap();
    let c = s.fit_curves(1, 1, 9).unwrap();
    assert_eq!((c.k_fit[0], c.k_fit[8]), (0.26, 0.34));
    for (k, z) in c.k_fit.iter().zip(&c.nonpade) {
        // independent route: Theodorsen's exact Q_tt(k)
        let exact = ts.q(*k)[(1, 1)];
        assert!((z - exact).norm() < 2e-4 * exact.norm(), "k = {k}: fit {z} vs exact {exact}");
    }
    assert!(c.rel_error.0 < 1e-4);
    // the view is the window widened by two tabular k on each side
    assert!((c.view.0 - 0.22).abs() < 1e-12 && (c.view.1 - 0.38).abs() < 1e-12, "{:?}", c.view);
}

/// The page's intents, as serde JSON: a window moved, a rule, the Padé range and the loop each
/// give what the command line gives for the same settings; and a second session set to the
/// first's `State` (the table worker's path) gives the same numbers for every method.
#[test]
fn intents_give_the_command_lines_numbers_and_a_state_copies_a_session() {
    use flutterlab::session::Intent;
    let model = bah_model();
    let mut s = Session::new(model.clone()).unwrap();
    let intent = |j: serde_json::Value| -> Intent { serde_json::from_value(j).unwrap() };
    let mode = s.analyze().unwrap().flutter_point().unwrap().mode;
    let an = s.apply_and_analyze(intent(serde_json::json!({"type": "window", "row": mode, "kmin": 0.1, "kmax": 0.5}))).unwrap().unwrap();
    let cli = flutter::analyze(&model, &s.settings_for(Method::NonPade, Windows::Given(s.windows.clone()))).unwrap();
    assert!(rel(an.flutter_point().unwrap().velocity, cli.flutter_point().unwrap().velocity) < 1e-9);
    // the full rule: the block's first and last k in every row, as --windows full
    s.apply(intent(serde_json::json!({"type": "rule", "rule": "full"}))).unwrap();
    let full = flutter::analyze(&model, &s.settings_for(Method::NonPade, Windows::Full)).unwrap();
    assert_eq!(s.windows, full.windows);
    let v = s.view().unwrap();
    assert_eq!(v.full, full.windows);
    assert!(v.window_points.iter().all(|&n| n == v.k.len()), "full windows hold every tabular k");
    // a refused intent changes nothing
    let before = s.state();
    assert!(s.apply(intent(serde_json::json!({"type": "window", "row": 0, "kmin": 0.05, "kmax": 0.1}))).is_err());
    assert_eq!(s.state(), before);
    // a batch, then a copy through State
    s.apply(intent(serde_json::json!({"type": "batch", "intents": [
        {"type": "window", "row": mode, "kmin": 0.05, "kmax": 0.5},
        {"type": "pade-range", "range": [0.001, 1.0]},
        {"type": "zero-c0", "col": 0, "on": true}
    ]}))).unwrap();
    let mut t = Session::new(model.clone()).unwrap();
    t.apply(Intent::State { state: s.state() }).unwrap();
    assert_eq!(t.state(), s.state());
    for m in ["nonpade", "pk", "pade:2"] {
        let (a, b) = (s.analyze_method(m, false).unwrap(), t.analyze_method(m, false).unwrap());
        let (fa, fb) = (a.flutter_point().unwrap(), b.flutter_point().unwrap());
        assert!(rel(fa.velocity, fb.velocity) < 1e-9, "{m}: {} vs {}", fa.velocity, fb.velocity);
    }
    // and the command line agrees with the copied session's Padé row
    let mut cs = s.settings_for(Method::pade(2), Windows::Given(s.windows.clone()));
    cs.pade_range = Some((0.001, 1.0));
    let cli = flutter::analyze(&model, &cs).unwrap();
    assert!(rel(t.analyze_method("pade:2", false).unwrap().flutter_point().unwrap().velocity, cli.flutter_point().unwrap().velocity) < 1e-9);
}

/// The automatic windows' exact point lives while the windows are the automatic ones: a window
/// moved by hand gives the seed's plain least squares (the command line's `--windows FILE`), and
/// the Auto rule brings the exact point back (the command line's `--windows auto`).
#[test]
fn a_moved_window_drops_the_exact_point_and_the_auto_rule_restores_it() {
    use flutterlab::session::Intent;
    let model = bah_model();
    let mut s = Session::new(model.clone()).unwrap();
    let auto = flutter::analyze(&model, &flutter::Settings::defaults(&model)).unwrap();
    assert_eq!(auto.exact_k.len(), 1, "the automatic windows have an exact point");
    let v = |a: &flutter::Analysis| a.flutter_point().unwrap().velocity;
    assert!(rel(v(&s.analyze().unwrap()), v(&auto)) < 1e-12);
    // one row moved and moved back: plain least squares, then the automatic fit again
    let mode = auto.flutter_point().unwrap().mode;
    let w = s.windows[mode];
    // the fit plot shows the exact point: the table there, interpolated as p-k interpolates it
    let c = s.fit_curves(mode, mode, 50).unwrap();
    let (ke, qe) = c.exact.expect("the fit plot has the exact point");
    let block = &model.aero[s.block_index().unwrap()];
    let want = flutterlab::interp::Interpolant::new(&block.k, &block.q, s.settings.spline).eval(ke)[(mode, mode)];
    assert!(ke == auto.exact_k[0] && (qe - want).norm() <= 1e-12 * want.norm());
    s.set_window(mode, (w.0, w.1 * 1.5)).unwrap();
    assert!(s.fit_curves(mode, mode, 50).unwrap().exact.is_none(), "a moved window has no exact point");
    let moved = s.analyze().unwrap();
    assert!(moved.exact_k.is_empty());
    let cli = flutter::analyze(&model, &s.settings_for(Method::NonPade, Windows::Given(s.windows.clone()))).unwrap();
    assert!(rel(v(&moved), v(&cli)) < 1e-9, "{} against {}", v(&moved), v(&cli));
    s.set_window(mode, w).unwrap();
    assert!(rel(v(&s.analyze().unwrap()), v(&auto)) < 1e-9, "back on the automatic windows");
    // the automatic windows given as a file are plain least squares, a little off the exact point
    let given = flutter::analyze(&model, &s.settings_for(Method::NonPade, Windows::Given(auto.windows.clone()))).unwrap();
    assert!(given.exact_k.is_empty());
    // a rule intent after a move
    s.set_window(0, (0.001, 0.5)).unwrap();
    let an = s.apply_and_analyze(Intent::Rule { rule: "auto".into() }).unwrap().unwrap();
    assert!(rel(v(&an), v(&auto)) < 1e-9);
    assert_eq!(an.exact_k, auto.exact_k, "the live result reports its exact point (the page's export writes it)");
    assert_eq!(s.analyze().unwrap().exact_k, auto.exact_k);
    // the window map of the automatic windows: every cell, and its reference, a plain fit (the
    // exact point left out on both sides): the current window's cell is the reference, the
    // tight windows' plain fit
    let (_, map) = flutterlab::sensitivity::window_map(&model, &flutter::Settings::defaults(&model), mode).unwrap();
    let cur = map.values[map.current.0][map.current.1].unwrap();
    assert!(rel(cur, map.base) < 1e-12 && rel(map.base, v(&given)) < 1e-9, "current cell {cur} against base {} and the plain fit {}", map.base, v(&given));
    // and the switch: exact points off gives the tight windows' plain fit
    let off = s.apply_and_analyze(Intent::PadeExact { on: false }).unwrap().unwrap();
    assert!(rel(v(&off), v(&given)) < 1e-9, "{} against {}", v(&off), v(&given));
}

/// The sweep intent's interpolation is the command line's `--spline` (p-k and the automatic
/// windows' exact point); a state written without it reads as the natural cubic; an unknown one
/// is refused and changes nothing; and a batch that fails part way leaves the session as it was
/// before the batch (the intents before the failing one are undone too).
#[test]
fn the_interpolation_follows_the_sweep_intent_and_a_failed_batch_changes_nothing() {
    use flutterlab::interp::Spline;
    use flutterlab::session::{Intent, State};
    let model = bah_model();
    let mut s = Session::new(model.clone()).unwrap();
    let intent = |j: serde_json::Value| -> Intent { serde_json::from_value(j).unwrap() };
    let st = s.state();
    assert_eq!(st.spline, "cubic");
    let sweep = serde_json::to_value(&st.sweep).unwrap();
    s.apply(intent(serde_json::json!({"type": "sweep", "sweep": sweep, "mach": st.mach, "spline": "nastran"}))).unwrap();
    assert_eq!(s.state().spline, "nastran");
    let mut cli = flutter::Settings::defaults(&model);
    cli.spline = Spline::Nastran;
    cli.mach = Some(st.mach);
    let auto = flutter::analyze(&model, &cli).unwrap();
    assert_eq!(s.windows, auto.windows, "the automatic windows of --spline nastran");
    let live = s.analyze().unwrap();
    assert!((live.exact_k[0] - auto.exact_k[0]).abs() < 1e-12 * auto.exact_k[0], "exact k {} vs {}", live.exact_k[0], auto.exact_k[0]);
    let mut pk = cli.clone();
    pk.method = Method::PK;
    let (a, b) = (s.analyze_method("pk", false).unwrap(), flutter::analyze(&model, &pk).unwrap());
    assert!(rel(a.flutter_point().unwrap().velocity, b.flutter_point().unwrap().velocity) < 1e-9);
    // the natural cubic's p-k differs (the check can fail)
    let mut pkc = pk.clone();
    pkc.spline = Spline::Cubic;
    assert!(rel(flutter::analyze(&model, &pkc).unwrap().flutter_point().unwrap().velocity, b.flutter_point().unwrap().velocity) > 1e-6);
    // an unknown interpolation
    let before = s.state();
    assert!(s.apply(intent(serde_json::json!({"type": "sweep", "sweep": sweep, "mach": st.mach, "spline": "akima"}))).unwrap_err().to_string().contains("akima"));
    assert_eq!(s.state(), before);
    // a state (or share link) written before the field
    let mut old = serde_json::to_value(s.state()).unwrap();
    old.as_object_mut().unwrap().remove("spline");
    let old: State = serde_json::from_value(old).unwrap();
    assert_eq!(old.spline, "cubic");
    // a batch whose second intent fails: the first (a new sweep, the windows with it) is undone
    let mut wider = st.sweep.clone();
    wider.points = 31;
    let e = s.apply(intent(serde_json::json!({"type": "batch", "intents": [
        {"type": "sweep", "sweep": wider, "mach": st.mach, "spline": "linear"},
        {"type": "window", "row": 99, "kmin": 0.05, "kmax": 0.5}
    ]})));
    assert!(e.is_err());
    assert_eq!(s.state(), before, "the failed batch changed the session");
    // (the fit is made again after the restore: the same point to rounding)
    assert!(rel(s.analyze().unwrap().flutter_point().unwrap().velocity, live.flutter_point().unwrap().velocity) < 1e-12);
}

/// The guess of a drag's next window: each end moves on by the tabular k it just moved, and
/// only while the last intent moved one window.
#[test]
fn the_next_window_continues_the_last_move_along_the_tabular_k() {
    use flutterlab::session::Intent;
    let model = bah_model();
    let mut s = Session::new(model.clone()).unwrap();
    let k = model.aero[s.block_index().unwrap()].k.clone();
    assert!(s.next_window().is_none(), "nothing moved yet");
    let row = s.analyze().unwrap().flutter_point().unwrap().mode;
    let win = |lo: usize, hi: usize| Intent::Window { row, kmin: k[lo], kmax: k[hi] };
    let guess = |s: &Session| match s.next_window() {
        Some(Intent::Window { row: r, kmin, kmax }) => {
            assert_eq!(r, row);
            Some((k.iter().position(|&t| t == kmin).unwrap(), k.iter().position(|&t| t == kmax).unwrap()))
        }
        None => None,
        Some(other) => panic!("not a window: {other:?}"),
    };
    s.apply(win(2, 8)).unwrap();
    s.apply(win(2, 9)).unwrap();
    assert_eq!(guess(&s), Some((2, 10)), "k_max one tabular k on");
    s.apply(win(2, 7)).unwrap();
    assert_eq!(guess(&s), Some((2, 5)), "k_max back two");
    s.apply(win(3, 8)).unwrap();
    assert_eq!(guess(&s), Some((4, 9)), "the whole window shifted");
    // at the table's end, and below three points, no guess
    let last = k.len() - 1;
    s.apply(win(2, last - 1)).unwrap();
    s.apply(win(2, last)).unwrap();
    assert_eq!(guess(&s), None);
    s.apply(win(2, 6)).unwrap();
    s.apply(win(2, 5)).unwrap();
    assert_eq!(guess(&s), Some((2, 4)), "three points");
    s.apply(win(2, 4)).unwrap();
    assert_eq!(guess(&s), None, "two points would be left");
    // a refused window, any other intent, and ends between tabular k give none
    s.apply(win(2, 8)).unwrap();
    s.apply(win(2, 9)).unwrap();
    assert!(s.apply(win(9, 2)).is_err());
    assert_eq!(guess(&s), None);
    s.apply(win(2, 8)).unwrap();
    s.apply(win(2, 9)).unwrap();
    s.apply(Intent::Rule { rule: "auto".into() }).unwrap();
    assert_eq!(guess(&s), None);
    s.apply(Intent::Window { row, kmin: k[2], kmax: 0.5 * (k[8] + k[9]) }).unwrap();
    assert_eq!(guess(&s), None);
}

/// A clone computes what the session itself would, to the last bit, and leaves it alone (the
/// page's worker adopts the clone's result when the guessed intent comes).
#[test]
fn a_clone_applies_an_intent_as_the_session_does_and_leaves_it_unchanged() {
    use flutterlab::session::Intent;
    let model = bah_model();
    let mut s = Session::new(model.clone()).unwrap();
    let k = model.aero[s.block_index().unwrap()].k.clone();
    let row = s.analyze().unwrap().flutter_point().unwrap().mode;
    let report = |s: &mut Session, i: Intent| flutterlab::report::to_json(&s.apply_and_analyze(i).unwrap().unwrap(), &model).to_string();
    // a drag of a few frames, so that the engine continues from a frame
    for hi in [8, 9, 10] {
        report(&mut s, Intent::Window { row, kmin: k[2], kmax: k[hi] });
    }
    let next = s.next_window().unwrap();
    let view = |s: &Session| serde_json::to_string(&s.view().unwrap()).unwrap();
    let here = view(&s);
    let mut c = s.clone();
    let ahead = report(&mut c, next.clone());
    assert_eq!(view(&s), here, "the clone's apply changed the session");
    assert_ne!(view(&c), here);
    assert_eq!(report(&mut s, next), ahead, "the clone's result differs from the session's own");
    // and the frames after it too (the clone carries the engine's frame and audit)
    assert_eq!(report(&mut c, Intent::Window { row, kmin: k[2], kmax: k[12] }), report(&mut s, Intent::Window { row, kmin: k[2], kmax: k[12] }));
}

/// Every row of the page's method table (the methods' registry) is a row the session computes,
/// and a row named by a method gives that method's analysis as the command line runs it: the
/// same flutter point as `flutter::analyze` with the method parsed from the row's key, over the
/// session's windows (the methods that use them) and the automatic rule (the others).
#[test]
fn every_method_table_row_is_computed_and_is_its_method() {
    let model = bah_model();
    let mut s = Session::new(model.clone()).unwrap();
    let rows = flutter::methods::table_rows();
    let rows = rows.as_array().unwrap();
    assert!(rows.len() >= flutter::methods::METHODS.len());
    for r in rows {
        let key = r["key"].as_str().unwrap();
        let an = s.analyze_method(key, false).unwrap_or_else(|e| panic!("row {key}: {e}"));
        if let Ok(m) = Method::parse(key) {
            assert_eq!(an.method, m, "row {key}");
            if m.family() == flutter::Family::Table || m.family() == flutter::Family::KSweep {
                let cli = flutter::analyze(&model, &s.settings_for(m, Windows::Full)).unwrap();
                let (a, c) = (an.flutter_point().expect("the table's methods flutter on BAH"), cli.flutter_point().unwrap());
                assert!(rel(a.velocity, c.velocity) < 1e-9, "row {key}");
            }
        }
    }
}
