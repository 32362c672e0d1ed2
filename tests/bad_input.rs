//! Malformed and hostile inputs (the corpus in tests/data/bad/): each is refused with exit
//! status 2 and one line on stderr naming the file, the field or card and line, within a time
//! bound; nothing outside a deck's folder is read. The start of issue 11's corpus.
mod common;
use common::*;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const BAD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/bad");

/// Run the command line with a deadline; (exit code, stderr, seconds).
fn run(args: &[&str]) -> (Option<i32>, String, f64) {
    let t = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_flutterlab")).args(args).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
    let deadline = Duration::from_secs(20);
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            use std::io::Read;
            child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
            return (status.code(), err, t.elapsed().as_secs_f64());
        }
        if t.elapsed() > deadline {
            let _ = child.kill();
            panic!("flutterlab {args:?} still running after {deadline:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Exit 2, one line, every expected piece in it, under 10 s.
fn refused(args: &[&str], expect: &[&str]) {
    let (code, err, secs) = run(args);
    assert_eq!(code, Some(2), "{args:?}: exit {code:?}, stderr {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: not one line: {err}");
    for e in expect {
        assert!(err.contains(e), "{args:?}: {e:?} missing from {err}");
    }
    assert!(secs < 10.0, "{args:?}: took {secs} s");
}

/// An output path of its own for every call (tests run in parallel threads of one process).
fn out() -> String {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let i = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    std::env::temp_dir().join(format!("flutterlab-bad-{}-{i}.json", std::process::id())).to_string_lossy().into_owned()
}

#[test]
fn a_reduced_frequency_whose_powers_overflow_is_refused_not_a_hang() {
    let f = format!("{BAD}/k-1e200.json");
    refused(&["analyze", &f], &["non-finite", "mode 0"]);
    refused(&["analyze", &f, "--method", "pade:2"], &["non-finite"]);
}

#[test]
fn includes_outside_the_decks_folder_are_refused_before_reading() {
    let op4 = format!("{BAH}/bah_plane_qhh.op4");
    for (deck, name, line) in [("include-absolute.bdf", "/etc/passwd", 2), ("include-dotdot.bdf", "../../../../etc/passwd", 2), ("include-device.bdf", "/dev/zero", 1)] {
        let d = format!("{BAD}/{deck}");
        refused(&["import", "nastran", "--bdf", &d, "--op4", &op4, "-o", &out()], &[&format!("{deck}:{line}:"), &format!("INCLUDE '{name}'"), "deck's folder"]);
        // the refused file's text never appears
        let (_, err, _) = run(&["import", "nastran", "--bdf", &d, "--op4", &op4, "-o", &out()]);
        assert!(!err.contains("root:"), "{err}");
    }
}

#[cfg(unix)]
#[test]
fn a_symbolic_link_out_of_the_folder_is_refused() {
    let dir = std::env::temp_dir().join(format!("flutterlab-link-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let link = dir.join("outside.inc");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink("/etc/passwd", &link).unwrap();
    let deck = dir.join("deck.bdf");
    std::fs::write(&deck, "INCLUDE 'outside.inc'\nBEGIN BULK\nENDDATA\n").unwrap();
    let op4 = format!("{BAH}/bah_plane_qhh.op4");
    refused(&["import", "nastran", "--bdf", &deck.to_string_lossy(), "--op4", &op4, "-o", &out()], &["deck.bdf:1:", "INCLUDE 'outside.inc'", "link"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn op4_headers_are_checked_before_anything_is_allocated() {
    for (f, what) in [("op4-negative-columns.op4", "negative column count"), ("op4-huge-rows.op4", "over the limit of 10000")] {
        let p = format!("{BAD}/{f}");
        refused(&["import", "nastran", "--op4", &p, "--refc", "1", "--rhoref", "1", "--mach", "0", "--k", "0.1", "-o", &out()], &[&format!("{f}:1:"), what]);
    }
}

/// A UTF-8 byte-order mark before the JSON is not an error.
#[test]
fn a_byte_order_mark_is_accepted() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/example.json")).unwrap();
    let p = std::env::temp_dir().join(format!("flutterlab-bom-{}.json", std::process::id()));
    std::fs::write(&p, format!("\u{feff}{text}")).unwrap();
    let (code, err, _) = run(&["analyze", &p.to_string_lossy()]);
    assert_eq!(code, Some(0), "{err}");
    let plain = Command::new(env!("CARGO_BIN_EXE_flutterlab")).args(["analyze", concat!(env!("CARGO_MANIFEST_DIR"), "/docs/example.json"), "--json"]).output().unwrap();
    let bom = Command::new(env!("CARGO_BIN_EXE_flutterlab")).args(["analyze", &p.to_string_lossy(), "--json"]).output().unwrap();
    let (a, b): (serde_json::Value, serde_json::Value) = (serde_json::from_slice(&plain.stdout).unwrap(), serde_json::from_slice(&bom.stdout).unwrap());
    assert_eq!(a["flutter_point"], b["flutter_point"]);
    std::fs::remove_file(&p).unwrap();
}

/// Options used wrongly are one clear line: a value given to a switch, `--lags` with a method
/// that has no lags, and `-o` naming an input of the import.
#[test]
fn misused_options_are_refused() {
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/example.json");
    refused(&["analyze", data, "--json=no"], &["--json", "takes no value"]);
    refused(&["analyze", data, "--lags", "0.1,0.2"], &["--lags", "nonpade"]);
    refused(&["analyze", data, "--method", "pk", "--lags", "0.1"], &["--lags", "pk"]);
    let op4 = std::env::temp_dir().join(format!("flutterlab-same-{}.op4", std::process::id()));
    std::fs::copy(format!("{BAH}/bah_plane_qhh.op4"), &op4).unwrap();
    let before = std::fs::read(&op4).unwrap();
    let p = op4.to_string_lossy().into_owned();
    refused(&["import", "nastran", "--op4", &p, "--refc", "1", "--rhoref", "1", "--mach", "0", "--k", "0.1", "-o", &p], &["-o", "is the input file"]);
    assert_eq!(std::fs::read(&op4).unwrap(), before, "the input was not touched");
    std::fs::remove_file(&op4).unwrap();
}

/// An FLFACT value that is not a finite number is an error naming the card's line (it was
/// dropped before), and a THRU count is bounded before the values are generated.
#[test]
fn flfact_values_are_numbers_and_thru_is_bounded() {
    for (i, (card, what)) in [("FLFACT,4,NaN", "FLFACT 4: value 1 \"NaN\" is not a finite number"), ("FLFACT,4,0.5,THRU,1.5,999999999999", "over the limit of 10000")].into_iter().enumerate() {
        let dir = std::env::temp_dir().join(format!("flutterlab-flfact-{}-{i}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for f in ["bah_plane_qhh.op4", "aero_bah.inc", "structure_bah.inc", "interface_bah.inc"] {
            std::fs::copy(format!("{BAH}/{f}"), dir.join(f)).unwrap();
        }
        let deck = std::fs::read_to_string(format!("{BAH}/bah_plane_qhh.bdf")).unwrap();
        let line = deck.lines().position(|l| l.starts_with("FLFACT,4,")).unwrap() + 1;
        let deck: String = deck.lines().map(|l| if l.starts_with("FLFACT,4,") { card.to_string() } else { l.to_string() }).collect::<Vec<_>>().join("\n");
        let bdf = dir.join("deck.bdf");
        std::fs::write(&bdf, deck).unwrap();
        let op4 = dir.join("bah_plane_qhh.op4");
        refused(&["import", "nastran", "--bdf", &bdf.to_string_lossy(), "--op4", &op4.to_string_lossy(), "-o", &out()], &[&format!("deck.bdf:{line}:"), what]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
