//! Interpolation of tabulated Q(k) between tabular reduced frequencies, for the p-k and
//! k methods.
//!
//! Two schemes, applied entry by entry to the real and the imaginary parts:
//! - [`Spline::Cubic`]: natural cubic spline in k. This is the default: on the BAH data it
//!   reproduces the f06 flutter summary best (p-k 394.12 m/s, 3.1781 Hz against Nastran's
//!   394.03 m/s, 3.178 Hz; linear gives 393.25 m/s), see `docs/methods.md`.
//! - [`Spline::Linear`]: piecewise linear in k.
//!
//! Outside the table both extrapolate linearly from the end interval, so k = 0 is reachable
//! from a table that starts at k = 0.001.

use crate::error::{Error, Result};
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;

/// Interpolation scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spline {
    /// Piecewise linear.
    Linear,
    /// Natural cubic spline (default).
    Cubic,
}

impl Spline {
    /// Parse "linear" or "cubic".
    pub fn parse(s: &str) -> Result<Spline> {
        match s {
            "linear" => Ok(Spline::Linear),
            "cubic" => Ok(Spline::Cubic),
            _ => Err(Error::Settings(format!("unknown spline {s:?}; expected linear or cubic"))),
        }
    }
}

/// An interpolant of a list of complex matrices over k.
#[derive(Debug, Clone)]
pub struct Interpolant {
    k: Vec<f64>,
    q: Vec<DMatrix<C64>>,
    d2: Option<Vec<DMatrix<C64>>>,
}

impl Interpolant {
    /// Build from tabular k (strictly increasing, at least 2) and matrices.
    pub fn new(k: &[f64], q: &[DMatrix<C64>], spline: Spline) -> Interpolant {
        let d2 = match spline {
            Spline::Linear => None,
            Spline::Cubic => Some(natural_second_derivatives(k, q)),
        };
        Interpolant { k: k.to_vec(), q: q.to_vec(), d2 }
    }

    /// Q(k).
    pub fn eval(&self, k: f64) -> DMatrix<C64> {
        let n = self.k.len();
        let i = match self.k.iter().position(|&t| t > k) {
            Some(0) => 0,
            Some(j) => j - 1,
            None => n - 2,
        };
        let (k0, k1) = (self.k[i], self.k[i + 1]);
        let h = k1 - k0;
        let t = (k - k0) / h;
        let mut out = &self.q[i] * C64::new(1.0 - t, 0.0) + &self.q[i + 1] * C64::new(t, 0.0);
        if let Some(d2) = &self.d2 {
            if (0.0..=1.0).contains(&t) {
                let a = 1.0 - t;
                let ca = (a * a * a - a) * h * h / 6.0;
                let cb = (t * t * t - t) * h * h / 6.0;
                out += &d2[i] * C64::new(ca, 0.0) + &d2[i + 1] * C64::new(cb, 0.0);
            } else {
                // linear extrapolation with the end slope of the spline
                let (kk, slope) = if t < 0.0 {
                    let s = (&self.q[1] - &self.q[0]) / C64::new(h, 0.0) - (&d2[0] * C64::new(h / 3.0, 0.0) + &d2[1] * C64::new(h / 6.0, 0.0));
                    (k0, s)
                } else {
                    let s = (&self.q[n - 1] - &self.q[n - 2]) / C64::new(h, 0.0) + (&d2[n - 2] * C64::new(h / 6.0, 0.0) + &d2[n - 1] * C64::new(h / 3.0, 0.0));
                    (k1, s)
                };
                let base = if t < 0.0 { &self.q[0] } else { &self.q[n - 1] };
                out = base + slope * C64::new(k - kk, 0.0);
            }
        }
        out
    }
}

fn natural_second_derivatives(k: &[f64], q: &[DMatrix<C64>]) -> Vec<DMatrix<C64>> {
    let n = k.len();
    let (r, c) = q[0].shape();
    let mut d2 = vec![DMatrix::<C64>::zeros(r, c); n];
    if n < 3 {
        return d2;
    }
    // tridiagonal system for interior second derivatives (Thomas algorithm, matrix RHS)
    let m = n - 2;
    let mut diag = vec![0.0; m];
    let mut upper = vec![0.0; m];
    let mut rhs: Vec<DMatrix<C64>> = Vec::with_capacity(m);
    for j in 0..m {
        let i = j + 1;
        let h0 = k[i] - k[i - 1];
        let h1 = k[i + 1] - k[i];
        diag[j] = (h0 + h1) / 3.0;
        upper[j] = h1 / 6.0;
        rhs.push((&q[i + 1] - &q[i]) / C64::new(h1, 0.0) - (&q[i] - &q[i - 1]) / C64::new(h0, 0.0));
    }
    for j in 1..m {
        let lower = (k[j + 1] - k[j]) / 6.0;
        let w = lower / diag[j - 1];
        diag[j] -= w * upper[j - 1];
        let prev = rhs[j - 1].clone();
        rhs[j] -= prev * C64::new(w, 0.0);
    }
    let mut x = vec![DMatrix::<C64>::zeros(r, c); m];
    for j in (0..m).rev() {
        let mut v = rhs[j].clone();
        if j + 1 < m {
            v -= &x[j + 1] * C64::new(upper[j], 0.0);
        }
        x[j] = v / C64::new(diag[j], 0.0);
    }
    for j in 0..m {
        d2[j + 1] = x[j].clone();
    }
    d2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_splines_reproduce_linear_data_and_extrapolate_linearly() {
        let k = [0.1, 0.2, 0.5, 1.0];
        let f = |k: f64| DMatrix::from_element(1, 2, C64::new(2.0 - 3.0 * k, 0.5 * k));
        let q: Vec<_> = k.iter().map(|&x| f(x)).collect();
        for s in [Spline::Linear, Spline::Cubic] {
            let it = Interpolant::new(&k, &q, s);
            for x in [0.0, 0.1, 0.15, 0.33, 0.8, 1.0, 1.4] {
                assert!((it.eval(x) - f(x)).norm() < 1e-12, "{s:?} at {x}");
            }
        }
    }

    #[test]
    fn cubic_spline_passes_through_the_table_and_is_smooth() {
        let k: Vec<f64> = (0..8).map(|i| 0.1 * i as f64 + 0.05).collect();
        let q: Vec<_> = k.iter().map(|&x: &f64| DMatrix::from_element(1, 1, C64::new(x.sin(), x.cos()))).collect();
        let it = Interpolant::new(&k, &q, Spline::Cubic);
        for (x, y) in k.iter().zip(&q) {
            assert!((it.eval(*x) - y).norm() < 1e-14);
        }
        // between points it follows sin/cos far better than the chord
        let x = 0.4;
        assert!((it.eval(x)[(0, 0)] - C64::new(x.sin(), x.cos())).norm() < 1e-4);
    }
}
