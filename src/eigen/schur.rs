//! Complex Schur decomposition `A = Z T Z^H` (T upper triangular, Z unitary) by balancing,
//! Householder reduction to Hessenberg form and the shifted QR algorithm with Wilkinson
//! shifts, plus eigenvectors of A by back-substitution on T.
//!
//! Written here instead of taken from nalgebra so that the eigenvalue-only path can skip the
//! accumulation of Z (the live page needs eigenvalues at every sweep point and eigenvectors
//! only of the few roots it tracks) and so that convergence failures become errors, not
//! silent garbage.

use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as C64;

#[inline]
fn abs1(z: C64) -> f64 {
    z.re.abs() + z.im.abs()
}

/// A Schur decomposition of a balanced matrix: `D^-1 A D = Z T Z^H`.
#[derive(Debug, Clone)]
pub struct Schur {
    /// Unitary Schur vectors (of the balanced matrix).
    pub z: DMatrix<C64>,
    /// Upper triangular factor.
    pub t: DMatrix<C64>,
    /// Diagonal balancing scale D (powers of 2).
    pub scale: Vec<f64>,
}

/// Eigenvalues of a complex square matrix (no vectors).
pub fn eigenvalues(a: DMatrix<C64>) -> Result<Vec<C64>> {
    let mut h = a;
    check_finite(&h)?;
    balance(&mut h);
    hessenberg(&mut h, None);
    qr_iterate(&mut h, None)?;
    Ok((0..h.nrows()).map(|i| h[(i, i)]).collect())
}

/// Full Schur decomposition of the balanced matrix.
pub fn decompose(a: DMatrix<C64>) -> Result<Schur> {
    let n = a.nrows();
    let mut h = a;
    check_finite(&h)?;
    let scale = balance(&mut h);
    let mut z = DMatrix::<C64>::identity(n, n);
    hessenberg(&mut h, Some(&mut z));
    qr_iterate(&mut h, Some(&mut z))?;
    for j in 0..n {
        for i in j + 1..n {
            h[(i, j)] = C64::new(0.0, 0.0);
        }
    }
    Ok(Schur { z, t: h, scale })
}

impl Schur {
    /// Eigenvalues (the diagonal of T).
    pub fn eigenvalues(&self) -> Vec<C64> {
        (0..self.t.nrows()).map(|i| self.t[(i, i)]).collect()
    }

    /// Right eigenvectors of the original matrix (columns, unit 2-norm), in the order of
    /// [`Schur::eigenvalues`], by back-substitution on T.
    pub fn eigenvectors(&self) -> DMatrix<C64> {
        let n = self.t.nrows();
        let t = &self.t;
        let tnorm = t.iter().fold(0.0f64, |s, z| s.max(abs1(*z)));
        let smin = (f64::EPSILON * tnorm).max(f64::MIN_POSITIVE * 1e10);
        let mut out = DMatrix::<C64>::zeros(n, n);
        let mut y = vec![C64::new(0.0, 0.0); n];
        for k in 0..n {
            let lam = t[(k, k)];
            for v in y.iter_mut() {
                *v = C64::new(0.0, 0.0);
            }
            y[k] = C64::new(1.0, 0.0);
            for i in (0..k).rev() {
                let mut s = C64::new(0.0, 0.0);
                for j in i + 1..=k {
                    s += t[(i, j)] * y[j];
                }
                let mut d = t[(i, i)] - lam;
                if abs1(d) < smin {
                    d = C64::new(smin, 0.0);
                }
                y[i] = -s / d;
                let big = abs1(y[i]);
                if big > 1e100 {
                    for v in y[..=k].iter_mut() {
                        *v /= big;
                    }
                }
            }
            // v = D Z y
            let mut norm = 0.0;
            for r in 0..n {
                let mut s = C64::new(0.0, 0.0);
                for j in 0..=k {
                    s += self.z[(r, j)] * y[j];
                }
                s *= self.scale[r];
                out[(r, k)] = s;
                norm += s.norm_sqr();
            }
            let norm = norm.sqrt();
            if norm > 0.0 {
                for r in 0..n {
                    out[(r, k)] /= norm;
                }
            }
        }
        out
    }
}

fn check_finite(a: &DMatrix<C64>) -> Result<()> {
    if a.nrows() != a.ncols() {
        return Err(Error::Numeric(format!("eigenproblem of a non-square {}x{} matrix", a.nrows(), a.ncols())));
    }
    if a.iter().any(|z| !z.re.is_finite() || !z.im.is_finite()) {
        return Err(Error::Numeric("the eigenproblem matrix has a non-finite entry".into()));
    }
    Ok(())
}

/// Parlett-Reinsch balancing with powers of two: A <- D^-1 A D. Returns D.
fn balance(a: &mut DMatrix<C64>) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0; n];
    let radix = 2.0f64;
    let mut converged = false;
    let mut sweeps = 0;
    while !converged && sweeps < 100 {
        sweeps += 1;
        converged = true;
        for i in 0..n {
            let mut c = 0.0;
            let mut r = 0.0;
            for j in 0..n {
                if j != i {
                    c += abs1(a[(j, i)]);
                    r += abs1(a[(i, j)]);
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let mut cc = c;
            let mut g = r / radix;
            while cc < g {
                f *= radix;
                cc *= radix * radix;
            }
            g = r * radix;
            while cc > g {
                f /= radix;
                cc /= radix * radix;
            }
            if (cc + r) / f < 0.95 * s {
                converged = false;
                d[i] *= f;
                for j in 0..n {
                    a[(i, j)] /= f;
                }
                for j in 0..n {
                    a[(j, i)] *= f;
                }
            }
        }
    }
    d
}

/// Reduce to upper Hessenberg form by Householder reflectors P = I - 2 u u^H / (u^H u). The
/// loops run down columns (the storage order).
fn hessenberg(am: &mut DMatrix<C64>, mut zm: Option<&mut DMatrix<C64>>) {
    let n = am.nrows();
    if n < 3 {
        return;
    }
    let zero = C64::new(0.0, 0.0);
    let a = am.as_mut_slice();
    let mut u = vec![zero; n];
    let mut s = vec![zero; n];
    // right update of the rows of m (column-major n x n): m <- m - f (m u) u^H over columns lo..n
    let right = |m: &mut [C64], u: &[C64], s: &mut [C64], lo: usize, f: f64| {
        s.iter_mut().for_each(|v| *v = zero);
        for c in lo..n {
            let uc = u[c];
            for (acc, x) in s.iter_mut().zip(&m[c * n..c * n + n]) {
                *acc += *x * uc;
            }
        }
        for c in lo..n {
            let t = u[c].conj() * f;
            for (x, acc) in m[c * n..c * n + n].iter_mut().zip(s.iter()) {
                *x -= *acc * t;
            }
        }
    };
    for j in 0..n - 2 {
        let m = j + 1;
        let col = &a[j * n..j * n + n];
        let xnorm2: f64 = col[m..].iter().map(|z| z.norm_sqr()).sum();
        let tail: f64 = xnorm2 - col[m].norm_sqr();
        if tail <= 0.0 {
            continue;
        }
        let xnorm = xnorm2.sqrt();
        let alpha = col[m];
        let phase = if alpha.norm() > 0.0 { alpha / alpha.norm() } else { C64::new(1.0, 0.0) };
        u[m..].copy_from_slice(&col[m..]);
        u[m] += phase * xnorm;
        let uu: f64 = u[m..].iter().map(|z| z.norm_sqr()).sum();
        let f = 2.0 / uu;
        // left: rows m..n, columns j..n
        for c in j..n {
            let cm = &mut a[c * n + m..c * n + n];
            let mut t = zero;
            for (x, ur) in cm.iter().zip(&u[m..]) {
                t += ur.conj() * *x;
            }
            t *= f;
            for (x, ur) in cm.iter_mut().zip(&u[m..]) {
                *x -= *ur * t;
            }
        }
        // right: all rows, columns m..n
        right(a, &u, &mut s, m, f);
        if let Some(z) = zm.as_deref_mut() {
            right(z.as_mut_slice(), &u, &mut s, m, f);
        }
        for r in m + 1..n {
            a[j * n + r] = zero;
        }
        for v in u[m..].iter_mut() {
            *v = zero;
        }
    }
}

/// Givens rotation [c s; -conj(s) c] with c real that zeroes b in (a, b).
#[inline]
fn givens(a: C64, b: C64) -> (f64, C64) {
    let na2 = a.norm_sqr();
    let nb2 = b.norm_sqr();
    if nb2 == 0.0 && b == C64::new(0.0, 0.0) {
        return (1.0, C64::new(0.0, 0.0));
    }
    let r2 = na2 + nb2;
    if r2.is_finite() && r2 > 1e-280 && (na2 == 0.0 || na2 > 1e-280) && (nb2 > 1e-280) {
        // no overflow or underflow in the squares: no hypot needed
        if na2 == 0.0 {
            return (0.0, b.conj() / nb2.sqrt());
        }
        let na = na2.sqrt();
        let r = r2.sqrt();
        return (na / r, (a / na) * b.conj() / r);
    }
    let na = a.norm();
    let nb = b.norm();
    if nb == 0.0 {
        return (1.0, C64::new(0.0, 0.0));
    }
    if na == 0.0 {
        return (0.0, (b.conj()) / nb);
    }
    let r = na.hypot(nb);
    let c = na / r;
    let s = (a / na) * b.conj() / r;
    (c, s)
}

/// Shifted QR iteration on an upper Hessenberg matrix until it is triangular.
fn qr_iterate(hm: &mut DMatrix<C64>, mut zm: Option<&mut DMatrix<C64>>) -> Result<()> {
    let n = hm.nrows();
    if n == 0 {
        return Ok(());
    }
    let full = zm.is_some();
    let eps = f64::EPSILON;
    let h = hm.as_mut_slice();
    let at = |i: usize, j: usize| j * n + i;
    let mut hi = n - 1;
    let mut iter = 0usize;
    let mut total = 0usize;
    let mut rots: Vec<(f64, C64)> = vec![(1.0, C64::new(0.0, 0.0)); n];
    while hi > 0 {
        // find the start l of the unreduced block ending at hi
        let mut l = hi;
        while l > 0 {
            let s = abs1(h[at(l, l)]) + abs1(h[at(l - 1, l - 1)]);
            let s = if s == 0.0 { 1.0 } else { s };
            if abs1(h[at(l, l - 1)]) <= eps * s {
                h[at(l, l - 1)] = C64::new(0.0, 0.0);
                break;
            }
            l -= 1;
        }
        if l == hi {
            hi -= 1;
            iter = 0;
            continue;
        }
        iter += 1;
        total += 1;
        if total > 100 * n.max(10) {
            return Err(Error::Numeric(format!("QR iteration did not converge for a {n}x{n} eigenproblem")));
        }
        // shift
        let shift = if iter % 11 == 10 {
            // exceptional shift
            h[at(hi, hi)] + C64::new(0.75 * abs1(h[at(hi, hi - 1)]), 0.0)
        } else {
            let a = h[at(hi - 1, hi - 1)];
            let b = h[at(hi - 1, hi)];
            let c = h[at(hi, hi - 1)];
            let d = h[at(hi, hi)];
            let half = (a - d) * 0.5;
            let disc = (half * half + b * c).sqrt();
            let l1 = d - b * c / (half + disc);
            let l2 = d - b * c / (half - disc);
            let pick = |x: C64| if x.re.is_finite() && x.im.is_finite() { x } else { d };
            let (l1, l2) = (pick(l1), pick(l2));
            if (l1 - d).norm_sqr() <= (l2 - d).norm_sqr() { l1 } else { l2 }
        };
        for i in l..=hi {
            h[at(i, i)] -= shift;
        }
        let col_end = if full { n } else { hi + 1 };
        let row_start = if full { 0 } else { l };
        for k in l..hi {
            let (c, s) = givens(h[at(k, k)], h[at(k + 1, k)]);
            rots[k] = (c, s);
            let sc = -s.conj();
            for j in k..col_end {
                let pair = &mut h[j * n + k..j * n + k + 2];
                let x = pair[0];
                let y = pair[1];
                pair[0] = x * c + s * y;
                pair[1] = sc * x + y * c;
            }
            h[at(k + 1, k)] = C64::new(0.0, 0.0);
        }
        for k in l..hi {
            let (c, s) = rots[k];
            let rend = (k + 2).min(hi + 1);
            let (sc, ms) = (s.conj(), -s);
            let (left, right) = h.split_at_mut((k + 1) * n);
            let ck = &mut left[k * n + row_start..k * n + rend];
            let ck1 = &mut right[row_start..rend];
            for (x, y) in ck.iter_mut().zip(ck1.iter_mut()) {
                let (xv, yv) = (*x, *y);
                *x = xv * c + yv * sc;
                *y = xv * ms + yv * c;
            }
            if let Some(z) = zm.as_deref_mut() {
                let z = z.as_mut_slice();
                let (left, right) = z.split_at_mut((k + 1) * n);
                for (x, y) in left[k * n..k * n + n].iter_mut().zip(right[..n].iter_mut()) {
                    let (xv, yv) = (*x, *y);
                    *x = xv * c + yv * sc;
                    *y = xv * ms + yv * c;
                }
            }
        }
        for i in l..=hi {
            h[at(i, i)] += shift;
        }
    }
    Ok(())
}

/// Null vector of a (nearly) singular square matrix by inverse iteration with a partially
/// pivoted LU ([`super::lu`]); returns a unit vector x with P x small.
pub fn null_vector(p: &DMatrix<C64>) -> DVector<C64> {
    let n = p.nrows();
    let (mut re, mut im): (Vec<f64>, Vec<f64>) = p.iter().map(|z| (z.re, z.im)).unzip();
    let norm = p.iter().fold(0.0f64, |s, z| s.max(abs1(*z)));
    let tiny = (f64::EPSILON * norm).max(f64::MIN_POSITIVE * 1e10);
    let mut piv = vec![0usize; n];
    super::lu::factor_split(&mut re, &mut im, n, &mut piv, tiny);
    // start vector: ones with a small twist so that it is not orthogonal to the null space
    let mut xr = vec![1.0; n];
    let mut xi: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 / n.max(1) as f64).collect();
    for _ in 0..3 {
        super::lu::solve_split(&re, &im, n, &piv, &mut xr, &mut xi);
        let nrm = xr.iter().zip(&xi).map(|(a, b)| a * a + b * b).sum::<f64>().sqrt();
        if !(nrm.is_finite()) || nrm == 0.0 {
            return DVector::from_element(n, C64::new(1.0, 0.0));
        }
        xr.iter_mut().chain(xi.iter_mut()).for_each(|v| *v /= nrm);
    }
    DVector::from_iterator(n, xr.into_iter().zip(xi).map(|(r, i)| C64::new(r, i)))
}
