//! The live drag of one window as a rank-one change: moving row r's window refits row r of C0,
//! C1 and C2 and nothing else, so at every sweep point the non-Padé quadratic changes by
//! `e_r w(p)^T` with `w(p) = -q_D (dC0_r + (b/V) p dC1_r + (b/V)^2 p^2 dC2_r)` (the change of row
//! r since a base frame, a rank-one change however many frames the drag takes).
//!
//! With every eigenpair of the base quadratic `Q(p)` known (eigenvalues `l_i`, right and left
//! eigenvectors normalized so that `y_i^H Q'(l_i) x_i = 1`; all 2n of them simple), its inverse
//! is `Q(p)^-1 = sum_i x_i y_i^H / (p - l_i)` (Lancaster's resolvent form; Tisseur and
//! Meerbergen 2001, SIAM Review 43(2), eq. 3.5), and the changed quadratic is singular where
//!
//! `f(p) = 1 + w(p)^T Q(p)^-1 e_r = 1 + sum_i u_i d_i(p) / (p - l_i) = 0`,
//!
//! with `u_i = conj(y_i[r])` and `d_i(p) = w(p)^T x_i`, a quadratic in p whose three coefficients
//! are dot products. Each root continues its base root j by Newton's method on
//! `g_j(p) = (p - l_j) f(p)`, analytic at `l_j`: O(n) an evaluation, O(n^2) for every root of a
//! sweep point, where the full solve costs O(n^3) and Newton on the n x n system O(n^3) a root.
//!
//! The roots are exact as far as the base's eigenpairs hold the resolvent: a point is refused
//! (and solved by the engine's own continuation) when a root's `g_j` has terms so large against
//! its value that rounding could move it by more than [`ACCURACY`] (a base eigenvalue nearly
//! double, or the change too large for the base), when a root does not converge, lands nearer
//! another root's last place than a quarter of the way, or two roots meet. The eigenvectors of
//! the continued roots are the base's (their eigenvalues are the changed quadratic's; the
//! crossings are refined on the changed quadratic itself, `refine_crossing`).

use super::*;
use crate::eigen::simd::F2;
use crate::numeric::cabs;
use super::engine::{WATCH_BAND, WATCH_TOL};

/// A continued root is refused when rounding in its secular function could move it by more
/// than this, relative to its size (or to 1e-3 of the frequency scale for roots near zero).
pub const ACCURACY: f64 = 1e-11;

/// A base eigenvalue is too nearly double for the resolvent form when its `y^H Q'(l) x` is below
/// this times `|y| |Q'(l)| |x|` (Frobenius norm of Q').
pub const DOUBLE: f64 = 1e-8;

/// The watched roots (a tenth of their size below the axis, never reported) are continued
/// every this many frames, to [`WATCH_TOL`]; in between they keep their last places (the
/// engine's audit solves every root of one point a frame in full).
pub const WATCH_EVERY: usize = 4;

/// A reported root keeps its base eigenvector while its drift `|p - l_j| sum_i |u_i / (p - l_i)|
/// / |u_j|` is at most this: the MAC of the two is then at least ((1 - d) / (1 + d))^2 = 0.9
/// (the base's eigenvectors are unit); beyond it the root's own eigenvector is made (O(n^2)).
pub const DRIFT: f64 = 0.026;

/// Newton steps a root of the secular function may take.
pub const STEPS: usize = 16;

/// The base of a rank-one drag: the base fit, its eigenpairs at every sweep point, and the
/// roots of the last frame (index-aligned with the base's).
#[derive(Debug, Clone)]
pub(crate) struct Base {
    /// The row the drag moves.
    pub row: usize,
    /// The base fit's C0, C1 and C2 (every row: the other rows must stay as they are).
    fit: [DMatrix<C64>; 3],
    /// The sweep parameters the base was made for.
    pub params: Vec<f64>,
    points: Vec<Option<Point>>,
    /// Frames continued from this base (the watched roots every [`WATCH_EVERY`]-th).
    frames: usize,
}

/// The base's eigenpairs at one sweep point.
#[derive(Debug, Clone)]
struct Point {
    /// Eigenvalues.
    lam: Vec<C64>,
    /// Right eigenvectors (unit), column i for eigenvalue i.
    x: DMatrix<C64>,
    /// `conj(y_i[row])` of the normalized left eigenvectors.
    u: Vec<C64>,
    /// Each eigenpair's condition `|y| |Q'(l)| |x| / |y^H Q'(l) x|`: the base's rounding in a
    /// term of the secular function, relative, is about this times the machine epsilon.
    kappa: Vec<f64>,
    /// The roots of the last frame.
    now: Vec<C64>,
}

impl Base {
    /// The base of a drag on `row` from a frame whose roots (every root at every sweep point, as
    /// the engine carries them) belong to `fit`. A point whose roots are not 2n finite distinct
    /// simple ones is left out (the engine continues it from the frame, else solves it in full).
    pub fn new(st: &Structure, fit: &NonPadeFit, sweep: &Sweep, params: &[f64], frame: &[Vec<Root>], row: usize) -> Base {
        let n = st.m.nrows();
        let mut newton = crate::numeric::Newton::new(n);
        let points = params
            .iter()
            .zip(frame)
            .map(|(&s, roots)| {
                if roots.len() != 2 * n || roots.iter().any(|r| !(r.p.re.is_finite() && r.p.im.is_finite())) {
                    return None;
                }
                let q = super::nonpade::quadratic(st, fit, &sweep.condition(s));
                point(&mut newton, &q, roots, row)
            })
            .collect();
        Base { row, fit: [fit.c0.clone(), fit.c1.clone(), fit.c2.clone()], params: params.to_vec(), points, frames: 0 }
    }

    /// The fit differs from the base's in the base's row alone (the first n columns; the other
    /// columns do not enter the open-loop quadratic).
    pub fn serves(&self, fit: &NonPadeFit) -> bool {
        let n = self.fit[0].nrows();
        [&fit.c0, &fit.c1, &fit.c2].iter().zip(&self.fit).all(|(a, b)| a.shape() == b.shape() && (0..n).all(|j| (0..n).all(|i| i == self.row || a[(i, j)] == b[(i, j)])))
    }

    /// The roots of `fit` at every sweep point that the rank-one form continues (None at the
    /// others), every root of the quadratic, in the base's order, with the base's eigenvectors.
    pub fn sweep(&mut self, st: &Structure, fit: &NonPadeFit, sweep: &Sweep) -> Vec<Option<Vec<Root>>> {
        let n = st.m.nrows();
        let r = self.row;
        let (b, scale) = (st.reference_length, st.omega_scale);
        let dc: Vec<[C64; 3]> = (0..n).map(|k| [fit.c0[(r, k)] - self.fit[0][(r, k)], fit.c1[(r, k)] - self.fit[1][(r, k)], fit.c2[(r, k)] - self.fit[2][(r, k)]]).collect();
        let mut out = Vec::with_capacity(self.params.len());
        self.frames += 1;
        for (&s, pt) in self.params.iter().zip(self.points.iter_mut()) {
            let Some(pt) = pt else {
                out.push(None);
                continue;
            };
            let c = sweep.condition(s);
            let (h, v) = (0.5 * c.density, c.velocity);
            let f = [-h * v * v, -h * b * v, -h * b * b];
            // d_i(p) = a_i + b_i p + c_i p^2
            let m = pt.lam.len();
            let mut d = vec![[C64::new(0.0, 0.0); 3]; m];
            for (i, di) in d.iter_mut().enumerate() {
                let col = pt.x.column(i);
                for (k, dk) in dc.iter().enumerate() {
                    let xk = col[k];
                    for t in 0..3 {
                        di[t] += dk[t] * xk;
                    }
                }
                for t in 0..3 {
                    di[t] *= f[t];
                }
            }
            let got = continue_point(pt, &d, scale, self.frames % WATCH_EVERY == 0);
            if let Some((ps, _)) = &got {
                pt.now.copy_from_slice(ps);
            }
            // the eigenvectors of the reported roots: the base's where they cannot have turned
            // by more than DRIFT allows, else (and at the sweep's first point, where the branches
            // start, whose modes the reports name) the changed quadratic's own
            let first = out.is_empty();
            out.push(got.map(|(ps, drift)| {
                ps.into_iter()
                    .zip(drift)
                    .enumerate()
                    .map(|(i, (p, dr))| {
                        let exact = p.im > -1e-6 * scale && (first || dr > DRIFT);
                        Root { p, x: if exact { eigenvector(pt, i, p).unwrap_or_else(|| pt.x.column(i).into_owned()) } else { pt.x.column(i).into_owned() } }
                    })
                    .collect()
            }));
        }
        out
    }

    /// The roots of point j as the engine found them when the form refused it: the next frame
    /// starts from them (when they are in the base's order and count).
    pub fn resume(&mut self, j: usize, roots: &[Root]) {
        if let Some(Some(pt)) = self.points.get_mut(j) {
            if roots.len() == pt.now.len() {
                for (n, r) in pt.now.iter_mut().zip(roots) {
                    *n = r.p;
                }
            }
        }
    }

    /// Forget one point (its continuation failed a check the engine made: the audit).
    pub fn drop_point(&mut self, j: usize) {
        if let Some(p) = self.points.get_mut(j) {
            *p = None;
        }
    }
}

/// The eigenvector of the changed quadratic at its root p continuing base root j:
/// `Q_base(p)^-1 e_r = sum_i x_i u_i / (p - l_i)` (times `p - l_j`, finite at `p = l_j`), unit;
/// None when that sum vanishes (the change leaves the root where it was, with the base's vector).
fn eigenvector(pt: &Point, j: usize, p: C64) -> Option<DVector<C64>> {
    let e = p - pt.lam[j];
    let z: Vec<C64> = (0..pt.lam.len()).map(|i| if i == j { pt.u[j] } else { pt.u[i] * e / (p - pt.lam[i]) }).collect();
    let x = &pt.x * DVector::from_vec(z);
    let nx = x.norm();
    let base = pt.x.column(j).norm() * cabs(pt.u[j]);
    (nx > 1e-12 * base.max(f64::MIN_POSITIVE) && nx.is_finite()).then(|| x / C64::new(nx, 0.0))
}

/// The base's eigenpairs at one point from the frame's roots there (None when a root is not
/// simple enough for the resolvent form).
fn point(newton: &mut crate::numeric::Newton, q: &Quadratic, roots: &[Root], row: usize) -> Option<Point> {
    let m = roots.len();
    let n = q.m.nrows();
    let mut x = DMatrix::<C64>::zeros(n, m);
    let mut u = Vec::with_capacity(m);
    let mut lam = Vec::with_capacity(m);
    let mut kappa = Vec::with_capacity(m);
    newton.load(q);
    let (nm, nb) = (eigen::fro(&q.m), eigen::fro(&q.b));
    for (i, r) in roots.iter().enumerate() {
        // the root refined on the base quadratic (a watched root of the frame may be its
        // prediction), and its left eigenvector from the same factorization
        let (p, xr, _) = newton.root_loaded(r.p, &r.x, crate::numeric::NEWTON_TOL, 30)?;
        // (one more step from the converged root factors P at it: the left vector is the null
        // vector of P(p) itself, not of the matrix of an earlier iterate's factorization)
        let (p, xr, _) = newton.root_loaded(p, &xr, crate::numeric::NEWTON_TOL, 1).unwrap_or((p, xr, 0));
        let y = newton.left_null_vector()?;
        // w = y^H Q'(p) x with Q'(p) = 2 p M + B
        let (mx, bx) = (&q.m * &xr, &q.b * &xr);
        let w = y.dotc(&(mx * (p * 2.0) + bx));
        let size = y.norm() * (2.0 * cabs(p) * nm + nb) * xr.norm();
        if !(cabs(w) > DOUBLE * size) || !w.re.is_finite() || !w.im.is_finite() {
            return None;
        }
        x.set_column(i, &xr);
        u.push(y[row].conj() / w);
        kappa.push(size / cabs(w));
        lam.push(p);
    }
    // (distinct roots: two frame roots refined onto one are no base)
    for i in 0..m {
        if (0..i).any(|k| cabs(lam[k] - lam[i]) <= 1e-9 * cabs(lam[i])) {
            return None;
        }
    }
    Some(Point { now: lam.clone(), lam, x, u, kappa })
}

/// The terms of one point's secular functions as columns (the loops over them vectorize):
/// eigenvalues, `u_i`, and the coefficients of `d_i(p) = a_i + b_i p + c_i p^2`.
#[derive(Default)]
struct Terms {
    lr: Vec<f64>,
    li: Vec<f64>,
    ur: Vec<f64>,
    ui: Vec<f64>,
    ar: Vec<f64>,
    ai: Vec<f64>,
    br: Vec<f64>,
    bi: Vec<f64>,
    cr: Vec<f64>,
    ci: Vec<f64>,
    kappa: Vec<f64>,
}

impl Terms {
    fn of(pt: &Point, d: &[[C64; 3]]) -> Terms {
        let col = |f: &dyn Fn(usize) -> f64| (0..pt.lam.len()).map(f).collect::<Vec<f64>>();
        Terms {
            lr: col(&|i| pt.lam[i].re),
            li: col(&|i| pt.lam[i].im),
            ur: col(&|i| pt.u[i].re),
            ui: col(&|i| pt.u[i].im),
            ar: col(&|i| d[i][0].re),
            ai: col(&|i| d[i][0].im),
            br: col(&|i| d[i][1].re),
            bi: col(&|i| d[i][1].im),
            cr: col(&|i| d[i][2].re),
            ci: col(&|i| d[i][2].im),
            kappa: pt.kappa.clone(),
        }
    }

    /// Over the terms `range`: the sums of `t_i d_i(p)` and `t_i (d_i'(p) - d_i(p) / e_i)` with
    /// `t_i = u_i / e_i`, `e_i = p - l_i`, and of `|t_i d_i(p)|` times the term's condition
    /// (the bound of its rounding over the machine epsilon).
    #[inline(always)]
    fn sums(&self, range: std::ops::Range<usize>, p: C64) -> [f64; 6] {
        // two terms at a time on two lanes, the odd one last
        let (a, b) = (range.start, range.end);
        let z = F2::splat(0.0);
        let mut acc = [z; 6];
        let (pr, pi) = (F2::splat(p.re), F2::splat(p.im));
        let two = F2::splat(2.0);
        let one = F2::splat(1.0);
        let mut i = a;
        // SAFETY: i + 1 < b <= the columns' length (every column holds one value per term)
        let rd = |c: &Vec<f64>, i: usize| unsafe { F2::read(c.as_ptr().add(i)) };
        while i + 1 < b {
            let (er, ei) = (pr.sub(rd(&self.lr, i)), pi.sub(rd(&self.li, i)));
            let inv = one.div(er.mul(er).add(ei.mul(ei)));
            let (ir, ii) = (er.mul(inv), z.sub(ei.mul(inv)));
            let (ur, ui) = (rd(&self.ur, i), rd(&self.ui, i));
            let (tr, ti) = (ur.mul(ir).sub(ui.mul(ii)), ur.mul(ii).add(ui.mul(ir)));
            let (b_r, b_i, c_r, c_i) = (rd(&self.br, i), rd(&self.bi, i), rd(&self.cr, i), rd(&self.ci, i));
            let (pcr, pci) = (pr.mul(c_r).sub(pi.mul(c_i)), pr.mul(c_i).add(pi.mul(c_r)));
            let (qr, qi) = (b_r.add(pcr), b_i.add(pci));
            let (vr, vi) = (rd(&self.ar, i).add(pr.mul(qr)).sub(pi.mul(qi)), rd(&self.ai, i).add(pr.mul(qi)).add(pi.mul(qr)));
            let (wr, wi) = (b_r.add(two.mul(pcr)), b_i.add(two.mul(pci)));
            let (xr, xi) = (tr.mul(vr).sub(ti.mul(vi)), tr.mul(vi).add(ti.mul(vr)));
            let (yr, yi) = (wr.sub(vr.mul(ir).sub(vi.mul(ii))), wi.sub(vr.mul(ii).add(vi.mul(ir))));
            acc[0] = acc[0].add(xr);
            acc[1] = acc[1].add(xi);
            acc[2] = acc[2].add(tr.mul(yr).sub(ti.mul(yi)));
            acc[3] = acc[3].add(tr.mul(yi).add(ti.mul(yr)));
            acc[4] = acc[4].add(xr.abs().add(xi.abs()).mul(rd(&self.kappa, i)));
            acc[5] = acc[5].add(tr.abs().add(ti.abs()));
            i += 2;
        }
        let mut s = [acc[0].total(), acc[1].total(), acc[2].total(), acc[3].total(), acc[4].total(), acc[5].total()];
        if i < b {
            self.term(i, p, &mut s);
        }
        s
    }

    /// Term i of [`Terms::sums`] added into `s`.
    #[inline(always)]
    fn term(&self, i: usize, p: C64, s: &mut [f64; 6]) {
        let (pr, pi) = (p.re, p.im);
        let (er, ei) = (pr - self.lr[i], pi - self.li[i]);
        let inv = 1.0 / (er * er + ei * ei);
        let (ir, ii) = (er * inv, -ei * inv);
        let (ur, ui) = (self.ur[i], self.ui[i]);
        let (tr, ti) = (ur * ir - ui * ii, ur * ii + ui * ir);
        let (b_r, b_i, c_r, c_i) = (self.br[i], self.bi[i], self.cr[i], self.ci[i]);
        let (pcr, pci) = (pr * c_r - pi * c_i, pr * c_i + pi * c_r);
        let (qr, qi) = (b_r + pcr, b_i + pci);
        let (vr, vi) = (self.ar[i] + pr * qr - pi * qi, self.ai[i] + pr * qi + pi * qr);
        let (wr, wi) = (b_r + 2.0 * pcr, b_i + 2.0 * pci);
        let (xr, xi) = (tr * vr - ti * vi, tr * vi + ti * vr);
        let (yr, yi) = (wr - (vr * ir - vi * ii), wi - (vr * ii + vi * ir));
        s[0] += xr;
        s[1] += xi;
        s[2] += tr * yr - ti * yi;
        s[3] += tr * yi + ti * yr;
        s[4] += (xr.abs() + xi.abs()) * self.kappa[i];
        s[5] += tr.abs() + ti.abs();
    }
}

/// Every root of one point continued from the last frame's (None when a check fails, see the
/// module's notes); with `watched` false the roots a tenth of their size below the axis (never
/// reported) keep their last places.
fn continue_point(pt: &Point, d: &[[C64; 3]], scale: f64, watched: bool) -> Option<(Vec<C64>, Vec<f64>)> {
    let m = pt.lam.len();
    let tm = Terms::of(pt, d);
    let mut out: Vec<C64> = Vec::with_capacity(m);
    // per root: how far its eigenvector may have turned from the base's, `|p - l_j| sum_i |u_i /
    // (p - l_i)| / |u_j|` (the eigenvector is `u_j x_j + (p - l_j) sum_i u_i x_i / (p - l_i)`)
    let mut drift: Vec<f64> = Vec::with_capacity(m);
    let one = C64::new(1.0, 0.0);
    for j in 0..m {
        let lj = pt.lam[j];
        let mut p = pt.now[j];
        let low = p.im < -WATCH_BAND * cabs(p);
        if low && !watched {
            out.push(p);
            drift.push(f64::INFINITY);
            continue;
        }
        let tol = if low { WATCH_TOL } else { 1e-14 };
        let mut done = false;
        let (mut terms, mut slope, mut spread) = (0.0, 0.0, 0.0);
        let mut last_step = f64::INFINITY;
        for _ in 0..STEPS {
            // g_j(p) = (p - l_j)(1 + S) + u_j d_j(p), S the sum over i != j
            let a = tm.sums(0..j, p);
            let b = tm.sums(j + 1..m, p);
            let (sum, dsum, mag) = (C64::new(a[0] + b[0], a[1] + b[1]), C64::new(a[2] + b[2], a[3] + b[3]), a[4] + b[4]);
            spread = a[5] + b[5];
            let [da, db, dc] = d[j];
            let dj = da + p * (db + p * dc);
            let ddj = db + p * (dc * 2.0);
            let e = p - lj;
            let g = e * (one + sum) + pt.u[j] * dj;
            let dg = one + sum + e * dsum + pt.u[j] * ddj;
            terms = cabs(e) * (1.0 + mag) + cabs(pt.u[j] * dj) * pt.kappa[j];
            slope = cabs(dg);
            if !(slope > 0.0) || !g.re.is_finite() || !g.im.is_finite() {
                return None;
            }
            let step = g / dg;
            p -= step;
            let size = cabs(p).max(1e-3 * scale);
            // converged when this step, or the next one as quadratic convergence predicts it
            // (|d_k|^3 / |d_(k-1)|^2), is below the tolerance
            let dd = cabs(step);
            if dd <= tol * size || (last_step.is_finite() && dd * dd * dd <= tol * size * last_step * last_step && dd < 0.5 * last_step) {
                done = true;
                break;
            }
            last_step = dd;
        }
        let size = cabs(p).max(1e-3 * scale);
        if !done || f64::EPSILON * terms / slope > ACCURACY * size {
            return None;
        }
        // nearer its last place than a quarter of the way to any other root's
        let moved = cabs(p - pt.now[j]);
        if moved > 1e-9 * size {
            let nearest = pt.now.iter().enumerate().filter(|&(i, _)| i != j).map(|(_, q)| cabs(q - pt.now[j])).fold(f64::INFINITY, f64::min);
            if moved > 0.25 * nearest {
                return None;
            }
        }
        if out.iter().any(|q| cabs(q - p) <= 1e-7 * size) {
            return None;
        }
        out.push(p);
        drift.push(cabs(p - lj) * spread / cabs(pt.u[j]).max(f64::MIN_POSITIVE));
    }
    Some((out, drift))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A random quadratic with a rank-one change of one row: the secular roots are the changed
    /// quadratic's eigenvalues (its full solve) to 1e-10.
    #[test]
    fn secular_roots_are_the_changed_quadratics_eigenvalues() {
        let n = 7;
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let mut cm = |scale: f64, diag: f64| DMatrix::from_fn(n, n, |i, j| C64::new(scale * rnd() + if i == j { diag } else { 0.0 }, scale * rnd()));
        let q = Quadratic { m: cm(0.1, 1.0), b: cm(0.5, 0.0), k: cm(3.0, 10.0) };
        let row = 3;
        let w: Vec<[C64; 3]> = (0..n).map(|_| [C64::new(0.3, 0.1), C64::new(-0.05, 0.02), C64::new(0.01, -0.01)]).collect();
        let mut q2 = q.clone();
        for k in 0..n {
            q2.k[(row, k)] += w[k][0];
            q2.b[(row, k)] += w[k][1];
            q2.m[(row, k)] += w[k][2];
        }
        let roots: Vec<Root> = q.eigenvalues().unwrap().into_iter().map(|p| Root { p, x: q.eigenvector(p) }).collect();
        let mut pt = point(&mut crate::numeric::Newton::new(n), &q, &roots, row).expect("simple roots");
        let d: Vec<[C64; 3]> = (0..2 * n).map(|i| {
            let x = pt.x.column(i);
            let mut s = [C64::new(0.0, 0.0); 3];
            for k in 0..n {
                for t in 0..3 {
                    s[t] += w[k][t] * x[k];
                }
            }
            s
        }).collect();
        // a change this size moves the roots by several per cent: continued in ten frames
        let full = q2.eigenvalues().unwrap();
        let mut got = vec![];
        for f in 1..=10 {
            let frac = f as f64 / 10.0;
            let df: Vec<[C64; 3]> = d.iter().map(|x| [x[0] * frac, x[1] * frac, x[2] * frac]).collect();
            got = continue_point(&pt, &df, 10.0, true).expect("continued").0;
            pt.now.copy_from_slice(&got);
        }
        // (the watched roots, a tenth of their size below the axis, to WATCH_TOL)
        let tol = |p: C64| if p.im < -WATCH_BAND * cabs(p) { 10.0 * WATCH_TOL } else { 1e-10 };
        for p in &got {
            let near = full.iter().map(|q| cabs(q - p)).fold(f64::INFINITY, f64::min);
            assert!(near <= tol(*p) * cabs(*p), "secular root {p} is {near} from the nearest eigenvalue");
        }
        for q in &full {
            assert!(got.iter().any(|p| cabs(q - p) <= tol(*q) * cabs(*q)), "eigenvalue {q} not found");
        }
    }
}
