//! The `flutterlab` command line (used by the binary; kept in the library so that tests and
//! the page share the same argument handling).

use crate::error::{Error, Result};
use crate::examples::typical::{Flap, TypicalSection};
use crate::examples::Goland;
use crate::flutter::{self, Method, Settings, Windows};
use crate::interp::Spline;
use crate::model::{Model, SweepKind, Units};
use crate::limits::{MAX_FILE_BYTES, MAX_INCLUDES, MAX_INCLUDE_BYTES};
use crate::nastran;
use std::collections::HashMap;

/// Usage text, with `{methods}` for the registry's method names ([`usage`]).
const USAGE: &str = "flutterlab: flutter analysis with unsteady aerodynamics in non-Pade form

usage:
  flutterlab analyze DATA.json [DATA2.json ...] [--mach M] [--method {methods}]
      [--windows auto|seed|full|WINDOWS.json] [--zero-c0 I,J,...]
      [--sweep velocity --density RHO | --sweep velocity --altitude H | --sweep dynamic-pressure --velocity V]
      [--from X --to Y|auto] [--points N] [--spline linear|cubic|nastran] [--lags B1,B2,...]
      [--pade-range KMIN,KMAX] [--pade-exact on|off]
      [--closed-loop [--gain G]] [--json | --jsonl] [--roots] [--threads N]
      [--damping G | --damping-table F1:G1,F2:G2,... [--damping-type G|CRIT|Q]] [--kdamp 1|-1]
      [--summary] [--format text|csv|csv-pynastran|json|f06] [--speed-unit m/s|ft/s|kt]
      (--summary: the flutter and divergence points alone; --format csv: every root's V-g-f;
      --format f06: Nastran's FLUTTER SUMMARY tables; csv-pynastran: V-g-f with the column names
      of pyNastran's flutter exporter, one column set per root; --damping: modal structural damping as
      TABDMP1, --kdamp 1 viscous B = g omega M, -1 complex stiffness K (1 + i g))
  flutterlab envelope DATA.json [DATA2.json ...] --altitudes H1,H2,...|FROM:TO:STEP [--vd V] [--md M]
      [--margin 0.15] [--method ...] [analyze options but --mach, --density, --altitude] [--json | --jsonl]
      at each altitude (m for SI data, ft for US; ISA 1976) the matched point: the flutter point
      whose flight Mach V_F/a equals the Mach of its aerodynamics (interpolated between the data's
      blocks); with --vd (EAS, in --speed-unit or the data's unit) or --md the margin of V_F over
      (1 + margin) times the dive speed (the lower of V_D and M_D a); --speed-unit m/s|ft/s|kt
  flutterlab sensitivity DATA.json [analyze options] [--map ROW] [--json]
      the change of the flutter point (%) when each row's k_min or k_max moves one tabular k;
      --map ROW: the flutter point over every window [k_min, k_max] of that row on the grid
  flutterlab import nastran --bdf DECK.bdf --op4 QHH.op4 [--f06 RUN.f06] [-o OUT.json]
      [--name NAME] [--description TEXT] [--refc C --rhoref RHO --mach M --k K1,K2,...]
      [--units SI|US] [--length-unit m|ft|in]
  flutterlab import nastran --bdf DECK.bdf [--modes N] [--mach M --k K1,K2,...] [-o OUT.json]
      the modes and Q(k) computed from the deck alone (its structure, the doublet lattice of its
      CAERO1 panels, its splines); --modes: the lowest N modes (in place of PARAM LMODES);
      --mach/--k: Q at those pairs in place of its MKAERO cards'
  flutterlab modes DECK.bdf [--json]
      the normal modes of the deck's structure (GRID, CBAR/CBEAM, CONM2, CELAS, CMASS, RBAR,
      RBE2, SPC; EIGR/EIGRL) as the f06's REAL EIGENVALUES table, or as JSON
  flutterlab generate typical-section [--a A --x-theta X --mu MU --r2 R2 --sigma S --b B
      --omega-theta W --density RHO --k K1,K2,...]
      [--flap | --flap-as-control] [--c C --x-beta XB --r2-beta RB2 --omega-beta WB]
      [--copies N [--frequency-ratio R] [--coupling C]] -o OUT.json
      (--copies: N copies of the 2-DOF section, 2N modes, copy c with frequencies R^c times the
      first's (R = 1.05), neighbours coupled by C times Re Q (C = 0.01))
  flutterlab generate goland [--modes N] [--elements E] [--density RHO] [--k K1,K2,...]
      [--control-surface] [--gust] [--units SI|US] -o OUT.json
  flutterlab generate wing [--semi-span L --root-chord C --tip-chord C --sweep DEG --dihedral DEG
      --ea X --cg X --ei EI --gj GJ --mass M --inertia I --nspan N --nchord N --elements E
      --modes N --mach M --density RHO --k K1,K2,... --units SI|US] -o OUT.json [--bdf DECK.bdf]
      a cantilever wing (the Goland wing by default) as a Nastran deck: a CBAR beam along its
      elastic axis, one CAERO1 panel, a SPLINE2; the data set is the deck's own import (the deck
      --bdf writes); --ei, --gj, --mass, --inertia (per length, the inertia about the elastic
      axis) take one value or ROOT,TIP; --ea, --cg: fractions of the chord; --sweep: the elastic
      axis's
  flutterlab --help | --version

Conventions: M q'' + B q' + K q = q_D Q(ik) q, q_D = rho V^2/2, k = omega b/V, g = 2 Re p/Im p.
Modes are numbered from 0 in reports. The data format is documented in docs/flutter-aero-1.md.
";

/// The usage text (`flutterlab --help`), the methods named from their registry.
pub fn usage() -> String {
    USAGE.replace("{methods}", &flutter::methods::usage())
}

/// Parsed options: flags with values, boolean switches and positionals.
struct Args {
    vals: HashMap<String, String>,
    flags: Vec<String>,
    pos: Vec<String>,
}

fn parse_args(args: &[String], with_value: &[&str], switches: &[&str]) -> Result<Args> {
    let mut a = Args { vals: HashMap::new(), flags: vec![], pos: vec![] };
    let mut i = 0;
    while i < args.len() {
        let s = &args[i];
        if s.starts_with('-') && s.len() > 1 && s.parse::<f64>().is_err() {
            let (key, inline) = match s.split_once('=') {
                Some((k, v)) => (k.to_string(), Some(v.to_string())),
                None => (s.clone(), None),
            };
            if switches.contains(&key.as_str()) {
                if let Some(v) = inline {
                    return Err(Error::Settings(format!("{key} is a switch and takes no value (found {key}={v})")));
                }
                a.flags.push(key);
            } else if with_value.contains(&key.as_str()) {
                let v = match inline {
                    Some(v) => v,
                    None => {
                        i += 1;
                        args.get(i).cloned().ok_or_else(|| Error::Settings(format!("{key} needs a value")))?
                    }
                };
                if a.vals.insert(key.clone(), v).is_some() {
                    return Err(Error::Settings(format!("{key} given twice")));
                }
            } else {
                return Err(Error::Settings(format!("unknown option {key}; see flutterlab --help")));
            }
        } else {
            a.pos.push(s.clone());
        }
        i += 1;
    }
    Ok(a)
}

impl Args {
    fn num(&self, key: &str) -> Result<Option<f64>> {
        self.vals.get(key).map(|v| crate::limits::number_option(key, v)).transpose()
    }
    fn list(&self, key: &str) -> Result<Option<Vec<f64>>> {
        self.vals.get(key).map(|v| crate::limits::list_option(key, v)).transpose()
    }
}

/// The path of an INCLUDE of `deck` (line `line`) whose name passed [`nastran::include_name`]
/// (relative, no `..`): inside the deck's folder `dir` or below it once links are resolved,
/// and a regular file. Links and devices leading out are refused before anything is read.
fn confined_include(dir: &std::path::Path, name: &str, deck: &str, line: usize) -> Result<std::path::PathBuf> {
    let refuse = |why: &str| Error::Nastran { file: deck.to_string(), line: Some(line), message: format!("INCLUDE '{name}': {why}; only files in the deck's folder and below it are read") };
    let p = dir.join(name);
    let base = if dir.as_os_str().is_empty() { std::path::PathBuf::from(".") } else { dir.to_path_buf() };
    let (Ok(cb), Ok(cp)) = (base.canonicalize(), p.canonicalize()) else {
        return Err(Error::Nastran { file: deck.to_string(), line: Some(line), message: format!("INCLUDE '{name}': no such file beside the deck") });
    };
    if !cp.starts_with(&cb) {
        return Err(refuse("a link that leads out of the folder"));
    }
    match std::fs::metadata(&cp) {
        Ok(m) if m.is_file() => Ok(cp),
        _ => Err(refuse("not a regular file")),
    }
}

/// A deck and every file its INCLUDE statements name (recursively), by the names the
/// statements give, read from the deck's folder and below it ([`confined_include`]), within
/// the limits of `import nastran --bdf`.
fn read_deck_files(deck: &str) -> Result<HashMap<String, String>> {
    Ok(read_deck_files_at(deck)?.0)
}

/// [`read_deck_files`] with the paths of the included files it read.
fn read_deck_files_at(deck: &str) -> Result<(HashMap<String, String>, Vec<String>)> {
    let mut paths = vec![];
    let mut files = HashMap::new();
    let text = read_file(deck)?;
    let dir = std::path::Path::new(deck).parent().map(|p| p.to_path_buf()).unwrap_or_default();
    let mut pending = vec![(deck.to_string(), text.clone())];
    files.insert(deck.to_string(), text);
    let mut total: u64 = 0;
    while let Some((from, t)) = pending.pop() {
        for (ln, l) in t.lines().enumerate() {
            let u = l.trim_start();
            if !u.get(..7).is_some_and(|w| w.eq_ignore_ascii_case("INCLUDE")) {
                continue;
            }
            let at = |message: String| Error::Nastran { file: from.clone(), line: Some(ln + 1), message };
            let name = nastran::include_name(&u[7..]).map_err(|(name, why)| at(format!("INCLUDE '{name}': {why}")))?;
            if files.contains_key(&name) {
                continue;
            }
            let p = confined_include(&dir, &name, &from, ln + 1)?;
            if files.len() >= MAX_INCLUDES {
                return Err(at(format!("INCLUDE '{name}': more than the limit of {MAX_INCLUDES} included files")));
            }
            let inc = read_file(&p.to_string_lossy()).map_err(|e| match e {
                Error::Io { message, .. } => at(format!("INCLUDE '{name}': {message}")),
                e => e,
            })?;
            total += inc.len() as u64;
            if total > MAX_INCLUDE_BYTES {
                return Err(at(format!("INCLUDE '{name}': the included files exceed the limit of {} MB in all", MAX_INCLUDE_BYTES >> 20)));
            }
            paths.push(p.to_string_lossy().into_owned());
            pending.push((name.clone(), inc.clone()));
            files.insert(name, inc);
        }
    }
    Ok((files, paths))
}

/// Read a text file of at most [`MAX_FILE_BYTES`]: a regular file's size is checked before
/// reading; anything else (a pipe, a device) is read up to the limit and refused beyond it.
fn read_file(path: &str) -> Result<String> {
    use std::io::Read;
    let io = |e: std::io::Error| Error::Io { file: path.to_string(), message: e.to_string() };
    let too_big = || Error::Io { file: path.to_string(), message: format!("larger than the limit of {} MB for one file", MAX_FILE_BYTES >> 20) };
    let meta = std::fs::metadata(path).map_err(io)?;
    if meta.is_dir() {
        return Err(Error::Io { file: path.to_string(), message: "is a folder, not a file".into() });
    }
    if meta.is_file() && meta.len() > MAX_FILE_BYTES {
        return Err(too_big());
    }
    let mut bytes = Vec::new();
    let mut file = open_without_waiting(path, &meta).map_err(io)?;
    let mut buf = vec![0u8; 1 << 16];
    loop {
        match file.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => {
                bytes.extend_from_slice(&buf[..n]);
                if bytes.len() as u64 > MAX_FILE_BYTES {
                    return Err(too_big());
                }
            }
            // a pipe whose writer has not written yet
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock || e.kind() == std::io::ErrorKind::Interrupted => std::thread::sleep(std::time::Duration::from_millis(2)),
            Err(e) => return Err(io(e)),
        }
    }
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(too_big());
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        Error::Io { file: format!("{path}:{line}"), message: format!("not UTF-8 text (byte {at}); save the file as UTF-8") }
    })?;
    // a UTF-8 byte-order mark (some editors on Windows write one) is not part of the text
    Ok(match text.strip_prefix('\u{feff}') {
        Some(t) => t.to_string(),
        None => text,
    })
}

fn write_file(path: &str, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|e| Error::Io { file: path.to_string(), message: e.to_string() })
}

/// Open a file to read. A FIFO is opened without waiting for a writer (opening one blocks until
/// a writer comes; with none, reading it then ends at once, as an empty file).
fn open_without_waiting(path: &str, meta: &std::fs::Metadata) -> std::io::Result<std::fs::File> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::{FileTypeExt, OpenOptionsExt};
        if meta.file_type().is_fifo() {
            return std::fs::OpenOptions::new().read(true).custom_flags(libc::O_NONBLOCK).open(path);
        }
    }
    let _ = meta;
    std::fs::File::open(path)
}

/// Whether two paths name one file (the same path once links are resolved, or on Unix the same
/// device and inode: a hard link).
fn same_file(a: &str, b: &str) -> bool {
    if let (Ok(x), Ok(y)) = (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        if x == y {
            return true;
        }
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return x.dev() == y.dev() && x.ino() == y.ino();
        }
    }
    false
}

/// Parse a windows file: `[[k_min, k_max], ...]`, one pair per row, or the page's export
/// `{"windows": [[k_min, k_max], ...], "exact_k": [k]}` (the automatic windows with their exact
/// point; `exact_k` empty or absent: plain least squares).
pub fn parse_windows_file(text: &str, file: &str, n: usize) -> Result<(Vec<(f64, f64)>, Option<f64>)> {
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| Error::Parse { file: Some(file.into()), message: e.to_string() })?;
    let inv = |field: String, m: String| Error::Invalid { file: Some(file.into()), field, message: m };
    let (v, exact) = match v {
        serde_json::Value::Object(mut o) => {
            if let Some(extra) = o.keys().find(|k| *k != "windows" && *k != "exact_k") {
                return Err(inv(extra.clone(), "unknown field (expected windows and exact_k)".into()));
            }
            let exact = match o.remove("exact_k") {
                None | Some(serde_json::Value::Null) => None,
                Some(serde_json::Value::Array(a)) if a.is_empty() => None,
                Some(serde_json::Value::Array(a)) if a.len() == 1 => Some(a[0].as_f64().filter(|x| *x > 0.0 && crate::limits::in_range(*x)).ok_or_else(|| inv("exact_k[0]".into(), "not a positive finite number within 1e100".into()))?),
                Some(_) => return Err(inv("exact_k".into(), "expected [k] or []".into())),
            };
            (o.remove("windows").ok_or_else(|| inv("windows".into(), "missing (an array of [k_min, k_max] pairs)".into()))?, exact)
        }
        other => (other, None),
    };
    let arr = v.as_array().ok_or_else(|| inv("(top level)".into(), "expected an array of [k_min, k_max] pairs".into()))?;
    if arr.len() != n {
        return Err(inv("(top level)".into(), format!("has {} windows, expected {n} (one per mode row)", arr.len())));
    }
    let mut out = Vec::with_capacity(n);
    for (i, w) in arr.iter().enumerate() {
        let pair = w.as_array().filter(|p| p.len() == 2).ok_or_else(|| inv(format!("[{i}]"), "expected [k_min, k_max]".into()))?;
        let a = pair[0].as_f64().filter(|x| crate::limits::in_range(*x)).ok_or_else(|| inv(format!("[{i}][0]"), "not a finite number within 1e100".into()))?;
        let b = pair[1].as_f64().filter(|x| crate::limits::in_range(*x)).ok_or_else(|| inv(format!("[{i}][1]"), "not a finite number within 1e100".into()))?;
        if b < a {
            return Err(inv(format!("[{i}]"), format!("k_max {b} is below k_min {a}")));
        }
        out.push((a, b));
    }
    Ok((out, exact))
}

/// Several data files, one after the other: each file's output (`ok`) or, when it fails, its
/// error in its place (`failed`); the others go on. Any failure makes the whole an
/// [`Error::Partial`] carrying the output (exit status 2), its message ending in `hint`.
fn batch(files: &[String], ok: impl Fn(&str) -> Result<String>, failed: impl Fn(&str, &Error) -> String, hint: &str) -> Result<String> {
    let mut out = String::new();
    let mut count = 0;
    for path in files {
        match ok(path) {
            Ok(text) => out.push_str(&text),
            Err(e) => {
                count += 1;
                out.push_str(&failed(path, &e));
            }
        }
    }
    if count > 0 {
        return Err(Error::Partial { output: out, message: format!("{count} of {} data files failed ({hint})", files.len()) });
    }
    Ok(out)
}

/// The options of `analyze` that take a value; `sensitivity` takes all but the last three (the
/// rational fits' options, which its non-Padé analysis has no use for).
const ANALYZE_OPTIONS: &[&str] = &["--mach", "--method", "--windows", "--sweep", "--density", "--altitude", "--velocity", "--from", "--to", "--points", "--spline", "--zero-c0", "--gain", "--threads", "--damping", "--damping-table", "--damping-type", "--kdamp", "--hump-margin", "--lags", "--pade-range", "--pade-exact"];

/// `--threads N`: the worker threads of the sweep engine for this process.
fn set_threads(a: &Args) -> Result<()> {
    if let Some(t) = a.vals.get("--threads") {
        let n: usize = t.parse().ok().filter(|&n| n >= 1).ok_or_else(|| Error::Settings(format!("--threads {t:?}: expected a whole number of at least 1")))?;
        crate::flutter::set_default_threads(n);
    }
    Ok(())
}

/// The structural damping of `--damping G`, `--damping-table F1:V1,...` (`--damping-type G|CRIT|Q`)
/// and `--kdamp 1|-1`, over the data's own `structural_damping`.
fn damping_of(a: &Args, model: &Model) -> Result<Option<crate::damping::StructuralDamping>> {
    use crate::damping::{DampingUnit, Kdamp, StructuralDamping};
    let kdamp = match a.vals.get("--kdamp").map(String::as_str) {
        None => None,
        Some("1") => Some(Kdamp::Viscous),
        Some("-1") => Some(Kdamp::ComplexStiffness),
        Some(x) => return Err(Error::Settings(format!("--kdamp {x:?}: expected 1 (viscous, B = g omega M) or -1 (complex stiffness, K (1 + i g)), as Nastran's PARAM KDAMP"))),
    };
    let unit = match a.vals.get("--damping-type") {
        None => None,
        Some(t) => Some(DampingUnit::parse(t).filter(|_| !t.trim().is_empty()).ok_or_else(|| Error::Settings(format!("--damping-type {t:?}: expected G, CRIT or Q (TABDMP1's TYPE)")))?),
    };
    let own = model.structural_damping.as_ref().map(|d| d.kdamp);
    let k = kdamp.or(own).unwrap_or(Kdamp::Viscous);
    let d = match (a.num("--damping")?, a.vals.get("--damping-table")) {
        (Some(_), Some(_)) => return Err(Error::Settings("--damping gives one g for every mode and --damping-table a table: give one".into())),
        (Some(g), None) => {
            if unit.is_some() {
                return Err(Error::Settings("--damping-type is the unit of --damping-table's values; --damping is a structural damping g".into()));
            }
            Some(StructuralDamping::new(DampingUnit::G, vec![0.0], vec![g], k, "--damping")?)
        }
        (None, Some(t)) => Some(StructuralDamping::parse_table(t, unit.unwrap_or(DampingUnit::G), k)?),
        (None, None) => {
            if unit.is_some() {
                return Err(Error::Settings("--damping-type is the unit of --damping-table's values: give --damping-table F1:V1,F2:V2,...".into()));
            }
            match (&model.structural_damping, kdamp) {
                (Some(d), Some(k)) => Some(crate::damping::StructuralDamping { kdamp: k, ..d.clone() }),
                (Some(d), None) => Some(d.clone()),
                (None, Some(_)) => return Err(Error::Settings("--kdamp sets how structural damping enters the structure, and the data has none: give --damping G or --damping-table F1:G1,...".into())),
                (None, None) => None,
            }
        }
    };
    Ok(d)
}

/// `--mach M` between the data's blocks: the block at M interpolated ([`Model::insert_mach`]).
fn at_mach(a: &Args, model: &mut Model) -> Result<()> {
    if let Some(m) = a.num("--mach")? {
        model.insert_mach(m)?;
    }
    Ok(())
}

/// Build analysis settings from command-line options.
fn settings_from(a: &Args, model: &Model) -> Result<Settings> {
    let mut s = Settings::defaults(model);
    if let Some(m) = a.vals.get("--method") {
        s.method = Method::parse(m)?;
    }
    if let Some(m) = a.num("--mach")? {
        s.mach = Some(m);
    }
    if let Some(sp) = a.vals.get("--spline") {
        s.spline = Spline::parse(sp)?;
    }
    if let Some(l) = a.list("--lags")? {
        s.lags = Some(l);
    }
    if let Some(x) = a.vals.get("--pade-exact") {
        s.pade_exact = match x.as_str() {
            "on" => true,
            "off" => false,
            _ => return Err(Error::Settings(format!("--pade-exact {x:?}: expected on or off"))),
        };
    }
    if let Some(r) = a.list("--pade-range")? {
        match r.as_slice() {
            [lo, hi] if hi > lo => s.pade_range = Some((*lo, *hi)),
            _ => return Err(Error::Settings(format!("--pade-range {:?}: expected KMIN,KMAX with KMIN < KMAX", a.vals["--pade-range"]))),
        }
    }
    s.closed_loop = a.flags.iter().any(|f| f == "--closed-loop");
    if let Some(g) = a.num("--gain")? {
        if !s.closed_loop {
            return Err(Error::Settings("--gain needs --closed-loop".into()));
        }
        s.gain = Some(g);
    }
    if let Some(z) = a.vals.get("--zero-c0") {
        let mut flags = vec![false; model.ncols()];
        for t in z.split(',').filter(|t| !t.trim().is_empty()) {
            let i: usize = t.trim().parse().map_err(|_| Error::Settings(format!("--zero-c0: {t:?} is not a column index")))?;
            if i >= model.ncols() {
                return Err(Error::Settings(format!("--zero-c0: column {i} does not exist (indices 0 to {})", model.ncols() - 1)));
            }
            flags[i] = true;
        }
        s.zero_c0 = flags;
    }
    s.windows = match a.vals.get("--windows").map(String::as_str) {
        None | Some("auto") => Windows::Auto,
        Some("seed") => Windows::Seed,
        Some("full") => Windows::Full,
        Some(path) => {
            let (w, exact) = parse_windows_file(&read_file(path)?, path, model.n())?;
            if let Some(k) = exact {
                let kt = &model.aero[model.block_index(s.mach)?].k;
                if !(k >= kt[0] && k <= kt[kt.len() - 1]) {
                    return Err(Error::Invalid { file: Some(path.into()), field: "exact_k[0]".into(), message: format!("{k} lies outside the table's k range [{}, {}]", kt[0], kt[kt.len() - 1]) });
                }
            }
            s.exact_k = exact;
            Windows::Given(w)
        }
    };
    let default = s.sweep.clone();
    if let Some(kind) = a.vals.get("--sweep") {
        let kind = SweepKind::parse(kind).ok_or_else(|| Error::Settings(format!("--sweep {kind:?}: expected velocity or dynamic-pressure")))?;
        s.sweep = default.with_kind(kind, model.density.unwrap_or(default.density));
    }
    // each sweep takes the one fixed quantity of its kind: the other would not take effect
    let data_velocity = model.sweep.as_ref().and_then(|sw| sw.velocity).or(model.velocity);
    match s.sweep.kind {
        SweepKind::Velocity if a.vals.contains_key("--velocity") => {
            return Err(Error::Settings("--velocity is the fixed velocity of a dynamic-pressure sweep (--sweep dynamic-pressure); a velocity sweep runs from --from to --to at its --density".into()));
        }
        SweepKind::DynamicPressure if a.vals.contains_key("--density") => {
            return Err(Error::Settings("--density is the density of a velocity sweep; a dynamic-pressure sweep runs at the fixed --velocity, its density 2 q / V^2 at each q".into()));
        }
        SweepKind::DynamicPressure if !a.vals.contains_key("--velocity") && data_velocity.is_none() => {
            return Err(Error::Settings("a dynamic-pressure sweep runs at a fixed velocity, and the data gives none: give --velocity V (in the data's units)".into()));
        }
        _ => {}
    }
    if let Some(d) = a.num("--density")? {
        s.sweep.density = d;
    }
    if let Some(h) = a.num("--altitude")? {
        if a.vals.contains_key("--density") {
            return Err(Error::Settings("--altitude gives the sweep's density by the standard atmosphere, and --density gives it too: give one".into()));
        }
        s.sweep.set_altitude_named(model, Some(h), "--altitude")?;
    }
    if let Some(v) = a.num("--velocity")? {
        s.sweep.velocity = v;
    }
    if let Some(x) = a.num("--from")? {
        s.sweep.from = x;
    }
    if a.vals.get("--to").map(String::as_str) != Some("auto") {
        if let Some(x) = a.num("--to")? {
            s.sweep.to = x;
        }
    }
    if let Some(p) = a.vals.get("--points") {
        s.sweep.points = p.parse().ok().filter(|n| (2..=crate::limits::MAX_SWEEP_POINTS).contains(n)).ok_or_else(|| Error::Settings(format!("--points {p:?}: expected a whole number from 2 to the limit of {}", crate::limits::MAX_SWEEP_POINTS)))?;
    }
    if let Some(l) = &s.lags {
        let mut sorted = l.clone();
        sorted.sort_by(f64::total_cmp);
        if let Some(x) = sorted.iter().find(|x| !(**x > 0.0)) {
            return Err(Error::Settings(format!("--lags: {x} is not > 0 (the lag roots b_j of s / (s + b_j V / b) are positive reduced frequencies)")));
        }
        if let Some(w) = sorted.windows(2).find(|w| w[1] - w[0] <= 1e-6 * w[1]) {
            return Err(Error::Settings(format!("--lags: {} is given twice (the lag roots must be distinct)", w[0])));
        }
    }
    s.structural_damping = damping_of(a, model)?;
    if let Some(m) = a.num("--hump-margin")? {
        if !(0.0..=1.0).contains(&m) {
            return Err(Error::Settings(format!("--hump-margin {m}: expected a structural damping g from 0 to 1 (0.03 is the 3 % line; 0 lists none)")));
        }
        s.hump_margin = m;
    }
    if s.lags.is_some() && s.method.family() != flutter::Family::Rational {
        return Err(Error::Settings(format!("--lags sets the roots of the Padé and minimum-state fits; --method {} has none", s.method.name())));
    }
    Ok(s)
}

/// Run the command line; returns the text for stdout.
pub fn run(args: &[String]) -> Result<String> {
    let cmd = args.first().map(String::as_str).unwrap_or("--help");
    // `flutterlab analyze --help` and the like: the usage (every command's options are in it)
    if args.iter().skip(1).any(|a| a == "--help" || a == "-h") {
        return Ok(usage());
    }
    match cmd {
        "--help" | "-h" | "help" => Ok(usage()),
        "--version" | "-V" => Ok(format!("flutterlab {}\n", env!("CARGO_PKG_VERSION"))),
        "analyze" => {
            let options: Vec<&str> = ANALYZE_OPTIONS.iter().copied().chain(["--format", "--speed-unit"]).collect();
            let a = parse_args(&args[1..], &options, &["--json", "--jsonl", "--roots", "--closed-loop", "--summary"])?;
            set_threads(&a)?;
            let roots = a.flags.iter().any(|f| f == "--roots");
            let summary = a.flags.iter().any(|f| f == "--summary");
            let format = a.vals.get("--format").map(String::as_str);
            if !matches!(format, None | Some("text" | "csv" | "csv-pynastran" | "json" | "f06")) {
                return Err(Error::Settings(format!("--format {:?}: expected text, csv, csv-pynastran, json or f06", format.unwrap_or(""))));
            }
            let pyn = format == Some("csv-pynastran");
            let f06 = format == Some("f06") || pyn;
            if f06 && (a.flags.iter().any(|f| f == "--json" || f == "--jsonl" || f == "--roots" || f == "--summary")) {
                return Err(Error::Settings("--format f06 is Nastran's FLUTTER SUMMARY tables of every root: without --json, --jsonl, --roots or --summary".into()));
            }
            let csv = format == Some("csv");
            if a.vals.contains_key("--speed-unit") && (csv || f06 || format == Some("json") || a.flags.iter().any(|f| f == "--json" || f == "--jsonl")) {
                return Err(Error::Settings("--speed-unit sets the readable table's speeds; the JSON, CSV and f06 outputs keep the data's units (the JSON report at an altitude adds ktas and keas for US data)".into()));
            }
            let speed = |model: &Model| a.vals.get("--speed-unit").map_or(Ok(crate::report::SpeedUnit::data(model)), |u| crate::report::SpeedUnit::parse(u, model));
            let json = a.flags.iter().any(|f| f == "--json") || format == Some("json");
            let jsonl = a.flags.iter().any(|f| f == "--jsonl");
            if csv && (json || jsonl || roots || summary) {
                return Err(Error::Settings("--format csv is the V-g-f table of every root (as the page's CSV export): without --json, --jsonl, --roots or --summary".into()));
            }
            if summary && (json || jsonl) {
                return Err(Error::Settings("--summary prints the readable table's answer alone (its flutter and divergence points); the JSON report has them as flutter_point, flutter and divergence".into()));
            }
            if roots && !(json || jsonl) {
                return Err(Error::Settings("--roots adds the roots to the JSON report: use it with --json or --jsonl (the readable table always lists every root)".into()));
            }
            if json && jsonl {
                return Err(Error::Settings("--json and --jsonl: choose one (--jsonl is one JSON object per line, one line per data file)".into()));
            }
            let report = |path: &str| -> Result<(Model, flutter::Analysis)> {
                let mut model = Model::from_json_str(&read_file(path)?, Some(path))?;
                at_mach(&a, &mut model).map_err(|e| e.in_file(path))?;
                let settings = settings_from(&a, &model).map_err(|e| e.in_file(path))?;
                let to_auto = a.vals.get("--to").map(String::as_str) == Some("auto");
                let an = if to_auto { flutter::analyze_to_flutter(&model, &settings) } else { flutter::analyze(&model, &settings) }.map_err(|e| match (e, a.vals.get("--windows")) {
                    // a window given in a windows file that cannot be fitted: that file, its row
                    (Error::Fit { mode, name, message }, Some(w)) if !matches!(w.as_str(), "auto" | "seed" | "full") && mode < model.n() => {
                        Error::Invalid { file: Some(w.clone()), field: format!("[{mode}]"), message: format!("the window [{mode}] (mode {} \"{name}\") of {path}: {message}", mode + 1) }
                    }
                    (e, _) => e.in_file(path),
                })?;
                Ok((model, an))
            };
            let json_of = |an: &flutter::Analysis, model: &Model| {
                let v = if roots { crate::report::to_json_with_roots(an, model) } else { crate::report::to_json(an, model) };
                match crate::report::atmosphere_of(an, model) {
                    Some(air) => crate::report::with_atmosphere(v, &air),
                    None => v,
                }
            };
            match (a.pos.as_slice(), jsonl) {
                ([], _) => Err(Error::Settings("analyze needs a DATA.json file".into())),
                (files, true) => batch(
                    files,
                    |path| {
                        let (model, an) = report(path)?;
                        let mut v = json_of(&an, &model);
                        v["file"] = serde_json::Value::String(path.to_string());
                        Ok(format!("{v}\n"))
                    },
                    // (the case's own options with its error: a batch's line names the case)
                    |path, e| format!("{}\n", serde_json::json!({"file": path, "error": e.to_string(), "mach": a.num("--mach").ok().flatten(), "density": a.num("--density").ok().flatten()})),
                    "their lines carry \"error\"",
                ),
                ([p], false) => {
                    let (model, an) = report(p)?;
                    if json {
                        Ok(format!("{}\n", json_of(&an, &model)))
                    } else if csv {
                        Ok(crate::report::to_csv(&an, &model))
                    } else if pyn {
                        crate::report::f06::to_pynastran_csv(&an, &model).map_err(|e| e.in_file(p))
                    } else if f06 {
                        crate::report::f06::to_f06(&an, &model).map_err(|e| e.in_file(p))
                    } else if summary {
                        Ok(crate::report::to_summary_in(&an, &model, &speed(&model)?))
                    } else {
                        Ok(crate::report::to_table_in(&an, &model, &speed(&model)?))
                    }
                }
                (_, false) if f06 => Err(Error::Settings(format!("--format f06 prints the tables of one data file; {} files given", a.pos.len()))),
                (_, false) if csv => Err(Error::Settings(format!("--format csv prints one table for one data file; {} files given", a.pos.len()))),
                (_, false) if json => Err(Error::Settings(format!("--json prints one object for one data file; for {} files use --jsonl (one object per line, each naming its file)", a.pos.len()))),
                (files, false) => batch(
                    files,
                    |path| {
                        let (model, an) = report(path)?;
                        let sp = speed(&model)?;
                        Ok(format!("== {path}\n{}\n", if summary { crate::report::to_summary_in(&an, &model, &sp) } else { crate::report::to_table_in(&an, &model, &sp) }))
                    },
                    |path, e| format!("== {path}\nerror: {e}\n\n"),
                    "see their tables",
                ),
            }
        }
        "envelope" => {
            let options: Vec<&str> = ANALYZE_OPTIONS.iter().copied().chain(["--altitudes", "--vd", "--md", "--margin", "--speed-unit"]).collect();
            let a = parse_args(&args[1..], &options, &["--json", "--jsonl", "--closed-loop"])?;
            set_threads(&a)?;
            for (o, why) in [
                ("--mach", "the envelope finds the Mach at each altitude (the matched point)"),
                ("--density", "each altitude gives its density (--altitudes)"),
                ("--altitude", "the envelope's altitudes are --altitudes H1,H2,... or FROM:TO:STEP"),
                ("--velocity", "the envelope sweeps the velocity at each altitude's density"),
            ] {
                if a.vals.contains_key(o) {
                    return Err(Error::Settings(format!("envelope: {o} does not apply: {why}")));
                }
            }
            if a.vals.get("--sweep").is_some_and(|k| k != "velocity") {
                return Err(Error::Settings("envelope: --sweep dynamic-pressure does not apply: the envelope sweeps the velocity at each altitude's density".into()));
            }
            let altitudes = crate::envelope::parse_altitudes(a.vals.get("--altitudes").ok_or_else(|| Error::Settings("envelope needs --altitudes H1,H2,... or FROM:TO:STEP (m for SI data, ft for US)".into()))?)?;
            let positive = |key: &str| -> Result<Option<f64>> {
                match a.num(key)? {
                    Some(x) if !(x > 0.0) => Err(Error::Settings(format!("{key} {x}: expected a number > 0"))),
                    x => Ok(x),
                }
            };
            let margin = a.num("--margin")?.unwrap_or(0.15);
            if !(0.0..=10.0).contains(&margin) {
                return Err(Error::Settings(format!("--margin {margin}: expected a fraction from 0 to 10 (0.15 is 15 %)")));
            }
            let limits = crate::envelope::Limits { vd: positive("--vd")?, md: positive("--md")?, margin };
            if a.vals.contains_key("--margin") && limits.vd.is_none() && limits.md.is_none() {
                return Err(Error::Settings("--margin is kept above the dive speed: give --vd V (EAS) or --md M".into()));
            }
            let json = a.flags.iter().any(|f| f == "--json");
            let jsonl = a.flags.iter().any(|f| f == "--jsonl");
            if json && jsonl {
                return Err(Error::Settings("--json and --jsonl: choose one (--jsonl is one JSON object per line, one line per altitude of each data file)".into()));
            }
            if a.vals.contains_key("--speed-unit") && (json || jsonl) {
                return Err(Error::Settings("--speed-unit sets the readable table's speeds; the JSON keeps the data's units".into()));
            }
            // (--vd in --speed-unit when given, else in the data's velocity unit)
            let speed_of = |model: &Model| a.vals.get("--speed-unit").map_or(Ok(crate::report::SpeedUnit::data(model)), |u| crate::report::SpeedUnit::parse(u, model));
            let run = |path: &str| -> Result<(Model, Settings, Vec<crate::envelope::EnvelopePoint>, crate::envelope::Limits)> {
                let model = Model::from_json_str(&read_file(path)?, Some(path))?;
                let settings = settings_from(&a, &model).map_err(|e| e.in_file(path))?;
                let sp = speed_of(&model)?;
                let limits = crate::envelope::Limits { vd: limits.vd.map(|v| v / sp.per_data), ..limits };
                let points = crate::envelope::envelope(&model, &settings, &altitudes).map_err(|e| e.in_file(path))?;
                Ok((model, settings, points, limits))
            };
            match (a.pos.as_slice(), jsonl) {
                ([], _) => Err(Error::Settings("envelope needs a DATA.json file".into())),
                (files, true) => batch(
                    files,
                    |path| {
                        let (model, _, points, limits) = run(path)?;
                        let mut out = String::new();
                        for p in &points {
                            let mut v = crate::envelope::point_json(&model, p, &limits);
                            v["file"] = serde_json::Value::String(path.to_string());
                            out.push_str(&format!("{v}\n"));
                        }
                        Ok(out)
                    },
                    |path, e| format!("{}\n", serde_json::json!({"file": path, "error": e.to_string()})),
                    "their lines carry \"error\"",
                ),
                ([p], false) => {
                    let (model, settings, points, limits) = run(p)?;
                    let sp = speed_of(&model)?;
                    Ok(if json { format!("{}\n", crate::envelope::to_json(&model, &settings, &points, &limits)) } else { crate::envelope::to_table(&model, &settings, &points, &limits, &sp) })
                }
                (_, false) => Err(Error::Settings(format!("envelope prints one table or object for one data file; for {} files use --jsonl (one object per line, each naming its file)", a.pos.len()))),
            }
        }
        "sensitivity" => {
            let mut opts = ANALYZE_OPTIONS[..ANALYZE_OPTIONS.len() - 3].to_vec();
            opts.push("--map");
            let a = parse_args(&args[1..], &opts, &["--json", "--closed-loop"])?;
            set_threads(&a)?;
            let [path] = a.pos.as_slice() else {
                return Err(Error::Settings("sensitivity needs one DATA.json file".into()));
            };
            let mut model = Model::from_json_str(&read_file(path)?, Some(path))?;
            at_mach(&a, &mut model).map_err(|e| e.in_file(path))?;
            let settings = settings_from(&a, &model).map_err(|e| e.in_file(path))?;
            if let Some(r) = a.vals.get("--map") {
                let row: usize = r.parse().map_err(|_| Error::Settings(format!("--map {r:?}: expected a row number (0, 1, ...)")))?;
                let (base, map) = crate::sensitivity::window_map(&model, &settings, row).map_err(|e| e.in_file(path))?;
                return Ok(if a.flags.iter().any(|f| f == "--json") {
                    format!("{}\n", crate::sensitivity::map_to_json(&model, &base, &map))
                } else {
                    crate::sensitivity::map_to_table(&model, &base, &map)
                });
            }
            let (base, reference, rows) = crate::sensitivity::sensitivity(&model, &settings).map_err(|e| e.in_file(path))?;
            if a.flags.iter().any(|f| f == "--json") {
                Ok(format!("{}\n", crate::sensitivity::to_json(&model, &base, reference, &rows)))
            } else {
                Ok(crate::sensitivity::to_table(&model, &base, reference, &rows))
            }
        }
        "modes" => {
            let a = parse_args(&args[1..], &[], &["--json"])?;
            let [deck] = a.pos.as_slice() else {
                return Err(Error::Settings("modes needs one deck: flutterlab modes DECK.bdf [--json]".into()));
            };
            let files = read_deck_files(deck)?;
            let modes = crate::fem::deck_modes(deck, &files)?;
            Ok(if a.flags.iter().any(|f| f == "--json") { modes.to_json() } else { modes.table() })
        }
        "import" => {
            let sub = args.get(1).map(String::as_str).unwrap_or("");
            if sub != "nastran" {
                return Err(Error::Settings(format!("import {sub:?}: only `import nastran` is supported")));
            }
            let a = parse_args(&args[2..], &["--bdf", "--op4", "--f06", "-o", "--name", "--description", "--refc", "--rhoref", "--mach", "--k", "--matrix", "--units", "--length-unit", "--modes"], &[])?;
            // without --op4 the deck alone gives the modes and Q(k) (the structure and the lattice)
            let op4 = a.vals.get("--op4");
            if op4.is_none() {
                if !a.vals.contains_key("--bdf") {
                    return Err(Error::Settings("import nastran needs --bdf DECK (the modes and Q(k) computed from it), or --op4 QHH.op4 [--bdf DECK] [--f06 F06]".into()));
                }
                for (o, why) in [("--f06", "the modes are the deck's own, computed"), ("--matrix", "there is no OUTPUT4 file")] {
                    if a.vals.contains_key(o) {
                        return Err(Error::Settings(format!("{o} goes with --op4: without it {why}")));
                    }
                }
            }
            let modes = match a.vals.get("--modes") {
                Some(_) if op4.is_some() => return Err(Error::Settings("--modes goes with the deck alone (--bdf without --op4): the OUTPUT4 file's QHH is over its own modes".into())),
                Some(m) => Some(m.parse::<usize>().ok().filter(|&n| n > 0).ok_or_else(|| Error::Settings(format!("--modes {m:?}: expected a whole number of modes > 0")))?),
                None => None,
            };
            // (without -o the data set goes to stdout, as `generate` writes it)
            let out = a.vals.get("-o");
            // every file read, so that the output never replaces one of them
            let mut inputs: Vec<String> = ["--op4", "--bdf", "--f06"].iter().filter_map(|k| a.vals.get(*k)).cloned().collect();
            let mut files = HashMap::new();
            if let Some(op4) = op4 {
                files.insert(op4.clone(), read_file(op4)?);
            }
            let bdf = a.vals.get("--bdf").cloned();
            if let Some(b) = &bdf {
                // includes are read from the deck's folder and below it, nothing else
                let (deck_files, paths) = read_deck_files_at(b)?;
                inputs.extend(paths);
                files.extend(deck_files);
            }
            let f06 = a.vals.get("--f06").cloned();
            if let Some(f) = &f06 {
                files.insert(f.clone(), read_file(f)?);
            }
            if let Some((out, input)) = out.and_then(|o| inputs.iter().find(|i| same_file(o, i)).map(|i| (o, i))) {
                return Err(Error::Settings(format!("-o {out} is the input file {input}; write the JSON to another file")));
            }
            let mut opts = nastran::ImportOptions { name: a.vals.get("--name").cloned(), description: a.vals.get("--description").cloned(), matrix: a.vals.get("--matrix").cloned(), ..Default::default() };
            let given = |key: &str| a.vals.get(key).cloned();
            let op4_options = nastran::Op4Options { refc: given("--refc"), rhoref: given("--rhoref"), mach: given("--mach"), k: given("--k"), units: given("--units"), length_unit: given("--length-unit") };
            op4_options.apply(&mut opts)?;
            opts.modes = modes;
            let (model, unused) = match (op4, &bdf) {
                (Some(op4), _) => (nastran::import(bdf.as_deref(), op4, f06.as_deref(), &files, &opts)?, vec![]),
                (None, Some(deck)) => nastran::import_deck_listing(deck, &files, &opts)?,
                (None, None) => return Err(Error::Settings("import nastran needs --bdf or --op4".into())),
            };
            // (the cards nothing read, once with their count, on stderr beside the data set)
            if !unused.is_empty() {
                eprintln!("flutterlab: not used: {}", unused.iter().map(|(n, c)| format!("{n} ({c})")).collect::<Vec<_>>().join(", "));
            }
            let Some(out) = out else {
                return Ok(model.to_json_string());
            };
            write_file(out, &model.to_json_string())?;
            let density = match model.density {
                Some(_) => String::new(),
                None => format!("; no density (the deck's AERO RHOREF or --rhoref): an analysis takes sea level in the data's units, {:.5e} {}, unless given --density", model.sea_level_density(), model.density_unit()),
            };
            Ok(format!("wrote {out}: {} modes, {} aero block(s){density}\n", model.ncols(), model.aero.len()))
        }
        "generate" => {
            let sub = args.get(1).map(String::as_str).unwrap_or("");
            match sub {
                "typical-section" => {
                    let a = parse_args(&args[2..], &["--a", "--x-theta", "--mu", "--r2", "--sigma", "--b", "--omega-theta", "--density", "--k", "--c", "--x-beta", "--r2-beta", "--omega-beta", "--copies", "--frequency-ratio", "--coupling", "-o"], &["--flap", "--flap-as-control"])?;
                    let mut t = TypicalSection::default();
                    for (key, slot) in [("--a", &mut t.a), ("--x-theta", &mut t.x_theta), ("--mu", &mut t.mu), ("--r2", &mut t.r2), ("--sigma", &mut t.sigma), ("--b", &mut t.b), ("--omega-theta", &mut t.omega_theta), ("--density", &mut t.density)] {
                        if let Some(v) = a.num(key)? {
                            *slot = v;
                        }
                    }
                    let given_k = a.list("--k")?;
                    let as_control = a.flags.iter().any(|f| f == "--flap-as-control");
                    let flap_keys = ["--c", "--x-beta", "--r2-beta", "--omega-beta"];
                    if as_control || a.flags.iter().any(|f| f == "--flap") {
                        let mut f = Flap { omega_beta: 3.0 * t.omega_theta, as_control, ..Flap::default() };
                        for (key, slot) in [("--c", &mut f.c), ("--x-beta", &mut f.x_beta), ("--r2-beta", &mut f.r2_beta), ("--omega-beta", &mut f.omega_beta)] {
                            if let Some(v) = a.num(key)? {
                                *slot = v;
                            }
                        }
                        t.flap = Some(f);
                    } else if let Some(k) = flap_keys.iter().find(|k| a.vals.contains_key(**k)) {
                        return Err(Error::Settings(format!("{k} describes the flap; add --flap or --flap-as-control")));
                    }
                    // the default table reaches past the analytic flutter point; a given list is kept
                    match given_k {
                        Some(k) => t.k = k,
                        None => t.cover_flutter_k(),
                    }
                    let copies = a.vals.get("--copies").map(|v| v.trim().parse::<usize>().map_err(|_| Error::Settings(format!("--copies {v:?}: expected a whole number")))).transpose()?;
                    let model = match copies {
                        Some(n) => t.copies(n, a.num("--frequency-ratio")?.unwrap_or(1.05), a.num("--coupling")?.unwrap_or(0.01))?,
                        None => {
                            if let Some(k) = ["--frequency-ratio", "--coupling"].iter().find(|k| a.vals.contains_key(**k)) {
                                return Err(Error::Settings(format!("{k} describes the copies; add --copies N")));
                            }
                            t.model()?
                        }
                    };
                    emit(&a, &model)
                }
                "goland" => {
                    let a = parse_args(&args[2..], &["--modes", "--elements", "--density", "--k", "--units", "-o"], &["--control-surface", "--gust"])?;
                    let mut g = Goland::default();
                    let whole = |key: &str| -> Result<Option<usize>> {
                        a.vals.get(key).map(|v| v.trim().parse::<usize>().map_err(|_| Error::Settings(format!("{key} {v:?}: expected a whole number")))).transpose()
                    };
                    if let Some(n) = whole("--modes")? {
                        g.modes = n;
                    }
                    if let Some(n) = whole("--elements")? {
                        g.elements = n;
                    }
                    let units = a.vals.get("--units").map(String::as_str).unwrap_or("US");
                    g.units = Units::parse(units).ok_or_else(|| Error::Settings(format!("--units {units:?}: expected SI or US")))?;
                    if let Some(d) = a.num("--density")? {
                        // given in the output units; the generator keeps US internally
                        g.density = if g.units == Units::SI { d / 515.378_818_393_195_8 } else { d };
                    }
                    if let Some(k) = a.list("--k")? {
                        g.k = k;
                    }
                    g.control_surface = a.flags.iter().any(|f| f == "--control-surface");
                    g.gust = a.flags.iter().any(|f| f == "--gust");
                    emit(&a, &g.model()?)
                }
                "wing" => {
                    let a = parse_args(&args[2..], crate::examples::wing::OPTIONS, &[])?;
                    let wing = crate::examples::wing::Wing::from_options(&|key| a.vals.get(key).cloned())?;
                    let bdf = a.vals.get("--bdf");
                    if let (Some(b), Some(o)) = (bdf, a.vals.get("-o")) {
                        if b == o || same_file(b, o) {
                            return Err(Error::Settings(format!("--bdf {b} and -o {o} name one file; write the deck and the JSON to two files")));
                        }
                    }
                    // (the deck as the import names it: the file --bdf writes)
                    let name = bdf.map(|b| b.rsplit(['/', '\\']).next().unwrap_or(b).to_string()).unwrap_or_else(|| "wing.bdf".into());
                    let (deck, model) = wing.build(&name)?;
                    if let Some(b) = bdf {
                        write_file(b, &deck)?;
                    }
                    emit(&a, &model)
                }
                other => Err(Error::Settings(format!("generate {other:?}: expected typical-section, goland or wing"))),
            }
        }
        other => Err(Error::Settings(format!("unknown command {other:?}; see flutterlab --help"))),
    }
}

fn emit(a: &Args, model: &Model) -> Result<String> {
    let text = model.to_json_string();
    match a.vals.get("-o") {
        Some(path) => {
            write_file(path, &text)?;
            Ok(format!("wrote {path}\n"))
        }
        None => Ok(text),
    }
}
