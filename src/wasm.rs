//! The wasm bindings: conversion to and from JS only. Every number comes from the same core
//! as the command line ([`crate::session`], [`crate::flutter`], [`crate::report`]).
//!
//! Errors reach JS as exceptions carrying the core's message (which names the file, the field
//! and the index). A panic is reported by the panic hook to the console and kept for
//! [`last_panic`], so the page can show it.

use crate::model::Model;
use crate::session;
use js_sys::{Array, Float64Array, Object, Reflect};
use std::collections::HashMap;
use std::sync::Mutex;
use wasm_bindgen::prelude::*;

static PANIC: Mutex<String> = Mutex::new(String::new());

/// Installs the panic hook (runs when the module is instantiated).
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        if let Ok(mut p) = PANIC.lock() {
            *p = info.to_string();
        }
        console_error_panic_hook::hook(info);
    }));
}

/// The message of the last panic ("" when none happened).
#[wasm_bindgen(js_name = lastPanic)]
pub fn last_panic() -> String {
    PANIC.lock().map(|p| p.clone()).unwrap_or_default()
}

/// The largest file the page reads (the format's limit, [`crate::limits::MAX_FILE_BYTES`]).
#[wasm_bindgen(js_name = maxFileBytes)]
pub fn max_file_bytes() -> f64 {
    crate::limits::MAX_FILE_BYTES as f64
}

fn lab_section(params: &JsValue) -> Result<crate::examples::typical::TypicalSection, JsError> {
    let v: serde_json::Value = serde_wasm_bindgen::from_value(params.clone()).map_err(|e| JsError::new(&format!("lab: {e}")))?;
    let mut t = crate::examples::typical::TypicalSection::default();
    if v.get("flap").and_then(|f| f.as_bool()).unwrap_or(false) {
        t.flap = Some(Default::default());
    }
    let flap = if t.flap.is_some() { &crate::examples::lab::FLAP_PARAMETERS[..] } else { &[] };
    for (name, _) in crate::examples::lab::PARAMETERS.iter().chain(flap) {
        if let Some(x) = v.get(name) {
            let x = x.as_f64().ok_or_else(|| JsError::new(&format!("lab: {name} is not a number")))?;
            t.set_param(name, x).map_err(err)?;
        }
    }
    // the table reaches past the exact flutter k, as the generator's does
    t.cover_flutter_k();
    Ok(t)
}

/// The generator's defaults for the lab: every parameter of
/// [`crate::examples::lab::PARAMETERS`] and, under `flap`, those of
/// [`crate::examples::lab::FLAP_PARAMETERS`].
#[wasm_bindgen(js_name = labDefaults)]
pub fn lab_defaults() -> Result<JsValue, JsError> {
    let mut t = crate::examples::typical::TypicalSection::default();
    t.flap = Some(Default::default());
    let mut o = serde_json::Map::new();
    let mut f = serde_json::Map::new();
    for (name, _) in crate::examples::lab::PARAMETERS {
        o.insert(name.into(), t.param(name).map_err(err)?.into());
    }
    for (name, _) in crate::examples::lab::FLAP_PARAMETERS {
        f.insert(name.into(), t.param(name).map_err(err)?.into());
    }
    o.insert("flap".into(), f.into());
    to_js(&serde_json::Value::Object(o))
}

/// The lab's exact flutter point: `{u, omega, k}` (U_F, omega_F, k_F) of the zero-damping solve.
#[wasm_bindgen(js_name = labExact)]
pub fn lab_exact(params: JsValue) -> Result<JsValue, JsError> {
    let (u, w, k) = lab_section(&params)?.exact_flutter().map_err(err)?;
    to_js(&serde_json::json!({"u": u, "omega": w, "k": k}))
}

/// The lab's parameter study: `{value, exact_u, exact_w, nonpade_u, nonpade_w}` as columns,
/// U_F / (b omega_theta) and omega_F / omega_theta, NaN where there is no flutter.
#[wasm_bindgen(js_name = labStudy)]
pub fn lab_study(params: JsValue, name: &str, from: f64, to: f64, n: u32) -> Result<JsValue, JsError> {
    let pts = crate::examples::lab::study(&lab_section(&params)?, name, from, to, n as usize).map_err(err)?;
    let o = Object::new();
    let col = |f: &dyn Fn(&crate::examples::lab::StudyPoint) -> f64| -> JsValue { Float64Array::from(&pts.iter().map(f).collect::<Vec<_>>()[..]).into() };
    set(&o, "value", &col(&|p| p.value));
    set(&o, "exact_u", &col(&|p| p.exact.map_or(f64::NAN, |x| x.0)));
    set(&o, "exact_w", &col(&|p| p.exact.map_or(f64::NAN, |x| x.1)));
    set(&o, "nonpade_u", &col(&|p| p.nonpade.map_or(f64::NAN, |x| x.0)));
    set(&o, "nonpade_w", &col(&|p| p.nonpade.map_or(f64::NAN, |x| x.1)));
    Ok(o.into())
}

thread_local! {
    /// The wing lab's factored AICs: a change that keeps the boxes costs the modes and solves.
    static WING_CACHE: std::cell::RefCell<crate::assemble::AicCache> = std::cell::RefCell::new(crate::assemble::AicCache::new());
}

fn lab_wing(params: &JsValue) -> Result<crate::examples::wing::Wing, JsError> {
    let v: serde_json::Value = if params.is_undefined() || params.is_null() { serde_json::json!({}) } else { serde_wasm_bindgen::from_value(params.clone()).map_err(|e| JsError::new(&format!("wing lab: {e}")))? };
    crate::examples::wing::Wing::lab().with_params(&v).map_err(err)
}

/// The altitudes of `H1,H2,...` or `FROM:TO:STEP` (`flutterlab envelope --altitudes`).
#[wasm_bindgen(js_name = envelopeAltitudes)]
pub fn envelope_altitudes(text: &str) -> Result<Float64Array, JsError> {
    let v = crate::envelope::parse_altitudes(text).map_err(err)?;
    Ok(Float64Array::from(&v[..]))
}

/// The wing lab's defaults: `{params: {name: value}, parameters: [[name, what], ...], boxes,
/// modes, k}` ([`crate::examples::wing::Wing::lab`], [`crate::examples::wing::LAB_PARAMETERS`]).
#[wasm_bindgen(js_name = wingDefaults)]
pub fn wing_defaults() -> Result<JsValue, JsError> {
    use crate::examples::wing::{Wing, LAB_PARAMETERS};
    let w = Wing::lab();
    let mut params = serde_json::Map::new();
    for (name, _, _) in LAB_PARAMETERS {
        params.insert(name.into(), w.param(name).map_err(err)?.into());
    }
    to_js(&serde_json::json!({
        "params": params,
        "parameters": LAB_PARAMETERS.iter().map(|p| [p.0, p.2]).collect::<Vec<_>>(),
        "boxes": w.nspan * w.nchord, "modes": w.modes, "elements": w.elements, "k": w.k,
    }))
}

/// The wing lab's deck (the text of `generate wing --bdf` for these parameters).
#[wasm_bindgen(js_name = wingDeck)]
pub fn wing_deck(params: JsValue) -> Result<String, JsError> {
    lab_wing(&params)?.deck().map_err(err)
}

/// The wing lab's flutter points for these parameters: `{pk: [V, omega] | null, nonpade: [V,
/// omega] | null}` ([`crate::examples::wing::Wing::flutter_points`]), the AICs kept.
#[wasm_bindgen(js_name = wingPoint)]
pub fn wing_point(params: JsValue) -> Result<JsValue, JsError> {
    let w = lab_wing(&params)?;
    let p = WING_CACHE.with(|c| w.flutter_points(&mut c.borrow_mut())).map_err(err)?;
    let pair = |x: Option<(f64, f64)>| x.map_or(serde_json::Value::Null, |(v, w)| serde_json::json!([v, w]));
    to_js(&serde_json::json!({"pk": pair(p.pk), "nonpade": pair(p.nonpade)}))
}

/// The strip-theory Goland wing's p-k flutter point in SI, `[V, omega]` (`flutterlab generate
/// goland --units SI`, the wing lab's reference).
#[wasm_bindgen(js_name = wingStripReference)]
pub fn wing_strip_reference() -> Result<JsValue, JsError> {
    let g = crate::examples::Goland { units: crate::model::Units::SI, ..Default::default() };
    let m = g.model().map_err(err)?;
    let mut s = crate::flutter::Settings::defaults(&m);
    s.method = crate::flutter::Method::PK;
    let an = crate::flutter::analyze(&m, &s).map_err(err)?;
    let f = an.flutter_point().ok_or_else(|| JsError::new("the strip-theory Goland wing has no flutter point"))?;
    to_js(&serde_json::json!([f.velocity, f.frequency]))
}

/// The page's options of an OUTPUT4 file without the deck's AERO and MKAERO cards, `{refc,
/// rhoref, mach, k, units, length_unit}` (each a number or its text, `k` an array or a comma
/// list; null or absent: not given), as the command line's `--refc ...` text.
fn op4_options(v: &JsValue) -> Result<crate::nastran::Op4Options, JsError> {
    use serde_json::Value;
    let mut out = crate::nastran::Op4Options::default();
    if v.is_undefined() || v.is_null() {
        return Ok(out);
    }
    let bad = |m: String| JsError::new(&format!("Nastran options: {m}"));
    let v: Value = serde_wasm_bindgen::from_value(v.clone()).map_err(|e| bad(e.to_string()))?;
    let o = v.as_object().ok_or_else(|| bad("expected an object".into()))?;
    let text = |key: &str, x: &Value| match x {
        Value::String(s) => Ok(s.clone()),
        Value::Number(n) => Ok(n.to_string()),
        _ => Err(bad(format!("{key} is not a number or its text"))),
    };
    for (key, x) in o {
        if x.is_null() {
            continue;
        }
        let slot = match key.as_str() {
            "refc" => &mut out.refc,
            "rhoref" => &mut out.rhoref,
            "mach" => &mut out.mach,
            "k" => &mut out.k,
            "units" => &mut out.units,
            "length_unit" => &mut out.length_unit,
            // (a deck's description, read by DeckJob)
            "description" => continue,
            _ => return Err(bad(format!("unknown field {key:?}"))),
        };
        *slot = Some(match x {
            Value::Array(items) if key == "k" => items.iter().map(|x| text("k", x)).collect::<Result<Vec<_>, _>>()?.join(","),
            x => text(key, x)?,
        });
    }
    Ok(out)
}

/// What a Nastran set leaves to the options ([`crate::nastran::options_needed`]): `{refc,
/// rhoref, mach_k, required}`, or the error the import would give for its OUTPUT4 file or deck.
#[wasm_bindgen(js_name = nastranNeeds)]
pub fn nastran_needs(files: JsValue, bdf: Option<String>, op4: &str) -> Result<JsValue, JsError> {
    let files: HashMap<String, String> = serde_wasm_bindgen::from_value(files).map_err(|e| JsError::new(&format!("Nastran set: {e}")))?;
    let n = crate::nastran::options_needed(bdf.as_deref(), op4, &files).map_err(err)?;
    to_js(&serde_json::json!({"refc": n.refc, "rhoref": n.rhoref, "mach_k": n.mach_k, "required": n.required()}))
}

/// The crate version.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

fn err(e: crate::Error) -> JsError {
    JsError::new(&e.to_string())
}

fn to_js(v: &serde_json::Value) -> Result<JsValue, JsError> {
    let ser = serde_wasm_bindgen::Serializer::json_compatible();
    serde::Serialize::serialize(v, &ser).map_err(|e| JsError::new(&e.to_string()))
}

fn set(o: &Object, key: &str, v: &JsValue) {
    // setting a property on a fresh plain object cannot fail
    let _ = Reflect::set(o, &JsValue::from_str(key), v);
}

/// An analysis as a JS object: the command line's `--json` report, plus `branches`, each with
/// typed arrays `param`, `re`, `im`, `g`, `velocity`, `dynamic_pressure`, `extrapolated` (1 where
/// the point's aerodynamics are extrapolated) and its `start` and `mode`.
fn analysis_js(an: &crate::flutter::Analysis, model: &Model) -> Result<JsValue, JsError> {
    let out = to_js(&crate::report::to_json_at_altitude(an, model))?;
    let obj: Object = out.clone().into();
    // every column of every branch in one Float64Array, each column a view into it (one buffer
    // to copy out of wasm memory, and one for the worker to transfer to the page)
    let data = crate::report::branch_data(an, model);
    // (the columns of a branch, named once for both loops)
    fn columns_of(b: &crate::report::BranchData) -> [(&'static str, &Vec<f64>); 7] {
        [("param", &b.param), ("re", &b.re), ("im", &b.im), ("g", &b.g), ("velocity", &b.velocity), ("dynamic_pressure", &b.dynamic_pressure), ("extrapolated", &b.extrapolated)]
    }
    let mut all: Vec<f64> = Vec::with_capacity(data.iter().flat_map(|b| columns_of(b).map(|(_, c)| c.len())).sum());
    for b in &data {
        for (_, c) in columns_of(b) {
            all.extend_from_slice(c);
        }
    }
    let columns = Float64Array::from(&all[..]);
    let arr = Array::new();
    let mut at = 0u32;
    for b in &data {
        let o = Object::new();
        set(&o, "start", &JsValue::from(b.start as u32));
        set(&o, "mode", &JsValue::from(b.mode as u32));
        for (name, c) in columns_of(b) {
            let len = c.len() as u32;
            set(&o, name, &columns.subarray(at, at + len).into());
            at += len;
        }
        arr.push(&o);
    }
    set(&obj, "branches", &arr.into());
    Ok(out)
}

/// The wing lab's wing made by two workers: each computes Q at its own pairs (the AICs kept in
/// its own cache), one gives its Q to the other ([`WingJob::forces`], [`WingJob::set_forces`]),
/// which makes the session ([`WingJob::finish`]): the data set is the one
/// [`Session::from_wing`] makes (the same numbers; `tests/wing.rs`).
#[wasm_bindgen]
pub struct WingJob {
    wing: crate::examples::wing::Wing,
    inner: Option<crate::nastran::DeckImport>,
}

#[wasm_bindgen]
impl WingJob {
    /// The wing of the lab's parameters: its deck read, its modes, lattice and motions.
    #[wasm_bindgen(constructor)]
    pub fn new(params: JsValue) -> Result<WingJob, JsError> {
        let wing = lab_wing(&params)?;
        let inner = Some(wing.import_job().map_err(err)?);
        Ok(WingJob { wing, inner })
    }

    fn job(&mut self) -> Result<&mut crate::nastran::DeckImport, JsError> {
        self.inner.as_mut().ok_or_else(|| JsError::new("the wing job is finished"))
    }

    /// The number of (Mach, k) pairs.
    pub fn total(&self) -> u32 {
        self.inner.as_ref().map_or(0, |j| j.pairs() as u32)
    }

    /// Compute Q at these pairs (the AICs kept).
    pub fn compute(&mut self, pairs: Vec<u32>) -> Result<(), JsError> {
        let job = self.job()?;
        let which: Vec<usize> = pairs.iter().map(|&i| i as usize).collect();
        WING_CACHE.with(|c| job.steps_cached(&which, &mut c.borrow_mut())).map_err(err)
    }

    /// Q at these pairs, computed: each n x n matrix's real parts then its imaginary parts,
    /// column-major, pair after pair.
    pub fn forces(&mut self, pairs: Vec<u32>) -> Result<Float64Array, JsError> {
        let job = self.job()?;
        let mut out = vec![];
        for &i in &pairs {
            let q = job.forces(i as usize).ok_or_else(|| JsError::new(&format!("Q at pair {i} is not computed")))?;
            out.extend(q.iter().map(|z| z.re));
            out.extend(q.iter().map(|z| z.im));
        }
        Ok(Float64Array::from(&out[..]))
    }

    /// Q at these pairs computed by another worker (as [`WingJob::forces`] gives them).
    pub fn set_forces(&mut self, pairs: Vec<u32>, values: Vec<f64>) -> Result<(), JsError> {
        let job = self.job()?;
        let n = job.modes();
        if values.len() != 2 * n * n * pairs.len() {
            return Err(JsError::new(&format!("wing job: {} values for {} pairs of {n} x {n}", values.len(), pairs.len())));
        }
        for (t, &i) in pairs.iter().enumerate() {
            let at = 2 * n * n * t;
            let q = nalgebra::DMatrix::from_fn(n, n, |r, c| num_complex::Complex64::new(values[at + r + n * c], values[at + n * n + r + n * c]));
            job.set_forces(i as usize, q).map_err(err)?;
        }
        Ok(())
    }

    /// The session, once every pair is computed here or given.
    pub fn finish(&mut self) -> Result<Session, JsError> {
        let job = self.inner.take().ok_or_else(|| JsError::new("the wing job is finished"))?;
        let mut model = self.wing.finish(job).map_err(err)?;
        model.name = "wing (lab)".into();
        Ok(Session { inner: session::Session::new(model).map_err(|e| err(e.in_file("wing (lab)")))? })
    }
}

/// A deck's import in steps (no OUTPUT4: the modes and Q(k) computed from the deck), so that
/// the worker reports its progress and can stop between the (Mach, k) pairs: `new`, then
/// `step()` until it returns the number of pairs, then `finish()` for the session.
#[wasm_bindgen]
pub struct DeckJob {
    inner: Option<crate::nastran::DeckImport>,
    done: usize,
    name: String,
}

#[wasm_bindgen]
impl DeckJob {
    /// Read the deck (`files` maps names to texts, the deck and its INCLUDE files), compute its
    /// modes, its lattice and the boxes' motions; `options` as [`Session::from_nastran`]'s.
    #[wasm_bindgen(constructor)]
    pub fn new(files: JsValue, bdf: &str, options: JsValue) -> Result<DeckJob, JsError> {
        let files: HashMap<String, String> = serde_wasm_bindgen::from_value(files).map_err(|e| JsError::new(&format!("Nastran set: {e}")))?;
        let mut opts = crate::nastran::ImportOptions::default();
        op4_options(&options)?.apply(&mut opts).map_err(err)?;
        // a sample's notice (its license), after the computed description
        if let Ok(serde_json::Value::Object(o)) = serde_wasm_bindgen::from_value::<serde_json::Value>(options.clone()) {
            opts.description = o.get("description").and_then(|d| d.as_str()).map(str::to_string);
        }
        let job = crate::nastran::DeckImport::new(bdf, &files, &opts).map_err(err)?;
        Ok(DeckJob { inner: Some(job), done: 0, name: bdf.to_string() })
    }

    /// The number of (Mach, k) pairs to compute.
    pub fn total(&self) -> u32 {
        self.inner.as_ref().map_or(0, |j| j.pairs() as u32)
    }

    /// The lattice's boxes and the modes: `{boxes, modes}`.
    pub fn sizes(&self) -> Result<JsValue, JsError> {
        let j = self.inner.as_ref().ok_or_else(|| JsError::new("the deck's import is finished"))?;
        to_js(&serde_json::json!({"boxes": j.boxes(), "modes": j.modes()}))
    }

    /// Compute the next pair; returns how many are done.
    pub fn step(&mut self) -> Result<u32, JsError> {
        let j = self.inner.as_mut().ok_or_else(|| JsError::new("the deck's import is finished"))?;
        if self.done < j.pairs() {
            j.step(self.done).map_err(err)?;
            self.done += 1;
        }
        Ok(self.done as u32)
    }

    /// The session of the imported data set, once every pair is done.
    pub fn finish(&mut self) -> Result<Session, JsError> {
        let j = self.inner.take().ok_or_else(|| JsError::new("the deck's import is finished"))?;
        let model = j.finish().map_err(err)?;
        Ok(Session { inner: session::Session::new(model).map_err(|e| err(e.in_file(&self.name)))? })
    }
}

/// One data set open on the page.
#[wasm_bindgen]
pub struct Session {
    inner: session::Session,
}

#[wasm_bindgen]
impl Session {
    /// Open a `flutter-aero/1` JSON text; `file` names it in errors.
    #[wasm_bindgen(js_name = fromJson)]
    pub fn from_json(text: &str, file: &str) -> Result<Session, JsError> {
        let model = Model::from_json_str(text, Some(file)).map_err(err)?;
        Ok(Session { inner: session::Session::new(model).map_err(|e| err(e.in_file(file)))? })
    }

    /// The lab's typical section opened at once: the generator of `flutterlab generate
    /// typical-section` with the options of [`crate::examples::lab::PARAMETERS`] (and, with
    /// `flap: true`, of [`crate::examples::lab::FLAP_PARAMETERS`]).
    #[wasm_bindgen(js_name = fromLab)]
    pub fn from_lab(params: JsValue) -> Result<Session, JsError> {
        let model = lab_section(&params)?.model().map_err(err)?;
        Ok(Session { inner: session::Session::new(model).map_err(|e| err(e.in_file("typical-section (lab)")))? })
    }

    /// The wing lab's wing opened at once ([`crate::examples::wing::Wing::lab`] with these
    /// parameters; the AICs kept for the next change that keeps the boxes).
    #[wasm_bindgen(js_name = fromWing)]
    pub fn from_wing(params: JsValue) -> Result<Session, JsError> {
        let w = lab_wing(&params)?;
        let mut model = WING_CACHE.with(|c| w.model_cached(&mut c.borrow_mut())).map_err(err)?;
        model.name = "wing (lab)".into();
        Ok(Session { inner: session::Session::new(model).map_err(|e| err(e.in_file("wing (lab)")))? })
    }

    /// Import a Nastran set: `files` maps file names to their text (the deck, its INCLUDE
    /// files, the OUTPUT4 file and the f06); `options` (may be undefined) those of an OUTPUT4
    /// file without the deck's AERO and MKAERO cards (see [`op4_options`]).
    #[wasm_bindgen(js_name = fromNastran)]
    pub fn from_nastran(files: JsValue, bdf: Option<String>, op4: &str, f06: Option<String>, options: JsValue) -> Result<Session, JsError> {
        let files: HashMap<String, String> = serde_wasm_bindgen::from_value(files).map_err(|e| JsError::new(&format!("Nastran set: {e}")))?;
        let mut opts = crate::nastran::ImportOptions::default();
        op4_options(&options)?.apply(&mut opts).map_err(err)?;
        let model = crate::nastran::import(bdf.as_deref(), op4, f06.as_deref(), &files, &opts).map_err(err)?;
        let name = bdf.as_deref().unwrap_or(op4);
        Ok(Session { inner: session::Session::new(model).map_err(|e| err(e.in_file(name)))? })
    }

    /// The data set's geometry for the 3-D view (null when it carries none): `{vertices,
    /// boxes, grids, elements, spline_grids, shapes: [{vertices, grids}]}` as flat arrays
    /// ([`crate::geometry::Geometry`]; points x y z in turn, boxes four vertex indices each,
    /// elements two grid indices each).
    pub fn geometry(&self) -> JsValue {
        let Some(g) = &self.inner.model.geometry else { return JsValue::NULL };
        let flat = |p: &[[f64; 3]]| -> JsValue { Float64Array::from(&p.iter().flatten().copied().collect::<Vec<_>>()[..]).into() };
        let ints = |v: Vec<u32>| -> JsValue { js_sys::Uint32Array::from(&v[..]).into() };
        let o = Object::new();
        set(&o, "vertices", &flat(&g.vertices));
        set(&o, "boxes", &ints(g.boxes.iter().flatten().map(|&i| i as u32).collect()));
        set(&o, "grids", &flat(&g.grids));
        set(&o, "elements", &ints(g.elements.iter().flatten().map(|&i| i as u32).collect()));
        set(&o, "spline_grids", &ints(g.spline_grids.iter().map(|&i| i as u32).collect()));
        let shapes = Array::new();
        for sh in &g.shapes {
            let so = Object::new();
            set(&so, "vertices", &flat(&sh.vertices));
            set(&so, "grids", &flat(&sh.grids));
            shapes.push(&so);
        }
        set(&o, "shapes", &shapes);
        o.into()
    }

    /// An independent copy of the session (the worker applies a guessed next intent to one
    /// while it waits, and keeps it when that intent comes).
    pub fn fork(&self) -> Session {
        Session { inner: self.inner.clone() }
    }

    /// The window intent that would continue the last one (`{type: "window", row, kmin,
    /// kmax}`), or null ([`session::Session::next_window`]).
    #[wasm_bindgen(js_name = nextIntent)]
    pub fn next_intent(&self) -> Result<JsValue, JsError> {
        match self.inner.next_window() {
            Some(intent) => to_js(&serde_json::to_value(intent).map_err(|e| JsError::new(&e.to_string()))?),
            None => Ok(JsValue::NULL),
        }
    }

    /// Names, kinds, units, blocks and frequencies of the data set.
    pub fn info(&self) -> Result<JsValue, JsError> {
        to_js(&crate::report::model_info(&self.inner.model))
    }

    /// The data set as `flutter-aero/1` text.
    #[wasm_bindgen(js_name = toJson)]
    pub fn to_json(&self) -> String {
        self.inner.model.to_json_string()
    }

    /// The settings and what the controls are drawn from (see [`session::View`]): windows
    /// with their point counts, the automatic and full windows, the sweep, the Padé range, the
    /// loop.
    pub fn view(&self) -> Result<JsValue, JsError> {
        to_js(&serde_json::to_value(self.inner.view().map_err(err)?).map_err(|e| JsError::new(&e.to_string()))?)
    }

    /// Carry out one intent (`{type: "window", row, kmin, kmax}`, `{type: "sweep", ...}`, ...:
    /// [`session::Intent`]) and answer `{view, analysis}` (or `{view, error}` when the intent
    /// was carried out but the analysis failed). An intent that cannot be carried out throws,
    /// and nothing changes.
    pub fn apply(&mut self, intent: JsValue) -> Result<JsValue, JsError> {
        let intent: session::Intent = serde_wasm_bindgen::from_value(intent).map_err(|e| JsError::new(&format!("intent: {e}")))?;
        let an = self.inner.apply_and_analyze(intent).map_err(err)?;
        let out = Object::new();
        set(&out, "view", &self.view()?);
        match an {
            Ok(an) => set(&out, "analysis", &analysis_js(&an, &self.inner.model)?),
            Err(e) => set(&out, "error", &JsValue::from_str(&e.to_string())),
        }
        set(&out, "stats", &self.engine_stats()?);
        Ok(out.into())
    }

    /// The live result as `flutterlab analyze DATA --windows W.json --json` prints it for the
    /// same settings (the page's JSON export).
    #[wasm_bindgen(js_name = reportJson)]
    pub fn report_json(&mut self) -> Result<String, JsError> {
        let an = self.inner.analyze().map_err(err)?;
        Ok(format!("{}\n", crate::report::to_json_at_altitude(&an, &self.inner.model)))
    }

    /// Every root of the live result at every sweep point as CSV ([`crate::report::to_csv`]).
    #[wasm_bindgen(js_name = reportCsv)]
    pub fn report_csv(&mut self) -> Result<String, JsError> {
        let an = self.inner.analyze().map_err(err)?;
        Ok(crate::report::to_csv(&an, &self.inner.model))
    }

    /// The sensitivity of the live flutter point to each row's window
    /// ([`crate::sensitivity::to_json`]; `flutterlab sensitivity --windows W.json --json`).
    pub fn sensitivity(&mut self) -> Result<JsValue, JsError> {
        let s = self.inner.live_settings();
        let (base, reference, rows) = crate::sensitivity::sensitivity(&self.inner.model, &s).map_err(err)?;
        to_js(&crate::sensitivity::to_json(&self.inner.model, &base, reference, &rows))
    }

    /// One line of the window map of `row` ([`crate::sensitivity::window_map_line`]): the
    /// flutter point (velocity, or dynamic pressure in a dynamic-pressure sweep) for every
    /// window `[k[a], k[b]]` of that row with the live windows of the others, NaN where there
    /// is none; the page asks line by line, so a new drag stops the map between lines.
    #[wasm_bindgen(js_name = windowMapLine)]
    pub fn window_map_line(&mut self, row: u32, a: u32) -> Result<Float64Array, JsError> {
        let s = self.inner.live_settings();
        let k = &self.inner.model.aero[self.inner.model.block_index(s.mach).map_err(err)?].k;
        let line = crate::sensitivity::window_map_line(&self.inner.model, &s, &self.inner.windows, k, row as usize, a as usize).map_err(err)?;
        Ok(Float64Array::from(&line.iter().map(|v| v.unwrap_or(f64::NAN)).collect::<Vec<_>>()[..]))
    }

    /// The live result: non-Padé over the current windows.
    pub fn analyze(&mut self) -> Result<JsValue, JsError> {
        let an = self.inner.analyze().map_err(err)?;
        analysis_js(&an, &self.inner.model)
    }

    /// What the sweep engine did in the last live analysis: `{full, continued, from_frame}`
    /// (sweep points solved in full, continued along the sweep, continued from the last frame).
    #[wasm_bindgen(js_name = engineStats)]
    pub fn engine_stats(&self) -> Result<JsValue, JsError> {
        let s = self.inner.engine_stats();
        to_js(&serde_json::json!({ "full": s.full, "continued": s.continued, "from_frame": s.from_frame }))
    }

    /// The flight envelope's matched point at `altitude` (m for SI data, ft for US) by `method`,
    /// with the dive speed `vd` (EAS, NaN: none), `md` (NaN: none) and the margin
    /// ([`crate::session::Session::envelope_point`]; `flutterlab envelope --jsonl`'s line).
    #[wasm_bindgen(js_name = envelopePoint)]
    pub fn envelope_point(&mut self, altitude: f64, method: &str, vd: f64, md: f64, margin: f64) -> Result<JsValue, JsError> {
        let some = |x: f64| (x.is_finite() && x > 0.0).then_some(x);
        if !(0.0..=10.0).contains(&margin) {
            return Err(JsError::new(&format!("envelope: margin {margin}: expected a fraction from 0 to 10 (0.15 is 15 %)")));
        }
        let limits = crate::envelope::Limits { vd: some(vd), md: some(md), margin };
        to_js(&self.inner.envelope_point(altitude, method, &limits).map_err(err)?)
    }

    /// A row of the method table by its key (the registry's rows, `info().methods`), open
    /// (`closed` false) or closed loop ([`session::Session::analyze_method`]).
    #[wasm_bindgen(js_name = analyzeMethod)]
    pub fn analyze_method(&mut self, name: &str, closed: bool) -> Result<JsValue, JsError> {
        let an = self.inner.analyze_method(name, closed).map_err(err)?;
        analysis_js(&an, &self.inner.model)
    }

    /// Fit-quality curves of entry Q_ij: typed arrays `k`, `table_re`, `table_im`, `k_fit`,
    /// `fit_re`, `fit_im`, `k_pade`, `pade_re`, `pade_im`, `error_nonpade`, `error_pade`, and the
    /// exact point `exact_k`, `exact_re`, `exact_im` (NaN without one).
    #[wasm_bindgen(js_name = fitCurves)]
    pub fn fit_curves(&mut self, i: u32, j: u32, points: u32) -> Result<JsValue, JsError> {
        let c = self.inner.fit_curves(i as usize, j as usize, points as usize).map_err(err)?;
        let o = Object::new();
        let arr = |v: Vec<f64>| -> JsValue { Float64Array::from(&v[..]).into() };
        set(&o, "k", &arr(c.k.clone()));
        set(&o, "table_re", &arr(c.table.iter().map(|z| z.re).collect()));
        set(&o, "table_im", &arr(c.table.iter().map(|z| z.im).collect()));
        set(&o, "k_fit", &arr(c.k_fit.clone()));
        set(&o, "fit_re", &arr(c.nonpade.iter().map(|z| z.re).collect()));
        set(&o, "fit_im", &arr(c.nonpade.iter().map(|z| z.im).collect()));
        set(&o, "k_pade", &arr(c.k_pade.clone()));
        set(&o, "pade_re", &arr(c.pade.iter().map(|z| z.re).collect()));
        set(&o, "pade_im", &arr(c.pade.iter().map(|z| z.im).collect()));
        set(&o, "view_lo", &JsValue::from(c.view.0));
        set(&o, "view_hi", &JsValue::from(c.view.1));
        set(&o, "error_nonpade", &JsValue::from(c.rel_error.0));
        set(&o, "error_pade", &JsValue::from(c.rel_error.1));
        // the automatic windows' exact point (NaN without one)
        let (ek, ez) = c.exact.unwrap_or((f64::NAN, num_complex::Complex64::new(f64::NAN, f64::NAN)));
        set(&o, "exact_k", &JsValue::from(ek));
        set(&o, "exact_re", &JsValue::from(ez.re));
        set(&o, "exact_im", &JsValue::from(ez.im));
        Ok(o.into())
    }
}
