//! p-k on the interpolated table (Nastran's PK form): the equation at a reduced frequency, the
//! starting roots and the k iteration of each root.

use super::*;
use crate::numeric::Factors;

/// How far (relative to |p|) a Newton step of p-k may move the root from its start and still be
/// accepted (with MAC >= 0.9 against the start's eigenvector); farther, the full eigenproblem
/// picks the nearest root.
pub const PK_NEWTON_REACH: f64 = 0.02;

/// A Newton step of p-k that moved an elastic root (oscillatory, dominated by a row with an
/// in-vacuo frequency) farther than [`PK_NEWTON_REACH`] is still accepted when its
/// eigenvector's MAC with the start's is at least this and it moved at most
/// [`PK_IDENTIFY_REACH`] of |p|: the eigenvector identifies the root (at the first sweep point
/// the air moves the in-vacuo starts by more than 2 %, and the full eigenproblem at order 2n for
/// every such start would be 60 % of a 100-mode sweep).
pub const PK_IDENTIFY_MAC: f64 = 0.99;
/// See [`PK_IDENTIFY_MAC`].
pub const PK_IDENTIFY_REACH: f64 = 0.25;

/// p-k on the interpolated table.
pub struct PkSystem {
    /// Interpolant of the table.
    pub interp: std::sync::Arc<Interpolant>,
    /// Smallest positive tabular k (floor of k in Q^I / k).
    pub kfloor: f64,
    /// Roots of the last sweep that did not settle (filled by [`FlutterSystem::open_roots`],
    /// named by their tracked root and moved into [`Analysis::notes`] by the sweep).
    pub unsettled: std::sync::Mutex<Vec<PkNote>>,
}

/// A p-k root that did not settle at one condition: where, its root (the kept iterate, or its
/// start when none was kept), and what happened, the text following the root's name.
#[derive(Debug, Clone)]
pub struct PkNote {
    /// The condition's velocity.
    pub velocity: f64,
    /// The condition's dynamic pressure.
    pub dynamic_pressure: f64,
    /// The root.
    pub p: C64,
    /// What happened ("did not settle in ...").
    pub text: String,
}

impl Clone for PkSystem {
    fn clone(&self) -> PkSystem {
        let unsettled = self.unsettled.lock().map(|v| v.clone()).unwrap_or_default();
        PkSystem { interp: self.interp.clone(), kfloor: self.kfloor, unsettled: std::sync::Mutex::new(unsettled) }
    }
}

impl FlutterSystem for PkSystem {
    fn open_roots(&self, st: &Structure, c: &Condition, hint: Option<&[Root]>) -> Result<Vec<Root>> {
        let mut notes = vec![];
        let roots = pk_roots(st, &self.interp, self.kfloor, c, hint, &mut notes, None)?;
        if !notes.is_empty() {
            if let Ok(mut v) = self.unsettled.lock() {
                v.extend(notes);
            }
        }
        Ok(roots)
    }

    fn state_form(&self) -> bool {
        false
    }
}

impl PkSystem {
    /// [`FlutterSystem::open_roots`] along a sweep: `facs` carries each root's last
    /// factorization from the previous sweep point to this one (see [`pk_roots`]).
    pub(crate) fn roots_carrying(&self, st: &Structure, c: &Condition, hint: Option<&[Root]>, facs: &mut Vec<Factors>) -> Result<Vec<Root>> {
        let mut notes = vec![];
        let roots = pk_roots(st, &self.interp, self.kfloor, c, hint, &mut notes, Some(facs))?;
        if !notes.is_empty() {
            if let Ok(mut v) = self.unsettled.lock() {
                v.extend(notes);
            }
        }
        Ok(roots)
    }
}

/// The real p-k quadratic at a condition and reduced frequency.
pub(crate) fn pk_quadratic(st: &Structure, interp: &Interpolant, kfloor: f64, c: &Condition, k: f64, p: C64) -> Quadratic {
    let mut w = PkWork::default();
    pk_quadratic_into(st, interp, kfloor, c, k, p, &mut w);
    w.quad
}

/// The buffers of [`pk_quadratic_into`]: the table at k and the quadratic (its mass matrix made
/// once).
#[derive(Debug, Clone)]
pub(crate) struct PkWork {
    full: DMatrix<C64>,
    quad: Quadratic,
}

impl Default for PkWork {
    fn default() -> PkWork {
        let z = || DMatrix::zeros(0, 0);
        PkWork { full: z(), quad: Quadratic { m: z(), b: z(), k: z() } }
    }
}

/// [`pk_quadratic`] into `w` (one pass over the entries; the matrices are real but for the loop
/// of a closed loop).
pub(crate) fn pk_quadratic_into(st: &Structure, interp: &Interpolant, kfloor: f64, c: &Condition, k: f64, p: C64, w: &mut PkWork) {
    let n = st.m.nrows();
    interp.eval_into(k.max(0.0), &mut w.full);
    let ke = k.max(kfloor);
    let h = 0.5 * c.density;
    let v = c.velocity;
    if w.quad.m.shape() != (n, n) {
        w.quad.m = cplx(&st.m);
        w.quad.b = DMatrix::zeros(n, n);
        w.quad.k = DMatrix::zeros(n, n);
    }
    // the aerodynamic damping Q^I(k) / k, held at its value at the smallest tabular k below it
    // (Q^I / k tends to dQ^I/dk as k -> 0; Q^I at k over the floor would drop it to zero)
    // (the NASTRAN-95 spline interpolates Q^I / k itself, even in k: no floor)
    let even = interp.damping(k.max(0.0));
    let floor = (even.is_none() && k < kfloor).then(|| interp.eval(kfloor));
    let fb = h * v * st.reference_length / if even.is_some() { 1.0 } else { ke };
    let fk = h * v * v;
    for j in 0..n {
        for i in 0..n {
            let qi = match (&even, &floor) {
                (Some(d), _) => d[(i, j)],
                (None, Some(f)) => f[(i, j)].im,
                (None, None) => w.full[(i, j)].im,
            };
            w.quad.b[(i, j)] = C64::new(st.b[(i, j)] - qi * fb, 0.0);
            w.quad.k[(i, j)] = C64::new(st.k[(i, j)] - w.full[(i, j)].re * fk, 0.0);
        }
    }
    // (Q^I enters through B above; the complex stiffness's i g K stays as it is)
    if let Some(ki) = &st.k_imag {
        for (o, x) in w.quad.k.as_mut_slice().iter_mut().zip(ki.as_slice()) {
            o.im += x;
        }
    }
    if let Some(ctl) = &st.control {
        // the loop at the current root: - q_D Q_c(ik) h(p) shape^T
        w.quad.k -= ctl.loop_matrix(&w.full.column(ctl.surface).into_owned(), ctl.h(p) * c.dynamic_pressure());
    }
}

/// The p-k roots at a condition from the previous sweep point's (`hint`), or from
/// [`pk_starts`]. `facs`, when given, holds each hint root's last factorization (index-aligned
/// with `hint`), which its k iteration here starts from, and receives this point's (cleared when
/// a root is lost). The roots iterate independently, on several threads from
/// [`PARALLEL_MIN_ROWS`] rows up on a native build; the result does not depend on the split.
pub(crate) fn pk_roots(st: &Structure, interp: &Interpolant, kfloor: f64, c: &Condition, hint: Option<&[Root]>, notes: &mut Vec<PkNote>, mut facs: Option<&mut Vec<Factors>>) -> Result<Vec<Root>> {
    let starts: Vec<(C64, Option<DVector<C64>>)> = match hint {
        Some(h) if !h.is_empty() => h.iter().map(|r| (r.p, Some(r.x.clone()))).collect(),
        _ => pk_starts(st, interp, kfloor, c)?,
    };
    let carried = hint.is_some_and(|h| !h.is_empty());
    let mut own: Vec<Factors> = match facs.as_deref_mut() {
        Some(f) if carried && f.len() == starts.len() => std::mem::take(f),
        _ => (0..starts.len()).map(|_| Factors::new()).collect(),
    };
    let threads = worker_threads(st.m.nrows()).min(starts.len()).max(1);
    let iterate = |(p0, x0): &(C64, Option<DVector<C64>>), f: &mut Factors| pk_iterate(st, interp, kfloor, c, *p0, x0.clone(), &[], f);
    let results: Vec<Result<(Option<Root>, Option<Unsettled>)>> = if threads == 1 {
        starts.iter().zip(own.iter_mut()).map(|(s, f)| iterate(s, f)).collect()
    } else {
        // contiguous shares of the roots, one per thread
        let share = starts.len().div_ceil(threads);
        std::thread::scope(|sc| {
            let handles: Vec<_> = starts.chunks(share).zip(own.chunks_mut(share)).map(|(ss, fs)| sc.spawn(move || ss.iter().zip(fs.iter_mut()).map(|(s, f)| iterate(s, f)).collect::<Vec<_>>())).collect();
            handles.into_iter().flat_map(|h| h.join().unwrap_or_else(|_| vec![Err(Error::Numeric("a p-k thread did not finish".into()))])).collect()
        })
    };
    let mut out: Vec<(usize, Root)> = Vec::with_capacity(starts.len());
    for (i, res) in results.into_iter().enumerate() {
        let (r, moved) = res?;
        let text = match moved {
            Some(Unsettled { cycle: Some((q, k0, k1)), .. }) => Some(format!(
                "has no solution at V = {} (no root of the equation at k has Im p b / V = k): its k iteration cycles through {q} states, k from {k0:.4} to {k1:.4}; the iterate of step {PK_MAX_ITERATIONS} is kept",
                crate::report::sig6(c.velocity)
            )),
            Some(Unsettled { dk, .. }) => Some(format!("did not settle in {PK_MAX_ITERATIONS} steps at V = {} (k still moved by {dk:.1e}); its last iterate is kept", crate::report::sig6(c.velocity))),
            None => None,
        };
        if let Some(text) = text {
            notes.push(PkNote { velocity: c.velocity, dynamic_pressure: c.dynamic_pressure(), p: r.as_ref().map_or(starts[i].0, |r| r.p), text });
        }
        if let Some(r) = r {
            out.push((i, r));
        }
    }
    if let Some(f) = facs {
        if out.len() == starts.len() {
            *f = own;
        } else {
            f.clear();
        }
    }
    // Two starts that converged to the same root lost one root: the start farther from the
    // shared root is iterated again with that root excluded (this happens when a strong closed
    // loop pulls two roots close together).
    for a in 0..out.len() {
        for b in a + 1..out.len() {
            let (pa, pb) = (out[a].1.p, out[b].1.p);
            if (pa - pb).norm() > 1e-7 * pa.norm().max(pb.norm()) {
                continue;
            }
            let far = if (starts[out[a].0].0 - pa).norm() > (starts[out[b].0].0 - pb).norm() { a } else { b };
            let (p0, x0) = &starts[out[far].0];
            if let (Some(r), _) = pk_iterate(st, interp, kfloor, c, *p0, x0.clone(), &[pa], &mut Factors::new())? {
                if (r.p - pa).norm() > 1e-7 * pa.norm() {
                    out[far].1 = r;
                }
            }
        }
    }
    Ok(out.into_iter().map(|(_, r)| r).collect())
}

/// Starting roots of p-k at the first sweep point: every elastic row at its in-vacuo root
/// i omega_i; and, when there are rigid-body rows (omega_i = 0), every root of the p-k
/// equation at k = 0 whose eigenvector is dominated by a rigid row (the real and the
/// oscillatory flight-dynamics roots alike: two rigid rows give up to four such roots, all of
/// which are followed, not one per row).
pub(crate) fn pk_starts(st: &Structure, interp: &Interpolant, kfloor: f64, c: &Condition) -> Result<Vec<(C64, Option<DVector<C64>>)>> {
    let n = st.m.nrows();
    let zero = |i: usize| st.zero_frequency(i);
    let el: Vec<usize> = (0..n).filter(|&i| !zero(i)).collect();
    let mut starts: Vec<(C64, Option<DVector<C64>>)> = match invacuo_modes(st, &el) {
        Some(modes) => modes.into_iter().map(|(w, x)| (C64::new(0.0, w), Some(x))).collect(),
        None => el
            .iter()
            .map(|&i| {
                let mut x = DVector::zeros(n);
                x[i] = C64::new(1.0, 0.0);
                (C64::new(0.0, st.omega[i]), Some(x))
            })
            .collect(),
    };
    if (0..n).any(zero) {
        let quad = pk_quadratic(st, interp, kfloor, c, 0.0, C64::new(0.0, 0.0));
        let tol = 1e-9 * st.omega_scale;
        for p in quad.eigenvalues()? {
            if p.im < -tol {
                continue;
            }
            let x = quad.eigenvector(p);
            let i = dominant_row(&st.m, &x);
            if zero(i) {
                starts.push((C64::new(p.re, p.im.max(0.0)), Some(x)));
            }
        }
    }
    Ok(starts)
}

/// The in-vacuo modes of the elastic rows `el` when their mass or stiffness couples them (the
/// rows are not modal coordinates: a typical section's plunge and pitch): the frequencies and
/// unit eigenvectors of `K x = omega^2 M x` on those rows, in the order of the rows they are
/// dominated by (`|x_i|^2 M_ii`; by frequency among modes dominated by one row). None for
/// modal rows (every start is then the row's own `i omega_i` and unit vector) or a mass block
/// that is not positive definite.
fn invacuo_modes(st: &Structure, el: &[usize]) -> Option<Vec<(f64, DVector<C64>)>> {
    let coupled = el.iter().any(|&i| el.iter().any(|&j| i != j && (st.m[(i, j)] != 0.0 || st.k[(i, j)] != 0.0)));
    if !coupled {
        return None;
    }
    let sub = |a: &DMatrix<f64>| DMatrix::from_fn(el.len(), el.len(), |r, c| a[(el[r], el[c])]);
    let (w2, y) = crate::eigen::generalized_symmetric(&sub(&st.k), &sub(&st.m))?;
    let n = st.m.nrows();
    let mut modes: Vec<(usize, f64, DVector<C64>)> = (0..el.len())
        .map(|c| {
            let mut x = DVector::<C64>::zeros(n);
            for (r, &i) in el.iter().enumerate() {
                x[i] = C64::new(y[(r, c)], 0.0);
            }
            let nx = x.norm();
            x /= C64::new(nx, 0.0);
            (dominant_row(&st.m, &x), w2[c].max(0.0).sqrt(), x)
        })
        .collect();
    modes.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    Some(modes.into_iter().map(|(_, w, x)| (w, x)).collect())
}

/// The p-k iteration of one root from (p0, x0): solve the quadratic at the current k (and, with
/// a closed loop, the loop at the current root), take the root nearest to the current one
/// (eigenvector correlation breaking near-ties, roots within 1e-3 |p| of `exclude` skipped),
/// until k and p settle.
/// Returns the root and, when it did not settle in [`PK_MAX_ITERATIONS`] steps, how.
/// `factors` holds the factorization the iteration starts its chord steps from (none: it
/// factors at its first step) and receives its last.
#[allow(clippy::too_many_arguments)]
pub(crate) fn pk_iterate(st: &Structure, interp: &Interpolant, kfloor: f64, c: &Condition, p0: C64, x0: Option<DVector<C64>>, exclude: &[C64], factors: &mut Factors) -> Result<(Option<Root>, Option<Unsettled>)> {
    pk_iterate_steps(st, interp, kfloor, c, p0, x0, exclude, true, factors)
}

/// [`pk_iterate`], with the shortcut of a cycling iteration (`cycles`) or every step taken.
#[allow(clippy::too_many_arguments)]
fn pk_iterate_steps(st: &Structure, interp: &Interpolant, kfloor: f64, c: &Condition, p0: C64, x0: Option<DVector<C64>>, exclude: &[C64], cycles: bool, factors: &mut Factors) -> Result<(Option<Root>, Option<Unsettled>)> {
    let mut it = PkIterate { p: p0, x: x0, k: p0.im.max(0.0) * st.reference_length / c.velocity, last: None, dk: f64::NAN, factors: std::mem::take(factors), kf: f64::NAN, reuse: true, work: PkWork::default() };
    let r = it.iterate(st, interp, kfloor, c, exclude, cycles);
    *factors = std::mem::take(&mut it.factors);
    r
}

impl PkIterate {
    /// The steps of [`pk_iterate_steps`].
    fn iterate(&mut self, st: &Structure, interp: &Interpolant, kfloor: f64, c: &Condition, exclude: &[C64], cycles: bool) -> Result<(Option<Root>, Option<Unsettled>)> {
    let it = self;
    // A step is a function of (p, k, x) and of where its chord steps' factorization was made (p_f
    // and the k of its quadratic) alone: when the state at the top of a step is bit for bit
    // a state of the last CYCLE steps, the iteration cycles (a root that has no p-k solution,
    // passing between an oscillatory and a real root, does this, the sign of the real root's
    // rounding-size imaginary part taking part in the cycle) and every later step repeats; the
    // result of the last step is then known without taking it.
    const CYCLE: usize = 8;
    let mut states: Vec<State> = Vec::with_capacity(CYCLE);
    let mut outs: Vec<(Option<Root>, f64)> = Vec::with_capacity(CYCLE);
    for j in 0..PK_MAX_ITERATIONS {
        // the steps after PK_REUSE_STEPS factor afresh (an iteration that has not settled by then
        // usually cycles, and without a factorization carried over its state is (p, k, x))
        if j == PK_REUSE_STEPS {
            it.factors = Factors::new();
            it.reuse = false;
        }
        let state = (it.p, it.k, it.x.clone(), it.factors.at().map(|p| (p, it.kf)));
        // states[i] and outs[i] are of step j - len + i
        let seen = if cycles { states.iter().position(|s| same_bits(s, &state)) } else { None };
        if let Some(i) = seen {
            // the cycle is steps j - len + i .. j - 1, of period q; the last step repeats the one
            // of those with its residue modulo q
            let (len, q) = (states.len(), states.len() - i);
            let first = j - len + i;
            let m = first + (PK_MAX_ITERATIONS - 1 - first) % q;
            let (last, dk) = outs[m + len - j].clone();
            let ks = states[i..].iter().map(|s| s.1);
            let range = (ks.clone().fold(f64::INFINITY, f64::min), ks.fold(f64::NEG_INFINITY, f64::max));
            return Ok((last, Some(Unsettled { dk, cycle: Some((q, range.0, range.1)) })));
        }
        if states.len() == CYCLE {
            states.remove(0);
            outs.remove(0);
        }
        states.push(state);
        let settled = it.step(st, interp, kfloor, c, exclude)?;
        outs.push((it.last.clone(), it.dk));
        if settled {
            return Ok((it.last.take(), None));
        }
    }
    Ok((it.last.take(), Some(Unsettled { dk: it.dk, cycle: None })))
    }
}

/// The state at the top of a step of the k iteration: p, k, the eigenvector, and where the
/// factorization its chord steps start from was made (p_f and k).
type State = (C64, f64, Option<DVector<C64>>, Option<(C64, f64)>);

/// Two states of the k iteration equal bit for bit (a signed zero differs from its opposite).
fn same_bits(a: &State, b: &State) -> bool {
    let c = |x: C64, y: C64| x.re.to_bits() == y.re.to_bits() && x.im.to_bits() == y.im.to_bits();
    c(a.0, b.0)
        && a.1.to_bits() == b.1.to_bits()
        && match (&a.2, &b.2) {
            (Some(x), Some(y)) => x.len() == y.len() && x.iter().zip(y.iter()).all(|(&u, &v)| c(u, v)),
            (None, None) => true,
            _ => false,
        }
        && match (a.3, b.3) {
            (Some((p, k)), Some((q, l))) => c(p, q) && k.to_bits() == l.to_bits(),
            (None, None) => true,
            _ => false,
        }
}

/// How a root's p-k iteration ended when it did not settle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Unsettled {
    /// How far k moved in the last step.
    dk: f64,
    /// When the iteration cycles: its period and the range of k over the cycle.
    cycle: Option<(usize, f64, f64)>,
}

/// The state of one root's p-k iteration.
struct PkIterate {
    p: C64,
    x: Option<DVector<C64>>,
    k: f64,
    last: Option<Root>,
    dk: f64,
    /// The last Newton factorization of this root (the next k iteration starts with chord steps
    /// on it: k moves little from one iteration to the next), and the k of its quadratic.
    factors: Factors,
    kf: f64,
    /// Steps start from the last factorization ([`PK_REUSE_STEPS`]).
    reuse: bool,
    /// The quadratic of the current step.
    work: PkWork,
}

impl PkIterate {
    /// One step of the k iteration; true when k and p settled (or no root is left to follow).
    fn step(&mut self, st: &Structure, interp: &Interpolant, kfloor: f64, c: &Condition, exclude: &[C64]) -> Result<bool> {
        let (p, k) = (self.p, self.k);
        pk_quadratic_into(st, interp, kfloor, c, k, p, &mut self.work);
        let quad = &self.work.quad;
        // Newton's method on the n x n bordered system from the current root: accepted when it
        // converges near it ([`PK_NEWTON_REACH`]) with a correlated eigenvector (MAC >= 0.9)
        // and away from every excluded root (as the full eigenproblem's candidates are);
        // otherwise the full eigenproblem decides
        let excluded = |q: C64| exclude.iter().any(|e| (q - e).norm() <= 1e-3 * e.norm());
        if let Some(xv) = &self.x {
            // (a step of 1e-11 |p| is far inside the k iteration's 1e-8, and lets Newton finish
            // on the nearly double rigid-body roots, where it converges only linearly)
            let before = self.factors.at();
            let got = if self.reuse { crate::numeric::newton_root_reusing(&quad, p, xv, 1e-11, &mut self.factors) } else { crate::numeric::newton_root_to(quad, p, xv, Some(1e-11)) }.map(|(p, x)| Root { p, x });
            if self.factors.at() != before {
                self.kf = k;
            }
            if let Some(r) = got {
                let moved = (r.p - p).norm();
                let m = mac(&r.x, xv);
                // near its start, or identified by its eigenvector within a quarter of its size
                // (the first point's in-vacuo starts move more than PK_NEWTON_REACH)
                let elastic = !real_root(p, st.omega_scale) && !st.zero_frequency_dominated(xv);
                let near = moved <= PK_NEWTON_REACH * p.norm() + 1e-6 * st.omega_scale || (elastic && m >= PK_IDENTIFY_MAC && moved <= PK_IDENTIFY_REACH * p.norm());
                if near && r.p.im >= -1e-9 * st.omega_scale && m >= 0.9 && !excluded(r.p) {
                    return Ok(self.accept(st, c, r));
                }
            }
        }
        let ps = quad.eigenvalues()?;
        // nearest root in the upper half plane, eigenvector correlation breaking near-ties
        let mut best = None;
        let mut bscore = f64::INFINITY;
        let dist = |q: C64| (q - p).norm() / (0.05 * p.norm() + 1e-3 * st.omega_scale);
        let cands: Vec<C64> = ps.iter().copied().filter(|&q| q.im >= -1e-9 * st.omega_scale && !excluded(q)).collect();
        // the score is d + 0.5 (1 - MAC) >= d: a root farther than the nearest one's d + 0.5
        // cannot win, and its eigenvector is not computed
        let dmin = cands.iter().map(|&q| dist(q)).fold(f64::INFINITY, f64::min);
        for &q in &cands {
            let d = dist(q);
            if d > dmin + 0.5 {
                continue;
            }
            let mac = match &self.x {
                Some(xv) => mac(xv, &quad.eigenvector(q)),
                None => 1.0,
            };
            let score = d + 0.5 * (1.0 - mac);
            if score < bscore {
                bscore = score;
                best = Some(q);
            }
        }
        Ok(match best {
            Some(q) => {
                let x = quad.eigenvector(q);
                self.accept(st, c, Root { p: q, x })
            }
            None => true,
        })
    }

    /// Take `r` as the current root; true when k and p settled.
    fn accept(&mut self, st: &Structure, c: &Condition, r: Root) -> bool {
        let knew = r.p.im.max(0.0) * st.reference_length / c.velocity;
        let moved = (r.p - self.p).norm();
        self.p = r.p;
        self.x = Some(r.x.clone());
        self.dk = knew - self.k;
        let settled = (knew - self.k).abs() <= 1e-8 && (st.control.is_none() || moved <= 1e-10 * r.p.norm());
        self.last = Some(r);
        if !settled {
            self.k = knew;
        }
        settled
    }
}

/// The k iteration's first this many steps start with chord steps on the root's last
/// factorization; the later ones factor afresh.
pub const PK_REUSE_STEPS: usize = 20;

/// The most p-k steps for one root at one sweep point; a root whose k still moves after them
/// is kept and named in the analysis's notes (root and velocity).
pub const PK_MAX_ITERATIONS: usize = 100;

#[cfg(test)]
mod tests {
    use super::*;

    /// BAH's short-period-like rigid root has no p-k solution between about 400 and 430 m/s
    /// (it passes from oscillatory to real): its iteration cycles and stops after
    /// [`PK_MAX_ITERATIONS`] steps. The shortcut must give what every step gives, bit for bit.
    #[test]
    fn a_cycling_root_ends_where_every_step_ends() {
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/www/data/bah-plane.json")).unwrap();
        let model = Model::from_json_str(&text, Some("bah-plane.json")).unwrap();
        let block = &model.aero[model.block_index(Some(0.2)).unwrap()];
        let st = Structure::new(&model);
        let interp = Interpolant::new(&block.k, &block.q, Spline::Cubic);
        let kfloor = block.k.iter().cloned().find(|&k| k > 0.0).unwrap();
        let mut cycled = 0;
        for v in [398.6, 407.14285714285717, 415.7, 424.29, 432.9] {
            let c = Condition { velocity: v, density: 1.225 };
            for p0 in [C64::new(-1.48, 0.64), C64::new(-2.8, 0.0), C64::new(-1.2, 0.9)] {
                let (fast, dk_fast) = pk_iterate_steps(&st, &interp, kfloor, &c, p0, None, &[], true, &mut Factors::new()).unwrap();
                let (slow, dk_slow) = pk_iterate_steps(&st, &interp, kfloor, &c, p0, None, &[], false, &mut Factors::new()).unwrap();
                let (fast, slow) = (fast.unwrap(), slow.unwrap());
                assert_eq!((fast.p, &fast.x), (slow.p, &slow.x), "V = {v}, start {p0}");
                assert_eq!(dk_fast.map(|u| u.dk.to_bits()), dk_slow.map(|u| u.dk.to_bits()), "V = {v}, start {p0}");
                cycled += dk_fast.is_some_and(|u| u.cycle.is_some()) as usize;
            }
        }
        // (the case the shortcut is for was met)
        assert!(cycled >= 3, "only {cycled} starts did not settle");
    }
}
