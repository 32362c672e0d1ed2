//! The FLUTTER SUMMARY tables as MSC Nastran prints them in its f06 (`analyze --format f06`):
//! one page per root, POINT = the root's number, its rows KFREQ, 1./KFREQ, VELOCITY, DAMPING,
//! FREQUENCY (Hz) and the complex eigenvalue (Re p, Im p in rad/s), in Nastran's columns
//! (F14.4, E20.7, 5E18.7), so that pyNastran's flutter reader and its plots read them and a
//! user can set them beside their own f06.
//!
//! What Nastran's layout cannot say is said on the pages' title lines: the method (METHOD is
//! PK, or KE for the k-method, the two table layouts pyNastran reads), the data set. A real root
//! is printed as Nastran prints one: KFREQ 0, 1./KFREQ 9.9999996E+24, frequency 0 and the damping
//! 2 p b / (V ln 2). Roots tracked over different parts of the sweep go to separate SUBCASEs
//! (pyNastran needs every POINT of a subcase to have the same rows). The density ratio is
//! the sweep's density over the data's reference density (its `density`, RHOREF of a Nastran
//! import), or over sea level's when it has none.

use crate::error::{Error, Result};
use crate::flutter::{real_root, Analysis, Family};
use crate::model::{Model, SweepKind};
use std::fmt::Write;

/// `x` as Fortran's E`w`.7: `-1.2345678E+02`, right-aligned in `w` columns.
pub fn fortran_e(x: f64, w: usize) -> String {
    fortran_ep(x, w, 7)
}

/// `x` as Fortran's E`w`.`p`.
pub fn fortran_ep(x: f64, w: usize, p: usize) -> String {
    let s = format!("{x:.p$E}");
    let (m, e) = s.split_once('E').unwrap_or((&s, "0"));
    let e: i32 = e.parse().unwrap_or(0);
    format!("{:>w$}", format!("{m}E{}{:02}", if e < 0 { '-' } else { '+' }, e.abs()))
}

/// What both of Nastran's tables need: a velocity sweep at one density (or the k-method's
/// branches), else one line naming the format; then the largest in-vacuo frequency (the
/// real-root rule's scale) and b.
fn nastran_table(an: &Analysis, model: &Model, format: &str) -> Result<(f64, f64)> {
    if an.sweep.kind != SweepKind::Velocity && an.method.family() != Family::KSweep {
        return Err(Error::Settings(format!("--format {format} prints Nastran's PK table, a velocity sweep at one density: use --sweep velocity")));
    }
    Ok((model.omega_scale(), model.reference_length))
}

/// The f06 text of an analysis (a velocity sweep).
pub fn to_f06(an: &Analysis, model: &Model) -> Result<String> {
    let (wmax, b) = nastran_table(an, model, "f06")?;
    let rho_ref = model.density.unwrap_or_else(|| model.sea_level_density());
    let method = if an.method.family() == Family::KSweep { "KE" } else { "PK" };
    // roots tracked over the same sweep points share a subcase
    let mut groups: Vec<((usize, usize), Vec<usize>)> = vec![];
    for (i, br) in an.branches.iter().enumerate() {
        let key = (br.start, br.roots.len());
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(i),
            None => groups.push((key, vec![i])),
        }
    }
    let mut s = String::new();
    let mut page = 0;
    for (sub, (_, list)) in groups.iter().enumerate() {
        for &bi in list {
            let br = &an.branches[bi];
            page += 1;
            let title = format!("FLUTTERLAB {} ({} method, Mach {})", model.name.to_uppercase(), an.method.name(), an.mach);
            let title: String = title.chars().filter(|c| c.is_ascii() && !c.is_ascii_control()).take(75).collect();
            let _ = writeln!(s, "1    {title:<75}{:>40}   PAGE {page:5}", "flutterlab");
            let _ = writeln!(s, "      FLUTTER ANALYSIS");
            let _ = writeln!(s, "0     {:<103}SUBCASE {}", format!("{method} METHOD"), sub + 1);
            let _ = writeln!(s, "0{:55}FLUTTER  SUMMARY", "");
            let _ = writeln!(s, "{:25}CONFIGURATION = {:<8}     XY-SYMMETRY = {:<10}     XZ-SYMMETRY = {}", "", "FLUTTERL", "UNKNOWN", "UNKNOWN");
            let _ = writeln!(s, "       POINT = {:4}     MACH NUMBER = {:7.4}     DENSITY RATIO = {}     METHOD = {method:<4}", bi + 1, an.mach, fortran_ep(an.sweep.density / rho_ref, 11, 4));
            let _ = writeln!(s);
            let _ = writeln!(s);
            let _ = writeln!(s, "       KFREQ            1./KFREQ         VELOCITY            DAMPING         FREQUENCY            COMPLEX   EIGENVALUE");
            for (j, r) in br.roots.iter().enumerate() {
                let [k, kinv, v, g, f, re, im] = row(an, bi, j, r.p, b, wmax);
                let _ = writeln!(s, "{:14.4}{}{}{}{}{}{}", k, fortran_e(kinv, 20), fortran_e(v, 18), fortran_e(g, 18), fortran_e(f, 18), fortran_e(re, 18), fortran_e(im, 18));
            }
        }
    }
    if page == 0 {
        return Err(Error::Settings("--format f06: the analysis has no roots to print".into()));
    }
    let _ = writeln!(s);
    Ok(s)
}

/// One root's row as Nastran prints it: KFREQ, 1./KFREQ, VELOCITY, DAMPING, FREQUENCY (Hz),
/// Re p, Im p; a real root with KFREQ 0, 1./KFREQ 9.9999996E+24, frequency 0 and the damping
/// 2 p b / (V ln 2).
fn row(an: &Analysis, bi: usize, j: usize, p: num_complex::Complex64, b: f64, wmax: f64) -> [f64; 7] {
    let v = an.condition_at(an.param_of(bi, j)).velocity;
    if real_root(p, wmax) {
        [0.0, 9.999_999_6e24, v, 2.0 * p.re * b / (v * std::f64::consts::LN_2), 0.0, p.re, 0.0]
    } else {
        let k = p.im * b / v;
        [k, 1.0 / k, v, crate::flutter::damping(p), p.im / (2.0 * std::f64::consts::PI), p.re, p.im]
    }
}

/// `x` as NumPy's `%.18e`: `1.000000000000000000e+02`, `nan` where it is not finite.
fn numpy_e(x: f64) -> String {
    if !x.is_finite() {
        return "nan".into();
    }
    let s = format!("{x:.18e}");
    let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
    let e: i32 = e.parse().unwrap_or(0);
    format!("{m}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
}

/// The V-g-f table as pyNastran's flutter exporter (`FlutterResponse.export_to_csv`) writes it:
/// `#` lines with the subcase and the units, the header `# ipoint,kfreq_imode=0,...` grouped
/// by quantity then by root (numbered from 0), one row per sweep point in `%.18e`, `nan` where
/// a root is not tracked. The quantities are [`to_f06`]'s columns.
pub fn to_pynastran_csv(an: &Analysis, model: &Model) -> Result<String> {
    let (wmax, b) = nastran_table(an, model, "csv-pynastran")?;
    let (vu, du, qu) = crate::report::unit_names(model);
    let mut s = String::new();
    let _ = writeln!(s, "# subcase = 1");
    for (key, unit) in [("velocity", vu.as_str()), ("density", du.as_str()), ("altitude", if model.units == crate::model::Units::US { "ft" } else { "m" }), ("dynamic_pressure", qu.as_str()), ("eas", vu.as_str())] {
        let _ = writeln!(s, "# {key} = {unit}");
    }
    let names = ["kfreq", "1/kfreq", "velocity", "damping", "freq", "eigr", "eigi"];
    let nb = an.branches.len();
    let mut head = vec!["# ipoint".to_string()];
    for n in names {
        head.extend((0..nb).map(|i| format!("{n}_imode={i}")));
    }
    let _ = writeln!(s, "{}", head.join(","));
    let npoints = an.branches.iter().map(|br| br.start + br.roots.len()).max().unwrap_or(0);
    for t in 0..npoints {
        let rows: Vec<Option<[f64; 7]>> = an.branches.iter().enumerate().map(|(bi, br)| (t >= br.start && t < br.start + br.roots.len()).then(|| row(an, bi, t - br.start, br.roots[t - br.start].p, b, wmax))).collect();
        let mut line = vec![numpy_e((t + 1) as f64)];
        for q in 0..7 {
            line.extend(rows.iter().map(|r| numpy_e(r.map_or(f64::NAN, |r| r[q]))));
        }
        let _ = writeln!(s, "{}", line.join(","));
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fortran_exponents_as_nastran_prints_them() {
        assert_eq!(fortran_e(100.0, 18), "     1.0000000E+02");
        assert_eq!(fortran_e(-0.0084245604, 18), "    -8.4245604E-03");
        assert_eq!(fortran_e(9.9999996e24, 20), "       9.9999996E+24");
        assert_eq!(fortran_e(1e-100, 18), "    1.0000000E-100");
        assert_eq!(fortran_ep(1.0, 11, 4), " 1.0000E+00");
        assert_eq!(numpy_e(100.0), "1.000000000000000000e+02");
        assert_eq!(numpy_e(-0.03), "-2.999999999999999889e-02");
    }
}
