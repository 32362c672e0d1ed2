//! The closed loop: a control surface (a control column of Q), an actuator, a sensor and a
//! control law, read from the optional `control` section of `flutter-aero/1`:
//! ```text
//! "control": {
//!   "surface": "flap",                               // a mode of kind "control"
//!   "actuator": {"num": [...], "den": [...]},        // delta(s) / u(s), highest power first
//!   "sensor": {"shape": [...], "quantity": "displacement" | "velocity" | "acceleration"},
//!   "law": {"num": [...], "den": [...]}  or  {"a": [[...]], "b": [[...]], "c": [[...]], "d": [[...]]},
//!   "gain": 1.0
//! }
//! ```
//! `u = gain law(s) y`, `y = shape . q` (or its first or second derivative), `delta = act(s) u`,
//! and the control surface adds `q_D Q[:, surface](p b / V) delta` to the right-hand side.
//! In transfer form the closed-loop flutter matrix is
//! `P(p) - q_D Q_c(p) h(p) shape^T` with `h(p) = act(p) gain law(p) p^r` (r = 0, 1, 2).

use crate::error::{Error, Result};
use crate::model::{Model, ModeKind};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as C64;
use serde_json::Value;

/// What the sensor measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// shape . q
    Displacement,
    /// shape . q'
    Velocity,
    /// shape . q''
    Acceleration,
}

impl Quantity {
    /// The power of p of the sensor.
    pub fn order(self) -> i32 {
        match self {
            Quantity::Displacement => 0,
            Quantity::Velocity => 1,
            Quantity::Acceleration => 2,
        }
    }
}

/// A SISO state-space system `x' = A x + B u, y = C x + D u`.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// A (m x m).
    pub a: DMatrix<f64>,
    /// B (m).
    pub b: DVector<f64>,
    /// C (m).
    pub c: DVector<f64>,
    /// D.
    pub d: f64,
}

impl StateSpace {
    /// Number of states.
    pub fn states(&self) -> usize {
        self.a.nrows()
    }
    /// Transfer function C (sI - A)^-1 B + D at s.
    pub fn eval(&self, s: C64) -> C64 {
        let m = self.states();
        if m == 0 {
            return C64::new(self.d, 0.0);
        }
        let sa = DMatrix::<C64>::from_fn(m, m, |i, j| if i == j { s } else { C64::new(0.0, 0.0) } - self.a[(i, j)]);
        let b = self.b.map(|x| C64::new(x, 0.0));
        match sa.lu().solve(&b) {
            Some(x) => (0..m).map(|i| x[i] * self.c[i]).sum::<C64>() + self.d,
            None => C64::new(f64::INFINITY, 0.0),
        }
    }
    /// Relative degree (number of leading zero Markov parameters D, CB, CAB, ...), capped at
    /// the number of states + 1.
    pub fn relative_degree(&self) -> usize {
        if self.d != 0.0 {
            return 0;
        }
        let m = self.states();
        let scale = self.c.norm() * self.b.norm() * (1.0 + self.a.norm()).powi(m as i32);
        let mut v = self.b.clone();
        for r in 1..=m {
            if self.c.dot(&v).abs() > 1e-12 * scale.max(1e-300) {
                return r;
            }
            v = &self.a * v;
        }
        m + 1
    }
}

/// A transfer function (polynomials in s, highest power first) as a balanced controllable
/// canonical realization: the states are scaled by powers of the geometric mean of the poles,
/// so that a 1000 rad/s actuator does not carry coefficients near 1e9.
pub fn tf_to_ss(num: &[f64], den: &[f64]) -> StateSpace {
    let a0 = den[0];
    let n = den.len() - 1;
    let a: Vec<f64> = den.iter().map(|x| x / a0).collect();
    let mut b = vec![0.0; n + 1];
    let off = n + 1 - num.len();
    for (i, x) in num.iter().enumerate() {
        b[off + i] = x / a0;
    }
    if n == 0 {
        return StateSpace { a: DMatrix::zeros(0, 0), b: DVector::zeros(0), c: DVector::zeros(0), d: b[0] };
    }
    // scale w: |a_n|^(1/n) (the geometric mean of the pole magnitudes), 1 when a_n = 0
    let w = if a[n] != 0.0 { a[n].abs().powf(1.0 / n as f64) } else { 1.0 };
    let w = if w.is_finite() && w > 0.0 { w } else { 1.0 };
    // states x_i = s^(i) z (i = 0..n-1) scaled: xt_i = x_i / w^i
    let mut am = DMatrix::zeros(n, n);
    for i in 0..n - 1 {
        am[(i, i + 1)] = w;
    }
    for j in 0..n {
        // x_n' = -a_n x_0 - ... - a_1 x_{n-1}
        am[(n - 1, j)] = -a[n - j] * w.powi(j as i32) / w.powi(n as i32 - 1);
    }
    let mut bm = DVector::zeros(n);
    bm[n - 1] = 1.0 / w.powi(n as i32 - 1);
    let d = b[0];
    let c = DVector::from_fn(n, |j, _| (b[n - j] - a[n - j] * d) * w.powi(j as i32));
    StateSpace { a: am, b: bm, c, d }
}

/// A third-order actuator `w^3 / ((s + w)(s^2 + 1.4 w s + w^2))` as a `flutter-aero/1`
/// transfer function (the seed's actuator form; the generators and the page's presets use it).
pub fn actuator_tf(w: f64) -> Value {
    serde_json::json!({"num": [w * w * w], "den": [1.0, 2.4 * w, 2.4 * w * w, w * w * w]})
}

/// The page's control presets: `{id, title, patch}`, where `patch` replaces those fields of the
/// control section (an empty patch is the data's own section).
pub fn presets() -> Value {
    serde_json::json!([
        {"id": "data", "title": "the data's own section", "patch": {}},
        {"id": "act300", "title": "actuator: 3rd order, 300 rad/s", "patch": {"actuator": actuator_tf(300.0)}},
        {"id": "act1000", "title": "actuator: 3rd order, 1000 rad/s", "patch": {"actuator": actuator_tf(1000.0)}},
        {"id": "lag200", "title": "law: first-order lag 200 rad/s", "patch": {"law": {"num": [200.0], "den": [1.0, 200.0]}}},
        {"id": "unit", "title": "law: 1 (no dynamics)", "patch": {"law": {"num": [1.0], "den": [1.0]}}},
    ])
}

/// A validated control section.
#[derive(Debug, Clone, PartialEq)]
pub struct Control {
    /// Column of Q of the control surface.
    pub surface: usize,
    /// Name of the surface.
    pub surface_name: String,
    /// Actuator delta / u.
    pub actuator: StateSpace,
    /// Sensor shape (n).
    pub shape: DVector<f64>,
    /// Sensor quantity.
    pub quantity: Quantity,
    /// Law u / y (without the gain).
    pub law: StateSpace,
    /// Gain.
    pub gain: f64,
    /// The section as it was given (written back unchanged with the data).
    pub source: Value,
}

fn inv(field: &str, m: impl Into<String>) -> Error {
    Error::invalid(field, m)
}

fn numbers(v: Option<&Value>, field: &str) -> Result<Vec<f64>> {
    let arr = v.and_then(Value::as_array).ok_or_else(|| inv(field, "expected an array of numbers"))?;
    arr.iter()
        .enumerate()
        .map(|(i, x)| crate::model::finite(Some(x), &format!("{field}[{i}]")))
        .collect()
}

fn matrix(v: Option<&Value>, field: &str) -> Result<DMatrix<f64>> {
    let rows = v.and_then(Value::as_array).ok_or_else(|| inv(field, "expected an array of rows"))?;
    let mut data = Vec::new();
    let mut cols = None;
    for (i, r) in rows.iter().enumerate() {
        let row = numbers(Some(r), &format!("{field}[{i}]"))?;
        match cols {
            None => cols = Some(row.len()),
            Some(c) if c != row.len() => return Err(inv(&format!("{field}[{i}]"), format!("has {} values, the first row has {c}", row.len()))),
            _ => {}
        }
        data.push(row);
    }
    let c = cols.unwrap_or(0);
    Ok(DMatrix::from_fn(data.len(), c, |i, j| data[i][j]))
}

fn tf(v: Option<&Value>, field: &str) -> Result<StateSpace> {
    let o = v.and_then(Value::as_object).ok_or_else(|| inv(field, "expected {\"num\": [...], \"den\": [...]}"))?;
    let mut num = numbers(o.get("num"), &format!("{field}.num"))?;
    let den = numbers(o.get("den"), &format!("{field}.den"))?;
    while num.len() > 1 && num[0] == 0.0 {
        num.remove(0);
    }
    if den.len() > crate::limits::MAX_CONTROL_ORDER + 1 {
        return Err(inv(&format!("{field}.den"), format!("order {} is over the limit of {}", den.len() - 1, crate::limits::MAX_CONTROL_ORDER)));
    }
    if den.is_empty() || den[0] == 0.0 {
        return Err(inv(&format!("{field}.den"), "needs a nonzero leading coefficient"));
    }
    if num.is_empty() {
        return Err(inv(&format!("{field}.num"), "needs at least one coefficient"));
    }
    // normalized by the leading coefficient, as the state form is built
    if num.iter().chain(&den).any(|c| !(c / den[0]).is_finite() || (c / den[0]).abs() > crate::limits::MAX_MAGNITUDE) {
        return Err(inv(&format!("{field}.den"), format!("the leading coefficient {:e} is too small for the others: divided by it they exceed 1e100", den[0])));
    }
    if num.len() > den.len() {
        return Err(inv(field, format!("is not proper: numerator degree {} exceeds denominator degree {}", num.len() - 1, den.len() - 1)));
    }
    Ok(tf_to_ss(&num, &den))
}

impl Control {
    /// The model's control section, parsed when the data was read.
    pub fn from_model(model: &Model) -> Result<Control> {
        model.control.clone().ok_or_else(|| Error::Settings("the data has no control section (needed by --closed-loop)".into()))
    }

    /// Validate a control section against a model.
    pub fn parse(v: &Value, model: &Model) -> Result<Control> {
        let o = v.as_object().ok_or_else(|| inv("control", "expected an object"))?;
        let name = o.get("surface").and_then(Value::as_str).ok_or_else(|| inv("control.surface", "expected the name of a mode of kind \"control\""))?;
        let surface = model
            .modes
            .iter()
            .position(|m| m.name == name && m.kind == ModeKind::Control)
            .ok_or_else(|| {
                let list: Vec<String> = model.modes.iter().filter(|m| m.kind == ModeKind::Control).map(|m| format!("{:?}", m.name)).collect();
                inv("control.surface", format!("{name:?} is not a mode of kind \"control\" (the data has {})", if list.is_empty() { "none".into() } else { list.join(", ") }))
            })?;
        let actuator = tf(o.get("actuator"), "control.actuator")?;
        let so = o.get("sensor").and_then(Value::as_object).ok_or_else(|| inv("control.sensor", "expected {\"shape\": [...], \"quantity\": ...}"))?;
        let shape = numbers(so.get("shape"), "control.sensor.shape")?;
        if shape.len() != model.n() {
            return Err(inv("control.sensor.shape", format!("has {} values, expected {} (one per mode row)", shape.len(), model.n())));
        }
        let quantity = match so.get("quantity").and_then(Value::as_str) {
            Some("displacement") => Quantity::Displacement,
            Some("velocity") => Quantity::Velocity,
            Some("acceleration") => Quantity::Acceleration,
            _ => return Err(inv("control.sensor.quantity", "expected \"displacement\", \"velocity\" or \"acceleration\"")),
        };
        let lv = o.get("law").ok_or_else(|| inv("control.law", "missing"))?;
        let law = if lv.get("num").is_some() || lv.get("den").is_some() {
            tf(Some(lv), "control.law")?
        } else {
            let a = matrix(lv.get("a"), "control.law.a")?;
            let m = a.nrows();
            if m > crate::limits::MAX_CONTROL_ORDER {
                return Err(inv("control.law.a", format!("{m} states are over the limit of {}", crate::limits::MAX_CONTROL_ORDER)));
            }
            if a.ncols() != m {
                return Err(inv("control.law.a", format!("must be square, is {}x{}", m, a.ncols())));
            }
            let b = matrix(lv.get("b"), "control.law.b")?;
            if b.nrows() != m || b.ncols() != 1 {
                return Err(inv("control.law.b", format!("must be {m}x1 (one input), is {}x{}", b.nrows(), b.ncols())));
            }
            let c = matrix(lv.get("c"), "control.law.c")?;
            if c.nrows() != 1 || c.ncols() != m {
                return Err(inv("control.law.c", format!("must be 1x{m} (one output), is {}x{}", c.nrows(), c.ncols())));
            }
            let d = matrix(lv.get("d"), "control.law.d")?;
            if d.nrows() != 1 || d.ncols() != 1 {
                return Err(inv("control.law.d", "must be 1x1"));
            }
            StateSpace { a, b: b.column(0).into_owned(), c: c.row(0).transpose(), d: d[(0, 0)] }
        };
        let gain = match o.get("gain") {
            None | Some(Value::Null) => 1.0,
            Some(g) => crate::model::finite(Some(g), "control.gain")?,
        };
        Ok(Control { surface, surface_name: name.to_string(), actuator, shape: DVector::from_vec(shape), quantity, law, gain, source: v.clone() })
    }

    /// Scalar loop factor `h(p) = act(p) gain law(p) p^r`.
    pub fn h(&self, p: C64) -> C64 {
        self.actuator.eval(p) * self.gain * self.law.eval(p) * p.powi(self.quantity.order())
    }

    /// The rank-one loop matrix `f qc shape^T` (n x n) for the control column qc of Q.
    pub fn loop_matrix(&self, qc: &DVector<C64>, f: C64) -> DMatrix<C64> {
        let n = self.shape.len();
        DMatrix::from_fn(n, n, |i, j| qc[i] * f * self.shape[j])
    }

    /// States added to a state-space eigenproblem: actuator plus law.
    pub fn states(&self) -> usize {
        self.actuator.states() + self.law.states()
    }

    /// The non-Padé and Padé closed loops need delta, delta' and delta'' as actuator states.
    pub fn check_state_form(&self) -> Result<()> {
        let r = self.actuator.relative_degree();
        if r < 3 {
            return Err(inv(
                "control.actuator",
                format!("the non-Padé, Padé and minimum-state closed loops take delta, delta' and delta'' from the actuator's states, so its relative degree (denominator degree minus numerator degree) must be at least 3; it is {r}. p-k and the k-method accept any proper actuator"),
            ));
        }
        Ok(())
    }

    /// Close the loop around a plant in descriptor form: `E_p z' = A_p z + G x_a` with the
    /// sensor `y = H z + J z'`. Returns the closed-loop state matrix (order
    /// `plant + actuator + law`) with the states [z, x_a, x_law].
    pub fn close(&self, ep: &DMatrix<C64>, ap: &DMatrix<C64>, g: &DMatrix<C64>, h: &DVector<C64>, j: &DVector<C64>) -> Result<DMatrix<C64>> {
        let np = ap.nrows();
        let na = self.actuator.states();
        let nc = self.law.states();
        let size = np + na + nc;
        let c = |x: f64| C64::new(x, 0.0);
        let mut e = DMatrix::<C64>::zeros(size, size);
        let mut a = DMatrix::<C64>::zeros(size, size);
        e.view_mut((0, 0), (np, np)).copy_from(ep);
        a.view_mut((0, 0), (np, np)).copy_from(ap);
        a.view_mut((0, np), (np, na)).copy_from(g);
        let gd = self.gain * self.law.d;
        for r in 0..na {
            let ba = self.actuator.b[r];
            e[(np + r, np + r)] = c(1.0);
            for col in 0..np {
                // x_a' = A_a x_a + B_a gain (C_c x_c + D_c (H z + J z'))
                e[(np + r, col)] = -j[col] * (ba * gd);
                a[(np + r, col)] = h[col] * (ba * gd);
            }
            for col in 0..na {
                a[(np + r, np + col)] = c(self.actuator.a[(r, col)]);
            }
            for col in 0..nc {
                a[(np + r, np + na + col)] = c(ba * self.gain * self.law.c[col]);
            }
        }
        for r in 0..nc {
            let bc = self.law.b[r];
            e[(np + na + r, np + na + r)] = c(1.0);
            for col in 0..np {
                e[(np + na + r, col)] = -j[col] * bc;
                a[(np + na + r, col)] = h[col] * bc;
            }
            for col in 0..nc {
                a[(np + na + r, np + na + col)] = c(self.law.a[(r, col)]);
            }
        }
        e.lu().solve(&a).ok_or_else(|| Error::Numeric("the closed-loop descriptor matrix is singular at this flight condition".into()))
    }

    /// Rows (1 x na) giving delta, delta' and delta'' from the actuator states.
    pub fn delta_rows(&self) -> [DVector<f64>; 3] {
        let a = &self.actuator;
        let c0 = a.c.clone();
        let c1 = a.a.transpose() * &c0;
        let c2 = a.a.transpose() * &c1;
        [c0, c1, c2]
    }

    /// Sensor rows on a plant state [q, q', ...] of size np: (H, J).
    pub fn sensor_rows(&self, n: usize, np: usize) -> (DVector<C64>, DVector<C64>) {
        let mut h = DVector::<C64>::zeros(np);
        let mut j = DVector::<C64>::zeros(np);
        for i in 0..n {
            let s = C64::new(self.shape[i], 0.0);
            match self.quantity {
                Quantity::Displacement => h[i] = s,
                Quantity::Velocity => h[n + i] = s,
                Quantity::Acceleration => j[n + i] = s,
            }
        }
        (h, j)
    }
}
