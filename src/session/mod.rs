//! The state behind the live page: one data set, its sweep settings and the current non-Padé
//! windows, with the fit cached so that a drag refits only the row it moved. The wasm bindings
//! are a thin conversion layer over this module; the command line gives the same numbers for
//! the same windows (`flutterlab analyze DATA --windows W.json`).

use crate::error::{Error, Result};
use crate::fit::{self, NonPadeFit, NonPadeOptions, PadeFit, Window};
use crate::flutter::{self, Analysis, Method, Settings, Structure, System, Windows};
use crate::model::Model;
use num_complex::Complex64 as C64;

mod intent;
pub use intent::{Intent, State, SweepState, View};

/// One data set under analysis. A clone is independent of the original (the page's worker
/// computes a guessed next intent on one, [`Session::next_window`]).
#[derive(Clone)]
pub struct Session {
    /// The data.
    pub model: Model,
    /// Sweep, Mach block, spline and the zero-C0 flags (the method and windows are chosen per
    /// call).
    pub settings: Settings,
    /// Current windows, one per row.
    pub windows: Vec<Window>,
    /// The windows of the automatic (root-following) rule at the current sweep (the Auto
    /// button).
    pub auto: Vec<Window>,
    /// The windows of the seed's rule at the current sweep (the "Seed's rule" button), computed
    /// when first asked for ([`Session::seed_windows`]).
    seed: Option<Vec<Window>>,
    /// The automatic-window analysis itself, while the windows are still the automatic ones and
    /// nothing changed: the first live result (opening a data set sweeps once, not twice).
    auto_analysis: Option<Analysis>,
    /// The Padé n_L = 2 fit of the fit plot, with the block, range, exact points and lags it
    /// was made for.
    pade_plot: Option<((usize, Window, Vec<f64>, Option<Vec<f64>>, crate::interp::Spline), PadeFit)>,
    /// The flutter k of the automatic-window analysis (for the default Padé fit range).
    auto_k: Option<f64>,
    /// The exact point of the automatic windows (the live fit passes through the table there
    /// while the windows are the automatic ones; a window moved by hand gives the seed's plain
    /// least squares).
    auto_exact: Option<f64>,
    /// The live non-Padé system (its fit refitted in place, row by row, as windows move).
    sys: Option<System>,
    /// The sweep engine of the live result, continuing each frame from the last.
    engine: flutter::Engine,
    st: Structure,
    /// The last intent when it moved one window: its row, the window before and after (the
    /// next window of a drag is guessed from it, [`Session::next_window`]).
    last_move: Option<(usize, Window, Window)>,
}

/// A session's state before an intent ([`Session::snapshot`]).
struct Snapshot {
    settings: Settings,
    windows: Vec<Window>,
    control: Option<crate::control::Control>,
    /// The automatic windows, the seed's, the automatic analysis, its flutter k and exact point.
    rules: (Vec<Window>, Option<Vec<Window>>, Option<Analysis>, Option<f64>, Option<f64>),
}

/// Curves of the fit-quality plot for one entry Q_ij.
#[derive(Debug, Clone)]
pub struct FitCurves {
    /// Tabular k.
    pub k: Vec<f64>,
    /// Tabular Q_ij.
    pub table: Vec<C64>,
    /// k of the non-Padé curve (over the row's window).
    pub k_fit: Vec<f64>,
    /// Non-Padé Q_ij at `k_fit`.
    pub nonpade: Vec<C64>,
    /// k of the Padé curve: the window widened by two tabular k on each side (the view).
    pub k_pade: Vec<f64>,
    /// The view's k range (the plot shows tabular points inside it).
    pub view: (f64, f64),
    /// Padé n_L = 2 Q_ij at `k_pade`.
    pub pade: Vec<C64>,
    /// RMS of |fit - table| over the window's tabular points, divided by the RMS of |table|
    /// there (non-Padé), and over the tabular points of its fit range (Padé).
    pub rel_error: (f64, f64),
    /// The automatic windows' exact point, when the live fit has one: k and the table's Q_ij
    /// there, interpolated as p-k interpolates it (the non-Padé curve passes through it).
    pub exact: Option<(f64, C64)>,
}

impl Session {
    /// Open a data set: defaults from the data, then the automatic windows.
    pub fn new(model: Model) -> Result<Session> {
        let settings = Settings::defaults(&model);
        // (the open-loop structure with the data's structural damping)
        let st = Structure::for_settings(&model, &settings)?;
        let mut s = Session { windows: vec![], auto: vec![], seed: None, auto_analysis: None, pade_plot: None, auto_k: None, auto_exact: None, sys: None, engine: flutter::Engine::new(), st, settings, model, last_move: None };
        s.refresh_rules()?;
        s.windows = s.auto.clone();
        // data that cannot be analyzed at all is refused here, so that a page keeps what it
        // had; the result is the first live result
        if s.auto_analysis.is_none() {
            let an = s.analyze()?;
            s.auto_analysis = Some(an);
        }
        Ok(s)
    }

    /// The aero block of the current settings.
    pub fn block_index(&self) -> Result<usize> {
        self.model.block_index(self.settings.mach)
    }

    /// The windows of a rule (`Windows::Auto` or `Windows::Seed`) at the current sweep, from
    /// the same analysis as `analyze --windows auto|seed`, with that analysis's flutter k.
    fn compute_auto(&self, rule: Windows) -> Result<(Vec<Window>, Option<f64>, Option<Analysis>)> {
        // (the exact point, when the rule has one, is the analysis's `exact_k`)
        let mut s = self.settings.clone();
        s.method = Method::NonPade;
        s.windows = rule;
        match flutter::analyze(&self.model, &s) {
            Ok(an) => Ok((an.windows.clone(), an.flutter_point().map(|f| f.k), Some(an))),
            Err(_) => {
                // a failing pass (for example no flutter at all) still leaves the first rule
                let b = &self.model.aero[self.block_index()?];
                Ok((flutter::seed_windows(&self.model, b, self.settings.sweep.reference_velocity()), None, None))
            }
        }
    }

    /// What an intent may change: the settings, the windows, the control section and the rules'
    /// results (the live fit is rebuilt from them after a [`Session::restore`]). The setters,
    /// which only [`Session::apply`] calls, leave putting things back to it.
    fn snapshot(&self) -> Snapshot {
        Snapshot {
            settings: self.settings.clone(),
            windows: self.windows.clone(),
            control: self.model.control.clone(),
            rules: (self.auto.clone(), self.seed.clone(), self.auto_analysis.clone(), self.auto_k, self.auto_exact),
        }
    }

    /// Back to a [`Session::snapshot`]: the live fit is rebuilt over its windows at its next use.
    fn restore(&mut self, s: Snapshot) {
        (self.settings, self.windows, self.model.control) = (s.settings, s.windows, s.control);
        (self.auto, self.seed, self.auto_analysis, self.auto_k, self.auto_exact) = s.rules;
        // the Mach block of the settings put back (made again when it was interpolated)
        if let Some(m) = self.settings.mach {
            let _ = self.model.insert_mach(m);
        }
        if let Ok(st) = Structure::for_settings(&self.model, &Settings { closed_loop: false, ..self.settings.clone() }) {
            self.st = st;
        }
        self.sys = None;
    }

    /// Recompute the automatic windows with their flutter k at the current settings, and forget
    /// the seed's windows until asked for (on error nothing changes).
    fn refresh_rules(&mut self) -> Result<()> {
        let (auto, k, an) = self.compute_auto(Windows::Auto)?;
        let exact = an.as_ref().and_then(|a| a.exact_k.first().copied());
        (self.auto, self.auto_k, self.auto_exact, self.seed, self.auto_analysis) = (auto, k, exact, None, an);
        Ok(())
    }

    /// The exact point the live fit should pass through: the automatic one while the windows
    /// are the automatic windows, else none.
    fn wanted_exact(&self) -> Option<f64> {
        self.exact_for(&self.windows)
    }

    /// The exact point of a fit over `windows`: the automatic one when they are the automatic
    /// windows.
    fn exact_for(&self, windows: &[Window]) -> Option<f64> {
        if windows == self.auto { self.auto_exact } else { None }
    }

    /// Give the live fit the exact point of [`Session::wanted_exact`] (every row refitted when
    /// it changes; on error the fit is rebuilt at its next use).
    fn sync_exact(&mut self) -> Result<()> {
        let want = self.wanted_exact();
        let b = self.block_index()?;
        let spline = self.settings.spline;
        let Some(System::NonPade { fit }) = &mut self.sys else { return Ok(()) };
        if fit.exact.as_ref().map(|e| e.0) == want {
            return Ok(());
        }
        let block = &self.model.aero[b];
        if let Err(e) = fit.set_exact(&self.model, block, flutter::exact_point(block, spline, want)) {
            self.sys = None;
            return Err(e);
        }
        Ok(())
    }

    /// The windows of the seed's rule at the current settings (the analysis of
    /// `analyze --windows seed`), computed once per settings.
    pub fn seed_windows(&mut self) -> Result<Vec<Window>> {
        if self.seed.is_none() {
            self.seed = Some(self.compute_auto(Windows::Seed)?.0);
        }
        Ok(self.seed.clone().unwrap_or_default())
    }

    /// Replace the settings (sweep, Mach, spline, zero-C0); recomputes the automatic windows.
    /// When `keep_windows` is false the current windows become the new automatic ones.
    pub(crate) fn set_settings(&mut self, settings: Settings, keep_windows: bool) -> Result<()> {
        settings.sweep.check_for(&self.model)?;
        // a Mach between the data's blocks: its block interpolated (Model::insert_mach)
        match settings.mach {
            Some(m) => {
                self.model.insert_mach(m)?;
            }
            None => self.model.aero.retain(|b| b.between.is_none()),
        }
        if settings.structural_damping != self.settings.structural_damping {
            self.st = Structure::for_settings(&self.model, &Settings { closed_loop: false, ..settings.clone() })?;
        }
        self.settings = settings;
        self.refresh_rules()?;
        if !keep_windows {
            self.windows = self.auto.clone();
        }
        self.sys = None;
        self.engine.reset();
        Ok(())
    }

    /// Set the windows of every row (validated: finite, increasing, at least 3 tabular k).
    pub(crate) fn set_windows(&mut self, windows: Vec<Window>) -> Result<()> {
        if windows.len() != self.model.n() {
            return Err(Error::Settings(format!("{} windows given for {} mode rows", windows.len(), self.model.n())));
        }
        let b = self.block_index()?;
        let mut trial = match self.fit() {
            Some(f) => f.clone(),
            None => self.fresh_fit(&self.windows)?,
        };
        for (i, &w) in windows.iter().enumerate() {
            trial.refit_row(&self.model, &self.model.aero[b], i, w)?;
        }
        self.windows = windows;
        self.sys = Some(System::NonPade { fit: trial });
        self.sync_exact()
    }

    /// Move one row's window; only that row is refitted. On error nothing changes.
    pub fn set_window(&mut self, row: usize, w: Window) -> Result<()> {
        if row >= self.model.n() {
            return Err(Error::Settings(format!("window row {row} does not exist (0 to {})", self.model.n() - 1)));
        }
        let b = self.block_index()?;
        self.fit_mut()?;
        let Some(System::NonPade { fit }) = &mut self.sys else { return Err(Error::Numeric("the live system is not a non-Padé fit".into())) };
        let old = fit.options.windows[row];
        if let Err(e) = fit.refit_row(&self.model, &self.model.aero[b], row, w) {
            // refit_row validates before it writes, but keep the row consistent regardless
            let _ = fit.refit_row(&self.model, &self.model.aero[b], row, old);
            return Err(e);
        }
        self.windows[row] = w;
        if let Err(e) = self.sync_exact() {
            // (the window intent runs without a snapshot, the drag's every frame: the fit is
            // rebuilt over the old windows at its next use)
            self.windows[row] = old;
            self.sys = None;
            return Err(e);
        }
        Ok(())
    }

    /// Force C0 of column j to zero (or not); refits every row.
    pub(crate) fn set_zero_c0(&mut self, col: usize, on: bool) -> Result<()> {
        let nc = self.model.ncols();
        if col >= nc {
            return Err(Error::Settings(format!("zero-C0 column {col} does not exist (0 to {})", nc - 1)));
        }
        let mut flags = self.settings.zero_c0.clone();
        flags.resize(nc, false);
        flags[col] = on;
        self.settings.zero_c0 = flags;
        self.sys = Some(System::NonPade { fit: self.fresh_fit(&self.windows)? });
        // the automatic windows and their flutter k (which starts the rational fits) depend on
        // the flags, as `analyze --zero-c0` does; the windows stay as they are
        let _ = self.refresh_rules();
        self.sync_exact()
    }

    /// What the sweep engine did in the last live analysis (full solves, continued points).
    pub fn engine_stats(&self) -> flutter::EngineStats {
        self.engine.stats
    }

    /// The live fit, if built.
    fn fit(&self) -> Option<&NonPadeFit> {
        match &self.sys {
            Some(System::NonPade { fit }) => Some(fit),
            _ => None,
        }
    }

    /// The live fit, built over the current windows when missing.
    fn fit_mut(&mut self) -> Result<&mut NonPadeFit> {
        if self.fit().is_none() {
            self.sys = Some(System::NonPade { fit: self.fresh_fit(&self.windows)? });
        }
        match &mut self.sys {
            Some(System::NonPade { fit }) => Ok(fit),
            _ => Err(Error::Numeric("the live system is not a non-Padé fit".into())),
        }
    }

    fn fresh_fit(&self, windows: &[Window]) -> Result<NonPadeFit> {
        let b = self.block_index()?;
        let opts = NonPadeOptions { windows: windows.to_vec(), real_coefficients: false, zero_c0: self.settings.zero_c0.clone() };
        let block = &self.model.aero[b];
        fit::nonpade_exact(&self.model, block, &opts, flutter::exact_point(block, self.settings.spline, self.exact_for(windows)))
    }

    /// Settings for a method over the current windows (what the command line would use).
    pub fn settings_for(&self, method: Method, windows: Windows) -> Settings {
        let mut s = self.settings.clone();
        s.method = method;
        s.windows = windows;
        s
    }

    /// The envelope's point at `altitude` (the data's altitude unit) by `method` (`pk`, `k`,
    /// `nonpade`: its automatic windows at each Mach and altitude, ...), the session's sweep
    /// scaled to each altitude's density ([`crate::envelope::matched_point`]), as `flutterlab
    /// envelope --jsonl` gives it.
    pub fn envelope_point(&self, altitude: f64, method: &str, limits: &crate::envelope::Limits) -> Result<serde_json::Value> {
        let s = self.settings_for(Method::parse(method)?, Windows::Auto);
        // (the Mach blocks the matching makes go into a copy: the session's data stays its own)
        let mut data = self.model.clone();
        let p = crate::envelope::matched_point(&mut data, &s, altitude)?;
        Ok(crate::envelope::point_json(&data, &p, limits))
    }

    /// The live settings: non-Padé over the current windows.
    pub fn live_settings(&self) -> Settings {
        let mut s = self.settings_for(Method::NonPade, Windows::Given(self.windows.clone()));
        s.exact_k = self.wanted_exact();
        s
    }

    /// The live result: non-Padé over the current windows, from the cached fit.
    pub fn analyze(&mut self) -> Result<Analysis> {
        // the automatic-window analysis is this result while the windows are its own
        if let Some(an) = self.auto_analysis.take() {
            if self.windows == an.windows && an.closed_loop == self.settings.closed_loop {
                return Ok(an);
            }
        }
        self.fit_mut()?;
        let b = self.block_index()?;
        let block = &self.model.aero[b];
        let settings = self.live_settings();
        settings.sweep.check_for(&self.model)?;
        let sys = self.sys.as_ref().expect("system present");
        let mut an = if settings.closed_loop {
            let st = Structure::for_settings(&self.model, &settings)?;
            flutter::run_sweep_with(&mut self.engine, &self.model, block, &st, sys, &settings, self.windows.clone(), 1)?
        } else {
            flutter::run_sweep_with(&mut self.engine, &self.model, block, &self.st, sys, &settings, self.windows.clone(), 1)?
        };
        flutter::set_aside_extrapolated(&mut an, &block.k);
        Ok(an)
    }

    /// One row of the method table by its key (the rows of [`flutter::methods::table_rows`]):
    /// a method's name (`pk`, `pade:2`, `g`; the methods with windows over the current ones), or
    /// one of the non-Padé entry's own rows: `nonpade` (current windows), `nonpade-auto` (the
    /// automatic rule from nothing), `nonpade-fixed` (one sweep over the automatic windows),
    /// `nonpade-full`; open or closed loop.
    pub fn analyze_method(&mut self, name: &str, closed: bool) -> Result<Analysis> {
        let saved = self.settings.closed_loop;
        self.settings.closed_loop = closed;
        let r = match name {
            "nonpade" => self.analyze(),
            "nonpade-full" => flutter::analyze(&self.model, &self.settings_for(Method::NonPade, Windows::Full)),
            // the whole automatic rule from nothing, as `analyze` on the command line runs it
            "nonpade-auto" => flutter::analyze(&self.model, &self.settings_for(Method::NonPade, Windows::Auto)),
            // one sweep with the automatic windows fixed (and their exact point): what the rule
            // costs once its windows are known
            "nonpade-fixed" => {
                // (the session's automatic windows are its own loop's; the other loop's come
                // from its own automatic analysis, which this row's time does not include)
                let rule = if closed == saved {
                    Ok((self.auto.clone(), self.auto_exact))
                } else {
                    flutter::analyze(&self.model, &self.settings_for(Method::NonPade, Windows::Auto)).map(|an| (an.windows, an.exact_k.first().copied()))
                };
                rule.and_then(|(w, exact)| {
                    let mut s = self.settings_for(Method::NonPade, Windows::Given(w));
                    s.exact_k = exact;
                    flutter::analyze(&self.model, &s)
                })
            }
            other => Method::parse(other).and_then(|m| {
                let s = self.settings_for(m, Windows::Given(self.windows.clone()));
                if m.family() == flutter::Family::Rational {
                    // the rational fits start from the automatic flutter k of the same loop as
                    // `analyze` does: the cached one for the session's own loop, a fresh
                    // automatic analysis for the other loop's row
                    let kf = if closed == saved { self.auto_k } else { flutter::auto_flutter_k(&self.model, &s) };
                    let block = &self.model.aero[self.block_index()?];
                    let st = Structure::for_settings(&self.model, &s)?;
                    let mut an = flutter::rational_analysis(&self.model, block, &st, &s, kf)?;
                    flutter::set_aside_extrapolated(&mut an, &block.k);
                    return Ok(an);
                }
                flutter::analyze(&self.model, &s)
            }),
        };
        self.settings.closed_loop = saved;
        r
    }

    /// Open or close the loop (with an optional gain that overrides the data's; on error
    /// [`Session::apply`] puts everything back).
    pub(crate) fn set_loop(&mut self, closed: bool, gain: Option<f64>) -> Result<()> {
        let mut s = self.settings.clone();
        s.closed_loop = closed;
        s.gain = gain;
        if closed {
            Structure::for_settings(&self.model, &s)?;
        }
        self.settings = s;
        // windows still on the seed's rule follow it to the new loop's flutter velocity (as
        // `analyze --windows auto` does); windows the user moved stay
        let was_auto = self.windows == self.auto;
        self.refresh_rules()?;
        if was_auto && self.windows != self.auto {
            let w = self.auto.clone();
            self.set_windows(w)?;
        }
        self.sync_exact()
    }

    /// Change only the gain (the live slider): the windows stay as they are.
    pub(crate) fn set_gain(&mut self, gain: f64) -> Result<()> {
        if !gain.is_finite() {
            return Err(Error::Settings(format!("gain {gain} is not a finite number")));
        }
        self.settings.gain = Some(gain);
        self.auto_analysis = None;
        // in closed loop the automatic windows' exact point was the flutter k at the old gain
        // (the windows stay; the Auto rule is computed again when the loop or the sweep changes)
        if self.settings.closed_loop {
            self.auto_exact = None;
        }
        self.sync_exact()
    }

    /// Replace the control section (validated against the data; on error [`Session::apply`] puts
    /// everything back).
    pub(crate) fn set_control(&mut self, control: serde_json::Value) -> Result<()> {
        let c = crate::control::Control::parse(&control, &self.model)?;
        if self.settings.closed_loop {
            c.check_state_form()?;
        }
        self.model.control = Some(c);
        self.auto_analysis = None;
        // in closed loop the exact point was the old law's flutter k (as for a gain change)
        if self.settings.closed_loop {
            self.auto_exact = None;
        }
        self.sync_exact()
    }

    /// The fit range of Padé and minimum-state the page's strip shows: the user's, or the
    /// default rule ([`flutter::pade_range_rule`] with the automatic windows' flutter k) for
    /// n_L = 4 and the minimum-state fit (n_L = 1 to 3 may stop lower: fewer points suffice).
    pub fn pade_range(&self) -> Result<Window> {
        if let Some(r) = self.settings.pade_range {
            return Ok(r);
        }
        let block = &self.model.aero[self.block_index()?];
        Ok(flutter::pade_range_rule(&self.model, block, &self.settings.sweep, flutter::range_lags(Method::min_state(0)), self.auto_k))
    }

    /// Make the fits pass through the table at their flutter k (the default), or not: the
    /// rational fits, and the non-Padé fit while its windows are the automatic ones (which are
    /// recomputed; windows still on that rule follow it).
    pub(crate) fn set_pade_exact(&mut self, on: bool) -> Result<()> {
        if self.settings.pade_exact == on {
            return Ok(());
        }
        let was_auto = self.windows == self.auto;
        self.settings.pade_exact = on;
        self.refresh_rules()?;
        if was_auto && self.windows != self.auto {
            let w = self.auto.clone();
            self.set_windows(w)
        } else {
            self.sync_exact()
        }
    }

    /// Set the fit range of Padé and minimum-state (None: back to the default rule). The range
    /// must be an increasing pair of finite numbers holding at least 3 tabular k; on error
    /// nothing changes.
    pub(crate) fn set_pade_range(&mut self, range: Option<Window>) -> Result<()> {
        if let Some((a, b)) = range {
            if !(a.is_finite() && b.is_finite() && b > a) {
                return Err(Error::Settings(format!("Padé fit range [{a}, {b}] is not an increasing pair of finite numbers")));
            }
            let block = &self.model.aero[self.block_index()?];
            let n = fit::count_in_window(&block.k, (a, b));
            if n < 3 {
                return Err(Error::Settings(format!("Padé fit range [{a}, {b}] holds {n} tabular k; at least 3 are needed")));
            }
        }
        self.settings.pade_range = range;
        Ok(())
    }

    /// Fit-quality curves for entry (i, j): the table, the non-Padé parabola over row i's
    /// window and the Padé n_L = 2 fit (on its fit range, with the exact point at the automatic
    /// flutter k when the fits have one; drawn over the view).
    pub fn fit_curves(&mut self, i: usize, j: usize, points: usize) -> Result<FitCurves> {
        let (n, nc) = (self.model.n(), self.model.ncols());
        if i >= n || j >= nc {
            return Err(Error::Settings(format!("entry Q[{i}][{j}] does not exist ({n} rows, {nc} columns)")));
        }
        self.fit_mut()?;
        let b = self.block_index()?;
        let block = &self.model.aero[b];
        // the Padé n_L = 2 curve on the range its own table row uses (the user's, or the rule
        // for n_L = 2)
        let range = self.settings.pade_range.unwrap_or_else(|| flutter::pade_range_rule(&self.model, block, &self.settings.sweep, flutter::range_lags(Method::pade(2)), self.auto_k));
        let exact = flutter::exact_points(block, self.settings.spline, &flutter::exact_start(&self.settings, self.auto_k, range));
        // the Padé fit does not depend on the windows: one fit per block, range and exact points
        let key = (b, range, exact.iter().map(|e| e.0).collect::<Vec<f64>>(), self.settings.lags.clone(), self.settings.spline);
        if !matches!(&self.pade_plot, Some((k, _)) if *k == key) {
            let f = fit::pade_points(&self.model, block, 2, self.settings.lags.as_deref(), Some(range), &exact)?;
            self.pade_plot = Some((key, f));
        }
        let Some((_, pade)) = &self.pade_plot else { return Err(Error::Numeric("the fit plot's Padé fit is missing".into())) };
        let fit = self.fit().expect("fit present");
        let pts = points.clamp(2, 2000);
        let lin = |a: f64, b: f64| -> Vec<f64> { (0..pts).map(|t| a + (b - a) * t as f64 / (pts - 1) as f64).collect() };
        let w = self.windows[i];
        let k_fit = lin(w.0, w.1);
        let nk = block.k.len();
        let a = block.k.iter().position(|&k| k >= w.0 * (1.0 - 1e-12)).unwrap_or(0).saturating_sub(2);
        let b = (block.k.iter().rposition(|&k| k <= w.1 * (1.0 + 1e-12)).unwrap_or(nk - 1) + 2).min(nk - 1);
        let (k0, k1) = (block.k[a], block.k[b]);
        let k_pade = lin(k0, k1);
        let table: Vec<C64> = block.q.iter().map(|q| q[(i, j)]).collect();
        let mut num = (0.0, 0.0);
        let mut den = (0.0, 0.0);
        for (t, &k) in block.k.iter().enumerate() {
            let qt = table[t];
            if fit::in_window(k, w) {
                num.0 += (fit.eval_entry(i, j, k) - qt).norm_sqr();
                den.0 += qt.norm_sqr();
            }
            if fit::in_window(k, range) {
                num.1 += (pade.eval_entry(i, j, k) - qt).norm_sqr();
                den.1 += qt.norm_sqr();
            }
        }
        let ratio = |a: f64, b: f64| if b > 0.0 { (a / b).sqrt() } else { 0.0 };
        Ok(FitCurves {
            nonpade: k_fit.iter().map(|&k| fit.eval_entry(i, j, k)).collect(),
            pade: k_pade.iter().map(|&k| pade.eval_entry(i, j, k)).collect(),
            k: block.k.clone(),
            table,
            k_fit,
            k_pade,
            view: (k0, k1),
            rel_error: (ratio(num.0, den.0), ratio(num.1, den.1)),
            exact: fit.exact.as_ref().map(|(k, q)| (*k, q[(i, j)])),
        })
    }
}
