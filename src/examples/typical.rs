//! The 2-DOF (plunge h/b, pitch theta) typical section with exact Theodorsen forces.
//!
//! Theodorsen's lift L (up) and moment M (nose up, about the elastic axis at a semichords aft
//! of midchord), for h positive down, give on the coordinates q = [h/b, theta] the generalized
//! forces `F = q_D Q(ik) q` with
//! ```text
//! Q_hh = -2 pi b^2 [ -k^2 + 2 C ik ]
//! Q_ht = -2 pi b^2 [ ik + a k^2 + 2 C (1 + ik (1/2 - a)) ]
//! Q_th =  2 pi b^2 [ -a k^2 + 2 (a + 1/2) C ik ]
//! Q_tt =  2 pi b^2 [ -ik (1/2 - a) + (1/8 + a^2) k^2 + 2 (a + 1/2) C (1 + ik (1/2 - a)) ]
//! ```
//! and the structure `M = m b^2 [[1, x_t], [x_t, r^2]]`, `K = m b^2 diag(w_h^2, r^2 w_t^2)`,
//! with m = mu pi rho b^2 (per unit span).

use super::theodorsen;
use crate::error::{Error, Result};
use crate::numeric::brent;
use crate::model::{AeroBlock, Mode, ModeKind, Model, SweepKind, SweepSpec, Units};
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

/// Parameters of the typical section.
#[derive(Debug, Clone, PartialEq)]
pub struct TypicalSection {
    /// Elastic axis, semichords aft of midchord.
    pub a: f64,
    /// Centre of gravity aft of the elastic axis, semichords.
    pub x_theta: f64,
    /// Mass ratio m / (pi rho b^2).
    pub mu: f64,
    /// Radius of gyration squared about the elastic axis, semichords^2.
    pub r2: f64,
    /// omega_h / omega_theta.
    pub sigma: f64,
    /// Semichord b.
    pub b: f64,
    /// Pitch frequency (rad/s).
    pub omega_theta: f64,
    /// Density (fixes the mass through mu).
    pub density: f64,
    /// Tabular reduced frequencies.
    pub k: Vec<f64>,
    /// Optional trailing-edge flap.
    pub flap: Option<Flap>,
}

/// A trailing-edge flap on the typical section (Theodorsen 1935, NACA 496).
#[derive(Debug, Clone, PartialEq)]
pub struct Flap {
    /// Hinge position c, semichords aft of midchord (-1 < c < 1).
    pub c: f64,
    /// Flap centre of gravity aft of the hinge, semichords (S_beta = m b x_beta).
    pub x_beta: f64,
    /// Flap radius of gyration squared about the hinge, semichords^2 (I_beta = m b^2 r_beta^2).
    pub r2_beta: f64,
    /// Flap (hinge-spring) frequency, rad/s.
    pub omega_beta: f64,
    /// The flap is a control column (an input deflection) instead of a third structural mode.
    pub as_control: bool,
}

impl Default for Flap {
    /// Hinge at 60% chord (c = 0.2), x_beta = 0.0125, r_beta^2 = 0.00625, omega_beta = 3 omega_theta
    /// (set by the caller), a structural mode.
    fn default() -> Self {
        Flap { c: 0.2, x_beta: 0.0125, r2_beta: 0.00625, omega_beta: 300.0, as_control: false }
    }
}

/// Theodorsen's T-functions T1 ... T14 for hinge c and elastic axis a (index 0 unused).
pub fn t_functions(c: f64, a: f64) -> [f64; 15] {
    let s = (1.0 - c * c).max(0.0).sqrt();
    let ac = c.clamp(-1.0, 1.0).acos();
    let mut t = [0.0; 15];
    t[1] = -(2.0 + c * c) * s / 3.0 + c * ac;
    t[2] = c * (1.0 - c * c) - (1.0 + c * c) * s * ac + c * ac * ac;
    t[3] = -(0.125 + c * c) * ac * ac + 0.25 * c * s * ac * (7.0 + 2.0 * c * c) - 0.125 * (1.0 - c * c) * (5.0 * c * c + 4.0);
    t[4] = -ac + c * s;
    t[5] = -(1.0 - c * c) - ac * ac + 2.0 * c * s * ac;
    t[6] = t[2];
    t[7] = -(0.125 + c * c) * ac + 0.125 * c * s * (7.0 + 2.0 * c * c);
    t[8] = -(2.0 * c * c + 1.0) * s / 3.0 + c * ac;
    t[9] = 0.5 * (s * s * s / 3.0 + a * t[4]);
    t[10] = s + ac;
    t[11] = ac * (1.0 - 2.0 * c) + s * (2.0 - c);
    t[12] = s * (2.0 + c) - ac * (2.0 * c + 1.0);
    t[13] = 0.5 * (-t[7] - (c - a) * t[1]);
    t[14] = 1.0 / 16.0 + 0.5 * a * c;
    t
}

/// Sears' function S(k) = [J0(k) - i J1(k)] C(k) + i J1(k), referred to midchord; S(0) = 1.
pub fn sears(k: f64) -> C64 {
    if k <= 0.0 {
        return C64::new(1.0, 0.0);
    }
    let (j0, j1) = (libm::j0(k), libm::j1(k));
    C64::new(j0, -j1) * theodorsen(k) + C64::new(0.0, j1)
}

impl Default for TypicalSection {
    /// Hodges and Pierce's case: a = -0.2, x_theta = 0.1, mu = 20, r^2 = 0.24, sigma = 0.4,
    /// with b = 1 m, omega_theta = 100 rad/s, rho = 1.225 kg/m^3 and k = 0, 0.02, ..., 2.
    fn default() -> Self {
        TypicalSection { a: -0.2, x_theta: 0.1, mu: 20.0, r2: 0.24, sigma: 0.4, b: 1.0, omega_theta: 100.0, density: 1.225, k: default_k(), flap: None }
    }
}

/// k = 0, 0.02, ..., 2.0.
pub fn default_k() -> Vec<f64> {
    (0..=100).map(|i| i as f64 * 0.02).collect()
}

/// How far above the analytic flutter k a generated table reaches ([`TypicalSection::cover_flutter_k`]).
pub const COVER_KF: f64 = 1.25;

impl TypicalSection {
    /// Extend the k list above its last value, at its last spacing, until it reaches
    /// [`COVER_KF`] times the analytic flutter k (when the exact solve finds one): the default
    /// table (k to 2) stops below the flutter point of light sections stiff in pitch (mu under
    /// about 8 with sigma near 1 flutter at k above 2), where every method would extrapolate the
    /// aerodynamics. The generator applies it when no k list is given; a list unchanged when the
    /// flutter k lies well inside it or there is no flutter. (The exact solve is scanned only
    /// above `k_last / COVER_KF`, on a grid ten times coarser than its own, then refined.)
    pub fn cover_flutter_k(&mut self) {
        let n = self.k.len();
        if n < 2 || self.check().is_err() {
            return;
        }
        let last = self.k[n - 1];
        let Ok((_, _, kf)) = self.exact_scan(None, last / COVER_KF, 400) else { return };
        let step = last - self.k[n - 2];
        let want = COVER_KF * kf;
        if step > 0.0 && want.is_finite() {
            let extra = ((want - last) / step).ceil();
            for i in 1..=(extra.clamp(0.0, 10_000.0) as usize) {
                self.k.push(last + i as f64 * step);
            }
        }
    }

    fn check(&self) -> Result<()> {
        let pos = [("mu", self.mu), ("r2", self.r2), ("sigma", self.sigma), ("b", self.b), ("omega_theta", self.omega_theta), ("density", self.density)];
        for (n, v) in pos {
            if !(v > 0.0 && v.is_finite()) {
                return Err(Error::Settings(format!("typical section: {n} = {v} must be > 0")));
            }
        }
        if !(self.a.is_finite() && self.x_theta.is_finite()) {
            return Err(Error::Settings("typical section: a and x_theta must be finite".into()));
        }
        if self.r2 <= self.x_theta * self.x_theta {
            return Err(Error::Settings(format!("typical section: r2 = {} must exceed x_theta^2 = {} (positive definite mass)", self.r2, self.x_theta * self.x_theta)));
        }
        if self.k.len() < 3 || self.k.windows(2).any(|w| w[1] <= w[0]) || self.k[0] < 0.0 {
            return Err(Error::Settings("typical section: the k list needs at least 3 increasing values >= 0".into()));
        }
        if let Some(f) = &self.flap {
            if !(f.c > -1.0 && f.c < 1.0) {
                return Err(Error::Settings(format!("typical section: flap hinge c = {} must lie inside the chord (-1 < c < 1)", f.c)));
            }
            if !f.x_beta.is_finite() {
                return Err(Error::Settings("typical section: x_beta must be finite".into()));
            }
            if !f.as_control {
                for (n, v) in [("r2_beta", f.r2_beta), ("omega_beta", f.omega_beta)] {
                    if !(v > 0.0 && v.is_finite()) {
                        return Err(Error::Settings(format!("typical section: {n} = {v} must be > 0")));
                    }
                }
                let (m, _) = self.structure();
                if m.clone().cholesky().is_none() {
                    return Err(Error::Settings("typical section: the flap's x_beta and r2_beta make the mass matrix indefinite".into()));
                }
            }
        }
        Ok(())
    }

    /// Mass per unit span.
    pub fn mass(&self) -> f64 {
        self.mu * PI * self.density * self.b * self.b
    }

    /// Exact Q(k) as the model stores it: 2 x 2 without a flap, 3 x 3 with a structural flap,
    /// 2 x 3 with the flap as a control column.
    pub fn q(&self, k: f64) -> DMatrix<C64> {
        let full = self.q_full(k);
        match &self.flap {
            None => full.view((0, 0), (2, 2)).into_owned(),
            Some(f) if f.as_control => full.view((0, 0), (2, 3)).into_owned(),
            Some(_) => full,
        }
    }

    /// Theodorsen's forces on (h/b, theta, beta), 3 x 3, rows the generalized forces
    /// (b P, M_alpha, M_beta) divided by q_D, for q = (h/b, theta, beta) e^{i omega t}.
    /// P is positive down like h; beta is positive trailing edge down. Without a flap the
    /// hinge sits at c = 1 (a flap of zero chord, whose entries vanish).
    pub fn q_full(&self, k: f64) -> DMatrix<C64> {
        let a = self.a;
        let c = self.flap.as_ref().map(|f| f.c).unwrap_or(1.0);
        let t = t_functions(c, a);
        let cc = theodorsen(k);
        let p = C64::new(0.0, k); // ik, the non-dimensional p b / V
        let p2 = p * p;
        let b2 = self.b * self.b;
        let one = C64::new(1.0, 0.0);
        // circulatory downwash at 3/4 chord, per unit of each coordinate
        let rh = p;
        let ra = one + p * (0.5 - a);
        let rb = (one * t[10] + p * (t[11] / 2.0)) / PI;
        let pi = PI;
        // b P / q_D
        let hh = -2.0 * b2 * pi * p2 - 4.0 * pi * b2 * cc * rh;
        let ha = -2.0 * b2 * (pi * p - pi * a * p2) - 4.0 * pi * b2 * cc * ra;
        let hb = -2.0 * b2 * (-t[4] * p - t[1] * p2) - 4.0 * pi * b2 * cc * rb;
        // M_alpha / q_D
        let e = 4.0 * pi * b2 * (a + 0.5) * cc;
        let ah = -2.0 * b2 * (-a * pi * p2) + e * rh;
        let aa = -2.0 * b2 * (pi * (0.5 - a) * p + pi * (0.125 + a * a) * p2) + e * ra;
        let ab = -2.0 * b2 * (one * (t[4] + t[10]) + (t[1] - t[8] - (c - a) * t[4] + 0.5 * t[11]) * p - (t[7] + (c - a) * t[1]) * p2) + e * rb;
        // M_beta / q_D
        let f = 2.0 * b2 * t[12] * cc;
        let bh = -2.0 * b2 * (-t[1] * p2) - f * rh;
        let ba = -2.0 * b2 * ((-2.0 * t[9] - t[1] + t[4] * (a - 0.5)) * p + 2.0 * t[13] * p2) - f * ra;
        let bb = -2.0 * b2 * ((one * (t[5] - t[4] * t[10]) - p * (0.5 * t[4] * t[11]) - p2 * t[3]) / pi) - f * rb;
        DMatrix::from_row_slice(3, 3, &[hh, ha, hb, ah, aa, ab, bh, ba, bb])
    }

    /// Structural mass and stiffness matrices (2 x 2, or 3 x 3 with a structural flap).
    pub fn structure(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let mb2 = self.mass() * self.b * self.b;
        let wh = self.sigma * self.omega_theta;
        match &self.flap {
            Some(f) if !f.as_control => {
                let xa = self.x_theta;
                let (xb, rb) = (f.x_beta, f.r2_beta);
                let cab = rb + (f.c - self.a) * xb;
                let m = DMatrix::from_row_slice(3, 3, &[1.0, xa, xb, xa, self.r2, cab, xb, cab, rb]) * mb2;
                let k = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![wh * wh, self.r2 * self.omega_theta * self.omega_theta, rb * f.omega_beta * f.omega_beta])) * mb2;
                (m, k)
            }
            _ => {
                let m = DMatrix::from_row_slice(2, 2, &[mb2, mb2 * self.x_theta, mb2 * self.x_theta, mb2 * self.r2]);
                let k = DMatrix::from_row_slice(2, 2, &[mb2 * wh * wh, 0.0, 0.0, mb2 * self.r2 * self.omega_theta * self.omega_theta]);
                (m, k)
            }
        }
    }

    /// The `flutter-aero/1` model.
    pub fn model(&self) -> Result<Model> {
        self.check()?;
        let (m, k) = self.structure();
        let q = self.k.iter().map(|&k| self.q(k)).collect();
        let uf_guess = 2.2 * self.b * self.omega_theta * (self.mu / 20.0).sqrt();
        let mut modes = vec![Mode { name: "plunge h/b".into(), kind: ModeKind::Structural }, Mode { name: "pitch theta".into(), kind: ModeKind::Structural }];
        let mut description = format!(
            "Typical section (plunge h/b, pitch theta) with exact Theodorsen aerodynamics, per unit span. a = {}, x_theta = {}, mu = {}, r^2 = {}, sigma = {}, b = {} m, omega_theta = {} rad/s, rho = {} kg/m^3.",
            self.a, self.x_theta, self.mu, self.r2, self.sigma, self.b, self.omega_theta, self.density
        );
        let name = match &self.flap {
            None => {
                description.push_str(" Hodges & Pierce's defaults flutter at U_F ~ 2.18 b omega_theta, omega_F ~ 0.65 omega_theta.");
                "typical-section"
            }
            Some(f) if f.as_control => {
                modes.push(Mode { name: "flap beta".into(), kind: ModeKind::Control });
                description.push_str(" Control law (closed loop): pitch feedback to the flap through a lead filter, beta = gain (s/10 + 1)/(s/100 + 1) theta, gain = -0.2 (trailing edge up for nose up), and a third-order actuator of 600 rad/s; it raises the p-k flutter speed from 218.4 to about 237 m/s (+8.6 %) and the static divergence from 282.8 to 286.4 m/s, stable down to zero speed.");
                description.push_str(&format!(" Trailing-edge flap (Theodorsen's T-functions) as a control column: hinge c = {} semichords aft of midchord; beta in rad, trailing edge down. The flap's own inertia is left out (an actuator drives it).", f.c));
                "typical-section-flap"
            }
            Some(f) => {
                modes.push(Mode { name: "flap beta".into(), kind: ModeKind::Structural });
                description.push_str(&format!(" Third mode: trailing-edge flap (Theodorsen's T-functions), hinge c = {}, x_beta = {}, r_beta^2 = {}, omega_beta = {} rad/s.", f.c, f.x_beta, f.r2_beta, f.omega_beta));
                "typical-section-flap3"
            }
        };
        let n = m.nrows();
        let control = match &self.flap {
            Some(f) if f.as_control => Some(flap_control(n)),
            _ => None,
        };
        valid_with(Model {
            name: name.into(),
            description,
            modes,
            damping: DMatrix::zeros(n, n),
            units: Units::SI,
            length_unit: Some("m".into()),
            reference_length: self.b,
            density: Some(self.density),
            velocity: Some(uf_guess),
            mass: m,
            stiffness: k,
            aero: vec![AeroBlock::new(0.0, self.k.clone(), q)],
            sweep: Some(SweepSpec { kind: SweepKind::Velocity, from: 0.1 * uf_guess, to: 1.6 * uf_guess, points: 60, density: Some(self.density), velocity: None, mach: None }),
            control: None,
            geometry: None,
            structural_damping: None,
        }, control, "typical section")
    }

    /// `n` copies of the 2-DOF section in one model (2n modes): copy c (from 0) has both
    /// frequencies `ratio^c` times the section's, and neighbouring copies are coupled by
    /// `coupling` times the real part of the section's Q (both off-diagonal blocks). A model of
    /// many modes with clustered frequencies, whose flutter points (each copy's, shifted by the
    /// coupling) a test can check against the single section's.
    pub fn copies(&self, n: usize, ratio: f64, coupling: f64) -> Result<Model> {
        if self.flap.is_some() {
            return Err(Error::Settings("--copies takes the 2-DOF section (without --flap)".into()));
        }
        if !(1..=crate::limits::MAX_MODES / 2).contains(&n) {
            return Err(Error::Settings(format!("--copies {n}: expected 1 to {}", crate::limits::MAX_MODES / 2)));
        }
        if !(ratio.is_finite() && ratio > 0.0) || !coupling.is_finite() {
            return Err(Error::Settings(format!("--frequency-ratio {ratio} and --coupling {coupling}: expected a positive ratio and a finite coupling")));
        }
        let mut base = self.model()?;
        let m2 = base.mass.clone();
        let k2 = base.stiffness.clone();
        let size = 2 * n;
        let mut mass = DMatrix::zeros(size, size);
        let mut stiffness = DMatrix::zeros(size, size);
        let mut modes = Vec::with_capacity(size);
        for c in 0..n {
            let f = ratio.powi(c as i32);
            mass.view_mut((2 * c, 2 * c), (2, 2)).copy_from(&m2);
            stiffness.view_mut((2 * c, 2 * c), (2, 2)).copy_from(&(&k2 * (f * f)));
            modes.push(Mode { name: format!("plunge h/b {}", c + 1), kind: ModeKind::Structural });
            modes.push(Mode { name: format!("pitch theta {}", c + 1), kind: ModeKind::Structural });
        }
        let q = base.aero[0]
            .q
            .iter()
            .map(|q2| {
                let mut q = DMatrix::<C64>::zeros(size, size);
                for c in 0..n {
                    q.view_mut((2 * c, 2 * c), (2, 2)).copy_from(q2);
                    if c + 1 < n {
                        let re = q2.map(|z| C64::new(z.re * coupling, 0.0));
                        q.view_mut((2 * c, 2 * c + 2), (2, 2)).copy_from(&re);
                        q.view_mut((2 * c + 2, 2 * c), (2, 2)).copy_from(&re);
                    }
                }
                q
            })
            .collect();
        base.aero = vec![AeroBlock::new(0.0, self.k.clone(), q)];
        base.name = "typical-section-copies".into();
        base.description = format!(
            "{n} copies of the typical section, copy c (from 1) with both frequencies {ratio}^(c - 1) times the first's, neighbouring copies coupled by {coupling} times the real part of the section's Q. The section: {}",
            base.description
        );
        base.modes = modes;
        base.mass = mass;
        base.stiffness = stiffness;
        base.damping = DMatrix::zeros(size, size);
        valid_with(base, None, "typical section copies")
    }

    /// Exact flutter point from the analytic C(k): the zero-damping (k-method) condition
    /// solved directly, with Brent's method on k. Returns (U_F, omega_F, k_F) of the highest-k
    /// (lowest-speed) crossing.
    pub fn exact_flutter(&self) -> Result<(f64, f64, f64)> {
        self.exact_flutter_with(None)
    }

    /// The exact zero-damping solve with a closed loop on the flap column (the flap as a
    /// control column): at each k every root's omega is iterated to a fixed point of
    /// `K x = omega^2 [M + rho b^2 / (2 k^2) (Q(k) + Q_flap(k) h(i omega) shape^T)] x`, with
    /// `h` the loop's actuator, gain, law and sensor at `p = i omega` (exact at g = 0).
    pub fn exact_flutter_with(&self, ctl: Option<&crate::control::Control>) -> Result<(f64, f64, f64)> {
        self.exact_scan(ctl, 0.0, 4000)
    }

    /// The zero-damping solve of [`TypicalSection::exact_flutter_with`] on a grid of `ng`
    /// logarithmic k from 3 to 0.005, scanned from the top down to `k_stop` only (a crossing
    /// below it is not sought).
    fn exact_scan(&self, ctl: Option<&crate::control::Control>, k_stop: f64, ng: usize) -> Result<(f64, f64, f64)> {
        self.check()?;
        let (m, kk) = self.structure();
        let mc = m.map(|x| C64::new(x, 0.0));
        let kc = kk.map(|x| C64::new(x, 0.0));
        let n = mc.nrows();
        // g of each root at k: K x = lambda (M + rho b^2 Q / (2 k^2)) x, lambda = (1 + i g) / w^2
        let solve = |k: f64, w: Option<f64>| -> Result<Vec<(f64, f64)>> {
            let qk = self.q(k);
            let f = 0.5 * self.density * self.b * self.b / (k * k);
            let mut a = &mc + qk.columns(0, n) * C64::new(f, 0.0);
            if let (Some(c), Some(w)) = (ctl, w) {
                a += c.loop_matrix(&qk.column(c.surface).into_owned(), c.h(C64::new(0.0, w)) * f);
            }
            let ak = a.lu().solve(&kc).ok_or_else(|| Error::Numeric("singular".into()))?;
            let mus = crate::eigen::schur::eigenvalues(ak)?;
            let mut out: Vec<(f64, f64)> = mus.into_iter().filter_map(|mu| {
                let lam = C64::new(1.0, 0.0) / mu;
                if lam.re > 0.0 { Some((1.0 / lam.re.sqrt(), lam.im / lam.re)) } else { None }
            }).collect();
            out.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
            Ok(out)
        };
        let roots = |k: f64| -> Result<Vec<(f64, f64)>> {
            let open = solve(k, None)?;
            if ctl.is_none() {
                return Ok(open);
            }
            let mut out = Vec::with_capacity(open.len());
            for (w0, g0) in open {
                let (mut w, mut g) = (w0, g0);
                for _ in 0..200 {
                    let cand = solve(k, Some(w))?;
                    let best = cand.into_iter().min_by(|a, b| (a.0 - w).abs().partial_cmp(&(b.0 - w).abs()).unwrap_or(std::cmp::Ordering::Equal));
                    match best {
                        Some((wn, gn)) => {
                            let done = (wn - w).abs() <= 1e-13 * w;
                            w = wn;
                            g = gn;
                            if done {
                                break;
                            }
                        }
                        None => break,
                    }
                }
                out.push((w, g));
            }
            out.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
            Ok(out)
        };
        let (k_hi, k_lo) = (3.0f64, 0.005f64);
        let grid: Vec<f64> = (0..ng).map(|i| k_hi * (k_lo / k_hi).powf(i as f64 / (ng - 1) as f64)).collect();
        let mut prev: Option<(f64, Vec<(f64, f64)>)> = None;
        for &k in grid.iter().take_while(|&&k| k >= k_stop) {
            let r = roots(k)?;
            if let Some((kp, rp)) = &prev {
                if rp.len() == r.len() {
                    for i in 0..r.len() {
                        // frequency-ordered branch i; onset as V grows (k falls): g from - to +
                        if rp[i].1 < 0.0 && r[i].1 >= 0.0 {
                            let gi = |k: f64| -> Result<f64> {
                                let rr = roots(k)?;
                                Ok(rr.get(i).map(|x| x.1).unwrap_or(f64::NAN))
                            };
                            let kf = brent(gi, *kp, k, rp[i].1, r[i].1, 1e-12)?;
                            let w = roots(kf)?[i].0;
                            return Ok((w * self.b / kf, w, kf));
                        }
                    }
                }
            }
            prev = Some((k, r));
        }
        Err(Error::Numeric("no flutter crossing found for this typical section".into()))
    }
}

pub use crate::control::actuator_tf;

/// The typical section's documented law: pitch through a lead filter to the flap, gain -0.2.
fn flap_control(n: usize) -> serde_json::Value {
    let mut shape = vec![0.0; n];
    shape[1] = 1.0;
    serde_json::json!({
        "surface": "flap beta",
        "actuator": actuator_tf(600.0),
        "sensor": {"shape": shape, "quantity": "displacement"},
        "law": {"num": [0.1, 1.0], "den": [0.01, 1.0]},
        "gain": -0.2
    })
}

/// A generated model checked by the format's own validation: parameters that are finite but
/// so large or small that the forces or matrices overflow are refused, naming the generator.
pub(crate) fn valid_with(model: Model, control: Option<serde_json::Value>, generator: &str) -> Result<Model> {
    // (a number that overflowed is written as null, which the reader names)
    let mut v = model.to_value();
    if let Some(c) = control {
        v["control"] = c;
    }
    Model::from_value(&v).map_err(|e| Error::Settings(format!("{generator}: these parameters give data that is not valid ({}); some value is too large or too small", e.to_string().replace("expected a number, found null", "not a finite number"))))
}

/// The default typical section as a model.
pub fn typical_section() -> Model {
    TypicalSection::default().model().expect("default typical section is valid")
}
