//! The accuracy study of docs/methods.md: every approximate method against p-k on the same
//! table, over the shipped samples, the BAH plane at other densities and both Mach numbers,
//! HA145B (when `../shared` is beside the repository), the Goland wing at other densities,
//! typical sections with other parameters, and closed loops.
//!
//! `cargo run --release --example accuracy [-- METHOD ...]` prints one line per case and
//! method: the flutter velocity and frequency and their differences from p-k in %.
use flutterlab::examples::typical::{Flap, TypicalSection};
use flutterlab::examples::Goland;
use flutterlab::flutter::{self, Method, Settings, Windows};
use flutterlab::model::Units;
use flutterlab::Model;
use std::collections::HashMap;

struct Case {
    name: String,
    model: Model,
    settings: Settings,
}

fn case(name: &str, model: Model, f: impl FnOnce(&mut Settings)) -> Case {
    let mut settings = Settings::defaults(&model);
    f(&mut settings);
    Case { name: name.to_string(), model, settings }
}

fn load(path: &str) -> Model {
    Model::from_json_str(&std::fs::read_to_string(path).expect(path), Some(path)).expect(path)
}

fn ha145b() -> Option<Model> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/nastran/ha145b/ha145b.op4");
    let text = std::fs::read_to_string(path).ok()?;
    let mut files = HashMap::new();
    files.insert("ha145b.op4".to_string(), text);
    let ks = [1e-6, 0.001, 0.05, 0.1, 0.2, 0.5, 1.0];
    let opts = flutterlab::nastran::ImportOptions { refc: Some(131.232), rhoref: Some(1.1468e-7), mach_k: Some(ks.iter().map(|&k| (0.0, k)).collect()), units: Some(Units::US), ..Default::default() };
    flutterlab::nastran::import(None, "ha145b.op4", None, &files, &opts).ok()
}

fn cases() -> Vec<Case> {
    let root = env!("CARGO_MANIFEST_DIR");
    let bah = load(&format!("{root}/www/data/bah-plane.json"));
    let mut out = vec![];
    out.push(case("BAH M0.2 rho1.225 (opening view)", bah.clone(), |_| {}));
    for (mach, rho, from, to) in [(0.2, 0.5, 60.0, 900.0), (0.0, 1.225, 30.0, 450.0), (0.2, 0.3, 60.0, 1200.0), (0.2, 0.8, 60.0, 700.0), (0.2, 2.0, 30.0, 400.0), (0.0, 0.5, 60.0, 900.0)] {
        out.push(case(&format!("BAH M{mach} rho{rho}"), bah.clone(), |s| {
            s.mach = Some(mach);
            s.sweep.density = rho;
            s.sweep.from = from;
            s.sweep.to = to;
        }));
    }
    out.push(case("BAH M0.2 q-sweep V=300", bah.clone(), |s| {
        s.sweep = s.sweep.with_kind(flutterlab::model::SweepKind::DynamicPressure, 1.225);
        s.sweep.velocity = 300.0;
        s.sweep.from = 0.0;
        s.sweep.to = 200_000.0;
    }));
    if let Some(h) = ha145b() {
        for rho in [1.1468e-7, 0.6e-7, 2.0e-7] {
            out.push(case(&format!("HA145B rho{rho:e}"), h.clone(), |s| {
                s.sweep.from = 5000.0;
                s.sweep.to = 25000.0 * (1.1468e-7f64 / rho).sqrt().max(1.0);
                s.sweep.points = 41;
                s.sweep.density = rho;
            }));
        }
    } else {
        eprintln!("HA145B skipped: ../shared/data/nastran/ha145b/ha145b.op4 is not beside the repository");
    }
    let goland = load(&format!("{root}/www/data/goland.json"));
    out.push(case("Goland sea level", goland.clone(), |_| {}));
    for rho in [0.0011, 0.0005] {
        out.push(case(&format!("Goland rho{rho}"), goland.clone(), |s| {
            s.sweep.density = rho;
            s.sweep.to = 675.0 * (0.002378f64 / rho).sqrt();
        }));
    }
    out.push(case("Goland sea level closed loop", goland.clone(), |s| s.closed_loop = true));
    let g20 = Goland { modes: 20, elements: 40, ..Goland::default() }.model().expect("goland 20");
    out.push(case("Goland 20 modes", g20, |_| {}));
    out.push(case("typical section (H&P)", TypicalSection::default().model().expect("ts"), |_| {}));
    for (a, x, mu, r2, sigma) in [(-0.2, 0.1, 20.0, 0.25, 0.4), (-0.4, 0.2, 10.0, 0.3, 0.6), (0.0, 0.05, 50.0, 0.2, 0.3), (-0.3, 0.25, 5.0, 0.4, 0.8)] {
        let t = TypicalSection { a, x_theta: x, mu, r2, sigma, ..TypicalSection::default() };
        out.push(case(&format!("typical a{a} x{x} mu{mu} r2{r2} s{sigma}"), t.model().expect("ts"), |_| {}));
    }
    let t3 = TypicalSection { flap: Some(Flap { omega_beta: 150.0, ..Flap::default() }), ..TypicalSection::default() };
    out.push(case("typical 3-DOF flap", t3.model().expect("ts3"), |_| {}));
    let tf = load(&format!("{root}/www/data/typical-section-flap.json"));
    out.push(case("typical flap closed loop", tf, |s| s.closed_loop = true));
    out
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let methods: Vec<(String, Method, Windows)> = if args.is_empty() {
        vec![
            ("seed".into(), Method::NonPade, Windows::Seed),
            ("auto".into(), Method::NonPade, Windows::Auto),
            ("pade:1".into(), Method::Pade(1), Windows::Full),
            ("pade:2".into(), Method::Pade(2), Windows::Full),
            ("pade:3".into(), Method::Pade(3), Windows::Full),
            ("pade:4".into(), Method::Pade(4), Windows::Full),
        ]
    } else {
        args.iter()
            .map(|a| match a.as_str() {
                "seed" => (a.clone(), Method::NonPade, Windows::Seed),
                "auto" | "auto/plain" => (a.clone(), Method::NonPade, Windows::Auto),
                "full" => (a.clone(), Method::NonPade, Windows::Full),
                m => (a.clone(), Method::parse(m.trim_end_matches("/plain")).expect("method"), Windows::Full),
            })
            .collect()
    };
    print!("{:<40} {:>10} {:>8}", "case", "p-k V", "f Hz");
    for (name, _, _) in &methods {
        print!(" {:>15}", name);
    }
    println!();
    let mut worst = vec![0.0f64; methods.len()];
    for c in cases() {
        let mut s = c.settings.clone();
        s.method = Method::PK;
        s.windows = Windows::Full;
        let pk = match flutter::analyze(&c.model, &s).map(|a| a.flutter_point().map(|f| (f.velocity, f.frequency))) {
            Ok(Some(x)) => x,
            other => {
                println!("{:<40} p-k: {:?}", c.name, other.map(|_| "no flutter"));
                continue;
            }
        };
        print!("{:<40} {:>10.3} {:>8.4}", c.name, pk.0, pk.1 / (2.0 * std::f64::consts::PI));
        for (mi, (_, m, w)) in methods.iter().enumerate() {
            let mut s = c.settings.clone();
            s.method = *m;
            s.windows = w.clone();
            // `pade:4/plain`: the rational fit by plain least squares (--pade-exact off)
            s.pade_exact = !methods[mi].0.ends_with("/plain");
            match flutter::analyze(&c.model, &s) {
                Ok(an) => match an.flutter_point() {
                    Some(f) => {
                        let dv = 100.0 * (f.velocity / pk.0 - 1.0);
                        let dw = 100.0 * (f.frequency / pk.1 - 1.0);
                        worst[mi] = worst[mi].max(dv.abs()).max(dw.abs());
                        print!(" {:>+7.2}/{:>+6.2}", dv, dw);
                    }
                    None => {
                        worst[mi] = f64::INFINITY;
                        print!(" {:>15}", "none");
                    }
                },
                Err(e) => {
                    worst[mi] = f64::INFINITY;
                    print!(" {:>15}", format!("err {}", &e.to_string()[..8.min(e.to_string().len())]));
                }
            }
        }
        println!();
    }
    print!("{:<40} {:>10} {:>8}", "worst |dV|, |dw| (%)", "", "");
    for w in worst {
        print!(" {:>15.2}", w);
    }
    println!();
}
