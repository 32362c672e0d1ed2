//! The flutter boundary over the flight envelope: at each altitude of the standard atmosphere
//! the matched point, where the aerodynamics' Mach number equals the flight Mach number of the
//! flutter point it gives (V_F / a(h)), and the margin against the design dive speed
//! (14 CFR 25.629: free of flutter up to V_D / M_D enlarged by 15 %).
//!
//! At each altitude the analysis's velocity sweep is scaled to the same dynamic pressures
//! (its velocities times sqrt(rho_sweep / rho(h))) and extended as `--to auto` until a flutter
//! point. The Mach of the aerodynamics M is found by Brent's method on
//! g(M) = V_F(M) / a - M over the data's Mach range, each V_F(M) an analysis on the table
//! interpolated in Mach ([`Model::insert_mach`]), to |g| <= [`MATCH_TOL`]. A matched Mach
//! outside the data's blocks is never extrapolated: the point is analysed at the nearest block
//! and marked.

use crate::atmosphere::DataAir;
use crate::error::{Error, Result};
use crate::flutter::{self, Settings};
use crate::model::{Model, SweepKind};
use serde_json::{json, Value};
use std::fmt::Write;

/// The matched point's tolerance: |V_F / a - M| at most this.
pub const MATCH_TOL: f64 = 1e-4;

/// The airworthiness limits: the design dive speed V_D (an equivalent airspeed in the data's
/// velocity unit) and Mach number M_D, and the margin (0.15: 15 %).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// V_D, equivalent airspeed.
    pub vd: Option<f64>,
    /// M_D.
    pub md: Option<f64>,
    /// The margin above the dive speed the flutter speed must keep.
    pub margin: f64,
}

impl Limits {
    /// The design dive speed as a true airspeed at this air: the lower of V_D (EAS) and
    /// M_D a, the V_D / M_D envelope's boundary at this altitude; None without either.
    pub fn dive_tas(&self, air: &DataAir) -> Option<f64> {
        let vd = self.vd.map(|v| v * (air.sea_level / air.density).sqrt());
        let md = self.md.map(|m| m * air.speed_of_sound);
        match (vd, md) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }
}

/// How the aerodynamics' Mach number was found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Matching {
    /// Matched: |V_F / a - M| <= [`MATCH_TOL`], after this many analyses.
    Matched(usize),
    /// The data has one Mach block: the point is at its Mach, not matched.
    OneBlock,
    /// The flight Mach V_F / a lies above the data's highest block, where the point was
    /// analysed (the flight Mach there is the number held).
    Above(f64),
    /// The flight Mach lies below the data's lowest block.
    Below(f64),
    /// No Mach matches: the flutter speed jumps across V_F / a = M between these two Mach
    /// numbers (another root flutters first on one side).
    Jump(f64, f64),
    /// No flutter point at this altitude up to the end of the extended sweep.
    NoFlutter,
}

/// The flutter point at one altitude.
#[derive(Debug, Clone)]
pub struct EnvelopePoint {
    /// The altitude, in the data's altitude unit.
    pub altitude: f64,
    /// The air there.
    pub air: DataAir,
    /// The aerodynamics' Mach number of the analysis.
    pub mach: f64,
    /// How it was found.
    pub matching: Matching,
    /// The analysis at that Mach (its flutter point, if any, is the envelope's).
    pub analysis: flutter::Analysis,
}

impl EnvelopePoint {
    /// The flutter point.
    pub fn flutter(&self) -> Option<&flutter::FlutterPoint> {
        self.analysis.flutter_point()
    }
    /// The flight Mach number V_F / a.
    pub fn flight_mach(&self) -> Option<f64> {
        self.flutter().map(|f| f.velocity / self.air.speed_of_sound)
    }
}

/// Check the settings an envelope runs with: a velocity sweep (each altitude gives its
/// density), the Mach found, not given.
pub fn check(settings: &Settings) -> Result<()> {
    if settings.sweep.kind != SweepKind::Velocity {
        return Err(Error::Settings("an envelope sweeps the velocity at each altitude's density: a dynamic-pressure sweep does not apply".into()));
    }
    Ok(())
}

/// The matched point at `altitude` (the data's altitude unit). `model` is the data (a block it
/// holds from [`Model::insert_mach`] is replaced).
pub fn matched_point(model: &mut Model, settings: &Settings, altitude: f64) -> Result<EnvelopePoint> {
    check(settings)?;
    let air = DataAir::at(model, altitude)?;
    let mut s = settings.clone();
    let scale = (settings.sweep.density / air.density).sqrt();
    s.sweep.from *= scale;
    s.sweep.to *= scale;
    s.sweep.set_altitude(model, Some(altitude))?;
    let machs: Vec<f64> = model.data_blocks().map(|b| b.mach).collect();
    let (lo, hi) = machs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &m| (a.min(m), b.max(m)));
    let mut runs = 0;
    let mut at = |m: f64, model: &mut Model| -> Result<flutter::Analysis> {
        runs += 1;
        model.insert_mach(m)?;
        let mut s = s.clone();
        s.mach = Some(m);
        flutter::analyze_to_flutter(model, &s)
    };
    let point = |mach: f64, matching: Matching, analysis: flutter::Analysis| EnvelopePoint { altitude, air, mach, matching, analysis };
    let g = |an: &flutter::Analysis, m: f64| an.flutter_point().map(|f| f.velocity / air.speed_of_sound - m);
    if machs.len() == 1 {
        let r = at(lo, model)?;
        let matching = if r.flutter_point().is_some() { Matching::OneBlock } else { Matching::NoFlutter };
        return Ok(point(lo, matching, r));
    }
    let a = at(lo, model)?;
    let ga = g(&a, lo);
    if let Some(x) = ga.filter(|&x| x <= 0.0) {
        return Ok(point(lo, Matching::Below(x + lo), a));
    }
    let b = at(hi, model)?;
    let gb = g(&b, hi);
    match (ga, gb) {
        (None, None) => return Ok(point(hi, Matching::NoFlutter, b)),
        (_, Some(x)) if x >= 0.0 => return Ok(point(hi, Matching::Above(x + hi), b)),
        _ => {}
    }
    // no flutter point at a Mach: its flight Mach above any (the sweep ended below it)
    let far = 10.0 * hi.max(1.0);
    let (fa, fb) = (ga.unwrap_or(far), gb.unwrap_or(far));
    let mut last = None;
    let root = crate::numeric::brent(
        |m| {
            let r = at(m, model)?;
            let v = g(&r, m).unwrap_or(far);
            last = Some((m, r));
            Ok(v)
        },
        lo,
        hi,
        fa,
        fb,
        0.1 * MATCH_TOL / hi.max(1e-3),
    );
    let m = root?;
    let r = match last {
        Some((x, r)) if x == m => r,
        _ => at(m, model)?,
    };
    let res = g(&r, m);
    let matching = match res {
        Some(x) if x.abs() <= MATCH_TOL => Matching::Matched(runs),
        None => Matching::NoFlutter,
        Some(_) => Matching::Jump(m - 1e-4 * hi.max(1.0), m + 1e-4 * hi.max(1.0)),
    };
    Ok(point(m, matching, r))
}

/// The matched point at every altitude.
pub fn envelope(model: &Model, settings: &Settings, altitudes: &[f64]) -> Result<Vec<EnvelopePoint>> {
    let mut m = model.clone();
    altitudes.iter().map(|&h| matched_point(&mut m, settings, h)).collect()
}

/// Parse `H1,H2,...` or `FROM:TO:STEP` (the data's altitude unit), at most 1000 altitudes.
pub fn parse_altitudes(s: &str) -> Result<Vec<f64>> {
    let bad = |why: String| Error::Settings(format!("--altitudes {s:?}: {why}"));
    let list: Vec<f64> = if s.contains(':') {
        let p: Vec<f64> = s.split(':').map(|t| t.trim().parse::<f64>().map_err(|_| bad(format!("{t:?} is not a number")))).collect::<Result<_>>()?;
        let [a, b, step] = p[..] else { return Err(bad("expected FROM:TO:STEP".into())) };
        if !(step > 0.0 && b >= a && a.is_finite() && b.is_finite()) || (b - a) / step > 1000.0 {
            return Err(bad("expected FROM <= TO and a STEP > 0 giving at most 1000 altitudes".into()));
        }
        let n = ((b - a) / step + 1e-9).floor() as usize;
        (0..=n).map(|i| a + step * i as f64).collect()
    } else {
        s.split(',').filter(|t| !t.trim().is_empty()).map(|t| t.trim().parse::<f64>().map_err(|_| bad(format!("{t:?} is not a number")))).collect::<Result<_>>()?
    };
    if list.is_empty() || list.len() > 1000 {
        return Err(bad("expected 1 to 1000 altitudes".into()));
    }
    Ok(list)
}

/// One altitude's JSON object: `altitude`, `density`, `speed_of_sound`, `mach` (of the
/// aerodynamics), `flight_mach`, `matched`, `matching` (what was found, in words),
/// `flutter_point` (as `analyze --json` gives it, with the flight Mach and EAS), `eas`, and with
/// limits `dive_speed` (TAS), `required` and `margin_ok`.
pub fn point_json(model: &Model, p: &EnvelopePoint, limits: &Limits) -> Value {
    let report = crate::report::to_json_at_altitude(&p.analysis, model);
    let f = p.flutter();
    let dive = limits.dive_tas(&p.air);
    let required = dive.map(|d| d * (1.0 + limits.margin));
    // without a flutter point, clear when the extended sweep went past the requirement
    let searched = report["searched_to"]["velocity"].as_f64().unwrap_or(0.0);
    let margin_ok = required.map(|r| f.map_or(searched >= r, |f| f.velocity >= r));
    json!({
        "altitude": p.altitude, "altitude_unit": p.air.unit, "density": p.air.density, "speed_of_sound": p.air.speed_of_sound,
        "mach": p.mach, "flight_mach": p.flight_mach(),
        "matched": matches!(p.matching, Matching::Matched(_)),
        "matching": matching_text(p),
        "mach_interpolation": report["mach_interpolation"],
        "flutter_point": report["flutter_point"],
        "velocity": f.map(|f| f.velocity), "eas": f.map(|f| p.air.eas(f.velocity)),
        "searched_to": searched,
        "dive_speed": dive, "required": required, "margin_ok": margin_ok,
        "dive_speed_eas": dive.map(|d| p.air.eas(d)), "required_eas": required.map(|r| p.air.eas(r)),
        "margin": match (f, dive) { (Some(f), Some(d)) => json!(f.velocity / d - 1.0), _ => Value::Null },
    })
}

/// What the matching found, in words.
pub fn matching_text(p: &EnvelopePoint) -> String {
    match p.matching {
        Matching::Matched(n) => format!("matched: aerodynamics at Mach {:.5}, the flight Mach V_F / a (|difference| <= {MATCH_TOL}, {n} analyses)", p.mach),
        Matching::OneBlock => format!("not matched: the data has one Mach block ({}), the point is at its Mach", p.mach),
        Matching::Above(m) => format!("not matched: at the data's highest Mach, {}, the flutter speed is Mach {m:.4} here, beyond the data (not extrapolated)", p.mach),
        Matching::Below(m) => format!("not matched: at the data's lowest Mach, {}, the flutter speed is Mach {m:.4} here, below the data (not extrapolated)", p.mach),
        Matching::Jump(a, b) => format!("not matched: the flutter speed jumps between Mach {a:.5} and {b:.5} (another root flutters first on one side); the point shown is at Mach {:.5}", p.mach),
        Matching::NoFlutter => "no flutter point up to the end of the extended sweep".into(),
    }
}

/// The envelope's JSON document: `{"points": [...], ...}`.
pub fn to_json(model: &Model, settings: &Settings, points: &[EnvelopePoint], limits: &Limits) -> Value {
    json!({
        "method": settings.method.name(),
        "altitude_unit": if model.units == crate::model::Units::US { "ft" } else { "m" },
        "vd": limits.vd, "md": limits.md, "margin": limits.margin,
        "points": points.iter().map(|p| point_json(model, p, limits)).collect::<Vec<_>>(),
    })
}

/// The envelope as a readable table.
pub fn to_table(model: &Model, settings: &Settings, points: &[EnvelopePoint], limits: &Limits, speed: &crate::report::SpeedUnit) -> String {
    let (_, du, _) = crate::report::unit_names(model);
    let vu = speed.name.clone();
    let sig = crate::report::sig6;
    let sv = |v: f64| sig(v * speed.per_data);
    let mut s = String::new();
    let _ = writeln!(s, "flutterlab envelope | {} | {} | ISA 1976 | matched points (|V_F / a - M| <= {MATCH_TOL})", model.name, settings.method.name());
    if limits.vd.is_some() || limits.md.is_some() {
        let _ = writeln!(s, "dive speed: {}{}{}; required V_F >= (1 + {}) x the dive speed at each altitude (its true airspeed: the lower of V_D and M_D a)", limits.vd.map_or(String::new(), |v| format!("V_D = {} {vu} EAS", sv(v))), if limits.vd.is_some() && limits.md.is_some() { ", " } else { "" }, limits.md.map_or(String::new(), |m| format!("M_D = {m}")), limits.margin);
    }
    let _ = writeln!(s, "\n{:>10} {:>12} {:>10} {:>9} {:>9} {:>12} {:>12} {:>10} {:>12} {:>8}  {}", "ALTITUDE", format!("RHO ({du})"), "A", "MACH", "FLIGHT M", format!("V_F ({vu})"), "EAS", "F (Hz)", "REQUIRED", "MARGIN", "MATCHING");
    for p in points {
        let f = p.flutter();
        let dive = limits.dive_tas(&p.air);
        let req = dive.map(|d| d * (1.0 + limits.margin));
        let ok = match (f, req) {
            (Some(f), Some(r)) => format!("{:+.1}%{}", 100.0 * (f.velocity / dive.unwrap_or(1.0) - 1.0), if f.velocity >= r { "" } else { " LOW" }),
            _ => "-".into(),
        };
        let _ = writeln!(
            s,
            "{:>10} {:>12} {:>10} {:>9} {:>9} {:>12} {:>12} {:>10} {:>12} {:>8}  {}",
            sig(p.altitude),
            sig(p.air.density),
            sv(p.air.speed_of_sound),
            format!("{:.4}", p.mach),
            p.flight_mach().map_or("-".into(), |m| format!("{m:.4}")),
            f.map_or("-".into(), |f| sv(f.velocity)),
            f.map_or("-".into(), |f| sv(p.air.eas(f.velocity))),
            f.map_or("-".into(), |f| sig(f.frequency / (2.0 * std::f64::consts::PI))),
            req.map_or("-".into(), sv),
            ok,
            matching_text(p)
        );
    }
    s
}
