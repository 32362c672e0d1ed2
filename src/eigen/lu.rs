//! LU decomposition with partial pivoting `P A = L U` of a complex square matrix, in place in
//! column-major buffers of its real and imaginary parts that the caller owns and reuses (no
//! allocation per factorization).
//!
//! The loops run down columns, the order in which the buffer is stored, so that the update of
//! the trailing matrix streams through memory; this is what makes the n x n solves of the
//! sweep engine (Newton steps, inverse iteration) cheap next to a full eigensolve.

use num_complex::Complex64 as C64;

/// Factor the n x n column-major matrix held as separate real and imaginary parts in place (L
/// below the diagonal with a unit diagonal, U on and above it) with row interchanges recorded
/// in `piv`; the trailing update runs on plain f64 columns, which the compiler vectorizes. A
/// pivot smaller than `tiny` in the 1-norm of its entry is replaced by `tiny` (the matrix is
/// singular to working precision; inverse iteration wants exactly that). Returns false when a
/// pivot was replaced.
pub fn factor_split(re: &mut [f64], im: &mut [f64], n: usize, piv: &mut [usize], tiny: f64) -> bool {
    debug_assert!(re.len() >= n * n && im.len() >= n * n && piv.len() >= n);
    let mut regular = true;
    for k in 0..n {
        let col = k * n;
        let mut best = k;
        let mut bv = re[col + k].abs() + im[col + k].abs();
        for r in k + 1..n {
            let v = re[col + r].abs() + im[col + r].abs();
            if v > bv {
                bv = v;
                best = r;
            }
        }
        piv[k] = best;
        if best != k {
            for c in 0..n {
                re.swap(c * n + k, c * n + best);
                im.swap(c * n + k, c * n + best);
            }
        }
        if !(re[col + k].abs() + im[col + k].abs() >= tiny) {
            re[col + k] = tiny;
            im[col + k] = 0.0;
            regular = false;
        }
        let inv = C64::new(1.0, 0.0) / C64::new(re[col + k], im[col + k]);
        for r in k + 1..n {
            let (a, b) = (re[col + r], im[col + r]);
            re[col + r] = a * inv.re - b * inv.im;
            im[col + r] = a * inv.im + b * inv.re;
        }
        let (rl, rr) = re.split_at_mut((k + 1) * n);
        let (il, ir) = im.split_at_mut((k + 1) * n);
        let (lre, lim) = (&rl[col + k + 1..col + n], &il[col + k + 1..col + n]);
        for c in 0..n - k - 1 {
            let cc = c * n;
            let (tr, ti) = (rr[cc + k], ir[cc + k]);
            if tr != 0.0 || ti != 0.0 {
                let dr = &mut rr[cc + k + 1..cc + n];
                let di = &mut ir[cc + k + 1..cc + n];
                for (((dr, di), lr), li) in dr.iter_mut().zip(di.iter_mut()).zip(lre).zip(lim) {
                    *dr -= lr * tr - li * ti;
                    *di -= lr * ti + li * tr;
                }
            }
        }
    }
    regular
}

/// Solve `A x = b` in place with the factors from [`factor_split`] (b as real and imaginary
/// parts).
pub fn solve_split(re: &[f64], im: &[f64], n: usize, piv: &[usize], br: &mut [f64], bi: &mut [f64]) {
    for k in 0..n {
        if piv[k] != k {
            br.swap(k, piv[k]);
            bi.swap(k, piv[k]);
        }
    }
    for k in 0..n {
        let (tr, ti) = (br[k], bi[k]);
        if tr != 0.0 || ti != 0.0 {
            let (lr, li) = (&re[k * n + k + 1..k * n + n], &im[k * n + k + 1..k * n + n]);
            for (((dr, di), lr), li) in br[k + 1..n].iter_mut().zip(bi[k + 1..n].iter_mut()).zip(lr).zip(li) {
                *dr -= lr * tr - li * ti;
                *di -= lr * ti + li * tr;
            }
        }
    }
    for k in (0..n).rev() {
        let q = C64::new(br[k], bi[k]) / C64::new(re[k * n + k], im[k * n + k]);
        br[k] = q.re;
        bi[k] = q.im;
        let (tr, ti) = (q.re, q.im);
        if tr != 0.0 || ti != 0.0 {
            let (ur, ui) = (&re[k * n..k * n + k], &im[k * n..k * n + k]);
            for (((dr, di), ur), ui) in br[..k].iter_mut().zip(bi[..k].iter_mut()).zip(ur).zip(ui) {
                *dr -= ur * tr - ui * ti;
                *di -= ur * ti + ui * tr;
            }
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
