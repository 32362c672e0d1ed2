//! The unit constants, once: stored numbers are in the data's own consistent units (SI, or US
//! with lengths in ft or in); the page converts them to SI and then to its display system with
//! the factors from here, and never changes a stored number.

use serde_json::{json, Value};

/// Metres per foot (exact).
pub const FT: f64 = 0.3048;
/// Metres per inch (exact).
pub const IN: f64 = 0.0254;
/// Newtons per pound-force (exact: 0.45359237 kg times standard gravity 9.80665 m/s^2).
pub const LBF: f64 = 4.448_221_615_260_5;
/// Kilograms per slug (one lbf s^2 / ft).
pub const SLUG: f64 = LBF / FT;
/// Metres per second per knot (exact: 1852 m per hour).
pub const KNOT: f64 = 1852.0 / 3600.0;

/// The sea-level density of the International Standard Atmosphere, kg/m^3.
pub const SEA_LEVEL_DENSITY: f64 = 1.225;

/// A density is questioned outside this range of multiples of sea level in the data's units
/// (the flight envelope reaches about 1e-3, heavy-gas and pressurized tunnels about 10, water
/// 816): a density given in another system's units lies outside it (SI on inch data is 1.1e7
/// times sea level, inch on SI data 9e-8).
pub const DENSITY_RANGE: (f64, f64) = (1e-4, 1e3);

/// A density more than this factor from the data's own (either way) is questioned: SI on foot
/// data is 515 times, foot on SI data 1/515.
pub const DENSITY_FROM_OWN: f64 = 100.0;

/// Metres per stored length unit: `m`, `ft` or `in`.
pub fn metres_per(length_unit: &str) -> f64 {
    match length_unit {
        "in" => IN,
        "ft" => FT,
        _ => 1.0,
    }
}

/// Kilograms per cubic metre per stored density unit: 1 for SI, lbf s^2 L^-4 for US data with
/// length L in metres.
pub fn density_to_si(us: bool, metres_per_length: f64) -> f64 {
    if us { LBF / metres_per_length.powi(4) } else { 1.0 }
}

/// Factors from the data's stored units to SI: `{length, velocity, density, pressure}`. US data
/// is in lbf, s and its length unit L (slug L^-3 would be lbf s^2 L^-4).
pub fn to_si(us: bool, metres_per_length: f64) -> Value {
    let l = metres_per_length;
    if us {
        json!({"length": l, "velocity": l, "density": density_to_si(true, l), "pressure": LBF / (l * l)})
    } else {
        json!({"length": l, "velocity": l, "density": 1.0, "pressure": 1.0})
    }
}

/// The page's display systems: per quantity the unit's name and its size in SI.
pub fn display_systems() -> Value {
    json!({
        "SI": {"velocity": ["m/s", 1.0], "velocity2": null, "pressure": ["Pa", 1.0], "density": ["kg/m³", 1.0], "length": ["m", 1.0]},
        "US": {"velocity": ["ft/s", FT], "velocity2": ["kn", KNOT], "pressure": ["psf", LBF / (FT * FT)], "density": ["slug/ft³", SLUG / (FT * FT * FT)], "length": ["ft", FT]}
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against published values: 1 slug = 14.593902937 kg, 1 psf = 47.880259 Pa, 1 slug/ft^3 =
    /// 515.378818 kg/m^3 (NIST SP 811, appendix B).
    #[test]
    fn derived_units_match_nist() {
        assert!((SLUG - 14.593_902_937).abs() < 1e-8);
        assert!((LBF / (FT * FT) - 47.880_259).abs() < 1e-5);
        assert!((SLUG / FT.powi(3) - 515.378_818).abs() < 1e-5);
    }
}
