//! LU decomposition with partial pivoting `P A = L U` of a complex square matrix, in place in
//! column-major buffers of its real and imaginary parts that the caller owns and reuses (no
//! allocation per factorization).
//!
//! The loops run down columns, the order in which the buffer is stored, so that the update of
//! the trailing matrix streams through memory; this is what makes the n x n solves of the
//! sweep engine (Newton steps, inverse iteration) cheap next to a full eigensolve.

use super::simd::C2;
use num_complex::Complex64 as C64;

/// Factor the n x n column-major matrix held as separate real and imaginary parts in place (L
/// below the diagonal with a unit diagonal, U on and above it) with row interchanges recorded
/// in `piv`; the trailing update runs two rows at a time ([`super::simd`]). A pivot smaller
/// than `tiny` in the 1-norm of its entry is replaced by `tiny` (the matrix is singular to
/// working precision; inverse iteration wants exactly that). Returns false when a pivot was
/// replaced.
///
/// The loops index the buffers directly, their bounds checked once on entry: these systems are
/// about 10 x 10, where a bounds check and a slice per column cost as much as the column's
/// arithmetic.
pub fn factor_split(re: &mut [f64], im: &mut [f64], n: usize, piv: &mut [usize], tiny: f64) -> bool {
    assert!(re.len() >= n * n && im.len() >= n * n && piv.len() >= n);
    let (pr, pi) = (re.as_mut_ptr(), im.as_mut_ptr());
    let mut regular = true;
    // SAFETY: every index below is c * n + r with c, r < n, inside both buffers (checked above)
    unsafe {
        for k in 0..n {
            let col = k * n;
            let mut best = k;
            let mut bv = (*pr.add(col + k)).abs() + (*pi.add(col + k)).abs();
            for r in k + 1..n {
                let v = (*pr.add(col + r)).abs() + (*pi.add(col + r)).abs();
                if v > bv {
                    bv = v;
                    best = r;
                }
            }
            piv[k] = best;
            if best != k {
                for c in 0..n {
                    std::ptr::swap(pr.add(c * n + k), pr.add(c * n + best));
                    std::ptr::swap(pi.add(c * n + k), pi.add(c * n + best));
                }
            }
            if !(bv >= tiny) {
                *pr.add(col + k) = tiny;
                *pi.add(col + k) = 0.0;
                regular = false;
            }
            let inv = C64::new(1.0, 0.0) / C64::new(*pr.add(col + k), *pi.add(col + k));
            for r in k + 1..n {
                let (a, b) = (*pr.add(col + r), *pi.add(col + r));
                *pr.add(col + r) = a * inv.re - b * inv.im;
                *pi.add(col + r) = a * inv.im + b * inv.re;
            }
            for c in k + 1..n {
                let cc = c * n;
                let (tr, ti) = (*pr.add(cc + k), *pi.add(cc + k));
                if tr != 0.0 || ti != 0.0 {
                    axpy_raw(pr.add(cc), pi.add(cc), pr.add(col), pi.add(col), k + 1, n, tr, ti);
                }
            }
        }
    }
    regular
}

/// Solve `A x = b` in place with the factors from [`factor_split`] (b as real and imaginary
/// parts).
pub fn solve_split(re: &[f64], im: &[f64], n: usize, piv: &[usize], br: &mut [f64], bi: &mut [f64]) {
    assert!(re.len() >= n * n && im.len() >= n * n && piv.len() >= n && br.len() >= n && bi.len() >= n);
    for k in 0..n {
        if piv[k] != k {
            br.swap(k, piv[k]);
            bi.swap(k, piv[k]);
        }
    }
    let (pr, pi, xr, xi) = (re.as_ptr(), im.as_ptr(), br.as_mut_ptr(), bi.as_mut_ptr());
    // SAFETY: indices c * n + r and r with c, r < n, inside the buffers (checked above)
    unsafe {
        for k in 0..n {
            let (tr, ti) = (*xr.add(k), *xi.add(k));
            if tr != 0.0 || ti != 0.0 {
                axpy_raw(xr, xi, pr.add(k * n), pi.add(k * n), k + 1, n, tr, ti);
            }
        }
        for k in (0..n).rev() {
            let q = C64::new(*xr.add(k), *xi.add(k)) / C64::new(*pr.add(k * n + k), *pi.add(k * n + k));
            *xr.add(k) = q.re;
            *xi.add(k) = q.im;
            if q.re != 0.0 || q.im != 0.0 {
                axpy_raw(xr, xi, pr.add(k * n), pi.add(k * n), 0, k, q.re, q.im);
            }
        }
    }
}

/// `d[r] -= l[r] t` for rows `from..to` of a complex column d and a column l, as real and
/// imaginary parts, two rows at a time ([`super::simd`]), the odd row last.
///
/// # Safety
/// Rows `from..to` of the four columns are valid (d for writes), and d does not overlap l.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
unsafe fn axpy_raw(dr: *mut f64, di: *mut f64, lr: *const f64, li: *const f64, from: usize, to: usize, tr: f64, ti: f64) {
    let t = C2::splat(tr, ti);
    let mut r = from;
    unsafe {
        while r + 1 < to {
            C2::read(dr.add(r), di.add(r)).sub(C2::read(lr.add(r), li.add(r)).mul(t)).write(dr.add(r), di.add(r));
            r += 2;
        }
        if r < to {
            let (a, b) = (*lr.add(r), *li.add(r));
            *dr.add(r) -= a * tr - b * ti;
            *di.add(r) -= a * ti + b * tr;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rnd(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }

    /// P A = L U reconstructs A, and the solve returns a known x, for random sizes 1 to 41.
    #[test]
    fn reconstructs_and_solves() {
        let mut s = 0x9E3779B97F4A7C15u64;
        for n in 1..=41 {
            let a0: Vec<C64> = (0..n * n).map(|_| C64::new(rnd(&mut s), rnd(&mut s))).collect();
            let (mut re, mut im): (Vec<f64>, Vec<f64>) = a0.iter().map(|z| (z.re, z.im)).unzip();
            let mut piv = vec![0; n];
            assert!(factor_split(&mut re, &mut im, n, &mut piv, 1e-300));
            let a: Vec<C64> = re.iter().zip(&im).map(|(r, i)| C64::new(*r, *i)).collect();
            // L U, then undo the interchanges in reverse order
            let mut lu = vec![C64::new(0.0, 0.0); n * n];
            for i in 0..n {
                for j in 0..n {
                    let mut sum = C64::new(0.0, 0.0);
                    for t in 0..=i.min(j) {
                        let l = if t == i { C64::new(1.0, 0.0) } else { a[t * n + i] };
                        sum += l * a[j * n + t];
                    }
                    lu[j * n + i] = sum;
                }
            }
            for k in (0..n).rev() {
                for c in 0..n {
                    lu.swap(c * n + k, c * n + piv[k]);
                }
            }
            let err = lu.iter().zip(&a0).map(|(x, y)| (x - y).norm()).fold(0.0, f64::max);
            assert!(err < 1e-13 * n as f64, "n = {n}: |PLU - A| = {err:e}");
            let x: Vec<C64> = (0..n).map(|i| C64::new(i as f64 + 1.0, -0.5 * i as f64)).collect();
            let b: Vec<C64> = (0..n).map(|i| (0..n).map(|j| a0[j * n + i] * x[j]).sum()).collect();
            let (mut br, mut bi): (Vec<f64>, Vec<f64>) = b.iter().map(|z| (z.re, z.im)).unzip();
            solve_split(&re, &im, n, &piv, &mut br, &mut bi);
            let err = br.iter().zip(&bi).zip(&x).map(|((r, i), v)| (C64::new(*r, *i) - v).norm()).fold(0.0, f64::max);
            assert!(err < 1e-9 * n as f64, "n = {n}: solve error {err:e}");
        }
    }

    /// A singular matrix has a pivot replaced and reports it.
    #[test]
    fn singular_reports() {
        let n = 3;
        let (mut re, mut im) = (vec![1.0; n * n], vec![0.0; n * n]);
        let mut piv = vec![0; n];
        assert!(!factor_split(&mut re, &mut im, n, &mut piv, 1e-12));
    }
}
