//! # flutterlab
//!
//! Flutter analysis with unsteady aerodynamics in non-Padé form: every row of the generalized
//! aerodynamic force matrix `Q(k)` is fitted by a complex parabola `C0 + C1 (ik) + C2 (ik)^2`
//! over its own reduced-frequency window, and the flutter equation becomes the complex
//! quadratic eigenproblem
//! `[M - rho b^2 C2 / 2] p^2 + [B - rho b V C1 / 2] p + [K - rho V^2 C0 / 2] = 0`
//! with no lag states and no iteration. Roger Padé, p-k and k methods are provided on the same
//! data as references.
//!
//! Convention: `M q'' + B q' + K q = q_D Q(ik) q`, `q_D = rho V^2 / 2`, `k = omega b / V`;
//! damping `g = 2 Re p / Im p`; frequencies in rad/s.
#![warn(missing_docs)]

pub mod aero;
pub mod assemble;
pub mod atmosphere;
pub mod damping;
pub mod eigen;
pub mod envelope;
pub mod error;
pub mod examples;
pub mod fem;
pub mod fit;
pub mod flutter;
pub mod geometry;
pub mod interp;
pub mod limits;
pub mod model;
pub mod nastran;
pub mod numeric;
pub mod report;
pub mod sensitivity;
pub mod spline;
pub mod session;
pub mod units;
pub mod cli;
pub mod control;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

pub use error::{Error, Result};
pub use model::Model;
