//! Scalar and small nonlinear solvers shared by the analyses and the examples: Brent's method
//! on a bracket, and Newton's method for one eigenpair of a quadratic eigenproblem.

use crate::eigen::simd::C2;
use crate::eigen::Quadratic;
use crate::error::{Error, Result};
use nalgebra::DVector;
use num_complex::Complex64 as C64;

/// |z| as the square root of |z|^2: unlike `norm` (hypot) it does not guard against overflow
/// of the square, which no number the crate holds can reach (every input is at most
/// [`crate::limits::MAX_MAGNITUDE`] = 1e100 in size), and it is several times faster in the
/// sweep's inner loops.
#[inline]
pub fn cabs(z: C64) -> f64 {
    (z.re * z.re + z.im * z.im).sqrt()
}

/// Brent's method for a root of f on [a, b] with f(a) f(b) <= 0, to |b - a| <= tol |x|, and for
/// a root within a millionth of the bracket's size of zero (a sweep from zero dynamic pressure),
/// to tol times that millionth (|x| tol alone would never close the bracket at x = 0).
pub fn brent<F: FnMut(f64) -> Result<f64>>(mut f: F, mut a: f64, mut b: f64, mut fa: f64, mut fb: f64, rtol: f64) -> Result<f64> {
    let floor = 1e-6 * (a.abs() + b.abs());
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * rtol * b.abs().max(floor).max(1e-300);
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            let min1 = 3.0 * xm * q - (tol1 * q).abs();
            let min2 = (e * q).abs();
            if 2.0 * p < min1.min(min2) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1 * xm.signum() };
        fb = f(b)?;
        if !fb.is_finite() {
            return Err(Error::Numeric(format!("root search: the function is not finite at {b}")));
        }
    }
    Err(Error::Numeric(format!("root search: the bracket [{}, {}] did not close in 200 steps", b.min(c), b.max(c))))
}

/// Newton's method on `P(p) x = 0, v^H x = 1` (v the reference vector) from p0: the bordered
/// Jacobian `[[P(p), P'(p) x], [v^H, 0]]` is solved at each step. Returns the converged
/// eigenvalue with a unit eigenvector, or None when it does not converge in 30 steps.
pub fn newton_root(q: &Quadratic, p0: C64, v: &DVector<C64>) -> Option<(C64, DVector<C64>)> {
    newton_root_to(q, p0, v, None)
}

/// [`newton_root`] with a given convergence test (see [`Newton::root`]; None: 1e-14). A looser
/// `tol` lets Newton finish on a nearly double root, where it converges only linearly.
/// The workspace is the calling thread's own, kept between calls (p-k calls this for every root
/// at every k iteration).
pub fn newton_root_to(q: &Quadratic, p0: C64, v: &DVector<C64>, tol: Option<f64>) -> Option<(C64, DVector<C64>)> {
    with_workspace(q.m.nrows(), |work| work.root(q, p0, v, tol.unwrap_or(NEWTON_TOL), 30).map(|(p, x, _)| (p, x)))
}

/// `f` on the calling thread's Newton workspace for n rows (made once per thread and size).
fn with_workspace<R>(n: usize, f: impl FnOnce(&mut Newton) -> R) -> R {
    thread_local! {
        static WORK: std::cell::RefCell<Option<Newton>> = const { std::cell::RefCell::new(None) };
    }
    WORK.with(|w| {
        let mut w = w.borrow_mut();
        let work = match w.as_mut() {
            Some(x) if x.size() == n => x,
            _ => w.insert(Newton::new(n)),
        };
        f(work)
    })
}

/// [`newton_root_to`] starting with chord steps on `factors` (a factorization of an earlier
/// call for this root, at an earlier k iteration of p-k, say: [`Newton::root_reusing`]), which
/// it leaves holding this call's last factorization.
pub fn newton_root_reusing(q: &Quadratic, p0: C64, v: &DVector<C64>, tol: f64, factors: &mut Factors) -> Option<(C64, DVector<C64>)> {
    with_workspace(q.m.nrows(), |work| {
        work.load(q);
        work.swap_factors(factors);
        let r = work.root_reusing(p0, v, tol, 30).map(|(p, x, _)| (p, x));
        work.swap_factors(factors);
        r
    })
}

/// Default relative tolerance of [`Newton::root`].
pub const NEWTON_TOL: f64 = 1e-14;

/// The workspace of Newton's method for one eigenpair of a quadratic `M p^2 + B p + K`: the
/// factors of `P(p)`, their pivots and the vectors, allocated once for a size n and reused by
/// every call (the sweep engine calls it for every root at every sweep point).
#[derive(Debug, Clone)]
pub struct Newton {
    n: usize,
    // the factors of P(p) as real and imaginary parts (column-major), their pivots
    jre: Vec<f64>,
    jim: Vec<f64>,
    piv: Vec<usize>,
    // right-hand side and solution of a solve
    rre: Vec<f64>,
    rim: Vec<f64>,
    // u = P(p0)^-1 P'(p0) x0 of the last factorization, for the chord steps
    ure: Vec<f64>,
    uim: Vec<f64>,
    x: Vec<C64>,
    // the quadratic of the last `load` as real and imaginary parts (column-major), and the
    // largest |re| + |im| of an entry of each matrix
    q: [Vec<f64>; 6],
    qmax: [f64; 3],
    // the buffers jre, jim, piv, ure and uim hold the factors of P(p_f) and u0 there: p_f
    factored: Option<C64>,
}

/// The factors of one `P(p)` that a later Newton call may start its chord steps from (a root's
/// factorization at the previous sweep point or k iteration, kept by the caller between calls:
/// [`Newton::swap_factors`]).
#[derive(Debug, Clone, Default)]
pub struct Factors {
    jre: Vec<f64>,
    jim: Vec<f64>,
    piv: Vec<usize>,
    ure: Vec<f64>,
    uim: Vec<f64>,
    factored: Option<C64>,
}

impl Factors {
    /// No factorization yet.
    pub fn new() -> Factors {
        Factors::default()
    }

    /// The p at which the held factorization was made (of the quadratic loaded then), or None.
    pub fn at(&self) -> Option<C64> {
        self.factored
    }
}

impl Newton {
    /// A workspace for n x n quadratics.
    pub fn new(n: usize) -> Newton {
        let z = || vec![0.0; n * n];
        Newton { n, jre: z(), jim: z(), piv: vec![0; n], rre: vec![0.0; n], rim: vec![0.0; n], ure: vec![0.0; n], uim: vec![0.0; n], x: vec![C64::new(0.0, 0.0); n], q: [z(), z(), z(), z(), z(), z()], qmax: [0.0; 3], factored: None }
    }

    /// Exchange the workspace's factorization (of the last call's last Newton step) with `f`:
    /// a caller that follows several roots keeps each root's own, so that the root's next call
    /// ([`Newton::root_reusing`]) starts with chord steps on it. A `f` of another size is
    /// taken as no factorization.
    pub fn swap_factors(&mut self, f: &mut Factors) {
        std::mem::swap(&mut self.jre, &mut f.jre);
        std::mem::swap(&mut self.jim, &mut f.jim);
        std::mem::swap(&mut self.piv, &mut f.piv);
        std::mem::swap(&mut self.ure, &mut f.ure);
        std::mem::swap(&mut self.uim, &mut f.uim);
        std::mem::swap(&mut self.factored, &mut f.factored);
        let n = self.n;
        if self.jre.len() != n * n || self.jim.len() != n * n || self.piv.len() != n || self.ure.len() != n || self.uim.len() != n {
            (self.jre, self.jim, self.piv, self.ure, self.uim) = (vec![0.0; n * n], vec![0.0; n * n], vec![0; n], vec![0.0; n], vec![0.0; n]);
            self.factored = None;
        }
    }

    /// Take the quadratic whose roots the next calls of [`Newton::root_loaded`] refine (the
    /// sweep engine loads each sweep point's once for all its roots).
    pub fn load(&mut self, q: &Quadratic) {
        let n = q.m.nrows();
        if n != self.n {
            *self = Newton::new(n);
        }
        for (w, a) in [&q.m, &q.b, &q.k].into_iter().enumerate() {
            let (re, im) = self.q.split_at_mut(2 * w + 1);
            let (re, im) = (&mut re[2 * w], &mut im[0]);
            let mut big = 0.0f64;
            for ((r, i), z) in re.iter_mut().zip(im.iter_mut()).zip(a.as_slice()) {
                *r = z.re;
                *i = z.im;
                let a = z.re.abs() + z.im.abs();
                // (a comparison: f64::max is a call in wasm)
                if a > big {
                    big = a;
                }
            }
            self.qmax[w] = big;
        }
    }

    /// The left null vector of `P(p_f)`, the matrix of the workspace's last factorization (at a
    /// converged root, nearly singular: `y^H P(p) = 0` there), by three steps of inverse iteration
    /// with the adjoint of its factors; a unit vector, or None without a factorization.
    pub fn left_null_vector(&mut self) -> Option<DVector<C64>> {
        self.factored?;
        let n = self.n;
        let (yr, yi) = (&mut self.rre, &mut self.rim);
        for (i, (r, m)) in yr.iter_mut().zip(yi.iter_mut()).enumerate() {
            *r = 1.0;
            *m = 0.1 * i as f64 / n.max(1) as f64;
        }
        for _ in 0..3 {
            crate::eigen::lu::solve_adjoint_split(&self.jre, &self.jim, n, &self.piv, yr, yi);
            let nrm = yr.iter().zip(yi.iter()).map(|(a, b)| a * a + b * b).sum::<f64>().sqrt();
            if !(nrm > 0.0 && nrm.is_finite()) {
                return None;
            }
            yr.iter_mut().chain(yi.iter_mut()).for_each(|v| *v /= nrm);
        }
        Some(DVector::from_iterator(n, yr.iter().zip(yi.iter()).map(|(&r, &i)| C64::new(r, i))))
    }

    /// The size n of the quadratics this workspace serves.
    pub fn size(&self) -> usize {
        self.n
    }

    /// Newton's method on the bordered system `P(p) x = 0, v^H x = 1` from p0, solved through
    /// the n x n factors of `P(p)` (block elimination of the bordered Jacobian
    /// `[[P(p), P'(p) x], [v^H, 0]]`: with `u = P(p)^-1 P'(p) x` the Newton step is
    /// `x <- u / (v^H u)`, `p <- p - 1 / (v^H u)`, the same iterate as the bordered solve at
    /// the cost of an n x n factorization; `P(p)` is singular only at an eigenvalue, where a
    /// pivot below `eps |P|` is taken as `eps |P|` and u points along the eigenvector, as in
    /// inverse iteration). The first step factors; later steps are chord steps on those factors
    /// (`w = P(p0)^-1 r` for the residual `r = -P(p) x`, then `dp = (v^H w - s) / (v^H u0)`,
    /// `dx = w - dp u0` with `s = 1 - v^H x`: the bordered chord step, an O(n^2) residual and
    /// solve instead of an O(n^3) factorization; near the root the Jacobian hardly changes, and
    /// the chord's rate is of the order of the first step's relative size) as long as each
    /// gains a factor of a hundred, else `P` is factored again.
    ///
    /// Converged after step k when the step d_k is at most `tol |p|`, or when the next step,
    /// estimated from the observed convergence, is: `|d_k|^3 / |d_(k-1)|^2` after a Newton step
    /// (quadratic convergence: `C |d_k|^2` with `C = |d_k| / |d_(k-1)|^2`; for linear
    /// convergence, as at a double root, it is the step itself over the rate, so the test stays
    /// honest), `|d_k| r / (1 - r)` with `r = |d_k| / |d_(k-1)| < 0.5` after a chord step. Returns the eigenvalue, the unit eigenvector and the number of steps, or None
    /// when `max_steps` steps do not converge, a step is not finite, or `v^H u` vanishes (the
    /// bordered Jacobian is singular: not a simple eigenvalue, or v orthogonal to it).
    pub fn root(&mut self, q: &Quadratic, p0: C64, v: &DVector<C64>, tol: f64, max_steps: usize) -> Option<(C64, DVector<C64>, usize)> {
        self.load(q);
        self.root_loaded(p0, v, tol, max_steps)
    }

    /// [`Newton::root`] on the quadratic of the last [`Newton::load`].
    pub fn root_loaded(&mut self, p0: C64, v: &DVector<C64>, tol: f64, max_steps: usize) -> Option<(C64, DVector<C64>, usize)> {
        self.root_from(p0, v, tol, max_steps, false)
    }

    /// [`Newton::root_loaded`] starting with chord steps on the factorization the workspace
    /// holds (made for another iterate, and possibly another quadratic: a root's previous sweep
    /// point or k iteration, see [`Newton::swap_factors`]), when it holds one. The chord steps
    /// converge to the root of the loaded quadratic as Newton's steps do, at a rate of the
    /// order of the change since that factorization; one that gains less than a factor of a
    /// hundred is followed by a Newton step, which factors afresh. An O(n^2) step instead of
    /// an O(n^3) factorization, where the root moved little.
    pub fn root_reusing(&mut self, p0: C64, v: &DVector<C64>, tol: f64, max_steps: usize) -> Option<(C64, DVector<C64>, usize)> {
        self.root_from(p0, v, tol, max_steps, true)
    }

    fn root_from(&mut self, p0: C64, v: &DVector<C64>, tol: f64, max_steps: usize, reuse: bool) -> Option<(C64, DVector<C64>, usize)> {
        let n = self.n;
        if v.len() != n {
            return None;
        }
        let zero = C64::new(0.0, 0.0);
        let vn = v.dotc(v);
        if !(cabs(vn) > 0.0) {
            return None;
        }
        for (xi, vi) in self.x.iter_mut().zip(v.iter()) {
            *xi = *vi / vn;
        }
        let v = v.as_slice();
        let [mre, mim, bre, bim, kre, kim] = &self.q;
        let h = n & !1;
        let mut p = p0;
        let mut last_step = f64::INFINITY;
        // v^H u0 of the last factorization
        let mut vu0 = zero;
        // a chord step reuses the last factorization (P at an earlier iterate)
        let mut chord = false;
        if reuse && self.factored.is_some() {
            vu0 = v.iter().zip(self.ure.iter().zip(&self.uim)).map(|(a, (r, i))| a.conj() * C64::new(*r, *i)).sum();
            chord = (vu0.re != 0.0 || vu0.im != 0.0) && vu0.re.is_finite() && vu0.im.is_finite();
        }
        for it in 0..max_steps {
            let step;
            if chord {
                // w = P(p0)^-1 r with r = -P(p) x, column by column, two rows at a time
                let p2 = p * p;
                let (rre, rim, x) = (&mut self.rre, &mut self.rim, &self.x);
                rre.iter_mut().for_each(|r| *r = 0.0);
                rim.iter_mut().for_each(|r| *r = 0.0);
                let (rp, ip) = (rre.as_mut_ptr(), rim.as_mut_ptr());
                for j in 0..n {
                    let (a2, a1, a0) = (x[j] * p2, x[j] * p, x[j]);
                    let (w2, w1, w0) = (C2::splat(a2.re, a2.im), C2::splat(a1.re, a1.im), C2::splat(a0.re, a0.im));
                    // SAFETY: rows i < n of column j of the n x n buffers, and of the n-vectors
                    // (every buffer of the workspace has its size for n, set in `new`)
                    unsafe {
                        let c = j * n;
                        let (cmr, cmi, cbr, cbi, ckr, cki) = (mre.as_ptr().add(c), mim.as_ptr().add(c), bre.as_ptr().add(c), bim.as_ptr().add(c), kre.as_ptr().add(c), kim.as_ptr().add(c));
                        let mut i = 0;
                        while i < h {
                            let t = C2::read(cmr.add(i), cmi.add(i)).mul(w2).add(C2::read(cbr.add(i), cbi.add(i)).mul(w1)).add(C2::read(ckr.add(i), cki.add(i)).mul(w0));
                            C2::read(rp.add(i), ip.add(i)).sub(t).write(rp.add(i), ip.add(i));
                            i += 2;
                        }
                        if i < n {
                            let t = C64::new(*cmr.add(i), *cmi.add(i)) * a2 + C64::new(*cbr.add(i), *cbi.add(i)) * a1 + C64::new(*ckr.add(i), *cki.add(i)) * a0;
                            *rp.add(i) -= t.re;
                            *ip.add(i) -= t.im;
                        }
                    }
                }
                let s = C64::new(1.0, 0.0) - v.iter().zip(x.iter()).map(|(a, b)| a.conj() * b).sum::<C64>();
                crate::eigen::lu::solve_split(&self.jre, &self.jim, n, &self.piv, &mut self.rre, &mut self.rim);
                let vw: C64 = v.iter().zip(self.rre.iter().zip(&self.rim)).map(|(a, (r, i))| a.conj() * C64::new(*r, *i)).sum();
                step = (vw - s) / vu0;
                for (i, xi) in self.x.iter_mut().enumerate() {
                    *xi += C64::new(self.rre[i] - step.re * self.ure[i] + step.im * self.uim[i], self.rim[i] - step.re * self.uim[i] - step.im * self.ure[i]);
                }
            } else {
                // P(p) into the factors' buffers and c = P'(p) x = (2 p M + B) x beside it:
                // u = M p, t = u + B, P = t p + K, P' = t + u
                let (jre, jim, x) = (&mut self.jre, &mut self.jim, &self.x);
                let (cre, cim) = (&mut self.ure, &mut self.uim);
                cre.iter_mut().for_each(|r| *r = 0.0);
                cim.iter_mut().for_each(|r| *r = 0.0);
                let pp = C2::splat(p.re, p.im);
                let (jr, ji, cr, ci) = (jre.as_mut_ptr(), jim.as_mut_ptr(), cre.as_mut_ptr(), cim.as_mut_ptr());
                for j in 0..n {
                    let xj = x[j];
                    let xx = C2::splat(xj.re, xj.im);
                    // SAFETY: as in the chord step
                    unsafe {
                        let c = j * n;
                        let (cmr, cmi, cbr, cbi, ckr, cki) = (mre.as_ptr().add(c), mim.as_ptr().add(c), bre.as_ptr().add(c), bim.as_ptr().add(c), kre.as_ptr().add(c), kim.as_ptr().add(c));
                        let (jr, ji) = (jr.add(c), ji.add(c));
                        let mut i = 0;
                        while i < h {
                            let u = C2::read(cmr.add(i), cmi.add(i)).mul(pp);
                            let t = u.add(C2::read(cbr.add(i), cbi.add(i)));
                            t.mul(pp).add(C2::read(ckr.add(i), cki.add(i))).write(jr.add(i), ji.add(i));
                            C2::read(cr.add(i), ci.add(i)).add(t.add(u).mul(xx)).write(cr.add(i), ci.add(i));
                            i += 2;
                        }
                        if i < n {
                            let u = C64::new(*cmr.add(i), *cmi.add(i)) * p;
                            let t = u + C64::new(*cbr.add(i), *cbi.add(i));
                            let pij = t * p + C64::new(*ckr.add(i), *cki.add(i));
                            *jr.add(i) = pij.re;
                            *ji.add(i) = pij.im;
                            let d = (t + u) * xj;
                            *cr.add(i) += d.re;
                            *ci.add(i) += d.im;
                        }
                    }
                }
                let ap = cabs(p);
                let scale = (self.qmax[0] * ap + self.qmax[1]) * ap + self.qmax[2];
                if !scale.is_finite() {
                    return None;
                }
                self.factored = None;
                crate::eigen::lu::factor_split(jre, jim, n, &mut self.piv, (f64::EPSILON * scale).max(f64::MIN_POSITIVE));
                crate::eigen::lu::solve_split(&self.jre, &self.jim, n, &self.piv, &mut self.ure, &mut self.uim);
                vu0 = v.iter().zip(self.ure.iter().zip(&self.uim)).map(|(a, (r, i))| a.conj() * C64::new(*r, *i)).sum();
                if !((vu0.re != 0.0 || vu0.im != 0.0) && vu0.re.is_finite() && vu0.im.is_finite()) {
                    return None;
                }
                self.factored = self.ure.iter().chain(&self.uim).all(|u| u.is_finite()).then_some(p);
                let inv = C64::new(1.0, 0.0) / vu0;
                step = -inv;
                for (i, xi) in self.x.iter_mut().enumerate() {
                    *xi = C64::new(self.ure[i], self.uim[i]) * inv;
                }
            }
            p += step;
            if !(p.re.is_finite() && p.im.is_finite()) {
                return None;
            }
            let d = cabs(step);
            // (comparisons: f64::max and min are calls in wasm)
            let ap = cabs(p);
            let size = if ap > 1e-300 { ap } else { 1e-300 };
            // the next step's size: quadratic convergence after a Newton step, linear at the
            // observed rate after a chord step
            let rate = d / last_step;
            let next = if it == 0 || !(last_step > 0.0) {
                f64::INFINITY
            } else if chord {
                if rate < 0.5 { d * rate / (1.0 - rate) } else { f64::INFINITY }
            } else {
                d * d * d / (last_step * last_step)
            };
            if d <= tol * size || next <= tol * size {
                let nrm = self.x.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
                if !(nrm > 0.0 && nrm.is_finite()) {
                    return None;
                }
                return Some((p, DVector::from_iterator(n, self.x.iter().map(|z| z / nrm)), it + 1));
            }
            // after a Newton step try the chord; a chord step that gained less than a factor
            // of a hundred is followed by a Newton step
            chord = !chord || rate < 0.01;
            last_step = d;
        }
        None
    }
}
