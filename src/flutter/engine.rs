//! The sweep engine: the roots of a system at every sweep point, each root carried from the
//! previous sweep point, or from the previous frame at the same point while a window is
//! dragged, by Newton's method on the n x n bordered system ([`crate::numeric::Newton`]); in a
//! drag of one row's window, by the secular equation of that rank-one change
//! ([`super::rankone`]); and by the full eigenproblem where a continuation is not to be trusted.
//!
//! # When the full eigenproblem runs
//! The non-Padé quadratic in open loop is continued; the other systems (closed loop, Padé,
//! minimum-state: their roots include actuator and lag states the n x n problem does not
//! carry; p-k: its own k iteration per root, [`sweep_points`]) solve every point by their own
//! solve. The engine carries every root of the quadratic, not only the physical ones
//! (Im p > -1e-6 omega_scale, the ones it reports), so that no root can enter the physical
//! half-plane unseen between two full solves.
//!
//! Each root starts from its prediction: along the sweep, quadratic extrapolation over the last
//! three points (linear over two when the third does not pair), the counterparts taken by index
//! where the lists are aligned and paired otherwise, with its eigenvector extrapolated linearly;
//! in a drag, the previous frame's root at the same point moved by what this frame changed at
//! the previous points. From [`REUSE_FROM`] rows a root continued along the sweep starts with
//! chord steps on its own factorization at the previous point ([`Newton::root_reusing`]). A
//! continued point is replaced by the full solve when any of these checks fails:
//! 1. **Convergence**: every carried root converges within [`CONTINUE_STEPS`] Newton steps.
//! 2. **Reach**: each root lands nearer its prediction than [`CONTINUE_REACH`] of the distance
//!    from the prediction to the nearest other root's prediction, or its eigenvector identifies
//!    it ([`identified`]: [`IDENTIFY_MAC`], [`PAIR_MARGIN`]).
//! 3. **Eigenvector**: each root's eigenvector correlates with the one it continues (MAC at
//!    least [`CONTINUE_MAC`]).
//! 4. **Distinct roots**: no two carried roots converge onto one (within 1e-7 of their size).
//!
//! **Watched roots.** A root predicted, and last found, below its watch line
//! `-WATCH_BAND max(|p|, omega_low)` (a tenth of its size below the real axis; omega_low the
//! lowest in-vacuo frequency, for roots smaller than it) is damped too heavily to be near
//! flutter: it is followed to [`WATCH_TOL`] only so that none rises unseen, is never reported,
//! and is checked for convergence and distinctness alone (a watched root continued onto
//! another's place leaves two roots on one, which check 4 refuses). One that converges above
//! its line is taken on to [`CONTINUE_TOL`]. Along the sweep a watched root is solved again only
//! as soon as its speed, times [`WATCH_SKIP_SAFETY`], could bring it to its line (at most
//! [`WATCH_SKIP_MAX`] points later), and carried at its prediction in between.
//!
//! **Safety interval.** The sweep is cut into equal segments of at most [`SAFETY_INTERVAL`]
//! points, and the first point of each is solved in full whatever the checks say. In a drag
//! (a sweep continued from the previous frame) one point per frame is, in turn (the audit:
//! frame f solves point f modulo the number of points), so that over as many frames as there
//! are points every point has been checked by the full eigenproblem. The segments are
//! independent, and run on several threads on a native build for models of
//! [`PARALLEL_MIN_ROWS`] rows or more; a drag on a smaller model (one thread) is one segment, so
//! that a point whose continuation from the frame fails falls back on the previous point rather
//! than on a full solve.
//!
//! **The rank-one form.** A frame whose fit changed one row alone becomes the base of a drag on
//! that row ([`super::rankone::Base`]); the next frames whose fit differs from the base's in that
//! row alone take their roots from the secular equation at every point the base holds, and the
//! points it refuses are continued from the frame as above (else solved in full). The audit of
//! such a frame checks reported roots of its audit point by Newton's method on the quadratic (at
//! most [`AUDIT_ROOTS`] a frame, the next ones in turn) or, every
//! [`super::rankone::WATCH_EVERY`]-th frame, every root against the full solve, to
//! [`AUDIT_TOL`]; a point that fails takes the full solve's roots and leaves the base.
//!
//! The continued roots equal the full solve's to Newton's tolerance (tests/engine.rs compares
//! the two at every sweep point and over random window perturbations, to 1e-9).

use super::*;
use crate::numeric::{cabs, Factors, Newton};

/// Relative tolerance of the continued roots' Newton iteration (see [`Newton::root`]).
pub const CONTINUE_TOL: f64 = 1e-12;
/// Newton steps a continued root may take.
pub const CONTINUE_STEPS: usize = 8;
/// How far a continued root may land from its prediction, as a fraction of the distance from
/// the prediction to the nearest root it could be taken for.
pub const CONTINUE_REACH: f64 = 0.25;
/// The least MAC between a continued root's eigenvector and the one it continues.
pub const CONTINUE_MAC: f64 = 0.9;
/// Roots predicted below `-WATCH_BAND max(|p|, omega_low)` (a tenth of their size below the real
/// axis, omega_low the lowest in-vacuo frequency) are followed to [`WATCH_TOL`] only.
pub const WATCH_BAND: f64 = 0.1;
/// Relative tolerance of the roots well below the real axis (see [`WATCH_BAND`]): they are
/// followed so that none rises unseen, and are not reported.
pub const WATCH_TOL: f64 = 1e-8;
/// At most this many sweep points between two where the full eigenproblem runs regardless of
/// the checks.
pub const SAFETY_INTERVAL: usize = 16;

/// The roots of one segment of the sweep (every carried root at each of its points) and what
/// the engine did there.
type Segment = (Vec<Vec<Root>>, EngineStats);

static DEFAULT_THREADS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// The threads of every engine made after this call (0: one per core); the command line's
/// `--threads` (one per process is right when a scheduler such as GNU parallel already runs
/// one process per core).
pub fn set_default_threads(n: usize) {
    DEFAULT_THREADS.store(n, std::sync::atomic::Ordering::Relaxed);
}

/// Models with fewer rows than this sweep on one thread (a segment costs less than starting one).
pub const PARALLEL_MIN_ROWS: usize = 16;

/// What the last sweep did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct EngineStats {
    /// Sweep points solved by the full eigenproblem.
    pub full: usize,
    /// Points continued from the previous sweep point.
    pub continued: usize,
    /// Points continued from the previous frame at the same sweep point.
    pub from_frame: usize,
    /// Points of a drag continued by the rank-one form ([`super::rankone`]).
    pub rank_one: usize,
}

/// The audit of a rank-one frame: every continued root lies within this (relative to its size,
/// or to 1e-3 of the frequency scale near zero) of a root of the full solve.
pub const AUDIT_TOL: f64 = 1e-9;

/// The audit of a rank-one frame that is not a full solve's checks at most this many reported
/// roots by Newton's method, each frame the next ones in turn.
pub const AUDIT_ROOTS: usize = 16;

/// The rows (of the first n) in which two fits' C0, C1 or C2 differ in the first n columns.
fn changed_rows(a: &[DMatrix<C64>; 3], fit: &NonPadeFit, n: usize) -> Vec<usize> {
    let b = [&fit.c0, &fit.c1, &fit.c2];
    if a.iter().zip(b).any(|(x, y)| x.shape() != y.shape()) {
        return (0..n).collect();
    }
    (0..n).filter(|&i| a.iter().zip(b).any(|(x, y)| (0..n).any(|j| x[(i, j)] != y[(i, j)]))).collect()
}

/// Every root of a quadratic by the full eigenproblem with its eigenvector, in the order of
/// `like` when the two pair up.
fn full_roots(quad: &Quadratic, like: &[Root], scale: f64) -> Result<Vec<Root>> {
    let ps = quad.eigenvalues()?;
    let mut roots: Vec<Root> = ps.into_iter().filter(|p| p.re.is_finite() && p.im.is_finite()).map(|p| Root { p, x: quad.eigenvector(p) }).collect();
    if let Some(order) = pairing(like, &roots, scale) {
        let mut taken: Vec<Option<Root>> = roots.into_iter().map(Some).collect();
        roots = order.into_iter().filter_map(|i| taken[i].take()).collect();
    }
    Ok(roots)
}

/// The sweep engine: its Newton workspace and the roots of its last sweep (for the next frame).
#[derive(Debug, Clone, Default)]
pub struct Engine {
    newton: Option<Newton>,
    last: Vec<Vec<Root>>,
    last_params: Vec<f64>,
    /// Continuation off: every point is solved in full (the reference of the tests).
    pub full_only: bool,
    /// Frames continued so far (the audit point of the next one is this modulo the points).
    frames: usize,
    /// Threads for the sweep's segments on a native build (0: one per core); models under
    /// [`PARALLEL_MIN_ROWS`] rows and the wasm build use one.
    pub threads: usize,
    /// What the last sweep did.
    pub stats: EngineStats,
    /// The last sweep's fit (C0, C1, C2), to tell which rows the next one changed.
    last_fit: Option<[DMatrix<C64>; 3]>,
    /// The base of a drag on one row ([`super::rankone`]), made from a frame that changed that
    /// row alone.
    base: Option<super::rankone::Base>,
    /// The static divergence of the last sweep, by (sweep parameters, Mach, spline).
    divergence: Option<(DivergenceKey, Vec<DivergencePoint>)>,
}

/// What the static divergence of a sweep depends on besides the data and the structure (an
/// engine is reset when those change): the sweep's parameters, the block's Mach and the spline.
pub type DivergenceKey = (Vec<f64>, f64, Spline);

impl Engine {
    /// An engine with an empty workspace (sized at the first sweep).
    pub fn new() -> Engine {
        Engine { threads: DEFAULT_THREADS.load(std::sync::atomic::Ordering::Relaxed), ..Engine::default() }
    }

    /// Forget the last sweep, so that the next one does not continue from it (the structure,
    /// the loop or the data changed).
    pub fn reset(&mut self) {
        self.last.clear();
        self.last_params.clear();
        self.last_fit = None;
        self.base = None;
        self.divergence = None;
    }

    /// The static divergence kept for `key` (see [`Engine::keep_divergence`]).
    pub fn divergence(&self, key: &DivergenceKey) -> Option<Vec<DivergencePoint>> {
        self.divergence.as_ref().filter(|(k, _)| k == key).map(|(_, d)| d.clone())
    }

    /// Keep the static divergence of a sweep for the next one with the same key (a drag).
    pub fn keep_divergence(&mut self, key: DivergenceKey, d: Vec<DivergencePoint>) {
        self.divergence = Some((key, d));
    }

    /// The physical roots (Im p > -1e-6 omega_scale) with their eigenvectors at every sweep
    /// parameter in `params`.
    pub fn sweep(&mut self, st: &Structure, sys: &System, sweep: &Sweep, params: &[f64]) -> Result<Vec<Vec<Root>>> {
        let fit = match (sys, &st.control, self.full_only) {
            (System::NonPade { fit }, None, false) => fit,
            _ => {
                self.reset();
                self.stats = EngineStats { full: params.len(), ..Default::default() };
                return sweep_points(st, sys, sweep, params);
            }
        };
        let n = st.m.nrows();
        let frame = if self.last_params == params && self.last.len() == params.len() { std::mem::take(&mut self.last) } else { vec![] };
        // the rows this sweep's fit changed since the last (None: no last fit to compare)
        let changed = self.last_fit.as_ref().map(|f| changed_rows(f, fit, n));
        self.last_fit = Some([fit.c0.clone(), fit.c1.clone(), fit.c2.clone()]);
        if !frame.is_empty() {
            if let Some(out) = self.rank_one(st, fit, sweep, params, &frame) {
                return Ok(out);
            }
        }
        let out = self.continued(st, fit, sweep, params, frame)?;
        // a frame that moved one row's fit: the base of the drag's next frames
        match changed.as_deref() {
            Some(&[row]) if !self.last.is_empty() && !self.base.as_ref().is_some_and(|b| b.row == row && b.params == params && b.serves(fit)) => {
                self.base = Some(super::rankone::Base::new(st, fit, sweep, params, &self.last, row));
            }
            Some(&[_]) => {}
            _ => self.base = None,
        }
        Ok(out)
    }

    /// A drag's frame by the rank-one form ([`super::rankone`]) from the engine's base, when the
    /// fit changed the base's row alone; points the form refuses are continued from the frame
    /// as in [`Engine::continued`] (else solved in full), and one point per frame (the audit) is
    /// checked by Newton's method on the quadratic, or every `WATCH_EVERY`-th frame by the full
    /// solve: a root that differs by more than [`AUDIT_TOL`] drops that point from the base. None
    /// when there is no base for this fit.
    fn rank_one(&mut self, st: &Structure, fit: &NonPadeFit, sweep: &Sweep, params: &[f64], frame: &[Vec<Root>]) -> Option<Vec<Vec<Root>>> {
        let base = self.base.as_mut().filter(|b| b.params == params && b.serves(fit))?;
        let n = st.m.nrows();
        let tol = 1e-6 * st.omega_scale;
        let got = base.sweep(st, fit, sweep);
        let audit = self.frames % params.len().max(1);
        let audits = self.frames;
        self.frames += 1;
        let mut newton = self.newton.take().filter(|w| w.size() == n).unwrap_or_else(|| Newton::new(n));
        let points = rank_one_points(&mut newton, base, st, fit, sweep, params, frame, got, (audit, audits));
        self.newton = Some(newton);
        let (carried, stats) = points?;
        let out = carried.iter().map(|pt| pt.iter().filter(|r| r.p.im > -tol).cloned().collect()).collect();
        self.last = carried;
        self.last_params = params.to_vec();
        self.stats = stats;
        Some(out)
    }

    /// The sweep continued along the sweep, or from the frame when there is one (see the
    /// module's notes).
    fn continued(&mut self, st: &Structure, fit: &NonPadeFit, sweep: &Sweep, params: &[f64], frame: Vec<Vec<Root>>) -> Result<Vec<Vec<Root>>> {
        let tol = 1e-6 * st.omega_scale;
        let n = st.m.nrows();
        // segments of SAFETY_INTERVAL points, each starting with a full solve, are independent
        // of each other: on a native build with several cores and a model large enough to pay
        // for a thread they run in parallel (the result does not depend on the split)
        // equal segments of at most SAFETY_INTERVAL points (so that threads share them evenly)
        // (a drag's segments start from the frame, not with a full solve: below
        // PARALLEL_MIN_ROWS rows, where no thread takes a segment, the drag is one segment, so
        // that only the sweep's first point has no previous point to fall back on)
        let nseg = if !frame.is_empty() && n < PARALLEL_MIN_ROWS { 1 } else { params.len().div_ceil(SAFETY_INTERVAL).max(1) };
        let len = params.len().div_ceil(nseg).max(1);
        let segs: Vec<(usize, usize)> = (0..params.len()).step_by(len).map(|a| (a, (a + len).min(params.len()))).collect();
        let threads = if cfg!(target_arch = "wasm32") || n < PARALLEL_MIN_ROWS { 1 } else { self.threads_available() }.min(segs.len()).max(1);
        // in a drag, one sweep point per frame, in turn, is solved in full (the audit)
        let audit = if frame.is_empty() { None } else { Some(self.frames % params.len().max(1)) };
        if !frame.is_empty() {
            self.frames += 1;
        }
        let run = |newton: &mut Newton, (a, b): (usize, usize)| segment(newton, st, fit, sweep, &params[a..b], frame.get(a..b).unwrap_or(&[]), audit.filter(|g| (a..b).contains(g)).map(|g| g - a));
        let mut results: Vec<Option<Result<Segment>>> = (0..segs.len()).map(|_| None).collect();
        if threads == 1 {
            let mut newton = self.newton.take().filter(|w| w.size() == n).unwrap_or_else(|| Newton::new(n));
            for (r, &sg) in results.iter_mut().zip(&segs) {
                *r = Some(run(&mut newton, sg));
            }
            self.newton = Some(newton);
        } else {
            let parts: Vec<Vec<(usize, Result<Segment>)>> = std::thread::scope(|sc| {
                let handles: Vec<_> = (0..threads)
                    .map(|t| {
                        let segs = &segs;
                        let run = &run;
                        sc.spawn(move || {
                            let mut newton = Newton::new(n);
                            (t..segs.len()).step_by(threads).map(|i| (i, run(&mut newton, segs[i]))).collect::<Vec<_>>()
                        })
                    })
                    .collect();
                handles.into_iter().map(|h| h.join().unwrap_or_else(|_| vec![])).collect()
            });
            for (i, r) in parts.into_iter().flatten() {
                results[i] = Some(r);
            }
        }
        let mut carried: Vec<Vec<Root>> = Vec::with_capacity(params.len());
        let mut stats = EngineStats::default();
        for r in results {
            let (pts, st) = r.ok_or_else(|| Error::Numeric("a sweep segment did not finish".into()))??;
            carried.extend(pts);
            stats.full += st.full;
            stats.continued += st.continued;
            stats.from_frame += st.from_frame;
        }
        let out = carried.iter().map(|pt| pt.iter().filter(|r| r.p.im > -tol).cloned().collect()).collect();
        self.last = carried;
        self.last_params = params.to_vec();
        self.stats = stats;
        Ok(out)
    }

    /// The base of the drag, for tests: whether the engine has one.
    pub fn has_base(&self) -> bool {
        self.base.is_some()
    }

    fn threads_available(&self) -> usize {
        if self.threads > 0 { self.threads } else { std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1) }
    }
}

/// The points of a rank-one frame (see [`Engine::rank_one`]): the base's roots where it has them,
/// the audit point `audit` checked (frame number `audits`), the points the form refuses continued
/// from the frame or solved in full; None when a full solve fails.
#[allow(clippy::too_many_arguments)]
fn rank_one_points(newton: &mut Newton, base: &mut super::rankone::Base, st: &Structure, fit: &NonPadeFit, sweep: &Sweep, params: &[f64], frame: &[Vec<Root>], mut got: Vec<Option<Vec<Root>>>, (audit, audits): (usize, usize)) -> Option<(Vec<Vec<Root>>, EngineStats)> {
    let n = st.m.nrows();
    let tol = 1e-6 * st.omega_scale;
    let mut quad = Quadratic { m: DMatrix::zeros(n, n), b: DMatrix::zeros(n, n), k: DMatrix::zeros(n, n) };
    let mut stats = EngineStats::default();
    let mut carried: Vec<Vec<Root>> = Vec::with_capacity(params.len());
    for (j, &s) in params.iter().enumerate() {
        let fr = &frame[j];
        let mine = got[j].take();
        let need_solve = mine.is_none() || j == audit;
        let mut roots = mine.clone();
        if need_solve {
            super::nonpade::quadratic_into(st, fit, &sweep.condition(s), &mut quad);
            let full = |quad: &Quadratic| full_roots(quad, fr, st.omega_scale);
            if let Some(m) = &mine {
                // the audit: every reported root of the rank-one form is a root of the
                // quadratic (Newton's method on it from the root does not move it by more than
                // AUDIT_TOL), and every WATCH_EVERY-th frame the roots are the full solve's
                // (the watched ones, never reported, are followed to WATCH_TOL on those frames)
                let near = |a: C64, b: C64| cabs(a - b) <= AUDIT_TOL * (cabs(b) + 1e-3 * st.omega_scale);
                let agree = if audits % super::rankone::WATCH_EVERY == 0 {
                    let f = full(&quad).ok()?;
                    stats.full += 1;
                    let ok = m.len() == f.len() && m.iter().filter(|r| r.p.im > -tol).all(|r| f.iter().any(|q| near(q.p, r.p)));
                    if !ok {
                        roots = Some(f);
                    }
                    ok
                } else {
                    // (at most AUDIT_ROOTS of them a frame, in turn: Newton factors the
                    // n x n quadratic for each root, O(n^3), where the frame costs O(n^2) a
                    // point)
                    newton.load(&quad);
                    let reported: Vec<&Root> = m.iter().filter(|r| r.p.im > -tol).collect();
                    let turns = reported.len().div_ceil(AUDIT_ROOTS).max(1);
                    let turn = (audits / super::rankone::WATCH_EVERY) % turns;
                    let ok = reported.iter().skip(turn).step_by(turns).all(|r| newton.root_loaded(r.p, &r.x, CONTINUE_TOL, CONTINUE_STEPS).is_some_and(|(p, _, _)| near(p, r.p)));
                    if !ok {
                        let f = full(&quad).ok()?;
                        stats.full += 1;
                        roots = Some(f);
                    }
                    ok
                };
                if !agree {
                    base.drop_point(j);
                }
            } else {
                // refused by the form: continued from the frame, else the full solve
                let preds: Vec<C64> = fr.iter().map(|r| r.p).collect();
                roots = Some(match continue_roots(newton, &quad, &preds, None, fr, (st.omega_scale, watch_floor(st)), None) {
                    Some(r) => {
                        stats.from_frame += 1;
                        r
                    }
                    None => {
                        stats.full += 1;
                        let f = full(&quad).ok()?;
                        f
                    }
                });
                // (the base's point goes on from these roots when they are its count)
                if let Some(r) = &roots {
                    base.resume(j, r);
                }
            }
        } else {
            stats.rank_one += 1;
        }
        carried.push(roots.unwrap_or_default());
    }
    Some((carried, stats))
}

/// The threads of a computation over a model of `n` rows outside an engine (p-k's roots): one on
/// the wasm build and below [`PARALLEL_MIN_ROWS`] rows, else [`set_default_threads`]'s number or
/// one per core.
pub(crate) fn worker_threads(n: usize) -> usize {
    if cfg!(target_arch = "wasm32") || n < PARALLEL_MIN_ROWS {
        return 1;
    }
    match DEFAULT_THREADS.load(std::sync::atomic::Ordering::Relaxed) {
        0 => std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
        t => t,
    }
}

/// One segment of the sweep: a full solve at its first point (in the order of the previous
/// frame's roots there, when they pair up), then continuation (see the module's checks).
fn segment(newton: &mut Newton, st: &Structure, fit: &NonPadeFit, sweep: &Sweep, params: &[f64], frame: &[Vec<Root>], audit: Option<usize>) -> Result<Segment> {
    let mut stats = EngineStats::default();
    let mut carried: Vec<Vec<Root>> = Vec::with_capacity(params.len());
    // the list at j - 1 is in the previous frame's order at j - 1 (index-aligned with it: continued
    // from it, or from or paired with a list that was)
    let mut framed = false;
    let mut framed_before = false;
    // the last continuation tried from the frame failed its checks
    let mut frame_failed = false;
    // the workspace of the segment: the quadratic of the point, the continuations' starts
    let n = st.m.nrows();
    let mut quad = Quadratic { m: DMatrix::zeros(n, n), b: DMatrix::zeros(n, n), k: DMatrix::zeros(n, n) };
    let mut start_buf: Vec<DVector<C64>> = Vec::new();
    let mut preds: Vec<C64> = Vec::new();
    // each carried root's last factorization, index-aligned with the list at j - 1 when that list
    // was continued along the sweep (else empty)
    let mut along = Along::default();
    let scales = (st.omega_scale, watch_floor(st));
    // aligned[j]: the list at j continues the list at j - 1 root by root (continued along the
    // sweep from it, or a full solve paired with it)
    let mut aligned: Vec<bool> = Vec::with_capacity(params.len());
    for (j, &s) in params.iter().enumerate() {
        let c = sweep.condition(s);
        super::nonpade::quadratic_into(st, fit, &c, &mut quad);
        let mut got = None;
        let was_framed2 = framed_before;
        let was_framed = std::mem::replace(&mut framed, false);
        framed_before = was_framed;
        // without a previous frame the segment starts with a full solve; in a drag one point
        // per frame is (the audit point), the others are continued
        let full_here = if frame.is_empty() { j == 0 } else { audit == Some(j) };
        if !full_here {
            let fr = frame.get(j);
            // the previous frame's root here, moved by what this frame changed at the previous
            // point (the lists are kept in one order along the sweep)
            let shift = fr.is_some_and(|fr| j > 0 && was_framed && carried[j - 1].len() == fr.len() && frame[j - 1].len() == fr.len());
            let shift2 = shift && j > 1 && was_framed2 && carried[j - 2].len() == frame[j].len() && frame[j - 2].len() == frame[j].len();
            // the frame first when its prediction is moved by this frame's change (or at the
            // segment's start); once the lists are out of the frame's order (the count of finite
            // roots changed, or a full solve could not pair them), the previous point first,
            // whose extrapolation along the sweep then predicts better than the unmoved frame
            let frame_first = (j == 0 || shift) && !frame_failed;
            for attempt in 0..2 {
                if got.is_some() {
                    break;
                }
                if (attempt == 0) == frame_first {
                    let Some(fr) = fr else { continue };
                    got = from_frame(newton, &quad, st, frame, &carried, fr, j, shift, shift2, &mut preds, &mut start_buf);
                    if got.is_some() {
                        along.clear();
                        stats.from_frame += 1;
                        framed = true;
                    }
                    frame_failed = got.is_none();
                } else if j > 0 {
                    let prev = &carried[j - 1];
                    let before = |k: usize| (j > k).then(|| Back { roots: &carried[j - 1 - k], aligned: aligned[j - k] });
                    let preds = predictions(prev, before(1), before(2));
                    let starts = vector_predictions(prev, before(1), &mut start_buf);
                    got = continue_roots(newton, &quad, &preds, starts.then(|| &start_buf[..prev.len()]), prev, scales, Some((&mut along, j)));
                    if got.is_none() {
                        along.clear();
                    }
                    if got.is_some() {
                        stats.continued += 1;
                        // (continued root by root from a list in the frame's order: still in it)
                        framed = was_framed;
                    }
                }
            }
        }
        let continued = got.is_some() && !framed;
        let roots = match got {
            Some(r) => {
                aligned.push(continued);
                r
            }
            None => {
                stats.full += 1;
                along.clear();
                let ps = quad.eigenvalues()?;
                // (every finite root: see the module's check 5)
                let mut roots: Vec<Root> = ps.into_iter().filter(|p| p.re.is_finite() && p.im.is_finite()).map(|p| Root { p, x: quad.eigenvector(p) }).collect();
                // in the order of the previous point's list (or at the segment's start, of the
                // previous frame's), when the roots pair up
                let before = if j > 0 { carried.last() } else { frame.first() };
                let order = before.and_then(|prev| pairing(prev, &roots, st.omega_scale));
                aligned.push(j > 0 && order.is_some());
                if let Some(order) = order {
                    let mut taken: Vec<Option<Root>> = roots.into_iter().map(Some).collect();
                    roots = order.into_iter().filter_map(|i| taken[i].take()).collect();
                    // the list is now in the previous frame's order when the one it was paired
                    // with was (at the segment's start, the frame's own)
                    framed = j == 0 || was_framed;
                }
                roots
            }
        };
        carried.push(roots);
    }
    Ok((carried, stats))
}

/// The roots at point `j` continued from the previous frame's list `fr` there: predictions and
/// starting eigenvectors moved by what this frame changed at the previous points (`shift`: at
/// j - 1, `shift2`: at j - 2 too, quadratic extrapolation of the change), into the segment's
/// buffers.
#[allow(clippy::too_many_arguments)]
fn from_frame(newton: &mut Newton, quad: &Quadratic, st: &Structure, frame: &[Vec<Root>], carried: &[Vec<Root>], fr: &[Root], j: usize, shift: bool, shift2: bool, preds: &mut Vec<C64>, start_buf: &mut Vec<DVector<C64>>) -> Option<Vec<Root>> {
    preds.clear();
    preds.extend(fr.iter().enumerate().map(|(i, r)| {
        if shift2 {
            r.p + (carried[j - 1][i].p - frame[j - 1][i].p) * 2.0 - (carried[j - 2][i].p - frame[j - 2][i].p)
        } else if shift {
            r.p + carried[j - 1][i].p - frame[j - 1][i].p
        } else {
            r.p
        }
    }));
    // the eigenvectors moved the same way, carried over in this point's phase (into
    // the segment's buffers)
    if shift {
        // (sized to each reference root's eigenvector below)
        while start_buf.len() < fr.len() {
            start_buf.push(DVector::zeros(0));
        }
        for (i, (r, x)) in fr.iter().zip(start_buf.iter_mut()).enumerate() {
            // (the difference at a neighbour and its phase factor to this point;
            // summed in place, in the order of the vector expression
            // r.x + 2 moved(j - 1) - moved(j - 2))
            let phase = |k: usize| {
                let c = frame[k][i].x.dotc(&r.x);
                if cabs(c) > 0.0 { c / cabs(c) } else { C64::new(1.0, 0.0) }
            };
            if x.len() != r.x.len() {
                *x = DVector::zeros(r.x.len());
            }
            x.copy_from(&r.x);
            let (a1, b1, f1) = (&frame[j - 1][i].x, &carried[j - 1][i].x, phase(j - 1));
            if shift2 {
                let (a2, b2, f2) = (&frame[j - 2][i].x, &carried[j - 2][i].x, phase(j - 2));
                for t in 0..x.len() {
                    x[t] = (x[t] + (b1[t] - a1[t]) * f1 * C64::new(2.0, 0.0)) - (b2[t] - a2[t]) * f2;
                }
            } else {
                for t in 0..x.len() {
                    x[t] += (b1[t] - a1[t]) * f1;
                }
            }
            let nx = x.norm();
            if nx > 0.0 {
                x.iter_mut().for_each(|e| *e /= C64::new(nx, 0.0));
            } else {
                x.copy_from(&r.x);
            }
        }
    }
    continue_roots(newton, quad, preds, shift.then(|| &start_buf[..fr.len()]), fr, (st.omega_scale, watch_floor(st)), None)
}

/// Continue every reference root from its prediction; None when any check fails (see the
/// module's list).
fn continue_roots(newton: &mut Newton, quad: &Quadratic, preds: &[C64], starts: Option<&[DVector<C64>]>, refs: &[Root], (scale, floor): (f64, f64), mut along: Option<(&mut Along, usize)>) -> Option<Vec<Root>> {
    // the line below which a root is watched: a tenth of its size (of the lowest in-vacuo
    // frequency, for roots smaller than that) below the real axis
    let line = |p: C64| -WATCH_BAND * if cabs(p) > floor { cabs(p) } else { floor };
    let mut out: Vec<Root> = Vec::with_capacity(refs.len());
    newton.load(quad);
    if let Some((a, _)) = along.as_mut() {
        a.fit(refs.len());
    }
    for (i, (pred, r)) in preds.iter().zip(refs).enumerate() {
        let watched = pred.im < line(*pred) && r.p.im < line(r.p);
        // a watched root not due for its next solve is carried at its prediction
        if let Some((a, j)) = along.as_ref() {
            if watched && a.next[i] > *j {
                out.push(Root { p: *pred, x: r.x.clone() });
                continue;
            }
        }
        let start = starts.map_or(&r.x, |s| &s[i]);
        let tol = if watched { WATCH_TOL } else { CONTINUE_TOL };
        let got = match along.as_mut() {
            Some((a, _)) if refs[0].x.len() >= REUSE_FROM => {
                newton.swap_factors(&mut a.facs[i]);
                let got = newton.root_reusing(*pred, start, tol, CONTINUE_STEPS);
                newton.swap_factors(&mut a.facs[i]);
                got
            }
            _ => newton.root_loaded(*pred, start, tol, CONTINUE_STEPS),
        };
        let (mut p, mut x, _) = got?;
        // a watched root that converged above the line is taken on to full tolerance
        if watched && p.im >= line(p) {
            (p, x, _) = newton.root_loaded(p, &x, CONTINUE_TOL, CONTINUE_STEPS)?;
        }
        // nearer the prediction than a quarter of the way to any other root's prediction (every
        // root is carried)
        let others = preds.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, q)| cabs(q - pred)).fold(f64::INFINITY, |a, b| if b < a { b } else { a });
        let own = mac(&x, &r.x);
        // (a watched root is never reported: where it is matters, not which root it continues, and
        // every root is carried, so a root continued onto another's place leaves two roots on one,
        // which the check below refuses)
        if !watched && (own < CONTINUE_MAC || (cabs(p - pred) > CONTINUE_REACH * others && !identified(p, &x, own, i, preds, refs))) {
            return None;
        }
        let near = 1e-7 * (cabs(p) + 1e-3 * scale);
        if out.iter().any(|o| cabs(o.p - p) <= near) {
            return None;
        }
        if let Some((a, j)) = along.as_mut() {
            a.solved(i, *j, p, line(p));
        }
        out.push(Root { p, x });
    }
    Some(out)
}

/// From this order up a root continued along the sweep starts with chord steps on its
/// factorization at the previous point ([`Newton::root_reusing`]): there a chord step costs a
/// fraction of a factorization (about 12 / n of it); below it the chord steps that a changed
/// matrix needs cost more than the factorization they save.
pub const REUSE_FROM: usize = 24;

/// A continued root that landed farther from its prediction than [`CONTINUE_REACH`] allows
/// (roots that move as far in a step as they lie apart: near-repeated modes, heavily damped
/// roots at low frequency) is still root i when its eigenvector tells it from every root whose
/// prediction lies nearer to where it landed: its MAC with its own reference at least
/// [`IDENTIFY_MAC`], and above its MAC with each of those roots' references by
/// [`PAIR_MARGIN`].
fn identified(p: C64, x: &DVector<C64>, own: f64, i: usize, preds: &[C64], refs: &[Root]) -> bool {
    let mine = cabs(p - preds[i]);
    own >= IDENTIFY_MAC && preds.iter().zip(refs).enumerate().all(|(k, (q, rk))| k == i || cabs(p - q) > mine || mac(x, &rk.x) <= own - PAIR_MARGIN)
}

/// The least MAC of a continued root identified by its eigenvector ([`identified`]).
pub const IDENTIFY_MAC: f64 = 0.99;

/// The lowest in-vacuo frequency of the structure (the frequency scale of the watch line, see
/// [`WATCH_BAND`]), or the largest when no row has one.
fn watch_floor(st: &Structure) -> f64 {
    let lowest = st.omega.iter().copied().filter(|&w| w > 1e-6 * st.omega_scale).fold(f64::INFINITY, f64::min);
    if lowest.is_finite() { lowest } else { st.omega_scale }
}

/// A watched root (below the band, see [`WATCH_BAND`]) is solved again after at most this many
/// sweep points.
pub const WATCH_SKIP_MAX: usize = 8;
/// A watched root is solved again before it could, at this many times the speed it moved at
/// since its last solve, reach the band.
pub const WATCH_SKIP_SAFETY: f64 = 4.0;

/// What the continuation along the sweep keeps of each carried root (index-aligned with the
/// list at the previous point, while that list was continued along the sweep): its last
/// factorization, where and when it was last solved, and the point of its next solve (a
/// watched root moving slowly far below the band is carried at its prediction in between).
#[derive(Debug, Default)]
struct Along {
    facs: Vec<Factors>,
    last: Vec<Option<(usize, C64)>>,
    next: Vec<usize>,
}

impl Along {
    fn clear(&mut self) {
        self.facs.clear();
        self.last.clear();
        self.next.clear();
    }

    fn fit(&mut self, n: usize) {
        self.facs.resize_with(n, Factors::new);
        self.last.resize(n, None);
        self.next.resize(n, 0);
    }

    /// Root i was solved at point j: its next solve, at least the next point, and for a root
    /// below the band (`watch`) as many points later as it takes, at [`WATCH_SKIP_SAFETY`] times
    /// its speed since its last solve, to reach the band (at most [`WATCH_SKIP_MAX`]).
    fn solved(&mut self, i: usize, j: usize, p: C64, watch: f64) {
        let mut next = j + 1;
        if let Some((j0, p0)) = self.last[i] {
            let speed = cabs(p - p0) / (j - j0).max(1) as f64;
            let depth = watch - p.im;
            if depth > 0.0 && j > j0 {
                let m = if speed > 0.0 { (depth / (WATCH_SKIP_SAFETY * speed)).floor() } else { WATCH_SKIP_MAX as f64 };
                next = j + (m as usize).clamp(1, WATCH_SKIP_MAX);
            }
        }
        self.last[i] = Some((j, p));
        self.next[i] = next;
    }
}

/// For each root of `prev`, the index of its counterpart in `next`: the nearest root, when each
/// has a distinct one nearer than half the distance to the next nearest; else, when roots lie
/// closer together than they move (a cluster of near-repeated modes), the root with the best
/// tracking score (eigenvector correlation less a quarter of the distance over `0.1 |p| + 0.02
/// scale`), with a MAC of at least [`CONTINUE_MAC`] and a score [`PAIR_MARGIN`] above any
/// other's, distinct for every root (None otherwise).
fn pairing(prev: &[Root], next: &[Root], scale: f64) -> Option<Vec<usize>> {
    if prev.len() != next.len() {
        return None;
    }
    nearest_pairing(prev, next).or_else(|| mac_pairing(prev, next, scale))
}

/// A pairing by eigenvector ([`pairing`]) holds only when every root's score with its pair
/// exceeds its score with any other root by this.
pub const PAIR_MARGIN: f64 = 0.5;

fn nearest_pairing(prev: &[Root], next: &[Root]) -> Option<Vec<usize>> {
    let mut used = vec![false; next.len()];
    let mut out = Vec::with_capacity(prev.len());
    for r in prev {
        let (mut d0, mut i0, mut d1) = (f64::INFINITY, usize::MAX, f64::INFINITY);
        for (i, q) in next.iter().enumerate() {
            let d = cabs(q.p - r.p);
            if d < d0 {
                (d1, d0, i0) = (d0, d, i);
            } else if d < d1 {
                d1 = d;
            }
        }
        if i0 == usize::MAX || used[i0] || d0 > 0.5 * d1 {
            return None;
        }
        used[i0] = true;
        out.push(i0);
    }
    Some(out)
}

fn mac_pairing(prev: &[Root], next: &[Root], scale: f64) -> Option<Vec<usize>> {
    let mut used = vec![false; next.len()];
    let mut out = Vec::with_capacity(prev.len());
    for r in prev {
        // the tracking's score: MAC less a quarter of the normalized distance
        let (mut s0, mut i0, mut s1) = (f64::NEG_INFINITY, usize::MAX, f64::NEG_INFINITY);
        for (i, q) in next.iter().enumerate() {
            let d = cabs(q.p - r.p) / (0.1 * cabs(r.p) + 0.02 * scale);
            if d >= 8.0 {
                continue;
            }
            let sc = mac(&r.x, &q.x) - 0.25 * d;
            if sc > s0 {
                (s1, s0, i0) = (s0, sc, i);
            } else if sc > s1 {
                s1 = sc;
            }
        }
        if i0 == usize::MAX || used[i0] || mac(&r.x, &next[i0].x) < CONTINUE_MAC || s1 > s0 - PAIR_MARGIN {
            return None;
        }
        used[i0] = true;
        out.push(i0);
    }
    Some(out)
}

/// Predictions at the next point from the last three: quadratic extrapolation of each root of
/// `last` through its counterparts in `before` and `before2` ([`counterparts`]), linear from
/// `before` alone when the earlier ones do not pair, else `last` itself.
fn predictions(last: &[Root], before: Option<Back<'_>>, before2: Option<Back<'_>>) -> Vec<C64> {
    match before.and_then(|b| counterparts(last, b).map(|o| (b.roots, o))) {
        Some((b, order)) => match before2.and_then(|c| counterparts(b, c).map(|o2| (c.roots, o2))) {
            Some((c, order2)) => last.iter().zip(order).map(|(r, i)| r.p * 3.0 - b[i].p * 3.0 + c[order2[i]].p).collect(),
            None => last.iter().zip(order).map(|(r, i)| r.p * 2.0 - b[i].p).collect(),
        },
        None => last.iter().map(|r| r.p).collect(),
    }
}

/// A list of roots at an earlier sweep point, and whether the list after it continues it root by
/// root (index-aligned: then no pairing is needed to extrapolate).
#[derive(Clone, Copy)]
struct Back<'a> {
    roots: &'a [Root],
    aligned: bool,
}

/// For each root of `last`, the index of its counterpart in `before`: the same index when the
/// lists are aligned, else [`pairing`]'s.
fn counterparts(last: &[Root], before: Back<'_>) -> Option<Vec<usize>> {
    if before.aligned && before.roots.len() == last.len() { Some((0..last.len()).collect()) } else { nearest_pairing(last, before.roots) }
}

/// Starting eigenvectors at the next point: each root's of `last` extrapolated linearly from its
/// counterpart in `before` ([`counterparts`]), in `last`'s phase, into `buf`; false (nothing
/// written) when the roots do not pair.
fn vector_predictions(last: &[Root], before: Option<Back<'_>>, buf: &mut Vec<DVector<C64>>) -> bool {
    let Some((b, order)) = before.and_then(|b| counterparts(last, b).map(|o| (b.roots, o))) else { return false };
    while buf.len() < last.len() {
        buf.push(DVector::zeros(0));
    }
    for ((r, i), x) in last.iter().zip(order).zip(buf.iter_mut()) {
        let old = &b[i].x;
        if x.len() != r.x.len() {
            *x = DVector::zeros(r.x.len());
        }
        let c = old.dotc(&r.x);
        let f = if cabs(c) > 0.0 { c / cabs(c) } else { C64::new(1.0, 0.0) };
        for t in 0..x.len() {
            x[t] = r.x[t] * 2.0 - old[t] * f;
        }
        let nx = x.norm();
        if nx > 0.0 && nx.is_finite() {
            x.iter_mut().for_each(|e| *e /= C64::new(nx, 0.0));
        } else {
            x.copy_from(&r.x);
        }
    }
    true
}

/// Every point by the system's own solve (p-k continues each root from the previous point: an
/// elastic root from its p extrapolated over the last two points, a root of rows without an
/// in-vacuo frequency with its reduced frequency held).
pub(crate) fn sweep_points(st: &Structure, sys: &System, sweep: &Sweep, params: &[f64]) -> Result<Vec<Vec<Root>>> {
    let mut points: Vec<Vec<Root>> = Vec::with_capacity(params.len());
    // p-k: each root's last factorization, from one sweep point to the next
    let mut facs: Vec<Factors> = Vec::new();
    for (j, &s) in params.iter().enumerate() {
        let hint = match (points.last(), sys) {
            // p-k: an aerodynamically dominated (rigid-body) root keeps its reduced frequency
            // from one velocity to the next (p b / V nearly constant), an elastic root its p
            (Some(last), System::PK(_)) => {
                let ratio = sweep.condition(s).velocity / sweep.condition(params[j - 1]).velocity;
                // an elastic root continued along the sweep: extrapolated linearly in the swept
                // parameter (velocity or dynamic pressure) from the last two points (the roots
                // keep their order from point to point)
                let trend = (j >= 2)
                    .then(|| (&points[j - 2], (s - params[j - 1]) / (params[j - 1] - params[j - 2])))
                    .filter(|(before, slope)| before.len() == last.len() && slope.is_finite() && *slope != 0.0);
                Some(
                    last.iter()
                        .enumerate()
                        .map(|(i, r)| Root {
                            p: match trend {
                                _ if st.zero_frequency_dominated(&r.x) => r.p * ratio,
                                Some((before, slope)) => r.p + (r.p - before[i].p) * slope,
                                None => r.p,
                            },
                            x: r.x.clone(),
                        })
                        .collect::<Vec<_>>(),
                )
            }
            (Some(last), _) => Some(last.clone()),
            (None, _) => None,
        };
        points.push(match sys {
            System::PK(pk) => pk.roots_carrying(st, &sweep.condition(s), hint.as_deref(), &mut facs)?,
            _ => sys.roots(st, &sweep.condition(s), hint.as_deref())?,
        });
    }
    Ok(points)
}
