//! Models of real aircraft size: 100 modes. Every method gives a flutter point, checked against
//! an independent route: uncoupled copies of the typical section flutter where the single
//! section does (each copy's frequencies scaled by R flutter at R times its speed, a similarity
//! of the equations), weakly coupled copies within the coupling's reach of it, and the Goland
//! wing with 100 modes where the 12-mode model and the published strip-theory result do.
mod common;
use common::settings;
use flutterlab::examples::goland::Goland;
use flutterlab::examples::typical::TypicalSection;
use flutterlab::flutter::{self, CrossingKind, Method, Windows};

fn onsets(an: &flutter::Analysis) -> Vec<f64> {
    an.flutter.iter().filter(|f| f.kind == CrossingKind::Onset && !f.rigid_dominated).map(|f| f.velocity).collect()
}

/// 50 uncoupled copies, frequencies 5 % apart: the lowest onset is the single section's, the
/// next one 1.05 times it, for the default method and p-k (the same equations, block by block).
#[test]
fn uncoupled_copies_flutter_where_the_section_does() {
    let ts = TypicalSection::default();
    let single = ts.model().unwrap();
    let copies = ts.copies(50, 1.05, 0.0).unwrap();
    assert_eq!(copies.n(), 100);
    for method in [Method::NonPade, Method::PK] {
        let one = flutter::analyze(&single, &settings(&single, method, Windows::Auto)).unwrap().flutter_point().unwrap().velocity;
        let an = flutter::analyze(&copies, &settings(&copies, method, Windows::Auto)).unwrap();
        let v = onsets(&an);
        assert!((v[0] - one).abs() <= 1e-6 * one, "{method:?}: {} against the section's {one}", v[0]);
        // (the sweep ends at 1.6 times the section's flutter speed: copies 2 to 10 flutter inside it)
        assert!(v.len() >= 9, "{method:?}: {} onsets", v.len());
        assert!((v[1] - 1.05 * one).abs() <= 1e-6 * one, "{method:?}: second onset {} against {}", v[1], 1.05 * one);
    }
}

/// Coupled by 1 % of Re Q (the static divergence's determinant of 100 rows overflows: it is taken
/// as its sign and log): every method gives a flutter point, within 0.5 % of p-k and within 1 %
/// of the uncoupled section.
#[test]
fn weakly_coupled_copies_give_a_flutter_point_with_every_method() {
    let ts = TypicalSection::default();
    let copies = ts.copies(50, 1.05, 0.01).unwrap();
    let one = flutter::analyze(&ts.model().unwrap(), &settings(&ts.model().unwrap(), Method::PK, Windows::Auto)).unwrap().flutter_point().unwrap().velocity;
    let pk = flutter::analyze(&copies, &settings(&copies, Method::PK, Windows::Auto)).unwrap().flutter_point().unwrap().velocity;
    assert!((pk - one).abs() <= 0.01 * one, "p-k {pk} against the section's {one}");
    for method in [Method::NonPade, Method::K] {
        let an = flutter::analyze(&copies, &settings(&copies, method, Windows::Auto)).unwrap();
        let v = an.flutter_point().unwrap_or_else(|| panic!("{method:?}: no flutter point")).velocity;
        assert!((v - pk).abs() <= 5e-3 * pk, "{method:?}: {v} against p-k {pk}");
    }
    // the static divergence of the first copy (282.8 m/s for the section, its pitch stiffness
    // scaled by 1, coupled by 1 %)
    let an = flutter::analyze(&copies, &settings(&copies, Method::NonPade, Windows::Auto)).unwrap();
    let d = an.divergence.first().expect("a divergence").velocity;
    assert!((d - 282.8).abs() <= 0.01 * 282.8, "divergence {d}");
}

/// The Goland wing with 100 modes (120 elements) flutters where the 10-mode model and the
/// published strip-theory result do (450 ft/s, 70 rad/s), with the default method and p-k.
#[test]
fn goland_with_100_modes_gives_the_published_flutter_point() {
    let g = Goland { modes: 100, elements: 120, ..Default::default() }.model().unwrap();
    let g12 = Goland::default().model().unwrap();
    let pk12 = flutter::analyze(&g12, &settings(&g12, Method::PK, Windows::Auto)).unwrap().flutter_point().unwrap().clone();
    let pk = flutter::analyze(&g, &settings(&g, Method::PK, Windows::Auto)).unwrap().flutter_point().unwrap().clone();
    let np = flutter::analyze(&g, &settings(&g, Method::NonPade, Windows::Auto)).unwrap().flutter_point().unwrap().clone();
    assert!((pk.velocity - 450.0).abs() <= 0.01 * 450.0 && (pk.frequency - 70.0).abs() <= 0.02 * 70.0, "p-k {} ft/s {} rad/s", pk.velocity, pk.frequency);
    assert!((pk.velocity - pk12.velocity).abs() <= 1e-3 * pk12.velocity, "100 modes {} against 12 modes {}", pk.velocity, pk12.velocity);
    assert!((np.velocity - pk.velocity).abs() <= 5e-3 * pk.velocity, "non-Padé {} against p-k {}", np.velocity, pk.velocity);
}
