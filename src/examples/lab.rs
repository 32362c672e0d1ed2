//! The typical-section lab of the page: the section's parameters by name (the names of
//! `flutterlab generate typical-section`), and the parameter study: U_F / (b omega_theta) and
//! omega_F / omega_theta over a range of one parameter, from the exact zero-damping solve and
//! from the non-Padé method with the automatic windows (the textbook figure).

use super::typical::TypicalSection;
use crate::error::{Error, Result};
use crate::flutter::{self, Settings};

/// The lab's parameters: `[name, the command line's option]`.
pub const PARAMETERS: [(&str, &str); 8] = [("a", "--a"), ("x_theta", "--x-theta"), ("mu", "--mu"), ("r2", "--r2"), ("sigma", "--sigma"), ("omega_theta", "--omega-theta"), ("b", "--b"), ("density", "--density")];

/// The flap's parameters, when the lab's flap is on (a third structural mode): `[name, the
/// command line's option]` (with `--flap`).
pub const FLAP_PARAMETERS: [(&str, &str); 4] = [("c", "--c"), ("x_beta", "--x-beta"), ("r2_beta", "--r2-beta"), ("omega_beta", "--omega-beta")];

impl TypicalSection {
    /// The value of a named parameter (one of [`PARAMETERS`]).
    pub fn param(&self, name: &str) -> Result<f64> {
        Ok(*self.clone().slot(name)?)
    }

    /// Set a named parameter (validated when the model is made).
    pub fn set_param(&mut self, name: &str, v: f64) -> Result<()> {
        if !crate::limits::in_range(v) {
            return Err(Error::Settings(format!("typical section: {name} = {v} is not a finite number within 1e100")));
        }
        *self.slot(name)? = v;
        Ok(())
    }

    fn slot(&mut self, name: &str) -> Result<&mut f64> {
        Ok(match name {
            "a" => &mut self.a,
            "x_theta" => &mut self.x_theta,
            "mu" => &mut self.mu,
            "r2" => &mut self.r2,
            "sigma" => &mut self.sigma,
            "omega_theta" => &mut self.omega_theta,
            "b" => &mut self.b,
            "density" => &mut self.density,
            "c" | "x_beta" | "r2_beta" | "omega_beta" => {
                let Some(f) = self.flap.as_mut() else {
                    return Err(Error::Settings(format!("typical section: {name} describes the flap, which is off")));
                };
                match name {
                    "c" => &mut f.c,
                    "x_beta" => &mut f.x_beta,
                    "r2_beta" => &mut f.r2_beta,
                    _ => &mut f.omega_beta,
                }
            }
            other => return Err(Error::Settings(format!("typical section: no parameter {other:?} (a, x_theta, mu, r2, sigma, omega_theta, b, density; with the flap c, x_beta, r2_beta, omega_beta)"))),
        })
    }
}

/// One point of the study: the parameter's value, the exact and the non-Padé U_F / (b
/// omega_theta) and omega_F / omega_theta (None where there is no flutter or the solve fails).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StudyPoint {
    /// The parameter's value.
    pub value: f64,
    /// Exact: U_F / (b omega_theta), omega_F / omega_theta.
    pub exact: Option<(f64, f64)>,
    /// Non-Padé, automatic windows: the same two.
    pub nonpade: Option<(f64, f64)>,
}

/// The study of `name` from `from` to `to` in `n` points (2 to 200), around `base`.
pub fn study(base: &TypicalSection, name: &str, from: f64, to: f64, n: usize) -> Result<Vec<StudyPoint>> {
    if !(2..=200).contains(&n) || !(from.is_finite() && to.is_finite() && to > from) {
        return Err(Error::Settings(format!("study of {name}: need from < to and 2 to 200 points")));
    }
    (0..n)
        .map(|i| {
            let value = from + (to - from) * i as f64 / (n - 1) as f64;
            let mut t = base.clone();
            t.set_param(name, value)?;
            // (the table reaches past the exact flutter k, as the generator's does)
            t.cover_flutter_k();
            let scale = |u: f64, w: f64| (u / (t.b * t.omega_theta), w / t.omega_theta);
            let exact = t.exact_flutter().ok().map(|(u, w, _)| scale(u, w));
            let nonpade = t.model().ok().and_then(|m| flutter::analyze(&m, &Settings::defaults(&m)).ok()).and_then(|an| an.flutter_point().map(|f| scale(f.velocity, f.frequency)));
            Ok(StudyPoint { value, exact, nonpade })
        })
        .collect()
}
