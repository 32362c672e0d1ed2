//! The wasm bindings: conversion to and from JS only. Every number comes from the same core
//! as the command line ([`crate::session`], [`crate::flutter`], [`crate::report`]).
//!
//! Errors reach JS as exceptions carrying the core's message (which names the file, the field
//! and the index). A panic is reported by the panic hook to the console and kept for
//! [`last_panic`], so the page can show it.

use crate::flutter::Sweep;
use crate::model::{Model, SweepKind};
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
/// typed arrays `param`, `re`, `im`, `g` and its `start` and `mode`.
fn analysis_js(an: &crate::flutter::Analysis, model: &Model) -> Result<JsValue, JsError> {
    let out = to_js(&crate::report::to_json(an, model))?;
    let obj: Object = out.clone().into();
    let arr = Array::new();
    for b in crate::report::branch_data(an, model) {
        let o = Object::new();
        set(&o, "start", &JsValue::from(b.start as u32));
        set(&o, "mode", &JsValue::from(b.mode as u32));
        set(&o, "param", &Float64Array::from(&b.param[..]).into());
        set(&o, "re", &Float64Array::from(&b.re[..]).into());
        set(&o, "im", &Float64Array::from(&b.im[..]).into());
        set(&o, "g", &Float64Array::from(&b.g[..]).into());
        arr.push(&o);
    }
    set(&obj, "branches", &arr.into());
    Ok(out)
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

    /// Import a Nastran set: `files` maps file names to their text (the deck, its INCLUDE
    /// files, the OUTPUT4 file and the f06).
    #[wasm_bindgen(js_name = fromNastran)]
    pub fn from_nastran(files: JsValue, bdf: Option<String>, op4: &str, f06: Option<String>) -> Result<Session, JsError> {
        let files: HashMap<String, String> = serde_wasm_bindgen::from_value(files).map_err(|e| JsError::new(&format!("Nastran set: {e}")))?;
        let model = crate::nastran::import(bdf.as_deref(), op4, f06.as_deref(), &files, &Default::default()).map_err(err)?;
        let name = bdf.as_deref().unwrap_or(op4);
        Ok(Session { inner: session::Session::new(model).map_err(|e| err(e.in_file(name)))? })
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

    /// The windows of the seed's rule at the current settings (rows of [k_min, k_max]), computed
    /// on the first call after each change of the settings.
    #[wasm_bindgen(js_name = seedWindows)]
    pub fn seed_windows(&mut self) -> Result<JsValue, JsError> {
        let w = self.inner.seed_windows().map_err(err)?;
        to_js(&serde_json::json!(w.iter().map(|w| vec![w.0, w.1]).collect::<Vec<_>>()))
    }

    /// Current settings: sweep, Mach, windows, automatic windows, zero-C0 flags.
    pub fn settings(&self) -> Result<JsValue, JsError> {
        let s = &self.inner.settings;
        let sw = &s.sweep;
        let mach = match s.mach {
            Some(m) => m,
            None => self.inner.model.aero[0].mach,
        };
        let v = serde_json::json!({
            "sweep": {
                "kind": sw.kind.as_str(),
                "from": sw.from, "to": sw.to, "points": sw.points, "density": sw.density, "velocity": sw.velocity,
            },
            "mach": mach,
            "windows": self.inner.windows.iter().map(|w| vec![w.0, w.1]).collect::<Vec<_>>(),
            "auto": self.inner.auto.iter().map(|w| vec![w.0, w.1]).collect::<Vec<_>>(),
            "pade_range": self.inner.pade_range().ok().map(|r| vec![r.0, r.1]),
            "pade_range_auto": self.inner.settings.pade_range.is_none(),
            "pade_exact": self.inner.settings.pade_exact,
            "zero_c0": crate::fit::pad_flags(&self.inner.settings.zero_c0, self.inner.model.ncols()),
        });
        to_js(&v)
    }

    /// Set the sweep and the Mach block. `kind` is "velocity" or "dynamic-pressure". With
    /// `keep_windows` false the windows become the seed's automatic windows for the new sweep.
    #[wasm_bindgen(js_name = setSweep)]
    #[allow(clippy::too_many_arguments)]
    pub fn set_sweep(&mut self, kind: &str, from: f64, to: f64, points: u32, density: f64, velocity: f64, mach: f64, keep_windows: bool) -> Result<(), JsError> {
        let kind = SweepKind::parse(kind).ok_or_else(|| JsError::new(&format!("sweep kind {kind:?}: expected velocity or dynamic-pressure")))?;
        for (name, v) in [("density", density), ("velocity", velocity)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(JsError::new(&format!("sweep {name} {v}: must be a positive number")));
            }
        }
        let mut s = self.inner.settings.clone();
        s.sweep = Sweep { kind, from, to, points: points as usize, density, velocity };
        s.mach = Some(mach);
        self.inner.set_settings(s, keep_windows).map_err(err)
    }

    /// The current sweep as another kind ("velocity" or "dynamic-pressure"), its range carried
    /// over as the command line's `--sweep` does: [from, to, density, velocity].
    #[wasm_bindgen(js_name = sweepForKind)]
    pub fn sweep_for_kind(&self, kind: &str) -> Result<Vec<f64>, JsError> {
        let kind = SweepKind::parse(kind).ok_or_else(|| JsError::new(&format!("sweep kind {kind:?}: expected velocity or dynamic-pressure")))?;
        let s = self.inner.settings.sweep.with_kind(kind, self.inner.model.density.unwrap_or(self.inner.settings.sweep.density));
        Ok(vec![s.from, s.to, s.density, s.velocity])
    }

    /// Move one row's window (refits that row only).
    #[wasm_bindgen(js_name = setWindow)]
    pub fn set_window(&mut self, row: u32, kmin: f64, kmax: f64) -> Result<(), JsError> {
        self.inner.set_window(row as usize, (kmin, kmax)).map_err(err)
    }

    /// Set every window from a flat array [kmin0, kmax0, kmin1, ...].
    #[wasm_bindgen(js_name = setWindows)]
    pub fn set_windows(&mut self, flat: &[f64]) -> Result<(), JsError> {
        if flat.len() % 2 != 0 {
            return Err(JsError::new("windows: expected pairs of k_min, k_max"));
        }
        self.inner.set_windows(flat.chunks(2).map(|c| (c[0], c[1])).collect()).map_err(err)
    }

    /// Set the Padé and minimum-state fit range; NaN for either end goes back to the default
    /// rule.
    #[wasm_bindgen(js_name = setPadeRange)]
    pub fn set_pade_range(&mut self, kmin: f64, kmax: f64) -> Result<(), JsError> {
        let r = if kmin.is_nan() || kmax.is_nan() { None } else { Some((kmin, kmax)) };
        self.inner.set_pade_range(r).map_err(err)
    }

    /// Make the Padé and minimum-state fits pass through the table at their flutter k (true,
    /// the default) or fit by plain weighted least squares (false).
    #[wasm_bindgen(js_name = setPadeExact)]
    pub fn set_pade_exact(&mut self, on: bool) {
        self.inner.set_pade_exact(on);
    }

    /// Force C0 of column `col` to zero (or not).
    #[wasm_bindgen(js_name = setZeroC0)]
    pub fn set_zero_c0(&mut self, col: u32, on: bool) -> Result<(), JsError> {
        self.inner.set_zero_c0(col as usize, on).map_err(err)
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

    /// A comparison row: `pk`, `nonpade`, `nonpade-full`, `nonpade-real`, `pade:N` or `k`,
    /// open (`closed` false) or closed loop.
    #[wasm_bindgen(js_name = analyzeMethod)]
    pub fn analyze_method(&mut self, name: &str, closed: bool) -> Result<JsValue, JsError> {
        let an = self.inner.analyze_method(name, closed).map_err(err)?;
        analysis_js(&an, &self.inner.model)
    }

    /// Open or close the loop; `gain` overrides the data's gain (NaN: keep the data's).
    #[wasm_bindgen(js_name = setLoop)]
    pub fn set_loop(&mut self, closed: bool, gain: f64) -> Result<(), JsError> {
        self.inner.set_loop(closed, if gain.is_nan() { None } else { Some(gain) }).map_err(err)
    }

    /// Change only the gain (live slider; windows stay).
    #[wasm_bindgen(js_name = setGain)]
    pub fn set_gain(&mut self, gain: f64) -> Result<(), JsError> {
        self.inner.set_gain(gain).map_err(err)
    }

    /// The data's control section as JSON text ("" when it has none).
    #[wasm_bindgen(js_name = controlJson)]
    pub fn control_json(&self) -> String {
        self.inner.model.control.as_ref().map(|c| c.source.to_string()).unwrap_or_default()
    }

    /// Replace the control section from JSON text (validated; errors name the field).
    #[wasm_bindgen(js_name = setControl)]
    pub fn set_control(&mut self, text: &str) -> Result<(), JsError> {
        let v: serde_json::Value = serde_json::from_str(text).map_err(|e| JsError::new(&format!("control: {e}")))?;
        self.inner.set_control(v).map_err(err)
    }

    /// Fit-quality curves of entry Q_ij: typed arrays `k`, `table_re`, `table_im`, `k_fit`,
    /// `fit_re`, `fit_im`, `k_pade`, `pade_re`, `pade_im`, and `error_nonpade`, `error_pade`.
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
        Ok(o.into())
    }
}
