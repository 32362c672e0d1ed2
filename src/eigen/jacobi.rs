//! The thin singular value decomposition `A = U diag(s) V^T` of a real m x p matrix with
//! m >= p and few columns, by one-sided (Hestenes) Jacobi rotations, and the least-squares
//! solve on it.
//!
//! The least squares of the fits are tall and narrow: a row's parabola has 3 unknowns and a
//! window of 3 to 20 tabular k, a Padé fit 3 + n_L unknowns. On such a matrix the one-sided
//! method rotates pairs of columns until they are orthogonal; the column norms are then the
//! singular values, to high relative accuracy (Demmel and Veselić, SIAM J. Matrix Anal. Appl.
//! 13, 1992), and the code is a few loops: the first solve of a page's load runs it before
//! the browser has optimized it, where the general Golub-Kahan SVD (bidiagonalization and
//! implicit QR, several times the code) cost more to compile than to run.

/// Sweeps over every column pair before the decomposition is reported as not converged (a
/// sweep of rotations converges quadratically; a few sweeps suffice at the sizes of the fits).
pub const MAX_SWEEPS: usize = 60;

/// A thin SVD: `u` (m x p, column-major, orthonormal columns where s > 0), `s` (p singular
/// values, unordered: the column norms), `v` (p x p, column-major, orthogonal).
#[derive(Debug, Clone)]
pub struct ThinSvd {
    /// Rows of A.
    pub m: usize,
    /// Columns of A.
    pub p: usize,
    /// Left singular vectors, column j at `u[j*m .. (j+1)*m]`.
    pub u: Vec<f64>,
    /// Singular values, in the order of the columns.
    pub s: Vec<f64>,
    /// Right singular vectors, column j at `v[j*p .. (j+1)*p]`.
    pub v: Vec<f64>,
}

/// The thin SVD of the m x p column-major matrix `a` (m >= p), every entry finite. Fails when
/// the rotations have not converged in [`MAX_SWEEPS`] sweeps.
pub fn svd(a: &[f64], m: usize, p: usize) -> Result<ThinSvd, String> {
    assert!(a.len() == m * p && m >= p);
    let mut u = a.to_vec();
    let mut v = vec![0.0; p * p];
    for j in 0..p {
        v[j * p + j] = 1.0;
    }
    // a pair is orthogonal when |u_i . u_j| <= tol |u_i| |u_j|
    let tol = f64::EPSILON * (m as f64).sqrt();
    let mut converged = p < 2;
    for _ in 0..MAX_SWEEPS {
        if converged {
            break;
        }
        let mut rotated = false;
        for i in 0..p {
            for j in i + 1..p {
                let (ci, cj) = (&u[i * m..(i + 1) * m], &u[j * m..(j + 1) * m]);
                let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
                for r in 0..m {
                    alpha += ci[r] * ci[r];
                    beta += cj[r] * cj[r];
                    gamma += ci[r] * cj[r];
                }
                if !(gamma.abs() > tol * (alpha * beta).sqrt()) {
                    continue;
                }
                rotated = true;
                // the rotation that zeroes gamma (Rutishauser's formulas)
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                rotate(&mut u, m, i, j, c, s);
                rotate(&mut v, p, i, j, c, s);
            }
        }
        converged = !rotated;
    }
    if !converged {
        return Err(format!("the singular value decomposition did not converge in {MAX_SWEEPS} sweeps"));
    }
    let mut s = vec![0.0; p];
    for j in 0..p {
        let col = &mut u[j * m..(j + 1) * m];
        let norm = col.iter().map(|x| x * x).sum::<f64>().sqrt();
        s[j] = norm;
        if norm > 0.0 {
            col.iter_mut().for_each(|x| *x /= norm);
        }
    }
    Ok(ThinSvd { m, p, u, s, v })
}

/// Columns i and j of the column-major buffer (rows `rows`) become `c x_i - s x_j` and
/// `s x_i + c x_j`.
fn rotate(x: &mut [f64], rows: usize, i: usize, j: usize, c: f64, s: f64) {
    for r in 0..rows {
        let (a, b) = (x[i * rows + r], x[j * rows + r]);
        x[i * rows + r] = c * a - s * b;
        x[j * rows + r] = s * a + c * b;
    }
}

impl ThinSvd {
    /// The largest and smallest singular values.
    pub fn extremes(&self) -> (f64, f64) {
        let max = self.s.iter().cloned().fold(0.0, f64::max);
        let min = self.s.iter().cloned().fold(f64::INFINITY, f64::min);
        (max, min)
    }

    /// `x = V diag(1/s) U^T b` for the m x q column-major `b`: the least-squares solution when
    /// every singular value is nonzero; p x q, column-major. Each column of x depends on its
    /// column of b alone.
    pub fn solve(&self, b: &[f64], q: usize) -> Vec<f64> {
        let (m, p) = (self.m, self.p);
        assert!(b.len() == m * q);
        let mut x = vec![0.0; p * q];
        let mut w = vec![0.0; p];
        for c in 0..q {
            let bc = &b[c * m..(c + 1) * m];
            for (k, wk) in w.iter_mut().enumerate() {
                let uk = &self.u[k * m..(k + 1) * m];
                *wk = uk.iter().zip(bc).map(|(a, b)| a * b).sum::<f64>() / self.s[k];
            }
            for t in 0..p {
                x[c * p + t] = (0..p).map(|k| self.v[k * p + t] * w[k]).sum();
            }
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// U diag(s) V^T gives A back, U has orthonormal columns and V is orthogonal, on random
    /// matrices of the fits' shapes.
    #[test]
    fn reconstructs_the_input() {
        let mut seed = 7;
        for &(m, p) in &[(3, 3), (5, 3), (12, 3), (8, 2), (1, 1), (24, 7), (40, 5)] {
            let a: Vec<f64> = (0..m * p).map(|_| lcg(&mut seed)).collect();
            let d = svd(&a, m, p).unwrap();
            let scale = a.iter().fold(0.0f64, |s, x| s.max(x.abs()));
            for r in 0..m {
                for c in 0..p {
                    let back: f64 = (0..p).map(|k| d.u[k * m + r] * d.s[k] * d.v[k * p + c]).sum();
                    assert!((back - a[c * m + r]).abs() <= 1e-14 * scale * (m as f64), "{m}x{p} entry ({r},{c}): {back} vs {}", a[c * m + r]);
                }
            }
            for i in 0..p {
                for j in 0..p {
                    let uu: f64 = (0..m).map(|r| d.u[i * m + r] * d.u[j * m + r]).sum();
                    let vv: f64 = (0..p).map(|r| d.v[i * p + r] * d.v[j * p + r]).sum();
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((uu - want).abs() < 1e-13 && (vv - want).abs() < 1e-13, "{m}x{p} ({i},{j}): U^T U {uu}, V^T V {vv}");
                }
            }
        }
    }

    /// The singular values of a matrix built from known ones (orthogonal factors from Householder
    /// reflections), the small ones to high relative accuracy.
    #[test]
    fn known_singular_values() {
        let (m, p) = (9, 3);
        let want = [3.0, 1e-3, 2e-11];
        // H = I - 2 w w^T / (w^T w)
        let house = |n: usize, w: &[f64]| -> Vec<f64> {
            let ww: f64 = w.iter().map(|x| x * x).sum();
            let mut h = vec![0.0; n * n];
            for c in 0..n {
                for r in 0..n {
                    h[c * n + r] = if r == c { 1.0 } else { 0.0 } - 2.0 * w[r] * w[c] / ww;
                }
            }
            h
        };
        let hu = house(m, &[1.0, -2.0, 0.5, 3.0, 1.0, -1.0, 0.25, 2.0, -0.5]);
        let hv = house(p, &[0.3, 1.0, -0.7]);
        // A = Hu[:, :p] diag(want) Hv^T
        let mut a = vec![0.0; m * p];
        for c in 0..p {
            for r in 0..m {
                a[c * m + r] = (0..p).map(|k| hu[k * m + r] * want[k] * hv[k * p + c]).sum();
            }
        }
        let d = svd(&a, m, p).unwrap();
        let mut got = d.s.clone();
        got.sort_by(|x, y| y.partial_cmp(x).unwrap());
        for (g, w) in got.iter().zip(want) {
            // the smallest is resolved to the rounding of A's entries (about eps * 3)
            assert!((g - w).abs() <= 1e-15 * 3.0 * 8.0 + 1e-12 * w, "{g} vs {w}");
        }
    }

    /// The least-squares solution against the normal equations on a well-conditioned system,
    /// and an exact fit (zero residual) returned to rounding.
    #[test]
    fn least_squares() {
        let ks = [0.1, 0.2, 0.3, 0.5, 0.8];
        let m = ks.len();
        let a: Vec<f64> = (0..3i32).flat_map(|c| ks.iter().map(move |k: &f64| k.powi(c))).collect();
        // b = 1 - 2k + 3k^2 exactly, and a second column with a residual
        let b: Vec<f64> = ks.iter().map(|k| 1.0 - 2.0 * k + 3.0 * k * k).chain(ks.iter().map(|k| (3.0 * k).sin())).collect();
        let d = svd(&a, m, 3).unwrap();
        let x = d.solve(&b, 2);
        assert!((x[0] - 1.0).abs() < 1e-12 && (x[1] + 2.0).abs() < 1e-12 && (x[2] - 3.0).abs() < 1e-12, "{x:?}");
        // normal equations A^T A x = A^T b for the second column
        let ata = |i: usize, j: usize| (0..m).map(|r| a[i * m + r] * a[j * m + r]).sum::<f64>();
        for i in 0..3 {
            let lhs: f64 = (0..3).map(|j| ata(i, j) * x[3 + j]).sum();
            let rhs: f64 = (0..m).map(|r| a[i * m + r] * b[m + r]).sum();
            assert!((lhs - rhs).abs() < 1e-12, "row {i}: {lhs} vs {rhs}");
        }
    }
}
