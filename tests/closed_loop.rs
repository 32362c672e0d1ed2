//! The closed loop: validation, agreement between methods, the exact zero-damping solve with
//! Theodorsen's analytic flap forces, gain 0, the sign of the law, and the roots checked
//! against the transfer-function form.
mod common;
use common::*;
use flutterlab::control::Control;
use flutterlab::examples::typical::Flap;
use flutterlab::examples::{Goland, TypicalSection};
use flutterlab::flutter::{self, Method, Settings, Structure, Windows};
use flutterlab::Model;
use serde_json::json;

fn flap_section() -> TypicalSection {
    TypicalSection { flap: Some(Flap { as_control: true, ..Flap::default() }), ..Default::default() }
}

fn closed(model: &Model, method: Method, windows: Windows, gain: Option<f64>) -> Settings {
    let mut s = settings(model, method, windows);
    s.closed_loop = true;
    s.gain = gain;
    s
}

fn with_control(model: &Model, edit: impl Fn(&mut serde_json::Value)) -> Model {
    let mut v = model.to_value();
    edit(&mut v["control"]);
    Model::from_value(&v).unwrap()
}

#[test]
fn the_control_section_is_validated_field_by_field() {
    let model = flap_section().model().unwrap();
    assert!(Control::from_model(&model).is_ok());
    let cases: Vec<(Box<dyn Fn(&mut serde_json::Value)>, &str)> = vec![
        (Box::new(|c| c["surface"] = json!("aileron")), "control.surface"),
        (Box::new(|c| c["sensor"]["shape"] = json!([1.0])), "control.sensor.shape"),
        (Box::new(|c| c["sensor"]["shape"] = json!([1.0, "x"])), "control.sensor.shape[1]"),
        (Box::new(|c| c["sensor"]["quantity"] = json!("jerk")), "control.sensor.quantity"),
        (Box::new(|c| c["actuator"] = json!({"num": [1, 0, 0], "den": [1, 2]})), "control.actuator"),
        (Box::new(|c| c["actuator"]["den"] = json!([0, 1])), "control.actuator.den"),
        (Box::new(|c| c["law"] = json!({"a": [[1, 0]], "b": [[1]], "c": [[1]], "d": [[0]]})), "control.law.a"),
        (Box::new(|c| c["law"] = json!({"a": [[-1]], "b": [[1], [2]], "c": [[1]], "d": [[0]]})), "control.law.b"),
        (Box::new(|c| c["gain"] = json!("big")), "control.gain"),
    ];
    for (edit, field) in cases {
        // refused when the data is read, closed loop or not
        let mut v = model.to_value();
        edit(&mut v["control"]);
        let e = Model::from_value(&v).unwrap_err().to_string();
        assert!(e.contains(field), "expected the error to name {field}: {e}");
    }
    // a second-order actuator is fine for p-k but refused, with the reason, by the state forms
    let m = with_control(&model, |c| c["actuator"] = json!({"num": [1e4], "den": [1, 140, 1e4]}));
    assert!(flutter::analyze(&m, &closed(&m, Method::PK, Windows::Full, None)).is_ok());
    let e = flutter::analyze(&m, &closed(&m, Method::NonPade, Windows::Full, None)).unwrap_err().to_string();
    assert!(e.contains("relative degree") && e.contains("control.actuator"), "{e}");
    // a model without a control section cannot close the loop
    let open = TypicalSection::default().model().unwrap();
    assert!(flutter::analyze(&open, &closed(&open, Method::PK, Windows::Full, None)).unwrap_err().to_string().contains("control section"));
}

#[test]
fn closed_loop_pk_matches_the_exact_solve_with_analytic_flap_forces() {
    let ts = flap_section();
    let model = ts.model().unwrap();
    let ctl = Control::from_model(&model).unwrap();
    let (ue, we, _) = ts.exact_flutter_with(Some(&ctl)).unwrap();
    let (v, w) = flutter_v(&model, &closed(&model, Method::PK, Windows::Full, None));
    assert!(rel(v, ue) < 3e-3, "closed-loop p-k {v} vs exact {ue}");
    assert!(rel(w, we) < 3e-3, "closed-loop p-k {w} vs exact {we}");
    // the law moves the point: open loop flutters at 218 m/s
    let (uo, _, _) = ts.exact_flutter().unwrap();
    assert!(ue > 1.05 * uo, "the documented law raises the flutter speed: {ue} vs {uo}");
    // the k-method is exact at g = 0 on the same table
    let (vk, _) = flutter_v(&model, &closed(&model, Method::K, Windows::Full, None));
    assert!(rel(vk, v) < 1e-4, "k {vk} vs p-k {v}");
}

#[test]
fn closed_loop_nonpade_over_a_tight_window_lies_within_half_a_percent_of_pk() {
    let model = flap_section().model().unwrap();
    let (vpk, wpk) = flutter_v(&model, &closed(&model, Method::PK, Windows::Full, None));
    let kf = wpk * model.reference_length / vpk;
    assert!(kf > 0.22 && kf < 0.28, "k_F {kf}");
    let (v, w) = flutter_v(&model, &closed(&model, Method::NonPade, Windows::Given(vec![(0.2, 0.3); 2]), None));
    assert!(rel(v, vpk) < 5e-3, "non-Padé {v} vs p-k {vpk}");
    assert!(rel(w, wpk) < 5e-3, "non-Padé {w} vs p-k {wpk} rad/s");
    // an acceleration sensor (the descriptor case) agrees the same way
    let m = with_control(&model, |c| {
        c["sensor"] = json!({"shape": [0.0, 1.0], "quantity": "acceleration"});
        c["gain"] = json!(-2e-4);
    });
    let (vpk, _) = flutter_v(&m, &closed(&m, Method::PK, Windows::Full, None));
    let (vnp, _) = flutter_v(&m, &closed(&m, Method::NonPade, Windows::Given(vec![(0.2, 0.4); 2]), None));
    let (vo, _) = flutter_v(&model, &settings(&model, Method::PK, Windows::Full));
    assert!(rel(vpk, vo) > 1e-3, "the acceleration loop changes the point: {vpk} vs open {vo}");
    assert!(rel(vnp, vpk) < 5e-3, "acceleration sensor: non-Padé {vnp} vs p-k {vpk}");
}

/// p-k follows each root along the sweep (its start at the next velocity extrapolated from the
/// last two): in closed loop, where the loop pulls the roots close together, its crossings are
/// those of Padé n_L = 4, an independent route (the state space with lag and actuator states):
/// one onset on the flap section and on Goland with its control surface, not the onsets and
/// recoveries of a root taken for its neighbour from one sweep point to the next.
#[test]
fn closed_loop_pk_crossings_are_those_of_pade_4() {
    let flap = flap_section().model().unwrap();
    let goland = Goland { control_surface: true, ..Default::default() }.model().unwrap();
    for (name, model) in [("flap section", &flap), ("Goland", &goland)] {
        let pk = flutter::analyze(model, &closed(model, Method::PK, Windows::Full, None)).unwrap();
        let pade = flutter::analyze(model, &closed(model, Method::pade(4), Windows::Full, None)).unwrap();
        let kinds = |an: &flutter::Analysis| an.flutter.iter().filter(|f| !f.rigid_dominated).map(|f| (f.kind, f.mode)).collect::<Vec<_>>();
        assert_eq!(kinds(&pk), kinds(&pade), "{name}: p-k crossings {:?}, Padé 4 {:?}", pk.flutter.iter().map(|f| f.velocity).collect::<Vec<_>>(), pade.flutter.iter().map(|f| f.velocity).collect::<Vec<_>>());
        for (a, b) in pk.flutter.iter().zip(&pade.flutter) {
            assert!(rel(a.velocity, b.velocity) < 1e-3, "{name}: p-k {} vs Padé 4 {}", a.velocity, b.velocity);
        }
    }
}

#[test]
fn gain_zero_reproduces_the_open_loop_in_every_method() {
    let model = Goland { control_surface: true, modes: 6, ..Default::default() }.model().unwrap();
    for (method, windows) in [(Method::NonPade, Windows::Auto), (Method::pade(2), Windows::Full), (Method::PK, Windows::Full), (Method::K, Windows::Full)] {
        let open = flutter::analyze(&model, &settings(&model, method, windows.clone())).unwrap();
        let zero = flutter::analyze(&model, &closed(&model, method, windows, Some(0.0))).unwrap();
        let (a, b) = (open.flutter_point().unwrap(), zero.flutter_point().unwrap());
        assert!(rel(b.velocity, a.velocity) < 1e-8 && rel(b.frequency, a.frequency) < 1e-8, "{method:?}: gain 0 {} vs open {}", b.velocity, a.velocity);
        assert!(zero.closed_loop && !open.closed_loop);
    }
}

#[test]
fn a_law_of_the_opposite_sign_lowers_the_flutter_speed() {
    let model = flap_section().model().unwrap();
    let (open, _) = flutter_v(&model, &settings(&model, Method::PK, Windows::Full));
    let (good, _) = flutter_v(&model, &closed(&model, Method::PK, Windows::Full, None));
    let (bad, _) = flutter_v(&model, &closed(&model, Method::PK, Windows::Full, Some(0.2)));
    assert!(good > open && bad < open, "documented law {good}, open {open}, opposite sign {bad}");
    let g = Goland { control_surface: true, ..Default::default() }.model().unwrap();
    let (open, _) = flutter_v(&g, &settings(&g, Method::PK, Windows::Full));
    let (good, _) = flutter_v(&g, &closed(&g, Method::PK, Windows::Full, None));
    let (bad, _) = flutter_v(&g, &closed(&g, Method::K, Windows::Full, Some(-0.05)));
    assert!(good > 1.05 * open && bad < open, "Goland: documented law {good}, open {open}, opposite sign (k-method) {bad}");
    // p-k sees the same: with the opposite sign the torsion root is already unstable at the
    // start of the sweep (100 ft/s), which the report flags instead of a crossing
    let an = flutter::analyze(&g, &closed(&g, Method::PK, Windows::Full, Some(-0.05))).unwrap();
    assert!(an.flutter_point().is_none());
    assert_eq!(flutterlab::report::unstable_at_start(&an, &g).len(), 1);
    let ok = flutter::analyze(&g, &closed(&g, Method::PK, Windows::Full, None)).unwrap();
    assert!(flutterlab::report::unstable_at_start(&ok, &g).is_empty());
}

#[test]
fn closed_loop_roots_satisfy_the_transfer_function_form_and_the_seed_order() {
    // Goland, 10 modes, a 1000 rad/s third-order actuator and an 8-state law: order 31
    let g = Goland { control_surface: true, ..Default::default() }.model().unwrap();
    let law = json!({"num": [1.0], "den": [1.0/40320.0, 1.0/5040.0, 1.0/720.0, 1.0/120.0, 1.0/24.0, 1.0/6.0, 0.5, 1.0, 1.0]});
    let m = with_control(&g, |c| {
        c["law"] = law.clone();
    });
    let mut s = closed(&m, Method::NonPade, Windows::Full, None);
    s.windows = Windows::Auto;
    let an = flutter::analyze(&m, &s).unwrap();
    assert_eq!(an.order, 31);
    let st = Structure::for_settings(&m, &s).unwrap();
    let block = &m.aero[0];
    let sys = flutter::build_system(&m, block, &s, &an.windows).unwrap();
    let cond = s.sweep.condition(450.0);
    let ctl = st.control.as_ref().unwrap();
    let a = sys.closed_state(&st, ctl, &cond).unwrap();
    let roots = flutterlab::eigen::schur::eigenvalues(a).unwrap();
    assert_eq!(roots.len(), 31);
    // every root that is not a pole of the actuator or the law makes P_cl(p) singular
    let mut checked = 0;
    for p in roots.iter().filter(|p| p.im > 1.0 && p.norm() < 600.0) {
        let pcl = sys.transfer(&st, &cond, *p);
        let ratio = common::singular_ratio(&pcl);
        assert!(ratio < 1e-9, "p = {p}: smallest/largest singular value {ratio:e}");
        checked += 1;
    }
    assert!(checked >= 5, "{checked} roots checked");
}

#[test]
fn a_state_space_law_equals_the_same_transfer_function() {
    let model = flap_section().model().unwrap();
    let tf = with_control(&model, |c| c["law"] = json!({"num": [200.0], "den": [1.0, 200.0]}));
    let ss = with_control(&model, |c| c["law"] = json!({"a": [[-200.0]], "b": [[1.0]], "c": [[200.0]], "d": [[0.0]]}));
    for method in [Method::NonPade, Method::PK] {
        let (a, _) = flutter_v(&tf, &closed(&tf, method, Windows::Full, None));
        let (b, _) = flutter_v(&ss, &closed(&ss, method, Windows::Full, None));
        assert!(rel(a, b) < 1e-9, "{method:?}: TF {a} vs SS {b}");
    }
}
