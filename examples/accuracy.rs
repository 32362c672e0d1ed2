//! The accuracy study of docs/methods.md: every approximate method against p-k on the same
//! table, over the shipped samples, the BAH plane at other densities and both Mach numbers,
//! HA145B (when `../shared` is beside the repository), the Goland wing at other densities,
//! typical sections with other parameters, and closed loops.
//!
//! `cargo run --release --example accuracy [-- METHOD ...]` prints one line per case and
//! method: the flutter velocity and frequency and their differences from p-k in %.
use flutterlab::flutter::{self, Method, Windows};

#[path = "../tests/common/mod.rs"]
mod common;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let methods: Vec<(String, Method, Windows)> = if args.is_empty() {
        vec![
            ("seed".into(), Method::NonPade, Windows::Seed),
            ("auto".into(), Method::NonPade, Windows::Auto),
            ("pade:1".into(), Method::pade(1), Windows::Full),
            ("pade:2".into(), Method::pade(2), Windows::Full),
            ("pade:3".into(), Method::pade(3), Windows::Full),
            ("pade:4".into(), Method::pade(4), Windows::Full),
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
    for c in common::cases::accuracy_cases("examples/accuracy") {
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
