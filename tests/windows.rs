//! The automatic (root-following) window rule against independent references: p-k on the same
//! table (BAH at two densities and both Mach numbers, the Goland wing open and closed loop,
//! HA145B when `../shared` is beside the repository) and the exact zero-damping solve of the
//! typical section with Theodorsen's analytic forces. Goal: within 0.5 % in V and omega.
mod common;
use common::*;
use flutterlab::examples::typical::TypicalSection;
use flutterlab::flutter::{self, Method, Settings, Windows};
use flutterlab::Model;

const GOAL: f64 = 5e-3;

fn auto_against_pk(model: &Model, s: &Settings, what: &str) {
    let mut pk = s.clone();
    pk.method = Method::PK;
    pk.windows = Windows::Full;
    let (vp, wp) = flutter_v(model, &pk);
    let mut np = s.clone();
    np.method = Method::NonPade;
    np.windows = Windows::Auto;
    let an = flutter::analyze(model, &np).unwrap();
    let f = an.flutter_point().unwrap_or_else(|| panic!("{what}: no flutter point"));
    assert!(rel(f.velocity, vp) < GOAL, "{what}: V {} against p-k {vp} ({:+.3} %)", f.velocity, 100.0 * (f.velocity / vp - 1.0));
    assert!(rel(f.frequency, wp) < GOAL, "{what}: omega {} against p-k {wp}", f.frequency);
    // the rule's windows hold the flutter root's k in every row
    for (i, w) in an.windows.iter().enumerate() {
        assert!(f.k >= w.0 && f.k <= w.1, "{what}: row {i} window {w:?} misses k_F = {}", f.k);
    }
}

fn sample(file: &str) -> Model {
    let path = format!("{}/www/data/{file}", env!("CARGO_MANIFEST_DIR"));
    Model::from_json_str(&std::fs::read_to_string(&path).unwrap(), Some(&path)).unwrap()
}

#[test]
fn bah_auto_windows_within_half_a_percent_of_pk_at_three_densities_and_both_machs() {
    let m = sample("bah-plane.json");
    for (mach, rho, from, to) in [(0.2, 1.225, 30.0, 450.0), (0.2, 0.5, 60.0, 900.0), (0.0, 1.225, 30.0, 450.0), (0.2, 2.0, 30.0, 400.0)] {
        let mut s = Settings::defaults(&m);
        s.mach = Some(mach);
        s.sweep.density = rho;
        s.sweep.from = from;
        s.sweep.to = to;
        auto_against_pk(&m, &s, &format!("BAH Mach {mach} rho {rho}"));
    }
}

#[test]
fn goland_auto_windows_within_half_a_percent_of_pk_open_and_closed_loop_and_at_altitude() {
    let g = sample("goland.json");
    let s = Settings::defaults(&g);
    auto_against_pk(&g, &s, "Goland sea level");
    let mut c = s.clone();
    c.closed_loop = true;
    auto_against_pk(&g, &c, "Goland closed loop");
    let mut h = s.clone();
    h.sweep.density = 0.0011;
    h.sweep.to = 1000.0;
    auto_against_pk(&g, &h, "Goland rho 0.0011");
}

#[test]
fn typical_sections_auto_windows_match_the_exact_zero_damping_solve() {
    // the last two: close frequency ratios whose flutter (k near 0.48) the seed's windows at the
    // sweep's top (k near 0.2) miss entirely; the bisection of the automatic rule finds it
    for (a, x, mu, r2, sigma) in [(-0.2, 0.1, 20.0, 0.25, 0.4), (-0.4, 0.2, 10.0, 0.3, 0.6), (0.0, 0.05, 50.0, 0.2, 0.3), (-0.3, 0.25, 5.0, 0.4, 0.8), (-0.09, 0.10, 33.0, 0.34, 0.76), (-0.22, 0.26, 26.0, 0.44, 0.79)] {
        let t = TypicalSection { a, x_theta: x, mu, r2, sigma, ..TypicalSection::default() };
        let (v, w, _) = t.exact_flutter().unwrap();
        let m = t.model().unwrap();
        let an = flutter::analyze(&m, &Settings::defaults(&m)).unwrap();
        let f = an.flutter_point().expect("flutter");
        assert!(rel(f.velocity, v) < GOAL && rel(f.frequency, w) < GOAL, "a {a} x {x} mu {mu}: {} {} against exact {v} {w}", f.velocity, f.frequency);
    }
}

#[test]
fn ha145b_auto_windows_within_half_a_percent_of_pk() {
    let Some(m) = ha145b("ha145b_auto_windows_within_half_a_percent_of_pk") else { return };
    for rho in [1.1468e-7, 2.0e-7] {
        let mut s = Settings::defaults(&m);
        s.sweep.from = 5000.0;
        s.sweep.to = 25000.0;
        s.sweep.points = 41;
        s.sweep.density = rho;
        auto_against_pk(&m, &s, &format!("HA145B rho {rho}"));
    }
}

/// BAH at rho = 0.4: the flutter k (0.045) lies in the table's widest gap (0.001 to 0.05), where
/// the tight window's parabola through 0.001, 0.05 and 0.1 and p-k's cubic spline are two
/// different interpolations of the same three points (+0.62 % in V at Mach 0 without the exact
/// point). The automatic fit passes through the table at the flutter k, interpolated as p-k
/// interpolates it, so the two methods solve the same equation there.
#[test]
fn bah_auto_windows_meet_pk_with_the_flutter_k_in_the_tables_widest_gap() {
    let m = sample("bah-plane.json");
    for mach in [0.0, 0.2] {
        let mut s = Settings::defaults(&m);
        s.mach = Some(mach);
        s.sweep.density = 0.4;
        s.sweep.from = 60.0;
        s.sweep.to = 1400.0;
        auto_against_pk(&m, &s, &format!("BAH Mach {mach} rho 0.4"));
        let an = flutter::analyze(&m, &s).unwrap();
        let f = an.flutter_point().unwrap();
        assert!(f.k > 0.001 && f.k < 0.05, "k_F = {} is in the gap", f.k);
        assert_eq!(an.exact_k.len(), 1);
        assert!(rel(an.exact_k[0], f.k) < flutter::AUTO_EXACT_TOL, "exact point {} against k_F {}", an.exact_k[0], f.k);
        // with the exact point switched off the tight windows alone are the old, larger miss
        let mut plain = s.clone();
        plain.pade_exact = false;
        let p = flutter::analyze(&m, &plain).unwrap();
        assert!(p.exact_k.is_empty());
        let mut pk = s.clone();
        pk.method = Method::PK;
        let (vp, _) = flutter_v(&m, &pk);
        let (ve, vl) = (rel(f.velocity, vp), rel(p.flutter_point().unwrap().velocity, vp));
        assert!(ve < 1e-4 && vl > 10.0 * ve, "Mach {mach}: exact {ve:e}, plain {vl:e}");
    }
}

/// The automatic fit at its exact point: every entry of every row equals the table interpolated
/// by the settings' spline (an independent evaluation, `interp::Interpolant`) to about 1e-5 of
/// the row's size, while the tabular points keep the least squares' residuals.
#[test]
fn the_automatic_fit_passes_through_the_interpolated_table_at_its_exact_k() {
    use flutterlab::fit::{self, NonPadeOptions};
    use flutterlab::interp::Interpolant;
    let m = sample("bah-plane.json");
    let s = Settings::defaults(&m);
    let an = flutter::analyze(&m, &s).unwrap();
    let ke = an.exact_k[0];
    let block = &m.aero[m.block_index(s.mach).unwrap()];
    let q = Interpolant::new(&block.k, &block.q, s.spline).eval(ke);
    let opts = NonPadeOptions { windows: an.windows.clone(), real_coefficients: false, zero_c0: vec![] };
    let fit = fit::nonpade_exact(&m, block, &opts, Some((ke, q.clone()))).unwrap();
    let plain = fit::nonpade(&m, block, &opts).unwrap();
    let e = fit.eval(ke);
    for i in 0..m.n() {
        let size = (0..m.ncols()).map(|j| q[(i, j)].norm_sqr()).sum::<f64>().sqrt();
        let err = (0..m.ncols()).map(|j| (e[(i, j)] - q[(i, j)]).norm_sqr()).sum::<f64>().sqrt();
        let err_plain = (0..m.ncols()).map(|j| (plain.eval_entry(i, j, ke) - q[(i, j)]).norm_sqr()).sum::<f64>().sqrt();
        assert!(err <= 1e-5 * size, "row {i}: |fit - table| = {err:e} of {size:e} at k = {ke}");
        assert!(err_plain > 10.0 * err || err_plain <= 1e-5 * size, "row {i}: the plain fit is already exact ({err_plain:e})");
    }
}

/// Where p-k has no flutter in the sweep (BAH, Mach 0.2, rho = 0.3, 60.6 to 1010 m/s; p-k's
/// flutter is at 1097.8 m/s, just above) the automatic windows have none either. Their passes
/// do not settle there: each moves the windows to a crossing of a fit tight elsewhere (k = 0.030,
/// 0.72, 0.27), which the next pass, tight there, does not confirm, and the twelfth pass's
/// spurious onset at 64.7 m/s (k = 0.72, outside its windows [2, 4]) must not be taken for the
/// flutter point. With the sweep to 1200 m/s both find p-k's point.
#[test]
fn bah_auto_windows_report_no_flutter_where_pk_has_none() {
    let m = sample("bah-plane.json");
    let mut s = Settings::defaults(&m);
    s.mach = Some(0.2);
    s.sweep.density = 0.3;
    s.sweep.from = 60.6;
    s.sweep.to = 1010.0;
    let mut pk = s.clone();
    pk.method = Method::PK;
    pk.windows = Windows::Full;
    assert!(flutter::analyze(&m, &pk).unwrap().flutter_point().is_none(), "p-k has flutter below 1010 m/s");
    let mut np = s.clone();
    np.method = Method::NonPade;
    np.windows = Windows::Auto;
    let an = flutter::analyze(&m, &np).unwrap();
    assert!(an.flutter_point().is_none(), "automatic windows: {:?} with windows {:?}", an.flutter_point(), an.windows);
    assert!(an.notes.iter().any(|n| n.starts_with("automatic windows: the passes did not settle")), "{:?}", an.notes);
    s.sweep.to = 1200.0;
    auto_against_pk(&m, &s, "BAH Mach 0.2 rho 0.3 to 1200 m/s");
}

/// The flap's closed loop at gain -0.4 (conditions in no file of the repository): a fit tight at
/// the flutter k (0.22) gives an onset of the pitch root at 137 m/s, k = 0.72, far outside its
/// windows, which a pass tight at 0.72 does not confirm (kept, it leaves the passes alternating
/// between the two, ending +1.87 % in V, +3.04 % in omega from p-k). The refuted onset is left
/// out and named in the notes, and the automatic windows land on p-k's point.
#[test]
fn closed_loop_auto_windows_leave_out_an_onset_a_tight_fit_refutes() {
    let m = sample("typical-section-flap.json");
    let mut s = Settings::defaults(&m);
    s.closed_loop = true;
    s.gain = Some(-0.4);
    auto_against_pk(&m, &s, "typical section, flap loop at gain -0.4");
    let an = flutter::analyze(&m, &s).unwrap();
    assert!(an.notes.iter().any(|n| n.contains("not reported")), "{:?}", an.notes);
}

/// Goland's closed loop at gain -0.03, rho = 0.0012 slug/ft^3, 140.8 to 1266.9 ft/s (no file of
/// the repository): p-k has the torsion-like root already unstable at the sweep's start and the
/// bending root's onset at 495.96 ft/s. The first run of the passes settles tight at the start's
/// root (k = 2.05) without a flutter point; a second run without that root finds p-k's onset,
/// and the start's root stays flagged as p-k flags it.
#[test]
fn auto_windows_find_the_flutter_point_beside_a_root_unstable_at_the_start() {
    let g = sample("goland.json");
    let s = goland_loop_unstable_at_start(&g, Method::NonPade, Windows::Auto);
    auto_against_pk(&g, &s, "Goland closed loop, gain -0.03, rho 0.0012");
    let mut pk = s.clone();
    pk.method = Method::PK;
    pk.windows = Windows::Full;
    let (ap, an) = (flutter::analyze(&g, &pk).unwrap(), flutter::analyze(&g, &s).unwrap());
    let (up, ua) = (flutterlab::report::unstable_at_start(&ap, &g), flutterlab::report::unstable_at_start(&an, &g));
    assert_eq!(up.len(), 1, "p-k: {up:?}");
    assert_eq!(ua.len(), 1, "automatic windows: {ua:?}");
    // the same root: the row that dominates it at the sweep's start
    let row = |a: &flutter::Analysis, b: usize| flutter::dominant_row(&g.mass, &a.branches[b].roots[0].x);
    assert_eq!(row(&an, ua[0]), row(&ap, up[0]));
}
