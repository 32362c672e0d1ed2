//! The rational systems, Roger's Padé and Karpel's minimum-state: a real state space of order
//! 2n plus the aerodynamic states, `z' = -(V/b) gamma z + E q'`, force `q_D D z`.

use super::*;

/// A rational fit: its A0, A1, A2 (n x ncols) and its aerodynamic states.
pub(crate) trait Rational {
    /// A0, A1, A2 and the aerodynamic states; with `control` (the control column) Padé gets
    /// one more lag state per term for that column.
    fn aero_states(&self, n: usize, control: Option<usize>) -> ([&DMatrix<f64>; 3], AeroStates);
    /// Q at s = p b / V.
    fn eval(&self, s: C64) -> DMatrix<C64>;
    /// The number of aerodynamic states (with `closed`, those of the control column too).
    fn aero_order(&self, n: usize, closed: bool) -> usize;
}

impl Rational for PadeFit {
    fn aero_states(&self, n: usize, control: Option<usize>) -> ([&DMatrix<f64>; 3], AeroStates) {
        let nl = self.lags();
        let extra = if control.is_some() { nl } else { 0 };
        let ns = n * nl + extra;
        let mut st = AeroStates { gamma: vec![0.0; ns], input_q: DMatrix::zeros(ns, n), input_control: vec![0.0; ns], force: DMatrix::zeros(n, ns) };
        for (j, &beta) in self.betas.iter().enumerate() {
            for r in 0..n {
                let z = j * n + r;
                st.gamma[z] = beta;
                st.input_q[(z, r)] = 1.0;
                for i in 0..n {
                    st.force[(i, z)] = self.a[3 + j][(i, r)];
                }
            }
            if let Some(col) = control {
                let z = n * nl + j;
                st.gamma[z] = beta;
                st.input_control[z] = 1.0;
                for i in 0..n {
                    st.force[(i, z)] = self.a[3 + j][(i, col)];
                }
            }
        }
        ([&self.a[0], &self.a[1], &self.a[2]], st)
    }

    fn eval(&self, s: C64) -> DMatrix<C64> {
        self.eval_s(s)
    }

    fn aero_order(&self, n: usize, closed: bool) -> usize {
        n * self.lags() + if closed { self.lags() } else { 0 }
    }
}

impl Rational for MinStateFit {
    fn aero_states(&self, n: usize, control: Option<usize>) -> ([&DMatrix<f64>; 3], AeroStates) {
        let ns = self.states();
        let st = AeroStates {
            gamma: self.gammas.clone(),
            input_q: self.e.columns(0, n).into_owned(),
            input_control: (0..ns).map(|j| control.map_or(0.0, |col| self.e[(j, col)])).collect(),
            force: self.d.clone(),
        };
        ([&self.a[0], &self.a[1], &self.a[2]], st)
    }

    fn eval(&self, s: C64) -> DMatrix<C64> {
        self.eval_s(s)
    }

    fn aero_order(&self, _n: usize, _closed: bool) -> usize {
        self.states()
    }
}

/// The open-loop state matrix of a rational fit at a condition: states q, q', then the
/// aerodynamic states (for Padé, n per lag term).
pub(crate) fn rational_state<R: Rational + ?Sized>(fit: &R, st: &Structure, c: &Condition) -> Result<DMatrix<f64>> {
    let n = st.m.nrows();
    let ([a0, a1, a2], states) = fit.aero_states(n, None);
    let h = 0.5 * c.density;
    let (b, v) = (st.reference_length, c.velocity);
    let qd = c.dynamic_pressure();
    let sq = |m: &DMatrix<f64>| m.view((0, 0), (n, n)).into_owned();
    let mb = &st.m - sq(a2) * (h * b * b);
    let bb = &st.b - sq(a1) * (h * b * v);
    let kb = &st.k - sq(a0) * (h * v * v);
    let lu = mb.lu();
    let ns = states.gamma.len();
    let size = 2 * n + ns;
    let mut a = DMatrix::<f64>::zeros(size, size);
    let solve = |x: &DMatrix<f64>| lu.solve(x).ok_or_else(|| Error::Numeric("singular mass matrix in the state matrix".into()));
    let mk = solve(&kb)?;
    let mbb = solve(&bb)?;
    let mf = solve(&(&states.force * qd))?;
    for i in 0..n {
        a[(i, n + i)] = 1.0;
    }
    a.view_mut((n, 0), (n, n)).copy_from(&(-mk));
    a.view_mut((n, n), (n, n)).copy_from(&(-mbb));
    a.view_mut((n, 2 * n), (n, ns)).copy_from(&mf);
    for z in 0..ns {
        let off = 2 * n + z;
        for i in 0..n {
            a[(off, n + i)] = states.input_q[(z, i)];
        }
        a[(off, off)] = -v / b * states.gamma[z];
    }
    Ok(a)
}

fn plant<R: Rational + ?Sized>(fit: &R, st: &Structure, c: &Condition, col: usize) -> Plant {
    let n = st.m.nrows();
    let h = 0.5 * c.density;
    let (b, v) = (st.reference_length, c.velocity);
    let ([a0, a1, a2], states) = fit.aero_states(n, Some(col));
    let sq = |m: &DMatrix<f64>| cplx(&m.view((0, 0), (n, n)).into_owned());
    let colv = |m: &DMatrix<f64>| DVector::from_fn(n, |i, _| C64::new(m[(i, col)], 0.0));
    Plant {
        m: cplx(&st.m) - sq(a2) * C64::new(h * b * b, 0.0),
        b: cplx(&st.b) - sq(a1) * C64::new(h * b * v, 0.0),
        k: st.k_complex() - sq(a0) * C64::new(h * v * v, 0.0),
        a0c: colv(a0),
        a1c: colv(a1),
        a2c: colv(a2),
        states,
    }
}

/// The physical roots of the open-loop state matrix, each with the null vector of the transfer
/// matrix at the root.
fn open_roots<R: Rational + ?Sized>(fit: &R, st: &Structure, c: &Condition) -> Result<Vec<Root>> {
    let tol = 1e-6 * st.omega_scale;
    let a = rational_state(fit, st, c)?;
    let ps = eigen::real_state_eigenvalues(&a)?;
    Ok(ps.into_iter().filter(|p| p.im > -tol).map(|p| Root { p, x: schur::null_vector(&open_transfer(st, c, p, &fit.eval(p * st.reference_length / c.velocity))) }).collect())
}

impl<R: Rational> FlutterSystem for R {
    fn order(&self, n: usize) -> usize {
        2 * n + self.aero_order(n, false)
    }

    fn order_closed(&self, n: usize, ctl: &Control) -> usize {
        2 * n + self.aero_order(n, true) + ctl.states()
    }

    fn q_of_s(&self, _n: usize, _ncols: usize, s: C64) -> DMatrix<C64> {
        self.eval(s)
    }

    fn plant(&self, st: &Structure, c: &Condition, col: usize) -> Result<Plant> {
        Ok(plant(self, st, c, col))
    }

    fn open_roots(&self, st: &Structure, c: &Condition, _hint: Option<&[Root]>) -> Result<Vec<Root>> {
        open_roots(self, st, c)
    }
}

impl System {
    /// The open-loop state matrix of a rational fit (Padé or minimum-state) at a condition:
    /// states q, q', then the aerodynamic states (for Padé, n per lag term).
    pub fn rational_state(&self, st: &Structure, c: &Condition) -> Result<DMatrix<f64>> {
        match self {
            System::Pade { fit } => rational_state(fit, st, c),
            System::MinState { fit } => rational_state(fit, st, c),
            _ => Err(Error::Settings("no state matrix for this method".into())),
        }
    }
}
