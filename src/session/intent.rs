//! What the page asks of a session, as one serde type: an [`Intent`] changes the settings and
//! [`Session::apply`] answers with the new live analysis; [`View`] is everything the page
//! draws the controls from (windows with their point counts, the rules' windows, the sweep, the
//! Padé range, the loop). The page holds no rule of its own: it sends intents and draws views.

use super::Session;
use crate::error::{Error, Result};
use crate::fit::{self, Window};
use crate::flutter::{self, Analysis, Sweep};
use crate::model::SweepKind;
use serde::{Deserialize, Serialize};

/// The sweep as the page edits it (in the data's stored units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepState {
    /// `velocity` or `dynamic-pressure`.
    pub kind: String,
    /// Start of the swept parameter.
    pub from: f64,
    /// End of the swept parameter.
    pub to: f64,
    /// Points.
    pub points: usize,
    /// Density of a velocity sweep.
    pub density: f64,
    /// Velocity of a dynamic-pressure sweep.
    pub velocity: f64,
    /// The standard atmosphere's altitude of a velocity sweep, in the data's altitude unit (m
    /// for SI data, ft for US), which then gives the density (None: the density as given).
    #[serde(default)]
    pub altitude: Option<f64>,
}

/// Every setting of a session that an analysis depends on: one serde struct across the
/// boundary (the table's worker is set to the live one's state with it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Mach number of the aero block.
    pub mach: f64,
    /// The sweep.
    pub sweep: SweepState,
    /// One window per mode row.
    pub windows: Vec<Window>,
    /// Zero-C0 flag per column.
    pub zero_c0: Vec<bool>,
    /// The user's Padé and minimum-state fit range (None: the default rule).
    pub pade_range: Option<Window>,
    /// Rational fits through the table at their flutter k.
    pub pade_exact: bool,
    /// Closed loop.
    pub closed_loop: bool,
    /// Gain overriding the data's (None: the data's).
    pub gain: Option<f64>,
    /// The control section's JSON (None: the data has none).
    pub control: Option<serde_json::Value>,
    /// How the table is interpolated between its k (p-k, and the exact points of the fits):
    /// `cubic` (the default, also for a state written without it), `linear` or `nastran`, as
    /// `--spline`.
    #[serde(default = "cubic")]
    pub spline: String,
    /// Modal structural damping as the data format writes it (`structural_damping`; None:
    /// none).
    #[serde(default)]
    pub damping: Option<serde_json::Value>,
    /// Its text form for the page's field (written by [`Session::state`]; not read).
    #[serde(default)]
    pub damping_text: String,
}

fn cubic() -> String {
    crate::interp::Spline::Cubic.as_str().into()
}

/// One change asked of a session (its JSON form is what the page sends, and what
/// [`Session::next_window`] gives back to it).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum Intent {
    /// Move one row's window (only that row is refitted).
    Window {
        /// Row.
        row: usize,
        /// k_min.
        kmin: f64,
        /// k_max.
        kmax: f64,
    },
    /// Set every window.
    Windows {
        /// One per row.
        windows: Vec<Window>,
    },
    /// Every window from a rule: `auto`, `seed` or `full`.
    Rule {
        /// The rule.
        rule: String,
    },
    /// One row back to its automatic window.
    Reset {
        /// Row.
        row: usize,
    },
    /// A new sweep (and Mach block, and with `spline` the table's interpolation); `carry`
    /// converts the current range to a new kind instead of taking `from` and `to` (as `--sweep`
    /// does). The windows become the automatic ones.
    Sweep {
        /// The sweep.
        sweep: SweepState,
        /// Mach of the block.
        mach: f64,
        /// Carry the range over to `sweep.kind`.
        #[serde(default)]
        carry: bool,
        /// `cubic`, `linear` or `nastran` (None: as it is).
        #[serde(default)]
        spline: Option<String>,
        /// Modal structural damping in its text form ([`crate::damping::StructuralDamping::parse_text`]; "" none; None: as it is).
        #[serde(default)]
        damping: Option<String>,
        /// Nastran's KDAMP for it: 1 viscous, -1 complex stiffness (None: 1).
        #[serde(default)]
        kdamp: Option<i64>,
    },
    /// Zero C0 of a column (or not).
    ZeroC0 {
        /// Column.
        col: usize,
        /// On or off.
        on: bool,
    },
    /// The Padé and minimum-state fit range (None: the default rule).
    PadeRange {
        /// The range.
        range: Option<Window>,
    },
    /// Rational fits through the table at their flutter k, or not.
    PadeExact {
        /// On or off.
        on: bool,
    },
    /// Open or close the loop, with an optional gain.
    Loop {
        /// Closed.
        closed: bool,
        /// Gain overriding the data's.
        gain: Option<f64>,
    },
    /// Only the gain (the live slider; windows stay).
    Gain {
        /// The gain.
        gain: f64,
    },
    /// Replace the control section (validated).
    Control {
        /// The section's JSON.
        control: serde_json::Value,
    },
    /// Set every setting at once (the table's worker follows the live one with it).
    State {
        /// The state.
        state: State,
    },
    /// Several intents in order, analyzed once (what arrived while the last frame computed);
    /// the first that fails stops the rest.
    Batch {
        /// The intents.
        intents: Vec<Intent>,
    },
}

/// What the page draws its controls from.
#[derive(Debug, Clone, Serialize)]
pub struct View {
    /// The settings.
    pub state: State,
    /// Index of the aero block in use.
    pub block: usize,
    /// Its tabular k.
    pub k: Vec<f64>,
    /// Tabular k inside each row's window.
    pub window_points: Vec<usize>,
    /// Tabular indices of the first and last k inside each row's window (null for none).
    pub window_ends: Vec<Option<(usize, usize)>>,
    /// The automatic windows at the current sweep.
    pub auto: Vec<Window>,
    /// The full windows (the block's first and last k).
    pub full: Vec<Window>,
    /// The Padé range in use (the user's, or the default rule's).
    pub pade_range: Option<Window>,
    /// Whether `pade_range` is the default rule's.
    pub pade_range_auto: bool,
    /// Tabular k inside the Padé range.
    pub pade_range_points: usize,
}

impl Session {
    /// The settings as one struct.
    pub fn state(&self) -> State {
        let s = &self.settings;
        State {
            mach: s.mach.unwrap_or(self.model.aero[0].mach),
            sweep: SweepState { kind: s.sweep.kind.as_str().into(), from: s.sweep.from, to: s.sweep.to, points: s.sweep.points, density: s.sweep.density, velocity: s.sweep.velocity, altitude: s.sweep.altitude },
            windows: self.windows.clone(),
            zero_c0: fit::pad_flags(&s.zero_c0, self.model.ncols()),
            pade_range: s.pade_range,
            pade_exact: s.pade_exact,
            closed_loop: s.closed_loop,
            gain: s.gain,
            control: self.model.control.as_ref().map(|c| c.source.clone()),
            spline: s.spline.as_str().into(),
            damping: s.structural_damping.as_ref().map(|d| d.to_value()),
            damping_text: s.structural_damping.as_ref().map(|d| d.to_text()).unwrap_or_default(),
        }
    }

    /// The view of the current settings.
    pub fn view(&self) -> Result<View> {
        let b = self.block_index()?;
        let k = self.model.aero[b].k.clone();
        let pade_range = self.pade_range().ok();
        Ok(View {
            state: self.state(),
            block: b,
            window_points: self.windows.iter().map(|w| fit::count_in_window(&k, *w)).collect(),
            window_ends: self.windows.iter().map(|w| fit::window_ends(&k, *w)).collect(),
            auto: self.auto.clone(),
            full: flutter::full_windows(&self.model, &self.model.aero[b]),
            pade_range_points: pade_range.map_or(0, |w| fit::count_in_window(&k, w)),
            pade_range,
            pade_range_auto: self.settings.pade_range.is_none(),
            k,
        })
    }

    /// Carry out one intent; on error nothing changes. The live analysis follows with
    /// [`Session::analyze`] (see [`Session::apply_and_analyze`]).
    pub fn apply(&mut self, intent: Intent) -> Result<()> {
        // a window (the drag's intent, every frame) puts itself back on error; every other
        // intent runs on a snapshot of what it may change
        if let Intent::Window { row, kmin, kmax } = intent {
            let before = self.windows.get(row).copied();
            let r = self.carry_out(intent);
            self.last_move = match (&r, before) {
                (Ok(()), Some(w)) => Some((row, w, (kmin, kmax))),
                _ => None,
            };
            return r;
        }
        self.last_move = None;
        let before = self.snapshot();
        let r = self.carry_out(intent);
        if r.is_err() {
            self.restore(before);
        }
        r
    }

    /// The window intent that continues the last one, when the last intent moved one row's
    /// window between tabular k: each end moved on by as many tabular k as it just moved (a
    /// drag goes on the way it goes), kept when both ends stay in the table, in order, with
    /// at least [`fit::MIN_WINDOW_POINTS`] points between them. None after any other intent,
    /// or for windows whose ends are not tabular k. The page's worker computes it ahead on a
    /// clone while it waits for the next intent.
    pub fn next_window(&self) -> Option<Intent> {
        let (row, before, after) = self.last_move?;
        let k = &self.model.aero[self.block_index().ok()?].k;
        // (k is strictly increasing: checked when the model is read)
        let at = |x: f64| k.iter().position(|&t| t == x);
        let step = |a: f64, b: f64| -> Option<usize> { (2 * at(b)? as isize - at(a)? as isize).try_into().ok() };
        let (lo, hi) = (step(before.0, after.0)?, step(before.1, after.1)?);
        if (lo, hi) == (at(after.0)?, at(after.1)?) || lo >= hi || hi >= k.len() {
            return None;
        }
        let w = (k[lo], k[hi]);
        (fit::count_in_window(k, w) >= fit::MIN_WINDOW_POINTS).then_some(Intent::Window { row, kmin: w.0, kmax: w.1 })
    }

    fn carry_out(&mut self, intent: Intent) -> Result<()> {
        match intent {
            Intent::Window { row, kmin, kmax } => self.set_window(row, (kmin, kmax)),
            Intent::Windows { windows } => self.set_windows(windows),
            Intent::Rule { rule } => {
                let w = match rule.as_str() {
                    "auto" => self.auto.clone(),
                    "seed" => self.seed_windows()?,
                    "full" => flutter::full_windows(&self.model, &self.model.aero[self.block_index()?]),
                    other => return Err(Error::Settings(format!("window rule {other:?}: expected auto, seed or full"))),
                };
                self.set_windows(w)
            }
            Intent::Reset { row } => {
                let w = *self.auto.get(row).ok_or_else(|| Error::Settings(format!("window row {row} does not exist")))?;
                self.set_window(row, w)
            }
            Intent::Sweep { sweep, mach, carry, spline, damping, kdamp } => {
                let kind = SweepKind::parse(&sweep.kind).ok_or_else(|| Error::Settings(format!("sweep kind {:?}: expected velocity or dynamic-pressure", sweep.kind)))?;
                for (name, v) in [("density", sweep.density), ("velocity", sweep.velocity)] {
                    if !(v > 0.0 && crate::limits::in_range(v)) {
                        return Err(Error::Settings(format!("sweep {name} {v}: must be a positive number")));
                    }
                }
                let mut s = self.settings.clone();
                s.sweep = if carry && kind != s.sweep.kind {
                    // the range carried over as --sweep does; the rest as the page gives it
                    let c = s.sweep.with_kind(kind, self.model.density.unwrap_or(s.sweep.density));
                    Sweep { kind, from: c.from, to: c.to, points: sweep.points, density: sweep.density, velocity: sweep.velocity, altitude: None }
                } else {
                    Sweep { kind, from: sweep.from, to: sweep.to, points: sweep.points, density: sweep.density, velocity: sweep.velocity, altitude: None }
                };
                s.sweep.set_altitude(&self.model, sweep.altitude)?;
                s.mach = Some(mach);
                if let Some(sp) = spline {
                    s.spline = crate::interp::Spline::parse(&sp)?;
                }
                if let Some(t) = damping {
                    s.structural_damping = crate::damping::StructuralDamping::parse_text(&t, crate::damping::Kdamp::from_value(kdamp.unwrap_or(1)))?;
                }
                self.set_settings(s, false)
            }
            Intent::ZeroC0 { col, on } => self.set_zero_c0(col, on),
            Intent::PadeRange { range } => self.set_pade_range(range),
            Intent::PadeExact { on } => self.set_pade_exact(on),
            Intent::Loop { closed, gain } => self.set_loop(closed, gain),
            Intent::Gain { gain } => self.set_gain(gain),
            Intent::Control { control } => self.set_control(control),
            Intent::State { state } => self.set_state(state),
            Intent::Batch { intents } => intents.into_iter().try_for_each(|i| self.carry_out(i)),
        }
    }

    /// [`Session::apply`], then the live analysis: the intent's error, or the new analysis (or
    /// the analysis's own error, with the intent carried out).
    pub fn apply_and_analyze(&mut self, intent: Intent) -> Result<Result<Analysis>> {
        self.apply(intent)?;
        Ok(self.analyze())
    }

    /// Set every setting at once (on error [`Session::apply`] puts everything back).
    fn set_state(&mut self, state: State) -> Result<()> {
        let before = self.state();
        if before == state {
            return Ok(());
        }
        if state.control != before.control {
            match &state.control {
                Some(c) => self.set_control(c.clone())?,
                None => self.model.control = None,
            }
        }
        let kind = SweepKind::parse(&state.sweep.kind).ok_or_else(|| Error::Settings(format!("sweep kind {:?}", state.sweep.kind)))?;
        let mut s = self.settings.clone();
        s.sweep = Sweep { kind, from: state.sweep.from, to: state.sweep.to, points: state.sweep.points, density: state.sweep.density, velocity: state.sweep.velocity, altitude: None };
        s.sweep.set_altitude(&self.model, state.sweep.altitude)?;
        s.mach = Some(state.mach);
        s.zero_c0 = state.zero_c0.clone();
        s.spline = crate::interp::Spline::parse(&state.spline)?;
        s.structural_damping = state.damping.as_ref().map(|v| crate::damping::StructuralDamping::from_value(v, "damping")).transpose()?;
        if s != self.settings {
            self.set_settings(s, true)?;
        }
        self.set_loop(state.closed_loop, state.gain)?;
        self.set_pade_range(state.pade_range)?;
        self.set_pade_exact(state.pade_exact)?;
        if state.windows != self.windows {
            self.set_windows(state.windows.clone())?;
        }
        Ok(())
    }
}
