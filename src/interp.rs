//! Interpolation of tabulated Q(k) between tabular reduced frequencies, for the p-k and
//! k methods.
//!
//! Two schemes, applied entry by entry to the real and the imaginary parts:
//! - [`Spline::Cubic`]: natural cubic spline in k. This is the default: on the BAH data it
//!   reproduces the f06 flutter summary best (p-k 394.12 m/s, 3.1781 Hz against Nastran's
//!   394.03 m/s, 3.178 Hz; linear gives 393.25 m/s), see `docs/methods.md`.
//! - [`Spline::Linear`]: piecewise linear in k.
//! - [`Spline::Nastran`]: the spline of NASA's NASTRAN-95 PK method (`FA1PKI`/`FA1PKE`): Q^R and
//!   Q^I / k (the imaginary part divided by each tabular k) interpolated by
//!   `f(k) = sum_j a_j (|k - k_j|^3 + (k + k_j)^3) + c` with `sum_j a_j = 0`, through every tabular
//!   value; the basis is even in k (the table mirrored to negative k), so Q^R and Q^I / k are flat
//!   at k = 0 and Q^I / k needs no floor there. On the BAH data it reproduces MSC Nastran's PK
//!   table (the f06) about five times closer than the natural cubic spline (docs/methods.md).
//!
//! Outside the table the linear and cubic splines extrapolate linearly from the end interval,
//! so k = 0 is reachable from a table that starts at k = 0.001; the NASTRAN-95 spline is even
//! below the table (flat at k = 0) and linear above it.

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
    /// NASTRAN-95's PK spline of Q^R and Q^I / k (see the module's notes).
    Nastran,
}

impl Spline {
    /// Parse "linear", "cubic" or "nastran".
    pub fn parse(s: &str) -> Result<Spline> {
        match s {
            "linear" => Ok(Spline::Linear),
            "cubic" => Ok(Spline::Cubic),
            "nastran" => Ok(Spline::Nastran),
            _ => Err(Error::Settings(format!("unknown spline {s:?}; expected linear, cubic or nastran"))),
        }
    }

    /// The name [`Spline::parse`] reads.
    pub fn as_str(self) -> &'static str {
        match self {
            Spline::Linear => "linear",
            Spline::Cubic => "cubic",
            Spline::Nastran => "nastran",
        }
    }
}

/// An interpolant of a list of complex matrices over k.
#[derive(Debug, Clone)]
pub struct Interpolant {
    k: Vec<f64>,
    q: Vec<DMatrix<C64>>,
    d2: Option<Vec<DMatrix<C64>>>,
    /// [`Spline::Nastran`]: Q^R over every tabular k and Q^I / k over the positive ones.
    even: Option<(EvenSpline, EvenSpline)>,
}

/// One even spline `f(k) = sum_j a_j (|k - k_j|^3 + (k + k_j)^3) + c`, `sum_j a_j = 0`, through
/// real matrices `y_j` at `k_j`: the coefficients `a_j` and `c` (matrices) solve its
/// (m + 1) x (m + 1) system once; f(k) is then the basis at k times them.
#[derive(Debug, Clone)]
struct EvenSpline {
    k: Vec<f64>,
    /// a_0 .. a_(m-1), then c.
    coef: Vec<DMatrix<f64>>,
}

fn even_basis(a: f64, b: f64) -> f64 {
    (a - b).abs().powi(3) + (a + b).powi(3)
}

impl EvenSpline {
    /// None when the system is singular or a value or coefficient is not finite (a tabular k so
    /// small that Q^I / k overflows).
    fn new(k: Vec<f64>, y: Vec<DMatrix<f64>>) -> Option<EvenSpline> {
        let m = k.len();
        if m == 0 || y.iter().any(|m| m.iter().any(|v| !v.is_finite())) {
            return None;
        }
        let a = DMatrix::from_fn(m + 1, m + 1, |i, j| match (i < m, j < m) {
            (true, true) => even_basis(k[i], k[j]),
            (false, false) => 0.0,
            _ => 1.0,
        });
        let inv = a.try_inverse().filter(|x| x.iter().all(|v| v.is_finite()))?;
        // [a; c] = inverse times [y; 0]
        let coef: Vec<DMatrix<f64>> = (0..=m).map(|t| (0..m).fold(DMatrix::zeros(y[0].nrows(), y[0].ncols()), |acc, j| acc + &y[j] * inv[(t, j)])).collect();
        coef.iter().all(|c| c.iter().all(|v| v.is_finite())).then_some(EvenSpline { k, coef })
    }

    fn eval(&self, x: f64) -> DMatrix<f64> {
        let m = self.k.len();
        let mut out = self.coef[m].clone();
        for (j, &kj) in self.k.iter().enumerate() {
            out += &self.coef[j] * even_basis(x, kj);
        }
        out
    }
}

impl Interpolant {
    /// Build from tabular k (strictly increasing, at least 2) and matrices.
    pub fn new(k: &[f64], q: &[DMatrix<C64>], spline: Spline) -> Interpolant {
        let even = (spline == Spline::Nastran)
            .then(|| {
                let re = EvenSpline::new(k.to_vec(), q.iter().map(|m| m.map(|z| z.re)).collect())?;
                let pos: Vec<usize> = (0..k.len()).filter(|&i| k[i] > 0.0).collect();
                let im = EvenSpline::new(pos.iter().map(|&i| k[i]).collect(), pos.iter().map(|&i| q[i].map(|z| z.im / k[i])).collect())?;
                Some((re, im))
            })
            .flatten();
        // (a singular system, which distinct tabular k do not give, falls back to the cubic)
        let d2 = match spline {
            Spline::Linear => None,
            Spline::Cubic => Some(natural_second_derivatives(k, q)),
            Spline::Nastran => even.is_none().then(|| natural_second_derivatives(k, q)),
        };
        Interpolant { k: k.to_vec(), q: q.to_vec(), d2, even }
    }

    /// Q^I(k) / k as the spline gives it, for [`Spline::Nastran`] (which interpolates it, even
    /// in k, so it needs no floor at k = 0); None for the other splines.
    pub fn damping(&self, k: f64) -> Option<DMatrix<f64>> {
        self.even.as_ref().map(|(_, im)| im.eval(k))
    }

    /// Q(k).
    pub fn eval(&self, k: f64) -> DMatrix<C64> {
        let mut out = DMatrix::zeros(0, 0);
        self.eval_into(k, &mut out);
        out
    }

    /// [`Interpolant::eval`] into `out` (resized to the table's shape when it has another): p-k
    /// evaluates the table at every step of every root's k iteration, one pass over the entries
    /// inside the table.
    pub fn eval_into(&self, k: f64, out: &mut DMatrix<C64>) {
        if let Some((re, im)) = &self.even {
            *out = re.eval(k).zip_map(&im.eval(k), |a, b| C64::new(a, b * k));
            return;
        }
        let n = self.k.len();
        let i = match self.k.iter().position(|&t| t > k) {
            Some(0) => 0,
            Some(j) => j - 1,
            None => n - 2,
        };
        let (k0, k1) = (self.k[i], self.k[i + 1]);
        let h = k1 - k0;
        let t = (k - k0) / h;
        if out.shape() != self.q[i].shape() {
            *out = DMatrix::zeros(self.q[i].nrows(), self.q[i].ncols());
        }
        let (a, b) = (self.q[i].as_slice(), self.q[i + 1].as_slice());
        // (scaling by a real number entry by entry gives the complex product by x + 0i exactly;
        // the sums in the same order)
        let lin = |z: C64, w: C64| C64::new(z.re * (1.0 - t) + w.re * t, z.im * (1.0 - t) + w.im * t);
        match &self.d2 {
            Some(d2) if (0.0..=1.0).contains(&t) => {
                let u = 1.0 - t;
                let ca = (u * u * u - u) * h * h / 6.0;
                let cb = (t * t * t - t) * h * h / 6.0;
                let (c, d) = (d2[i].as_slice(), d2[i + 1].as_slice());
                for (o, (((z, w), x), y)) in out.as_mut_slice().iter_mut().zip(a.iter().zip(b).zip(c).zip(d)) {
                    let l = lin(*z, *w);
                    *o = C64::new(l.re + (x.re * ca + y.re * cb), l.im + (x.im * ca + y.im * cb));
                }
                return;
            }
            None => {
                for (o, (z, w)) in out.as_mut_slice().iter_mut().zip(a.iter().zip(b)) {
                    *o = lin(*z, *w);
                }
                return;
            }
            _ => {}
        }
        if let Some(d2) = &self.d2 {
            {
                // linear extrapolation with the end slope of the spline
                let (kk, slope) = if t < 0.0 {
                    let s = (&self.q[1] - &self.q[0]) / C64::new(h, 0.0) - (&d2[0] * C64::new(h / 3.0, 0.0) + &d2[1] * C64::new(h / 6.0, 0.0));
                    (k0, s)
                } else {
                    let s = (&self.q[n - 1] - &self.q[n - 2]) / C64::new(h, 0.0) + (&d2[n - 2] * C64::new(h / 6.0, 0.0) + &d2[n - 1] * C64::new(h / 3.0, 0.0));
                    (k1, s)
                };
                let base = if t < 0.0 { &self.q[0] } else { &self.q[n - 1] };
                *out = base + slope * C64::new(k - kk, 0.0);
            }
        }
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

    /// The NASTRAN-95 spline passes through the table (Q^R and Q^I / k), is even in k (flat at
    /// k = 0), and reproduces a function of k^2 closely between the points.
    #[test]
    fn nastran_spline_passes_through_the_table_and_is_even_in_k() {
        let k = [0.001, 0.05, 0.1, 0.2, 0.5, 1.0, 1.5, 2.0];
        // Q^R = 1 - k^2, Q^I = k (2 + k^2): Q^I / k = 2 + k^2, both even
        let f = |x: f64| DMatrix::from_element(2, 3, C64::new(1.0 - x * x, x * (2.0 + x * x)));
        let q: Vec<_> = k.iter().map(|&x| f(x)).collect();
        let it = Interpolant::new(&k, &q, Spline::Nastran);
        for (x, y) in k.iter().zip(&q) {
            assert!((it.eval(*x) - y).norm() < 1e-9, "at {x}");
            assert!((it.damping(*x).unwrap()[(0, 0)] - y[(0, 0)].im / x).abs() < 1e-9);
        }
        // between the points it is as good an interpolant as the natural cubic spline (the
        // worst error over the table within a factor of two of the cubic's)
        let cubic = Interpolant::new(&k, &q, Spline::Cubic);
        let worst = |it: &Interpolant| (0..=200).map(|t| 2.0 * t as f64 / 200.0).map(|x| (it.eval(x) - f(x)).norm()).fold(0.0, f64::max);
        let (we, wc) = (worst(&it), worst(&cubic));
        println!("worst error: even {we:e}, natural cubic {wc:e}");
        assert!(we < 2.0 * wc, "even spline {we:e} against the natural cubic's {wc:e}");
        let h = 1e-6;
        let slope = (it.eval(h)[(0, 0)].re - it.eval(0.0)[(0, 0)].re) / h;
        assert!(slope.abs() < 1e-4, "flat at k = 0: slope {slope}");
        assert!(Interpolant::new(&k, &q, Spline::Cubic).damping(0.1).is_none());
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
