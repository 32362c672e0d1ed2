//! Karpel's minimum-state approximation (Karpel, J. Aircraft 19(3), 1982; Tiffany and Adams,
//! NASA TP-2776, 1988):
//!
//! `Q(s) ~ A0 + A1 s + A2 s^2 + D (s I - R)^-1 E s`, s = p b / V (s = ik on the axis),
//!
//! with R = -diag(gamma_1 .. gamma_N) (N aerodynamic states shared by every mode), D n x N,
//! E N x ncols, all real. Fitted by the iterated double least squares: with D fixed the fit is
//! linear in E (and A0, A1, A2); with E fixed it is linear in D (and A0, A1, A2). The two steps
//! alternate until the fit error stops decreasing.
//!
//! A0, A1, A2 are eliminated from both steps by projecting every entry's equations onto the
//! complement of the span of {1, ik, (ik)^2} (the same projector for every entry), so each step
//! is one small least-squares problem with many right-hand sides; they are recovered at the end
//! entry by entry. The equations at each tabular k carry the weight of the Padé fit
//! ([`super::pade_weights`]), so the error is relative to the size of Q at each k.

use super::{fit_points, ExactPoint, Window};
use crate::error::{Error, Result};
use crate::model::{AeroBlock, Model};
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;

/// At most this many double least-squares iterations (each an E step and a D step).
pub const MS_MAX_ITERATIONS: usize = 2000;

/// The iteration stops when one iteration lowers the weighted squared error by less than this
/// fraction.
pub const MS_TOL: f64 = 1e-5;

/// Default number of aerodynamic states (the study in docs/methods.md: 12 had the smallest
/// worst-case error of 2, 4, 6, 8, 10, 12 over the accuracy cases).
pub const MS_DEFAULT_STATES: usize = 12;

/// A minimum-state fit.
#[derive(Debug, Clone)]
pub struct MinStateFit {
    /// A0, A1, A2, each n x ncols.
    pub a: [DMatrix<f64>; 3],
    /// D, n x N.
    pub d: DMatrix<f64>,
    /// E, N x ncols.
    pub e: DMatrix<f64>,
    /// The aerodynamic roots gamma_j > 0 (R = -diag(gamma), in k units).
    pub gammas: Vec<f64>,
    /// The fit range `[k_min, k_max]`.
    pub range: Window,
    /// Double least-squares iterations run.
    pub iterations: usize,
    /// The iteration met [`MS_TOL`] before [`MS_MAX_ITERATIONS`].
    pub converged: bool,
    /// Weighted rms fit error over the range: `sqrt(sum_k w_k^2 |Q_fit - Q|_F^2 / sum_k w_k^2 |Q|_F^2)`
    /// (w_k = 1 / |Q(k)|_F, so this is the rms of the relative error per k).
    pub error: f64,
}

/// Default aerodynamic roots: Tiffany and Adams' spacing on the range top (as the Padé lags,
/// [`super::default_lags`]).
pub fn default_gammas(kmax: f64, n: usize) -> Vec<f64> {
    super::default_lags(&[kmax], n)
}

/// Minimum-norm least squares by SVD (singular values below 1e-12 of the largest dropped), for
/// the alternating steps, whose systems are rank deficient while some rows of D or E are zero.
fn lstsq_min_norm(a: &DMatrix<f64>, b: &DMatrix<f64>) -> std::result::Result<DMatrix<f64>, String> {
    let svd = super::svd_capped(a.clone(), true, true)?;
    let smax = svd.singular_values.max();
    svd.solve(b, 1e-12 * smax).map_err(|e| e.to_string())
}

/// Fit the minimum-state form with `nstates` aerodynamic states over the tabular k of a block
/// inside `range` (all k when None). `gammas`: the aerodynamic roots, or [`default_gammas`] on
/// the range top.
pub fn minstate(model: &Model, block: &AeroBlock, nstates: usize, gammas: Option<&[f64]>, range: Option<Window>) -> Result<MinStateFit> {
    minstate_points(model, block, nstates, gammas, range, &[])
}

/// [`minstate`], also passing through exact points (to about 1e-6, by
/// [`super::EXACT_WEIGHT`]).
pub fn minstate_points(model: &Model, block: &AeroBlock, nstates: usize, gammas: Option<&[f64]>, range: Option<Window>, exact: &[ExactPoint]) -> Result<MinStateFit> {
    let fail = |message: String| Error::Fit { mode: 0, name: "all rows (minimum-state)".into(), message };
    if nstates == 0 || nstates > 64 {
        return Err(Error::Settings(format!("minimum-state with {nstates} aerodynamic states; 1 to 64 are supported")));
    }
    let full = (block.k[0], block.k[block.k.len() - 1]);
    let range = range.unwrap_or(full);
    if !(range.0.is_finite() && range.1.is_finite() && range.1 > range.0) {
        return Err(Error::Settings(format!("minimum-state fit range [{}, {}] is not an increasing pair of finite numbers", range.0, range.1)));
    }
    let gammas: Vec<f64> = match gammas {
        Some(g) => {
            if g.len() != nstates {
                return Err(Error::Settings(format!("{} aerodynamic roots given for {nstates} minimum-state states", g.len())));
            }
            g.to_vec()
        }
        None => default_gammas(range.1, nstates),
    };
    if let Some(g) = gammas.iter().find(|g| !(g.is_finite() && **g > 0.0)) {
        return Err(Error::Settings(format!("aerodynamic root {g} must be a positive number")));
    }
    let (ks, qs, w) = fit_points(block, range, exact);
    let m = ks.len();
    if super::count_in_window(&block.k, range) < 3 {
        return Err(Error::Settings(format!("minimum-state fit range [{}, {}] holds {} tabular k; at least 3 are needed", range.0, range.1, super::count_in_window(&block.k, range))));
    }
    let n = model.n();
    let nc = model.ncols();
    let ns = nstates;
    let rows = 2 * m;
    // weighted basis of A0, A1, A2 (real and imaginary parts stacked per k)
    let basis = DMatrix::from_fn(rows, 3, |r, c| {
        let k = ks[r / 2];
        let re = r % 2 == 0;
        w[r / 2]
            * match (c, re) {
                (0, true) => 1.0,
                (1, false) => k,
                (2, true) => -k * k,
                _ => 0.0,
            }
    });
    // projector onto the complement of the basis: P = I - B B^+
    // (singular values below 1e-14 of the largest dropped: the weights 1 / |Q| set the scale)
    let bsvd = super::svd_capped(basis.clone(), true, true).map_err(fail)?;
    let bsmax = bsvd.singular_values.max();
    let bpinv = bsvd.pseudo_inverse(1e-14 * bsmax).map_err(|e| fail(e.to_string()))?;
    let proj = DMatrix::<f64>::identity(rows, rows) - &basis * &bpinv;
    // weighted lag functions ik / (ik + gamma) per state, stacked like the basis
    let lag = DMatrix::from_fn(rows, ns, |r, j| {
        let k = ks[r / 2];
        let g = gammas[j];
        let d = k * k + g * g;
        w[r / 2] * if r % 2 == 0 { k * k / d } else { k * g / d }
    });
    let plag = &proj * &lag;
    // weighted data per entry (i, c): a column of `rows`
    let data = |i: usize, c: usize| -> nalgebra::DVector<f64> {
        nalgebra::DVector::from_fn(rows, |r, _| {
            let z = qs[r / 2][(i, c)];
            w[r / 2] * if r % 2 == 0 { z.re } else { z.im }
        })
    };
    let pdata: Vec<Vec<nalgebra::DVector<f64>>> = (0..n).map(|i| (0..nc).map(|c| &proj * data(i, c)).collect()).collect();
    let total: f64 = (0..n).flat_map(|i| (0..nc).map(move |c| (i, c))).map(|(i, c)| data(i, c).norm_squared()).sum();
    if !(total > 0.0 && total.is_finite()) {
        return Err(fail("the table is zero or not finite over the fit range".into()));
    }
    // Both steps through their normal equations, which the projected structure makes small:
    // with Lp = P L and S = Lp^T P Q (N x n nc, computed once),
    //   E step: ((Lp^T Lp) o (D^T D)) E = [sum_i D_ij S_j,(i,c)]_jc
    //   D step: ((Lp^T Lp) o (E E^T)) D^T = [sum_c E_jc S_j,(i,c)]_ji
    // (o the entrywise product), each solved by a pseudo-inverse that drops singular values
    // below 1e-12 of the largest (rows of D or E may be zero at the start).
    let ll = plag.transpose() * &plag;
    let mut sm = DMatrix::<f64>::zeros(ns, n * nc);
    for i in 0..n {
        for c in 0..nc {
            let col = plag.transpose() * &pdata[i][c];
            sm.set_column(i * nc + c, &col);
        }
    }
    let pq2: f64 = pdata.iter().flatten().map(|v| v.norm_squared()).sum();
    let solve_sym = |a: DMatrix<f64>, b: DMatrix<f64>| -> std::result::Result<DMatrix<f64>, String> { lstsq_min_norm(&a, &b) };
    // start: D cycles through the identity (state j drives row j mod n)
    let mut d = DMatrix::from_fn(n, ns, |i, j| if j % n == i { 1.0 } else { 0.0 });
    let mut e = DMatrix::<f64>::zeros(ns, nc);
    let mut last = f64::INFINITY;
    let mut iterations = 0;
    let mut converged = false;
    let mut best = (d.clone(), e.clone());
    for it in 1..=MS_MAX_ITERATIONS {
        iterations = it;
        let ae = ll.component_mul(&(d.transpose() * &d));
        let be = DMatrix::from_fn(ns, nc, |j, c| (0..n).map(|i| d[(i, j)] * sm[(j, i * nc + c)]).sum::<f64>());
        e = solve_sym(ae, be).map_err(fail)?;
        let ad = ll.component_mul(&(&e * e.transpose()));
        let bd = DMatrix::from_fn(ns, n, |j, i| (0..nc).map(|c| e[(j, c)] * sm[(j, i * nc + c)]).sum::<f64>());
        let dt = solve_sym(ad.clone(), bd.clone()).map_err(fail)?;
        // residual of the projected equations: |PQ|^2 - 2 tr(D B_D) + tr(D A_D D^T)
        let r = pq2 - 2.0 * dt.component_mul(&bd).sum() + (&ad * &dt).component_mul(&dt).sum();
        d = dt.transpose();
        // D E is unchanged by scaling column j of D and row j of E inversely: keep D's columns
        // at unit size
        for j in 0..ns {
            let s = d.column(j).amax();
            if s > 0.0 && s.is_finite() {
                d.column_mut(j).scale_mut(1.0 / s);
                e.row_mut(j).scale_mut(s);
            }
        }
        if !r.is_finite() {
            return Err(fail(format!("the double least squares diverged at iteration {it}")));
        }
        if last.is_finite() && r > last {
            // the error rose (round-off in the truncated pseudo-inverse): keep the better pair
            d = best.0.clone();
            e = best.1.clone();
            converged = true;
            break;
        }
        let stop = last.is_finite() && last - r <= MS_TOL * last.abs().max(1e-300);
        best = (d.clone(), e.clone());
        if stop {
            converged = true;
            break;
        }
        last = r;
    }
    // A0, A1, A2 entry by entry: the basis fit of the data minus the lag part
    let mut a = [DMatrix::zeros(n, nc), DMatrix::zeros(n, nc), DMatrix::zeros(n, nc)];
    for i in 0..n {
        for c in 0..nc {
            let coef = nalgebra::DVector::from_fn(ns, |j, _| d[(i, j)] * e[(j, c)]);
            let x = &bpinv * (data(i, c) - &lag * coef);
            for t in 0..3 {
                a[t][(i, c)] = x[t];
            }
        }
    }
    let mut fit = MinStateFit { a, d, e, gammas, range, iterations, converged, error: 0.0 };
    let mut num = 0.0;
    let mut den = 0.0;
    // the error over the tabular k only (the exact point, when there is one, is last)
    let tabular = super::count_in_window(&block.k, range);
    let wt = super::pade_weights(block);
    for t in (0..block.k.len()).filter(|&t| super::in_window(block.k[t], range)).take(tabular) {
        let diff = fit.eval(block.k[t]) - &block.q[t];
        num += wt[t] * wt[t] * diff.iter().map(|z| z.norm_sqr()).sum::<f64>();
        den += wt[t] * wt[t] * block.q[t].iter().map(|z| z.norm_sqr()).sum::<f64>();
    }
    fit.error = (num / den).sqrt();
    Ok(fit)
}

impl MinStateFit {
    /// Number of aerodynamic states.
    pub fn states(&self) -> usize {
        self.gammas.len()
    }
    /// Q(s) at a complex nondimensional Laplace variable s = p b / V.
    pub fn eval_s(&self, s: C64) -> DMatrix<C64> {
        let c = |m: &DMatrix<f64>| m.map(|x| C64::new(x, 0.0));
        let mut out = c(&self.a[0]) + c(&self.a[1]) * s + c(&self.a[2]) * (s * s);
        let (n, nc) = (self.d.nrows(), self.e.ncols());
        for (j, &g) in self.gammas.iter().enumerate() {
            let f = s / (s + g);
            for i in 0..n {
                let dij = self.d[(i, j)];
                if dij == 0.0 {
                    continue;
                }
                for col in 0..nc {
                    out[(i, col)] += f * (dij * self.e[(j, col)]);
                }
            }
        }
        out
    }
    /// Q(k).
    pub fn eval(&self, k: f64) -> DMatrix<C64> {
        self.eval_s(C64::new(0.0, k))
    }
    /// One entry Q_ij(k).
    pub fn eval_entry(&self, i: usize, j: usize, k: f64) -> C64 {
        super::rational_entry(&self.a, &self.gammas, |t| self.d[(i, t)] * self.e[(t, j)], i, j, C64::new(0.0, k))
    }
}
