//! The non-Padé system: the complex quadratic eigenproblem of order 2n with no lag states,
//! `[M - q_D b^2/V^2 C2] p^2 + [B - q_D b/V C1] p + [K - q_D C0] = 0`.

use super::*;

/// The non-Padé quadratic at a condition.
pub(crate) fn quadratic(st: &Structure, fit: &NonPadeFit, c: &Condition) -> Quadratic {
    let n = st.m.nrows();
    let h = 0.5 * c.density;
    let b = st.bref;
    let v = c.velocity;
    // each matrix in one pass (the sweep builds one quadratic per point and frame)
    let term = |s: &DMatrix<f64>, c: &DMatrix<C64>, f: f64| DMatrix::from_fn(n, n, |i, j| C64::new(s[(i, j)], 0.0) - c[(i, j)] * f);
    Quadratic { m: term(&st.m, &fit.c2, h * b * b), b: term(&st.b, &fit.c1, h * b * v), k: term(&st.k, &fit.c0, h * v * v) }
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
