//! What an analysis is asked to do: the method, the window rule, the sweep and its conditions,
//! and the settings that bundle them.

use super::*;

/// How the non-Padé windows are chosen.
#[derive(Debug, Clone, PartialEq)]
pub enum Windows {
    /// The root-following rule (see [`root_windows`]), iterated to the flutter point.
    Auto,
    /// The seed's rule (see [`seed_windows`]), iterated on the flutter velocity.
    Seed,
    /// All tabular k for every row.
    Full,
    /// One window per row.
    Given(Vec<Window>),
}

/// A sweep of flight conditions.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// What is swept.
    pub kind: SweepKind,
    /// First value (velocity or dynamic pressure).
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of points (>= 2).
    pub points: usize,
    /// Density of a velocity sweep.
    pub density: f64,
    /// Velocity of a dynamic-pressure sweep.
    pub velocity: f64,
    /// The standard atmosphere's altitude that gave a velocity sweep's density, in the data's
    /// altitude unit (m for SI data, ft for US; [`Sweep::set_altitude`]); the report then
    /// gives the atmosphere and each flutter point's flight Mach number and EAS.
    pub altitude: Option<f64>,
}

/// A flight condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Condition {
    /// Velocity.
    pub velocity: f64,
    /// Density.
    pub density: f64,
}

impl Condition {
    /// q_D = rho V^2 / 2.
    pub fn dynamic_pressure(&self) -> f64 {
        0.5 * self.density * self.velocity * self.velocity
    }
}

impl Sweep {
    /// The condition at a value of the swept parameter.
    pub fn condition(&self, s: f64) -> Condition {
        match self.kind {
            SweepKind::Velocity => Condition { velocity: s, density: self.density },
            SweepKind::DynamicPressure => Condition { velocity: self.velocity, density: 2.0 * s / (self.velocity * self.velocity) },
        }
    }
    /// The velocity the window rules start from: the top of a velocity sweep (every flutter
    /// point in the range has a k at least that high), the fixed velocity of a
    /// dynamic-pressure sweep.
    pub fn reference_velocity(&self) -> f64 {
        match self.kind {
            SweepKind::Velocity => self.to,
            SweepKind::DynamicPressure => self.velocity,
        }
    }
    /// The swept parameter values.
    pub fn values(&self) -> Vec<f64> {
        (0..self.points).map(|i| self.from + (self.to - self.from) * i as f64 / (self.points - 1) as f64).collect()
    }
    /// The same sweep as another kind, its range carried over: a velocity range becomes the
    /// dynamic pressures from 0 to q at its top (at its density); a dynamic-pressure range
    /// becomes the velocities at `density` (from at least 1e-3 of the sweep's velocity).
    pub fn with_kind(&self, kind: SweepKind, density: f64) -> Sweep {
        let mut s = self.clone();
        if kind == self.kind {
            return s;
        }
        s.kind = kind;
        s.altitude = None;
        match kind {
            SweepKind::DynamicPressure => {
                s.from = 0.0;
                s.to = 0.5 * self.density * self.to * self.to;
            }
            SweepKind::Velocity => {
                s.density = density;
                s.from = (2.0 * self.from.max(0.0) / density).sqrt().max(1e-3 * self.velocity);
                s.to = (2.0 * self.to / density).sqrt();
            }
        }
        s
    }

    /// The density of a velocity sweep from the standard atmosphere at `altitude` (the data's
    /// altitude unit), or (None) no altitude, the density as it is. A dynamic-pressure sweep
    /// refuses an altitude: its density varies.
    pub fn set_altitude(&mut self, model: &Model, altitude: Option<f64>) -> Result<()> {
        self.set_altitude_named(model, altitude, "an altitude")
    }

    /// [`Sweep::set_altitude`], its messages calling the altitude `name` (`--altitude` on the
    /// command line).
    pub fn set_altitude_named(&mut self, model: &Model, altitude: Option<f64>, name: &str) -> Result<()> {
        self.altitude = None;
        let Some(h) = altitude else { return Ok(()) };
        if self.kind == SweepKind::DynamicPressure {
            return Err(Error::Settings(format!("{name} gives the density of a velocity sweep; a dynamic-pressure sweep runs at a fixed velocity, its density 2 q / V^2 at each q")));
        }
        self.density = crate::atmosphere::DataAir::at_named(model, h, name)?.density;
        self.altitude = Some(h);
        Ok(())
    }

    /// [`Sweep::check`], and a velocity sweep's density against the data's units and density
    /// ([`Model::check_density`]).
    pub fn check_for(&self, model: &Model) -> Result<()> {
        self.check()?;
        if self.kind == SweepKind::Velocity {
            model.check_density(self.density)?;
        }
        Ok(())
    }

    /// Check the range and point count.
    pub fn check(&self) -> Result<()> {
        let ok = self.from.is_finite() && self.to.is_finite() && self.to > self.from && self.points >= 2 && self.points <= crate::limits::MAX_SWEEP_POINTS;
        if !ok {
            return Err(Error::Settings(format!("sweep range {} to {} with {} points: need from < to and 2 to {} points (the limit)", self.from, self.to, self.points, crate::limits::MAX_SWEEP_POINTS)));
        }
        match self.kind {
            SweepKind::Velocity => {
                if !(self.from > 0.0) {
                    return Err(Error::Settings("a velocity sweep must start above 0".into()));
                }
                if !(self.density > 0.0 && self.density.is_finite()) {
                    return Err(Error::Settings(format!("density {} must be > 0", self.density)));
                }
            }
            SweepKind::DynamicPressure => {
                if !(self.from >= 0.0) {
                    return Err(Error::Settings("a dynamic-pressure sweep must start at >= 0".into()));
                }
                if !(self.velocity > 0.0 && self.velocity.is_finite()) {
                    return Err(Error::Settings(format!("velocity {} must be > 0", self.velocity)));
                }
            }
        }
        // the end of the sweep in both forms: q_D = rho V^2 / 2 and V must be finite numbers
        let (v, q) = match self.kind {
            SweepKind::Velocity => (self.to, 0.5 * self.density * self.to * self.to),
            SweepKind::DynamicPressure => (self.velocity, self.to),
        };
        let rho = 2.0 * q / (v * v);
        if !(q.is_finite() && rho.is_finite() && (rho * v).is_finite()) {
            return Err(Error::Settings(format!("sweep: at its end (V = {v:e}, q = {q:e}, density {rho:e}) the dynamic pressure or the density overflows a double; choose values of a physical size")));
        }
        Ok(())
    }
}

/// Everything an analysis needs besides the data.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Method.
    pub method: Method,
    /// Windows for the non-Padé methods.
    pub windows: Windows,
    /// The sweep.
    pub sweep: Sweep,
    /// Mach number of the aero block (first block when None).
    pub mach: Option<f64>,
    /// Per mode: force C0 of that column to zero (non-Padé).
    pub zero_c0: Vec<bool>,
    /// Interpolation of the table for p-k and k.
    pub spline: Spline,
    /// Padé lag roots (default rule when None).
    pub lags: Option<Vec<f64>>,
    /// Padé fit range `[k_min, k_max]` ([`default_pade_range`] when None).
    pub pade_range: Option<Window>,
    /// The rational fits (Padé, minimum-state) pass through the table at their own flutter k
    /// (see [`rational_analysis`]); false: plain weighted least squares.
    pub pade_exact: bool,
    /// An exact point of the non-Padé fit over given windows (every row passes through the
    /// table there, interpolated as p-k interpolates it): the automatic windows' exact point,
    /// carried by a windows file (`{"windows": [...], "exact_k": [k]}`) or by the page's
    /// state while its windows are the automatic ones. None: the seed's plain least squares.
    pub exact_k: Option<f64>,
    /// Close the loop with the data's control section.
    pub closed_loop: bool,
    /// Gain of the closed loop (the data's gain when None).
    pub gain: Option<f64>,
    /// Modal structural damping (the data's `structural_damping` by default; None: none).
    pub structural_damping: Option<crate::damping::StructuralDamping>,
    /// A hump is listed when a root's damping rises to within this of zero (g) and falls
    /// back ([`HUMP_MARGIN`] by default: the 3 % damping line).
    pub hump_margin: f64,
}

/// The default damping margin of a hump: g = 0.03, the damping line of military practice.
pub const HUMP_MARGIN: f64 = 0.03;

impl Settings {
    /// Defaults for a model: non-Padé, auto windows, the model's stored sweep or a velocity
    /// sweep from 0.02 V* to 2 V* (V* = omega_1 b / 0.1, omega_1 the lowest elastic
    /// frequency) at the model's density (sea level in its units when absent), 50 points; cubic spline for p-k and k.
    pub fn defaults(model: &Model) -> Settings {
        let sweep = default_sweep(model);
        let mach = model.sweep.as_ref().and_then(|s| s.mach);
        Settings { method: Method::NonPade, windows: Windows::Auto, sweep, mach, zero_c0: vec![], spline: Spline::Cubic, lags: None, pade_range: None, pade_exact: true, exact_k: None, closed_loop: false, gain: None, structural_damping: model.structural_damping.clone(), hump_margin: HUMP_MARGIN }
    }
}

/// The model's stored sweep, or the default rule of [`Settings::defaults`].
pub fn default_sweep(model: &Model) -> Sweep {
    // (without a density of its own, the data's sea level: an SI default on US data would be
    // 515 times it in feet, 1.1e7 in inches)
    let density = model.density.unwrap_or_else(|| model.sea_level_density());
    if let Some(s) = &model.sweep {
        return Sweep {
            kind: s.kind,
            from: s.from,
            to: s.to,
            points: s.points,
            density: s.density.unwrap_or(density),
            velocity: s.velocity.or(model.velocity).unwrap_or(1.0),
            altitude: None,
        };
    }
    let w1 = model.natural_frequencies().into_iter().filter(|&w| w > 0.0).fold(f64::INFINITY, f64::min);
    let w1 = if w1.is_finite() { w1 } else { 1.0 };
    let vstar = w1 * model.reference_length / 0.1;
    Sweep { kind: SweepKind::Velocity, from: 0.02 * vstar, to: 2.0 * vstar, points: 50, density, velocity: model.velocity.unwrap_or(vstar), altitude: None }
}
