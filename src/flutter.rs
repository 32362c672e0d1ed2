//! Sweeps, root tracking, flutter and divergence points, for every method.
//!
//! - Non-Padé: complex quadratic eigenproblem of order 2n at each flight condition.
//! - Padé (Roger): real state space of order 2n + n n_L.
//! - p-k (Nastran PK form): real matrices, k iterated per root to |dk| <= 1e-8.
//! - k-method (V-g): harmonic motion with artificial structural damping g.
//!
//! Roots are tracked along the sweep by correlating eigenvectors (modal assurance criterion)
//! together with eigenvalue proximity; flutter points are refined with Brent's method on the
//! sweep parameter to a relative 1e-9.
//!
//! Layout: every method's system answers one trait, [`FlutterSystem`] (`system.rs`), with one
//! implementation per module: `nonpade.rs`, `statespace.rs` (Padé and minimum-state), `pk.rs`;
//! the k-method (`kmethod.rs`) sweeps k and has its own analysis. `engine.rs` is the sweep
//! engine that carries the roots, `track.rs` the tracking, `windows.rs` and `rational.rs` the
//! automatic windows and fit ranges, `settings.rs` the sweeps; Brent and Newton are in
//! [`crate::numeric`], every eigenproblem goes through [`crate::eigen`].

use crate::control::Control;
use crate::eigen::{self, schur, Quadratic};
use crate::error::{Error, Result};
use crate::fit::{self, minstate::MinStateFit, NonPadeFit, NonPadeOptions, PadeFit, Window};
use crate::interp::{Interpolant, Spline};
use crate::model::{AeroBlock, Model, ModeKind, SweepKind};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as C64;

mod engine;
pub mod gmethod;
pub mod methods;
mod nonpade;
mod pk;
mod rankone;
mod rational;
mod settings;
mod statespace;
mod system;
mod track;
mod windows;

pub use pk::PkSystem;
pub use engine::*;
pub use methods::{Family, Method};
pub use rational::*;
pub use settings::*;
pub use system::*;
pub use track::*;
pub use windows::*;
pub use crate::numeric::{brent, newton_root};

/// Roots whose |g| stays below this at both ends of a sweep interval are not loaded by the air
/// (round-off only) and are never reported as flutter; likewise |Re p| / omega_scale for
/// divergence.
pub const UNLOADED_G: f64 = 1e-7;

/// Relative tolerance of the refined flutter and divergence points on the sweep parameter.
pub const REFINE_TOL: f64 = 1e-9;

/// A refined flutter crossing.
#[derive(Debug, Clone)]
pub struct FlutterPoint {
    /// Velocity.
    pub velocity: f64,
    /// Density.
    pub density: f64,
    /// Dynamic pressure.
    pub dynamic_pressure: f64,
    /// Frequency (rad/s).
    pub frequency: f64,
    /// Reduced frequency omega b / V.
    pub k: f64,
    /// Mode (row) dominating the root's eigenvector (0-based).
    pub mode: usize,
    /// Onset or recovery.
    pub kind: CrossingKind,
    /// Index of the tracked branch.
    pub branch: usize,
    /// The root at the crossing.
    pub p: C64,
    /// The root is dominated by a rigid-body mode (a flight-dynamics root: listed, but never
    /// "the flutter point"; `rigid` in the JSON report).
    pub rigid_dominated: bool,
    /// The root's eigenvector in the modal coordinates (one per row), scaled so that its
    /// dominant row (`mode`) is 1: the flutter mode, `Re(x e^{i omega t})` in motion (`shape` in
    /// the JSON report).
    pub shape: Vec<C64>,
}

/// A refined divergence point (a real root crossing zero).
#[derive(Debug, Clone)]
pub struct DivergencePoint {
    /// Velocity.
    pub velocity: f64,
    /// Density.
    pub density: f64,
    /// Dynamic pressure.
    pub dynamic_pressure: f64,
    /// Dominant mode (0-based).
    pub mode: usize,
}

/// The result of an analysis.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// Method.
    pub method: Method,
    /// Mach number of the block used.
    pub mach: f64,
    /// The two data blocks the analysed block was interpolated between
    /// ([`Model::insert_mach`]), when it was.
    pub mach_between: Option<(f64, f64)>,
    /// The analysed block's tabulated k.
    pub k_table: Vec<f64>,
    /// Size of the eigenproblem.
    pub order: usize,
    /// Windows used (non-Padé), or the full table range per row for other methods.
    pub windows: Vec<Window>,
    /// The sweep.
    pub sweep: Sweep,
    /// Swept parameter values.
    pub params: Vec<f64>,
    /// Tracked roots (for k-method: V-g branches over k, see `k_params`).
    pub branches: Vec<Branch>,
    /// For the k-method: the swept parameter value of each branch point (velocity or dynamic
    /// pressure), as the branch's own list; empty for the other methods.
    pub branch_params: Vec<Vec<f64>>,
    /// Flutter crossings in order of the swept parameter.
    pub flutter: Vec<FlutterPoint>,
    /// Static divergence points: where `det(K - q_D Re Q(0))` over the elastic rows changes
    /// sign, from the table at k = 0 for every method (see `static_divergence`).
    pub divergence: Vec<DivergencePoint>,
    /// The method's own divergence: a real root of its eigenproblem crossing zero (state-space
    /// methods; empty for p-k and the k-method, whose k = 0 equation is the static one).
    pub root_divergence: Vec<DivergencePoint>,
    /// Number of auto-window passes (velocity sweeps).
    pub window_passes: usize,
    /// The loop was closed with the data's control section.
    pub closed_loop: bool,
    /// The fit range of the rational fits (Padé and minimum-state).
    pub pade_range: Option<Window>,
    /// The reduced frequencies at which the fit passes through the table: the rational fits' (see
    /// [`rational_analysis`]) and the automatic windows' non-Padé exact point (see
    /// [`auto_analysis`]); empty for the other methods and for plain least squares.
    pub exact_k: Vec<f64>,
    /// How the table was interpolated between its k (p-k, the k-method, the exact points and the
    /// static divergence): the settings' `--spline`.
    pub spline: Spline,
    /// Minimum-state: the double least-squares iterations, whether they converged, and the
    /// weighted rms fit error.
    pub fit_info: Option<(usize, bool, f64)>,
    /// What did not converge but did not stop the analysis (a p-k root whose k still moved
    /// after [`pk::PK_MAX_ITERATIONS`] steps, named by root and velocity).
    pub notes: Vec<String>,
    /// The branches already unstable at the sweep's start as judged by another pass of the
    /// automatic windows (tight at those roots' k there; see `windows::auto_analysis`), which
    /// the report's `unstable_at_start` then lists; None: judged on this analysis's own windows.
    pub unstable_start: Option<Vec<usize>>,
    /// The crossings of a fitted method at a k where its aerodynamics are extrapolated (see
    /// [`set_aside_extrapolated`]): not flutter points nor recoveries, named in `k_warnings`
    /// only.
    pub set_aside: Vec<FlutterPoint>,
    /// The modal structural damping the structure carried (the settings').
    pub structural_damping: Option<crate::damping::StructuralDamping>,
    /// The damping margin of the humps the report lists ([`Settings::hump_margin`]).
    pub hump_margin: f64,
}

impl Analysis {
    /// The lowest onset on a root dominated by a structural mode ("the flutter point");
    /// onsets of rigid-body-dominated roots are listed in `flutter` but are flight-dynamics
    /// roots, which the structural analysis does not judge.
    pub fn flutter_point(&self) -> Option<&FlutterPoint> {
        self.flutter.iter().find(|f| f.kind == CrossingKind::Onset && !f.rigid_dominated)
    }
    /// Swept parameter value of branch b at its j-th point.
    pub fn param_of(&self, b: usize, j: usize) -> f64 {
        if self.branch_params.is_empty() { self.params[self.branches[b].start + j] } else { self.branch_params[b][j] }
    }

    /// The flight condition at the swept value `s` (the sweep's; the k-method's branches list
    /// velocities at the sweep's density).
    pub fn condition_at(&self, s: f64) -> Condition {
        if self.method.family() == Family::KSweep { Condition { velocity: s, density: self.sweep.density } } else { self.sweep.condition(s) }
    }
}

fn dominant_mode(st: &Structure, x: &DVector<C64>) -> usize {
    dominant_row(&st.m, x)
}

/// An eigenvector scaled so that its dominant row ([`dominant_row`]) is 1.
pub(crate) fn mode_shape(st: &Structure, x: &DVector<C64>) -> Vec<C64> {
    let d = x.get(dominant_mode(st, x)).copied().filter(|z| z.norm() > 0.0).unwrap_or(C64::new(1.0, 0.0));
    x.iter().map(|z| z / d).collect()
}

/// The row (mode) dominating an eigenvector: the largest `|x_i|^2 M_ii`.
pub fn dominant_row(mass: &DMatrix<f64>, x: &DVector<C64>) -> usize {
    let mut best = 0;
    let mut bv = -1.0;
    for i in 0..x.len() {
        let v = x[i].norm_sqr() * mass[(i, i)].abs();
        if v > bv {
            bv = v;
            best = i;
        }
    }
    best
}

/// The non-Padé fit options of the settings over `windows`.
pub(crate) fn nonpade_options(settings: &Settings, windows: &[Window]) -> NonPadeOptions {
    NonPadeOptions { windows: windows.to_vec(), real_coefficients: settings.method == Method::NonPadeReal, zero_c0: settings.zero_c0.clone() }
}

/// Build the system of a method (its registry entry's, [`methods::Entry::build`]) for given
/// windows (the non-Padé methods').
pub fn build_system(model: &Model, block: &AeroBlock, settings: &Settings, windows: &[Window]) -> Result<System> {
    match settings.method.entry().build {
        Some(build) => build(model, block, settings, windows),
        None => Err(Error::Settings(format!("--method {} sweeps k: it has no system at a flight condition", settings.method.name()))),
    }
}

/// The end of the sweep doubles at most this many times in [`analyze_to_flutter`].
pub const TO_AUTO_DOUBLINGS: usize = 8;

/// [`analyze`] with the sweep's end extended until a flutter point (`analyze --to auto`): the
/// end doubles (the points with it, as far as the limit), until the sweep has a flutter point,
/// until the lowest in-vacuo frequency's k at the end's velocity falls below the table's smallest
/// positive k (beyond it every root's k is an extrapolation), or [`TO_AUTO_DOUBLINGS`] times; a
/// note says how far and why it stopped.
pub fn analyze_to_flutter(model: &Model, settings: &Settings) -> Result<Analysis> {
    let mut s = settings.clone();
    let block = &model.aero[model.block_index(settings.mach)?];
    let kmin = block.k.iter().copied().filter(|&k| k > 0.0).fold(f64::INFINITY, f64::min);
    let w1 = model.natural_frequencies().into_iter().filter(|&w| w > 1e-6 * model.omega_scale()).fold(f64::INFINITY, f64::min);
    let mut doublings = 0;
    loop {
        let mut an = analyze(model, &s)?;
        let end = s.sweep.condition(s.sweep.to);
        let k_end = w1 * model.reference_length / end.velocity;
        let why = if an.flutter_point().is_some() {
            None
        } else if s.sweep.kind == SweepKind::Velocity && w1.is_finite() && k_end < kmin {
            Some(format!("the lowest in-vacuo frequency's k there, {k_end:.4}, is below the table's smallest k, {kmin}"))
        } else if doublings == TO_AUTO_DOUBLINGS {
            Some(format!("the limit of {TO_AUTO_DOUBLINGS} doublings"))
        } else {
            let to = s.sweep.to;
            s.sweep.to = match s.sweep.kind {
                SweepKind::Velocity => 2.0 * to,
                // (twice the velocity at the fixed velocity: four times the dynamic pressure)
                SweepKind::DynamicPressure => 4.0 * to,
            };
            s.sweep.points = (2 * s.sweep.points).min(crate::limits::MAX_SWEEP_POINTS);
            doublings += 1;
            continue;
        };
        if doublings > 0 || why.is_some() {
            an.notes.push(match why {
                None => format!("--to auto: the sweep extended to {} (the end doubled {doublings} times) to its flutter point", s.sweep.to),
                Some(w) => format!("--to auto: no flutter point up to {}, where the extension stopped: {w}", s.sweep.to),
            });
        }
        return Ok(an);
    }
}

/// Run an analysis: [`analyze_all`], then a fitted method's crossings at an extrapolated k set
/// aside ([`set_aside_extrapolated`]).
pub fn analyze(model: &Model, settings: &Settings) -> Result<Analysis> {
    let mut an = analyze_all(model, settings)?;
    set_aside_extrapolated(&mut an, &model.aero[model.block_index(settings.mach)?].k);
    Ok(an)
}

/// [`analyze`] with every crossing listed, those at an extrapolated k too (what a fit over these
/// windows gives, as the window map shows it).
///
/// The seed's windows: for a dynamic-pressure sweep the reference velocity is the sweep's
/// velocity (one pass). For a velocity sweep the first pass uses the top of the sweep range
/// (every flutter point in the range has a k at least that high); each later pass uses the
/// flutter velocity the previous pass found, for at most 5 passes, stopping early when the
/// windows stop changing or a pass finds no flutter.
pub fn analyze_all(model: &Model, settings: &Settings) -> Result<Analysis> {
    settings.sweep.check_for(model)?;
    let bi = model.block_index(settings.mach)?;
    let block = &model.aero[bi];
    if settings.method.family() == Family::KSweep {
        return kmethod::analyze(model, block, settings);
    }
    let st = Structure::for_settings(model, settings)?;
    let uses_windows = settings.method.family() == Family::NonPade;
    match (&settings.windows, uses_windows) {
        (Windows::Given(w), true) => {
            if w.len() != model.n() {
                return Err(Error::Settings(format!("{} windows given for {} mode rows", w.len(), model.n())));
            }
            let exact = settings.exact_k.filter(|_| settings.method == Method::NonPade && settings.pade_exact);
            if let Some(k) = exact {
                let (k0, k1) = (block.k[0], block.k[block.k.len() - 1]);
                if !(k >= k0 && k <= k1) {
                    return Err(Error::Settings(format!("exact point k = {k} lies outside the table's k range [{k0}, {k1}]")));
                }
            }
            let sys = nonpade_exact_system(model, block, settings, w, exact)?;
            run_sweep(model, block, &st, &sys, settings, w.clone(), 1)
        }
        (Windows::Seed, true) => {
            let sw = &settings.sweep;
            let mut vref = sw.reference_velocity();
            let mut last: Option<Analysis> = None;
            for pass in 1..=5 {
                let w = seed_windows(model, block, vref);
                if let Some(prev) = &last {
                    if prev.windows == w {
                        break;
                    }
                }
                let sys = build_system(model, block, settings, &w)?;
                let an = run_sweep(model, block, &st, &sys, settings, w, pass)?;
                let next = an.flutter_point().map(|f| f.velocity);
                let stop = sw.kind == SweepKind::DynamicPressure || next.is_none();
                last = Some(an);
                if stop {
                    break;
                }
                vref = next.unwrap_or(vref);
            }
            last.ok_or_else(|| Error::Numeric("no analysis pass ran".into()))
        }
        (Windows::Auto, true) => auto_analysis(model, block, &st, settings),
        _ if settings.method.family() == Family::Rational => rational_analysis(model, block, &st, settings, auto_flutter_k(model, settings)),
        _ => {
            let w = full_windows(model, block);
            let sys = build_system(model, block, settings, &w)?;
            run_sweep(model, block, &st, &sys, settings, w, 1)
        }
    }
}

/// Run the sweep of a built system, track, and find flutter and divergence.
pub fn run_sweep(model: &Model, block: &AeroBlock, st: &Structure, sys: &System, settings: &Settings, windows: Vec<Window>, passes: usize) -> Result<Analysis> {
    run_sweep_with(&mut Engine::new(), model, block, st, sys, settings, windows, passes)
}

/// [`run_sweep`] with a given engine, which continues from its last sweep when the sweep
/// parameters are the same (the live page's drag).
#[allow(clippy::too_many_arguments)]
pub fn run_sweep_with(engine: &mut Engine, model: &Model, block: &AeroBlock, st: &Structure, sys: &System, settings: &Settings, windows: Vec<Window>, passes: usize) -> Result<Analysis> {
    let sweep = &settings.sweep;
    let params = sweep.values();
    if let System::PK(pk) = sys {
        pk.unsettled.lock().map(|mut v| v.clear()).ok();
    }
    let points = engine.sweep(st, sys, sweep, &params)?;
    let pk_notes = match sys {
        System::PK(pk) => pk.unsettled.lock().map(|mut v| std::mem::take(&mut *v)).unwrap_or_default(),
        _ => vec![],
    };
    let branches = track_owned(points, st.omega_scale);
    let notes = pk_notes.iter().map(|n| format!("p-k: {} {}", root_at(&branches, sweep, &params, n), n.text)).collect();
    let (flutter, mut root_divergence) = crossings(st, sys, sweep, &params, &branches)?;
    if !settings.method.family().fitted() {
        root_divergence.clear();
    }
    // (the static divergence depends on the table at k = 0, the structure and the sweep, not on
    // the fit, in open loop: a drag's frames take it from the engine)
    let key = (params.clone(), block.mach, settings.spline);
    let divergence = match engine.divergence(&key).filter(|_| st.control.is_none()) {
        Some(d) => d,
        None => {
            let d = static_divergence(model, st, &block.interpolant(settings.spline), sweep, &params)?;
            if st.control.is_none() {
                engine.keep_divergence(key, d.clone());
            }
            d
        }
    };
    Ok(Analysis {
        structural_damping: settings.structural_damping.clone(),
        hump_margin: settings.hump_margin,
        method: settings.method,
        spline: settings.spline,
        mach: block.mach,
        mach_between: block.between,
        k_table: block.k.clone(),
        order: match &st.control {
            Some(ctl) => sys.order_closed(model.n(), ctl),
            None => sys.order(model.n()),
        },
        closed_loop: st.control.is_some(),
        windows,
        sweep: sweep.clone(),
        params,
        branches,
        branch_params: vec![],
        flutter,
        divergence,
        root_divergence,
        window_passes: passes,
        notes,
        pade_range: match sys {
            System::Pade { fit } => Some(fit.range),
            System::MinState { fit } => Some(fit.range),
            _ => None,
        },
        // a non-Padé fit's exact point (the automatic windows'); the rational analysis sets its own
        exact_k: match sys {
            System::NonPade { fit } => fit.exact.iter().map(|e| e.0).collect(),
            _ => vec![],
        },
        fit_info: match sys {
            System::MinState { fit } => Some((fit.iterations, fit.converged, fit.error)),
            _ => None,
        },
        unstable_start: None,
        set_aside: vec![],
    })
}

/// The tracked root a p-k note is about, named as the table names it: "root 3 (2.4540 Hz)",
/// 1-based, the branch whose root at the note's sweep point lies nearest the note's; a note at
/// a point between the sweep's (a crossing's refinement) names the nearest root of the nearest
/// point.
fn root_at(branches: &[Branch], sweep: &Sweep, params: &[f64], n: &pk::PkNote) -> String {
    let s = match sweep.kind {
        SweepKind::Velocity => n.velocity,
        SweepKind::DynamicPressure => n.dynamic_pressure,
    };
    let Some(j) = (0..params.len()).min_by(|&a, &b| (params[a] - s).abs().total_cmp(&(params[b] - s).abs())) else { return "a root".into() };
    let best = branches
        .iter()
        .enumerate()
        .filter_map(|(b, br)| j.checked_sub(br.start).and_then(|i| br.roots.get(i)).map(|r| (b, (r.p - n.p).norm())))
        .min_by(|a, b| a.1.total_cmp(&b.1));
    match best {
        Some((b, _)) => format!("root {} ({:.4} Hz)", b + 1, n.p.im.abs() / (2.0 * std::f64::consts::PI)),
        None => "a root".into(),
    }
}

/// Relative difference between a method's own divergence (real-root crossing) and the static
/// one above which the report says the two differ.
pub const DIVERGENCE_AGREE: f64 = 5e-3;

/// Where a method's own divergence (a real root crossing zero) and the static divergence
/// (k = 0) disagree: each real-root point is paired with the nearest static point not yet
/// paired and reported
/// when the two differ by more than [`DIVERGENCE_AGREE`] in the swept parameter, or when there is
/// no static point; a static point no real-root point pairs with is reported too. Empty for p-k
/// and the k-method, whose divergence is the static one.
pub fn divergence_disagreements(an: &Analysis) -> Vec<String> {
    if !an.method.family().fitted() {
        return vec![];
    }
    let key = |d: &DivergencePoint| match an.sweep.kind {
        SweepKind::Velocity => d.velocity,
        SweepKind::DynamicPressure => d.dynamic_pressure,
    };
    let what = an.sweep.kind.as_str();
    let name = an.method.name();
    let mut paired = vec![false; an.divergence.len()];
    let mut out = Vec::new();
    for d in &an.root_divergence {
        let nearest = (0..an.divergence.len()).filter(|&i| !paired[i]).min_by(|&a, &b| (key(&an.divergence[a]) - key(d)).abs().partial_cmp(&(key(&an.divergence[b]) - key(d)).abs()).unwrap_or(std::cmp::Ordering::Equal));
        match nearest {
            Some(i) => {
                paired[i] = true;
                let diff = (key(d) - key(&an.divergence[i])) / key(&an.divergence[i]);
                if diff.abs() > DIVERGENCE_AGREE {
                    out.push(format!("{name}'s real root crosses zero at {what} {} ({:+.2} % from the static divergence at {})", fmt_g(key(d)), 100.0 * diff, fmt_g(key(&an.divergence[i]))));
                }
            }
            _ => out.push(format!("{name}'s real root crosses zero at {what} {}, where the static divergence (k = 0) has none", fmt_g(key(d)))),
        }
    }
    for (i, d) in an.divergence.iter().enumerate() {
        if !paired[i] {
            out.push(format!("static divergence at {what} {}: no real root of {name} crosses zero there", fmt_g(key(d))));
        }
    }
    out
}

/// Where a root's aerodynamics are extrapolated: its reduced frequency `k` outside the table's
/// tabulated k (`k_table`, ascending), for every method (p-k and the k-method continue the
/// spline's end, the fits their own form), or, for a fitted method, outside the fit's own range
/// for the row `row` that dominates the root: that row's window for the non-Padé methods (an
/// exact point, within a relative 1e-3, counts as inside), the fit range for Padé and
/// minimum-state. There the methods may disagree by any amount. The range it left, in words, or
/// None inside: within [`EXTRAPOLATION_REACH`] of the range's span beyond either end counts as
/// inside (a real root at k = 0 below a table from k = 0.001 is at the table's end, not beyond).
pub fn extrapolation(an: &Analysis, k_table: &[f64], k: f64, row: usize) -> Option<String> {
    let (&k0, &k1) = (k_table.first()?, k_table.last()?);
    let reach = |(lo, hi): Window| k >= lo - EXTRAPOLATION_REACH * (hi - lo) && k <= hi + EXTRAPOLATION_REACH * (hi - lo);
    if k > k1 + EXTRAPOLATION_REACH * (k1 - k0) {
        return Some(format!("above the table's largest k = {}: its aerodynamics are extrapolated (extend the table to higher k)", fmt_trim(k1)));
    }
    if k < k0 - EXTRAPOLATION_REACH * (k1 - k0) {
        return Some(format!("below the table's smallest k = {}: its aerodynamics are extrapolated (extend the table to lower k)", fmt_trim(k0)));
    }
    let range = |(lo, hi): Window| format!("[{}, {}]", fmt_trim(lo), fmt_trim(hi));
    match an.method.family() {
        Family::NonPade => {
            let w = *an.windows.get(row)?;
            let at_exact = an.exact_k.iter().any(|e| (e - k).abs() <= 1e-3 * k);
            (!reach(w) && !at_exact).then(|| format!("outside the window {} of its row: the parabola extrapolates there", range(w)))
        }
        Family::Rational => {
            let r = an.pade_range?;
            (!reach(r)).then(|| format!("outside the fit range {}: the fit extrapolates there", range(r)))
        }
        Family::Table | Family::KSweep => None,
    }
}

/// A sweep whose reduced frequencies leave the table by more than the table's own span: the
/// lowest elastic in-vacuo frequency's k at the sweep's fastest point, `omega_1 b / V`, lies
/// above the table's largest k by more than `k_max - k_min`, so that every elastic root at every
/// sweep point is far beyond the table (velocities in another unit than the data's length, or a
/// table made for another reference length). One line naming the k it reaches, or None.
pub fn sweep_off_table(an: &Analysis, model: &Model, k_table: &[f64]) -> Option<String> {
    let (&k0, &k1) = (k_table.first()?, k_table.last()?);
    let w1 = model.natural_frequencies().into_iter().zip(&model.modes).filter(|(w, m)| m.kind == ModeKind::Structural && *w > 1e-6 * model.omega_scale()).map(|(w, _)| w).fold(f64::INFINITY, f64::min);
    let v = an.sweep.condition(an.sweep.to).velocity.max(an.sweep.condition(an.sweep.from).velocity);
    let k = w1 * model.reference_length / v;
    (k.is_finite() && k > k1 + (k1 - k0)).then(|| {
        format!(
            "the sweep's k lie beyond the table: at its fastest point, V = {}, the lowest elastic mode's k = {} is above the table's largest k = {} by more than the table's span, so every root's aerodynamics are extrapolated (is the velocity in {}/s, the data's length unit?)",
            fmt_trim(v),
            fmt_trim(k),
            fmt_trim(k1),
            model.length()
        )
    })
}

/// How far beyond a range's end, as a fraction of the range's span, a root still counts as
/// inside it in [`extrapolation`]: there a smooth fit's value differs from its end's by about
/// that fraction of its change across the range.
pub const EXTRAPOLATION_REACH: f64 = 0.01;

/// A fitted method (non-Padé, Padé, minimum-state): its roots away from its fit are the fit's
/// extrapolation, not the table's aerodynamics.
pub fn is_fitted(method: Method) -> bool {
    method.family().fitted()
}

/// A fitted method's crossings at an extrapolated k ([`extrapolation`] at the crossing's k and
/// dominant row) move from `flutter` to `set_aside`: they are neither flutter points nor
/// recoveries, and the report names them in `k_warnings` only. p-k's and the k-method's
/// crossings beyond the table stay listed, with their warning.
pub fn set_aside_extrapolated(an: &mut Analysis, k_table: &[f64]) {
    if !is_fitted(an.method) {
        return;
    }
    let (keep, aside): (Vec<FlutterPoint>, Vec<FlutterPoint>) = std::mem::take(&mut an.flutter).into_iter().partition(|f| extrapolation(an, k_table, f.k, f.mode).is_none());
    an.flutter = keep;
    an.set_aside.extend(aside);
}

/// The flutter crossings whose reduced frequency lies where the method's aerodynamics are
/// extrapolated ([`extrapolation`]), the listed ones and those set aside
/// ([`set_aside_extrapolated`]): one line per crossing, with its velocity, its k and the range
/// it left; empty when every crossing lies inside.
pub fn outside_fit(an: &Analysis, k_table: &[f64]) -> Vec<String> {
    let mut all: Vec<(&FlutterPoint, bool)> = an.flutter.iter().map(|f| (f, false)).chain(an.set_aside.iter().map(|f| (f, true))).collect();
    all.sort_by(|a, b| a.0.velocity.partial_cmp(&b.0.velocity).unwrap_or(std::cmp::Ordering::Equal).then(a.0.dynamic_pressure.partial_cmp(&b.0.dynamic_pressure).unwrap_or(std::cmp::Ordering::Equal)));
    all.into_iter()
        .filter_map(|(f, aside)| {
            let kind = match f.kind {
                CrossingKind::Onset => "onset",
                CrossingKind::Recovery => "recovery",
            };
            let why = extrapolation(an, k_table, f.k, f.mode)?;
            let listed = if aside { format!("; not listed as {}", if f.kind == CrossingKind::Onset { "a flutter point" } else { "a recovery" }) } else { String::new() };
            Some(format!("the {kind} at velocity {} (root {}, {}) has k = {}, {why}{listed}", fmt_trim(f.velocity), f.branch + 1, mode_label_index(f.mode), fmt_trim(f.k)))
        })
        .collect()
}

/// A mode row named as the text names it: "mode 3", 1-based as Nastran numbers modes.
pub fn mode_label_index(row: usize) -> String {
    format!("mode {}", row + 1)
}

/// k inside a window, to a relative 1e-9.
fn inside_window(k: f64, (lo, hi): Window) -> bool {
    k >= lo * (1.0 - 1e-9) && k <= hi * (1.0 + 1e-9)
}

/// A crossing of a non-Padé analysis inside the window of the row that dominates its root, or
/// at its exact point (within a relative 1e-3): where the fit that found it holds.
fn inside_fit(an: &Analysis, f: &FlutterPoint) -> bool {
    an.windows.get(f.mode).is_some_and(|&w| inside_window(f.k, w)) || an.exact_k.iter().any(|e| (e - f.k).abs() <= 1e-3 * f.k)
}

/// Six significant digits without trailing zeros (2, 0.25, 3.28266).
fn fmt_trim(x: f64) -> String {
    let s = fmt_g(x);
    match s.find(['e', 'E']) {
        None if s.contains('.') => s.trim_end_matches('0').trim_end_matches('.').to_string(),
        _ => s,
    }
}

/// Six significant digits.
fn fmt_g(x: f64) -> String {
    if x != 0.0 && (x.abs() >= 1e6 || x.abs() < 1e-3) { format!("{x:.5e}") } else if x == 0.0 { "0".into() } else { format!("{:.*}", (5 - x.abs().log10().floor() as i64).max(0) as usize, x) }
}

/// Static divergence, for every method: the p-k equation at k = 0 has the root p = 0 exactly when
/// `det(K - q_D Re Q(0))` vanishes, so a real root crosses zero where that determinant, taken
/// over the elastic (structural) rows and columns, changes sign along the sweep. Each change is
/// refined with Brent's method to a relative 1e-9. Rigid rows are left out: their zero
/// stiffness makes the determinant vanish identically.
fn static_divergence(model: &Model, st: &Structure, interp: &Interpolant, sweep: &Sweep, params: &[f64]) -> Result<Vec<DivergencePoint>> {
    let el: Vec<usize> = (0..model.n()).filter(|&i| model.modes[i].kind == ModeKind::Structural && st.omega[i] > 0.0).collect();
    if el.is_empty() {
        return Ok(vec![]);
    }
    let mut q0 = interp.eval(0.0).map(|z| z.re);
    if let Some(ctl) = &st.control {
        // the loop at p = 0 (zero for velocity and acceleration sensors)
        let n = model.n();
        let qc = DVector::from_fn(n, |i, _| C64::new(q0[(i, ctl.surface)], 0.0));
        let lm = ctl.loop_matrix(&qc, ctl.h(C64::new(0.0, 0.0)));
        let mut sq = q0.view_mut((0, 0), (n, n));
        sq += lm.map(|z| z.re);
    }
    let kbar = |s: f64| -> DMatrix<f64> {
        let qd = sweep.condition(s).dynamic_pressure();
        DMatrix::from_fn(el.len(), el.len(), |a, b| st.k[(el[a], el[b])] - qd * q0[(el[a], el[b])])
    };
    // the determinant's sign times the geometric mean of |det| over the stiffness diagonal's: a
    // continuous function with the determinant's zeros that stays finite at any size (the
    // determinant itself of 100 elastic rows overflows)
    let scale: f64 = el.iter().map(|&i| st.k[(i, i)].abs().max(1e-300).ln()).sum();
    let m = el.len() as f64;
    let det = |s: f64| -> f64 {
        let (sign, log) = crate::eigen::sign_log_det(kbar(s));
        if sign == 0.0 { 0.0 } else { sign * ((log - scale) / m).exp() }
    };
    let mut out = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    for &s in params {
        let d = det(s);
        if let Some((sa, da)) = prev {
            if da != 0.0 && d != 0.0 && (da > 0.0) != (d > 0.0) {
                let sr = brent(|x| Ok(det(x)), sa, s, da, d, REFINE_TOL)?;
                let kb = kbar(sr).map(|x| C64::new(x, 0.0));
                let x = schur::null_vector(&kb);
                let mut full = DVector::<C64>::zeros(model.n());
                for (a, &i) in el.iter().enumerate() {
                    full[i] = x[a];
                }
                let c = sweep.condition(sr);
                out.push(DivergencePoint { velocity: c.velocity, density: c.density, dynamic_pressure: c.dynamic_pressure(), mode: dominant_mode(st, &full) });
            }
        }
        prev = Some((s, d));
    }
    Ok(out)
}

/// The root at parameter s best matching a reference root. For the non-Padé quadratic the
/// root is first sought by Newton's method from the prediction (one small bordered solve per
/// step instead of the whole eigenproblem), for the g-method by its continuation from the
/// prediction (Newton's method and the secant on Im g, instead of its sweep in k); it is accepted
/// only when it converges close to the prediction with an eigenvector correlated to the
/// reference's, and otherwise the method's roots with the prediction as their hint decide (the
/// full eigenproblem; p-k's iteration from it; the g-method's continuation completed by its
/// sweeps in k).
pub(crate) fn matched_root(st: &Structure, sys: &System, sweep: &Sweep, s: f64, pred: C64, reference: &Root) -> Result<Root> {
    let c = sweep.condition(s);
    if let (System::NonPade { fit }, None) = (sys, &st.control) {
        let quad = System::nonpade_quadratic(st, fit, &c);
        if let Some((p, x)) = newton_root(&quad, pred, &reference.x) {
            let r = Root { p, x };
            let near = (r.p - pred).norm() <= 0.02 * pred.norm() + 1e-6 * st.omega_scale;
            if near && mac(&r.x, &reference.x) >= 0.9 {
                return Ok(r);
            }
        }
    }
    // the g-method: the root continued from the prediction (Newton's method on its eigenpair and
    // the secant method on Im g), on the same terms
    if st.control.is_none() {
        if let Some(r) = sys.method().continued(st, &c, &Root { p: pred, x: reference.x.clone() }) {
            let near = (r.p - pred).norm() <= 0.02 * pred.norm() + 1e-6 * st.omega_scale;
            if near && mac(&r.x, &reference.x) >= 0.9 {
                return Ok(r);
            }
        }
    }
    let hint = vec![Root { p: pred, x: reference.x.clone() }];
    let roots = sys.roots(st, &c, Some(&hint))?;
    roots
        .into_iter()
        .map(|r| (match_score(reference, pred, &r, st.omega_scale), r))
        .max_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal))
        .map(|x| x.1)
        .ok_or_else(|| Error::Numeric(format!("no root found at sweep value {s}")))
}

/// A damping crossing of one root between two sweep values, refined by Brent's method on g to
/// [`REFINE_TOL`], the root at each trial value continued from the nearer end's (`matched_root`
/// from the linear interpolation of the two ends' roots).
pub(crate) fn refine_crossing(st: &Structure, sys: &System, sweep: &Sweep, (sa, ra): (f64, &Root), (sb, rb): (f64, &Root), kind: CrossingKind, branch: usize) -> Result<FlutterPoint> {
    let interp_p = |s: f64| ra.p + (rb.p - ra.p) * ((s - sa) / (sb - sa));
    let (ga, gb) = (damping(ra.p), damping(rb.p));
    let mut last = ra.clone();
    let s = brent(
        |s| {
            let r = matched_root(st, sys, sweep, s, interp_p(s), if s - sa < sb - s { ra } else { rb })?;
            let g = damping(r.p);
            last = r;
            Ok(g)
        },
        sa,
        sb,
        ga,
        gb,
        REFINE_TOL,
    )?;
    let r = matched_root(st, sys, sweep, s, interp_p(s), &last)?;
    let c = sweep.condition(s);
    Ok(FlutterPoint {
        velocity: c.velocity,
        density: c.density,
        dynamic_pressure: c.dynamic_pressure(),
        frequency: r.p.im,
        k: r.p.im * st.reference_length / c.velocity,
        mode: dominant_mode(st, &r.x),
        kind,
        branch,
        p: r.p,
        rigid_dominated: st.rigid_dominated(&r.x),
        shape: mode_shape(st, &r.x),
    })
}

fn crossings(st: &Structure, sys: &System, sweep: &Sweep, params: &[f64], branches: &[Branch]) -> Result<(Vec<FlutterPoint>, Vec<DivergencePoint>)> {
    let mut flutter = Vec::new();
    let mut divergence = Vec::new();
    for (bi, br) in branches.iter().enumerate() {
        for j in 0..br.roots.len().saturating_sub(1) {
            let (ra, rb) = (&br.roots[j], &br.roots[j + 1]);
            let (sa, sb) = (params[br.start + j], params[br.start + j + 1]);
            let interp_p = |s: f64| ra.p + (rb.p - ra.p) * ((s - sa) / (sb - sa));
            let oscill = !real_root(ra.p, st.omega_scale) && !real_root(rb.p, st.omega_scale);
            if oscill {
                let (ga, gb) = (damping(ra.p), damping(rb.p));
                let kind = match crossing_kind(ga, gb) {
                    Some(k) => k,
                    None => continue,
                };
                // a root neutral to round-off at the first point of its branch was not unstable
                // there: a sweep from zero dynamic pressure starts every undamped root at g = 0,
                // and the air's damping after it is no recovery
                if kind == CrossingKind::Recovery && j == 0 && ga.abs() < UNLOADED_G {
                    continue;
                }
                flutter.push(refine_crossing(st, sys, sweep, (sa, ra), (sb, rb), kind, bi)?);
            } else if ra.p.im.abs() <= 1e-3 * st.omega_scale && rb.p.im.abs() <= 1e-3 * st.omega_scale {
                let (fa, fb) = (ra.p.re, rb.p.re);
                if fa.abs() < UNLOADED_G * st.omega_scale && fb.abs() < UNLOADED_G * st.omega_scale {
                    continue;
                }
                if !(fa < 0.0 && fb >= 0.0) {
                    continue;
                }
                let mut last = ra.clone();
                let s = brent(
                    |s| {
                        let r = matched_root(st, sys, sweep, s, interp_p(s), if s - sa < sb - s { ra } else { rb })?;
                        let f = r.p.re;
                        last = r;
                        Ok(f)
                    },
                    sa,
                    sb,
                    fa,
                    fb,
                    REFINE_TOL,
                )?;
                // a real root of the rigid-body rows crossing zero is a flight-dynamics root,
                // not the structure's divergence (the static determinant leaves those rows out)
                if st.rigid_dominated(&last.x) {
                    continue;
                }
                let c = sweep.condition(s);
                divergence.push(DivergencePoint { velocity: c.velocity, density: c.density, dynamic_pressure: c.dynamic_pressure(), mode: dominant_mode(st, &last.x) });
            }
        }
    }
    let key = |v: f64, q: f64| match sweep.kind {
        SweepKind::Velocity => v,
        SweepKind::DynamicPressure => q,
    };
    flutter.sort_by(|a, b| key(a.velocity, a.dynamic_pressure).partial_cmp(&key(b.velocity, b.dynamic_pressure)).unwrap_or(std::cmp::Ordering::Equal));
    divergence.sort_by(|a, b| key(a.velocity, a.dynamic_pressure).partial_cmp(&key(b.velocity, b.dynamic_pressure)).unwrap_or(std::cmp::Ordering::Equal));
    Ok((flutter, divergence))
}

pub mod kmethod;
