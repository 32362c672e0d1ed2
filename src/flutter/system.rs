//! The system of each method at a flight condition: the structure, the non-Padé quadratic, the
//! rational (Padé, minimum-state) state space with its aerodynamic states, open and closed loop,
//! and the roots.

use super::*;

/// A root with its (structural) eigenvector.
#[derive(Debug, Clone)]
pub struct Root {
    /// Eigenvalue.
    pub p: C64,
    /// Eigenvector over the n structural and rigid modes (unit norm).
    pub x: DVector<C64>,
}

/// Damping g = 2 Re p / Im p.
pub fn damping(p: C64) -> f64 {
    2.0 * p.re / p.im
}

/// The system at a flight condition for one method.
#[derive(Clone)]
pub enum System {
    /// Non-Padé (complex or real coefficients).
    NonPade {
        /// The fit.
        fit: NonPadeFit,
    },
    /// Padé.
    Pade {
        /// The fit.
        fit: PadeFit,
    },
    /// Minimum-state.
    MinState {
        /// The fit.
        fit: MinStateFit,
    },
    /// p-k on the interpolated table.
    PK(PkSystem),
    /// A method whose sweep needs nothing beyond its [`FlutterSystem`] (the g-method).
    Other(std::sync::Arc<dyn FlutterSystem + Send + Sync>),
}

/// The closed-loop plant of a state-space method at a condition: the structural coefficient
/// matrices `M - q_D b^2/V^2 A2` etc. (complex), the control column's force coefficients (n x 1
/// each) and the aerodynamic states.
pub struct Plant {
    pub(crate) m: DMatrix<C64>,
    pub(crate) b: DMatrix<C64>,
    pub(crate) k: DMatrix<C64>,
    pub(crate) a0c: DVector<C64>,
    pub(crate) a1c: DVector<C64>,
    pub(crate) a2c: DVector<C64>,
    pub(crate) states: AeroStates,
}

/// What every method's system answers at a flight condition. The sweep, the crossings, the
/// closed loop and the reports ask only this; each method implements it in its own module:
/// non-Padé in `nonpade.rs`, Padé and minimum-state in `statespace.rs`, p-k in `pk.rs` (the
/// k-method sweeps k instead of the flight condition and has its own `kmethod.rs`).
pub trait FlutterSystem {
    /// Size of the eigenproblem solved at one condition (open loop); 2n by default (the
    /// frequency-domain methods, p-k and the g-method).
    fn order(&self, n: usize) -> usize {
        2 * n
    }
    /// Size of the eigenproblem with a closed loop; 2n by default (a frequency-domain method
    /// closes the loop through its transfer function at each root).
    fn order_closed(&self, n: usize, _ctl: &Control) -> usize {
        2 * n
    }
    /// The fitted Q at s = p b / V (n rows, every column: modes, control, gust); zero by
    /// default, for the methods whose Q is the table's, a function of k, not of p.
    fn q_of_s(&self, n: usize, ncols: usize, _s: C64) -> DMatrix<C64> {
        DMatrix::zeros(n, ncols)
    }
    /// The plant for the closed-loop state matrix; by default an error (a frequency-domain
    /// method has no state matrix).
    fn plant(&self, _st: &Structure, _c: &Condition, _col: usize) -> Result<Plant> {
        Err(Error::Settings("this method solves the table in the frequency domain: it has no closed-loop state matrix".into()))
    }
    /// The physical roots (Im p > -1e-6 omega_scale) with eigenvectors, open loop (p-k: its
    /// own loop as well); `hint` is the previous sweep point's roots.
    fn open_roots(&self, st: &Structure, c: &Condition, hint: Option<&[Root]>) -> Result<Vec<Root>>;
    /// One root continued from `from` (a root at a nearby condition, open loop) by the method's
    /// own local solve, for the crossings' refinement ([`crate::flutter::matched_root`] checks
    /// it against the prediction); None by default, where the method has none (its roots
    /// decide).
    fn continued(&self, _st: &Structure, _c: &Condition, _from: &Root) -> Option<Root> {
        None
    }
    /// The closed loop is a state matrix ([`System::closed_state`]); p-k: no.
    fn state_form(&self) -> bool {
        true
    }
}

/// Structural matrices and reference length shared by all systems.
#[derive(Clone)]
pub struct Structure {
    /// Mass.
    pub m: DMatrix<f64>,
    /// Damping.
    pub b: DMatrix<f64>,
    /// Stiffness.
    pub k: DMatrix<f64>,
    /// The imaginary part of a complex stiffness K (1 + i g) (structural damping with KDAMP =
    /// -1, [`crate::damping`]); None: the stiffness is real.
    pub k_imag: Option<DMatrix<f64>>,
    /// The reference length b of k = omega b / V (the data's `reference_length`; Nastran's
    /// REFC / 2).
    pub reference_length: f64,
    /// Frequency scale (largest in-vacuo frequency, rad/s, at least 1e-6).
    pub omega_scale: f64,
    /// Natural frequencies of the rows.
    pub omega: Vec<f64>,
    /// The closed loop, when the analysis closes it.
    pub control: Option<Control>,
    /// Per row: a rigid-body mode.
    pub rigid: Vec<bool>,
}

impl Structure {
    /// The structure of an analysis: open loop, or closed with the data's control section
    /// (and the settings' gain) when the settings ask for it.
    pub fn for_settings(model: &Model, settings: &Settings) -> Result<Structure> {
        let mut st = Structure::new(model);
        if let Some(d) = &settings.structural_damping {
            st.add_damping(d, settings.method)?;
        }
        if settings.closed_loop {
            let mut c = Control::from_model(model)?;
            if let Some(g) = settings.gain {
                if !g.is_finite() {
                    return Err(Error::Settings(format!("gain {g} is not a finite number")));
                }
                c.gain = g;
            }
            if !settings.method.entry().closed_loop {
                return Err(Error::Settings(format!("--method {} runs open loop here: the closed loop is for the methods {}", settings.method.name(), methods::names_where(|e| e.closed_loop))));
            }
            if settings.method.family().state_form() {
                c.check_state_form()?;
            }
            st.control = Some(c);
        }
        Ok(st)
    }

    /// Modal structural damping on each row with a natural frequency, g_i read at f_i =
    /// omega_i / 2 pi: viscous (B_ii += g_i omega_i M_ii) or complex stiffness (K_ii i g_i as
    /// the stiffness's imaginary part). Complex stiffness has no time-domain form, so the
    /// methods whose state matrices are real (Padé, minimum-state, real non-Padé) refuse it.
    pub fn add_damping(&mut self, d: &crate::damping::StructuralDamping, method: Method) -> Result<()> {
        let n = self.m.nrows();
        let g = self.modal_g(d);
        match d.kdamp {
            crate::damping::Kdamp::Viscous => {
                for i in 0..n {
                    self.b[(i, i)] += g[i] * self.omega[i] * self.m[(i, i)];
                }
            }
            crate::damping::Kdamp::ComplexStiffness => {
                if method.entry().real_state {
                    return Err(Error::Settings(format!(
                        "structural damping as complex stiffness (KDAMP = -1) has no time-domain form, and --method {} builds a real state matrix: use KDAMP = 1 (viscous, B = g omega M), or the methods {}",
                        method.name(),
                        methods::names_where(|e| !e.real_state)
                    )));
                }
                let mut ki = DMatrix::zeros(n, n);
                for i in 0..n {
                    ki[(i, i)] = g[i] * self.k[(i, i)];
                }
                self.k_imag = Some(ki);
            }
        }
        Ok(())
    }

    /// The structural damping g of each row at its natural frequency f_i = omega_i / 2 pi, 0 for
    /// a row without one.
    pub fn modal_g(&self, d: &crate::damping::StructuralDamping) -> Vec<f64> {
        (0..self.m.nrows()).map(|i| if self.zero_frequency(i) { 0.0 } else { d.g_at(self.omega[i] / (2.0 * std::f64::consts::PI)) }).collect()
    }

    /// The stiffness as a complex matrix (with the complex stiffness's imaginary part).
    pub fn k_complex(&self) -> DMatrix<C64> {
        match &self.k_imag {
            Some(ki) => self.k.zip_map(ki, |a, b| C64::new(a, b)),
            None => cplx(&self.k),
        }
    }

    /// The eigenvector is dominated ([`dominant_row`]) by a rigid-body row.
    pub fn rigid_dominated(&self, x: &DVector<C64>) -> bool {
        self.rigid.get(dominant_row(&self.m, x)).copied().unwrap_or(false)
    }

    /// Row i has no in-vacuo frequency: a rigid-body mode, or any row with omega_i = 0 (to
    /// 1e-6 of the largest).
    pub fn zero_frequency(&self, i: usize) -> bool {
        self.rigid.get(i).copied().unwrap_or(false) || !(self.omega[i] > 1e-6 * self.omega_scale)
    }

    /// The eigenvector is dominated by a row without an in-vacuo frequency
    /// ([`Structure::zero_frequency`]).
    pub fn zero_frequency_dominated(&self, x: &DVector<C64>) -> bool {
        self.zero_frequency(dominant_row(&self.m, x))
    }

    /// From a model.
    pub fn new(model: &Model) -> Structure {
        let omega = model.natural_frequencies();
        let omega_scale = model.omega_scale();
        let rigid = model.modes.iter().map(|m| m.kind == ModeKind::Rigid).collect();
        Structure { m: model.mass.clone(), b: model.damping.clone(), k: model.stiffness.clone(), k_imag: None, reference_length: model.reference_length, omega_scale, omega, control: None, rigid }
    }
}

/// The aerodynamic states of a rational approximation (Padé lags or minimum-state states),
/// in the common form `z_j' = -(V/b) gamma_j z_j + input_q_j q' + input_control_j delta'`,
/// with the force `q_D force z` on the structural rows.
pub struct AeroStates {
    pub(crate) gamma: Vec<f64>,
    pub(crate) input_q: DMatrix<f64>,
    pub(crate) input_control: Vec<f64>,
    pub(crate) force: DMatrix<f64>,
}

impl AeroStates {
    pub(crate) fn none(n: usize) -> AeroStates {
        AeroStates { gamma: vec![], input_q: DMatrix::zeros(0, n), input_control: vec![], force: DMatrix::zeros(n, 0) }
    }
}

/// The open-loop transfer matrix `M p^2 + B p + K - q_D Q` at a root p, with `qf` the fitted Q
/// at s = p b / V (its first n columns are used).
pub(crate) fn open_transfer(st: &Structure, c: &Condition, p: C64, qf: &DMatrix<C64>) -> DMatrix<C64> {
    let n = st.m.nrows();
    cplx(&st.m) * (p * p) + cplx(&st.b) * p + st.k_complex() - square(qf, n) * C64::new(c.dynamic_pressure(), 0.0)
}

pub(crate) fn cplx(m: &DMatrix<f64>) -> DMatrix<C64> {
    m.map(|x| C64::new(x, 0.0))
}

pub(crate) fn square(m: &DMatrix<C64>, n: usize) -> DMatrix<C64> {
    m.view((0, 0), (n, n)).into_owned()
}

impl System {
    /// The method behind the system.
    pub fn method(&self) -> &dyn FlutterSystem {
        match self {
            System::NonPade { fit } => fit,
            System::Pade { fit } => fit,
            System::MinState { fit } => fit,
            System::PK(pk) => pk,
            System::Other(m) => m.as_ref(),
        }
    }

    /// Size of the eigenproblem solved at one condition.
    pub fn order(&self, n: usize) -> usize {
        self.method().order(n)
    }

    /// Size of the eigenproblem with a closed loop: the actuator and law states, and for Padé
    /// one lag state per lag term for the control column. p-k stays 2n (the loop enters
    /// through its transfer function at the current root).
    pub fn order_closed(&self, n: usize, ctl: &Control) -> usize {
        self.method().order_closed(n, ctl)
    }

    /// The non-Padé quadratic at a condition.
    pub fn nonpade_quadratic(st: &Structure, fit: &NonPadeFit, c: &Condition) -> Quadratic {
        nonpade::quadratic(st, fit, c)
    }

    /// Transfer (n x n) matrix P(p) = M p^2 + B p + K - q_D Q(p b / V) of the system.
    pub fn transfer(&self, st: &Structure, c: &Condition, p: C64) -> DMatrix<C64> {
        let n = st.m.nrows();
        let qd = c.dynamic_pressure();
        let s = p * st.reference_length / c.velocity;
        let ncols = match &st.control {
            Some(ctl) => ctl.surface + 1,
            None => n,
        };
        let qf = self.method().q_of_s(n, ncols, s);
        let mut out = open_transfer(st, c, p, &qf);
        if let Some(ctl) = &st.control {
            out -= ctl.loop_matrix(&qf.column(ctl.surface).into_owned(), ctl.h(p) * qd);
        }
        out
    }

    /// The closed-loop state matrix (complex) at a condition: non-Padé, Padé or minimum-state
    /// plant with the actuator and the law (see [`Control::close`]).
    pub fn closed_state(&self, st: &Structure, ctl: &Control, c: &Condition) -> Result<DMatrix<C64>> {
        let n = st.m.nrows();
        let (b, v) = (st.reference_length, c.velocity);
        let qd = c.dynamic_pressure();
        let [d0, d1, d2] = ctl.delta_rows();
        let na = ctl.actuator.states();
        let Plant { m: mb, b: bb, k: kb, a0c, a1c, a2c, states } = self.method().plant(st, c, ctl.surface)?;
        let ns = states.gamma.len();
        // plant states: q, q', the aerodynamic states
        let np = 2 * n + ns;
        let one = C64::new(1.0, 0.0);
        let mut ep = DMatrix::<C64>::identity(np, np);
        ep.view_mut((n, n), (n, n)).copy_from(&mb);
        let mut ap = DMatrix::<C64>::zeros(np, np);
        let mut g = DMatrix::<C64>::zeros(np, na);
        for i in 0..n {
            ap[(i, n + i)] = one;
        }
        ap.view_mut((n, 0), (n, n)).copy_from(&(-kb));
        ap.view_mut((n, n), (n, n)).copy_from(&(-bb));
        // control force on the structure: q_D (A0c delta + A1c (b/V) delta' + A2c (b/V)^2 delta'')
        for i in 0..n {
            for t in 0..na {
                g[(n + i, t)] = (a0c[i] * d0[t] + a1c[i] * (b / v * d1[t]) + a2c[i] * (b * b / (v * v) * d2[t])) * qd;
            }
        }
        // aerodynamic state z: z' = -(V/b) gamma z + input_q q' + input_control delta', force q_D F z
        for z in 0..ns {
            let off = 2 * n + z;
            for i in 0..n {
                ap[(n + i, off)] = C64::new(states.force[(i, z)] * qd, 0.0);
                ap[(off, n + i)] = C64::new(states.input_q[(z, i)], 0.0);
            }
            ap[(off, off)] = C64::new(-v / b * states.gamma[z], 0.0);
            for t in 0..na {
                g[(off, t)] = C64::new(states.input_control[z] * d1[t], 0.0);
            }
        }
        let (hs, js) = ctl.sensor_rows(n, np);
        ctl.close(&ep, &ap, &g, &hs, &js)
    }

    /// Physical roots (Im p > -tol) with eigenvectors. `hint` is the previous sweep point's
    /// roots (used by p-k as starting values).
    pub fn roots(&self, st: &Structure, c: &Condition, hint: Option<&[Root]>) -> Result<Vec<Root>> {
        let tol = 1e-6 * st.omega_scale;
        if let (Some(ctl), true) = (&st.control, self.method().state_form()) {
            let a = self.closed_state(st, ctl, c)?;
            let ps = eigen::complex_state_eigenvalues(&a)?;
            return Ok(ps.into_iter().filter(|p| p.im > -tol).map(|p| Root { p, x: schur::null_vector(&self.transfer(st, c, p)) }).collect());
        }
        self.method().open_roots(st, c, hint)
    }
}
