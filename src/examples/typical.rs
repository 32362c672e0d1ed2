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
use crate::flutter::brent;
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
}

impl Default for TypicalSection {
    /// Hodges and Pierce's case: a = -0.2, x_theta = 0.1, mu = 20, r^2 = 0.24, sigma = 0.4,
    /// with b = 1 m, omega_theta = 100 rad/s, rho = 1.225 kg/m^3 and k = 0, 0.02, ..., 2.
    fn default() -> Self {
        TypicalSection { a: -0.2, x_theta: 0.1, mu: 20.0, r2: 0.24, sigma: 0.4, b: 1.0, omega_theta: 100.0, density: 1.225, k: default_k() }
    }
}

/// k = 0, 0.02, ..., 2.0.
pub fn default_k() -> Vec<f64> {
    (0..=100).map(|i| i as f64 * 0.02).collect()
}

impl TypicalSection {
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
        Ok(())
    }

    /// Mass per unit span.
    pub fn mass(&self) -> f64 {
        self.mu * PI * self.density * self.b * self.b
    }

    /// Exact Q(k) (2 x 2).
    pub fn q(&self, k: f64) -> DMatrix<C64> {
        let c = theodorsen(k);
        let ik = C64::new(0.0, k);
        let a = self.a;
        let f = 2.0 * PI * self.b * self.b;
        let one = C64::new(1.0, 0.0);
        let w = one + ik * (0.5 - a);
        let hh = -f * (-k * k + 2.0 * c * ik);
        let ht = -f * (ik + a * k * k + 2.0 * c * w);
        let th = f * (-a * k * k + 2.0 * (a + 0.5) * c * ik);
        let tt = f * (-ik * (0.5 - a) + (0.125 + a * a) * k * k + 2.0 * (a + 0.5) * c * w);
        DMatrix::from_row_slice(2, 2, &[hh, ht, th, tt])
    }

    /// Structural mass and stiffness matrices.
    pub fn structure(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let mb2 = self.mass() * self.b * self.b;
        let wh = self.sigma * self.omega_theta;
        let m = DMatrix::from_row_slice(2, 2, &[mb2, mb2 * self.x_theta, mb2 * self.x_theta, mb2 * self.r2]);
        let k = DMatrix::from_row_slice(2, 2, &[mb2 * wh * wh, 0.0, 0.0, mb2 * self.r2 * self.omega_theta * self.omega_theta]);
        (m, k)
    }

    /// The `flutter-aero/1` model.
    pub fn model(&self) -> Result<Model> {
        self.check()?;
        let (m, k) = self.structure();
        let q = self.k.iter().map(|&k| self.q(k)).collect();
        let uf_guess = 2.2 * self.b * self.omega_theta * (self.mu / 20.0).sqrt();
        Ok(Model {
            name: "typical-section".into(),
            description: format!(
                "2-DOF typical section (plunge h/b, pitch theta) with exact Theodorsen aerodynamics, per unit span. a = {}, x_theta = {}, mu = {}, r^2 = {}, sigma = {}, b = {} m, omega_theta = {} rad/s, rho = {} kg/m^3. Hodges & Pierce's defaults flutter at U_F ~ 2.18 b omega_theta, omega_F ~ 0.65 omega_theta.",
                self.a, self.x_theta, self.mu, self.r2, self.sigma, self.b, self.omega_theta, self.density
            ),
            units: Units::SI,
            reference_length: self.b,
            density: Some(self.density),
            velocity: Some(uf_guess),
            modes: vec![Mode { name: "plunge h/b".into(), kind: ModeKind::Structural }, Mode { name: "pitch theta".into(), kind: ModeKind::Structural }],
            mass: m,
            stiffness: k,
            damping: DMatrix::zeros(2, 2),
            aero: vec![AeroBlock { mach: 0.0, k: self.k.clone(), q }],
            sweep: Some(SweepSpec { kind: SweepKind::Velocity, from: 0.1 * uf_guess, to: 1.6 * uf_guess, points: 60, density: Some(self.density), velocity: None, mach: None }),
            control: None,
        })
    }

    /// Exact flutter point from the analytic C(k): the zero-damping (k-method) condition
    /// solved directly, with Brent's method on k. Returns (U_F, omega_F, k_F) of the highest-k
    /// (lowest-speed) crossing.
    pub fn exact_flutter(&self) -> Result<(f64, f64, f64)> {
        self.check()?;
        let (m, kk) = self.structure();
        let mc = m.map(|x| C64::new(x, 0.0));
        let kc = kk.map(|x| C64::new(x, 0.0));
        // g of each root at k: K x = lambda (M + rho b^2 Q / (2 k^2)) x, lambda = (1 + i g) / w^2
        let roots = |k: f64| -> Result<Vec<(f64, f64)>> {
            let a = &mc + self.q(k) * C64::new(0.5 * self.density * self.b * self.b / (k * k), 0.0);
            let ak = a.lu().solve(&kc).ok_or_else(|| Error::Numeric("singular".into()))?;
            let mus = crate::eigen::schur::eigenvalues(ak)?;
            let mut out: Vec<(f64, f64)> = mus.into_iter().filter_map(|mu| {
                let lam = C64::new(1.0, 0.0) / mu;
                if lam.re > 0.0 { Some((1.0 / lam.re.sqrt(), lam.im / lam.re)) } else { None }
            }).collect();
            out.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
            Ok(out)
        };
        let n = 4000;
        let (k_hi, k_lo) = (3.0f64, 0.005f64);
        let grid: Vec<f64> = (0..n).map(|i| k_hi * (k_lo / k_hi).powf(i as f64 / (n - 1) as f64)).collect();
        let mut prev: Option<(f64, Vec<(f64, f64)>)> = None;
        for &k in &grid {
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

/// The default typical section as a model.
pub fn typical_section() -> Model {
    TypicalSection::default().model().expect("default typical section is valid")
}
