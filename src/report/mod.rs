//! Reports of an analysis: the `--json` object of the command-line contract and the readable
//! table (per root: V, g and f of each sweep point, as an f06 FLUTTER SUMMARY, then the
//! flutter and divergence points).

pub mod f06;

use crate::flutter::{damping, real_root, Analysis, CrossingKind};
use crate::model::{Model, SweepKind};
use serde_json::{json, Value};
use std::fmt::Write;

/// The JSON report.
pub fn to_json(an: &Analysis, model: &Model) -> Value {
    let point = |f: &crate::flutter::FlutterPoint| {
        json!({
            "velocity": f.velocity, "density": f.density, "dynamic_pressure": f.dynamic_pressure,
            "frequency": f.frequency, "frequency_hz": f.frequency / (2.0 * std::f64::consts::PI), "k": f.k, "mode": f.mode,
            "mode_name": model.modes.get(f.mode).map(|m| m.name.clone()).unwrap_or_default(),
            "kind": match f.kind { CrossingKind::Onset => "onset", CrossingKind::Recovery => "recovery" },
            "branch": f.branch,
            "root": f.branch + 1,
            "root_label": root_label(an, f.branch),
            "mode_label": mode_label(model, f.mode),
            "rigid": f.rigid_dominated,
            "shape": {"re": f.shape.iter().map(|z| z.re).collect::<Vec<_>>(), "im": f.shape.iter().map(|z| z.im).collect::<Vec<_>>()},
        })
    };
    let flutter: Vec<Value> = an.flutter.iter().map(point).collect();
    let flutter_point = an.flutter_point().map_or(Value::Null, point);
    let div = |d: &crate::flutter::DivergencePoint| json!({"velocity": d.velocity, "density": d.density, "dynamic_pressure": d.dynamic_pressure, "mode": d.mode});
    let divergence: Vec<Value> = an.divergence.iter().map(div).collect();
    let root_divergence: Vec<Value> = an.root_divergence.iter().map(div).collect();
    // how far the sweep looked (a null flutter point means none up to there)
    let end = an.sweep.condition(an.sweep.to);
    let searched_to = json!({"velocity": end.velocity, "dynamic_pressure": end.dynamic_pressure()});
    json!({
        "method": an.method.name(),
        "mach": an.mach,
        "order": an.order,
        "loop": if an.closed_loop { "closed" } else { "open" },
        "windows": an.windows.iter().map(|w| vec![w.0, w.1]).collect::<Vec<_>>(),
        "pade_range": an.pade_range.map_or(Value::Null, |r| json!([r.0, r.1])),
        "exact_k": an.exact_k,
        "spline": an.spline.as_str(),
        "fit": an.fit_info.map_or(Value::Null, |(it, conv, e)| json!({"iterations": it, "converged": conv, "error": e})),
        "notes": an.notes,
        "sweep": {
            "kind": an.sweep.kind.as_str(),
            "from": an.sweep.from, "to": an.sweep.to, "points": an.sweep.points,
            "density": if an.sweep.kind == SweepKind::Velocity { json!(an.sweep.density) } else { Value::Null },
            "velocity": if an.sweep.kind == SweepKind::DynamicPressure { json!(an.sweep.velocity) } else { Value::Null },
        },
        "flutter": flutter,
        "flutter_point": flutter_point,
        "searched_to": searched_to,
        "divergence": divergence,
        "root_divergence": root_divergence,
        "divergence_warnings": crate::flutter::divergence_disagreements(an),
        "unstable_at_start": unstable_at_start(an, model),
        "k_warnings": k_warnings(an, model),
        "humps": humps(an, model).iter().map(|h| json!({
            "branch": h.branch, "root": h.branch + 1, "root_label": root_label(an, h.branch), "mode": h.mode, "mode_label": mode_label(model, h.mode),
            "velocity": h.velocity, "dynamic_pressure": h.dynamic_pressure, "g": h.g, "frequency": h.frequency, "frequency_hz": h.frequency / (2.0 * std::f64::consts::PI),
        })).collect::<Vec<_>>(),
        "hump_margin": an.hump_margin,
        "atmosphere": Value::Null,
        "structural_damping": an.structural_damping.as_ref().map_or(Value::Null, |d| {
            let mut v = d.to_value();
            v["modal_g"] = json!(modal_g(d, model));
            v
        }),
        "mach_interpolation": an.mach_between.map_or(Value::Null, |(lo, hi)| json!({
            "mach": an.mach, "between": [lo, hi], "weight_upper": (an.mach - lo) / (hi - lo),
            "scheme": "linear in Mach between the two blocks, at the k of both tables inside their shared range",
        })),
    })
}

/// [`to_json`] with the standard atmosphere of the sweep's altitude ([`atmosphere_of`]).
pub fn to_json_at_altitude(an: &Analysis, model: &Model) -> Value {
    let v = to_json(an, model);
    match atmosphere_of(an, model) {
        Some(air) => with_atmosphere(v, &air),
        None => v,
    }
}

/// The air of a velocity sweep at an altitude ([`crate::flutter::Sweep::altitude`]).
pub fn atmosphere_of(an: &Analysis, model: &Model) -> Option<crate::atmosphere::DataAir> {
    let h = an.sweep.altitude.filter(|_| an.sweep.kind == SweepKind::Velocity)?;
    crate::atmosphere::DataAir::at(model, h).ok()
}

/// The report with the atmosphere of an altitude: `"atmosphere"` (the altitude, its unit,
/// density, speed of sound, pressure in Pa, temperature in K) and each flutter point's flight
/// Mach number V / a and equivalent airspeed V sqrt(rho / rho_0) (and for US data both airspeeds
/// in knots, `ktas` and `keas`).
pub fn with_atmosphere(mut v: Value, air: &crate::atmosphere::DataAir) -> Value {
    v["atmosphere"] = json!({
        "altitude": air.altitude, "altitude_unit": air.unit, "density": air.density, "speed_of_sound": air.speed_of_sound,
        "pressure_pa": air.si.pressure, "temperature_k": air.si.temperature, "model": "ISA 1976, geopotential altitude",
    });
    let add = |p: &mut Value| {
        if let Some(vel) = p.get("velocity").and_then(|x| x.as_f64()) {
            let eas = air.eas(vel);
            p["flight_mach"] = json!(vel / air.speed_of_sound);
            p["eas"] = json!(eas);
            // US data: the airspeeds in knots too (1 kn = 1852 m / 3600 s)
            if let Some(m_per_l) = air.knots_per {
                p["ktas"] = json!(vel * m_per_l);
                p["keas"] = json!(eas * m_per_l);
            }
        }
    };
    if let Some(list) = v.get_mut("flutter").and_then(|f| f.as_array_mut()) {
        list.iter_mut().for_each(add);
    }
    if let Some(p) = v.get_mut("flutter_point").filter(|p| p.is_object()) {
        add(p);
    }
    v
}

/// The structural damping g of each row at its natural frequency (0 for a row without one),
/// as [`crate::flutter::Structure::add_damping`] applies it.
pub fn modal_g(d: &crate::damping::StructuralDamping, model: &Model) -> Vec<f64> {
    crate::flutter::Structure::new(model).modal_g(d)
}

/// A hump: a root whose damping rises to within the margin of zero without crossing it, and
/// falls back.
#[derive(Debug, Clone, PartialEq)]
pub struct Hump {
    /// The root (branch).
    pub branch: usize,
    /// The mode dominating it at the peak.
    pub mode: usize,
    /// Velocity, dynamic pressure, g and frequency (rad/s) at the peak (the parabola through
    /// the highest sweep point and its neighbours).
    pub velocity: f64,
    /// Dynamic pressure at the peak.
    pub dynamic_pressure: f64,
    /// The peak's damping, in (-margin, 0].
    pub g: f64,
    /// Frequency at the peak, rad/s.
    pub frequency: f64,
}

/// The humps of an analysis: on each oscillatory root, every interior maximum of g with
/// -margin < g < 0 whose prominence (its height above the higher of the lowest points on
/// either side before a higher one) is at least a tenth of the margin, so that a flat or
/// noisy curve gives none. Rigid-body roots are left out, as for the flutter point.
pub fn humps(an: &Analysis, model: &Model) -> Vec<Hump> {
    let margin = an.hump_margin;
    if !(margin > 0.0) {
        return vec![];
    }
    let wmax = model.omega_scale();
    let mut out = vec![];
    for (b, br) in an.branches.iter().enumerate() {
        let g: Vec<f64> = br.roots.iter().map(|r| if real_root(r.p, wmax) { f64::NAN } else { damping(r.p) }).collect();
        let n = g.len();
        for j in 1..n.saturating_sub(1) {
            if !(g[j] > g[j - 1] && g[j] >= g[j + 1] && g[j] < 0.0 && g[j] > -margin) {
                continue;
            }
            // the lowest point on each side before a higher one (the curve's end, or NaN)
            let side = |it: &mut dyn Iterator<Item = usize>| {
                let mut lo = g[j];
                for i in it {
                    if !g[i].is_finite() || g[i] > g[j] {
                        break;
                    }
                    lo = lo.min(g[i]);
                }
                lo
            };
            let left = side(&mut (0..j).rev());
            let right = side(&mut (j + 1..n));
            if g[j] - left.max(right) < 0.1 * margin {
                continue;
            }
            // the peak of the parabola through the three points (in the sweep's parameter)
            let (x0, x1, x2) = (an.param_of(b, j - 1), an.param_of(b, j), an.param_of(b, j + 1));
            let (y0, y1, y2) = (g[j - 1], g[j], g[j + 1]);
            let d = (x0 - x1) * (x0 - x2) * (x1 - x2);
            let a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d;
            let bb = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d;
            let (xp, gp) = if a < 0.0 {
                let xp = (-bb / (2.0 * a)).clamp(x0.min(x2), x0.max(x2));
                let c = y1 - a * x1 * x1 - bb * x1;
                (xp, (a * xp * xp + bb * xp + c).min(0.0))
            } else {
                (x1, y1)
            };
            let c = an.condition_at(xp);
            let r = &br.roots[j];
            let mode = crate::flutter::dominant_row(&model.mass, &r.x);
            if model.modes.get(mode).is_some_and(|m| m.kind == crate::model::ModeKind::Rigid) {
                continue;
            }
            out.push(Hump { branch: b, mode, velocity: c.velocity, dynamic_pressure: c.dynamic_pressure(), g: gp, frequency: r.p.im });
        }
    }
    out
}

/// The flutter crossings at a k where the method's aerodynamics are not checked by the data
/// ([`crate::flutter::outside_fit`]: outside the analysed block's table, or the fit's range),
/// after a sweep far beyond the table ([`crate::flutter::sweep_off_table`]).
pub fn k_warnings(an: &Analysis, model: &Model) -> Vec<String> {
    let k = &an.k_table[..];
    crate::flutter::sweep_off_table(an, model, k).into_iter().chain(crate::flutter::outside_fit(an, k)).collect()
}

/// The JSON report with every tracked root at every sweep point (`--json --roots`):
/// `"roots": [{"mode", "mode_name", "branch", "root", "points": [{"velocity", "density",
/// "dynamic_pressure", "re", "im", "g", "frequency", "k", "mode", "extrapolated"}]}]`: the
/// branch's `mode` is the row dominating it at its first point, a point's the row dominating it
/// there; `root` is the branch's number as the table names it (1-based); g null for a real root
/// (see [`crate::flutter::real_root`]), frequency = Im p in rad/s, k = Im p b / V; `extrapolated`
/// where the point's k lies outside the table or, for a fitted method, outside the fit range of
/// its dominant row ([`crate::flutter::extrapolation`]).
pub fn to_json_with_roots(an: &Analysis, model: &Model) -> Value {
    let mut v = to_json(an, model);
    let wmax = model.omega_scale();
    let k_table = &an.k_table[..];
    let roots: Vec<Value> = an
        .branches
        .iter()
        .enumerate()
        .map(|(b, br)| {
            let mode = br.roots.first().map_or(0, |r| crate::flutter::dominant_row(&model.mass, &r.x));
            let points: Vec<Value> = br
                .roots
                .iter()
                .enumerate()
                .map(|(j, r)| {
                    let c = point_condition(an, b, j);
                    let k = r.p.im * model.reference_length / c.velocity;
                    let row = crate::flutter::dominant_row(&model.mass, &r.x);
                    json!({
                        "velocity": c.velocity, "density": c.density, "dynamic_pressure": c.dynamic_pressure(),
                        "re": r.p.re, "im": r.p.im,
                        "g": if real_root(r.p, wmax) { Value::Null } else { json!(damping(r.p)) },
                        "frequency": r.p.im, "k": k, "mode": row,
                        "extrapolated": crate::flutter::extrapolation(an, k_table, k.abs(), row).is_some(),
                    })
                })
                .collect();
            json!({"mode": mode, "mode_name": model.modes.get(mode).map(|m| m.name.clone()).unwrap_or_default(), "branch": b, "root": b + 1, "points": points})
        })
        .collect();
    v["roots"] = Value::Array(roots);
    v
}

/// The flight condition of branch b's j-th point (the k-method's branches list velocities at
/// the sweep's density).
fn point_condition(an: &Analysis, b: usize, j: usize) -> crate::flutter::Condition {
    an.condition_at(an.param_of(b, j))
}

/// Whether branch b's j-th root lies where its aerodynamics are extrapolated (see
/// [`crate::flutter::extrapolation`]).
fn point_extrapolated(an: &Analysis, model: &Model, k_table: &[f64], b: usize, j: usize) -> bool {
    let r = &an.branches[b].roots[j];
    let c = point_condition(an, b, j);
    let k = (r.p.im * model.reference_length / c.velocity).abs();
    crate::flutter::extrapolation(an, k_table, k, crate::flutter::dominant_row(&model.mass, &r.x)).is_some()
}

/// A mode row as the readable outputs name it, 1-based as Nastran numbers modes: the data's
/// name when it is already "mode N ..." (the names `import nastran` writes), else
/// "mode N (name)".
pub fn mode_label(model: &Model, row: usize) -> String {
    let n = row + 1;
    match model.modes.get(row) {
        Some(m) if m.name == format!("mode {n}") || m.name.starts_with(&format!("mode {n} ")) => m.name.clone(),
        Some(m) if !m.name.is_empty() => format!("mode {n} ({})", m.name),
        _ => format!("mode {n}"),
    }
}

/// A tracked root as the readable outputs name it, 1-based: "root 5 (starts at 3.71478 Hz)",
/// as the table's ROOT headings.
pub fn root_label(an: &Analysis, b: usize) -> String {
    match an.branches.get(b).and_then(|br| br.roots.first()) {
        Some(r) if r.p.im > 1e-9 => format!("root {} (starts at {} Hz)", b + 1, sig6(r.p.im / (2.0 * std::f64::consts::PI))),
        Some(_) => format!("root {} (a real root at the start)", b + 1),
        None => format!("root {}", b + 1),
    }
}

/// Oscillatory branches already unstable at the start of the sweep, judged inside each row's
/// fit range (its window for the non-Padé methods, the table for the others): see
/// [`crate::flutter::unstable_at_start`].
pub fn unstable_at_start(an: &Analysis, model: &Model) -> Vec<usize> {
    if let Some(b) = &an.unstable_start {
        return b.clone();
    }
    crate::flutter::unstable_at_start(an, &crate::flutter::Structure::new(model), &an.windows)
}

/// A number to six significant digits, in exponent form below 1e-4 and from 1e9 on (never
/// `0.000000` for a small density, nor `16794.45729844621`).
pub fn sig6(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return if x == 0.0 { "0".into() } else { format!("{x}") };
    }
    let e = x.abs().log10().floor() as i32;
    if !(-4..9).contains(&e) {
        format!("{x:.5e}")
    } else {
        format!("{x:.*}", (5 - e).max(0) as usize)
    }
}

/// The data's units of velocity, density and dynamic pressure, for the readable outputs.
pub fn unit_names(model: &Model) -> (String, String, String) {
    let l = model.length();
    match model.units {
        crate::model::Units::SI => ("m/s".into(), model.density_unit(), "Pa".into()),
        crate::model::Units::US => (format!("{l}/s"), model.density_unit(), format!("lbf/{l}^2")),
    }
}

/// The unit the readable tables give speeds in (`--speed-unit m/s|ft/s|kt`): its name and
/// its value per unit of the data's velocity.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedUnit {
    /// The unit's name.
    pub name: String,
    /// Its value of one data velocity unit.
    pub per_data: f64,
}

impl SpeedUnit {
    /// The data's own velocity unit.
    pub fn data(model: &Model) -> SpeedUnit {
        SpeedUnit { name: unit_names(model).0, per_data: 1.0 }
    }
    /// `m/s`, `ft/s` or `kt` (the knot, 1852 m per hour).
    pub fn parse(s: &str, model: &Model) -> crate::Result<SpeedUnit> {
        let metres = match s {
            "m/s" => 1.0,
            "ft/s" => crate::units::FT,
            "kt" => 1852.0 / 3600.0,
            _ => return Err(crate::Error::Settings(format!("--speed-unit {s:?}: expected m/s, ft/s or kt"))),
        };
        Ok(SpeedUnit { name: s.to_string(), per_data: model.metres_per_length() / metres })
    }
}

/// The answer of the readable table, alone (`analyze --summary`): the analysis's line, its
/// warnings, the flutter points, the divergence, the notes and a legend.
pub fn to_summary(an: &Analysis, model: &Model) -> String {
    to_summary_in(an, model, &SpeedUnit::data(model))
}

/// [`to_summary`] with its speeds in `speed` (`--speed-unit`).
pub fn to_summary_in(an: &Analysis, model: &Model, speed: &SpeedUnit) -> String {
    let mut s = String::new();
    let two_pi = 2.0 * std::f64::consts::PI;
    let (_, du, qu) = unit_names(model);
    let vu = &speed.name;
    let sv = |v: f64| sig6(v * speed.per_data);
    let _ = writeln!(s, "flutterlab {} | {} | Mach {} | {} loop | order {} | {} sweep {} to {} ({} points)", an.method.name(), model.name, an.mach, if an.closed_loop { "closed" } else { "open" }, an.order,
        match an.sweep.kind { SweepKind::Velocity => format!("velocity (density {} {du})", sig6(an.sweep.density)), SweepKind::DynamicPressure => format!("dynamic-pressure (velocity {} {vu})", sv(an.sweep.velocity)) },
        if an.sweep.kind == SweepKind::Velocity { sv(an.sweep.from) } else { sig6(an.sweep.from) }, if an.sweep.kind == SweepKind::Velocity { sv(an.sweep.to) } else { sig6(an.sweep.to) }, an.sweep.points);
    if let Some(d) = &an.structural_damping {
        let g = modal_g(d, model);
        let _ = writeln!(s, "structural damping ({}, KDAMP = {}): g = {} on the modes from 1", match d.kdamp { crate::damping::Kdamp::Viscous => "viscous, B = g omega M", crate::damping::Kdamp::ComplexStiffness => "complex stiffness, K (1 + i g)" }, d.kdamp.value(), g.iter().map(|x| sig6(*x)).collect::<Vec<_>>().join(", "));
    }
    if let Some(air) = atmosphere_of(an, model) {
        let _ = writeln!(s, "standard atmosphere (ISA 1976) at {} {}: density {} {du}, speed of sound {} {vu}, {} K, {} Pa", sig6(air.altitude), air.unit, sig6(air.density), sv(air.speed_of_sound), sig6(air.si.temperature), sig6(air.si.pressure));
        if let Some(f) = an.flutter_point() {
            let _ = writeln!(s, "flutter point: flight Mach {}, EAS {} {vu}{}", sig6(f.velocity / air.speed_of_sound), sv(air.eas(f.velocity)), air.knots_per.map_or(String::new(), |kn| format!(" (KTAS {}, KEAS {})", sig6(f.velocity * kn), sig6(air.eas(f.velocity) * kn))));
        }
    }
    if let Some((lo, hi)) = an.mach_between {
        let _ = writeln!(s, "Mach {}: Q interpolated linearly in Mach between the data's blocks at Mach {lo} and {hi} (weight {} on Mach {hi})", an.mach, sig6((an.mach - lo) / (hi - lo)));
    }
    if let Some(r) = an.pade_range {
        let _ = writeln!(s, "Pade fit range k = {} to {}{}", sig6(r.0), sig6(r.1), if an.exact_k.is_empty() { String::from(" (plain least squares)") } else { format!(", exact at k = {}", an.exact_k.iter().map(|k| sig6(*k)).collect::<Vec<_>>().join(", ")) });
    }
    if an.pade_range.is_none() && !an.exact_k.is_empty() {
        let _ = writeln!(s, "every row's fit also exact at k = {} (the automatic windows' exact point)", an.exact_k.iter().map(|k| sig6(*k)).collect::<Vec<_>>().join(", "));
    }
    if let Some((it, conv, e)) = an.fit_info {
        let _ = writeln!(s, "minimum-state fit: {it} double least-squares iterations{}, weighted rms error {:.3} %", if conv { "" } else { " (stopped at the cap before converging)" }, 100.0 * e);
    }
    let unstable = unstable_at_start(an, model);
    if !unstable.is_empty() {
        let names: Vec<String> = unstable.iter().map(|&b| root_label(an, b)).collect();
        let _ = writeln!(s, "WARNING: {} already {} g > 0 at the start of the sweep: {} flutter lies below {}", names.join(", "), if names.len() == 1 { "has" } else { "have" }, if names.len() == 1 { "its" } else { "their" }, sig6(an.sweep.from));
    }
    for w in k_warnings(an, model) {
        let _ = writeln!(s, "WARNING: {w}");
    }
    let _ = writeln!(s, "\nFLUTTER POINTS");
    if an.flutter_point().is_none() {
        let c = an.sweep.condition(an.sweep.to);
        let _ = writeln!(s, "  no flutter point up to V = {} {vu} (q = {} {qu}), the end of the sweep", sv(c.velocity), sig6(c.dynamic_pressure()));
    }
    for f in &an.flutter {
        let kind = match f.kind { CrossingKind::Onset => "onset", CrossingKind::Recovery => "recovery" };
        let _ = writeln!(s, "  {kind:8} V = {} {vu}  rho = {} {du}  q = {} {qu}  omega = {} rad/s ({} Hz)  k = {}  {}, there dominated by {}{}", sv(f.velocity), sig6(f.density), sig6(f.dynamic_pressure), sig6(f.frequency), sig6(f.frequency / two_pi), sig6(f.k), root_label(an, f.branch), mode_label(model, f.mode), if f.rigid_dominated { "  [rigid]" } else { "" });
    }
    let hs = humps(an, model);
    if !hs.is_empty() {
        let _ = writeln!(s, "\nHUMPS (damping rising to within g = {} of zero and falling back)", sig6(an.hump_margin));
        for h in &hs {
            let _ = writeln!(s, "  hump     V = {} {vu}  q = {} {qu}  g = {}  omega = {} rad/s ({} Hz)  {}, there dominated by {}", sv(h.velocity), sig6(h.dynamic_pressure), sig6(h.g), sig6(h.frequency), sig6(h.frequency / two_pi), root_label(an, h.branch), mode_label(model, h.mode));
        }
    }
    let _ = writeln!(s, "\nDIVERGENCE POINTS");
    if an.divergence.is_empty() && an.root_divergence.is_empty() {
        let _ = writeln!(s, "  none in the sweep range");
    }
    for d in &an.divergence {
        let _ = writeln!(s, "  static (k = 0)  V = {} {vu}  rho = {} {du}  q = {} {qu}  {}", sv(d.velocity), sig6(d.density), sig6(d.dynamic_pressure), mode_label(model, d.mode));
    }
    for d in &an.root_divergence {
        let _ = writeln!(s, "  real root      V = {} {vu}  rho = {} {du}  q = {} {qu}  {}", sv(d.velocity), sig6(d.density), sig6(d.dynamic_pressure), mode_label(model, d.mode));
    }
    for w in crate::flutter::divergence_disagreements(an) {
        let _ = writeln!(s, "  WARNING: {w}");
    }
    if !an.notes.is_empty() {
        let _ = writeln!(s, "\nNOTES");
        for n in an.notes.iter().take(20) {
            let _ = writeln!(s, "  {n}");
        }
        if an.notes.len() > 20 {
            let _ = writeln!(s, "  ... and {} more", an.notes.len() - 20);
        }
    }
    let _ = writeln!(s, "\nLEGEND: onset: g from negative to positive (flutter; the flutter point is the lowest onset of a root not dominated by a rigid-body mode); recovery: g back to negative; [rigid]: a root dominated by a rigid-body mode (flight dynamics: listed, not the flutter point); extrapolated: a root at a k outside the table or, for a fitted method, outside the fit range (window) of the row that dominates it, where the fit's roots are its extrapolation (marked in the AERO column; such a crossing of a fitted method is not listed here but named in a WARNING ... outside line); roots and modes are numbered from 1, as Nastran numbers them");
    s
}

/// The readable table: the answer first ([`to_summary`]), then every root at every sweep point
/// (as an f06 FLUTTER SUMMARY: the swept quantity, g, f and p), g shown as 0 where it is
/// round-off (|g| below 1e-12).
pub fn to_table(an: &Analysis, model: &Model) -> String {
    to_table_in(an, model, &SpeedUnit::data(model))
}

/// [`to_table`] with its speeds in `speed` (`--speed-unit`).
pub fn to_table_in(an: &Analysis, model: &Model, speed: &SpeedUnit) -> String {
    let mut s = to_summary_in(an, model, speed);
    let two_pi = 2.0 * std::f64::consts::PI;
    let (_, _, qu) = unit_names(model);
    let vu = &speed.name;
    let sv = |v: f64| sig6(v * speed.per_data);
    let pname = match an.sweep.kind {
        SweepKind::Velocity => format!("V ({vu})"),
        SweepKind::DynamicPressure => format!("q ({qu})"),
    };
    let wmax = model.omega_scale();
    let k_table = &an.k_table[..];
    for (b, br) in an.branches.iter().enumerate() {
        let first = &br.roots[0];
        if first.p.im <= 0.0 && br.roots.iter().all(|r| r.p.im.abs() < 1e-9) {
            let _ = writeln!(s, "\nROOT {} (real root)", b + 1);
        } else {
            let _ = writeln!(s, "\nROOT {} (starts at {} Hz)", b + 1, sig6(first.p.im / two_pi));
        }
        let _ = writeln!(s, "  {:>14} {:>12} {:>12} {:>14} {:>14}  {}", pname, "DAMPING g", "FREQ (Hz)", "REAL p (1/s)", "IMAG p (rad/s)", "AERO");
        for (j, r) in br.roots.iter().enumerate() {
            // a real root has no damping ratio (g = 2 Re p / Im p would be round-off over zero)
            let g = if real_root(r.p, wmax) { f64::NAN } else { damping(r.p) };
            let gs = if !g.is_finite() { format!("{:>12}", "-") } else if g.abs() < 1e-12 { format!("{:>12}", "0") } else { format!("{g:12.5e}") };
            let aero = if point_extrapolated(an, model, k_table, b, j) { "extrapolated" } else { "" };
            let _ = writeln!(s, "  {:>14} {} {:>12} {:14.6e} {:14.6e}  {aero}", if an.sweep.kind == SweepKind::Velocity || an.method.family() == crate::flutter::Family::KSweep { sv(an.param_of(b, j)) } else { sig6(an.param_of(b, j)) }, gs, sig6(r.p.im / two_pi), r.p.re, r.p.im);
        }
    }
    s
}

/// Every root at every sweep point as CSV (the page's CSV export, and the columns of
/// `--roots`): `branch,mode,velocity,dynamic_pressure,density,g,omega,f,re_p,im_p,k`, with `g`
/// empty for a real root; numbers in the data's units, omega in rad/s, f in Hz.
pub fn to_csv(an: &Analysis, model: &Model) -> String {
    use std::fmt::Write;
    let v = to_json_with_roots(an, model);
    let mut s = String::from("branch,mode,velocity,dynamic_pressure,density,g,omega,f,re_p,im_p,k,extrapolated\n");
    for b in v["roots"].as_array().into_iter().flatten() {
        for p in b["points"].as_array().into_iter().flatten() {
            let num = |k: &str| p[k].as_f64().map_or(String::new(), |x| format!("{x:e}"));
            let w = p["frequency"].as_f64().unwrap_or(f64::NAN);
            let _ = writeln!(s, "{},{},{},{},{},{},{},{:e},{},{},{},{}", b["branch"], b["mode"], num("velocity"), num("dynamic_pressure"), num("density"), num("g"), num("frequency"), w / (2.0 * std::f64::consts::PI), num("re"), num("im"), num("k"), u8::from(p["extrapolated"].as_bool().unwrap_or(false)));
        }
    }
    s
}

/// What the page shows of a data set: names, kinds, units, blocks, frequencies.
pub fn model_info(model: &Model) -> Value {
    json!({
        "name": model.name,
        "description": model.description,
        "units": model.units.as_str(),
        "length_unit": model.length(),
        "metres_per_length": model.metres_per_length(),
        "reference_length": model.reference_length,
        "density": model.density,
        "velocity": model.velocity,
        "n": model.n(),
        "ncols": model.ncols(),
        "modes": model.modes.iter().map(|m| json!({"name": m.name, "kind": m.kind.as_str()})).collect::<Vec<_>>(),
        "mode_labels": (0..model.modes.len()).map(|i| mode_label(model, i)).collect::<Vec<_>>(),
        "natural_frequencies": model.natural_frequencies(),
        "blocks": model.data_blocks().map(|b| json!({"mach": b.mach, "k": b.k})).collect::<Vec<_>>(),
        "has_control": model.control.is_some(),
        "to_si": crate::units::to_si(model.units == crate::model::Units::US, model.metres_per_length()),
        "display": crate::units::display_systems(),
        "min_window_points": crate::fit::MIN_WINDOW_POINTS,
        "max_map_k": crate::limits::MAX_MAP_K,
        "control_presets": crate::control::presets(),
        "methods": crate::flutter::methods::table_rows(),
    })
}

/// The tracked roots as flat lists per branch: for branch b, `param[j]`, `re[j]`, `im[j]`
/// and `g[j]` (the swept parameter, Re p, Im p and the damping g = 2 Re p / Im p, or NaN for a
/// real root by [`crate::flutter::real_root`], which V-g and V-f leave out), with the branch's dominant mode at its first point (the same rule
/// as the flutter point's mode).
pub struct BranchData {
    /// First sweep index.
    pub start: usize,
    /// Swept parameter per point.
    pub param: Vec<f64>,
    /// Re p per point.
    pub re: Vec<f64>,
    /// Im p per point.
    pub im: Vec<f64>,
    /// g per point.
    pub g: Vec<f64>,
    /// Velocity per point (the swept velocity, or the fixed one of a dynamic-pressure sweep).
    pub velocity: Vec<f64>,
    /// Dynamic pressure q_D = rho V^2 / 2 per point.
    pub dynamic_pressure: Vec<f64>,
    /// 1 where the point's aerodynamics are extrapolated (see [`to_json_with_roots`]), else 0.
    pub extrapolated: Vec<f64>,
    /// Dominant mode (row) at the first point.
    pub mode: usize,
}

/// Flatten the branches of an analysis.
pub fn branch_data(an: &Analysis, model: &Model) -> Vec<BranchData> {
    let scale = model.omega_scale();
    let k_table = &an.k_table[..];
    an.branches
        .iter()
        .enumerate()
        .map(|(b, br)| {
            let param: Vec<f64> = (0..br.roots.len()).map(|j| an.param_of(b, j)).collect();
            let cond: Vec<_> = (0..br.roots.len()).map(|j| point_condition(an, b, j)).collect();
            let velocity = cond.iter().map(|c| c.velocity).collect();
            let dynamic_pressure = cond.iter().map(|c| c.dynamic_pressure()).collect();
            let re = br.roots.iter().map(|r| r.p.re).collect();
            let im = br.roots.iter().map(|r| r.p.im).collect();
            let g = br.roots.iter().map(|r| if crate::flutter::real_root(r.p, scale) { f64::NAN } else { damping(r.p) }).collect();
            let mode = br.roots.first().map(|r| crate::flutter::dominant_row(&model.mass, &r.x)).unwrap_or(0);
            let extrapolated = (0..br.roots.len()).map(|j| if point_extrapolated(an, model, k_table, b, j) { 1.0 } else { 0.0 }).collect();
            BranchData { start: br.start, param, re, im, g, velocity, dynamic_pressure, extrapolated, mode }
        })
        .collect()
}
