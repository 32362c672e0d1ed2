//! The command-line contract (section 9 of the core issue), run as a user would.
mod common;
use common::*;
use std::process::Command;

fn flutterlab(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_flutterlab")).args(args).output().unwrap()
}

/// A path of its own for every call (a folder of its own, removed with the value, also when the
/// test fails), so tests that run in parallel threads never write or read each other's files
/// (import_bah is called by several of them).
fn tmp(name: &str) -> TempFile {
    TempFile::new("test", name)
}

fn import_bah() -> TempFile {
    let out = tmp("bah.json");
    let o = flutterlab(&["import", "nastran", "--bdf", &format!("{BAH}/bah_plane_qhh.bdf"), "--op4", &format!("{BAH}/bah_plane_qhh.op4"), "--f06", &format!("{BAH}/bah_plane_qhh.f06"), "-o", &out]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

#[test]
fn analyze_json_contract_on_bah() {
    let data = import_bah();
    let o = flutterlab(&["analyze", &data, "--mach", "0.2", "--method", "pk", "--json"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    assert_eq!(text.trim().lines().count(), 1, "exactly one JSON object on stdout");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["method"], "pk");
    assert_eq!(v["mach"], 0.2);
    assert_eq!(v["order"], 20);
    assert_eq!(v["windows"].as_array().unwrap().len(), 10);
    let f = &v["flutter"][0];
    for key in ["velocity", "density", "dynamic_pressure", "frequency", "k", "mode", "kind"] {
        assert!(!f[key].is_null(), "flutter field {key}");
    }
    assert_eq!(f["kind"], "onset");
    assert!(rel(f["velocity"].as_f64().unwrap(), 394.03) < 3e-3);
    assert!(rel(f["frequency"].as_f64().unwrap() / (2.0 * std::f64::consts::PI), 3.178) < 3e-3);
    assert!(v["divergence"].is_array());
    // the library gives the same numbers
    let m = bah_model();
    let mut s = settings(&m, flutterlab::flutter::Method::PK, flutterlab::flutter::Windows::Auto);
    s.mach = Some(0.2);
    let lib = flutterlab::flutter::analyze(&m, &s).unwrap();
    assert_eq!(lib.flutter_point().unwrap().velocity, f["velocity"].as_f64().unwrap());
    // the report names the table's interpolation, and `--spline` moves p-k's point
    assert_eq!(v["spline"], "cubic");
    let n: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", &data, "--mach", "0.2", "--method", "pk", "--spline", "nastran", "--json"]).stdout).unwrap();
    assert_eq!(n["spline"], "nastran");
    let vn = n["flutter_point"]["velocity"].as_f64().unwrap();
    assert!(rel(vn, f["velocity"].as_f64().unwrap()) > 1e-6 && rel(vn, 394.03) < 3e-3, "{vn}");
}

#[test]
fn pade_order_and_windows_file() {
    let data = import_bah();
    let v: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", &data, "--mach", "0.2", "--method", "pade:4", "--json"]).stdout).unwrap();
    assert_eq!(v["order"], 60);
    let w = tmp("w.json");
    std::fs::write(&w, "[[0.05,0.2],[0.05,0.2],[0.05,0.2],[0.05,0.2],[0.05,0.5],[0.05,0.5],[0.1,1.0],[0.1,1.2],[0.2,2],[0.2,3]]").unwrap();
    let v: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", &data, "--mach", "0.2", "--windows", &w, "--json"]).stdout).unwrap();
    assert_eq!(v["windows"][0], serde_json::json!([0.05, 0.2]));
    assert_eq!(v["order"], 20);
    // the automatic windows with their exact point, written as the page exports them, read back
    // as `--windows auto` gives them; without the point, the plain least squares over them
    let auto: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", &data, "--mach", "0.2", "--json"]).stdout).unwrap();
    assert_eq!(auto["exact_k"].as_array().map(Vec::len), Some(1));
    let wx = tmp("wx.json");
    std::fs::write(&wx, serde_json::json!({"windows": auto["windows"], "exact_k": auto["exact_k"]}).to_string()).unwrap();
    let wp = tmp("wp.json");
    std::fs::write(&wp, auto["windows"].to_string()).unwrap();
    let vx: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", &data, "--mach", "0.2", "--windows", &wx, "--json"]).stdout).unwrap();
    let vp: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", &data, "--mach", "0.2", "--windows", &wp, "--json"]).stdout).unwrap();
    let fv = |v: &serde_json::Value| v["flutter_point"]["velocity"].as_f64().unwrap();
    assert!(rel(fv(&vx), fv(&auto)) < 1e-9, "{} against {}", fv(&vx), fv(&auto));
    assert_eq!(vx["exact_k"], auto["exact_k"]);
    assert_eq!(vp["exact_k"], serde_json::json!([]));
    assert!(rel(fv(&vp), fv(&auto)) > 1e-6, "the plain fit is not the exact one");
    // dynamic-pressure sweep at V = 394.03 puts flutter near q = rho V^2 / 2
    let v: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", &data, "--mach", "0.2", "--method", "pk", "--sweep", "dynamic-pressure", "--velocity", "394.03", "--from", "20000", "--to", "150000", "--points", "30", "--json"]).stdout).unwrap();
    let q = v["flutter"][0]["dynamic_pressure"].as_f64().unwrap();
    assert!(rel(q, 0.5 * 1.225 * 394.03 * 394.03) < 1e-2, "q = {q}");
}

#[test]
fn readable_table_lists_roots_and_points() {
    let data = import_bah();
    let o = flutterlab(&["analyze", &data, "--mach", "0.2", "--method", "pk", "--points", "15"]);
    let t = String::from_utf8(o.stdout).unwrap();
    assert!(t.contains("ROOT 3") && t.contains("DAMPING g") && t.contains("FLUTTER POINTS") && t.contains("DIVERGENCE POINTS"));
}

#[test]
fn bad_input_exits_2_with_one_line() {
    let bad = tmp("bad.json");
    std::fs::write(&bad, "{\"schema\": \"flutter-aero/1\", \"units\": \"SI\", \"reference_length\": 1}").unwrap();
    for args in [
        vec!["analyze", bad.as_str()],
        vec!["analyze", "/nonexistent/file.json"],
        vec!["analyze"],
        vec!["analyze", bad.as_str(), "--method", "pade:9"],
        vec!["frobnicate"],
    ] {
        let o = flutterlab(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = String::from_utf8(o.stderr).unwrap();
        assert_eq!(e.trim_end().lines().count(), 1, "{args:?}: {e}");
        assert!(!e.contains("panicked") && !e.contains("RUST_BACKTRACE"));
    }
    let o = flutterlab(&["analyze", &bad]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("bad.json: modes"));
}

#[test]
fn generate_then_analyze_typical_section() {
    let out = tmp("ts.json");
    assert!(flutterlab(&["generate", "typical-section", "-o", &out]).status.success());
    let v: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", &out, "--method", "k", "--json"]).stdout).unwrap();
    let u = v["flutter"][0]["velocity"].as_f64().unwrap();
    assert!((u / 100.0 - 2.18).abs() < 0.01, "U_F / b w_theta = {}", u / 100.0);
}

#[test]
fn readme_goland_commands_show_the_published_flutter_point() {
    let out = tmp("goland.json");
    let o = flutterlab(&["generate", "goland", "-o", &out]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = flutterlab(&["analyze", &out, "--method", "pk", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let f = &v["flutter"][0];
    // published strip-theory Goland flutter: about 450 ft/s, 70 rad/s
    assert!(rel(f["velocity"].as_f64().unwrap(), 450.0) < 0.015);
    assert!(rel(f["frequency"].as_f64().unwrap(), 70.0) < 0.015);
    // the readable table names the flutter mode
    let o = flutterlab(&["analyze", &out]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("FLUTTER POINTS"));
    // a bad generator option is one clear line and exit status 2
    let o = flutterlab(&["generate", "goland", "--units", "imperial", "-o", &out]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--units"));
}

#[test]
fn closed_loop_on_the_command_line() {
    let out = tmp("flap.json");
    let o = flutterlab(&["generate", "typical-section", "--flap-as-control", "-o", &out]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let run = |extra: &[&str]| -> serde_json::Value {
        let mut args = vec!["analyze", out.as_str(), "--method", "pk", "--json"];
        args.extend_from_slice(extra);
        let o = flutterlab(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let open = run(&[]);
    let closed = run(&["--closed-loop"]);
    let zero = run(&["--closed-loop", "--gain", "0"]);
    assert_eq!(open["loop"], "open");
    assert_eq!(closed["loop"], "closed");
    let v = |r: &serde_json::Value| r["flutter"].as_array().unwrap().iter().find(|f| f["kind"] == "onset").unwrap()["velocity"].as_f64().unwrap();
    assert!(v(&closed) > 1.05 * v(&open), "the documented law raises the flutter speed");
    assert!(rel(v(&zero), v(&open)) < 1e-8);
    // the non-Padé order: 2n + 3 actuator states + 1 law state
    let o = flutterlab(&["analyze", &out, "--closed-loop", "--json"]);
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(r["order"], 8);
    let o = flutterlab(&["analyze", &out, "--gain", "2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--closed-loop"));
    // a method the registry keeps open loop (the g-method) is refused closed, in one line
    // naming it and the methods that close the loop
    let o = flutterlab(&["analyze", &out, "--method", "g", "--closed-loop"]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("--method g runs open loop") && e.contains("pk") && e.lines().count() == 1, "{e}");
    let o = flutterlab(&["analyze", &format!("{BAH}/../../../www/data/typical-section.json"), "--closed-loop"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("control section"));
}

#[test]
fn roots_json_lists_every_tracked_root_at_every_sweep_point() {
    let data = format!("{}/www/data/bah-plane.json", env!("CARGO_MANIFEST_DIR"));
    for method in ["pk", "nonpade", "ms:8"] {
        let o = flutterlab(&["analyze", &data, "--method", method, "--points", "20", "--json", "--roots"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let roots = v["roots"].as_array().unwrap();
        // the library's branches, point for point
        let m = flutterlab::Model::from_json_str(&std::fs::read_to_string(&data).unwrap(), None).unwrap();
        let mut s = flutterlab::flutter::Settings::defaults(&m);
        s.method = flutterlab::flutter::Method::parse(method).unwrap();
        s.sweep.points = 20;
        let an = flutterlab::flutter::analyze(&m, &s).unwrap();
        assert_eq!(roots.len(), an.branches.len(), "{method}");
        let wmax = m.natural_frequencies().into_iter().fold(0.0, f64::max);
        let mut real = 0;
        for (r, br) in roots.iter().zip(&an.branches) {
            let pts = r["points"].as_array().unwrap();
            assert_eq!(pts.len(), br.roots.len());
            for (p, root) in pts.iter().zip(&br.roots) {
                let (re, im, v_) = (p["re"].as_f64().unwrap(), p["im"].as_f64().unwrap(), p["velocity"].as_f64().unwrap());
                // (serde_json's default parser may differ from the printed value in the last bit)
                let same = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs());
                assert!(same(re, root.p.re) && same(im, root.p.im), "{re} {im} vs {}", root.p);
                assert_eq!(p["frequency"].as_f64().unwrap(), im);
                assert!((p["k"].as_f64().unwrap() - im * m.reference_length / v_).abs() <= 1e-12 * (1.0 + im.abs()));
                assert!((p["dynamic_pressure"].as_f64().unwrap() - 0.5 * p["density"].as_f64().unwrap() * v_ * v_).abs() <= 1e-9 * v_ * v_);
                if im.abs() <= 1e-6 * wmax {
                    assert!(p["g"].is_null(), "a real root has no damping");
                    real += 1;
                } else {
                    assert!((p["g"].as_f64().unwrap() - 2.0 * re / im).abs() <= 1e-12 * (2.0 * re / im).abs().max(1e-300));
                }
            }
        }
        // BAH has rigid-body modes: p-k follows its real flight-dynamics roots too
        if method == "pk" {
            assert!(real > 0);
        }
    }
    let o = flutterlab(&["analyze", &data, "--roots"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--json"));
}

#[test]
fn pade_exact_switch_and_fit_fields() {
    let data = format!("{}/www/data/bah-plane.json", env!("CARGO_MANIFEST_DIR"));
    let j = |args: &[&str]| -> serde_json::Value { serde_json::from_slice(&flutterlab(args).stdout).unwrap() };
    let on = j(&["analyze", &data, "--method", "ms:8", "--json"]);
    assert_eq!(on["order"], 28);
    assert!(on["fit"]["iterations"].as_u64().unwrap() >= 1);
    assert!(on["fit"]["error"].as_f64().unwrap() < 0.05);
    assert_eq!(on["exact_k"].as_array().unwrap().len(), 1);
    let off = j(&["analyze", &data, "--method", "ms:8", "--pade-exact", "off", "--json"]);
    assert!(off["exact_k"].as_array().unwrap().is_empty());
    let o = flutterlab(&["analyze", &data, "--pade-exact", "maybe"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--pade-exact"));
}

#[test]
fn several_files_with_jsonl_one_line_each_and_errors_in_place() {
    let root = env!("CARGO_MANIFEST_DIR");
    let g = format!("{root}/www/data/goland.json");
    let t = format!("{root}/www/data/typical-section.json");
    let bad = tmp("jsonl-bad.json");
    std::fs::write(&bad, "{\"schema\": \"flutter-aero/1\"}").unwrap();
    let o = flutterlab(&["analyze", &g, &bad, &t, "--jsonl"]);
    assert_eq!(o.status.code(), Some(2));
    let text = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[0]["file"], g.as_str());
    assert_eq!(lines[1]["file"], bad.as_str());
    assert!(lines[1]["error"].as_str().unwrap().contains("jsonl-bad.json"));
    assert_eq!(lines[2]["file"], t.as_str());
    // each line is the single-file --json report of its file
    for (line, f) in [(&lines[0], &g), (&lines[2], &t)] {
        let mut one: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", f, "--json"]).stdout).unwrap();
        one["file"] = serde_json::Value::String(f.to_string());
        assert_eq!(line, &one);
    }
    assert!(String::from_utf8_lossy(&o.stderr).contains("1 of 3 data files failed"));
    // --json stays one object for one file
    let o = flutterlab(&["analyze", &g, &t, "--json"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--jsonl"));
}

/// `--threads` changes how a large model's sweep is run, never its numbers; a bad count is one
/// clear line and exit status 2.
#[test]
fn threads_option_leaves_the_report_unchanged() {
    let out = tmp("goland20.json");
    let o = flutterlab(&["generate", "goland", "--modes", "20", "--elements", "40", "-o", &out]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let run = |t: &str| {
        let o = flutterlab(&["analyze", &out, "--windows", "full", "--threads", t, "--json", "--roots"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        o.stdout
    };
    assert_eq!(run("1"), run("2"));
    let o = flutterlab(&["analyze", &out, "--threads", "0"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--threads") && err.lines().count() == 1, "{err}");
}

/// `sensitivity`: each row's four numbers are the change of V_F that `analyze --windows` gives
/// for the moved windows (the independent route: the analysis run again from the command line).
#[test]
fn sensitivity_numbers_are_the_command_lines_moved_windows() {
    let data = import_bah();
    let o = flutterlab(&["sensitivity", &data, "--mach", "0.2", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = s["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 10);
    let windows: Vec<(f64, f64)> = rows.iter().map(|r| (r["window"][0].as_f64().unwrap(), r["window"][1].as_f64().unwrap())).collect();
    // the reference: the same windows by plain least squares, as the moved ones (a windows file
    // without an exact point), not the automatic windows' exact-point result
    let wf = tmp("same.json");
    std::fs::write(&wf, serde_json::to_string(&windows.iter().map(|p| vec![p.0, p.1]).collect::<Vec<_>>()).unwrap()).unwrap();
    let same: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", &data, "--mach", "0.2", "--windows", &wf, "--json"]).stdout).unwrap();
    let v0 = s["reference"].as_f64().unwrap();
    assert_eq!(v0, same["flutter_point"]["velocity"].as_f64().unwrap());
    assert!(s["fit"].as_str().unwrap().contains("plain least squares"));
    let model: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&data).unwrap()).unwrap();
    let k: Vec<f64> = model["aero"][1]["k"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let idx = |x: f64| k.iter().position(|&y| y == x).expect("windows on tabular k");
    let flutter_row = s["flutter_point"]["mode"].as_u64().unwrap() as usize;
    let mut checked = 0;
    for (row, (name, da, db)) in [(flutter_row, ("kmax_up", 0, 1)), (flutter_row, ("kmin_down", -1, 0)), (0, ("kmax_down", 0, -1))] {
        let (a, b) = (idx(windows[row].0) as isize + da, idx(windows[row].1) as isize + db);
        let got = &rows[row][name];
        if a < 0 || b as usize >= k.len() || b - a + 1 < 3 {
            assert!(got.is_null(), "row {row} {name}: the move is impossible, so no number: {got}");
            continue;
        }
        let mut w = windows.clone();
        w[row] = (k[a as usize], k[b as usize]);
        let wf = tmp("moved.json");
        std::fs::write(&wf, serde_json::to_string(&w.iter().map(|p| vec![p.0, p.1]).collect::<Vec<_>>()).unwrap()).unwrap();
        let r = flutterlab(&["analyze", &data, "--mach", "0.2", "--windows", &wf, "--json"]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let an: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
        let v = an["flutter_point"]["velocity"].as_f64().unwrap();
        let want = 100.0 * (v - v0) / v0;
        assert!((got.as_f64().unwrap() - want).abs() <= 1e-9 * want.abs().max(1e-6), "row {row} {name}: {got} vs {want}");
        checked += 1;
    }
    assert!(checked >= 2, "{checked} moves checked");
    // a row the air does not load (its Q about 1e-14 of the largest: BAH's rows 4 and 9) moves
    // the flutter point by nothing, whichever end moves
    let qmax = |row: usize| -> f64 {
        model["aero"][1]["q"].as_array().unwrap().iter().flat_map(|m| ["re", "im"].map(|p| m[p][row].as_array().unwrap().iter().map(|x| x.as_f64().unwrap().abs()).fold(0.0, f64::max))).fold(0.0, f64::max)
    };
    let all = (0..10).map(qmax).fold(0.0, f64::max);
    for row in [4, 9] {
        assert!(qmax(row) < 1e-10 * all, "row {row} is unloaded: |Q| {} of {all}", qmax(row));
        for name in ["kmin_down", "kmin_up", "kmax_down", "kmax_up"] {
            if let Some(x) = rows[row][name].as_f64() {
                assert!(x.abs() < 1e-6, "row {row} {name}: {x} %");
            }
        }
    }
    // the readable table names every row
    let t = flutterlab(&["sensitivity", &data, "--mach", "0.2"]);
    assert!(t.status.success());
    assert_eq!(String::from_utf8_lossy(&t.stdout).lines().filter(|l| l.trim_start().starts_with(|c: char| c.is_ascii_digit())).count(), 10);
}

/// `sensitivity --map ROW`: every cell is the flutter velocity `analyze --windows` gives with
/// that row's window moved to the cell's k (checked on cells along the current window's row and
/// column and one far corner), the current window's cell is the base point, and the cells
/// holding fewer than three k are empty.
#[test]
fn window_map_cells_are_the_command_lines_moved_windows() {
    let data = import_bah();
    let sens = flutterlab(&["sensitivity", &data, "--mach", "0.2", "--json"]);
    let s: serde_json::Value = serde_json::from_slice(&sens.stdout).unwrap();
    let row = s["flutter_point"]["mode"].as_u64().unwrap() as usize;
    let windows: Vec<(f64, f64)> = s["rows"].as_array().unwrap().iter().map(|r| (r["window"][0].as_f64().unwrap(), r["window"][1].as_f64().unwrap())).collect();
    let o = flutterlab(&["sensitivity", &data, "--mach", "0.2", "--map", &row.to_string(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let k: Vec<f64> = m["k"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let (ca, cb) = (m["current"][0].as_u64().unwrap() as usize, m["current"][1].as_u64().unwrap() as usize);
    assert_eq!((k[ca], k[cb]), windows[row], "the current cell is the row's window");
    let base = m["base"].as_f64().unwrap();
    assert_eq!(base, s["reference"].as_f64().unwrap());
    let values = m["values"].as_array().unwrap();
    assert_eq!(values.len(), k.len());
    for (a, line) in values.iter().enumerate() {
        for (b, v) in line.as_array().unwrap().iter().enumerate() {
            if b + 1 < a + 3 {
                assert!(v.is_null(), "cell [{a}][{b}] holds fewer than 3 k");
            }
        }
    }
    let mut cells: Vec<(usize, usize)> = (0..k.len()).filter(|&b| b >= ca + 2).map(|b| (ca, b)).step_by(3).collect();
    cells.extend((0..=cb.saturating_sub(2)).map(|a| (a, cb)));
    cells.push((0, k.len() - 1));
    let mut checked = 0;
    for (a, b) in cells {
        let mut w = windows.clone();
        w[row] = (k[a], k[b]);
        let wf = tmp(&format!("map-{a}-{b}.json"));
        std::fs::write(&wf, serde_json::to_string(&w.iter().map(|p| vec![p.0, p.1]).collect::<Vec<_>>()).unwrap()).unwrap();
        let r = flutterlab(&["analyze", &data, "--mach", "0.2", "--windows", &wf, "--json"]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let an: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
        // (every cell, the current window's too, is plain least squares, as the file asks)
        let want = an["flutter_point"]["velocity"].as_f64();
        let got = values[a][b].as_f64();
        match (got, want) {
            (Some(g), Some(w)) => assert!((g - w).abs() <= 1e-9 * w, "cell [{a}][{b}]: {g} vs {w}"),
            (None, None) => {}
            other => panic!("cell [{a}][{b}]: map {:?}, analyze {:?}", other.0, other.1),
        }
        checked += 1;
    }
    assert!(checked >= 5, "{checked} cells");
    // the readable map marks the current window once, and a row out of range is one line
    let t = flutterlab(&["sensitivity", &data, "--mach", "0.2", "--map", &row.to_string()]);
    assert_eq!(String::from_utf8_lossy(&t.stdout).matches('*').count(), 2, "the legend's * and the current cell");
    let bad = flutterlab(&["sensitivity", &data, "--map", "10"]);
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("--map 10") && err.lines().count() == 1, "{err}");
}

/// A flutter crossing whose k lies above the table (the default typical section, its table cut
/// at k = 0.2 while the analytic flutter point, Theodorsen's C(k), has k_F of about 0.26) is named
/// in `k_warnings` and in the readable table, for p-k and the non-Padé method alike; with the
/// whole table (k to 2) there is none.
#[test]
fn a_flutter_point_beyond_the_table_is_named() {
    let (_, _, kf) = flutterlab::examples::typical::TypicalSection::default().exact_flutter().unwrap();
    assert!(kf > 0.22, "the analytic k_F = {kf}");
    let short = tmp("ts-short.json");
    let ks: Vec<String> = (0..=10).map(|i| format!("{}", i as f64 * 0.02)).collect();
    assert!(flutterlab(&["generate", "typical-section", "--k", &ks.join(","), "-o", &short]).status.success());
    let full = tmp("ts-full.json");
    assert!(flutterlab(&["generate", "typical-section", "-o", &full]).status.success());
    for method in ["pk", "nonpade"] {
        let v: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", &short, "--method", method, "--json"]).stdout).unwrap();
        let w: Vec<&str> = v["k_warnings"].as_array().unwrap().iter().map(|x| x.as_str().unwrap()).collect();
        assert!(w.iter().any(|s| s.contains("onset") && s.contains("above the table's largest k = 0.2")), "{method}: {w:?}");
        if method == "pk" {
            // p-k continues the table's spline: its point is listed, with the warning
            let k = v["flutter_point"]["k"].as_f64().unwrap();
            assert!(k > 0.2, "{method}: k = {k}");
        } else {
            // a fitted method's crossing there is its fit's extrapolation: named, not listed
            assert!(v["flutter_point"].is_null(), "{method}: {}", v["flutter_point"]);
            assert!(w.iter().any(|s| s.contains("onset") && s.ends_with("not listed as a flutter point")), "{method}: {w:?}");
        }
        let table = String::from_utf8_lossy(&flutterlab(&["analyze", &short, "--method", method]).stdout).into_owned();
        assert!(table.contains("WARNING: the onset at velocity"), "{method}: {table}");
        // the whole table: the flutter point (k about 0.3) is inside it and inside every
        // window; a crossing is named exactly when its k lies above k = 2 or, for the non-Padé
        // method, outside the window of its row (its low-speed recovery of the pitch root,
        // where the sweep's first points have k up to 4.6: named, not hidden)
        let v: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", &full, "--method", method, "--json"]).stdout).unwrap();
        let windows = v["windows"].as_array().unwrap().clone();
        let outside = |f: &serde_json::Value| {
            let k = f["k"].as_f64().unwrap();
            let w = &windows[f["mode"].as_u64().unwrap() as usize];
            k > 2.0 || (method == "nonpade" && (k < w[0].as_f64().unwrap() || k > w[1].as_f64().unwrap()))
        };
        let named: Vec<&str> = v["k_warnings"].as_array().unwrap().iter().map(|x| x.as_str().unwrap()).collect();
        let listed_outside = v["flutter"].as_array().unwrap().iter().filter(|f| outside(f)).count();
        if method == "pk" {
            assert_eq!(named.len(), listed_outside, "{method}: {named:?}");
        } else {
            // the non-Padé crossings outside their windows are named and set aside
            assert_eq!(listed_outside, 0, "{method}: {}", v["flutter"]);
            assert!(!named.is_empty() && named.iter().all(|s| s.contains("not listed as")), "{method}: {named:?}");
        }
        assert!(v["flutter_point"]["k"].as_f64().unwrap() < 2.0);
        assert!(!v["k_warnings"].to_string().contains("onset"), "{method}: {}", v["k_warnings"]);
    }
}

/// A sweep without flutter says how far it looked: BAH at Mach 0.2 and rho = 0.5 flutters near
/// 683 m/s (p-k over a sweep to 900 m/s), beyond its stored sweep's 450 m/s; the JSON's
/// `searched_to` and the table's line name that end, and a batch's error line names its case.
#[test]
fn a_sweep_without_flutter_says_how_far_it_looked() {
    let bah = concat!(env!("CARGO_MANIFEST_DIR"), "/www/data/bah-plane.json");
    let o = flutterlab(&["analyze", bah, "--mach", "0.2", "--density", "0.5", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["flutter_point"].is_null());
    let to = v["searched_to"]["velocity"].as_f64().unwrap();
    assert_eq!(to, v["sweep"]["to"].as_f64().unwrap());
    assert!((v["searched_to"]["dynamic_pressure"].as_f64().unwrap() - 0.5 * 0.5 * to * to).abs() < 1e-9 * to * to);
    let far = flutterlab(&["analyze", bah, "--mach", "0.2", "--density", "0.5", "--to", "900", "--method", "pk", "--json"]);
    let far: serde_json::Value = serde_json::from_slice(&far.stdout).unwrap();
    let vf = far["flutter_point"]["velocity"].as_f64().unwrap();
    assert!(vf > to, "p-k flutters at {vf}, beyond the sweep's {to}");
    let text = String::from_utf8(flutterlab(&["analyze", bah, "--mach", "0.2", "--density", "0.5"]).stdout).unwrap();
    assert!(text.contains(&format!("no flutter point up to V = {} m/s", flutterlab::report::sig6(to))), "{text}");
    // --to auto doubles the end until the flutter point: the default's within half a percent of
    // p-k's (the accuracy docs/methods.md states), the extension named in the notes
    let auto: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", bah, "--mach", "0.2", "--density", "0.5", "--to", "auto", "--json"]).stdout).unwrap();
    let va = auto["flutter_point"]["velocity"].as_f64().unwrap();
    assert!((va - vf).abs() <= 5e-3 * vf, "--to auto {va} against p-k {vf}");
    assert!(auto["searched_to"]["velocity"].as_f64().unwrap() >= va);
    assert!(auto["notes"].as_array().unwrap().iter().any(|n| n.as_str().unwrap().starts_with("--to auto: the sweep extended to")), "{}", auto["notes"]);
    let line = String::from_utf8(flutterlab(&["analyze", bah, "/nonexistent.json", "--mach", "0.2", "--density", "0.5", "--jsonl"]).stdout).unwrap();
    let err: serde_json::Value = serde_json::from_str(line.lines().nth(1).unwrap()).unwrap();
    assert!(err["error"].is_string());
    assert_eq!((err["mach"].as_f64(), err["density"].as_f64()), (Some(0.2), Some(0.5)));
}

/// Six significant digits in the readable outputs, by the definition: never `0.000000` for a
/// small density nor sixteen digits of round-off.
#[test]
fn readable_numbers_have_six_significant_digits() {
    use flutterlab::report::sig6;
    assert_eq!(sig6(1.1468e-7), "1.14680e-7");
    assert_eq!(sig6(16794.45729844621), "16794.5");
    assert_eq!(sig6(11.000000000000002), "11.0000");
    assert_eq!(sig6(394.12101412), "394.121");
    assert_eq!(sig6(0.101334), "0.101334");
    assert_eq!(sig6(0.0), "0");
    assert_eq!(sig6(-2.5e9), "-2.50000e9");
}

/// The readable table gives the answer first (flutter and divergence points, with units), a
/// legend, then the roots; `--summary` the answer alone; `--format csv` every root's V-g-f as
/// the page's CSV export; `import` without -o writes the data set to stdout as -o would.
#[test]
fn the_readable_report_puts_the_answer_first() {
    let bah = concat!(env!("CARGO_MANIFEST_DIR"), "/www/data/bah-plane.json");
    let json: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", bah, "--json"]).stdout).unwrap();
    let fp = &json["flutter_point"];
    let table = String::from_utf8(flutterlab(&["analyze", bah]).stdout).unwrap();
    let (answer, roots) = (table.find("FLUTTER POINTS").unwrap(), table.find("\nROOT 1 ").unwrap());
    assert!(answer < roots && table.find("DIVERGENCE POINTS").unwrap() < roots && table.find("LEGEND:").unwrap() < roots, "the answer comes first");
    let onset = table.lines().find(|l| l.trim_start().starts_with("onset") && !l.contains("[rigid]")).unwrap();
    let v = flutterlab::report::sig6(fp["velocity"].as_f64().unwrap());
    assert!(onset.contains(&format!("V = {v} m/s")) && onset.contains("kg/m^3") && onset.contains(" Pa") && onset.contains("rad/s") && onset.contains("Hz"), "{onset}");
    let summary = String::from_utf8(flutterlab(&["analyze", bah, "--summary"]).stdout).unwrap();
    assert!(summary.contains(onset) && !summary.contains("ROOT 1 "), "{summary}");
    let csv = String::from_utf8(flutterlab(&["analyze", bah, "--format", "csv"]).stdout).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("branch,mode,velocity,dynamic_pressure,density,g,omega,f,re_p,im_p,k,extrapolated"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|x| x.parse().unwrap_or(f64::NAN)).collect()).collect();
    assert_eq!(rows[0][2], json["sweep"]["from"].as_f64().unwrap());
    // the last column is the roots' mark, point by point as `--roots` gives it
    let roots: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", bah, "--json", "--roots"]).stdout).unwrap();
    let marks: Vec<f64> = roots["roots"].as_array().unwrap().iter().flat_map(|r| r["points"].as_array().unwrap().iter().map(|p| if p["extrapolated"].as_bool().unwrap() { 1.0 } else { 0.0 })).collect();
    assert_eq!(rows.iter().map(|r| r[11]).collect::<Vec<_>>(), marks);
    assert!(marks.contains(&1.0) && marks.contains(&0.0));
    assert_eq!(flutterlab(&["analyze", bah, "--format", "csv", "--json"]).status.code(), Some(2));
    assert_eq!(flutterlab(&["analyze", bah, "--summary", "--json"]).status.code(), Some(2));
    let to = tmp("bah.json");
    let args = ["import", "nastran", "--bdf", &format!("{BAH}/bah_plane_qhh.bdf"), "--op4", &format!("{BAH}/bah_plane_qhh.op4"), "--f06", &format!("{BAH}/bah_plane_qhh.f06")];
    let stdout = flutterlab(&args).stdout;
    let mut with_o: Vec<&str> = args.to_vec();
    with_o.extend(["-o", to.as_str()]);
    assert!(flutterlab(&with_o).status.success());
    assert_eq!(String::from_utf8(stdout).unwrap(), std::fs::read_to_string(&to).unwrap());
}

/// One numbering: the flutter line names its root as the table's ROOT heading does and the
/// mode that dominates it there, both from 1 as Nastran numbers them (BAH's flutter root starts
/// at 3.715 Hz, near mode 4 (3.7540 Hz), and is dominated at flutter by mode 3 (2.4540 Hz)); the
/// JSON's `root` is that heading's number and `roots[branch].root` the same; a p-k note names the
/// root its sweep point has (BAH's real root, whose k iteration has no solution near 407 m/s).
#[test]
fn roots_and_modes_are_numbered_one_way() {
    let bah = concat!(env!("CARGO_MANIFEST_DIR"), "/www/data/bah-plane.json");
    let v: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", bah, "--json", "--roots"]).stdout).unwrap();
    let fp = &v["flutter_point"];
    let (branch, row) = (fp["branch"].as_u64().unwrap() as usize, fp["mode"].as_u64().unwrap() as usize);
    assert_eq!(fp["root"].as_u64().unwrap() as usize, branch + 1);
    assert_eq!(v["roots"][branch]["root"], fp["root"]);
    // row 2 is the f06's mode 3 (2.4540 Hz), as the import's names count
    assert_eq!((row, fp["mode_label"].as_str().unwrap()), (2, "mode 3 (2.4540 Hz)"));
    let table = String::from_utf8(flutterlab(&["analyze", bah]).stdout).unwrap();
    let start = v["roots"][branch]["points"][0]["frequency"].as_f64().unwrap() / (2.0 * std::f64::consts::PI);
    let heading = format!("ROOT {} (starts at {} Hz)", branch + 1, flutterlab::report::sig6(start));
    assert!(table.contains(&heading), "{heading}");
    let onset = table.lines().find(|l| l.trim_start().starts_with("onset")).unwrap();
    assert!(onset.contains(&format!("root {} (starts at {} Hz), there dominated by mode {} (2.4540 Hz)", branch + 1, flutterlab::report::sig6(start), row + 1)), "{onset}");
    // p-k's notes: the root named is the one whose point at that velocity is the real root
    let pk: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", bah, "--method", "pk", "--json", "--roots"]).stdout).unwrap();
    let note = pk["notes"].as_array().unwrap().iter().filter_map(|n| n.as_str()).find(|n| n.contains("has no solution")).expect("a p-k note").to_string();
    let num: usize = note.strip_prefix("p-k: root ").unwrap().split(' ').next().unwrap().parse().unwrap();
    let vel: f64 = note.split("at V = ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    let root = &pk["roots"][num - 1];
    assert_eq!(root["root"].as_u64().unwrap() as usize, num);
    let p = root["points"].as_array().unwrap().iter().min_by(|a, b| (a["velocity"].as_f64().unwrap() - vel).abs().total_cmp(&(b["velocity"].as_f64().unwrap() - vel).abs())).unwrap();
    assert!(p["im"].as_f64().unwrap().abs() < 1e-3 * 2.0 * std::f64::consts::PI, "{note}: root {num} at V = {vel} is {p}");
}

/// A sweep in another velocity unit than the data's (m/s on the typical section's data in m, as
/// if it were in km/h: 0.5 to 5 m/s, where every elastic root's k is above the table's 2 by more
/// than its span) is named once in `k_warnings`; the default sweep is not.
#[test]
fn a_sweep_far_beyond_the_table_is_named() {
    let ts = tmp("ts.json");
    assert!(flutterlab(&["generate", "typical-section", "-o", &ts]).status.success());
    let warnings = |args: &[&str]| -> Vec<String> {
        let mut a = vec!["analyze", &ts, "--method", "pk", "--json"];
        a.extend_from_slice(args);
        let v: serde_json::Value = serde_json::from_slice(&flutterlab(&a).stdout).unwrap();
        v["k_warnings"].as_array().unwrap().iter().map(|x| x.as_str().unwrap().to_string()).collect()
    };
    let off = warnings(&["--from", "0.5", "--to", "5"]);
    assert_eq!(off.iter().filter(|w| w.starts_with("the sweep's k lie beyond the table")).count(), 1, "{off:?}");
    assert!(off[0].contains("in m/s, the data's length unit"), "{off:?}");
    assert!(!warnings(&[]).iter().any(|w| w.starts_with("the sweep's k")));
}

/// The README's description of the JSON report names every field the report has (the top level,
/// a flutter point, a root and a root's point), so a field added to the report without its
/// description fails here.
#[test]
fn readme_names_every_field_of_the_json_report() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let bah = concat!(env!("CARGO_MANIFEST_DIR"), "/www/data/bah-plane.json");
    let v: serde_json::Value = serde_json::from_slice(&flutterlab(&["analyze", bah, "--json", "--roots"]).stdout).unwrap();
    let keys = |o: &serde_json::Value| o.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    let mut missing = vec![];
    for (what, o) in [("report", &v), ("flutter point", &v["flutter_point"]), ("root", &v["roots"][0]), ("root point", &v["roots"][0]["points"][0]), ("sweep", &v["sweep"])] {
        for k in keys(o) {
            if !readme.contains(&format!("`{k}`")) && !readme.contains(&format!("\"{k}\"")) {
                missing.push(format!("{what}: {k}"));
            }
        }
    }
    assert!(missing.is_empty(), "the README does not name {missing:?}");
}
