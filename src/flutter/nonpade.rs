//! The non-Padé system: the complex quadratic eigenproblem of order 2n with no lag states,
//! `[M - q_D b^2/V^2 C2] p^2 + [B - q_D b/V C1] p + [K - q_D C0] = 0`.

use super::*;

/// The non-Padé quadratic at a condition.
pub(crate) fn quadratic(st: &Structure, fit: &NonPadeFit, c: &Condition) -> Quadratic {
    let n = st.m.nrows();
    let z = || DMatrix::zeros(n, n);
    let mut q = Quadratic { m: z(), b: z(), k: z() };
    quadratic_into(st, fit, c, &mut q);
    q
}

/// [`quadratic`] written into `q` (n x n matrices; the sweep engine fills one per sweep point
/// and frame, allocated once).
pub(crate) fn quadratic_into(st: &Structure, fit: &NonPadeFit, c: &Condition, q: &mut Quadratic) {
    let n = st.m.nrows();
    for a in [&mut q.m, &mut q.b, &mut q.k] {
        if a.shape() != (n, n) {
            *a = DMatrix::zeros(n, n);
        }
    }
    let h = 0.5 * c.density;
    let b = st.reference_length;
    let v = c.velocity;
    // each matrix in one pass down the columns (both column-major)
    let term = |out: &mut DMatrix<C64>, s: &DMatrix<f64>, c: &DMatrix<C64>, f: f64| {
        for ((o, s), c) in out.as_mut_slice().iter_mut().zip(s.as_slice()).zip(c.as_slice()) {
            // (as C64::new(s, 0.0) - c * f, to the sign of a zero)
            *o = C64::new(s - c.re * f, 0.0 - c.im * f);
        }
    };
    term(&mut q.m, &st.m, &fit.c2, h * b * b);
    term(&mut q.b, &st.b, &fit.c1, h * b * v);
    term(&mut q.k, &st.k, &fit.c0, h * v * v);
    if let Some(ki) = &st.k_imag {
        for (o, x) in q.k.as_mut_slice().iter_mut().zip(ki.as_slice()) {
            o.im += x;
        }
    }
}

impl FlutterSystem for NonPadeFit {
    fn order(&self, n: usize) -> usize {
        2 * n
    }

    fn order_closed(&self, n: usize, ctl: &Control) -> usize {
        2 * n + ctl.states()
    }

    fn q_of_s(&self, _n: usize, _ncols: usize, s: C64) -> DMatrix<C64> {
        &self.c0 + &self.c1 * s + &self.c2 * (s * s)
    }

    fn plant(&self, st: &Structure, c: &Condition, col: usize) -> Result<Plant> {
        let q = quadratic(st, self, c);
        let colc = |m: &DMatrix<C64>| m.column(col).into_owned();
        Ok(Plant { m: q.m, b: q.b, k: q.k, a0c: colc(&self.c0), a1c: colc(&self.c1), a2c: colc(&self.c2), states: AeroStates::none(st.m.nrows()) })
    }

    fn open_roots(&self, st: &Structure, c: &Condition, _hint: Option<&[Root]>) -> Result<Vec<Root>> {
        let tol = 1e-6 * st.omega_scale;
        let quad = quadratic(st, self, c);
        let ps = quad.eigenvalues()?;
        Ok(ps.into_iter().filter(|p| p.im > -tol).map(|p| Root { p, x: quad.eigenvector(p) }).collect())
    }
}
