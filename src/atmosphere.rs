//! The ISA 1976 standard atmosphere (ICAO's, the U.S. Standard Atmosphere 1976 below 20 km)
//! from sea level to 20 km of geopotential (pressure) altitude: the troposphere's lapse of
//! 6.5 K/km to 11 km, the isothermal layer at 216.65 K above. Air is a perfect gas with
//! R = 287.05287 J/(kg K) and gamma = 1.4; g0 = 9.80665 m/s^2.

use crate::error::{Error, Result};

/// Sea-level temperature, K.
pub const T0: f64 = 288.15;
/// Sea-level pressure, Pa.
pub const P0: f64 = 101_325.0;
/// The gas constant of air, J/(kg K).
pub const R: f64 = 287.052_87;
/// Standard gravity, m/s^2.
pub const G0: f64 = 9.806_65;
/// The troposphere's lapse rate, K/m.
pub const LAPSE: f64 = 0.0065;
/// The tropopause, m.
pub const TROPOPAUSE: f64 = 11_000.0;
/// The highest altitude served, m.
pub const TOP: f64 = 20_000.0;
/// Sea-level density, kg/m^3 (1.2250).
pub const RHO0: f64 = P0 / (R * T0);

/// The atmosphere at one altitude, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Air {
    /// Geopotential altitude, m.
    pub altitude: f64,
    /// Temperature, K.
    pub temperature: f64,
    /// Pressure, Pa.
    pub pressure: f64,
    /// Density, kg/m^3.
    pub density: f64,
    /// Speed of sound, m/s.
    pub speed_of_sound: f64,
}

/// The ISA at geopotential altitude `h` (m), 0 to 20 km; outside, an error that says so.
pub fn isa(h: f64) -> Result<Air> {
    if !(h.is_finite() && (0.0..=TOP).contains(&h)) {
        return Err(Error::Settings(format!("altitude {h} m: the standard atmosphere here serves 0 to 20,000 m (65,617 ft)")));
    }
    let (t, p) = if h <= TROPOPAUSE {
        let t = T0 - LAPSE * h;
        (t, P0 * (t / T0).powf(G0 / (R * LAPSE)))
    } else {
        let t11 = T0 - LAPSE * TROPOPAUSE;
        let p11 = P0 * (t11 / T0).powf(G0 / (R * LAPSE));
        (t11, p11 * (-G0 * (h - TROPOPAUSE) / (R * t11)).exp())
    };
    Ok(Air { altitude: h, temperature: t, pressure: p, density: p / (R * t), speed_of_sound: (1.4 * R * t).sqrt() })
}

/// The standard atmosphere at an altitude given in a data set's altitude unit (m for SI
/// data, ft for US; geopotential), its density, speed of sound and sea-level density in the
/// data's units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DataAir {
    /// The air in SI.
    pub si: Air,
    /// Density in the data's units.
    pub density: f64,
    /// Speed of sound in the data's velocity unit.
    pub speed_of_sound: f64,
    /// Sea level's density in the data's units (the reference of EAS).
    pub sea_level: f64,
    /// The altitude as given.
    pub altitude: f64,
    /// Its unit: m or ft.
    pub unit: &'static str,
    /// Knots per unit of the data's velocity (US data).
    pub knots_per: Option<f64>,
}

impl DataAir {
    /// The air at altitude `h` in the data's altitude unit (m for SI, ft for US).
    pub fn at(model: &crate::Model, h: f64) -> Result<DataAir> {
        DataAir::at_named(model, h, "altitude")
    }

    /// [`DataAir::at`], its message calling the altitude `name` (`--altitude` on the command
    /// line).
    pub fn at_named(model: &crate::Model, h: f64, name: &str) -> Result<DataAir> {
        let us = model.units == crate::model::Units::US;
        let (metres, unit) = if us { (h * crate::units::FT, "ft") } else { (h, "m") };
        let si = isa(metres).map_err(|_| Error::Settings(format!("{name} {h} {unit}: the standard atmosphere here serves 0 to 20,000 m (65,617 ft) of geopotential altitude")))?;
        // a density in lbf s^2 / L^4 for US data of length L; speeds in L/s
        let ml = model.metres_per_length();
        let rho = |r: f64| r / crate::units::density_to_si(us, ml);
        let knots_per = us.then(|| ml / (1852.0 / 3600.0));
        Ok(DataAir { si, density: rho(si.density), speed_of_sound: si.speed_of_sound / ml, sea_level: rho(RHO0), altitude: h, unit, knots_per })
    }

    /// The equivalent airspeed of a true airspeed `v` here: v sqrt(rho / rho_0).
    pub fn eas(&self, v: f64) -> f64 {
        v * (self.density / self.sea_level).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ICAO / ISA table (geopotential altitude): sea level 1.2250 kg/m^3, 340.294 m/s,
    /// 101,325 Pa; 11 km 0.36392 kg/m^3, 295.070 m/s, 22,632 Pa; 20 km 0.088035 kg/m^3,
    /// 5,474.9 Pa.
    #[test]
    fn the_tabulated_isa() {
        let close = |x: f64, y: f64, tol: f64| (x - y).abs() <= tol * y.abs();
        let a = isa(0.0).unwrap();
        assert!(close(a.density, 1.2250, 5e-5) && close(a.speed_of_sound, 340.294, 2e-6) && a.pressure == P0, "{a:?}");
        let a = isa(11_000.0).unwrap();
        assert!(close(a.density, 0.36392, 2e-5) && close(a.speed_of_sound, 295.070, 2e-6) && close(a.pressure, 22_632.0, 5e-5) && close(a.temperature, 216.65, 1e-12), "{a:?}");
        let a = isa(20_000.0).unwrap();
        assert!(close(a.density, 0.088035, 5e-5) && close(a.pressure, 5_474.9, 5e-5), "{a:?}");
        // continuous at the tropopause
        let (b, c) = (isa(TROPOPAUSE - 1e-6).unwrap(), isa(TROPOPAUSE + 1e-6).unwrap());
        assert!(close(b.density, c.density, 1e-9));
        assert!(isa(-1.0).is_err() && isa(20_001.0).is_err() && isa(f64::NAN).is_err());
    }
}
