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
/// below the diagonal with a unit diagonal, U above it and the reciprocals of U's diagonal on
/// it, which [`solve_split`] multiplies by) with row interchanges recorded
/// in `piv`; the trailing update runs two rows at a time ([`super::simd`]), four with fused
/// multiply-adds from order [`WIDE_FROM`] on x86_64 CPUs with AVX2 and FMA. A pivot smaller
/// than `tiny` in the 1-norm of its entry is replaced by `tiny` (the matrix is singular to
/// working precision; inverse iteration wants exactly that). Returns false when a pivot was
/// replaced.
///
/// The loops index the buffers directly, their bounds checked once on entry: these systems are
/// about 10 x 10, where a bounds check and a slice per column cost as much as the column's
/// arithmetic.
pub fn factor_split(re: &mut [f64], im: &mut [f64], n: usize, piv: &mut [usize], tiny: f64) -> bool {
    assert!(re.len() >= n * n && im.len() >= n * n && piv.len() >= n);
    #[cfg(target_arch = "x86_64")]
    if n >= WIDE_FROM && wide::available() {
        // SAFETY: the buffers' sizes are checked above, and the CPU has AVX2 and FMA
        return unsafe { wide::factor(re, im, n, piv, tiny) };
    }
    // SAFETY: the buffers' sizes are checked above
    unsafe { factor_narrow(re, im, n, piv, tiny) }
}

/// From this order up the x86_64 build factors two pivots at a time with four-lane fused
/// multiply-adds when the CPU has AVX2 and FMA (`mod wide`): the 40-mode and larger models,
/// where the trailing update is most of a sweep's time. Below it (BAH's 10 x 10, the page's
/// sizes) the two-lane update runs, the same arithmetic as the wasm build's.
pub const WIDE_FROM: usize = 24;

/// [`factor_split`] one pivot at a time, its trailing update on two lanes.
///
/// # Safety
/// `re` and `im` hold n * n values and `piv` n.
unsafe fn factor_narrow(re: &mut [f64], im: &mut [f64], n: usize, piv: &mut [usize], tiny: f64) -> bool {
    let (pr, pi) = (re.as_mut_ptr(), im.as_mut_ptr());
    let mut regular = true;
    // SAFETY: every index below is c * n + r with c, r < n, inside both buffers
    unsafe {
        for k in 0..n {
            let col = k * n;
            regular &= pivot(pr, pi, n, k, piv, tiny);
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

/// The factorization two pivots at a time on four f64 lanes with fused multiply-adds (x86_64
/// with AVX2 and FMA, detected at run time).
#[cfg(target_arch = "x86_64")]
mod wide {
    use core::arch::x86_64::*;

    /// True when the CPU has AVX2 and FMA (std caches the answer).
    #[inline]
    pub fn available() -> bool {
        std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
    }

    /// [`super::factor_split`] two pivots at a time: column k + 1 is brought up to date and
    /// pivoted, then every later column takes both pivots' updates in one pass down it (a rank-2
    /// update, which reads and writes the trailing matrix half as often as two rank-1 updates),
    /// on four lanes with fused multiply-adds.
    ///
    /// # Safety
    /// `re` and `im` hold n * n values and `piv` n, and the CPU has AVX2 and FMA.
    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn factor(re: &mut [f64], im: &mut [f64], n: usize, piv: &mut [usize], tiny: f64) -> bool {
        let (pr, pi) = (re.as_mut_ptr(), im.as_mut_ptr());
        let mut regular = true;
        let mut k = 0;
        // SAFETY: every index is c * n + r with c, r < n
        unsafe {
            while k < n {
                regular &= super::pivot(pr, pi, n, k, piv, tiny);
                if k + 1 == n {
                    break;
                }
                let (l0r, l0i) = (pr.add(k * n), pi.add(k * n));
                let c1 = (k + 1) * n;
                axpy(pr.add(c1), pi.add(c1), l0r, l0i, k + 1, n, *pr.add(c1 + k), *pi.add(c1 + k));
                regular &= super::pivot(pr, pi, n, k + 1, piv, tiny);
                let (l1r, l1i) = (pr.add(c1), pi.add(c1));
                for c in k + 2..n {
                    let (dr, di) = (pr.add(c * n), pi.add(c * n));
                    let (t0r, t0i) = (*dr.add(k), *di.add(k));
                    let (a, b) = (*l0r.add(k + 1), *l0i.add(k + 1));
                    let t1r = *dr.add(k + 1) - (a * t0r - b * t0i);
                    let t1i = *di.add(k + 1) - (a * t0i + b * t0r);
                    *dr.add(k + 1) = t1r;
                    *di.add(k + 1) = t1i;
                    axpy2(dr, di, l0r, l0i, l1r, l1i, k + 2, n, (t0r, t0i), (t1r, t1i));
                }
                k += 2;
            }
        }
        regular
    }

    /// `d[r] -= l0[r] t0 + l1[r] t1` for rows `from..to`, four rows at a time.
    ///
    /// # Safety
    /// Rows `from..to` of the six columns are valid (d for writes), d overlaps neither l.
    #[target_feature(enable = "avx2,fma")]
    #[allow(clippy::too_many_arguments)]
    unsafe fn axpy2(dr: *mut f64, di: *mut f64, l0r: *const f64, l0i: *const f64, l1r: *const f64, l1i: *const f64, from: usize, to: usize, t0: (f64, f64), t1: (f64, f64)) {
        let (ar, ai) = (_mm256_set1_pd(t0.0), _mm256_set1_pd(t0.1));
        let (br, bi) = (_mm256_set1_pd(t1.0), _mm256_set1_pd(t1.1));
        let mut r = from;
        unsafe {
            while r + 3 < to {
                let (a, b) = (_mm256_loadu_pd(l0r.add(r)), _mm256_loadu_pd(l0i.add(r)));
                let (c, d) = (_mm256_loadu_pd(l1r.add(r)), _mm256_loadu_pd(l1i.add(r)));
                let x = _mm256_fmadd_pd(b, ai, _mm256_fnmadd_pd(a, ar, _mm256_loadu_pd(dr.add(r))));
                let y = _mm256_fnmadd_pd(b, ar, _mm256_fnmadd_pd(a, ai, _mm256_loadu_pd(di.add(r))));
                _mm256_storeu_pd(dr.add(r), _mm256_fmadd_pd(d, bi, _mm256_fnmadd_pd(c, br, x)));
                _mm256_storeu_pd(di.add(r), _mm256_fnmadd_pd(d, br, _mm256_fnmadd_pd(c, bi, y)));
                r += 4;
            }
            while r < to {
                let (a, b, c, d) = (*l0r.add(r), *l0i.add(r), *l1r.add(r), *l1i.add(r));
                *dr.add(r) = *dr.add(r) - (a * t0.0 - b * t0.1) - (c * t1.0 - d * t1.1);
                *di.add(r) = *di.add(r) - (a * t0.1 + b * t0.0) - (c * t1.1 + d * t1.0);
                r += 1;
            }
        }
    }

    /// [`super::solve_split`] with the four-lane column update.
    ///
    /// # Safety
    /// As [`super::solve_with`], and the CPU has AVX2 and FMA.
    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn solve(re: &[f64], im: &[f64], n: usize, piv: &[usize], br: &mut [f64], bi: &mut [f64]) {
        unsafe { super::solve_with(re, im, n, piv, br, bi, |dr, di, lr, li, from, to, tr, ti| axpy(dr, di, lr, li, from, to, tr, ti)) }
    }

    /// `d[r] -= l[r] t` for rows `from..to`, four rows at a time, the last up to three rows as
    /// [`super::axpy_raw`] does them.
    ///
    /// # Safety
    /// As [`super::axpy_raw`], and the CPU has AVX2 and FMA.
    #[target_feature(enable = "avx2,fma")]
    #[allow(clippy::too_many_arguments)]
    unsafe fn axpy(dr: *mut f64, di: *mut f64, lr: *const f64, li: *const f64, from: usize, to: usize, tr: f64, ti: f64) {
        let (t_re, t_im) = (_mm256_set1_pd(tr), _mm256_set1_pd(ti));
        let mut r = from;
        unsafe {
            while r + 3 < to {
                let (a, b) = (_mm256_loadu_pd(lr.add(r)), _mm256_loadu_pd(li.add(r)));
                // re: d - (a tr - b ti), im: d - (a ti + b tr)
                let x = _mm256_fmadd_pd(b, t_im, _mm256_fnmadd_pd(a, t_re, _mm256_loadu_pd(dr.add(r))));
                let y = _mm256_fnmadd_pd(b, t_re, _mm256_fnmadd_pd(a, t_im, _mm256_loadu_pd(di.add(r))));
                _mm256_storeu_pd(dr.add(r), x);
                _mm256_storeu_pd(di.add(r), y);
                r += 4;
            }
            super::axpy_raw(dr, di, lr, li, r, to, tr, ti);
        }
    }
}

/// Pivot column k: the largest entry (1-norm) of rows k.. to row k in every column, a pivot
/// below `tiny` replaced by it (false then), the column below the diagonal divided by it.
///
/// # Safety
/// The n x n buffers at `pr`, `pi`, and k < n = the length of `piv`.
#[inline(always)]
unsafe fn pivot(pr: *mut f64, pi: *mut f64, n: usize, k: usize, piv: &mut [usize], tiny: f64) -> bool {
    let col = k * n;
    let mut regular = true;
    unsafe {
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
        // U's diagonal is kept as its reciprocal: every solve multiplies by it (the later columns'
        // updates do not read it)
        *pr.add(col + k) = inv.re;
        *pi.add(col + k) = inv.im;
    }
    regular
}

/// Solve `A x = b` in place with the factors from [`factor_split`] (b as real and imaginary
/// parts).
pub fn solve_split(re: &[f64], im: &[f64], n: usize, piv: &[usize], br: &mut [f64], bi: &mut [f64]) {
    assert!(re.len() >= n * n && im.len() >= n * n && piv.len() >= n && br.len() >= n && bi.len() >= n);
    #[cfg(target_arch = "x86_64")]
    if n >= WIDE_FROM && wide::available() {
        // SAFETY: the sizes are checked above, and the CPU has AVX2 and FMA
        return unsafe { wide::solve(re, im, n, piv, br, bi) };
    }
    // SAFETY: the sizes are checked above
    unsafe { solve_with(re, im, n, piv, br, bi, |dr, di, lr, li, from, to, tr, ti| axpy_raw(dr, di, lr, li, from, to, tr, ti)) }
}

/// The body of [`solve_split`] with the column update `axpy` (`d[r] -= l[r] t` over rows
/// `from..to`, as [`axpy_raw`]).
///
/// # Safety
/// `re` and `im` hold n * n values, `piv`, `br` and `bi` n.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
unsafe fn solve_with(re: &[f64], im: &[f64], n: usize, piv: &[usize], br: &mut [f64], bi: &mut [f64], axpy: impl Fn(*mut f64, *mut f64, *const f64, *const f64, usize, usize, f64, f64)) {
    for k in 0..n {
        if piv[k] != k {
            br.swap(k, piv[k]);
            bi.swap(k, piv[k]);
        }
    }
    let (pr, pi, xr, xi) = (re.as_ptr(), im.as_ptr(), br.as_mut_ptr(), bi.as_mut_ptr());
    // SAFETY: indices c * n + r and r with c, r < n, inside the buffers
    unsafe {
        for k in 0..n {
            let (tr, ti) = (*xr.add(k), *xi.add(k));
            if tr != 0.0 || ti != 0.0 {
                axpy(xr, xi, pr.add(k * n), pi.add(k * n), k + 1, n, tr, ti);
            }
        }
        for k in (0..n).rev() {
            let q = C64::new(*xr.add(k), *xi.add(k)) * C64::new(*pr.add(k * n + k), *pi.add(k * n + k));
            *xr.add(k) = q.re;
            *xi.add(k) = q.im;
            if q.re != 0.0 || q.im != 0.0 {
                axpy(xr, xi, pr.add(k * n), pi.add(k * n), 0, k, q.re, q.im);
            }
        }
    }
}

/// Solve `A^H y = b` in place with the factors of A from [`factor_split`] (`P A = L U`, so
/// `A^H = U^H L^H P`): forward substitution with `U^H`, backward with `L^H`, then the row
/// interchanges undone. The left null vector of a nearly singular A, by inverse iteration, from
/// the factorization its right one was taken from.
pub fn solve_adjoint_split(re: &[f64], im: &[f64], n: usize, piv: &[usize], br: &mut [f64], bi: &mut [f64]) {
    assert!(re.len() >= n * n && im.len() >= n * n && piv.len() >= n && br.len() >= n && bi.len() >= n);
    // U^H z = b: z_k = conj(1 / U_kk) (b_k - sum_{i<k} conj(U_ik) z_i), column k of U's upper part
    for k in 0..n {
        let col = k * n;
        let (mut sr, mut si) = (br[k], bi[k]);
        for i in 0..k {
            // conj(u) z = (ur - i ui)(zr + i zi)
            let (ur, ui) = (re[col + i], im[col + i]);
            sr -= ur * br[i] + ui * bi[i];
            si -= ur * bi[i] - ui * br[i];
        }
        // the diagonal holds 1 / U_kk: times its conjugate
        let (dr, di) = (re[col + k], -im[col + k]);
        br[k] = sr * dr - si * di;
        bi[k] = sr * di + si * dr;
    }
    // L^H w = z (unit diagonal): w_k = z_k - sum_{i>k} conj(L_ik) w_i
    for k in (0..n).rev() {
        let col = k * n;
        let (mut sr, mut si) = (br[k], bi[k]);
        for i in k + 1..n {
            let (lr, li) = (re[col + i], im[col + i]);
            sr -= lr * br[i] + li * bi[i];
            si -= lr * bi[i] - li * br[i];
        }
        br[k] = sr;
        bi[k] = si;
    }
    for k in (0..n).rev() {
        if piv[k] != k {
            br.swap(k, piv[k]);
            bi.swap(k, piv[k]);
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

    /// The adjoint solve inverts the conjugate transpose: `A^H y = b` reconstructs b.
    #[test]
    fn adjoint_solve_inverts_the_conjugate_transpose() {
        let mut seed = 7u64;
        for n in [1usize, 2, 5, 13, 30] {
            let a: Vec<C64> = (0..n * n).map(|_| C64::new(rnd(&mut seed), rnd(&mut seed))).collect();
            let (mut re, mut im): (Vec<f64>, Vec<f64>) = a.iter().map(|z| (z.re, z.im)).unzip();
            let mut piv = vec![0; n];
            factor_split(&mut re, &mut im, n, &mut piv, 1e-300);
            let b: Vec<C64> = (0..n).map(|_| C64::new(rnd(&mut seed), rnd(&mut seed))).collect();
            let (mut yr, mut yi): (Vec<f64>, Vec<f64>) = b.iter().map(|z| (z.re, z.im)).unzip();
            solve_adjoint_split(&re, &im, n, &piv, &mut yr, &mut yi);
            for r in 0..n {
                // (A^H y)_r = sum_c conj(A[c, r]) y_c, A column-major
                let s: C64 = (0..n).map(|c| a[r * n + c].conj() * C64::new(yr[c], yi[c])).sum();
                assert!((s - b[r]).norm() <= 1e-10 * (1.0 + b[r].norm()), "n = {n}, row {r}: {s} against {}", b[r]);
            }
        }
    }

    fn rnd(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }

    /// max |P^T L U - A| of factors in place (L below the diagonal with a unit diagonal, U
    /// above it and the reciprocals of its diagonal on it) against the matrix they came from.
    fn plu_error(a0: &[C64], re: &[f64], im: &[f64], piv: &[usize], n: usize) -> f64 {
        let mut a: Vec<C64> = re.iter().zip(im).map(|(r, i)| C64::new(*r, *i)).collect();
        for k in 0..n {
            a[k * n + k] = C64::new(1.0, 0.0) / a[k * n + k];
        }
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
        lu.iter().zip(a0).map(|(x, y)| (x - y).norm()).fold(0.0, f64::max)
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
            let err = plu_error(&a0, &re, &im, &piv, n);
            assert!(err < 1e-13 * n as f64, "n = {n}: |PLU - A| = {err:e}");
            let x: Vec<C64> = (0..n).map(|i| C64::new(i as f64 + 1.0, -0.5 * i as f64)).collect();
            let b: Vec<C64> = (0..n).map(|i| (0..n).map(|j| a0[j * n + i] * x[j]).sum()).collect();
            let (mut br, mut bi): (Vec<f64>, Vec<f64>) = b.iter().map(|z| (z.re, z.im)).unzip();
            solve_split(&re, &im, n, &piv, &mut br, &mut bi);
            let err = br.iter().zip(&bi).zip(&x).map(|((r, i), v)| (C64::new(*r, *i) - v).norm()).fold(0.0, f64::max);
            assert!(err < 1e-9 * n as f64, "n = {n}: solve error {err:e}");
        }
    }

    /// Where the CPU has AVX2 and FMA the four-lane factors of the larger orders are those of
    /// the two-lane update to rounding (the same pivots, the factors within 1e-13 relative).
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_wide_update_matches_the_narrow_one() {
        if !wide::available() {
            return;
        }
        let mut s = 0x2545F4914F6CDD1Du64;
        for n in [WIDE_FROM, 31, 40, 80] {
            let (re0, im0): (Vec<f64>, Vec<f64>) = (0..n * n).map(|_| (rnd(&mut s), rnd(&mut s))).unzip();
            let (mut r1, mut i1, mut p1) = (re0.clone(), im0.clone(), vec![0; n]);
            let (mut r2, mut i2, mut p2) = (re0.clone(), im0.clone(), vec![0; n]);
            // SAFETY: n * n values, n pivots; the CPU has AVX2 and FMA (checked above)
            unsafe {
                factor_narrow(&mut r1, &mut i1, n, &mut p1, 1e-300);
                wide::factor(&mut r2, &mut i2, n, &mut p2, 1e-300);
            }
            assert_eq!(p1, p2, "n = {n}");
            let scale = r1.iter().chain(&i1).fold(0.0f64, |m, x| m.max(x.abs()));
            let err = r1.iter().zip(&r2).chain(i1.iter().zip(&i2)).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(err <= 1e-13 * scale, "n = {n}: {err:e} against {scale:e}");
        }
        // a singular matrix whose zero pivot is the second of a pair (column 25 a copy of
        // column 24): both paths replace it, say so, and reconstruct the matrix (which entry of
        // the rounding-level column is taken as the pivot may differ between the two)
        let n = 30;
        let (mut re, mut im): (Vec<f64>, Vec<f64>) = (0..n * n).map(|_| (rnd(&mut s), rnd(&mut s))).unzip();
        for r in 0..n {
            re[25 * n + r] = re[24 * n + r];
            im[25 * n + r] = im[24 * n + r];
        }
        let a0: Vec<C64> = re.iter().zip(&im).map(|(r, i)| C64::new(*r, *i)).collect();
        let (mut r1, mut i1, mut p1) = (re.clone(), im.clone(), vec![0; n]);
        let (mut r2, mut i2, mut p2) = (re, im, vec![0; n]);
        // SAFETY: as above
        let (a, b) = unsafe { (factor_narrow(&mut r1, &mut i1, n, &mut p1, 1e-12), wide::factor(&mut r2, &mut i2, n, &mut p2, 1e-12)) };
        assert!(!a && !b, "the replaced pivot is reported ({a}, {b})");
        for (re, im, piv) in [(&r1, &i1, &p1), (&r2, &i2, &p2)] {
            let err = plu_error(&a0, re, im, piv, n);
            assert!(err < 1e-11, "singular case: |PLU - A| = {err:e}");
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
