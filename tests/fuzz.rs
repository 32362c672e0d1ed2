//! Property tests: random and mutated JSON, OUTPUT4, bulk data and f06 text fed to the readers
//! (and mutated data sets to the analysis) never panic: every input is either read or refused
//! with an error, and an analysis that starts ends.
//!
//! `cargo test` runs each property for a few hundred cases; `npm run fuzz` (scripts/fuzz.mjs)
//! runs them for a set time (`FUZZ_SECONDS` per property) with fresh seeds, and prints the
//! failing input, shrunk, when one fails.
mod common;
use common::*;
use flutterlab::flutter::{self, Method, Settings, Windows};
use flutterlab::{nastran, Model};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use std::collections::HashMap;

/// Tokens that break readers: number edge cases, separators, Nastran markers, multibyte text.
const TOKENS: &[&str] = &[
    "NaN", "nan", "Infinity", "-inf", "1e308", "1e309", "-1e-320", "0", "-0", "1.-3", "1.+999", "9999999999999999999", "-1", "",
    ",", ", ,", "\n", "\r\n", "\t", " ", "[", "]", "{", "}", "\"", ":", "null", "true", "[]", "{}", "+", "*", "$", "é", "翼", "\u{feff}",
    "INCLUDE 'x.inc'", "INCLUDE '../x'", "BEGIN BULK", "ENDDATA", "MKAERO1,0.,.2", "+MK100,", "FLFACT,4,1.,THRU,2.,100", "AERO,2,1.,4.,1.225",
    "       1       1       1", "       0       0       0       0", "-9999999", "1.0D+00", "R E A L   E I G E N V A L U E S",
];

/// One edit of a text: delete a span, insert a token, or repeat a span (offsets are fractions
/// of the length, so they shrink well).
#[derive(Debug, Clone)]
enum Edit {
    Delete(f64, usize),
    Insert(f64, usize),
    Repeat(f64, usize, usize),
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    let one = prop_oneof![
        (0.0..1.0f64, 1..64usize).prop_map(|(at, n)| Edit::Delete(at, n)),
        (0.0..1.0f64, 0..TOKENS.len()).prop_map(|(at, t)| Edit::Insert(at, t)),
        (0.0..1.0f64, 1..200usize, 1..5usize).prop_map(|(at, n, times)| Edit::Repeat(at, n, times)),
    ];
    prop::collection::vec(one, 1..6)
}

fn boundary(s: &str, at: f64) -> usize {
    let mut i = ((s.len() as f64) * at) as usize;
    while i < s.len() && !s.is_char_boundary(i) {
        i += 1;
    }
    i.min(s.len())
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut s = text.to_string();
    for e in edits {
        match *e {
            Edit::Delete(at, n) => {
                let a = boundary(&s, at);
                let b = boundary(&s, ((a + n) as f64 / s.len().max(1) as f64).min(1.0));
                s.replace_range(a..b.max(a), "");
            }
            Edit::Insert(at, t) => {
                let a = boundary(&s, at);
                s.insert_str(a, TOKENS[t]);
            }
            Edit::Repeat(at, n, times) => {
                let a = boundary(&s, at);
                let b = boundary(&s, ((a + n) as f64 / s.len().max(1) as f64).min(1.0)).max(a);
                let span = s[a..b].to_string();
                s.insert_str(b, &span.repeat(times));
            }
        }
    }
    s
}

/// Run a property for `FUZZ_SECONDS` seconds when set (fresh random seeds), else for `cases`.
fn check<S: Strategy>(name: &str, cases: u32, strategy: S, test: impl Fn(S::Value) -> Result<(), TestCaseError>)
where
    S::Value: std::fmt::Debug,
{
    let seconds: Option<f64> = std::env::var("FUZZ_SECONDS").ok().and_then(|s| s.parse().ok());
    let start = std::time::Instant::now();
    let mut total = 0u64;
    loop {
        let config = Config { cases: if seconds.is_some() { 200 } else { cases }, failure_persistence: None, ..Config::default() };
        let mut runner = if seconds.is_some() { TestRunner::new(config) } else { TestRunner::new_with_rng(config, proptest::test_runner::TestRng::deterministic_rng(proptest::test_runner::RngAlgorithm::ChaCha)) };
        if let Err(e) = runner.run(&strategy, &test) {
            panic!("{name}: {e}");
        }
        total += config_cases(seconds, cases);
        match seconds {
            Some(s) if start.elapsed().as_secs_f64() < s => continue,
            _ => break,
        }
    }
    if seconds.is_some() {
        use std::io::Write;
        let _ = writeln!(std::io::stderr().lock(), "fuzz {name}: {total} cases in {:.0} s, no failure", start.elapsed().as_secs_f64());
    }
}

fn config_cases(seconds: Option<f64>, cases: u32) -> u64 {
    if seconds.is_some() { 200 } else { cases as u64 }
}

/// Whatever the reader returns, it returns: a panic is the failure (the harness catches it).
fn no_panic<T>(r: std::thread::Result<T>) -> Result<(), TestCaseError> {
    r.map(|_| ()).map_err(|e| TestCaseError::fail(format!("panicked: {}", e.downcast_ref::<String>().cloned().or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_default())))
}

fn example() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/example.json")).unwrap()
}

#[test]
fn mutated_json_is_read_or_refused() {
    let text = example();
    check("json", 400, edits(), |e| {
        let t = apply(&text, &e);
        no_panic(std::panic::catch_unwind(|| Model::from_json_str(&t, Some("fuzz.json"))))
    });
}

/// Windows files, the plain array and the page's export with its exact point, mutated: read or
/// refused, never a panic; a file that is read holds finite increasing pairs and a positive k.
#[test]
fn mutated_windows_files_are_read_or_refused() {
    let text = r#"{"windows": [[0.05, 0.2], [0.05, 0.2], [0.1, 0.5]], "exact_k": [0.1013]}"#;
    check("windows", 300, edits(), |e| {
        let t = apply(text, &e);
        let r = std::panic::catch_unwind(|| flutterlab::cli::parse_windows_file(&t, "fuzz-windows.json", 3));
        match r {
            Err(_) => Err(TestCaseError::fail(format!("panic on {t:?}"))),
            Ok(Ok((w, exact))) => {
                if w.len() != 3 || w.iter().any(|(a, b)| !(a.is_finite() && b.is_finite() && b >= a)) || exact.is_some_and(|k| !(k > 0.0 && k.is_finite())) {
                    return Err(TestCaseError::fail(format!("read badly: {t:?} -> {w:?} {exact:?}")));
                }
                Ok(())
            }
            Ok(Err(e)) => {
                let m = e.to_string();
                if m.contains("fuzz-windows.json") { Ok(()) } else { Err(TestCaseError::fail(format!("the error does not name the file: {m}"))) }
            }
        }
    });
}

#[test]
fn random_bytes_are_refused_by_every_reader() {
    check("bytes", 300, prop::collection::vec(any::<u8>(), 0..400), |bytes| {
        let t = String::from_utf8_lossy(&bytes).into_owned();
        no_panic(std::panic::catch_unwind(|| {
            let _ = Model::from_json_str(&t, Some("fuzz.json"));
            let _ = nastran::read_op4("fuzz.op4", &t);
            let _ = nastran::read_f06_eigenvalues("fuzz.f06", &t);
            let files: HashMap<String, String> = [("fuzz.bdf".to_string(), t.clone())].into();
            let _ = nastran::read_bulk("fuzz.bdf", &files);
        }))
    });
}

#[test]
fn mutated_op4_is_read_or_refused() {
    let text = std::fs::read_to_string(format!("{BAH}/bah_plane_qhh.op4")).unwrap();
    // the first matrix's header and a few columns keep each case small
    let head: String = text.lines().take(120).collect::<Vec<_>>().join("\n");
    check("op4", 300, edits(), |e| {
        let t = apply(&head, &e);
        no_panic(std::panic::catch_unwind(|| nastran::read_op4("fuzz.op4", &t)))
    });
}

#[test]
fn mutated_decks_and_f06_import_or_are_refused() {
    let files = bah_files();
    let f06_table: String = {
        let t = &files["bah_plane_qhh.f06"];
        let at = t.find("AFTER AUGMENTATION").unwrap();
        let start = t[..at].rfind('\n').unwrap_or(0);
        t[start..].lines().take(24).collect::<Vec<_>>().join("\n")
    };
    check("nastran", 150, (edits(), 0..3usize), |(e, which)| {
        let mut fs = files.clone();
        let name = ["bah_plane_qhh.bdf", "aero_bah.inc", "bah_plane_qhh.f06"][which];
        let base = if which == 2 { f06_table.clone() } else { fs[name].clone() };
        fs.insert(name.to_string(), apply(&base, &e));
        no_panic(std::panic::catch_unwind(|| nastran::import(Some("bah_plane_qhh.bdf"), "bah_plane_qhh.op4", Some("bah_plane_qhh.f06"), &fs, &Default::default())))
    });
}

/// Numbers of a valid data set replaced by extreme values: the analysis (every method) either
/// runs or returns an error; it never panics, and what it returns holds finite numbers.
#[test]
fn mutated_numbers_analyze_or_are_refused() {
    // the 2-DOF example, and the flap section with its control section (closed loop)
    let sets: Vec<serde_json::Value> = [example(), std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/www/data/typical-section-flap.json")).unwrap()].iter().map(|t| serde_json::from_str(t).unwrap()).collect();
    let values = [0.0, -0.0, 1e-300, -1e-300, 1e300, -1e300, 1e-8, 1e8, -1.0, 3.0, 1e154];
    let methods = [Method::NonPade, Method::pade(2), Method::PK, Method::K];
    check("analysis", 120, (prop::collection::vec((0..4000usize, 0..values.len()), 1..4), 0..methods.len(), 0..sets.len()), |(changes, m, set)| {
        let mut v = sets[set].clone();
        let mut numbers: Vec<String> = vec![];
        collect_numbers(&v, String::new(), &mut numbers);
        for (i, x) in &changes {
            if let Some(slot) = v.pointer_mut(&numbers[i % numbers.len()]) {
                *slot = serde_json::json!(values[*x]);
            }
        }
        let Ok(model) = Model::from_value(&v) else { return Ok(()) };
        ANALYZED.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let r = std::panic::catch_unwind(|| {
            let mut s = Settings::defaults(&model);
            s.method = methods[m];
            s.windows = Windows::Auto;
            s.sweep.points = 20;
            s.closed_loop = model.control.is_some();
            flutter::analyze(&model, &s)
        });
        match r {
            Err(_) => no_panic(r.map(|_| ())),
            Ok(Err(_)) => Ok(()),
            Ok(Ok(an)) => {
                for b in &an.branches {
                    for p in &b.roots {
                        prop_assert!(p.p.re.is_finite() && p.p.im.is_finite(), "non-finite root {:?}", p.p);
                    }
                }
                if let Some(f) = an.flutter_point() {
                    prop_assert!(f.velocity.is_finite() && f.frequency.is_finite());
                }
                Ok(())
            }
        }
    });
    let n = ANALYZED.load(std::sync::atomic::Ordering::Relaxed);
    // most cases must reach the analysis, or the property tests the validation only
    assert!(n >= 30, "only {n} mutated data sets were valid enough to analyze");
    if std::env::var_os("FUZZ_SECONDS").is_some() {
        use std::io::Write;
        let _ = writeln!(std::io::stderr().lock(), "fuzz analysis: {n} data sets analyzed");
    }
}

static ANALYZED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// JSON pointers of every number in `v`.
fn collect_numbers(v: &serde_json::Value, at: String, out: &mut Vec<String>) {
    match v {
        serde_json::Value::Number(_) => out.push(at),
        serde_json::Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| collect_numbers(x, format!("{at}/{i}"), out)),
        serde_json::Value::Object(o) => o.iter().for_each(|(k, x)| collect_numbers(x, format!("{at}/{}", k.replace('~', "~0").replace('/', "~1")), out)),
        _ => {}
    }
}
